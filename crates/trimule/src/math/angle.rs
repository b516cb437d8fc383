//! Angles on the circle: choosing the branch of a revolute joint's angle.

use std::f64::consts::{PI, TAU};

/// The angle `2 pi k` away from `angle` that is nearest `reference`: how a revolute joint
/// (the C and A axes) follows its previous sample instead of jumping at `±pi`.
///
/// ```
/// use trimule::math::unwrap_near;
/// assert!((unwrap_near(-3.1, 3.1) - (-3.1 + std::f64::consts::TAU)).abs() < 1e-15);
/// assert_eq!(unwrap_near(0.5, 0.4), 0.5);
/// ```
#[must_use]
pub fn unwrap_near(angle: f64, reference: f64) -> f64 {
    angle + TAU * ((reference - angle + PI) / TAU).floor()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unwrapping_takes_the_nearest_branch() {
        assert!((unwrap_near(-3.1, 3.1) - (-3.1 + TAU)).abs() < 1e-15);
        assert!((unwrap_near(3.1, -3.1) - (3.1 - TAU)).abs() < 1e-15);
        assert_eq!(unwrap_near(0.5, 0.4), 0.5);
        assert!((unwrap_near(0.1, 4.0 * PI) - (0.1 + 4.0 * PI)).abs() < 1e-12);
    }
}
