//! The programmed path: what the CAM system programmed, piece by piece (straight lines between
//! CL points, circular arcs, NURBS curves), against which the fitted splines and the planned motion are
//! measured.

use std::f64::consts::TAU;
use std::ops::Range;

use nalgebra::{Unit, Vector3, Vector4};

use crate::path::PathError;
use crate::robot::{Pose, cone_angle};

/// One piece of a programmed path, in {R0}, from `start` to `end` over `t in [0, 1]`.
///
/// The tool axis turns along every piece as a five-axis controller turns it: by spherical
/// linear interpolation (slerp) of the two end axes, at a rate proportional to `t`; the axis
/// is the same in the part frame and in {R0} (the placement is a rotation), so this is the
/// slerp of the CAM axes.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub enum Piece {
    /// A straight line between two CL points (`GOTO` to `GOTO`), the tip moving uniformly.
    Line {
        /// Where it starts.
        start: Pose,
        /// Where it ends.
        end: Pose,
    },
    /// A circular arc (`CIRCLE` then `GOTO`): the tip turns by `sweep` counter-clockwise about
    /// `normal` through `center`, uniformly in angle; a change of radius or of height along
    /// `normal` between the ends (a helix, or rounding) is spread linearly.
    Arc {
        /// Where it starts.
        start: Pose,
        /// Where it ends.
        end: Pose,
        /// A point on the arc's axis, mm.
        center: Vector3<f64>,
        /// The arc's axis, oriented so that the tool turns counter-clockwise about it.
        normal: Unit<Vector3<f64>>,
        /// The angle turned, rad, in `(0, 2 pi]`.
        sweep: f64,
    },
    /// A stretch of a `NURBS` curve between two of the points it was sampled into, within one
    /// knot span: a rational cubic Bezier curve over `t`.
    Curve {
        /// Where it starts.
        start: Pose,
        /// Where it ends.
        end: Pose,
        /// The Bezier control points in homogeneous form `(w x, w y, w z, w)`, mm, in {R0}.
        control: [Vector4<f64>; 4],
    },
}

/// Closer than this, an arc's end point lies on its axis and names no angle, mm.
const MIN_ARC_RADIUS_MM: f64 = 1e-9;

impl Piece {
    /// The arc from `start` to `end` counter-clockwise about `normal` through `center`; an
    /// end on the start is a full turn.
    ///
    /// # Errors
    /// [`PathError::InvalidSettings`] when an end lies on the arc's axis or the end axes are
    /// opposite (no slerp between them).
    ///
    /// ```
    /// use nalgebra::{Unit, Vector3};
    /// use trimule::Pose;
    /// use trimule::path::Piece;
    /// let (a, b) = (Pose::new(Vector3::new(10.0, 0.0, 0.0), Vector3::z()), Pose::new(Vector3::new(0.0, 10.0, 0.0), Vector3::z()));
    /// let quarter = Piece::arc(a, b, Vector3::zeros(), Unit::new_normalize(Vector3::z()))?;
    /// assert!((quarter.length() - 5.0 * std::f64::consts::PI).abs() < 1e-12);
    /// assert!((quarter.pose_at(0.5).tip() - Vector3::new(1.0, 1.0, 0.0) * 50f64.sqrt()).norm() < 1e-12);
    /// # Ok::<(), trimule::path::PathError>(())
    /// ```
    pub fn arc(
        start: Pose,
        end: Pose,
        center: Vector3<f64>,
        normal: Unit<Vector3<f64>>,
    ) -> Result<Self, PathError> {
        let (e_u, e_v, _) = arc_frame(&start.tip(), &center, &normal)?;
        let (_, _, r1) = arc_frame(&end.tip(), &center, &normal)?;
        let radial = end.tip() - center;
        let phi = radial.dot(&e_v).atan2(radial.dot(&e_u)).rem_euclid(TAU);
        // An end within 1e-9 mm of the start (by the angle) closes a full turn.
        let sweep = if phi * r1 < 1e-9 || (TAU - phi) * r1 < 1e-9 { TAU } else { phi };
        Self::check_axes(&start, &end)?;
        Ok(Self::Arc { start, end, center, normal, sweep })
    }

