//! Centripetal parameters (Eq. 20) and averaged knots (Eq. 19) for interpolation (Eq. 21).

use nalgebra::Vector3;

use crate::spline::SplineError;

/// Centripetal parameters `u_bar_k` of the data points (Eq. 20): cumulative square roots of
/// the chord lengths, scaled to `[0, 1]`.
///
/// # Errors
/// [`SplineError::NonFinite`] and [`SplineError::DuplicatePoint`] (a zero chord would give two
/// points one parameter), each naming the point's index; [`SplineError::TooFewPoints`] for fewer
/// than two points.
///
/// ```
/// use nalgebra::Vector3;
/// let points = [Vector3::zeros(), Vector3::new(1.0, 0.0, 0.0), Vector3::new(5.0, 0.0, 0.0)];
/// let u = trimule::spline::centripetal_parameters(&points)?;
/// assert_eq!(u, vec![0.0, 1.0 / 3.0, 1.0]); // sqrt(1) : sqrt(4)
/// # Ok::<(), trimule::spline::SplineError>(())
/// ```
pub fn centripetal_parameters(points: &[Vector3<f64>]) -> Result<Vec<f64>, SplineError> {
    if points.len() < 2 {
        return Err(SplineError::TooFewPoints { count: points.len(), needed: 2 });
    }
    if let Some(index) = points.iter().position(|q| !q.iter().all(|c| c.is_finite())) {
        return Err(SplineError::NonFinite { index });
    }
    let mut u = Vec::with_capacity(points.len());
    u.push(0.0);
    let mut total = 0.0;
    for (k, pair) in points.windows(2).enumerate() {
        let chord = (pair[1] - pair[0]).norm();
        if chord == 0.0 {
            return Err(SplineError::DuplicatePoint { index: k + 1 });
        }
        total += chord.sqrt();
        u.push(total);
    }
    for value in &mut u {
        *value /= total;
    }
    // Division rounds; the paper fixes the last parameter at exactly 1.
    *u.last_mut().expect("two or more points") = 1.0;
    Ok(u)
}

/// The clamped knot vector of global interpolation by knot averaging (Eq. 19):
/// `p + 1` zeros, `u_i = (1/p) sum_{k=i-p}^{i-1} u_bar_k` for `i = p+1 ..= n`, `p + 1` ones.
///
/// # Errors
/// [`SplineError::TooFewPoints`] for fewer than `p + 1` parameters,
/// [`SplineError::InvalidKnots`] for degree 0 (interpolation has no average to take).
///
/// ```
/// let knots = trimule::spline::averaged_knots(&[0.0, 0.25, 0.5, 0.75, 1.0], 3)?;
/// assert_eq!(knots, vec![0.0, 0.0, 0.0, 0.0, 0.5, 1.0, 1.0, 1.0, 1.0]);
/// assert!(trimule::spline::averaged_knots(&[0.0, 1.0], 0).is_err());
/// # Ok::<(), trimule::spline::SplineError>(())
/// ```
pub fn averaged_knots(params: &[f64], degree: usize) -> Result<Vec<f64>, SplineError> {
    if degree == 0 {
        return Err(SplineError::InvalidKnots { reason: "the degree must be at least 1".into() });
    }
    if params.len() < degree + 1 {
        return Err(SplineError::TooFewPoints { count: params.len(), needed: degree + 1 });
    }
    let n = params.len() - 1;
    #[allow(clippy::cast_precision_loss)]
    let p = degree as f64;
    let mut knots = Vec::with_capacity(n + degree + 2);
    knots.resize(degree + 1, 0.0);
    // Each knot summed from its own `p` parameters, not by a running sum: no rounding carried
    // along 10^6 knots, and no chain from one knot to the next.
    knots.extend(params[1..n].windows(degree).map(|w| w.iter().sum::<f64>() / p));
    knots.resize(n + degree + 2, 1.0);
    Ok(knots)
}
