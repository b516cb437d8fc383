//! Arc length of a B-spline by adaptive Gauss-Legendre quadrature, and its inverse u(s).

use crate::spline::{BSpline, SplineError};

/// 8-point Gauss-Legendre nodes and weights on `[-1, 1]` (exact for polynomials of degree 15).
const GAUSS_8: [(f64, f64); 8] = [
    (-0.960_289_856_497_536_3, 0.101_228_536_290_376_3),
    (-0.796_666_477_413_626_7, 0.222_381_034_453_374_5),
    (-0.525_532_409_916_329, 0.313_706_645_877_887_3),
    (-0.183_434_642_495_649_8, 0.362_683_783_378_362),
    (0.183_434_642_495_649_8, 0.362_683_783_378_362),
    (0.525_532_409_916_329, 0.313_706_645_877_887_3),
    (0.796_666_477_413_626_7, 0.222_381_034_453_374_5),
    (0.960_289_856_497_536_3, 0.101_228_536_290_376_3),
];

/// Relative accuracy each piece of the quadrature is refined to.
const PIECE_TOLERANCE: f64 = 1e-14;
/// Absolute accuracy that also ends the refinement, mm: a femtometre per piece.
const PIECE_ABSOLUTE_MM: f64 = 1e-12;
/// Deepest halving of a knot span (a piece of 2^-24 of it); reached only at kinks of
/// `|C'|`, where the tool stops and turns back.
const MAX_DEPTH: u32 = 24;

/// The arc length `s(u)` of a curve and its inverse `u(s)`, so that a feed profile along the
/// path (mm) maps to the path parameter.
///
/// Each knot span is integrated by adaptive 8-point Gauss-Legendre quadrature of `|C'(u)|`,
/// halving pieces until two levels agree to `1e-14` relative or `1e-12` mm; the pieces' ends and cumulative lengths
/// are kept, so `s(u)` is one quadrature on a well-resolved piece and `u(s)` a safeguarded
/// Newton iteration inside one piece.
#[derive(Debug, Clone)]
pub struct ArcLength {
    derivative: BSpline,
    breaks: Vec<f64>,
    cumulative: Vec<f64>,
}

impl ArcLength {
    /// Tabulates the arc length of a curve of degree 1 or more.
    ///
    /// # Errors
    /// [`SplineError::InvalidKnots`] for a curve of degree 0.
    ///
    /// ```
    /// use nalgebra::Vector3;
    /// use trimule::motion::ArcLength;
    /// use trimule::spline::BSpline;
    /// let line = BSpline::try_new(2, vec![0.0, 0.0, 0.0, 1.0, 1.0, 1.0],
    ///     vec![Vector3::zeros(), Vector3::new(1.5, 0.0, 0.0), Vector3::new(3.0, 4.0, 0.0) * 1.0])?;
    /// let s = ArcLength::new(&line)?;
    /// assert!(s.length() > 5.0);
    /// # Ok::<(), trimule::spline::SplineError>(())
    /// ```
    pub fn new(curve: &BSpline) -> Result<Self, SplineError> {
        let derivative = curve.derivative()?;
        let speed = |u: f64| derivative.evaluate(u).norm();
        let mut knots: Vec<f64> = curve.knots().to_vec();
        knots.dedup();
        let mut breaks = vec![knots[0]];
        let mut cumulative = vec![0.0];
        for span in knots.windows(2) {
            refine(&speed, span[0], span[1], 0, &mut breaks, &mut cumulative);
        }
        Ok(Self { derivative, breaks, cumulative })
    }

    /// The curve's whole length, mm.
    ///
    /// ```
    /// # use nalgebra::Vector3; use trimule::{motion::ArcLength, spline::BSpline};
    /// let c = BSpline::try_new(2, vec![0.0, 0.0, 0.0, 1.0, 1.0, 1.0],
    ///     vec![Vector3::zeros(), Vector3::new(1.0, 0.0, 0.0), Vector3::new(2.0, 0.0, 0.0)])?;
    /// assert!((ArcLength::new(&c)?.length() - 2.0).abs() < 1e-14);
    /// # Ok::<(), trimule::spline::SplineError>(())
    /// ```
    #[must_use]
    pub fn length(&self) -> f64 {
        *self.cumulative.last().expect("at least one piece")
    }

