//! A clamped B-spline: De Boor evaluation, basis functions and exact derivative curves.

use nalgebra::Vector3;

use crate::spline::SplineError;

/// The highest degree supported; basis functions live in fixed-size arrays of this size + 1.
pub const MAX_DEGREE: usize = 7;

/// A B-spline curve in 3-D: `C(u) = sum_i N_{i,p}(u) Q_i` (Eq. 17) over a clamped knot vector
/// `u_0 = ... = u_p < ... < u_{n+1} = ... = u_{n+p+1}`.
#[derive(Debug, Clone, PartialEq)]
pub struct BSpline {
    degree: usize,
    knots: Vec<f64>,
    control_points: Vec<Vector3<f64>>,
}

impl BSpline {
    /// A curve from its degree, knots and control points.
    ///
    /// # Errors
    /// [`SplineError::InvalidKnots`] unless there are `n + p + 2` finite, non-decreasing knots
    /// for `n + 1 >= p + 1` control points, clamped at both ends, with `p <= MAX_DEGREE`.
    ///
    /// ```
    /// use nalgebra::Vector3;
    /// use trimule::spline::BSpline;
    /// // A quadratic Bezier arc.
    /// let c = BSpline::try_new(2, vec![0.0, 0.0, 0.0, 1.0, 1.0, 1.0],
    ///     vec![Vector3::new(0.0, 0.0, 0.0), Vector3::new(1.0, 1.0, 0.0), Vector3::new(2.0, 0.0, 0.0)])?;
    /// assert_eq!(c.evaluate(0.5), Vector3::new(1.0, 0.5, 0.0));
    /// # Ok::<(), trimule::spline::SplineError>(())
    /// ```
    pub fn try_new(
        degree: usize,
        knots: Vec<f64>,
        control_points: Vec<Vector3<f64>>,
    ) -> Result<Self, SplineError> {
        let invalid = |reason: &str| Err(SplineError::InvalidKnots { reason: reason.to_owned() });
        if degree > MAX_DEGREE {
            return invalid("the degree must be at most 7");
        }
        if control_points.len() < degree + 1 {
            return invalid("a curve of degree p needs at least p + 1 control points");
        }
        if knots.len() != control_points.len() + degree + 1 {
            return invalid("n + 1 control points of degree p need n + p + 2 knots");
        }
        if !knots.iter().all(|k| k.is_finite()) || knots.windows(2).any(|w| w[1] < w[0]) {
            return invalid("knots must be finite and non-decreasing");
        }
        let last = knots.len() - 1;
        if knots[..=degree].iter().any(|&k| k != knots[0])
            || knots[last - degree..].iter().any(|&k| k != knots[last])
            || knots[0] == knots[last]
        {
            return invalid("the knot vector must be clamped (p + 1 equal knots at each end)");
        }
        if !control_points.iter().all(|q| q.iter().all(|c| c.is_finite())) {
            return invalid("control points must be finite");
        }
        Ok(Self { degree, knots, control_points })
    }

    /// The degree `p`.
    ///
    /// ```
    /// # use nalgebra::Vector3; use trimule::spline::BSpline;
    /// let c = BSpline::try_new(1, vec![0.0, 0.0, 1.0, 1.0], vec![Vector3::zeros(), Vector3::x()])?;
    /// assert_eq!(c.degree(), 1);
    /// # Ok::<(), trimule::spline::SplineError>(())
    /// ```
    #[must_use]
    pub fn degree(&self) -> usize {
        self.degree
    }

    /// The knots `u_0 ..= u_{n+p+1}`.
    ///
    /// ```
    /// # use nalgebra::Vector3; use trimule::spline::BSpline;
    /// let c = BSpline::try_new(1, vec![0.0, 0.0, 1.0, 1.0], vec![Vector3::zeros(), Vector3::x()])?;
    /// assert_eq!(c.knots(), &[0.0, 0.0, 1.0, 1.0]);
    /// # Ok::<(), trimule::spline::SplineError>(())
    /// ```
    #[must_use]
    pub fn knots(&self) -> &[f64] {
        &self.knots
    }