    /// The stretch of a curve from `start` to `end` given as a rational cubic Bezier curve
    /// (`control` in homogeneous form, as [`crate::formats::Nurbs::bezier`] gives it, moved
    /// to {R0}).
    ///
    /// # Errors
    /// [`PathError::InvalidSettings`] when a weight is not positive, the curve's ends are not
    /// the poses' tips (within 1e-6 mm), or the end axes are opposite.
    ///
    /// ```
    /// use nalgebra::{Vector3, Vector4};
    /// use trimule::Pose;
    /// use trimule::path::Piece;
    /// // A quarter circle of radius 10: the conic's weights (1, sqrt(1/2), 1) raised to degree 3.
    /// let (a, b) = (Pose::new(Vector3::new(10.0, 0.0, 0.0), Vector3::z()), Pose::new(Vector3::new(0.0, 10.0, 0.0), Vector3::z()));
    /// let w = std::f64::consts::FRAC_1_SQRT_2;
    /// let c = (1.0 + 2.0 * w) / 3.0;
    /// let p1 = (Vector3::new(10.0, 0.0, 0.0) + Vector3::new(10.0, 10.0, 0.0) * 2.0 * w) / (3.0 * c);
    /// let p2 = (Vector3::new(0.0, 10.0, 0.0) + Vector3::new(10.0, 10.0, 0.0) * 2.0 * w) / (3.0 * c);
    /// let control = [
    ///     Vector4::new(10.0, 0.0, 0.0, 1.0),
    ///     (p1 * c).push(c),
    ///     (p2 * c).push(c),
    ///     Vector4::new(0.0, 10.0, 0.0, 1.0),
    /// ];
    /// let quarter = Piece::curve(a, b, control)?;
    /// assert!((quarter.tip_at(0.3).norm() - 10.0).abs() < 1e-12);
    /// assert!((quarter.length() - 5.0 * std::f64::consts::PI).abs() < 1e-7); // Simpson, 64 intervals
    /// assert!((quarter.nearest(&Vector3::new(20.0, 20.0, 0.0)).1 - (800f64.sqrt() - 10.0)).abs() < 1e-9);
    /// # Ok::<(), trimule::path::PathError>(())
    /// ```
    pub fn curve(start: Pose, end: Pose, control: [Vector4<f64>; 4]) -> Result<Self, PathError> {
        if !control.iter().all(|h| h.w.is_finite() && h.w > 0.0) {
            return Err(PathError::InvalidSettings {
                reason: "a curve's weights must be finite and positive".into(),
            });
        }
        let piece = Self::Curve { start, end, control };
        for (t, pose) in [(0.0, start), (1.0, end)] {
            let gap = (piece.tip_at(t) - pose.tip()).norm();
            if !(gap <= JOIN_TOLERANCE_MM) {
                return Err(PathError::InvalidSettings {
                    reason: format!(
                        "a curve passes {gap:.3e} mm from its CL point at {:?}",
                        pose.tip()
                    ),
                });
            }
        }
        Self::check_axes(&start, &end)?;
        Ok(piece)
    }

    /// The straight line from `start` to `end`.
    ///
    /// # Errors
    /// [`PathError::InvalidSettings`] when the end axes are opposite.
    ///
    /// ```
    /// use nalgebra::Vector3;
    /// use trimule::Pose;
    /// use trimule::path::Piece;
    /// let a = Pose::new(Vector3::zeros(), Vector3::z());
    /// let b = Pose::new(Vector3::new(3.0, 4.0, 0.0), Vector3::x());
    /// let line = Piece::line(a, b)?;
    /// assert_eq!(line.length(), 5.0);
    /// let mid = line.pose_at(0.5);
    /// assert!((mid.axis().x - std::f64::consts::FRAC_PI_4.sin()).abs() < 1e-15); // slerp
    /// # Ok::<(), trimule::path::PathError>(())
    /// ```
    pub fn line(start: Pose, end: Pose) -> Result<Self, PathError> {
        Self::check_axes(&start, &end)?;
        Ok(Self::Line { start, end })
    }

    fn check_axes(start: &Pose, end: &Pose) -> Result<(), PathError> {
        // Axes at most a right angle apart need no angle (`cone_angle` is at most pi / 2 there).
        if start.axis().dot(&end.axis()) >= 0.0 {
            return Ok(());
        }
        if cone_angle(&start.axis(), &end.axis()) > std::f64::consts::PI - 1e-9 {
            return Err(PathError::InvalidSettings {
                reason: format!(
                    "the tool axis turns through 180 degrees between the CL points at {:?} and {:?}",
                    start.tip(),
                    end.tip()
                ),
            });
        }
        Ok(())
    }

