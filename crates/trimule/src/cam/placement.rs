//! Automatic placement of a part in the task workspace, kept clear of the singular axis.

use nalgebra::{Matrix3, Rotation3, Unit, Vector3};

use crate::formats::ClProgram;
use crate::robot::{Robot, WorkpieceFrame, cone_angle};

pub(crate) use crate::formats::FARTHEST_POINT_MM;

/// How far from the singular axis automatic placement tries to keep every CL point: 5 degrees,
/// five times the cone of the paper's worst crossing and far beyond `[eps]`, so that the
/// interpolated path between CL points stays clear too.
pub const PLACEMENT_MARGIN_RAD: f64 = 5.0 * std::f64::consts::PI / 180.0;

/// Tool axes more than this far apart belong to different setups: 30 degrees.
const SETUP_SEPARATION_RAD: f64 = 30.0 * std::f64::consts::PI / 180.0;

/// At most this many CL points, evenly spread, are looked at per candidate placement: the
/// work is bounded whatever the size of the program.
const MAX_POINTS_PER_CANDIDATE: usize = 4000;

/// What automatic placement chose and why.
#[derive(Debug, Clone, PartialEq)]
pub struct AutoPlacement {
    /// The placement.
    pub frame: WorkpieceFrame,
    /// How far the part was turned about z0 from the plain placement, rad.
    pub turn_rad: f64,
    /// How far it was tilted away from z0, rad.
    pub tilt_rad: f64,
    /// The smallest angle between a CL point's tool axis and its singular axis in this
    /// placement, rad (of the points looked at); `None` for a program without points.
    pub min_cone_angle_rad: Option<f64>,
    /// That smallest angle in the plain placement (no turn, no tilt), rad.
    pub plain_min_cone_angle_rad: Option<f64>,
    /// Whether every point looked at keeps [`PLACEMENT_MARGIN_RAD`] from its singular axis.
    pub margin_met: bool,
    /// Groups of tool axes more than 30 degrees apart (setups), when there is more than one.
    pub setups: Vec<Setup>,
}

/// A group of CL points whose tool axes lie within 30 degrees of its first.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Setup {
    /// The CAM axis of its first point, normalised.
    pub axis: Vector3<f64>,
    /// Line of its first point.
    pub first_line: u64,
    /// How many CL points it holds.
    pub points: usize,
}

/// The automatic placement's frame ([`auto_placement_detail`]).
///
/// ```
/// use trimule::{Robot, TriMule};
/// use trimule::cam::auto_placement;
/// use trimule::formats::read_cl_csv;
/// let program = read_cl_csv(b"x,y,z,i,j,k\n-10,0,0,0,0.1,1\n10,20,5,0,0.1,1\n")?;
/// let robot = TriMule::default();
/// let frame = auto_placement(&robot, &program);
/// let centre = frame.to_robot(nalgebra::Vector3::new(0.0, 10.0, 2.5), nalgebra::Vector3::z()).unwrap();
/// assert!((centre.tip() - robot.placement_target()).norm() < 1e-9);
/// # Ok::<(), trimule::formats::ParseError>(())
/// ```
#[must_use]
pub fn auto_placement<R: Robot>(robot: &R, program: &ClProgram) -> WorkpieceFrame {
    auto_placement_detail(robot, program).frame
}

