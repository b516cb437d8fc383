//! The unit vector along a vector of any finite magnitude.

use nalgebra::{Unit, Vector3};

/// The unit vector along `v`, scaled by its largest component first where it matters, so
/// that neither the squares of huge components overflow (`1e155` squared is `inf`) nor those
/// of tiny ones underflow (`1e-300` squared is 0): any finite non-zero `v`, subnormals
/// included, has a direction. `None` for the zero vector and for a non-finite component.
///
/// ```
/// use nalgebra::Vector3;
/// use trimule::math::normalise;
/// let one = normalise(&Vector3::new(1.0, 1.0, 1.0)).unwrap();
/// assert_eq!(normalise(&Vector3::new(1e155, 1e155, 1e155)), Some(one));
/// assert_eq!(normalise(&Vector3::new(0.0, 0.0, 1e-300)).unwrap().z, 1.0);
/// assert_eq!(normalise(&Vector3::zeros()), None);
/// ```
#[must_use]
pub fn normalise(v: &Vector3<f64>) -> Option<Unit<Vector3<f64>>> {
    let largest = v.amax();
    if !(v.iter().all(|c| c.is_finite()) && largest > 0.0) {
        return None;
    }
    let squared = v.norm_squared();
    if squared.is_finite() && squared >= f64::MIN_POSITIVE {
        // The plain quotient where the squares neither overflow nor underflow: the same bits
        // as `Unit::new_normalize`, so that ordinary axes are unchanged to the last digit.
        return Some(Unit::new_unchecked(v / squared.sqrt()));
    }
    let scaled = v / largest;
    Some(Unit::new_unchecked(scaled / scaled.norm()))
}
