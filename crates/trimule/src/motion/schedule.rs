//! The feed scheduled within every joint's limits along a path: the TOPP-RA grid built by
//! inverse kinematics, checked at the control period.

use crate::motion::limits::{LimitViolation, check_joint_limits_of};
use crate::motion::topp::{Solved, time_optimal_schedule_scaled};
use crate::motion::trajectory::sample_profile;
use crate::motion::{
    ArcLength, FeedProfile, FeedSteps, GridPoint, LimitKind, LimitReport, MotionError, Schedule,
    ScheduleLimits, Trajectory, TrajectorySample, Trapezoid, check_joint_limits, joint_trajectory,
    sample_times, time_optimal_schedule_with_feeds,
};
use crate::path::ToolPath;
use crate::robot::{JointLimits, Joints, Robot};

/// Settings of the joint-limited feed schedule.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ScheduleSettings {
    /// Programmed feed `F`, mm/s.
    pub feed: f64,
    /// Path acceleration `A`, mm/s².
    pub path_accel: f64,
    /// Longest grid step along the path, mm.
    pub max_step_mm: f64,
    /// Largest change of a leg between grid points, mm.
    pub leg_resolution_mm: f64,
    /// Largest change of a wrist angle between grid points, rad.
    pub angle_resolution_rad: f64,
    /// Step of the central differences that give `q'(s)` and `q''(s)`, mm.
    pub derivative_step_mm: f64,
    /// The fraction of each joint limit planned for; below 1 it leaves room for the
    /// discretisation and for the controller.
    pub limit_fraction: f64,
    /// The control period the schedule is checked at: sampled there, the joints must keep
    /// within their (full) limits, less [`CHECK_MARGIN`]. Around each sample still over a limit the grid is first
    /// refined (`max_refinements` times), then the time is scaled locally: the limits planned
    /// for at the grid points there are lowered by the excess, and the schedule computed
    /// again, until no sample is over (at most 16 rounds, then 4 of the whole stretch, down to
    /// 0.1 % of the limits; a sample still over is [`MotionError::LimitNotMet`]). `None` skips
    /// the check.
    pub check_period: Option<f64>,
    /// At most this many halvings of the grid segments around the samples over a limit; each
    /// at most doubles the grid.
    pub max_refinements: usize,
    /// The most samples one check of a schedule may take ([`MotionError::TooManySamples`]
    /// beyond, before they are taken): a schedule at a small share of the joint limits can
    /// take far longer than its programmed feed says (10^7 by default).
    pub max_samples: usize,
}

impl Default for ScheduleSettings {
    /// The paper's `F = 20 mm/s` and `A = 200 mm/s^2`; grid steps of at most 0.1 mm, 0.08 mm
    /// of leg and 2 mrad of wrist; derivatives over 1 um; 99 % of each limit, leaving room
    /// for the discretisation (the constraints hold at the grid points, not between them);
    /// checked at the 10 ms control period, refined up to 3 times, then scaled locally.
    fn default() -> Self {
        Self {
            feed: 20.0,
            path_accel: 200.0,
            max_step_mm: 0.1,
            leg_resolution_mm: 0.08,
            angle_resolution_rad: 2e-3,
            derivative_step_mm: 1e-3,
            limit_fraction: 0.99,
            check_period: Some(0.01),
            max_refinements: 3,
            max_samples: 10_000_000,
        }
    }
}

/// The fastest feed along `path` that keeps every joint within its speed and acceleration
/// limits, the feed within `F` and the path acceleration within `A`, from rest to rest
/// (TOPP-RA, [`time_optimal_schedule`](crate::motion::time_optimal_schedule)), and the grid it was computed on.
///
/// The grid is adaptive: from each point the next is as far as the joint derivatives there
/// allow (`|q'| ds` and `|q''| ds^2 / 2` within the resolutions, and at most `max_step_mm`),
/// halved again when the derivatives at the new point would have asked for less than half.
/// Near the singular axis, where the C axis and the legs move fastest, it gets dense by
/// itself. The derivatives are central differences of inverse kinematics along the arc length.
///
/// # Errors
/// [`MotionError::KinematicsAlongPath`] where a pose along the path has no inverse kinematics (a
/// singular path must be corrected first); [`MotionError::LimitNotMet`] where a joint stays
/// over a limit at `check_period` with the motion there slowed as far as the local time
/// scaling goes (a jump of the C axis at an uncorrected singular pass, say);
/// [`MotionError::InvalidSettings`].
///
/// ```
/// use trimule::{PaperCase, TriMule};
/// use trimule::motion::{ArcLength, FeedProfile, ScheduleSettings, schedule_feed};
/// use trimule::path::{CorrectionSettings, correct_path};
/// let robot = TriMule::default();
/// let path = correct_path(&robot, &PaperCase::default().tool_path()?, &CorrectionSettings::default())?.path;
/// let arc = ArcLength::new(path.tip_spline())?;
/// let (schedule, _grid) = schedule_feed(&robot, &path, &arc, &ScheduleSettings::default())?;
/// assert!(schedule.duration() > arc.length() / 20.0);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn schedule_feed<R: Robot>(
    robot: &R,
    path: &ToolPath,
    arc_length: &ArcLength,
    settings: &ScheduleSettings,
) -> Result<(Schedule, Vec<GridPoint>), MotionError> {
    schedule_feed_along(robot, path, arc_length, settings, &FeedSteps::constant(settings.feed))
}

