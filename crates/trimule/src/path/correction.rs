//! The non-singular correction of Sec. 3.2: rotation of the axis control points of each
//! singular domain (Eqs. 26, 31-33), checked and refined.

use nalgebra::{Rotation3, Unit, Vector3};

use super::domain::DomainTracker;
use crate::path::{KnotSpan, PathError, PathSample, SingularDomain, ToolPath, covering_knot_span};
use crate::robot::Robot;

/// How the tool axis's rotation angle is chosen.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum CorrectionMethod {
    /// The paper's rule (Eq. 26): `eps_w = [eps]/(1 + mu)`, because the singular axis turns
    /// back by `mu eps_w` as the tool axis turns by `eps_w` (Eq. 25).
    #[default]
    VariableSingularAxis,
    /// The paper's reference [8], for comparison: `eps_w = [eps]`, as if the singular axis
    /// were fixed in space (`mu = 0`), as on a serial A/C machine.
    FixedSingularAxis,
}

/// Settings of the non-singular tool path generation of Sec. 3.2.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CorrectionSettings {
    /// The cone half-angle `[eps]`, rad.
    pub eps_threshold: f64,
    /// `m`, the number of evenly spaced segments of `u` sampled (Eq. 28).
    pub samples: usize,
    /// The rotation rule.
    pub method: CorrectionMethod,
    /// How many detect-and-rotate passes may be made before giving up.
    pub max_passes: usize,
    /// How far above `[eps]` the corrected path must stay, as a fraction of `[eps]`: the
    /// check after the rotation asks `eps_new > [eps] (1 + refine_margin)`, so that rounding
    /// the new axes to a file's decimals cannot bring them back into the cone. Also the extra
    /// rotation of each refinement pass.
    pub refine_margin: f64,
    /// Keep every sample of the path before and after (for plots and Fig. 7's data). Without
    /// them the correction scans the path in constant memory, as a file of a million points
    /// needs.
    pub keep_samples: bool,
}

impl Default for CorrectionSettings {
    /// `[eps] = 10^-3` rad (the paper, after its reference [7]), `m = 10^4`, the paper's
    /// method, at most 10 passes, refinement margin `10^-3 [eps]`, samples kept.
    fn default() -> Self {
        Self {
            eps_threshold: 1e-3,
            samples: 10_000,
            method: CorrectionMethod::VariableSingularAxis,
            max_passes: 10,
            refine_margin: 1e-3,
            keep_samples: true,
        }
    }
}

/// Which rule gave the rotation axis `s`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RotationAxisRule {
    /// Eq. 32: `s = n x w / |n x w|` at `u_d`.
    NormalToAxes,
    /// Eq. 33, when `eps(u_d) <= [eps] 10^-2`: `s` along `n x (w(u_{d+1}) x w(u_{d-1}))`, the
    /// direction the tool axis moves in.
    ToolAxisMotion,
    /// Our extension for a tool axis that does not move near `u_d` (a fixed-axis path whose
    /// singular axis sweeps across it): `s` along the motion of `w` relative to `n`,
    /// `(w - n)(u_{d+1}) - (w - n)(u_{d-1})`, made normal to `w`.
    RelativeMotion,
    /// Last resort when neither axis moves: any direction normal to `w`.
    AnyNormal,
}

/// One rotation of a run of axis control points (Eq. 31).
#[derive(Debug, Clone, PartialEq)]
pub struct AxisRotation {
    /// 0 for the paper's rotation, 1 and up for refinements after the check failed.
    pub pass: usize,
    /// The domain (or merged domains) corrected, on the path as it was at this pass.
    pub domain: SingularDomain,
    /// Its knot span and the control points rotated.
    pub span: KnotSpan,
    /// `mu` at `u_d` (Eq. 32).
    pub mu: f64,
    /// The rotation axis.
    pub s: Unit<Vector3<f64>>,
    /// The rule that gave `s`.
    pub rule: RotationAxisRule,
    /// The angle turned, rad.
    pub angle: f64,
}