    /// Where the piece starts.
    #[must_use]
    pub fn start(&self) -> Pose {
        match self {
            Self::Line { start, .. } | Self::Arc { start, .. } | Self::Curve { start, .. } => {
                *start
            }
        }
    }

    /// Where the piece ends.
    #[must_use]
    pub fn end(&self) -> Pose {
        match self {
            Self::Line { end, .. } | Self::Arc { end, .. } | Self::Curve { end, .. } => *end,
        }
    }

    /// The programmed tool axis at `t`: the slerp of the end axes.
    #[must_use]
    pub fn axis_at(&self, t: f64) -> Unit<Vector3<f64>> {
        let (a, b) = (self.start().axis(), self.end().axis());
        a.try_slerp(&b, t, 1e-12).unwrap_or(a)
    }

    /// The tool tip at `t`, mm.
    #[must_use]
    pub fn tip_at(&self, t: f64) -> Vector3<f64> {
        match self {
            Self::Line { start, end } => start.tip() + (end.tip() - start.tip()) * t,
            Self::Arc { start, end, center, normal, sweep } => {
                let g = ArcGeometry::new(start, end, center, normal, *sweep);
                g.point(t)
            }
            Self::Curve { control, .. } => {
                let h = bezier(control, t);
                h.xyz() / h.w
            }
        }
    }

    /// The programmed pose at `t in [0, 1]`.
    #[must_use]
    pub fn pose_at(&self, t: f64) -> Pose {
        Pose::from_unit(self.tip_at(t), self.axis_at(t))
    }

    /// The length of the tip's path, mm.
    #[must_use]
    pub fn length(&self) -> f64 {
        match self {
            Self::Line { start, end } => (end.tip() - start.tip()).norm(),
            Self::Arc { start, end, center, normal, sweep } => {
                ArcGeometry::new(start, end, center, normal, *sweep).length()
            }
            Self::Curve { control, .. } => simpson(|t| curve_speed(control, t)),
        }
    }

    /// The `t` of the point of the piece nearest `p`, and its distance, mm.
    #[must_use]
    pub fn nearest(&self, p: &Vector3<f64>) -> (f64, f64) {
        let t = match self {
            Self::Line { start, end } => {
                let d = end.tip() - start.tip();
                ((p - start.tip()).dot(&d) / d.norm_squared()).clamp(0.0, 1.0)
            }
            Self::Arc { start, end, center, normal, sweep } => {
                // The geometry and the point's squared distance once: each costs a sine and a
                // cosine, and `norm` is the square root of `norm_squared`.
                let (t, squared) = ArcGeometry::new(start, end, center, normal, *sweep).nearest(p);
                return (t, squared.sqrt());
            }
            Self::Curve { .. } => {
                // The best of 16 samples, then a golden-section search between its neighbours:
                // a stretch between two sampled points turns its tangent little, so the
                // distance has one minimum there.
                const N: u32 = 16;
                let dist = |t: f64| (self.tip_at(t) - p).norm_squared();
                let at = |k: u32| f64::from(k) / f64::from(N);
                let k = (0..=N).min_by(|&a, &b| dist(at(a)).total_cmp(&dist(at(b)))).unwrap_or(0);
                golden_section(dist, at(k.saturating_sub(1)), at((k + 1).min(N)), at(k))
            }
        };
        (t, (self.tip_at(t) - p).norm())
    }

    /// A lower bound of the distance from `p` to the piece, mm: for a curve, the distance to
    /// the box of its control points (its weights are positive, so it lies in their convex
    /// hull); 0 for lines and arcs, where [`Piece::nearest`] is cheap.
    fn distance_bound(&self, p: &Vector3<f64>) -> f64 {
        let Self::Curve { control, .. } = self else { return 0.0 };
        let points = control.map(|c| c.xyz() / c.w);
        let (mut low, mut high) = (points[0], points[0]);
        for q in &points[1..] {
            low = low.inf(q);
            high = high.sup(q);
        }
        (low - p).sup(&(p - high)).sup(&Vector3::zeros()).norm()
    }
}