    /// The control points `Q_0 ..= Q_n`.
    ///
    /// ```
    /// # use nalgebra::Vector3; use trimule::spline::BSpline;
    /// let c = BSpline::try_new(1, vec![0.0, 0.0, 1.0, 1.0], vec![Vector3::zeros(), Vector3::x()])?;
    /// assert_eq!(c.control_points().len(), 2);
    /// # Ok::<(), trimule::spline::SplineError>(())
    /// ```
    #[must_use]
    pub fn control_points(&self) -> &[Vector3<f64>] {
        &self.control_points
    }

    /// The same knots with other control points (as many as before).
    ///
    /// # Panics
    /// When the number of control points changes.
    ///
    /// ```
    /// # use nalgebra::Vector3; use trimule::spline::BSpline;
    /// let c = BSpline::try_new(1, vec![0.0, 0.0, 1.0, 1.0], vec![Vector3::zeros(), Vector3::x()])?;
    /// let d = c.with_control_points(vec![Vector3::zeros(), Vector3::y()]);
    /// assert_eq!(d.evaluate(1.0), Vector3::y());
    /// # Ok::<(), trimule::spline::SplineError>(())
    /// ```
    #[must_use]
    pub fn with_control_points(&self, control_points: Vec<Vector3<f64>>) -> Self {
        assert_eq!(control_points.len(), self.control_points.len(), "control point count changed");
        Self { degree: self.degree, knots: self.knots.clone(), control_points }
    }

    /// The parameter domain `[u_p, u_{n+1}]`.
    ///
    /// ```
    /// # use nalgebra::Vector3; use trimule::spline::BSpline;
    /// let c = BSpline::try_new(1, vec![0.0, 0.0, 2.0, 2.0], vec![Vector3::zeros(), Vector3::x()])?;
    /// assert_eq!(c.domain(), (0.0, 2.0));
    /// # Ok::<(), trimule::spline::SplineError>(())
    /// ```
    #[must_use]
    pub fn domain(&self) -> (f64, f64) {
        (self.knots[self.degree], self.knots[self.control_points.len()])
    }

    /// The knot span index `i` with `u_i <= u < u_{i+1}`, `p <= i <= n`; the end of the domain
    /// belongs to the last span, values outside the domain to the first or last.
    ///
    /// ```
    /// # use nalgebra::Vector3; use trimule::spline::BSpline;
    /// let c = BSpline::try_new(1, vec![0.0, 0.0, 0.5, 1.0, 1.0],
    ///     vec![Vector3::zeros(), Vector3::x(), Vector3::y()])?;
    /// assert_eq!((c.find_span(0.2), c.find_span(0.5), c.find_span(1.0)), (1, 2, 2));
    /// # Ok::<(), trimule::spline::SplineError>(())
    /// ```
    #[must_use]
    pub fn find_span(&self, u: f64) -> usize {
        let n = self.control_points.len() - 1;
        let p = self.degree;
        if u >= self.knots[n + 1] {
            return n;
        }
        if u <= self.knots[p] {
            return p;
        }
        // The last index in p..=n whose knot is <= u.
        p + self.knots[p + 1..=n].partition_point(|&k| k <= u)
    }

    /// The `p + 1` basis functions `N_{span-p,p}(u) ..= N_{span,p}(u)` that are non-zero in a
    /// span, by the triangular form of the Cox-de Boor recurrence (Eq. 18).
    ///
    /// ```
    /// # use nalgebra::Vector3; use trimule::spline::BSpline;
    /// let c = BSpline::try_new(2, vec![0.0, 0.0, 0.0, 1.0, 1.0, 1.0], vec![Vector3::zeros(); 3])?;
    /// let n = c.basis_functions(c.find_span(0.5), 0.5);
    /// assert_eq!(&n[..3], &[0.25, 0.5, 0.25]);
    /// # Ok::<(), trimule::spline::SplineError>(())
    /// ```
    #[must_use]
    pub fn basis_functions(&self, span: usize, u: f64) -> [f64; MAX_DEGREE + 1] {
        basis_functions(&self.knots, self.degree, span, u)
    }