/// The outcome of [`correct_path`].
#[derive(Debug, Clone, PartialEq)]
pub struct Correction {
    /// The corrected path: the same tip spline, the axis spline with some control points
    /// rotated.
    pub path: ToolPath,
    /// The singular domains of the original path.
    pub domains: Vec<SingularDomain>,
    /// Every rotation made, in order.
    pub rotations: Vec<AxisRotation>,
    /// The original path's samples, when [`CorrectionSettings::keep_samples`] is set.
    pub samples_before: Vec<PathSample>,
    /// The corrected path's samples, every `eps` above `[eps]`, when kept.
    pub samples_after: Vec<PathSample>,
    min_eps_before: f64,
    min_eps_after: f64,
}

impl Correction {
    /// The smallest `eps` along the original path.
    ///
    /// ```
    /// # use trimule::{PaperCase, TriMule};
    /// # use trimule::path::{CorrectionSettings, PathError, correct_path};
    /// let case = PaperCase::default();
    /// let c = correct_path(&TriMule::default(), &case.tool_path()?, &CorrectionSettings::default())?;
    /// assert!(c.min_eps_before() < 1e-3 && c.min_eps_after() > 1e-3);
    /// # Ok::<(), trimule::path::PathError>(())
    /// ```
    #[must_use]
    pub fn min_eps_before(&self) -> f64 {
        self.min_eps_before
    }

    /// The smallest `eps` along the corrected path.
    ///
    /// ```
    /// # use trimule::{PaperCase, TriMule};
    /// # use trimule::path::{CorrectionSettings, PathError, correct_path};
    /// let case = PaperCase::default();
    /// let c = correct_path(&TriMule::default(), &case.tool_path()?, &CorrectionSettings::default())?;
    /// assert!(c.min_eps_after() > CorrectionSettings::default().eps_threshold);
    /// # Ok::<(), trimule::path::PathError>(())
    /// ```
    #[must_use]
    pub fn min_eps_after(&self) -> f64 {
        self.min_eps_after
    }

    /// The axis control points that were rotated, in order.
    ///
    /// ```
    /// # use trimule::{PaperCase, TriMule};
    /// # use trimule::path::{CorrectionSettings, PathError, correct_path};
    /// let case = PaperCase::default();
    /// let c = correct_path(&TriMule::default(), &case.tool_path()?, &CorrectionSettings::default())?;
    /// assert_eq!(c.modified_control_points(), (48..=53).collect::<Vec<_>>());
    /// # Ok::<(), trimule::path::PathError>(())
    /// ```
    #[must_use]
    pub fn modified_control_points(&self) -> Vec<usize> {
        let mut all: Vec<usize> =
            self.rotations.iter().flat_map(|r| r.span.control_points.clone()).collect();
        all.sort_unstable();
        all.dedup();
        all
    }

    /// The largest total angle any control point was turned through (the sum of its
    /// rotations' angles): the `eps_w` actually used, rad.
    ///
    /// ```
    /// # use trimule::{PaperCase, TriMule};
    /// # use trimule::path::{CorrectionSettings, PathError, correct_path};
    /// let case = PaperCase::default();
    /// let c = correct_path(&TriMule::default(), &case.tool_path()?, &CorrectionSettings::default())?;
    /// // Eq. 26 plus a refinement of about 10^-3 [eps] (see correct_path).
    /// assert!((c.rotation_used() - 1e-3 / 1.35).abs() < 2e-6);
    /// # Ok::<(), trimule::path::PathError>(())
    /// ```
    #[must_use]
    pub fn rotation_used(&self) -> f64 {
        let n = self.path.axis_spline().control_points().len();
        let mut total = vec![0.0; n];
        for r in &self.rotations {
            for i in r.span.control_points.clone() {
                total[i] += r.angle;
            }
        }
        total.into_iter().fold(0.0, f64::max)
    }
}

/// The machined surface error caused by turning the tool axis by `eps_w` (Eq. 36):
/// `e = r sin(eps_w)` for an end mill of radius `r`, in the unit of `r`.
///
/// ```
/// let e = trimule::path::surface_error(10.0, 1e-3 / 1.35);
/// assert!((e - 10.0 * 1e-3 / 1.35).abs() < 1e-9);
/// ```
#[must_use]
pub fn surface_error(tool_radius: f64, eps_w: f64) -> f64 {
    tool_radius * eps_w.sin()
}

