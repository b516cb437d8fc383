//! Generated tool paths that cross or graze the TriMule's singular axis, and an independent
//! check of a correction: the family the correction of Sec. 3 is measured on (issue 12).
//! Shared by the library's and the command line's tests (`#[path]`); it uses only the
//! public API that every version of the correction has, so that the same family measures
//! the code before and after a change.

#![allow(dead_code)]

use nalgebra::{Rotation3, Unit, Vector3};
use trimule::path::ToolPath;
use trimule::robot::{WorkpieceFrame, cone_angle};
use trimule::{Pose, TriMule};

/// The shape of a generated crossing.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Kind {
    /// A circular arc with the tool normal to it (the paper's Section 4 case in a random
    /// plane), radius 100 to 2000 mm.
    Arc,
    /// A straight tip path with the tool axis sweeping across the singular axis, which moves
    /// at up to 60 degrees to the tool axis's motion.
    Line,
    /// Two crossings 0.5 to 5 knot spans apart: the axis goes out and comes back, its track
    /// relative to the singular axis turning by up to 10 degrees between them.
    Pair,
}

/// One generated case.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Spec {
    pub(crate) kind: Kind,
    /// CAM points.
    pub(crate) points: usize,
    /// Where the (first) crossing lies, in spans from the first point.
    pub(crate) at_span: f64,
    /// `Some(g)`: a graze passing at `g [eps]` instead of a crossing.
    pub(crate) graze: Option<f64>,
    /// Arc radius, mm.
    pub(crate) radius: f64,
    /// Tilt of the singular axis at the crossing from z0, and its azimuth, rad.
    pub(crate) tilt: f64,
    pub(crate) azimuth: f64,
    /// `|r_Q|` at the crossing, mm.
    pub(crate) rho: f64,
    /// Orientation of the arc plane or of the sweep about the singular axis, rad.
    pub(crate) plane: f64,
    /// Line: the angle between the singular axis's motion and the tool axis's, rad.
    pub(crate) oblique: f64,
    /// Line: the singular axis's rate over the tool axis's; Pair: the drift of Q, mm per mm.
    pub(crate) ratio: f64,
    /// Path length, mm (arc and line).
    pub(crate) length: f64,
    /// Pair: spans between the two crossings.
    pub(crate) separation: f64,
    /// Pair: how far the track turns between them, rad.
    pub(crate) turn: f64,
}

/// `[eps]` of the family.
pub(crate) const EPS: f64 = 1e-3;

impl Spec {
    /// A case from twelve numbers in `[0, 1)`; `dense` allows paths of 10^4 points.
    pub(crate) fn from_unit(x: &[f64; 12], dense: bool) -> Self {
        let lerp = |t: f64, a: f64, b: f64| a + (b - a) * t;
        let log_lerp = |t: f64, a: f64, b: f64| (a.ln() + (b.ln() - a.ln()) * t).exp();
        let kind = match (x[0] * 3.0) as usize {
            0 => Kind::Arc,
            1 => Kind::Line,
            _ => Kind::Pair,
        };
        let points = if x[1] < 0.3 {
            20
        } else if dense && x[1] > 0.93 {
            10_000
        } else {
            log_lerp((x[1] - 0.3) / 0.7, 30.0, 800.0) as usize
        };
        let spans = (points - 1) as f64;
        let separation = lerp(x[10], 0.5, 5.0);
        let room = if kind == Kind::Pair { separation } else { 0.0 };
        // A sixth of the cases in the first span, a sixth in the last, the rest inside.
        let at_span = if x[2] < 1.0 / 6.0 {
            6.0 * x[2] * 0.98 + 0.01
        } else if x[2] < 2.0 / 6.0 {
            (spans - room - 1.0) + (6.0 * x[2] - 1.0) * 0.98 + 0.01
        } else {
            lerp((x[2] - 2.0 / 6.0) * 1.5, 1.0, spans - room - 1.0)
        };
        let graze = (kind != Kind::Pair && x[3] < 0.3).then(|| lerp(x[3] / 0.3, 0.5, 0.999));
        Self {
            kind,
            points,
            at_span,
            graze,
            radius: log_lerp(x[4], 100.0, 2000.0),
            tilt: lerp(x[5], 0.0, 25f64.to_radians()),
            azimuth: lerp(x[6], 0.0, std::f64::consts::TAU),
            rho: lerp(x[7], 1000.0, 1300.0),
            plane: lerp(x[8], 0.0, std::f64::consts::TAU),
            oblique: lerp(x[9], -60f64.to_radians(), 60f64.to_radians()),
            ratio: lerp(x[11], 0.2, 2.0),
            length: log_lerp(x[11], 30.0, 300.0),
            separation,
            turn: lerp(x[9], -10f64.to_radians(), 10f64.to_radians()),
        }
    }

