//! Expands a `CIRCLE` arc into points at a chord tolerance, for analysis only.

use std::f64::consts::{FRAC_PI_4, TAU};

use nalgebra::Vector3;

/// An arc as the program sees it: centre, unit axis and radius in mm in the program frame.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Arc {
    pub center: Vector3<f64>,
    pub axis: Vector3<f64>,
    pub radius: f64,
}

/// Why an arc cannot be expanded.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum ArcError {
    /// The start or end point is not on the circle.
    OffCircle { which: &'static str, distance: f64 },
    /// More points than the caller allows.
    TooManyPoints { needed: usize },
}

/// How far the end points may lie from the circle: NX rounds coordinates to 4 decimals,
/// which puts them up to about 1e-4 mm off; more means the arc and its points disagree.
fn radius_tolerance(radius: f64) -> f64 {
    1e-3 + 1e-4 * radius
}

/// The points strictly between `start` and `end` on the arc, so that no chord is more than
/// `tolerance` from the arc. The tool moves clockwise about the axis (a negative rotation),
/// the NX convention; an arc whose end lies on its start is a full turn. A change of height
/// along the axis or of radius between the ends (within rounding) is spread linearly, so a
/// helix comes out as a helix.
pub(crate) fn interior_points(
    arc: &Arc,
    start: &Vector3<f64>,
    end: &Vector3<f64>,
    tolerance: f64,
    max_points: usize,
) -> Result<Vec<Vector3<f64>>, ArcError> {
    let a = arc.axis.normalize();
    let (s, e) = (start - arc.center, end - arc.center);
    let (s_ax, e_ax) = (s.dot(&a), e.dot(&a));
    let (sp, ep) = (s - a * s_ax, e - a * e_ax);
    let (rs, re) = (sp.norm(), ep.norm());
    let allowed = radius_tolerance(arc.radius);
    for (which, r) in [("start", rs), ("end", re)] {
        // Written so that a NaN (from coordinates near the f64 limit) fails too.
        if !((r - arc.radius).abs() <= allowed && r >= 1e-9) {
            return Err(ArcError::OffCircle { which, distance: (r - arc.radius).abs() });
        }
    }
    let u = sp / rs;
    let v = a.cross(&u);
    let phi = ep.dot(&v).atan2(ep.dot(&u));
    let mut sweep = (-phi).rem_euclid(TAU);
    if sweep < 1e-12 {
        sweep = TAU;
    }
    let r_max = rs.max(re).max(arc.radius);
    let half = if tolerance >= r_max { FRAC_PI_4 } else { (1.0 - tolerance / r_max).acos() };
    let segments = (sweep / (2.0 * half.min(FRAC_PI_4))).ceil();
    // `as` saturates: an infinite or huge count becomes usize::MAX and is refused below.
    let segments = (segments as usize).max(1);
    if segments - 1 > max_points {
        return Err(ArcError::TooManyPoints { needed: segments - 1 });
    }
    let n = segments as f64;
    Ok((1..segments)
        .map(|k| {
            let t = k as f64 / n;
            let angle = -sweep * t;
            let radius = rs + (re - rs) * t;
            let height = s_ax + (e_ax - s_ax) * t;
            arc.center + a * height + (u * angle.cos() + v * angle.sin()) * radius
        })
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quarter_circle_clockwise_about_the_axis() {
        let arc = Arc { center: Vector3::zeros(), axis: Vector3::z(), radius: 10.0 };
        // Clockwise about +z from +x reaches -y after a quarter turn.
        let p = interior_points(&arc, &(Vector3::x() * 10.0), &(-Vector3::y() * 10.0), 0.01, 1000)
            .unwrap();
        assert!(p.iter().all(|p| p.x > 0.0 && p.y < 0.0));
        let sagitta = |a: &Vector3<f64>, b: &Vector3<f64>| 10.0 - ((a + b) / 2.0).norm();
        assert!(sagitta(&p[0], &p[1]) <= 0.01);
        let e = interior_points(&arc, &(Vector3::x() * 11.0), &(Vector3::y() * 10.0), 0.01, 10);
        assert_eq!(e, Err(ArcError::OffCircle { which: "start", distance: 1.0 }));
        let tiny = interior_points(&arc, &(Vector3::x() * 10.0), &(Vector3::y() * 10.0), 1e-12, 10);
        assert!(matches!(tiny, Err(ArcError::TooManyPoints { .. })));
    }
}
