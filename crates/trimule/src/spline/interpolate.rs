//! Global interpolation of points by a clamped B-spline (Eqs. 19-21), the collocation system
//! solved banded.

use nalgebra::Vector3;

use super::banded::BandedLu;
use super::bspline::{basis_functions, span_from};
use crate::spline::{BSpline, MAX_DEGREE, SplineError, averaged_knots, centripetal_parameters};

/// The factored collocation matrix `N_{i,p}(u_bar_k)` (Eqs. 18, 21) in a band of
/// `bandwidth` each side of the diagonal; `None` when a non-zero falls outside a band narrower
/// than the degree.
fn collocation(
    params: &[f64],
    knots: &[f64],
    degree: usize,
    bandwidth: usize,
) -> Result<Option<BandedLu>, SplineError> {
    // The parameters increase, so their spans are found by one walk along the knots.
    let n = params.len() - 1;
    let mut span = degree;
    let mut outside = false;
    let lu = BandedLu::from_rows(params.len(), bandwidth, |k, row| {
        let u = params[k];
        span = span_from(knots, degree, n, u, span);
        let basis = basis_functions(knots, degree, span, u);
        for (r, &value) in basis.iter().enumerate().take(degree + 1) {
            let col = span - degree + r;
            // Schoenberg-Whitney: with averaged knots every non-zero lies in the band.
            if col.abs_diff(k) <= bandwidth {
                row[bandwidth + col - k] = value;
            } else if value != 0.0 {
                outside = true;
                return Err(SplineError::SingularSystem { row: k });
            }
        }
        Ok(())
    });
    match lu {
        Ok(lu) => Ok(Some(lu)),
        Err(_) if outside && bandwidth < degree => Ok(None),
        Err(e) => Err(e),
    }
}

/// Global B-spline interpolation (Eq. 21) at fixed parameters and knots: the collocation
/// matrix `N_{i,p}(u_bar_k)` is factored once, and every data set sharing the parameters (the
/// tool tips and the tool axes of one path) is solved against it in `O(n p)`.
#[derive(Debug, Clone)]
pub struct Interpolation {
    degree: usize,
    params: Vec<f64>,
    knots: Vec<f64>,
    lu: BandedLu,
}

impl Interpolation {
    /// Centripetal parameters of `points` (Eq. 20), averaged knots (Eq. 19) and the factored
    /// collocation matrix.
    ///
    /// # Errors
    /// Fewer than `p + 1` points, a repeated consecutive point or a non-finite one, each
    /// naming the point.
    ///
    /// ```
    /// use nalgebra::Vector3;
    /// use trimule::spline::Interpolation;
    /// let points: Vec<_> = (0..6).map(|k| Vector3::new(k as f64, (k as f64).sin(), 0.0)).collect();
    /// let fit = Interpolation::centripetal(&points, 3)?;
    /// let curve = fit.fit(&points)?;
    /// assert!((curve.evaluate(fit.params()[2]) - points[2]).norm() < 1e-12);
    /// # Ok::<(), trimule::spline::SplineError>(())
    /// ```
    pub fn centripetal(points: &[Vector3<f64>], degree: usize) -> Result<Self, SplineError> {
        if points.len() < degree + 1 {
            return Err(SplineError::TooFewPoints { count: points.len(), needed: degree + 1 });
        }
        let params = centripetal_parameters(points)?;
        Self::with_params(params, degree)
    }

    /// Interpolation at given parameters with knots averaged from them (Eq. 19).
    ///
    /// # Errors
    /// [`SplineError::InvalidKnots`] for parameters that are not strictly increasing from 0
    /// to 1, and the errors of [`averaged_knots`].
    ///
    /// ```
    /// let fit = trimule::spline::Interpolation::with_params(vec![0.0, 0.3, 0.6, 1.0], 3)?;
    /// assert_eq!(fit.knots(), &[0.0, 0.0, 0.0, 0.0, 1.0, 1.0, 1.0, 1.0]);
    /// # Ok::<(), trimule::spline::SplineError>(())
    /// ```
    pub fn with_params(params: Vec<f64>, degree: usize) -> Result<Self, SplineError> {
        let knots = averaged_knots(&params, degree)?;
        if params.first() != Some(&0.0)
            || params.last() != Some(&1.0)
            || params.windows(2).any(|w| !(w[1] > w[0]))
        {
            return Err(SplineError::InvalidKnots {
                reason: "parameters must increase strictly from 0 to 1".into(),
            });
        }
        if degree > MAX_DEGREE {
            return Err(SplineError::InvalidKnots {
                reason: "the degree must be at most 7".into(),
            });
        }
        // With averaged knots, `u_bar_k` lies in span `k + 1` or `k + 2` of a cubic (`k + 1` of
        // a quadratic), so its row's non-zeros lie within `ceil(p / 2)` of the diagonal, not
        // `p`: the narrower band, unless rounding put a parameter outside it. Its elimination
        // and solution skip only products with the zeros of the wider band.
        let narrow = degree.div_ceil(2);
        let lu = match collocation(&params, &knots, degree, narrow)? {
            Some(lu) => lu,
            // The full band holds every row, or names the one it does not.
            None => collocation(&params, &knots, degree, degree)?
                .ok_or(SplineError::SingularSystem { row: 0 })?,
        };
        Ok(Self { degree, params, knots, lu })
    }