/// [`schedule_feed`] with the programmed feed stepping along the path: at every grid point
/// the feed is held to the one in force there (and to `settings.feed`), and the grid has a
/// point at every change, so the whole motion keeps within the feed in force.
///
/// # Errors
/// As [`schedule_feed`].
///
/// ```
/// use trimule::{PaperCase, TriMule};
/// use trimule::motion::{ArcLength, FeedSteps, ScheduleSettings, schedule_feed_along};
/// use trimule::path::{CorrectionSettings, correct_path};
/// let robot = TriMule::default();
/// let path = correct_path(&robot, &PaperCase::default().tool_path()?, &CorrectionSettings::default())?.path;
/// let arc = ArcLength::new(path.tip_spline())?;
/// // 5 mm/s on the first 20 mm, then 20 mm/s.
/// let feeds = FeedSteps::from_ends(&[(20.0, 5.0), (arc.length(), 20.0)])?;
/// let (schedule, grid) = schedule_feed_along(&robot, &path, &arc, &ScheduleSettings::default(), &feeds)?;
/// assert!(grid.iter().any(|p| p.s == 20.0));
/// let slow = schedule.grid_s().iter().zip(schedule.feeds()).filter(|(s, _)| **s <= 20.0);
/// assert!(slow.clone().count() > 10 && slow.clone().all(|(_, f)| f <= 5.0 + 1e-9));
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn schedule_feed_along<R: Robot>(
    robot: &R,
    path: &ToolPath,
    arc_length: &ArcLength,
    settings: &ScheduleSettings,
    feeds: &FeedSteps,
) -> Result<(Schedule, Vec<GridPoint>), MotionError> {
    if settings.check_period.is_none() {
        let (planned, grid) = planned_grid(robot, path, arc_length, settings, feeds)?;
        return Ok((time_optimal_schedule_with_feeds(&grid, &planned, feeds)?, grid));
    }
    let checked = schedule_feed_checked(robot, path, arc_length, settings, feeds)?;
    Ok((checked.schedule, checked.grid))
}

/// A schedule checked at the control period, with the joint trajectory it was checked on.
#[derive(Debug, Clone, PartialEq)]
pub struct CheckedSchedule<P> {
    /// The schedule.
    pub schedule: Schedule,
    /// The grid it was computed on.
    pub grid: Vec<GridPoint>,
    /// Its joint trajectory at the check period: every sample within the joint limits.
    pub trajectory: Trajectory<P>,
}