/// Non-singular tool path generation (Sec. 3.2): samples the path (Eq. 28), finds every
/// singular domain (Eqs. 29-30), and rotates the axis control points `a - p ..= b` of each
/// about `s` (Eqs. 31-33) by `[eps]/(1 + mu)` (Eq. 26), or by `[eps]` with
/// [`CorrectionMethod::FixedSingularAxis`]. The rotation is exact (Rodrigues); Eq. 31's
/// `E + eps_w [s x]` is its first-order form.
///
/// Then it checks: Eq. 26 is first order, so the new path is sampled again and any sample
/// with `eps_new <= [eps] (1 + refine_margin)` starts a refinement pass, which turns the
/// control points of that (small) domain by the shortfall, `([eps] (1 + refine_margin) -
/// eps_min)/(1 + mu)` plus `refine_margin [eps]`. Every sample of the result is beyond that
/// target, "slightly larger than [eps]" as the paper asks.
/// Domains whose control-point ranges overlap are merged into one rotation about the axis of
/// their most singular sample; a domain that touches an end of the path rotates the first or
/// last control points, so the end pose's axis changes too. Control points outside the
/// rotated ranges, and every sample outside their support, are left bit for bit unchanged,
/// so a refinement pass samples only the supports of the control points just rotated; a last
/// pass over the whole path confirms the result.
///
/// # Errors
/// [`PathError::NotResolved`] when `max_passes` passes leave a sample in the cone;
/// [`PathError::InvalidSettings`]; the sampling errors of [`ToolPath::sample`].
///
/// ```
/// use trimule::{PaperCase, TriMule};
/// use trimule::path::{CorrectionSettings, PathError, correct_path};
/// let robot = TriMule::default();
/// let path = PaperCase::default().tool_path()?;
/// let c = correct_path(&robot, &path, &CorrectionSettings::default())?;
/// assert_eq!(c.domains.len(), 1);
/// assert_eq!((c.rotations[0].span.a, c.rotations[0].span.b), (51, 53));
/// # Ok::<(), trimule::path::PathError>(())
/// ```
pub fn correct_path<R: Robot>(
    robot: &R,
    path: &ToolPath,
    settings: &CorrectionSettings,
) -> Result<Correction, PathError> {
    let threshold = settings.eps_threshold;
    if !(threshold.is_finite() && threshold > 0.0 && threshold < 0.5) {
        return Err(PathError::InvalidSettings {
            reason: format!("[eps] = {threshold} rad: it must lie in (0, 0.5)"),
        });
    }
    if !(settings.refine_margin.is_finite() && settings.refine_margin > 0.0) {
        return Err(PathError::InvalidSettings { reason: "refine_margin must be positive".into() });
    }
    let m = settings.samples;
    if m == 0 {
        return Err(PathError::InvalidSettings { reason: "at least one segment (m >= 1)".into() });
    }
    let degree = path.axis_spline().degree();
    // Where the corrected path must stay beyond; the original domains use [eps] itself (Eq. 29).
    let target = threshold * (1.0 + settings.refine_margin);
    let before = Scanner::new(robot, path, m, threshold).scan(0..=m, settings.keep_samples)?;
    let (domains_before, min_eps_before) = (before.domains.clone(), before.min_eps);

    let mut current = path.clone();
    let mut domains = domains_before.clone();
    let mut rotations = Vec::new();
    let mut pass = 0;
    while !domains.is_empty() {
        if pass == settings.max_passes {
            let worst =
                domains.iter().min_by(|a, b| a.eps_min.total_cmp(&b.eps_min)).expect("non-empty");
            return Err(PathError::NotResolved {
                passes: pass,
                u: worst.u_d,
                eps_min: worst.eps_min,
            });
        }
        let scanner = Scanner::new(robot, &current, m, threshold);
        let mut control_points = current.axis_spline().control_points().to_vec();
        let mut rotated = Vec::new();
        for (domain, span) in merged_domains(&domains, current.axis_spline().knots(), degree) {
            let at = scanner.sample(domain.d)?;
            let (s, rule) = rotation_axis(&scanner, &at, domain.d, threshold)?;
            let mu = match settings.method {
                CorrectionMethod::VariableSingularAxis => at.mu,
                CorrectionMethod::FixedSingularAxis => 0.0,
            };
            // Eq. 26 on the first pass; the shortfall, with a margin, on refinements.
            let angle = if pass == 0 {
                threshold / (1.0 + mu)
            } else {
                (target - domain.eps_min) / (1.0 + mu) + settings.refine_margin * threshold
            };
            let rotation = Rotation3::from_axis_angle(&s, angle);
            for q in &mut control_points[span.control_points.clone()] {
                *q = rotation * *q;
            }
            rotated.push(span.control_points.clone());
            rotations.push(AxisRotation { pass, domain, span, mu: at.mu, s, rule, angle });
        }
        current =
            current.with_axis_spline(current.axis_spline().with_control_points(control_points))?;
        // Only the supports of the rotated control points can have changed; overlapping
        // supports are scanned as one, so that no domain is cut in two.
        let scanner = Scanner::new(robot, &current, m, target);
        let knots = current.axis_spline().knots();
        let mut ranges: Vec<std::ops::RangeInclusive<usize>> = rotated
            .iter()
            .map(|r| scanner.index_range(knots[*r.start()], knots[*r.end() + degree + 1]))
            .collect();
        ranges.sort_by_key(|r| *r.start());
        let mut merged: Vec<std::ops::RangeInclusive<usize>> = Vec::new();
        for r in ranges {
            match merged.last_mut() {
                Some(last) if r.start() <= last.end() => {
                    *last = *last.start()..=*last.end().max(r.end())
                }
                _ => merged.push(r),
            }
        }
        domains = Vec::new();
        for range in merged {
            domains.extend(scanner.scan(range, false)?.domains);
        }
        pass += 1;
    }
    let after = if rotations.is_empty() {
        Scan { samples: before.samples.clone(), ..before.clone() }
    } else {
        Scanner::new(robot, &current, m, target).scan(0..=m, settings.keep_samples)?
    };
    if !after.domains.is_empty() {
        let worst = &after.domains[0];
        return Err(PathError::NotResolved { passes: pass, u: worst.u_d, eps_min: worst.eps_min });
    }
    Ok(Correction {
        path: current,
        domains: domains_before,
        rotations,
        samples_before: before.samples,
        samples_after: after.samples,
        min_eps_before,
        min_eps_after: after.min_eps,
    })
}