    /// The data parameters `u_bar_k`.
    ///
    /// ```
    /// let fit = trimule::spline::Interpolation::with_params(vec![0.0, 0.5, 1.0], 2)?;
    /// assert_eq!(fit.params(), &[0.0, 0.5, 1.0]);
    /// # Ok::<(), trimule::spline::SplineError>(())
    /// ```
    #[must_use]
    pub fn params(&self) -> &[f64] {
        &self.params
    }

    /// The knot vector.
    ///
    /// ```
    /// let fit = trimule::spline::Interpolation::with_params(vec![0.0, 0.5, 1.0], 2)?;
    /// assert_eq!(fit.knots().len(), 6);
    /// # Ok::<(), trimule::spline::SplineError>(())
    /// ```
    #[must_use]
    pub fn knots(&self) -> &[f64] {
        &self.knots
    }

    /// The curve through `values[k]` at `u_bar_k` (Eq. 21).
    ///
    /// # Errors
    /// [`SplineError::WrongCount`] when `values` does not have one value per parameter,
    /// [`SplineError::NonFinite`] for a non-finite value.
    ///
    /// ```
    /// use nalgebra::Vector3;
    /// let fit = trimule::spline::Interpolation::with_params(vec![0.0, 0.5, 1.0], 2)?;
    /// let c = fit.fit(&[Vector3::zeros(), Vector3::y(), Vector3::x()])?;
    /// assert!((c.evaluate(0.5) - Vector3::y()).norm() < 1e-15);
    /// # Ok::<(), trimule::spline::SplineError>(())
    /// ```
    pub fn fit(&self, values: &[Vector3<f64>]) -> Result<BSpline, SplineError> {
        BSpline::try_new(self.degree, self.knots.clone(), self.control_points(values)?)
    }

    /// [`Interpolation::fit`] of the last data set at these parameters: the knots go to the
    /// curve instead of a copy of them.
    ///
    /// # Errors
    /// As [`Interpolation::fit`].
    ///
    /// ```
    /// use nalgebra::Vector3;
    /// use trimule::spline::Interpolation;
    /// let points: Vec<_> = (0..6).map(|k| Vector3::new(k as f64, (k as f64).sin(), 0.0)).collect();
    /// let fit = Interpolation::centripetal(&points, 3)?;
    /// let copy = fit.fit(&points)?;
    /// assert_eq!(fit.into_fit(&points)?, copy);
    /// # Ok::<(), trimule::spline::SplineError>(())
    /// ```
    pub fn into_fit(self, values: &[Vector3<f64>]) -> Result<BSpline, SplineError> {
        let control_points = self.control_points(values)?;
        BSpline::try_new(self.degree, self.knots, control_points)
    }

    /// The control points through `values` (Eq. 21), the values checked.
    fn control_points(&self, values: &[Vector3<f64>]) -> Result<Vec<Vector3<f64>>, SplineError> {
        if values.len() != self.params.len() {
            return Err(SplineError::WrongCount {
                count: values.len(),
                expected: self.params.len(),
            });
        }
        if let Some(index) = values.iter().position(|q| !q.iter().all(|c| c.is_finite())) {
            return Err(SplineError::NonFinite { index });
        }
        Ok(self.lu.solve(values))
    }
}

#[cfg(test)]
mod tests {
    use nalgebra::Vector3;
    use proptest::prelude::*;

    use super::collocation;
    use crate::spline::averaged_knots;

    proptest! {
        /// The narrow band of averaged knots holds every row of quadratic and cubic
        /// collocation, and solves to the same bits as the full band of the degree.
        #[test]
        fn the_narrow_band_solves_as_the_full_one(
            steps in prop::collection::vec(1e-6f64..1.0, 4..200),
            degree in 2usize..=3,
            seed in 0.0f64..10.0,
        ) {
            let total: f64 = steps.iter().sum();
            let mut params: Vec<f64> = steps
                .iter()
                .scan(0.0, |u, s| { *u += s; Some(*u / total) })
                .collect();
            params.insert(0, 0.0);
            *params.last_mut().unwrap() = 1.0;
            prop_assume!(params.windows(2).all(|w| w[1] > w[0]));
            let knots = averaged_knots(&params, degree).unwrap();
            let narrow = collocation(&params, &knots, degree, degree.div_ceil(2)).unwrap();
            let full = collocation(&params, &knots, degree, degree).unwrap().unwrap();
            let narrow = narrow.expect("every row inside the narrow band");
            let values: Vec<Vector3<f64>> = (0..params.len())
                .map(|k| {
                    let x = seed + k as f64;
                    Vector3::new(x.sin() * 100.0, x.cos(), 1400.0 + x * 0.3)
                })
                .collect();
            let (a, b) = (narrow.solve(&values), full.solve(&values));
            for (p, q) in a.iter().zip(&b) {
                for c in 0..3 {
                    prop_assert_eq!(p[c].to_bits(), q[c].to_bits());
                }
            }
        }
    }

    /// A band narrower than the rows is reported as such (the fit then takes the full one),
    /// and a full band never is.
    #[test]
    fn a_band_too_narrow_is_reported() {
        let params: Vec<f64> = (0..=10).map(|k| f64::from(k) / 10.0).collect();
        let knots = averaged_knots(&params, 3).unwrap();
        assert!(collocation(&params, &knots, 3, 1).unwrap().is_none());
        assert!(collocation(&params, &knots, 3, 3).unwrap().is_some());
    }
}
