//! The floating frame {R_n} about the singular axis (Eq. 16) and the cone angle between two
//! axes (Eq. 29).

use nalgebra::{Matrix3, Rotation3, Unit, Vector3};

/// The floating frame {R_n} of Eq. 16: z along the singular axis `n`, x along `n x z0`
/// (or {R0}'s own x and y when `n` is along z0).
///
/// ```
/// use nalgebra::{Unit, Vector3};
/// use trimule::robot::floating_frame;
/// let n = Unit::new_normalize(Vector3::new(0.15, -0.15, 0.98));
/// let r = floating_frame(&n);
/// assert!((r * Vector3::z() - n.into_inner()).norm() < 1e-15);
/// ```
#[must_use]
pub fn floating_frame(n: &Unit<Vector3<f64>>) -> Rotation3<f64> {
    let n_x_z = n.cross(&Vector3::z());
    let k = n_x_z.norm();
    if k < 1e-12 {
        // n along +z0 or -z0: the paper takes x0 and y0; for -z0 the frame must still be
        // right-handed, so y flips.
        let y = if n.z > 0.0 { Vector3::y() } else { -Vector3::y() };
        return Rotation3::from_matrix_unchecked(Matrix3::from_columns(&[
            Vector3::x(),
            y,
            n.into_inner(),
        ]));
    }
    let x_n = n_x_z / k;
    let y_n = n.cross(&n_x_z) / k;
    Rotation3::from_matrix_unchecked(Matrix3::from_columns(&[x_n, y_n, n.into_inner()]))
}

/// A tool axis at precession `psi` and nutation `eps` about the singular axis `n` (Eq. 16):
/// `w = R_n (sin psi sin eps, -cos psi sin eps, cos eps)`.
///
/// ```
/// use nalgebra::{Unit, Vector3};
/// use trimule::robot::{cone_angle, precession_nutation};
/// let n = Unit::new_normalize(Vector3::new(0.15, -0.15, 0.98));
/// let w = precession_nutation(&n, 0.3, 0.01);
/// assert!((cone_angle(&w, &n) - 0.01).abs() < 1e-15);
/// ```
#[must_use]
pub fn precession_nutation(n: &Unit<Vector3<f64>>, psi: f64, eps: f64) -> Unit<Vector3<f64>> {
    let (sp, cp) = psi.sin_cos();
    let (se, ce) = eps.sin_cos();
    let w_n = Vector3::new(sp * se, -cp * se, ce);
    Unit::new_unchecked(floating_frame(n) * w_n)
}

/// The cone angle `eps = arccos(w . n)` between a tool axis and a singular axis (Eq. 29),
/// computed as `atan2(|n x w|, n . w)` (with [`crate::math::fast_atan2`]), which keeps full
/// precision near `eps = 0` where `arccos` loses half the digits.
///
/// ```
/// use nalgebra::{Unit, Vector3};
/// let w = Unit::new_normalize(Vector3::new(1e-9, 0.0, 1.0));
/// let eps = trimule::robot::cone_angle(&w, &Vector3::z_axis());
/// assert!((eps - 1e-9).abs() < 1e-22);
/// ```
#[must_use]
pub fn cone_angle(w: &Unit<Vector3<f64>>, n: &Unit<Vector3<f64>>) -> f64 {
    crate::math::fast_atan2(n.cross(w).norm(), n.dot(w))
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn frame_is_a_right_handed_rotation() {
        for n in [
            Vector3::new(0.15, -0.15, 0.98),
            Vector3::new(0.0, 0.0, 1.0),
            Vector3::new(0.0, 0.0, -1.0),
            Vector3::new(1.0, 2.0, -3.0),
        ] {
            let n = Unit::new_normalize(n);
            let m = floating_frame(&n).into_inner();
            assert_relative_eq!(m.transpose() * m, Matrix3::identity(), epsilon = 1e-14);
            assert_relative_eq!(m.determinant(), 1.0, epsilon = 1e-14);
            assert_relative_eq!(m.column(2).into_owned(), n.into_inner(), epsilon = 1e-15);
        }
    }

    #[test]
    fn precession_at_zero_nutation_is_the_singular_axis() {
        let n = Unit::new_normalize(Vector3::new(0.15, -0.15, 0.98));
        for psi in [0.0, 1.0, 3.0] {
            let w = precession_nutation(&n, psi, 0.0);
            assert_relative_eq!(w.into_inner(), n.into_inner(), epsilon = 1e-15);
        }
        // Negative nutation is the same cone on the other side: psi + pi.
        let a = precession_nutation(&n, 0.4, -0.02);
        let b = precession_nutation(&n, 0.4 + std::f64::consts::PI, 0.02);
        assert_relative_eq!(a.into_inner(), b.into_inner(), epsilon = 1e-14);
    }
}