    /// The CAM poses in {R0}.
    pub(crate) fn poses(&self) -> Vec<Pose> {
        let robot = TriMule::default();
        let d_w = robot.geometry().d_w;
        let (st, ct) = self.tilt.sin_cos();
        let (sa, ca) = self.azimuth.sin_cos();
        let n0 = Vector3::new(st * ca, st * sa, ct);
        let helper = if n0.x.abs() < 0.9 { Vector3::x() } else { Vector3::y() };
        let e1 = n0.cross(&helper).normalize();
        let e2 = n0.cross(&e1);
        let (sp, cp) = self.plane.sin_cos();
        let b = cp * e1 + sp * e2; // the tool axis's motion at the crossing
        let c = n0.cross(&b);
        let mu = d_w / self.rho;
        let offset = self.graze.map_or(0.0, |g| g * EPS / (1.0 + mu));
        let k0 = self.at_span;
        match self.kind {
            Kind::Arc => {
                // Tip on a circle about O = C0 + R n0, tool along the outward normal.
                let r = self.radius;
                let c0 = (self.rho + d_w) * n0;
                let o = c0 + r * n0;
                let step = (self.length / r).min(0.5) / (self.points - 1) as f64;
                // Tilt the axes about the tip's motion for a graze: w moves along c.
                let tilt = Rotation3::from_axis_angle(&Unit::new_normalize(b), -offset);
                (0..self.points)
                    .map(|k| {
                        let th = (k as f64 - k0) * step;
                        let tip = o + r * (-th.cos() * n0 - th.sin() * b);
                        let w = th.cos() * n0 + th.sin() * b;
                        Pose::from_unit(tip, Unit::new_normalize(tilt * w))
                    })
                    .collect()
            }
            Kind::Line => {
                // w turns about c at omega per mm; n moves at ratio * omega, at `oblique` to
                // the line opposite to w's motion (Eq. 25's direction), so the relative motion
                // never vanishes; the tip's velocity follows from Q = C - d_w w.
                let (so, co) = self.oblique.sin_cos();
                let n_dir = -co * b + so * c;
                let unit_omega = self.rho * self.ratio * n_dir + d_w * b;
                let omega = 1.0 / unit_omega.norm();
                let a = unit_omega * omega;
                let rel = (b - self.ratio * n_dir).normalize();
                let tilt = Rotation3::from_axis_angle(&Unit::new_normalize(rel), offset);
                let step = self.length / (self.points - 1) as f64;
                let c0 = (self.rho + d_w) * n0;
                (0..self.points)
                    .map(|k| {
                        let t = (k as f64 - k0) * step;
                        let w = (omega * t).cos() * n0 + (omega * t).sin() * b;
                        Pose::from_unit(c0 + t * a, Unit::new_normalize(tilt * w))
                    })
                    .collect()
            }
            Kind::Pair => {
                // Q drifts; w = n + delta with delta vanishing at t1 = 0 and t2.
                // The excursion is bounded far from the pair (a Lorentzian of width `reach`),
                // and the track turns by about `turn` between the crossings.
                let step = 1.0;
                let t2 = self.separation * step;
                let half = 0.5 * t2;
                let reach = 6.0 * t2.max(1.0);
                let slope = 2e-3; // rad per unit of t at the crossings
                let amplitude = slope / t2;
                let bend = (0.5 * self.turn).tan() / 1f64.tanh();
                let drift = self.ratio * 0.1 * (e1 * self.plane.cos() - e2 * self.plane.sin());
                (0..self.points)
                    .map(|k| {
                        let t = (k as f64 - k0) * step;
                        let q = self.rho * n0 + t * drift;
                        let n = q.normalize();
                        let along = |v: Vector3<f64>| v - v.dot(&n) * n;
                        let envelope = 1.0 + ((t - half) / reach).powi(2);
                        let delta = amplitude * t * (t - t2) / envelope
                            * (along(b) + bend * ((t - half) / half).tanh() * along(c));
                        let w = Unit::new_normalize(n + delta);
                        Pose::from_unit(q + d_w * w.into_inner(), w)
                    })
                    .collect()
            }
        }
    }

    /// Whether the case crosses (or grazes) at all: a crossing's Eq. 29 domain.
    pub(crate) fn is_crossing(&self) -> bool {
        self.graze.is_none()
    }
}