/// [`schedule_feed_along`], with the trajectory at `settings.check_period` that the last
/// check took (the caller need not sample it again).
///
/// The segments the first schedule takes more than half the period over, below the feed in
/// force, are cut first (into at most 4 parts each), and the schedule on that grid is checked
/// over the whole path. After a refinement or a local scaling only the samples where the new
/// schedule differs from the one before (and as many samples more each way as a zone of
/// violations reaches) are taken and checked; once they are within the limits, the whole
/// trajectory is sampled and checked again, since later samples fall at other arc lengths than
/// before. A schedule is returned only after a check of every sample.
///
/// # Errors
/// As [`schedule_feed`]; [`MotionError::InvalidSettings`] without a check period.
///
/// ```
/// use trimule::{PaperCase, TriMule};
/// use trimule::motion::{ArcLength, FeedProfile, FeedSteps, ScheduleSettings, check_joint_limits, joint_trajectory, schedule_feed_checked};
/// use trimule::path::{CorrectionSettings, correct_path};
/// use trimule::robot::Robot;
/// let robot = TriMule::default();
/// let path = correct_path(&robot, &PaperCase::default().tool_path()?, &CorrectionSettings::default())?.path;
/// let arc = ArcLength::new(path.tip_spline())?;
/// let settings = ScheduleSettings::default();
/// let checked = schedule_feed_checked(&robot, &path, &arc, &settings, &FeedSteps::constant(20.0))?;
/// let report = check_joint_limits(&checked.trajectory.joints(), 0.01, robot.limits());
/// assert_eq!(report.samples_in_violation, 0);
/// assert!(checked.trajectory.samples.last().unwrap().t >= checked.schedule.duration() - 1e-9);
/// // The trajectory of the schedule returned, sampled from the start.
/// assert_eq!(checked.trajectory, joint_trajectory(&robot, &path, &arc, &checked.schedule, 0.01)?);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn schedule_feed_checked<R: Robot>(
    robot: &R,
    path: &ToolPath,
    arc_length: &ArcLength,
    settings: &ScheduleSettings,
    feeds: &FeedSteps,
) -> Result<CheckedSchedule<R::Passive>, MotionError> {
    let Some(period) = settings.check_period else {
        return Err(MotionError::InvalidSettings {
            reason: "a checked schedule needs a check period".into(),
        });
    };
    let (planned, first_grid) = planned_grid(robot, path, arc_length, settings, feeds)?;
    // The speed and acceleration alone, a margin under them that rounding cannot cross: a
    // jerk limit is the jerk-limited time law's (crate::motion::jerk_limited_motion), which
    // starts from this schedule.
    let limits = &JointLimits { jerk: None, ..robot.limits().scaled(1.0 - CHECK_MARGIN) };
    // Segments that take longer than a share of the control period are cut first: there the
    // constant path acceleration per segment is far from the optimum's, and between the
    // grid points the joints leave their limits.
    let unit = vec![1.0; first_grid.len()];
    let first = time_optimal_schedule_scaled(&first_grid, &planned, feeds, &|_| 1.0, None)?;
    let mut grid = split_long_segments(
        robot,
        path,
        arc_length,
        settings,
        feeds,
        (&first_grid, &first),
        SEGMENT_SHARE * period,
    )?;
    // The share of the planned limits each grid point keeps: 1 until the local time scaling
    // lowers it around a sample still over a limit.
    let mut scale = vec![1.0; grid.len()];
    let mut round: usize = 0;
    // The schedule before the last refinement or scaling, with its grid and scale: the new
    // one takes over its passes where they agree, and where it differs is checked first.
    let mut before: Option<(Vec<GridPoint>, Vec<f64>, Schedule)> = Some((first_grid, unit, first));
    loop {
        let solved =
            before.as_ref().map(|(grid, scale, schedule)| Solved { grid, scale, schedule });
        let schedule =
            time_optimal_schedule_scaled(&grid, &planned, feeds, &|i| scale[i], solved.as_ref())?;
        within_samples(schedule.duration(), period, settings.max_samples)?;
        let mut checks = match before.take() {
            Some((_, _, before)) => {
                check_changes(robot, path, arc_length, &schedule, &before, period, limits)?
            }
            None => Vec::new(),
        };
        if checks.iter().all(|c| c.report.violations.is_empty()) {
            let trajectory = joint_trajectory(robot, path, arc_length, &schedule, period)?;
            let report = check_joint_limits(&trajectory.joints(), period, limits);
            if report.violations.is_empty() {
                return Ok(CheckedSchedule { schedule, grid, trajectory });
            }
            checks = vec![Check { samples: trajectory.samples, report }];
        }
        // The zones widen by a sample each way with every round of scaling: a violation that
        // moves to the edge of the slowed stretch is taken in with it.
        let scalings = round.saturating_sub(settings.max_refinements);
        let zones = violation_zones(&checks, scalings.min(MAX_WIDENING));
        // A joint at its limit over a long stretch (a plateau between grid points a hair over
        // it): lowered a zone at a time, the violation only moves to the next sample.
        let binding = (scalings >= CRAWLING).then_some((&schedule, &planned));
        let old_scale = scale.clone();
        let (progress, old_grid) = if round < settings.max_refinements {
            let (refined, refined_scale) =
                refine_grid(robot, path, arc_length, settings, &grid, &scale, &zones)?;
            scale = refined_scale;
            (true, std::mem::replace(&mut grid, refined))
        } else {
            let local = round < settings.max_refinements + MAX_SCALINGS;
            let lowered = if local {
                scale_zones(&grid, &mut scale, &zones, binding)
            } else {
                round < settings.max_refinements + MAX_SCALINGS + WHOLE_SCALINGS
                    && scale_whole(&mut scale, &zones)
            };
            (lowered, grid.clone())
        };
        if !progress {
            // The worst sample left, and where it is.
            let (worst, s_mm) = checks
                .iter()
                .flat_map(|c| c.report.violations.iter().map(|v| (v, c.samples[v.index].state.s)))
                .max_by(|(a, _), (b, _)| {
                    (a.value.abs() / a.limit).total_cmp(&(b.value.abs() / b.limit))
                })
                .expect("a violation");
            return Err(limit_not_met(robot, &grid, &scale, settings, worst, s_mm));
        }
        before = Some((old_grid, old_scale, schedule));
        round += 1;
    }
}

