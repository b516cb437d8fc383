//! The whole program at a glance ([`crate::cam::job::CamJob::overview`]): the programmed path
//! in the robot's frame with what matters at each point, the singular domains, corrections
//! and slowdowns by their lines, the planned motion over time as each joint's share of its
//! limits, stick figures of the machine along the plan, and the moves that need attention,
//! worst first. Plain data, decimated to counts fixed before the work, every extreme kept:
//! what a report draws and a terminal lists.

use std::collections::HashMap;
use std::ops::ControlFlow;

use serde::Serialize;

use crate::cam::attention::Attention;
use crate::cam::check::ProgramCheck;
use crate::cam::context::Context;
use crate::cam::plan::{PlanSummary, PlanWindow, plan_program};
use crate::math::{Envelope, EnvelopeBucket};
use crate::robot::{Joint, JointLimits, Joints, Robot};

/// The most points of the programmed path an overview keeps: a longer program is decimated
/// to consecutive runs of equal length, each kept as one point.
pub const VIEW_PATH_POINTS: usize = 6000;

/// The most buckets of the planned motion's time line ([`crate::math::Envelope`]).
pub const VIEW_TIME_BUCKETS: usize = 800;

/// The most stick figures of the machine along the plan.
pub const VIEW_FIGURES: usize = 200;

/// A joint as an overview names it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ViewJoint {
    /// Its name for people: `leg U`.
    pub label: &'static str,
    /// Its symbol: `q1`.
    pub symbol: &'static str,
    /// `mm` or `rad`.
    pub unit: &'static str,
    /// Its range, when finite.
    pub range: Option<(f64, f64)>,
    /// Its speed limit, per s.
    pub speed_limit: f64,
    /// Its acceleration limit, per s².
    pub accel_limit: f64,
}

/// A run of consecutive CL points of the programmed path, kept as one point (a single
/// point when the program is short enough): its most singular point, with the run's
/// extremes.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ViewPoint {
    /// The tip of its point with the smallest `eps` (else its first), in {R0}, mm.
    pub p: [f64; 3],
    /// First line of the run.
    pub first_line: u64,
    /// Last line of the run.
    pub last_line: u64,
    /// Whether the motion to a point of the run is a rapid.
    pub rapid: bool,
    /// The smallest `eps` of the run, rad (Eq. 29): `None` when no point has inverse
    /// kinematics.
    pub eps: Option<f64>,
    /// The largest share of a joint's range a point of the run takes: 0 at the middle of
    /// every range, 1 at an end (joints without a finite range count 0).
    pub range_use: f64,
    /// Whether every point of the run is within the robot's reach (inverse kinematics and
    /// the stroke).
    pub reachable: bool,
}

/// What a mark on the path and on the time line is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum MarkKind {
    /// A singular domain found by `check` (Eq. 29).
    SingularDomain,
    /// A stretch whose singular domains the plan corrected.
    Corrected,
    /// A singular domain the correction could not clear.
    DomainLeft,
    /// A stretch the joint limits slowed below its programmed feed.
    Slowed,
    /// A point out of the robot's reach.
    OutOfReach,
}

/// A place in the program worth marking, by its lines.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ViewMark {
    /// What it is.
    pub kind: MarkKind,
    /// Its first line.
    pub first_line: u64,
    /// Its last line.
    pub last_line: u64,
    /// The tip at its first line, in {R0}, mm.
    pub at: Option<[f64; 3]>,
    /// When the plan is there, s: start and end.
    pub t: Option<(f64, f64)>,
    /// Its number: the smallest `eps` (rad) of a domain, the planned share of the programmed
    /// feed of a slowed stretch, the count of domains corrected; 0 otherwise.
    pub value: f64,
}

/// What a bucket of the time line keeps of its first sample.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TimePoint {
    /// The joints.
    pub joints: [f64; 5],
    /// The tip there (forward kinematics), in {R0}, mm; `None` where it did not converge.
    pub tip: Option<[f64; 3]>,
    /// The planned tip's mean speed from here to the next bucket, mm/s.
    pub feed_mm_s: Option<f64>,
}

/// The machine's stick figure at an instant of the plan ([`Robot::figure`]).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MachineFigure {
    /// The instant, s.
    pub t: f64,
    /// Its polylines, in {R0}, mm; the tool last.
    pub lines: Vec<Vec<[f64; 3]>>,
}