/// An orthonormal frame in an arc's plane, `e_u` toward `p`, and `p`'s distance from the axis.
fn arc_frame(
    p: &Vector3<f64>,
    center: &Vector3<f64>,
    normal: &Unit<Vector3<f64>>,
) -> Result<(Vector3<f64>, Vector3<f64>, f64), PathError> {
    let d = p - center;
    let radial = d - normal.into_inner() * d.dot(normal);
    let r = radial.norm();
    if !(r > MIN_ARC_RADIUS_MM) {
        return Err(PathError::InvalidSettings {
            reason: format!("the arc's end point {p:?} lies on its axis"),
        });
    }
    let e_u = radial / r;
    Ok((e_u, normal.cross(&e_u), r))
}

/// An arc's geometry in its own frame: radius and height linear in the angle.
struct ArcGeometry {
    center: Vector3<f64>,
    normal: Vector3<f64>,
    e_u: Vector3<f64>,
    e_v: Vector3<f64>,
    r0: f64,
    r1: f64,
    h0: f64,
    h1: f64,
    sweep: f64,
}

impl ArcGeometry {
    fn new(
        start: &Pose,
        end: &Pose,
        center: &Vector3<f64>,
        normal: &Unit<Vector3<f64>>,
        sweep: f64,
    ) -> Self {
        let n = normal.into_inner();
        let (s, e) = (start.tip() - center, end.tip() - center);
        let (h0, h1) = (s.dot(&n), e.dot(&n));
        let radial = s - n * h0;
        let r0 = radial.norm();
        let e_u = radial / r0;
        let r1 = (e - n * h1).norm();
        Self { center: *center, normal: n, e_u, e_v: n.cross(&e_u), r0, r1, h0, h1, sweep }
    }

    fn point(&self, t: f64) -> Vector3<f64> {
        let (s, c) = (self.sweep * t).sin_cos();
        let r = self.r0 + (self.r1 - self.r0) * t;
        self.center
            + self.normal * (self.h0 + (self.h1 - self.h0) * t)
            + (self.e_u * c + self.e_v * s) * r
    }

    /// `|dP/dt|^2 = (h1 - h0)^2 + (r1 - r0)^2 + (r(t) sweep)^2`, integrated by Simpson's rule
    /// (exact for a circle or a helix, whose speed is constant).
    fn length(&self) -> f64 {
        simpson(|t| {
            let r = self.r0 + (self.r1 - self.r0) * t;
            ((self.h1 - self.h0).powi(2) + (self.r1 - self.r0).powi(2) + (r * self.sweep).powi(2))
                .sqrt()
        })
    }

    /// The nearest `t`: exact by the angle for an arc of constant radius and height, refined by
    /// a golden-section search about it for a helix or a spiral (radius or height changing by
    /// more than 1 um: a file's rounding changes the nearest distance by far less than that).
    /// With its squared distance from `p`.
    fn nearest(&self, p: &Vector3<f64>) -> (f64, f64) {
        let d = p - self.center;
        let phi = d.dot(&self.e_v).atan2(d.dot(&self.e_u)).rem_euclid(TAU);
        let mut best = if phi <= self.sweep {
            phi / self.sweep
        } else {
            // Beyond the sweep: the nearer end by the angle.
            let to_end = phi - self.sweep;
            if to_end < TAU - phi { 1.0 } else { 0.0 }
        };
        let dist = |t: f64| (self.point(t) - p).norm_squared();
        let mut best_squared = dist(best);
        for end in [0.0, 1.0] {
            let squared = dist(end);
            if squared < best_squared {
                (best, best_squared) = (end, squared);
            }
        }
        let constant = (self.r1 - self.r0).abs() < 1e-3 && (self.h1 - self.h0).abs() < 1e-3;
        if constant {
            return (best, best_squared);
        }
        let t = golden_section(dist, (best - 0.05).max(0.0), (best + 0.05).min(1.0), best);
        (t, dist(t))
    }
}

/// `int_0^1 f` by Simpson's rule on 64 intervals.
fn simpson(f: impl Fn(f64) -> f64) -> f64 {
    const N: u32 = 64;
    let h = 1.0 / f64::from(N);
    let sum: f64 = (0..=N)
        .map(|k| {
            let w = if k == 0 || k == N {
                1.0
            } else if k % 2 == 1 {
                4.0
            } else {
                2.0
            };
            w * f(f64::from(k) * h)
        })
        .sum();
    sum * h / 3.0
}