/// A placement of the part that turns its mean CAM tool axis onto the robot's placement axis
/// ([`Robot::placement_axis`]: +z0 for the TriMule, down the machine's Z for a table) and
/// centres the bounding box of its CAM points on the robot's
/// [`Robot::placement_target`], then, if some CL point comes within [`PLACEMENT_MARGIN_RAD`]
/// of its singular axis, turns the part about z0 (by 30-degree steps) or tilts it (by up to
/// 15 degrees, in 2.5-degree steps, eight directions) about the same centre: the first of
/// these that keeps the margin at every point looked at, else the one that keeps the most.
///
/// The plain orientation is Eq. 34's when the part's axes point along its +z: `^wR_0 =
/// diag(-1, 1, -1)`, the part's z up and the robot's z0 down toward it. In general z0 is the
/// negated mean CAM axis (CAM axes point from the tip to the spindle), y0 the part's y made
/// normal to it (its x when y is too close), and x0 completes the frame.
///
/// ```
/// use trimule::TriMule;
/// use trimule::cam::{PLACEMENT_MARGIN_RAD, auto_placement_detail};
/// use trimule::formats::read_cl_csv;
/// // A vertical tool: in the plain placement it meets the singular axis near x0 = 0.
/// let program = read_cl_csv(b"x,y,z,i,j,k\n-50,-50,0,0,0,1\n50,50,0,0,0,1\n")?;
/// let placed = auto_placement_detail(&TriMule::default(), &program);
/// assert!(placed.margin_met && placed.min_cone_angle_rad.unwrap() >= PLACEMENT_MARGIN_RAD);
/// assert!(placed.setups.is_empty());
/// # Ok::<(), trimule::formats::ParseError>(())
/// ```
#[must_use]
pub fn auto_placement_detail<R: Robot>(robot: &R, program: &ClProgram) -> AutoPlacement {
    let (mut lo, mut hi) = (Vector3::repeat(f64::INFINITY), Vector3::repeat(f64::NEG_INFINITY));
    let mut axes = Vector3::zeros();
    // A point no machine reaches (a corrupt number) does not move the part: it is refused at
    // its own line once placed, not every point with it.
    for p in program.points.iter().filter(|p| p.position.norm() <= FARTHEST_POINT_MM) {
        lo = lo.inf(&p.position);
        hi = hi.sup(&p.position);
        axes += p.axis.normalize();
    }
    let centre = if lo.x <= hi.x { 0.5 * (lo + hi) } else { Vector3::zeros() };
    let z0 = -Unit::try_new(axes, 1e-9).map_or_else(Vector3::z, Unit::into_inner);
    let reference = if z0.y.abs() < 0.9 { Vector3::y() } else { Vector3::x() };
    let y0 = (reference - reference.dot(&z0) * z0).normalize();
    let x0 = y0.cross(&z0);
    // That turns the robot's z0 onto the negated mean axis; the robot's own placement axis
    // is turned onto z0 first (a table machine's tool points down its z).
    let onto_z0 = Rotation3::rotation_between(&robot.placement_axis(), &Vector3::z_axis())
        .unwrap_or_else(|| Rotation3::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI));
    let plain = Rotation3::from_matrix_unchecked(Matrix3::from_columns(&[x0, y0, z0])) * onto_z0;
    // r_C = R^T (r_w - d) puts the centre on the target when d = c - R t.
    let place = |rotation: Rotation3<f64>| WorkpieceFrame {
        rotation,
        offset: centre - rotation * robot.placement_target(),
    };
    let stride = program.points.len().div_ceil(MAX_POINTS_PER_CANDIDATE).max(1);
    let min_angle = |frame: &WorkpieceFrame| {
        program
            .points
            .iter()
            .step_by(stride)
            .map(|p| {
                frame
                    .to_robot(p.position, p.axis)
                    .and_then(|pose| Ok(cone_angle(&pose.axis(), &robot.singular_axis(&pose)?)))
                    .unwrap_or(0.0)
            })
            .fold(None, |m: Option<f64>, e| Some(m.map_or(e, |m| m.min(e))))
    };
    let degree = std::f64::consts::PI / 180.0;
    // Candidates in order of preference: the plain placement, turns about z0, then tilts.
    let mut candidates = vec![(0.0, 0.0, 0.0)];
    candidates.extend((1..12).map(|k| (f64::from(k) * 30.0 * degree, 0.0, 0.0)));
    for t in 1..=6 {
        for d in 0..8 {
            candidates.push((0.0, f64::from(t) * 2.5 * degree, f64::from(d) * 45.0 * degree));
        }
    }
    let mut best: Option<(f64, f64, WorkpieceFrame, Option<f64>)> = None;
    let mut plain_min = None;
    for (k, &(turn, tilt, direction)) in candidates.iter().enumerate() {
        let about = Vector3::new(direction.cos(), direction.sin(), 0.0);
        let change = Rotation3::from_axis_angle(&Unit::new_normalize(about), tilt)
            * Rotation3::from_axis_angle(&Vector3::z_axis(), turn);
        let frame = place(plain * change);
        let angle = min_angle(&frame);
        if k == 0 {
            plain_min = angle;
        }
        let better = best.as_ref().is_none_or(|b| angle.unwrap_or(0.0) > b.3.unwrap_or(0.0));
        if better {
            best = Some((turn, tilt, frame, angle));
        }
        if angle.is_none_or(|a| a >= PLACEMENT_MARGIN_RAD) {
            best = Some((turn, tilt, frame, angle));
            break;
        }
    }
    let (turn_rad, tilt_rad, frame, min_cone_angle_rad) =
        best.unwrap_or((0.0, 0.0, place(plain), None));
    AutoPlacement {
        frame,
        turn_rad,
        tilt_rad,
        min_cone_angle_rad,
        plain_min_cone_angle_rad: plain_min,
        margin_met: min_cone_angle_rad.is_none_or(|a| a >= PLACEMENT_MARGIN_RAD),
        setups: setups(program),
    }
}

/// Groups of tool axes with no axis of one within 30 degrees of an axis of another (single
/// linkage): a 5-axis sweep is one group however far it turns, two setups are two. Axes are
/// first binned on a 0.05 grid of their components (about 3 degrees), so the linkage works
/// on at most some thousands of bins whatever the size of the program. Empty when there is
/// only one group.
fn setups(program: &ClProgram) -> Vec<Setup> {
    let mut bins: Vec<Setup> = Vec::new();
    let mut index = std::collections::HashMap::new();
    for p in program.points.iter().filter(|p| !p.generated) {
        let axis = p.axis.normalize();
        #[allow(clippy::cast_possible_truncation)]
        let key = (axis * 20.0).map(|v| v.round() as i32);
        let k = *index.entry((key.x, key.y, key.z)).or_insert_with(|| {
            bins.push(Setup { axis, first_line: p.line, points: 0 });
            bins.len() - 1
        });
        bins[k].points += 1;
    }
    // Union-find over the bins.
    let mut parent: Vec<usize> = (0..bins.len()).collect();
    fn root(parent: &mut [usize], mut k: usize) -> usize {
        while parent[k] != k {
            parent[k] = parent[parent[k]];
            k = parent[k];
        }
        k
    }
    for a in 0..bins.len() {
        for b in a + 1..bins.len() {
            if bins[a].axis.angle(&bins[b].axis) <= SETUP_SEPARATION_RAD {
                let (ra, rb) = (root(&mut parent, a), root(&mut parent, b));
                parent[ra.max(rb)] = ra.min(rb);
            }
        }
    }
    let mut groups: Vec<Setup> = Vec::new();
    let mut group_of = std::collections::HashMap::new();
    for k in 0..bins.len() {
        let r = root(&mut parent, k);
        let g = *group_of.entry(r).or_insert_with(|| {
            groups.push(Setup { points: 0, ..bins[r] });
            groups.len() - 1
        });
        groups[g].points += bins[k].points;
    }
    if groups.len() > 1 { groups } else { Vec::new() }
}