/// The planned motion over time.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Timeline {
    /// The cycle time, s.
    pub duration_s: f64,
    /// The control period, s.
    pub period_s: f64,
    /// How many control samples the plan has.
    pub samples: usize,
    /// At most [`VIEW_TIME_BUCKETS`] buckets of three channels per joint, in joint order:
    /// the position as a share of its range (-1 and 1 at the ends, 0 for a joint without a
    /// finite range), the speed and the acceleration as signed shares of their limits (by
    /// the finite differences of [`crate::motion::check_joint_limits`]).
    pub buckets: Vec<EnvelopeBucket<TimePoint>>,
    /// At most [`VIEW_FIGURES`] stick figures, in time order.
    pub figures: Vec<MachineFigure>,
}

/// The whole program at a glance ([`crate::cam::job::CamJob::overview`]).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ProgramView {
    /// The machine's name.
    pub machine: &'static str,
    /// Its joints, in order.
    pub joints: Vec<ViewJoint>,
    /// The direction a view draws upward, in {R0}: against the tool's usual axis
    /// ([`Robot::placement_axis`]), so that the spindle is above the part: `-z0` for the
    /// TriMule, whose tool hangs along `+z0`, `+z` for a table machine.
    pub up: [f64; 3],
    /// `[eps]`, rad.
    pub eps_threshold: f64,
    /// The program's CL points.
    pub cl_points: usize,
    /// The programmed path, at most [`VIEW_PATH_POINTS`] points.
    pub path: Vec<ViewPoint>,
    /// Domains, corrections, slowdowns and points out of reach, by line.
    pub marks: Vec<ViewMark>,
    /// The planned motion; `None` when the plan could not be made ([`ProgramView::plan_error`]).
    pub timeline: Option<Timeline>,
    /// Why there is no plan.
    pub plan_error: Option<String>,
    /// The moves that need attention, the worst first ([`PlanSummary::attention`], else
    /// [`ProgramCheck::attention`]).
    pub attention: Vec<Attention>,
}

/// A joint's position as a signed share of its range: -1 and 1 at the ends, 0 without one.
fn range_share(range: Option<(f64, f64)>, q: f64) -> f64 {
    range.map_or(0.0, |(lo, hi)| (2.0 * q - lo - hi) / (hi - lo))
}

/// The joints' finite ranges.
fn ranges<R: Robot>(robot: &R) -> [Option<(f64, f64)>; 5] {
    std::array::from_fn(|j| {
        let (lo, hi) = robot.machine().joints[j].range;
        (lo.is_finite() && hi.is_finite() && hi > lo).then_some((lo, hi))
    })
}

fn to_array(v: nalgebra::Vector3<f64>) -> [f64; 3] {
    [v.x, v.y, v.z]
}

/// The programmed path decimated to at most `cap` points, and the tip of each line's first
/// point.
fn view_path<R: Robot>(
    job: &Context<'_, R>,
    cap: usize,
) -> (Vec<ViewPoint>, HashMap<u64, [f64; 3]>) {
    let (robot, program, frame) = (job.robot, job.program, job.frame);
    let ranges = ranges(robot);
    let stride = program.points.len().div_ceil(cap.max(1)).max(1);
    let mut at_line = HashMap::new();
    let mut path = Vec::with_capacity(program.points.len().div_ceil(stride));
    for run in program.points.chunks(stride) {
        let mut kept: Option<ViewPoint> = None;
        for point in run {
            let p = to_array(frame.point_to_robot(point.position));
            at_line.entry(point.line).or_insert(p);
            let solution = frame.to_robot(point.position, point.axis).ok().and_then(|pose| {
                robot.inverse(&pose).ok().map(|s| {
                    let within = robot.check_stroke(&s.joints).is_ok();
                    (s, within)
                })
            });
            let eps = solution.as_ref().map(|(s, _)| s.eps);
            let range_use = solution.as_ref().map_or(0.0, |(s, _)| {
                (0..5).map(|j| range_share(ranges[j], s.joints.0[j]).abs()).fold(0.0, f64::max)
            });
            let reachable = solution.as_ref().is_some_and(|(_, within)| *within);
            let this = ViewPoint {
                p,
                first_line: point.line,
                last_line: point.line,
                rapid: point.rapid,
                eps,
                range_use,
                reachable,
            };
            kept = Some(match kept {
                None => this,
                Some(k) => {
                    let more_singular = match (this.eps, k.eps) {
                        (Some(a), Some(b)) => a < b,
                        (Some(_), None) => true,
                        _ => false,
                    };
                    ViewPoint {
                        p: if more_singular { this.p } else { k.p },
                        first_line: k.first_line,
                        last_line: this.last_line,
                        rapid: k.rapid || this.rapid,
                        eps: if more_singular { this.eps } else { k.eps },
                        range_use: k.range_use.max(this.range_use),
                        reachable: k.reachable && this.reachable,
                    }
                }
            });
        }
        path.extend(kept);
    }
    (path, at_line)
}