/// [`MotionError::TooManySamples`] when a motion of `duration` s sampled every `period` s would
/// take more than `cap` samples.
pub(crate) fn within_samples(duration: f64, period: f64, cap: usize) -> Result<(), MotionError> {
    let samples = duration / period + 1.0;
    #[allow(clippy::cast_precision_loss)]
    if samples <= cap as f64 {
        Ok(())
    } else {
        Err(MotionError::TooManySamples { duration_s: duration, period_s: period, samples, cap })
    }
}

/// The share of each limit a checked schedule keeps every sample under: the plan checks its
/// joined motion again, and where stretches and rapids meet its finite differences are formed
/// from other samples than the schedule's own check took; rounding (some 1e-9 of a limit at a
/// 1 ms period: a rapid of `nx-3_PAZ_125_N2.cls` at 100 % of the C axis's acceleration was
/// over by 1.2e-9) cannot cross a margin a thousand times as wide.
pub const CHECK_MARGIN: f64 = 1e-6;

/// Samples of a stretch of a trajectory and their limit check (indices from the first).
struct Check<P> {
    samples: Vec<TrajectorySample<P>>,
    report: LimitReport,
}

/// How many samples beyond each end of a span where the schedule changed are checked with
/// it: the zones of [`violation_zones`] reach that far.
const WINDOW_MARGIN: usize = MAX_WIDENING + 2;

/// The samples of `schedule` where it differs from `before` ([`Schedule::changed_since`]),
/// [`WINDOW_MARGIN`] more each way, checked against the limits, window by window.
fn check_changes<R: Robot>(
    robot: &R,
    path: &ToolPath,
    arc_length: &ArcLength,
    schedule: &Schedule,
    before: &Schedule,
    period: f64,
    limits: &JointLimits,
) -> Result<Vec<Check<R::Passive>>, MotionError> {
    let times = sample_times(schedule, period)?;
    let last = times.len() - 1;
    let mut windows: Vec<(usize, usize)> = Vec::new();
    for (from, to) in schedule.changed_since(before) {
        #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
        let (first, end) = ((from / period).floor() as usize, (to / period).ceil() as usize);
        let window = (first.saturating_sub(WINDOW_MARGIN), (end + WINDOW_MARGIN).min(last));
        match windows.last_mut() {
            Some(previous) if window.0 <= previous.1 + 1 => previous.1 = previous.1.max(window.1),
            _ => windows.push(window),
        }
    }
    windows
        .into_iter()
        .map(|(first, end)| {
            let samples = sample_profile(robot, path, arc_length, schedule, &times[first..=end])?;
            let joints: Vec<Joints> = samples.iter().map(|s| s.solution.joints).collect();
            // A window's first and last samples are checked only at the ends of the motion:
            // elsewhere their neighbours outside it are not sampled.
            let checked = usize::from(first > 0)..joints.len() - usize::from(end < last);
            let report = check_joint_limits_of(&joints, period, limits, checked);
            Ok(Check { samples, report })
        })
        .collect()
}

/// The planned limits and the adaptive grid of [`schedule_feed_along`], its settings checked.
fn planned_grid<R: Robot>(
    robot: &R,
    path: &ToolPath,
    arc_length: &ArcLength,
    settings: &ScheduleSettings,
    feeds: &FeedSteps,
) -> Result<(ScheduleLimits, Vec<GridPoint>), MotionError> {
    let resolution = [
        settings.leg_resolution_mm,
        settings.leg_resolution_mm,
        settings.leg_resolution_mm,
        settings.angle_resolution_rad,
        settings.angle_resolution_rad,
    ];
    let positive = |v: f64| v.is_finite() && v > 0.0;
    if !(resolution.iter().all(|&r| positive(r))
        && positive(settings.max_step_mm)
        && positive(settings.derivative_step_mm)
        && positive(settings.limit_fraction)
        && settings.check_period.is_none_or(positive))
    {
        return Err(MotionError::InvalidSettings {
            reason: "grid resolutions, steps and the limit fraction must be positive".into(),
        });
    }
    let planned = planned_limits(robot.limits(), settings);
    // Every knot is a grid point: a short knot span is where the spline turns sharply (a
    // tool-axis corner within 0.05 mm, say); a step over it would not see the joints' motion
    // inside, a step from its end sees it and shortens by itself.
    let mut stops: Vec<f64> =
        path.tip_spline().knots().iter().map(|&u| arc_length.s_at(u)).collect();
    stops.extend_from_slice(feeds.changes());
    stops.sort_by(f64::total_cmp);
    stops.dedup();
    let grid = build_grid(robot, path, arc_length, settings, &resolution, &stops)?;
    Ok((planned, grid))
}