    /// `s(u)`, mm; `u` is clamped to the curve's domain.
    ///
    /// ```
    /// # use nalgebra::Vector3; use trimule::{motion::ArcLength, spline::BSpline};
    /// let c = BSpline::try_new(2, vec![0.0, 0.0, 0.0, 1.0, 1.0, 1.0],
    ///     vec![Vector3::zeros(), Vector3::new(1.0, 0.0, 0.0), Vector3::new(2.0, 0.0, 0.0)])?;
    /// assert!((ArcLength::new(&c)?.s_at(0.25) - 0.5).abs() < 1e-14);
    /// # Ok::<(), trimule::spline::SplineError>(())
    /// ```
    #[must_use]
    pub fn s_at(&self, u: f64) -> f64 {
        let last = self.breaks.len() - 1;
        let u = u.clamp(self.breaks[0], self.breaks[last]);
        let j = (self.breaks.partition_point(|&b| b <= u)).clamp(1, last) - 1;
        self.cumulative[j] + gauss(&|x| self.speed(x), self.breaks[j], u)
    }

    /// `u(s)`: the parameter at arc length `s` (clamped to `[0, length]`), to `1e-12` mm.
    ///
    /// ```
    /// # use nalgebra::Vector3; use trimule::{motion::ArcLength, spline::BSpline};
    /// let c = BSpline::try_new(2, vec![0.0, 0.0, 0.0, 1.0, 1.0, 1.0],
    ///     vec![Vector3::zeros(), Vector3::new(1.0, 1.0, 0.0), Vector3::new(2.0, 0.0, 0.0)])?;
    /// let table = ArcLength::new(&c)?;
    /// let u = table.u_at(0.7);
    /// assert!((table.s_at(u) - 0.7).abs() < 1e-12);
    /// # Ok::<(), trimule::spline::SplineError>(())
    /// ```
    #[must_use]
    pub fn u_at(&self, s: f64) -> f64 {
        let s = s.clamp(0.0, self.length());
        let last = self.breaks.len() - 1;
        let j = (self.cumulative.partition_point(|&c| c <= s)).clamp(1, last) - 1;
        let (mut lo, mut hi) = (self.breaks[j], self.breaks[j + 1]);
        let (c0, c1) = (self.cumulative[j], self.cumulative[j + 1]);
        let mut u = if c1 > c0 { lo + (hi - lo) * (s - c0) / (c1 - c0) } else { lo };
        for _ in 0..60 {
            let residual = self.cumulative[j] + gauss(&|x| self.speed(x), self.breaks[j], u) - s;
            if residual.abs() <= 1e-12 {
                break;
            }
            if residual > 0.0 {
                hi = u;
            } else {
                lo = u;
            }
            let speed = self.speed(u);
            let newton = u - residual / speed;
            // Newton inside the bracket, bisection when it would leave it.
            u = if speed > 0.0 && newton > lo && newton < hi { newton } else { 0.5 * (lo + hi) };
        }
        u
    }

    /// `|C'(u)|`, mm per unit of `u`.
    fn speed(&self, u: f64) -> f64 {
        self.derivative.evaluate(u).norm()
    }
}

fn gauss(f: &impl Fn(f64) -> f64, a: f64, b: f64) -> f64 {
    let (mid, half) = (0.5 * (a + b), 0.5 * (b - a));
    half * GAUSS_8.iter().map(|&(x, w)| w * f(mid + half * x)).sum::<f64>()
}

fn refine(
    f: &impl Fn(f64) -> f64,
    a: f64,
    b: f64,
    depth: u32,
    breaks: &mut Vec<f64>,
    cumulative: &mut Vec<f64>,
) {
    let whole = gauss(f, a, b);
    let mid = 0.5 * (a + b);
    let halves = gauss(f, a, mid) + gauss(f, mid, b);
    let error = (whole - halves).abs();
    if depth >= MAX_DEPTH || error <= PIECE_TOLERANCE * halves.abs() + PIECE_ABSOLUTE_MM {
        breaks.push(b);
        let total = cumulative.last().copied().unwrap_or(0.0) + halves;
        cumulative.push(total);
    } else {
        refine(f, a, mid, depth + 1, breaks, cumulative);
        refine(f, mid, b, depth + 1, breaks, cumulative);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The rule integrates every polynomial of degree 15 or less exactly on [-1, 1].
    #[test]
    fn gauss_legendre_is_exact_to_degree_15() {
        for degree in 0..=15 {
            let integral = gauss(&|x: f64| x.powi(degree), -1.0, 1.0);
            let exact = if degree % 2 == 1 { 0.0 } else { 2.0 / f64::from(degree + 1) };
            assert!((integral - exact).abs() < 1e-15, "x^{degree}: {integral} vs {exact}");
        }
    }
}