    /// The point `C(u)` (Eq. 17).
    ///
    /// ```
    /// # use nalgebra::Vector3; use trimule::spline::BSpline;
    /// let c = BSpline::try_new(1, vec![0.0, 0.0, 1.0, 1.0], vec![Vector3::zeros(), Vector3::x()])?;
    /// assert_eq!(c.evaluate(0.25), Vector3::new(0.25, 0.0, 0.0));
    /// # Ok::<(), trimule::spline::SplineError>(())
    /// ```
    #[must_use]
    pub fn evaluate(&self, u: f64) -> Vector3<f64> {
        let span = self.find_span(u);
        self.combine(span, &self.basis_functions(span, u))
    }

    /// `sum N_{i,p} Q_i` over a span's basis functions: two curves on the same knots (a tool
    /// path's tips and axes) share one [`BSpline::find_span`] and one
    /// [`BSpline::basis_functions`].
    ///
    /// ```
    /// # use nalgebra::Vector3; use trimule::spline::BSpline;
    /// let c = BSpline::try_new(1, vec![0.0, 0.0, 1.0, 1.0], vec![Vector3::zeros(), Vector3::x()])?;
    /// let span = c.find_span(0.25);
    /// assert_eq!(c.combine(span, &c.basis_functions(span, 0.25)), c.evaluate(0.25));
    /// # Ok::<(), trimule::spline::SplineError>(())
    /// ```
    #[must_use]
    pub fn combine(&self, span: usize, basis: &[f64; MAX_DEGREE + 1]) -> Vector3<f64> {
        let first = span - self.degree;
        let mut point = Vector3::zeros();
        for (r, q) in self.control_points[first..=span].iter().enumerate() {
            point += basis[r] * q;
        }
        point
    }

    /// The derivative curve `C'(u)`, a B-spline of degree `p - 1` on the same knots without
    /// their first and last, with control points `p (Q_{i+1} - Q_i) / (u_{i+p+1} - u_{i+1})`.
    ///
    /// # Errors
    /// [`SplineError::InvalidKnots`] for a curve of degree 0.
    ///
    /// ```
    /// # use nalgebra::Vector3; use trimule::spline::BSpline;
    /// let c = BSpline::try_new(2, vec![0.0, 0.0, 0.0, 1.0, 1.0, 1.0],
    ///     vec![Vector3::zeros(), Vector3::new(1.0, 1.0, 0.0), Vector3::new(2.0, 0.0, 0.0)])?;
    /// assert_eq!(c.derivative()?.evaluate(0.5), Vector3::new(2.0, 0.0, 0.0));
    /// # Ok::<(), trimule::spline::SplineError>(())
    /// ```
    pub fn derivative(&self) -> Result<Self, SplineError> {
        let p = self.degree;
        if p == 0 {
            return Err(SplineError::InvalidKnots {
                reason: "a piecewise constant curve has no derivative curve".into(),
            });
        }
        #[allow(clippy::cast_precision_loss)]
        let pf = p as f64;
        let control_points = self
            .control_points
            .windows(2)
            .enumerate()
            .map(|(i, q)| {
                let du = self.knots[i + p + 1] - self.knots[i + 1];
                if du > 0.0 { (q[1] - q[0]) * (pf / du) } else { Vector3::zeros() }
            })
            .collect();
        Ok(Self {
            degree: p - 1,
            knots: self.knots[1..self.knots.len() - 1].to_vec(),
            control_points,
        })
    }
}

/// The `p + 1` non-zero basis functions of degree `p` on `knots` in `span` at `u` (Eq. 18),
/// without a curve: what interpolation needs before it has control points.
#[inline]
pub(crate) fn basis_functions(
    knots: &[f64],
    p: usize,
    span: usize,
    u: f64,
) -> [f64; MAX_DEGREE + 1] {
    // The degrees of the paths get the recurrence with a constant degree, unrolled by the
    // compiler: the same operations in the same order, so the same bits.
    match p {
        1 => cox_de_boor(knots, 1, span, u).0,
        2 => cox_de_boor(knots, 2, span, u).0,
        3 => cox_de_boor(knots, 3, span, u).0,
        _ => cox_de_boor(knots, p, span, u).0,
    }
}