/// [`MotionError::LimitNotMet`] for the `worst` violation left, `s_mm` along the path, where
/// the grid's points plan for `scale` of `settings`' share of the limits.
pub(crate) fn limit_not_met<R: Robot>(
    robot: &R,
    grid: &[GridPoint],
    scale: &[f64],
    settings: &ScheduleSettings,
    worst: &LimitViolation,
    s_mm: f64,
) -> MotionError {
    let at = grid.partition_point(|p| p.s < s_mm).min(grid.len() - 1);
    let (j, limits) = (worst.joint.index(), robot.limits());
    MotionError::LimitNotMet {
        s_mm,
        joint: worst.joint,
        name: robot.machine().joint(worst.joint).name,
        kind: worst.kind,
        value: worst.value,
        // The joint's own limit, not the margin under it the schedule was checked against.
        limit: match worst.kind {
            LimitKind::Speed => limits.speed[j],
            LimitKind::Accel => limits.accel[j],
            LimitKind::Jerk => limits.jerk.map_or(worst.limit, |jerk| jerk[j]),
        },
        min_scale: scale[at] * settings.limit_fraction,
    }
}

/// The limits a schedule plans for: `settings.limit_fraction` of the joints' speed and
/// acceleration limits, the programmed feed and the path acceleration.
pub(crate) fn planned_limits(limits: &JointLimits, settings: &ScheduleSettings) -> ScheduleLimits {
    ScheduleLimits {
        speed: limits.speed.map(|v| v * settings.limit_fraction),
        accel: limits.accel.map(|a| a * settings.limit_fraction),
        feed: settings.feed,
        path_accel: settings.path_accel,
    }
}

/// A grid segment takes at most this share of the check period after the first schedule.
const SEGMENT_SHARE: f64 = 0.5;
/// A long segment is cut into at most this many.
const MAX_CUTS: usize = 4;
/// A feed at this share of the one in force or more is cruising: no joint holds it back.
const CRUISING: f64 = 0.99;

/// The grid of `schedule` with every segment it takes longer than `longest` over, below the
/// feed in force at either end (where a joint's limit or the path acceleration holds the
/// tool back; at the programmed feed a finer grid changes nothing), cut into equal parts
/// that take about `longest` each (at most [`MAX_CUTS`], none shorter than
/// [`MIN_REFINED_STEP`]): at most `duration / longest` new points, and 3 per segment.
fn split_long_segments<R: Robot>(
    robot: &R,
    path: &ToolPath,
    arc_length: &ArcLength,
    settings: &ScheduleSettings,
    feeds: &FeedSteps,
    (grid, schedule): (&[GridPoint], &Schedule),
    longest: f64,
) -> Result<Vec<GridPoint>, MotionError> {
    let (t, feed) = (schedule.grid_t(), schedule.feeds());
    let held = |i: usize| feed[i] < CRUISING * feeds.at(grid[i].s).min(settings.feed);
    let parts: Vec<usize> = grid
        .windows(2)
        .enumerate()
        .map(|(i, pair)| {
            let (dt, ds) = (t[i + 1] - t[i], pair[1].s - pair[0].s);
            if dt <= longest || !(held(i) || held(i + 1)) {
                return 1;
            }
            #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
            let parts = ((dt / longest).ceil().min(MAX_CUTS as f64) as usize)
                .min((ds / MIN_REFINED_STEP) as usize)
                .max(1);
            parts
        })
        .collect();
    cut_segments(robot, path, arc_length, settings, grid, &parts)
}

/// The grid with segment `i` cut into `parts[i]` equal parts, the joint derivatives taken at
/// every new point.
fn cut_segments<R: Robot>(
    robot: &R,
    path: &ToolPath,
    arc_length: &ArcLength,
    settings: &ScheduleSettings,
    grid: &[GridPoint],
    parts: &[usize],
) -> Result<Vec<GridPoint>, MotionError> {
    let added: usize = parts.iter().map(|n| n.saturating_sub(1)).sum();
    let mut new_grid = Vec::with_capacity(grid.len() + added);
    for (pair, &n) in grid.windows(2).zip(parts) {
        new_grid.push(pair[0]);
        let ds = pair[1].s - pair[0].s;
        for k in 1..n {
            #[allow(clippy::cast_precision_loss)]
            let s = pair[0].s + ds * k as f64 / n as f64;
            new_grid.push(joint_derivatives(
                robot,
                path,
                arc_length,
                s,
                settings.derivative_step_mm,
            )?);
        }
    }
    new_grid.extend(grid.last());
    Ok(new_grid)
}

/// Rounds of local time scaling after the refinements, at most.
const MAX_SCALINGS: usize = 16;
/// Rounds of time scaling of the whole stretch after the local ones, at most.
const WHOLE_SCALINGS: usize = 4;
/// The zones of the scaling widen by at most this many samples each way.
const MAX_WIDENING: usize = 8;
/// The local time scaling keeps at least this share of the planned limits: a sample still
/// over a limit below it is not the discretisation's doing, and is an error.
const MIN_SCALE: f64 = 1e-3;
/// A grid segment shorter than this is not halved again, mm.
const MIN_REFINED_STEP: f64 = 1e-5;

