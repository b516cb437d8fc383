//! Automatic placement of a part in the task workspace.

use nalgebra::{Matrix3, Rotation3, Unit, Vector3};

use crate::formats::ClProgram;
use crate::robot::{Robot, WorkpieceFrame};

/// A placement of the part that turns its mean CAM tool axis onto the robot's tool axis
/// along +z0 and centres the bounding box of its CAM points on the robot's
/// [`Robot::placement_target`].
///
/// The orientation is Eq. 34's when the part's axes point along its +z: `^wR_0 =
/// diag(-1, 1, -1)`, the part's z up and the robot's z0 down toward it. In general z0 is the
/// negated mean CAM axis (CAM axes point from the tip to the spindle), y0 the part's y made
/// normal to it (its x when y is too close), and x0 completes the frame.
///
/// ```
/// use trimule::{Robot, TriMule};
/// use trimule::cam::auto_placement;
/// use trimule::formats::read_cl_csv;
/// let program = read_cl_csv(b"x,y,z,i,j,k\n-10,0,0,0,0,1\n10,20,5,0,0,1\n")?;
/// let robot = TriMule::default();
/// let frame = auto_placement(&robot, &program);
/// let centre = frame.to_robot(nalgebra::Vector3::new(0.0, 10.0, 2.5), nalgebra::Vector3::z()).unwrap();
/// assert!((centre.tip() - robot.placement_target()).norm() < 1e-9);
/// assert!((centre.axis().z - 1.0).abs() < 1e-15);
/// assert_eq!(frame.rotation.matrix()[(0, 0)], -1.0);
/// # Ok::<(), trimule::formats::ParseError>(())
/// ```
#[must_use]
pub fn auto_placement<R: Robot>(robot: &R, program: &ClProgram) -> WorkpieceFrame {
    let (mut lo, mut hi) = (Vector3::repeat(f64::INFINITY), Vector3::repeat(f64::NEG_INFINITY));
    let mut axes = Vector3::zeros();
    for p in &program.points {
        lo = lo.inf(&p.position);
        hi = hi.sup(&p.position);
        axes += p.axis.normalize();
    }
    let centre = if program.points.is_empty() { Vector3::zeros() } else { 0.5 * (lo + hi) };
    let z0 = -Unit::try_new(axes, 1e-9).map_or_else(Vector3::z, Unit::into_inner);
    let reference = if z0.y.abs() < 0.9 { Vector3::y() } else { Vector3::x() };
    let y0 = (reference - reference.dot(&z0) * z0).normalize();
    let x0 = y0.cross(&z0);
    let rotation = Rotation3::from_matrix_unchecked(Matrix3::from_columns(&[x0, y0, z0]));
    // r_C = R^T (r_w - d) puts the centre on the target when d = c - R t.
    WorkpieceFrame { rotation, offset: centre - rotation * robot.placement_target() }
}