/// The planned samples as they stream in: each joint's shares of its range and limits into
/// an envelope, and each planned stretch's largest share of a limit.
struct Sampler<'a> {
    limits: &'a JointLimits,
    ranges: [Option<(f64, f64)>; 5],
    period: f64,
    envelope: Envelope<[f64; 5]>,
    /// The sample before the one waiting, if any.
    before: Option<[f64; 5]>,
    /// The last sample handed over: its acceleration waits for the next.
    waiting: Option<(f64, [f64; 5])>,
    /// The planned stretches' times, as they come, with their largest share of a limit.
    spans: Vec<(f64, f64, f64)>,
    cursor: usize,
    samples: usize,
}

impl Sampler<'_> {
    fn push(&mut self, t: f64, q: [f64; 5]) {
        if let Some((tk, here)) = self.waiting.take() {
            self.emit(tk, self.before.unwrap_or(here), here, q);
            self.before = Some(here);
        }
        self.waiting = Some((t, q));
    }

    /// Sample `here` at `t` between `prev` and `next`.
    fn emit(&mut self, t: f64, prev: [f64; 5], here: [f64; 5], next: [f64; 5]) {
        let mut values = [0.0; 15];
        let mut share = 0.0f64;
        for j in 0..5 {
            let speed = (here[j] - prev[j]) / self.period / self.limits.speed[j];
            let accel = (next[j] - 2.0 * here[j] + prev[j])
                / (self.period * self.period)
                / self.limits.accel[j];
            values[3 * j] = range_share(self.ranges[j], here[j]);
            values[3 * j + 1] = speed;
            values[3 * j + 2] = accel;
            share = share.max(speed.abs()).max(accel.abs());
        }
        self.envelope.push(t, &values, || here);
        self.samples += 1;
        let slack = 0.5 * self.period;
        while self.spans.get(self.cursor).is_some_and(|s| t > s.1 + slack) {
            self.cursor += 1;
        }
        if let Some(span) = self.spans.get_mut(self.cursor).filter(|s| t >= s.0 - slack) {
            span.2 = span.2.max(share);
        }
    }

    fn finish(&mut self) {
        if let Some((tk, here)) = self.waiting.take() {
            self.emit(tk, self.before.unwrap_or(here), here, here);
        }
    }
}

/// The time line of the buckets: each first sample's tip and the figures.
fn timeline<R: Robot>(
    robot: &R,
    summary: &PlanSummary,
    period: f64,
    samples: usize,
    buckets: Vec<EnvelopeBucket<[f64; 5]>>,
) -> Timeline {
    let mut seed = robot.home();
    let poses: Vec<_> = buckets
        .iter()
        .map(|b| {
            let solution = robot.forward(&Joints(b.first), &seed).ok()?;
            seed = solution.passive;
            Some((solution.pose, solution.passive))
        })
        .collect();
    let stride = buckets.len().div_ceil(VIEW_FIGURES).max(1);
    let figures = buckets
        .iter()
        .zip(&poses)
        .step_by(stride)
        .filter_map(|(b, pose)| {
            let (pose, passive) = pose.as_ref()?;
            let lines = robot.figure(pose, passive);
            Some(MachineFigure {
                t: b.t0,
                lines: lines.into_iter().map(|l| l.into_iter().map(to_array).collect()).collect(),
            })
        })
        .collect();
    let tips: Vec<Option<[f64; 3]>> =
        poses.iter().map(|p| p.as_ref().map(|(pose, _)| to_array(pose.tip()))).collect();
    let starts: Vec<f64> = buckets.iter().map(|b| b.t0).collect();
    let buckets = buckets
        .into_iter()
        .enumerate()
        .map(|(k, b)| {
            let feed_mm_s = match (tips[k], tips.get(k + 1).copied().flatten()) {
                (Some(a), Some(c)) if starts[k + 1] > starts[k] => {
                    let d = (0..3).map(|i| (c[i] - a[i]).powi(2)).sum::<f64>().sqrt();
                    Some(d / (starts[k + 1] - starts[k]))
                }
                _ => None,
            };
            EnvelopeBucket {
                t0: b.t0,
                t1: b.t1,
                samples: b.samples,
                lo: b.lo,
                hi: b.hi,
                first: TimePoint { joints: b.first, tip: tips[k], feed_mm_s },
            }
        })
        .collect();
    Timeline { duration_s: summary.duration_s, period_s: period, samples, buckets, figures }
}