/// After this many rounds of local time scaling a zone takes in the whole stretch where its
/// joint's limit binds ([`binding_stretch`]).
const CRAWLING: usize = 3;

/// A joint's planned speed or acceleration at this share of its planned limit or more binds.
const BINDING: f64 = 0.98;

/// A stretch of arc length whose motion makes samples over a limit, with the factor that
/// would bring the worst of them back to its limit, and its joint and limit.
#[derive(Debug, Clone, Copy)]
struct Zone {
    from: f64,
    to: f64,
    factor: f64,
    joint: usize,
    kind: LimitKind,
}

/// The zones of the samples over a limit: from the sample before each to the sample after it
/// (the finite differences reach that far), `widen` more samples each way, merged where they
/// overlap (the worst violation's factor, joint and limit kept).
fn violation_zones<P>(checks: &[Check<P>], widen: usize) -> Vec<Zone> {
    let mut zones: Vec<Zone> = Vec::new();
    for Check { samples, report } in checks {
        let at = |k: usize| samples[k.min(samples.len() - 1)].state.s;
        zones.extend(report.violations.iter().map(|v| {
            let (from, to) = (v.index.saturating_sub(1 + widen), v.index + 1 + widen);
            let factor = v.limit / v.value.abs();
            Zone { from: at(from), to: at(to), factor, joint: v.joint.index(), kind: v.kind }
        }));
    }
    zones.sort_by(|a, b| a.from.total_cmp(&b.from));
    let mut merged: Vec<Zone> = Vec::with_capacity(zones.len());
    for z in zones {
        match merged.last_mut() {
            Some(last) if z.from <= last.to => {
                last.to = last.to.max(z.to);
                if z.factor < last.factor {
                    (last.factor, last.joint, last.kind) = (z.factor, z.joint, z.kind);
                }
            }
            _ => merged.push(z),
        }
    }
    merged
}

/// The grid points `first..=last` around a zone: the last at or before its start to the first
/// at or after its end, whose constraints shape the motion inside it.
fn zone_points(grid: &[GridPoint], zone: &Zone) -> (usize, usize) {
    let first = grid.partition_point(|p| p.s <= zone.from).saturating_sub(1);
    let last = grid.partition_point(|p| p.s < zone.to).min(grid.len() - 1);
    (first, last)
}

/// The grid points around `zone` on either side where its joint's limit binds in `schedule`
/// ([`BINDING`] of what is planned there, or more), with the zone's own: a stretch held at a
/// joint's limit.
fn binding_stretch(
    grid: &[GridPoint],
    schedule: &Schedule,
    planned: &ScheduleLimits,
    scale: &[f64],
    zone: &Zone,
) -> (usize, usize) {
    let (x, n, j) = (schedule.grid_x(), grid.len() - 1, zone.joint);
    let binds = |i: usize| {
        let p = &grid[i];
        let used = match zone.kind {
            LimitKind::Speed => p.dq[j].abs() * x[i].sqrt() / planned.speed[j],
            LimitKind::Accel => {
                let k = i.min(n - 1);
                let u = (x[k + 1] - x[k]) / (2.0 * (grid[k + 1].s - grid[k].s));
                (p.dq[j] * u + p.ddq[j] * x[i]).abs() / planned.accel[j]
            }
            // The schedule is checked without the jerk limits (the jerk-limited time law's):
            // no zone of it is a jerk's.
            LimitKind::Jerk => 0.0,
        };
        used >= BINDING * scale[i]
    };
    let (mut first, mut last) = zone_points(grid, zone);
    while first > 0 && binds(first - 1) {
        first -= 1;
    }
    while last < n && binds(last + 1) {
        last += 1;
    }
    (first, last)
}

/// Local time scaling: every grid point around a zone keeps its share of the limits times the
/// zone's factor (its square for a point lowered before and still over; and 1 % less), down
/// to [`MIN_SCALE`]. Slower there, the motion takes
/// longer over the zone alone; the backward pass brakes for it beforehand. With `binding`
/// (the schedule and its planned limits), the points beside a zone where its joint's limit
/// binds ([`binding_stretch`]) are lowered too, by the zone's factor but no more than to
/// [`BINDING`] (and 1 % less).
/// Whether any share was lowered (none is, once every zone is at the floor).
fn scale_zones(
    grid: &[GridPoint],
    scale: &mut [f64],
    zones: &[Zone],
    binding: Option<(&Schedule, &ScheduleLimits)>,
) -> bool {
    let mut lowered = false;
    let mut lower = |s: &mut f64, factor: f64| {
        let new = (*s * factor * 0.99).max(MIN_SCALE);
        lowered |= new < *s;
        *s = new;
    };
    for zone in zones {
        let (first, last) = zone_points(grid, zone);
        if let Some((schedule, planned)) = binding {
            let (from, to) = binding_stretch(grid, schedule, planned, scale, zone);
            let factor = zone.factor.max(BINDING);
            for i in (from..first).chain(last + 1..=to) {
                lower(&mut scale[i], factor);
            }
        }
        for s in &mut scale[first..=last] {
            // A point lowered before and still over: the excess falls only as the square
            // root of the share where the joint's path has a kink (a velocity step between
            // grid points grows with the feed, not its square), so lower it by the square.
            let factor = if *s < 1.0 { zone.factor * zone.factor } else { zone.factor };
            lower(s, factor);
        }
    }
    lowered
}