/// The paper's placement (Eq. 34), for writing cases as CAM files.
pub(crate) fn paper_frame() -> WorkpieceFrame {
    WorkpieceFrame {
        rotation: Rotation3::from_matrix_unchecked(nalgebra::Matrix3::from_diagonal(
            &Vector3::new(-1.0, 1.0, -1.0),
        )),
        offset: Vector3::new(0.0, 0.0, 1350.0),
    }
}

/// The case as `x,y,z,i,j,k,feed` rows in the part frame of [`paper_frame`], 7 decimals.
pub(crate) fn csv(poses: &[Pose], feed_mm_min: f64) -> String {
    let frame = paper_frame();
    let mut out = String::from("x,y,z,i,j,k,feed\n");
    for p in poses {
        let r = frame.rotation * p.tip() + frame.offset;
        let a = frame.cam_axis(&p.axis().into_inner());
        out.push_str(&format!(
            "{:.7},{:.7},{:.7},{:.9},{:.9},{:.9},{feed_mm_min}\n",
            r.x, r.y, r.z, a.x, a.y, a.z
        ));
    }
    out
}

/// The case as an NX CLSF program in the part frame of [`paper_frame`].
pub(crate) fn clsf(poses: &[Pose], feed_mm_min: f64) -> String {
    let frame = paper_frame();
    let mut out = String::from(
        "TOOL PATH/GENERATED_CROSSING,TOOL,BALL10\nTLDATA/MILL,10.0000,5.0000,75.0000,0.0000,0.0000\n",
    );
    out.push_str(&format!("FEDRAT/MMPM,{feed_mm_min:.4}\n"));
    for p in poses {
        let r = frame.rotation * p.tip() + frame.offset;
        let a = frame.cam_axis(&p.axis().into_inner());
        out.push_str(&format!(
            "GOTO/{:.6},{:.6},{:.6},{:.9},{:.9},{:.9}\n",
            r.x, r.y, r.z, a.x, a.y, a.z
        ));
    }
    out.push_str("END-OF-PATH\n");
    out
}

/// What an independent look at a corrected path finds.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Verdict {
    /// The smallest `eps` of the original path (50 samples per span, minima refined).
    pub(crate) eps_min_before: f64,
    /// The largest of its local minima inside the cone where two of them lie on opposite
    /// sides of `n` (the pass furthest from `n` of those a rotation must carry across), else
    /// 0.
    pub(crate) far_pass_before: f64,
    /// `mu` there.
    pub(crate) mu_before: f64,
    /// The smallest `eps` of the corrected path, the same way.
    pub(crate) eps_min_after: f64,
    /// The largest angle between the tool axes before and after, rad.
    pub(crate) axis_change: f64,
    /// Whether the tips are bit for bit the same spline.
    pub(crate) tips_unchanged: bool,
}

impl Verdict {
    /// Eq. 26's `eps_w` at the original path's minimum.
    pub(crate) fn eps_w(&self) -> f64 {
        EPS / (1.0 + self.mu_before)
    }

    /// What a pair may add to `eps_w`, as a fraction of it: the far pass's offset. Where the
    /// passes of a track through the cone lie on both sides of `n` within shared control
    /// points, those points move every pass together: pushed by `t` along `e`, pass `k` must
    /// rise from `e . d_k` to the aim, so `t (1 + mu) <= aim + |d_k|` for the pass furthest
    /// from `n`, and no direction asks less of all passes than the worst of them on its far
    /// side. Zero for a single crossing and for a pair whose passes lie on one side of `n`.
    pub(crate) fn straddle(&self, spec: &Spec) -> f64 {
        if spec.kind == Kind::Pair { self.far_pass_before / EPS } else { 0.0 }
    }
}

/// Golden-section minimisation of `f` on `[a, b]` (independent of the library's Brent).
fn golden(mut a: f64, mut b: f64, f: impl Fn(f64) -> f64) -> (f64, f64) {
    let g = 0.5 * (5f64.sqrt() - 1.0);
    let (mut c, mut d) = (b - g * (b - a), a + g * (b - a));
    let (mut fc, mut fd) = (f(c), f(d));
    for _ in 0..120 {
        if fc < fd {
            (b, d, fd) = (d, c, fc);
            c = b - g * (b - a);
            fc = f(c);
        } else {
            (a, c, fc) = (c, d, fd);
            d = a + g * (b - a);
            fd = f(d);
        }
    }
    let (x, fx) = if fc < fd { (c, fc) } else { (d, fd) };
    // The ends, for a minimum at the end of the bracket.
    [(a, f(a)), (b, f(b))].into_iter().fold((x, fx), |m, e| if e.1 < m.1 { e } else { m })
}