/// The minimum of `dist` on `[lo, hi]` by a golden-section search, or `fallback` when that is
/// lower. Each step keeps one of the last step's two values, so it costs one evaluation; the
/// search stops when the bracket is under 10^-10 of the piece's `t` (a few picometres on a
/// millimetre piece), at most 60 steps.
fn golden_section(dist: impl Fn(f64) -> f64, mut lo: f64, mut hi: f64, fallback: f64) -> f64 {
    let g = 0.5 * (5f64.sqrt() - 1.0);
    let (mut a, mut b) = (hi - g * (hi - lo), lo + g * (hi - lo));
    let (mut fa, mut fb) = (dist(a), dist(b));
    for _ in 0..60 {
        if hi - lo <= 1e-10 {
            break;
        }
        if fa < fb {
            (hi, b, fb) = (b, a, fa);
            a = hi - g * (hi - lo);
            fa = dist(a);
        } else {
            (lo, a, fa) = (a, b, fb);
            b = lo + g * (hi - lo);
            fb = dist(b);
        }
    }
    let t = 0.5 * (lo + hi);
    if dist(t) < dist(fallback) { t } else { fallback }
}

/// The homogeneous point of a cubic Bezier curve at `t`, by de Casteljau's algorithm.
fn bezier(control: &[Vector4<f64>; 4], t: f64) -> Vector4<f64> {
    let mut d = *control;
    for r in 1..4 {
        for j in 0..4 - r {
            d[j] = d[j] * (1.0 - t) + d[j + 1] * t;
        }
    }
    d[0]
}

/// `|dP/dt|` of a rational cubic Bezier curve: `P = H.xyz / H.w`, so
/// `P' = (H'.xyz - P H'.w) / H.w`, with `H'` the quadratic Bezier curve of `3 (P_{i+1} - P_i)`.
fn curve_speed(control: &[Vector4<f64>; 4], t: f64) -> f64 {
    let h = bezier(control, t);
    let d = [control[1] - control[0], control[2] - control[1], control[3] - control[2]];
    let dh = (d[0] * (1.0 - t).powi(2) + d[1] * 2.0 * t * (1.0 - t) + d[2] * t * t) * 3.0;
    let point = h.xyz() / h.w;
    ((dh.xyz() - point * dh.w) / h.w).norm()
}

/// The point of a programmed path nearest a tip: the piece, its `t`, the distance.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Nearest {
    /// Index of the piece.
    pub piece: usize,
    /// Where on it, `t in [0, 1]`.
    pub t: f64,
    /// The distance, mm.
    pub distance: f64,
}

/// A programmed path: continuous pieces, each ending where the next starts.
#[derive(Debug, Clone, PartialEq)]
pub struct ProgrammedPath {
    pieces: Vec<Piece>,
    length: f64,
}

/// Consecutive pieces must meet within this, mm.
const JOIN_TOLERANCE_MM: f64 = 1e-6;

impl ProgrammedPath {
    /// A path of `pieces`, in order.
    ///
    /// # Errors
    /// [`PathError::InvalidSettings`] for no pieces, or pieces that do not meet.
    ///
    /// ```
    /// use nalgebra::Vector3;
    /// use trimule::Pose;
    /// use trimule::path::{Piece, ProgrammedPath};
    /// let p = |x: f64, y: f64| Pose::new(Vector3::new(x, y, 1400.0), Vector3::z());
    /// let path = ProgrammedPath::new(vec![Piece::line(p(0.0, 0.0), p(1.0, 0.0))?, Piece::line(p(1.0, 0.0), p(1.0, 2.0))?])?;
    /// assert_eq!(path.length(), 3.0);
    /// assert!(ProgrammedPath::new(vec![Piece::line(p(0.0, 0.0), p(1.0, 0.0))?, Piece::line(p(5.0, 0.0), p(6.0, 0.0))?]).is_err());
    /// # Ok::<(), trimule::path::PathError>(())
    /// ```
    pub fn new(pieces: Vec<Piece>) -> Result<Self, PathError> {
        if pieces.is_empty() {
            return Err(PathError::InvalidSettings { reason: "a path of no pieces".into() });
        }
        for (k, pair) in pieces.windows(2).enumerate() {
            let gap = (pair[0].end().tip() - pair[1].start().tip()).norm();
            if !(gap <= JOIN_TOLERANCE_MM) {
                return Err(PathError::InvalidSettings {
                    reason: format!(
                        "piece {} ends {gap:.3e} mm from where piece {} starts",
                        k,
                        k + 1
                    ),
                });
            }
        }
        let length = pieces.iter().map(Piece::length).sum();
        Ok(Self { pieces, length })
    }