/// Time scaling of the whole stretch, where the local rounds left a sample over: every grid
/// point keeps its share times the square of the worst zone's factor (and 1 % less), down to
/// [`MIN_SCALE`]. A time law slowed by `k` has `k^2` the accelerations everywhere, so the
/// sample the local zones chased from grid point to grid point (a tool axis sweeping back
/// over a plateau at 1 ms, whose A axis stayed 0.16 % over after 16 rounds) falls under
/// with the rest. Whether any share was lowered.
fn scale_whole(scale: &mut [f64], zones: &[Zone]) -> bool {
    let factor = zones.iter().map(|z| z.factor).fold(1.0, f64::min);
    let mut lowered = false;
    for s in scale {
        let new = (*s * factor * factor * 0.99).max(MIN_SCALE);
        lowered |= new < *s;
        *s = new;
    }
    lowered
}

/// The grid with every segment around a zone halved (down to [`MIN_REFINED_STEP`]), the new
/// points keeping the lower scale of their neighbours.
fn refine_grid<R: Robot>(
    robot: &R,
    path: &ToolPath,
    arc_length: &ArcLength,
    settings: &ScheduleSettings,
    grid: &[GridPoint],
    scale: &[f64],
    zones: &[Zone],
) -> Result<(Vec<GridPoint>, Vec<f64>), MotionError> {
    let mut parts = vec![1; grid.len().saturating_sub(1)];
    for zone in zones {
        let (first, last) = zone_points(grid, zone);
        for i in first..last {
            parts[i] = if grid[i + 1].s - grid[i].s > MIN_REFINED_STEP { 2 } else { 1 };
        }
    }
    let new_grid = cut_segments(robot, path, arc_length, settings, grid, &parts)?;
    let mut new_scale = Vec::with_capacity(new_grid.len());
    for (i, &n) in parts.iter().enumerate() {
        new_scale.push(scale[i]);
        if n == 2 {
            new_scale.push(scale[i].min(scale[i + 1]));
        }
    }
    new_scale.extend(scale.last());
    Ok((new_grid, new_scale))
}

/// The adaptive grid: from each point the next is as far as the joint derivatives there
/// allow, halved again when the new point's derivatives would have asked for less than half;
/// a step never passes one of `stops` (the knots and the changes of the programmed feed), it
/// ends there. A path of one step gets its midpoint too: at rest at both ends, the tool must
/// speed up and brake inside.
fn build_grid<R: Robot>(
    robot: &R,
    path: &ToolPath,
    arc_length: &ArcLength,
    settings: &ScheduleSettings,
    resolution: &[f64; 5],
    stops: &[f64],
) -> Result<Vec<GridPoint>, MotionError> {
    let length = arc_length.length();
    let derivatives =
        |s: f64| joint_derivatives(robot, path, arc_length, s, settings.derivative_step_mm);
    let step_for = |p: &GridPoint| {
        (0..5).fold(settings.max_step_mm, |step, j| {
            let by_speed = resolution[j] / p.dq[j].abs();
            let by_curvature = (2.0 * resolution[j] / p.ddq[j].abs()).sqrt();
            step.min(by_speed).min(by_curvature)
        })
    };
    // Below this a step makes no progress in double precision along the path.
    let min_step = (length * 1e-12).max(1e-9);
    let mut grid = vec![derivatives(0.0)?];
    while grid[grid.len() - 1].s < length {
        let here = grid[grid.len() - 1];
        let stop =
            stops.get(stops.partition_point(|&c| c <= here.s)).map_or(length, |&c| c.min(length));
        let mut step = step_for(&here).max(min_step);
        let next = loop {
            let candidate = derivatives((here.s + step).min(stop))?;
            if step <= min_step || step_for(&candidate) >= 0.5 * step {
                break candidate;
            }
            step *= 0.5;
        };
        grid.push(next);
    }
    // From rest to rest the feed must rise somewhere inside: a path of one step (shorter
    // than `max_step_mm`, a micro-segment between two corners) gets its midpoint, where the
    // tool turns from speeding up to braking (the stop-and-go of a stage at rest at both
    // ends, which TOPP-RA's constant path acceleration per segment cannot give).
    if grid.len() == 2 {
        let middle = derivatives(0.5 * length)?;
        grid.insert(1, middle);
    }
    Ok(grid)
}