/// The joints as an overview names them.
fn view_joints<R: Robot>(robot: &R) -> Vec<ViewJoint> {
    let (machine, limits, ranges) = (robot.machine(), robot.limits(), ranges(robot));
    Joint::ALL
        .iter()
        .map(|&joint| {
            let spec = machine.joint(joint);
            ViewJoint {
                label: spec.label,
                symbol: spec.symbol,
                unit: if joint.is_linear() { "mm" } else { "rad" },
                range: ranges[joint.index()],
                speed_limit: limits.speed_of(joint),
                accel_limit: limits.accel_of(joint),
            }
        })
        .collect()
}

/// The tip at a line's first point.
type AtLine = HashMap<u64, [f64; 3]>;

/// What `check` found, as marks: the singular domains and the points out of reach.
fn check_marks(check: &ProgramCheck, at_line: &AtLine) -> Vec<ViewMark> {
    let mark = |kind, first_line, last_line, value| ViewMark {
        kind,
        first_line,
        last_line,
        at: at_line.get(&first_line).copied(),
        t: None,
        value,
    };
    let mut marks = Vec::new();
    for m in check.operations.iter().flat_map(|o| &o.moves) {
        marks.extend(
            m.domains
                .iter()
                .map(|d| mark(MarkKind::SingularDomain, d.first_line, d.last_line, d.eps_min)),
        );
        marks.extend(m.unreachable.iter().map(|p| mark(MarkKind::OutOfReach, p.line, p.line, 0.0)));
    }
    marks
}

/// What the plan did, as marks: the corrections, the domains left and the slowdowns.
fn plan_marks(summary: &PlanSummary, at_line: &AtLine, marks: &mut Vec<ViewMark>) {
    for m in &summary.moves {
        let mark = |kind, first_line, last_line, value| ViewMark {
            kind,
            first_line,
            last_line,
            at: at_line.get(&first_line).copied(),
            t: Some((m.start_t, m.end_t)),
            value,
        };
        if m.domains_corrected > 0 {
            #[allow(clippy::cast_precision_loss)]
            let count = m.domains_corrected as f64;
            marks.push(mark(MarkKind::Corrected, m.first_line, m.last_line, count));
        }
        marks.extend(
            m.domains_left
                .iter()
                .map(|d| mark(MarkKind::DomainLeft, d.first_line, d.last_line, d.eps_min)),
        );
        if m.slowed() {
            let share = m.feed_share().unwrap_or(1.0);
            marks.push(mark(MarkKind::Slowed, m.first_line, m.last_line, share));
        }
    }
}

/// The overview of a checked program: the path, the plan (made here, without its samples
/// kept), the marks and the moves that need attention.
pub(crate) fn overview<R: Robot + Sync>(job: &Context<'_, R>, check: &ProgramCheck) -> ProgramView {
    let robot = job.robot;
    let (path, at_line) = view_path(job, VIEW_PATH_POINTS);
    let mut marks = check_marks(check, &at_line);
    let period = job.settings.periods.control;
    let mut sampler = Sampler {
        limits: robot.limits(),
        ranges: ranges(robot),
        period,
        envelope: Envelope::new(15, VIEW_TIME_BUCKETS),
        before: None,
        waiting: None,
        spans: Vec::new(),
        cursor: 0,
        samples: 0,
    };
    let plan = plan_program(job, false, None, &mut |window: &PlanWindow<'_>| {
        sampler.spans.extend(window.moves.iter().map(|m| (m.start_t, m.end_t, 0.0)));
        for (t, q) in window.new_samples() {
            sampler.push(*t, q.0);
        }
        ControlFlow::Continue(())
    });
    sampler.finish();
    let (timeline, plan_error, attention) = match plan {
        Ok(summary) => {
            plan_marks(&summary, &at_line, &mut marks);
            let shares: Vec<f64> = sampler.spans.iter().map(|s| s.2).collect();
            let attention = summary.attention(Some(&shares));
            let samples = sampler.samples;
            let buckets = sampler.envelope.finish();
            (Some(timeline(robot, &summary, period, samples, buckets)), None, attention)
        }
        Err(e) => (None, Some(e.to_string()), check.attention()),
    };
    ProgramView {
        machine: robot.machine().name,
        joints: view_joints(robot),
        up: to_array(-robot.placement_axis().into_inner()),
        eps_threshold: job.settings.correction.eps_threshold,
        cl_points: job.program.points.len(),
        path,
        marks,
        timeline,
        plan_error,
        attention,
    }
}
