//! Arc length of a B-spline by adaptive Gauss-Legendre quadrature, and its inverse u(s),
//! tabulated once so that each u(s) is a table look-up and one cubic.

use crate::spline::{BSpline, PowerSpan, SplineError};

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
/// How far the cubic of `u(s)` on a piece may be from the curve's arc length, mm.
const INVERSE_TOLERANCE_MM: f64 = 1e-8;
/// Deepest halving of a quadrature piece for the cubic of `u(s)`; a piece that still misses
/// [`INVERSE_TOLERANCE_MM`] (where `|C'|` vanishes) is solved by Newton's method instead.
const MAX_INVERSE_DEPTH: u32 = 12;

/// The arc length `s(u)` of a curve and its inverse `u(s)`, so that a feed profile along the
/// path (mm) maps to the path parameter.
///
/// Each knot span is integrated by adaptive 8-point Gauss-Legendre quadrature of `|C'(u)|`,
/// halving pieces until two levels agree to `1e-14` relative or `1e-12` mm; the pieces' ends,
/// cumulative lengths and `|C'|` there are kept. On each piece `u(s)` is the cubic Hermite
/// interpolant of its ends (slopes `1 / |C'|`), the piece halved until the cubic is within
/// `1e-8` mm of the arc length at its middle: `u(s)` is then a look-up in a table of
/// evenly spaced buckets and one cubic. A piece where that fails (`|C'|` vanishes at a stop
/// and turn) is solved by Newton's method safeguarded by bisection. `s(u)` is one quadrature
/// on a well-resolved piece.
#[derive(Debug, Clone)]
pub struct ArcLength {
    derivative: BSpline,
    breaks: Vec<f64>,
    cumulative: Vec<f64>,
    /// `1 / |C'(u)|` at each break: `du/ds`.
    slopes: Vec<f64>,
    /// Whether each piece's cubic holds the tolerance.
    cubic: Vec<bool>,
    /// For bucket `b` of `buckets.len()` even buckets of `[0, length]`, the piece its start
    /// lies in.
    buckets: Vec<usize>,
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
        let mut knots: Vec<f64> = curve.knots().to_vec();
        knots.dedup();
        let mut breaks = vec![knots[0]];
        let mut cumulative = vec![0.0];
        let mut table = InverseTable {
            breaks: vec![knots[0]],
            cumulative: vec![0.0],
            slopes: vec![1.0 / derivative.evaluate(knots[0]).norm()],
            cubic: Vec::new(),
        };
        for span in knots.windows(2) {
            // Every evaluation of this span's quadrature and inverse lies in it: one
            // polynomial serves them all.
            let poly = PowerSpan::new(&derivative, derivative.find_span(0.5 * (span[0] + span[1])));
            let speed = |u: f64| poly.evaluate(u).norm();
            let first = breaks.len() - 1;
            refine(
                &speed,
                span[0],
                span[1],
                gauss(&speed, span[0], span[1]),
                0,
                &mut breaks,
                &mut cumulative,
            );
            // The cubic of u(s) on every piece, the piece halved until it holds.
            for j in first..breaks.len() - 1 {
                let length = cumulative[j + 1] - cumulative[j];
                table.add_piece(&speed, breaks[j], breaks[j + 1], length, 0);
            }
        }
        let InverseTable { breaks, cumulative, slopes, cubic } = table;
        let length = cumulative[cumulative.len() - 1];
        let pieces = breaks.len() - 1;
        // The buckets' starts increase, and the cumulative lengths do not decrease: the count
        // of lengths at or before each start (a partition point) is walked forward.
        let mut at_or_before = 0;
        #[allow(clippy::cast_precision_loss)]
        let buckets = (0..pieces)
            .map(|b| {
                let s = length * b as f64 / pieces as f64;
                while at_or_before < cumulative.len() && cumulative[at_or_before] <= s {
                    at_or_before += 1;
                }
                at_or_before.clamp(1, pieces) - 1
            })
            .collect();
        Ok(Self { derivative, breaks, cumulative, slopes, cubic, buckets })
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