/// `(u, value)` of the smallest `f` over 50 samples per knot span, every sampled local
/// minimum refined by golden sections (but not every sample of a flat stretch).
fn smallest(path: &ToolPath, f: impl Fn(f64) -> f64) -> (f64, f64) {
    local_minima(path, f)
        .into_iter()
        .fold((0.0, f64::INFINITY), |m, x| if x.1 < m.1 { x } else { m })
}

/// `(u, value)` of every local minimum of `f` over 50 samples per knot span, refined by
/// golden sections (not every sample of a flat stretch).
fn local_minima(path: &ToolPath, f: impl Fn(f64) -> f64) -> Vec<(f64, f64)> {
    let knots = path.tip_spline().knots();
    let mut us: Vec<f64> = Vec::new();
    for w in knots.windows(2).filter(|w| w[1] > w[0]) {
        us.extend((0..50).map(|j| w[0] + (w[1] - w[0]) * j as f64 / 50.0));
    }
    us.push(1.0);
    let values: Vec<f64> = us.iter().map(|&u| f(u)).collect();
    let mut minima = Vec::new();
    for k in 0..us.len() {
        let left = if k == 0 { f64::INFINITY } else { values[k - 1] };
        let right = values.get(k + 1).copied().unwrap_or(f64::INFINITY);
        // Not inside a flat stretch (both neighbours equal): the axis change is exactly 0
        // outside the corrected support, and refining each of those samples was nearly all
        // of a 10^4-point case's check (12 s of 12).
        let flat = values[k] == left && values[k] == right;
        if values[k] <= left && values[k] <= right && !flat {
            let (a, b) = (us[k.saturating_sub(1)], us[(k + 1).min(us.len() - 1)]);
            let m = golden(a, b, &f);
            minima.push(if m.1 < values[k] { m } else { (us[k], values[k]) });
        }
    }
    minima
}

/// Looks at a corrected path independently of the correction.
pub(crate) fn verdict(original: &ToolPath, corrected: &ToolPath) -> Verdict {
    let robot = &TriMule::default();
    fn eps<'a>(robot: &'a TriMule, path: &'a ToolPath) -> impl Fn(f64) -> f64 + 'a {
        move |u| path.sample_at(robot, u).map_or(f64::NEG_INFINITY, |s| s.eps)
    }
    let passes = local_minima(original, eps(robot, original));
    let (u0, eps_min_before) =
        passes.iter().copied().fold((0.0, f64::INFINITY), |m, x| if x.1 < m.1 { x } else { m });
    // The passes inside the cone, with `w - n` normal to `n` there: they straddle `n` when two
    // of them lie on opposite sides of it.
    let inside: Vec<(f64, Vector3<f64>)> = passes
        .iter()
        .filter(|p| p.1 <= EPS)
        .filter_map(|&(u, e)| {
            let s = original.sample_at(robot, u).ok()?;
            let (w, n) = (s.pose.axis().into_inner(), s.n.into_inner());
            Some((e, (w - n) - (w - n).dot(&n) * n))
        })
        .collect();
    let straddle = inside.iter().any(|a| inside.iter().any(|b| a.1.dot(&b.1) < 0.0));
    let far_pass_before =
        if straddle { inside.iter().map(|p| p.0).fold(0.0, f64::max) } else { 0.0 };
    let mu_before = original.sample_at(robot, u0).map_or(0.35, |s| s.mu);
    let (_, eps_min_after) = smallest(corrected, eps(robot, corrected));
    let change = |u: f64| {
        let (a, b) = (original.pose_at(u), corrected.pose_at(u));
        match (a, b) {
            (Ok(a), Ok(b)) => -cone_angle(&a.axis(), &b.axis()),
            _ => f64::NEG_INFINITY,
        }
    };
    let (_, negative) = smallest(original, change);
    Verdict {
        eps_min_before,
        far_pass_before,
        mu_before,
        eps_min_after,
        axis_change: -negative,
        tips_unchanged: original.tip_spline() == corrected.tip_spline(),
    }
}

/// SplitMix64: the measurement's own fixed random numbers.
pub(crate) struct Numbers(pub(crate) u64);

impl Numbers {
    pub(crate) fn unit(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        (z ^ (z >> 31)) as f64 / (u64::MAX as f64 + 1.0)
    }

    pub(crate) fn spec(&mut self, dense: bool) -> Spec {
        let x: [f64; 12] = std::array::from_fn(|_| self.unit());
        Spec::from_unit(&x, dense)
    }
}