/// Every singular domain of a path sampled at `m + 1` parameters (Eqs. 28-30) and the
/// smallest `eps` found, in constant memory: the samples are not kept.
///
/// # Errors
/// [`PathError::InvalidSettings`] for `m = 0`, and the sampling errors of
/// [`ToolPath::sample_at`].
///
/// ```
/// use trimule::{PaperCase, TriMule};
/// use trimule::path::{PathError, find_singular_domains};
/// let path = PaperCase::default().tool_path()?;
/// let (domains, min_eps) = find_singular_domains(&TriMule::default(), &path, 10_000, 1e-3)?;
/// assert_eq!((domains.len(), domains[0].d), (1, 5000));
/// assert!(min_eps < 1e-12);
/// # Ok::<(), trimule::path::PathError>(())
/// ```
pub fn find_singular_domains<R: Robot>(
    robot: &R,
    path: &ToolPath,
    m: usize,
    eps_threshold: f64,
) -> Result<(Vec<SingularDomain>, f64), PathError> {
    if m == 0 {
        return Err(PathError::InvalidSettings { reason: "at least one segment (m >= 1)".into() });
    }
    let scan = Scanner::new(robot, path, m, eps_threshold).scan(0..=m, false)?;
    Ok((scan.domains, scan.min_eps))
}

/// Samples a path at `u_k = k/m` one at a time (Eq. 28), so that a long path is scanned in
/// constant memory.
struct Scanner<'a, R> {
    robot: &'a R,
    path: &'a ToolPath,
    m: usize,
    threshold: f64,
}

/// What a scan of samples found.
#[derive(Clone)]
struct Scan {
    domains: Vec<SingularDomain>,
    min_eps: f64,
    samples: Vec<PathSample>,
}

impl<'a, R: Robot> Scanner<'a, R> {
    fn new(robot: &'a R, path: &'a ToolPath, m: usize, threshold: f64) -> Self {
        Self { robot, path, m, threshold }
    }

