//! One knot span of a B-spline as a polynomial in power form, for evaluating it many times
//! inside that span (the arc-length quadrature): Horner's rule instead of a span search and the
//! Cox-de Boor recurrence at every point.

use nalgebra::Vector3;

use crate::spline::{BSpline, MAX_DEGREE};

/// `C(u) = sum_k c_k t^k` with `t = (u - a) / (b - a)` on one knot span `[a, b]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PowerSpan {
    start: f64,
    inverse_width: f64,
    degree: usize,
    coefficients: [Vector3<f64>; MAX_DEGREE + 1],
}

impl PowerSpan {
    /// The polynomial of `curve` on its knot span `span` (`knots[span] <= u < knots[span + 1]`,
    /// as [`BSpline::find_span`] numbers them), interpolated exactly at `p + 1` evenly spaced
    /// parameters of the span by Newton's divided differences. A span of zero width is the
    /// constant curve point there.
    ///
    /// ```
    /// use nalgebra::Vector3;
    /// use trimule::spline::{BSpline, PowerSpan};
    /// let c = BSpline::try_new(3, vec![0.0, 0.0, 0.0, 0.0, 0.4, 1.0, 1.0, 1.0, 1.0],
    ///     vec![Vector3::zeros(), Vector3::x(), Vector3::new(1.0, 2.0, 0.0), Vector3::y(), Vector3::z()])?;
    /// let span = c.find_span(0.7);
    /// let poly = PowerSpan::new(&c, span);
    /// assert!((poly.evaluate(0.7) - c.evaluate(0.7)).norm() < 1e-14);
    /// # Ok::<(), trimule::spline::SplineError>(())
    /// ```
    #[must_use]
    pub fn new(curve: &BSpline, span: usize) -> Self {
        let (a, b) = (curve.knots()[span], curve.knots()[span + 1]);
        let p = curve.degree();
        let at = |u: f64| curve.combine(span, &curve.basis_functions(span, u));
        let mut coefficients = [Vector3::zeros(); MAX_DEGREE + 1];
        if !(b > a) || p == 0 {
            coefficients[0] = at(a);
            return Self { start: a, inverse_width: 0.0, degree: 0, coefficients };
        }
        #[allow(clippy::cast_precision_loss)]
        let node = |i: usize| i as f64 / p as f64;
        // Divided differences in t, in place: d[k] = f[t_0, ..., t_k].
        let mut d = [Vector3::zeros(); MAX_DEGREE + 1];
        for (i, v) in d.iter_mut().enumerate().take(p + 1) {
            *v = at(a + (b - a) * node(i));
        }
        for k in 1..=p {
            for i in (k..=p).rev() {
                d[i] = (d[i] - d[i - 1]) / (node(i) - node(i - k));
            }
        }
        // Newton's form to powers of t: c <- c (t - t_k) + d[k], from the highest k down.
        coefficients[0] = d[p];
        for k in (0..p).rev() {
            let t_k = node(k);
            for j in (1..=p - k).rev() {
                coefficients[j] = coefficients[j - 1] - coefficients[j] * t_k;
            }
            coefficients[0] = d[k] - coefficients[0] * t_k;
        }
        Self { start: a, inverse_width: 1.0 / (b - a), degree: p, coefficients }
    }

    /// The curve point `C(u)` of Eq. 17 by Horner's rule; meant for `u` in the span (outside
    /// it, the span's polynomial continued).
    ///
    /// ```
    /// use nalgebra::Vector3;
    /// use trimule::spline::{BSpline, PowerSpan};
    /// let line = BSpline::try_new(1, vec![0.0, 0.0, 2.0, 2.0], vec![Vector3::zeros(), Vector3::x()])?;
    /// assert_eq!(PowerSpan::new(&line, 1).evaluate(0.5), Vector3::new(0.25, 0.0, 0.0));
    /// # Ok::<(), trimule::spline::SplineError>(())
    /// ```
    #[must_use]
    pub fn evaluate(&self, u: f64) -> Vector3<f64> {
        let t = (u - self.start) * self.inverse_width;
        let mut value = self.coefficients[self.degree];
        for c in self.coefficients[..self.degree].iter().rev() {
            value = value * t + c;
        }
        value
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every degree the crate allows, on uneven knots: the power form agrees with de Boor's
    /// evaluation across each span to rounding.
    #[test]
    fn power_form_matches_the_b_spline_on_every_span_and_degree() {
        for p in 0..=MAX_DEGREE {
            let n = p + 4;
            let mut knots = vec![0.0; p + 1];
            knots.extend((1..n - p).map(|i| (i as f64).powf(1.3)));
            let end = ((n - p) as f64).powf(1.3);
            knots.extend(vec![end; p + 1]);
            let points: Vec<Vector3<f64>> = (0..n)
                .map(|i| {
                    let x = i as f64;
                    Vector3::new(x.sin() * 10.0, (0.7 * x).cos() * 5.0, x * x * 0.1)
                })
                .collect();
            let curve = BSpline::try_new(p, knots.clone(), points).unwrap();
            for span in p..n {
                let (a, b) = (knots[span], knots[span + 1]);
                let poly = PowerSpan::new(&curve, span);
                for k in 0..=20 {
                    let u = a + (b - a) * f64::from(k) / 20.0;
                    let exact = curve.combine(span, &curve.basis_functions(span, u));
                    let error = (poly.evaluate(u) - exact).norm();
                    assert!(
                        error <= 1e-12 * (1.0 + exact.norm()),
                        "p {p} span {span} u {u}: {error}"
                    );
                }
            }
        }
    }
}