    /// The straight lines through `poses`: the CL points of `GOTO` records.
    ///
    /// # Errors
    /// As [`ProgrammedPath::new`] (fewer than two poses) and [`Piece::line`].
    ///
    /// ```
    /// use nalgebra::Vector3;
    /// use trimule::Pose;
    /// use trimule::path::ProgrammedPath;
    /// let poses: Vec<Pose> = [(0.0, 0.0), (50.0, 0.0), (50.0, 50.0)].iter().map(|&(x, y)| Pose::new(Vector3::new(x, y, 1400.0), Vector3::z())).collect();
    /// assert_eq!(ProgrammedPath::polyline(&poses)?.length(), 100.0);
    /// # Ok::<(), trimule::path::PathError>(())
    /// ```
    pub fn polyline(poses: &[Pose]) -> Result<Self, PathError> {
        Self::new(poses.windows(2).map(|w| Piece::line(w[0], w[1])).collect::<Result<_, _>>()?)
    }

    /// The pieces, in order.
    #[must_use]
    pub fn pieces(&self) -> &[Piece] {
        &self.pieces
    }

    /// The length of the tip's path, mm: the programmed length.
    #[must_use]
    pub fn length(&self) -> f64 {
        self.length
    }

    /// The nearest point to `p` among the pieces in `range` (clamped to the path).
    ///
    /// ```
    /// use nalgebra::Vector3;
    /// use trimule::Pose;
    /// use trimule::path::ProgrammedPath;
    /// let poses: Vec<Pose> = [(0.0, 0.0), (50.0, 0.0), (50.0, 50.0)].iter().map(|&(x, y)| Pose::new(Vector3::new(x, y, 1400.0), Vector3::z())).collect();
    /// let path = ProgrammedPath::polyline(&poses)?;
    /// let near = path.nearest(&Vector3::new(52.0, 10.0, 1400.0), 0..2);
    /// assert_eq!((near.piece, near.distance), (1, 2.0));
    /// # Ok::<(), trimule::path::PathError>(())
    /// ```
    #[must_use]
    pub fn nearest(&self, p: &Vector3<f64>, range: Range<usize>) -> Nearest {
        let last = self.pieces.len() - 1;
        let (lo, hi) =
            (range.start.min(last), range.end.clamp(range.start.min(last) + 1, last + 1));
        let pieces = &self.pieces[lo..hi];
        // The piece most likely nearest first, so that the bound can pass over the others;
        // among equally near pieces the first in the range is kept, as a plain scan would.
        let likely = (0..pieces.len())
            .min_by(|&a, &b| pieces[a].distance_bound(p).total_cmp(&pieces[b].distance_bound(p)))
            .unwrap_or(0);
        let (t, distance) = pieces[likely].nearest(p);
        let mut best = Nearest { piece: lo + likely, t, distance };
        for (k, piece) in pieces.iter().enumerate() {
            if k == likely || piece.distance_bound(p) > best.distance {
                continue;
            }
            let (t, distance) = piece.nearest(p);
            if distance < best.distance || (distance == best.distance && lo + k < best.piece) {
                best = Nearest { piece: lo + k, t, distance };
            }
        }
        best
    }

    /// [`ProgrammedPath::nearest`], with the programmed tool axis at that point (the slerp of
    /// its piece's end axes).
    ///
    /// ```
    /// use nalgebra::Vector3;
    /// use trimule::Pose;
    /// use trimule::path::ProgrammedPath;
    /// let poses = [Pose::new(Vector3::new(0.0, 0.0, 1400.0), Vector3::z()), Pose::new(Vector3::new(50.0, 0.0, 1400.0), Vector3::x())];
    /// let path = ProgrammedPath::polyline(&poses)?;
    /// let (near, axis) = path.nearest_with_axis(&Vector3::new(25.0, 3.0, 1400.0), 0..1);
    /// assert_eq!((near.piece, near.t, near.distance), (0, 0.5, 3.0));
    /// assert!((axis.into_inner() - Vector3::new(1.0, 0.0, 1.0).normalize()).norm() < 1e-12);
    /// # Ok::<(), trimule::path::PathError>(())
    /// ```
    #[must_use]
    pub fn nearest_with_axis(
        &self,
        p: &Vector3<f64>,
        range: Range<usize>,
    ) -> (Nearest, Unit<Vector3<f64>>) {
        let near = self.nearest(p, range);
        (near, self.pieces[near.piece].axis_at(near.t))
    }
}