/// The basis functions of degree 3 and of degree 2 in `span` at `u`, from one recurrence: the
/// degree-2 ones are those of the derivative of a cubic on these knots (its knots are these
/// less the first and last, its span `span - 1`), the same bits as evaluating them apart.
pub(crate) fn cubic_and_quadratic_basis(
    knots: &[f64],
    span: usize,
    u: f64,
) -> ([f64; MAX_DEGREE + 1], [f64; MAX_DEGREE + 1]) {
    cox_de_boor(knots, 3, span, u)
}

/// The triangular Cox-de Boor recurrence of [`basis_functions`]: the functions of degree `p`,
/// and of degree `p - 1` on the way (all zero for `p = 0`).
#[inline(always)]
fn cox_de_boor(
    knots: &[f64],
    p: usize,
    span: usize,
    u: f64,
) -> ([f64; MAX_DEGREE + 1], [f64; MAX_DEGREE + 1]) {
    let k = knots;
    let mut n = [0.0; MAX_DEGREE + 1];
    let mut lower = [0.0; MAX_DEGREE + 1];
    let mut left = [0.0; MAX_DEGREE + 1];
    let mut right = [0.0; MAX_DEGREE + 1];
    n[0] = 1.0;
    for j in 1..=p {
        if j == p {
            lower = n;
        }
        left[j] = u - k[span + 1 - j];
        right[j] = k[span + j] - u;
        let mut saved = 0.0;
        for r in 0..j {
            let temp = n[r] / (right[r + 1] + left[j - r]);
            n[r] = saved + right[r + 1] * temp;
            saved = left[j - r] * temp;
        }
        n[j] = saved;
    }
    (n, lower)
}

/// The knot span of `u` on a clamped `knots` of degree `p` with `n + 1` control points, found
/// by walking forward from `from` (a span at or before the answer): for parameters visited in
/// increasing order the walk costs `O(1)` per parameter instead of a binary search. The same
/// span as [`BSpline::find_span`].
pub(crate) fn span_from(knots: &[f64], p: usize, n: usize, u: f64, from: usize) -> usize {
    if u >= knots[n + 1] {
        return n;
    }
    let mut span = from.max(p);
    while span < n && knots[span + 1] <= u {
        span += 1;
    }
    span
}

#[cfg(test)]
mod tests {
    use nalgebra::Vector3;
    use proptest::prelude::*;

    use super::{BSpline, cubic_and_quadratic_basis};

    proptest! {
        /// One recurrence gives a cubic's basis and its derivative's, to the bit.
        #[test]
        fn the_quadratic_row_is_the_derivatives_basis(
            steps in prop::collection::vec(1e-3f64..1.0, 1..12),
            t in 0.0f64..1.0,
        ) {
            let total: f64 = steps.iter().sum();
            let mut knots = vec![0.0; 4];
            knots.extend(steps.iter().scan(0.0, |u, s| { *u += s; Some(*u / total) }));
            knots.pop();
            knots.extend([1.0; 4]);
            let n = knots.len() - 4;
            let points: Vec<Vector3<f64>> = (0..n).map(|k| Vector3::new(k as f64, 1.0, 0.0)).collect();
            let cubic = BSpline::try_new(3, knots, points).unwrap();
            let rate = cubic.derivative().unwrap();
            let span = cubic.find_span(t);
            let (basis, lower) = cubic_and_quadratic_basis(cubic.knots(), span, t);
            let (a, b) = (cubic.basis_functions(span, t), rate.basis_functions(span - 1, t));
            prop_assert_eq!(basis.map(f64::to_bits), a.map(f64::to_bits));
            prop_assert_eq!(lower[..3].iter().map(|v| v.to_bits()).collect::<Vec<_>>(), b[..3].iter().map(|v| v.to_bits()).collect::<Vec<_>>());
        }
    }
}