    /// `u(s)`: the parameter at arc length `s` (clamped to `[0, length]`), to `1e-8` mm (the
    /// table's cubic; `1e-12` mm by Newton's method on a piece where the cubic fails).
    ///
    /// ```
    /// # use nalgebra::Vector3; use trimule::{motion::ArcLength, spline::BSpline};
    /// let c = BSpline::try_new(2, vec![0.0, 0.0, 0.0, 1.0, 1.0, 1.0],
    ///     vec![Vector3::zeros(), Vector3::new(1.0, 1.0, 0.0), Vector3::new(2.0, 0.0, 0.0)])?;
    /// let table = ArcLength::new(&c)?;
    /// let u = table.u_at(0.7);
    /// assert!((table.s_at(u) - 0.7).abs() < 1e-8);
    /// # Ok::<(), trimule::spline::SplineError>(())
    /// ```
    #[must_use]
    pub fn u_at(&self, s: f64) -> f64 {
        let length = self.length();
        let s = s.clamp(0.0, length);
        let last = self.breaks.len() - 1;
        #[allow(
            clippy::cast_possible_truncation,
            clippy::cast_sign_loss,
            clippy::cast_precision_loss
        )]
        let bucket = if length > 0.0 {
            ((s / length * self.buckets.len() as f64) as usize).min(self.buckets.len() - 1)
        } else {
            0
        };
        let mut j = self.buckets[bucket];
        while j + 1 < last && self.cumulative[j + 1] <= s {
            j += 1;
        }
        let (c0, c1) = (self.cumulative[j], self.cumulative[j + 1]);
        let (u0, u1) = (self.breaks[j], self.breaks[j + 1]);
        let guess = hermite(c0, c1, u0, u1, self.slopes[j], self.slopes[j + 1], s);
        if self.cubic[j] {
            return guess;
        }
        let (mut lo, mut hi) = (u0, u1);
        let mut u = if guess > lo && guess < hi { guess } else { 0.5 * (lo + hi) };
        for _ in 0..60 {
            let residual = c0 + gauss(&|x| self.speed(x), u0, u) - s;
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

/// The pieces of the inverse `u(s)` as they are built.
struct InverseTable {
    breaks: Vec<f64>,
    cumulative: Vec<f64>,
    slopes: Vec<f64>,
    cubic: Vec<bool>,
}

impl InverseTable {
    /// Adds the piece `[a, b]` of arc length `length`, halved while its cubic misses the
    /// tolerance at its middle, where the error of a cubic Hermite interpolant peaks.
    fn add_piece(&mut self, speed: &impl Fn(f64) -> f64, a: f64, b: f64, length: f64, depth: u32) {
        let s0 = self.cumulative[self.cumulative.len() - 1];
        let slope_a = self.slopes[self.slopes.len() - 1];
        let slope_b = 1.0 / speed(b);
        let holds = slope_a.is_finite() && slope_b.is_finite() && {
            let s = s0 + 0.5 * length;
            let u = hermite(s0, s0 + length, a, b, slope_a, slope_b, s);
            (a..=b).contains(&u) && (s0 + gauss(speed, a, u) - s).abs() <= INVERSE_TOLERANCE_MM
        };
        if holds || depth >= MAX_INVERSE_DEPTH {
            self.breaks.push(b);
            self.cumulative.push(s0 + length);
            self.slopes.push(slope_b);
            self.cubic.push(holds);
        } else {
            let mid = 0.5 * (a + b);
            let first = gauss(speed, a, mid);
            let second = gauss(speed, mid, b);
            // The halves keep the piece's length: the quadrature's own error is below the
            // tolerance, and the table's lengths stay those of the pieces refined above.
            let scale = if first + second > 0.0 { length / (first + second) } else { 0.5 };
            self.add_piece(speed, a, mid, first * scale, depth + 1);
            self.add_piece(speed, mid, b, second * scale, depth + 1);
        }
    }
}

/// The cubic Hermite interpolant of `u(s)` on `[s0, s1]`, from its ends and slopes.
fn hermite(s0: f64, s1: f64, u0: f64, u1: f64, slope0: f64, slope1: f64, s: f64) -> f64 {
    let h = s1 - s0;
    if !(h > 0.0) {
        return u0;
    }
    let t = ((s - s0) / h).clamp(0.0, 1.0);
    let (t2, t3) = (t * t, t * t * t);
    let m0 = if slope0.is_finite() { slope0 * h } else { u1 - u0 };
    let m1 = if slope1.is_finite() { slope1 * h } else { u1 - u0 };
    (2.0 * t3 - 3.0 * t2 + 1.0) * u0
        + (t3 - 2.0 * t2 + t) * m0
        + (-2.0 * t3 + 3.0 * t2) * u1
        + (t3 - t2) * m1
}

fn gauss(f: &impl Fn(f64) -> f64, a: f64, b: f64) -> f64 {
    let (mid, half) = (0.5 * (a + b), 0.5 * (b - a));
    half * GAUSS_8.iter().map(|&(x, w)| w * f(mid + half * x)).sum::<f64>()
}

/// Adaptive quadrature of `f` on `[a, b]`, whose one-piece rule gave `whole`: the halves are
/// compared with it and, where they disagree, refined with their own rules handed down.
fn refine(
    f: &impl Fn(f64) -> f64,
    a: f64,
    b: f64,
    whole: f64,
    depth: u32,
    breaks: &mut Vec<f64>,
    cumulative: &mut Vec<f64>,
) {
    let mid = 0.5 * (a + b);
    let (first, second) = (gauss(f, a, mid), gauss(f, mid, b));
    let halves = first + second;
    let error = (whole - halves).abs();
    if depth >= MAX_DEPTH || error <= PIECE_TOLERANCE * halves.abs() + PIECE_ABSOLUTE_MM {
        breaks.push(b);
        let total = cumulative.last().copied().unwrap_or(0.0) + halves;
        cumulative.push(total);
    } else {
        refine(f, a, mid, first, depth + 1, breaks, cumulative);
        refine(f, mid, b, second, depth + 1, breaks, cumulative);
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