/// Joint values at arc length `s`, with the wrist angles on the branch nearest `reference`.
fn joints_at<R: Robot>(
    robot: &R,
    path: &ToolPath,
    arc_length: &ArcLength,
    s: f64,
    reference: Option<&Joints>,
) -> Result<[f64; 5], MotionError> {
    let u = arc_length.u_at(s);
    let pose = path.pose_at(u).map_err(|source| MotionError::PathAlongPath { s_mm: s, source })?;
    let mut joints = robot
        .inverse(&pose)
        .map_err(|source| MotionError::KinematicsAlongPath { s_mm: s, source })?
        .joints;
    if let Some(r) = reference {
        joints.unwrap_rotary_near(r);
    }
    Ok(joints.to_array())
}

/// `q'(s)` and `q''(s)` by central differences over `h`, one-sided at the ends of the path.
fn joint_derivatives<R: Robot>(
    robot: &R,
    path: &ToolPath,
    arc_length: &ArcLength,
    s: f64,
    h: f64,
) -> Result<GridPoint, MotionError> {
    let length = arc_length.length();
    let h = h.min(0.25 * length);
    // Centre the three-point stencil inside the path.
    let centre = s.clamp(h, length - h);
    let q0 = joints_at(robot, path, arc_length, centre, None)?;
    let reference = Joints::from_array(q0);
    let qm = joints_at(robot, path, arc_length, centre - h, Some(&reference))?;
    let qp = joints_at(robot, path, arc_length, centre + h, Some(&reference))?;
    // At the ends the stencil is shifted by `offset`; the first derivative is taken at s
    // itself from the quadratic through the three points.
    let offset = s - centre;
    let ddq: [f64; 5] = std::array::from_fn(|j| (qp[j] - 2.0 * q0[j] + qm[j]) / (h * h));
    let dq: [f64; 5] = std::array::from_fn(|j| (qp[j] - qm[j]) / (2.0 * h) + ddq[j] * offset);
    Ok(GridPoint { s, dq, ddq })
}

/// The motion at the programmed feed alone, without the joints' limits: the trapezoid of
/// Section 4 when the feed is one along the path, else the fastest motion from rest to rest
/// within the feed in force at every point and the path acceleration `path_accel` (the
/// same schedule on a grid along which no joint moves, every 0.1 mm or finer, at most 10^5
/// points, and at every change of feed).
///
/// # Errors
/// [`MotionError::InvalidSettings`] for a length, feed or acceleration that is not positive.
///
/// ```
/// use trimule::motion::{FeedProfile, FeedSteps, programmed_feed_profile};
/// let one = programmed_feed_profile(100.0, &FeedSteps::constant(20.0), 200.0)?;
/// assert!((one.duration() - (100.0 / 20.0 + 20.0 / 200.0)).abs() < 1e-9);
/// let two = programmed_feed_profile(100.0, &FeedSteps::from_ends(&[(50.0, 10.0), (100.0, 20.0)])?, 200.0)?;
/// assert!(two.duration() > 50.0 / 10.0 + 50.0 / 20.0);
/// assert!(two.state_at(1.0).feed <= 10.0 + 1e-9);
/// # Ok::<(), trimule::motion::MotionError>(())
/// ```
pub fn programmed_feed_profile(
    length: f64,
    feeds: &FeedSteps,
    path_accel: f64,
) -> Result<Box<dyn FeedProfile + Send + Sync>, MotionError> {
    if feeds.changes().iter().all(|&c| c >= length) {
        return Ok(Box::new(Trapezoid::try_new(length, feeds.at(0.0), path_accel)?));
    }
    let step = (length / 1e5).max(0.1);
    let mut s: Vec<f64> =
        feeds.changes().iter().copied().filter(|&c| c > 0.0 && c < length).collect();
    #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss, clippy::cast_precision_loss)]
    let n = (length / step).ceil() as usize;
    #[allow(clippy::cast_precision_loss)]
    s.extend((0..=n).map(|k| (k as f64 * length / n as f64).min(length)));
    s.sort_by(f64::total_cmp);
    s.dedup();
    if s.len() == 2 {
        // A feed change at an end: the tool still speeds up and brakes inside.
        s.insert(1, 0.5 * length);
    }
    let grid: Vec<GridPoint> =
        s.into_iter().map(|s| GridPoint { s, dq: [0.0; 5], ddq: [0.0; 5] }).collect();
    let limits =
        ScheduleLimits { speed: [1.0; 5], accel: [1.0; 5], feed: feeds.highest(), path_accel };
    Ok(Box::new(time_optimal_schedule_with_feeds(&grid, &limits, feeds)?))
}
