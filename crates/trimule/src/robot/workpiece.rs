//! Where the part sits relative to the robot (Eq. 34): CAM points in the part frame to poses in
//! {R0} and back.

use nalgebra::{Rotation3, Vector3};

use crate::robot::{KinematicsError, Pose};

/// The placement of the workpiece frame {R_w} relative to the robot frame {R0} (Eq. 34):
/// `rotation` is `^wR_0`, the orientation of {R0} in {R_w}, and `offset` is `^w d`, the
/// position of B4 in {R_w}.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WorkpieceFrame {
    /// `^wR_0`.
    pub rotation: Rotation3<f64>,
    /// `^w d`, mm.
    pub offset: Vector3<f64>,
}

impl WorkpieceFrame {
    /// The robot pose of a CAM point given in {R_w}: `r_C = R^T (r_w - d)` and, because CAM
    /// axes point from the tip to the spindle, `w = -R^T w_cam` (Eq. 34 with the sign of
    /// docs/conventions.md).
    ///
    /// # Errors
    /// Those of [`Pose::try_new`].
    ///
    /// ```
    /// use nalgebra::{Matrix3, Rotation3, Vector3};
    /// use trimule::robot::WorkpieceFrame;
    /// let frame = WorkpieceFrame {
    ///     rotation: Rotation3::from_matrix_unchecked(Matrix3::from_diagonal(&Vector3::new(-1.0, 1.0, -1.0))),
    ///     offset: Vector3::new(0.0, 0.0, 1350.0),
    /// };
    /// let pose = frame.to_robot(Vector3::zeros(), Vector3::z())?;
    /// assert_eq!(pose.tip(), Vector3::new(0.0, 0.0, 1350.0));
    /// assert_eq!(pose.axis().into_inner(), Vector3::z());
    /// # Ok::<(), trimule::robot::KinematicsError>(())
    /// ```
    pub fn to_robot(
        &self,
        r_w: Vector3<f64>,
        w_cam: Vector3<f64>,
    ) -> Result<Pose, KinematicsError> {
        Pose::from_cam(self.point_to_robot(r_w), self.rotation.inverse() * w_cam)
    }

    /// A point given in {R_w} in {R0}: `R^T (r_w - d)`, the tip part of
    /// [`WorkpieceFrame::to_robot`].
    ///
    /// ```
    /// use nalgebra::{Rotation3, Vector3};
    /// use trimule::robot::WorkpieceFrame;
    /// let frame = WorkpieceFrame { rotation: Rotation3::from_axis_angle(&Vector3::z_axis(), 0.5), offset: Vector3::new(1.0, 2.0, 3.0) };
    /// let p = Vector3::new(4.0, -5.0, 6.0);
    /// assert_eq!(frame.point_to_robot(p), frame.to_robot(p, Vector3::z())?.tip());
    /// # Ok::<(), trimule::robot::KinematicsError>(())
    /// ```
    #[must_use]
    pub fn point_to_robot(&self, r_w: Vector3<f64>) -> Vector3<f64> {
        self.rotation.inverse() * (r_w - self.offset)
    }

    /// The CAM axis in {R_w} (tip toward spindle) of a robot tool axis: the inverse of the
    /// axis part of [`WorkpieceFrame::to_robot`].
    ///
    /// ```
    /// use nalgebra::{Rotation3, Vector3};
    /// use trimule::robot::WorkpieceFrame;
    /// let frame = WorkpieceFrame { rotation: Rotation3::identity(), offset: Vector3::zeros() };
    /// assert_eq!(frame.cam_axis(&Vector3::z()), -Vector3::z());
    /// ```
    #[must_use]
    pub fn cam_axis(&self, w: &Vector3<f64>) -> Vector3<f64> {
        -(self.rotation * w)
    }
}