    fn u(&self, k: usize) -> f64 {
        #[allow(clippy::cast_precision_loss)]
        let u = k as f64 / self.m as f64;
        u
    }

    fn sample(&self, k: usize) -> Result<PathSample, PathError> {
        self.path.sample_at(self.robot, self.u(k))
    }

    /// The sample indices with `lo <= u_k <= hi`.
    fn index_range(&self, lo: f64, hi: f64) -> std::ops::RangeInclusive<usize> {
        #[allow(
            clippy::cast_precision_loss,
            clippy::cast_possible_truncation,
            clippy::cast_sign_loss
        )]
        let (a, b) = ((lo * self.m as f64).floor() as usize, (hi * self.m as f64).ceil() as usize);
        a.min(self.m)..=b.min(self.m)
    }

    /// Every singular domain among samples `range` (Eq. 29), and the smallest `eps`.
    fn scan(&self, range: std::ops::RangeInclusive<usize>, keep: bool) -> Result<Scan, PathError> {
        let mut scan = Scan { domains: Vec::new(), min_eps: f64::INFINITY, samples: Vec::new() };
        let mut tracker = DomainTracker::new(self.threshold);
        for k in range {
            let sample = self.sample(k)?;
            scan.min_eps = scan.min_eps.min(sample.eps);
            tracker.push(k, &sample);
            if keep {
                scan.samples.push(sample);
            }
        }
        scan.domains = tracker.finish();
        Ok(scan)
    }
}

/// Domains with their knot spans, merging those whose control-point ranges overlap; a
/// merged domain runs from the first `f` to the last `g` and keeps the most singular `d`.
fn merged_domains(
    domains: &[SingularDomain],
    knots: &[f64],
    degree: usize,
) -> Vec<(SingularDomain, KnotSpan)> {
    let mut merged: Vec<(SingularDomain, KnotSpan)> = Vec::with_capacity(domains.len());
    for domain in domains {
        let span = covering_knot_span(knots, degree, domain.u_f, domain.u_g);
        if let Some((last, last_span)) = merged.last_mut()
            && span.control_points.start() <= last_span.control_points.end()
        {
            let worst = if domain.eps_min < last.eps_min { domain } else { &*last };
            let joined = SingularDomain {
                f: last.f,
                g: domain.g,
                d: worst.d,
                u_f: last.u_f,
                u_g: domain.u_g,
                u_d: worst.u_d,
                eps_min: worst.eps_min,
            };
            *last_span = covering_knot_span(knots, degree, joined.u_f, joined.u_g);
            *last = joined;
            continue;
        }
        merged.push((*domain, span));
    }
    merged
}

/// The rotation axis `s` at the most singular sample `d` (Eqs. 32-33).
fn rotation_axis<R: Robot>(
    scanner: &Scanner<'_, R>,
    at: &PathSample,
    d: usize,
    eps_threshold: f64,
) -> Result<(Unit<Vector3<f64>>, RotationAxisRule), PathError> {
    const TINY: f64 = 1e-14;
    let w = at.pose.axis().into_inner();
    let n = at.n.into_inner();
    if at.eps > eps_threshold * 1e-2
        && let Some(s) = Unit::try_new(n.cross(&w), TINY)
    {
        return Ok((s, RotationAxisRule::NormalToAxes));
    }
    let prev = scanner.sample(d.saturating_sub(1))?;
    let next = scanner.sample((d + 1).min(scanner.m))?;
    let (w_prev, w_next) = (prev.pose.axis().into_inner(), next.pose.axis().into_inner());
    if let Some(s) = Unit::try_new(n.cross(&w_next.cross(&w_prev)), TINY) {
        return Ok((s, RotationAxisRule::ToolAxisMotion));
    }
    let t = (w_next - next.n.into_inner()) - (w_prev - prev.n.into_inner());
    if let Some(s) = Unit::try_new(t - t.dot(&w) * w, TINY) {
        return Ok((s, RotationAxisRule::RelativeMotion));
    }
    let helper = if w.x.abs() < 0.9 { Vector3::x() } else { Vector3::y() };
    Ok((Unit::new_normalize(w.cross(&helper)), RotationAxisRule::AnyNormal))
}
