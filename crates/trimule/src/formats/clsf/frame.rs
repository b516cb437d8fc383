//! The coordinate frame an `MSYS` record sets up, and the maps into and out of it.

use nalgebra::{Matrix3, Rotation3, Vector3};

/// How far from unit length and from perpendicular the X and Y axes of an `MSYS` may be:
/// NX writes them with 7 decimals (errors near 1e-7); anything much worse is not a frame.
pub(crate) const ORTHONORMAL_TOLERANCE: f64 = 1e-3;

/// A right-handed coordinate frame given in its parent frame: an origin and a rotation whose
/// columns are the frame's X, Y and Z axes.
///
/// CLSF coordinates after `MSYS/ox,oy,oz,xi,xj,xk,yi,yj,yk` are in this frame; the parent is
/// the program frame that [`crate::formats::ClProgram`] reports in. A point maps as
/// `p = o + x X + y Y + z Z`, a direction by the rotation alone.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Frame {
    origin: Vector3<f64>,
    rotation: Rotation3<f64>,
}

impl Default for Frame {
    fn default() -> Self {
        Self::identity()
    }
}

impl Frame {
    /// The frame that coincides with its parent: what applies before any `MSYS`.
    ///
    /// ```
    /// use nalgebra::Vector3;
    /// let p = Vector3::new(1.0, 2.0, 3.0);
    /// assert_eq!(trimule::formats::Frame::identity().point_to_parent(&p), p);
    /// ```
    #[must_use]
    pub fn identity() -> Self {
        Self { origin: Vector3::zeros(), rotation: Rotation3::identity() }
    }

    /// The frame with origin `origin` and X and Y axes `x_axis`, `y_axis` (Z = X x Y), as
    /// `MSYS` gives them, or `None` when the axes are not orthonormal within 1e-3.
    ///
    /// The axes are orthonormalised (Gram-Schmidt, X kept) so that the inverse map is exactly
    /// the transpose; for NX's 7-decimal axes that moves nothing by more than about 1e-7.
    ///
    /// ```
    /// use nalgebra::Vector3;
    /// use trimule::formats::Frame;
    /// // X along world Y and Y along world X: Z is world -Z.
    /// let f = Frame::from_axes(Vector3::new(10.0, 0.0, 0.0), Vector3::y(), Vector3::x()).unwrap();
    /// assert_eq!(f.axis_to_parent(&Vector3::z()), -Vector3::z());
    /// assert_eq!(f.point_to_parent(&Vector3::new(1.0, 2.0, 3.0)), Vector3::new(12.0, 1.0, -3.0));
    /// assert!(Frame::from_axes(Vector3::zeros(), Vector3::x(), Vector3::x()).is_none());
    /// ```
    #[must_use]
    pub fn from_axes(
        origin: Vector3<f64>,
        x_axis: Vector3<f64>,
        y_axis: Vector3<f64>,
    ) -> Option<Self> {
        let tol = ORTHONORMAL_TOLERANCE;
        let finite = origin.iter().chain(x_axis.iter()).chain(y_axis.iter()).all(|v| v.is_finite());
        if !finite
            || (x_axis.norm() - 1.0).abs() > tol
            || (y_axis.norm() - 1.0).abs() > tol
            || x_axis.dot(&y_axis).abs() > tol
        {
            return None;
        }
        let x = x_axis.normalize();
        let y = (y_axis - x * x.dot(&y_axis)).normalize();
        let z = x.cross(&y);
        let rotation = Rotation3::from_matrix_unchecked(Matrix3::from_columns(&[x, y, z]));
        Some(Self { origin, rotation })
    }

    /// The origin, in the parent frame.
    ///
    /// ```
    /// use nalgebra::Vector3;
    /// let f = trimule::formats::Frame::from_axes(Vector3::new(1.0, 2.0, 3.0), Vector3::x(), Vector3::y());
    /// assert_eq!(f.unwrap().origin(), Vector3::new(1.0, 2.0, 3.0));
    /// ```
    #[must_use]
    pub fn origin(&self) -> Vector3<f64> {
        self.origin
    }

    /// The rotation whose columns are the frame's X, Y and Z axes in the parent frame.
    ///
    /// ```
    /// use nalgebra::Vector3;
    /// let f = trimule::formats::Frame::from_axes(Vector3::zeros(), Vector3::y(), Vector3::x()).unwrap();
    /// assert_eq!(f.rotation().matrix().column(2), -Vector3::z());
    /// ```
    #[must_use]
    pub fn rotation(&self) -> Rotation3<f64> {
        self.rotation
    }

    /// Maps a point from this frame to the parent: `o + R p`.
    ///
    /// ```
    /// use nalgebra::Vector3;
    /// let f = trimule::formats::Frame::from_axes(Vector3::new(0.0, 0.0, 5.0), Vector3::x(), Vector3::y());
    /// assert_eq!(f.unwrap().point_to_parent(&Vector3::zeros()).z, 5.0);
    /// ```
    #[must_use]
    pub fn point_to_parent(&self, p: &Vector3<f64>) -> Vector3<f64> {
        self.origin + self.rotation * p
    }

    /// Maps a point from the parent into this frame: `R^T (q - o)`.
    ///
    /// ```
    /// use nalgebra::Vector3;
    /// let f = trimule::formats::Frame::from_axes(Vector3::new(0.0, 0.0, 5.0), Vector3::x(), Vector3::y());
    /// assert_eq!(f.unwrap().point_from_parent(&Vector3::zeros()).z, -5.0);
    /// ```
    #[must_use]
    pub fn point_from_parent(&self, q: &Vector3<f64>) -> Vector3<f64> {
        self.rotation.inverse_transform_vector(&(q - self.origin))
    }

    /// Maps a direction (a tool axis) from this frame to the parent: `R a`.
    ///
    /// ```
    /// use nalgebra::Vector3;
    /// let f = trimule::formats::Frame::from_axes(Vector3::zeros(), Vector3::y(), Vector3::x()).unwrap();
    /// assert_eq!(f.axis_to_parent(&Vector3::x()), Vector3::y());
    /// ```
    #[must_use]
    pub fn axis_to_parent(&self, a: &Vector3<f64>) -> Vector3<f64> {
        self.rotation * a
    }

    /// Maps a direction from the parent into this frame: `R^T a`. The writer uses it to put a
    /// changed tool axis back in the file's own frame.
    ///
    /// ```
    /// use nalgebra::Vector3;
    /// let f = trimule::formats::Frame::from_axes(Vector3::zeros(), Vector3::y(), Vector3::x()).unwrap();
    /// assert_eq!(f.axis_from_parent(&-Vector3::z()), Vector3::z());
    /// ```
    #[must_use]
    pub fn axis_from_parent(&self, a: &Vector3<f64>) -> Vector3<f64> {
        self.rotation.inverse_transform_vector(a)
    }

    /// The same frame with its origin scaled, for a file in inches read in millimetres.
    pub(crate) fn scaled(&self, factor: f64) -> Self {
        Self { origin: self.origin * factor, rotation: self.rotation }
    }
}
