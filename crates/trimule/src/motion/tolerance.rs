//! A motion planned within the tolerance of the programmed path: the feed schedule within
//! the joint limits (jerk-limited where the machine has jerk limits), slowed where the tip
//! between control samples would leave the tolerance.

use crate::motion::{
    ArcLength, FeedProfile, FeedSteps, FilteredSchedule, MotionError, Schedule, ScheduleSettings,
    Slowest, Trajectory, jerk_limited_motion, programmed_deviation, schedule_feed_checked,
    simulate_machining,
};
use crate::path::{FitDeviation, FitTolerance, ToolPath};
use crate::robot::Robot;

/// The plan slows a motion at most to this share of its feed to hold the tolerance. A chord
/// between control samples cuts a corner of the path by a share of the step, so a corner
/// over micrometre segments at a sub-micrometre tolerance needs a few thousandths of the feed
/// at 10 ms. The rounds stop at once where the fit alone takes the whole tolerance, and each
/// schedule's samples are counted against the caller's cap before they are taken.
pub const MIN_FEED_SCALE: f64 = 1e-4;

/// How [`plan_within_tolerance`] plans.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ToleranceSettings {
    /// The schedule at full feed: its `feed` the highest programmed, its `limit_fraction` of
    /// the joint limits, its `check_period` the control period the motion is written at.
    pub schedule: ScheduleSettings,
    /// Whether the tip between control samples is followed by the full machining-error
    /// simulation ([`simulate_machining`]) or by its quicker bound
    /// ([`programmed_deviation`]).
    pub simulate: bool,
    /// The period at which the tip is followed between control samples, s.
    pub simulation_period: f64,
    /// The tolerance about the programmed path.
    pub tolerance: FitTolerance,
    /// How far the path's fit already strays from the programmed path.
    pub fit: FitDeviation,
}

/// How far a planned motion strays from the programmed path.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct MotionDeviation {
    /// The largest distance of the planned tip from the programmed path, mm.
    pub tip_mm: f64,
    /// The largest angle of the planned tool axis from the programmed axis, rad.
    pub programmed_axis_rad: f64,
    /// The largest angle of the planned tool axis from the path's axis at the same instant,
    /// rad: the motion's own axis error.
    pub following_rad: f64,
}

/// A motion planned by [`plan_within_tolerance`].
#[derive(Debug, Clone)]
pub struct TolerantMotion<P> {
    /// The feed schedule.
    pub schedule: Schedule,
    /// Where it is slowest away from its ramps, and which limit holds it there.
    pub slowest: Option<Slowest>,
    /// The joint trajectory at the control period.
    pub trajectory: Trajectory<P>,
    /// How far it strays from the programmed path.
    pub deviation: MotionDeviation,
    /// The share of the feed (and of the joint limits) it was slowed to; 1 when it was not.
    pub feed_scale: f64,
    /// The cycle time within the joints' speed and acceleration limits alone, s: the motion's
    /// own duration without jerk limits; with them, that of the motion the same planning gives
    /// without them (slowed for the tolerance as it needs, which may be more than the
    /// jerk-limited motion needs).
    pub accel_only_s: f64,
    /// The jerk-limited law the trajectory follows, where the machine has jerk limits
    /// ([`jerk_limited_motion`]).
    pub jerk: Option<FilteredSchedule>,
    /// The lowest feed of the schedule away from its ramps, mm/s.
    pub min_feed_mm_s: f64,
}

/// Why [`plan_within_tolerance`] stopped.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ToleranceError<E> {
    /// The motion could not be planned.
    #[error(transparent)]
    Motion(MotionError),
    /// The caller's check of a schedule refused it.
    #[error("{0}")]
    Refused(E),
}

impl<E> From<MotionError> for ToleranceError<E> {
    fn from(e: MotionError) -> Self {
        Self::Motion(e)
    }
}

/// The fastest motion along `path` within the joint limits from the programmed feeds
/// (`feeds` along `arc`) that keeps the tolerance: scheduled at full feed
/// ([`schedule_feed_checked`], then [`jerk_limited_motion`] where the machine has jerk
/// limits) and followed between control samples; where the tip or the
/// tool axis leaves what the fit leaves of the tolerance, the feed and the joint limits
/// planned for are scaled down and the motion planned again (the chord error goes with the
/// square of the step), at most down to [`MIN_FEED_SCALE`]. Each schedule's duration is handed
/// to `check` before its motion is followed (a cap on the samples, say). The last motion is
/// returned whether it holds the tolerance or not: the caller compares its deviation.
///
/// # Errors
/// [`ToleranceError::Motion`] where a schedule or its motion cannot be planned,
/// [`ToleranceError::Refused`] with `check`'s error.
///
/// ```
/// use trimule::PaperCase;
/// use trimule::motion::{ArcLength, FeedSteps, ScheduleSettings, ToleranceSettings, plan_within_tolerance};
/// use trimule::path::{CorrectionSettings, FitDeviation, FitTolerance, correct_path};
/// let robot = trimule::TriMule::default();
/// let path = correct_path(&robot, &PaperCase::default().tool_path()?, &CorrectionSettings::default())?.path;
/// let arc = ArcLength::new(path.tip_spline())?;
/// let settings = ToleranceSettings {
///     schedule: ScheduleSettings { check_period: Some(0.01), ..ScheduleSettings::default() },
///     simulate: false,
///     simulation_period: 1e-3,
///     tolerance: FitTolerance { tip_mm: 0.01, axis_rad: 1e-3 },
///     fit: FitDeviation::default(),
/// };
/// let feeds = FeedSteps::constant(settings.schedule.feed);
/// let motion = plan_within_tolerance(&robot, &path, &arc, &feeds, &settings, &mut |_| Ok::<(), std::convert::Infallible>(()))?;
/// assert!(motion.feed_scale <= 1.0 && motion.deviation.tip_mm <= 0.01);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn plan_within_tolerance<R: Robot, E>(
    robot: &R,
    path: &ToolPath,
    arc: &ArcLength,
    feeds: &FeedSteps,
    settings: &ToleranceSettings,
    check: &mut dyn FnMut(f64) -> Result<(), E>,
) -> Result<TolerantMotion<R::Passive>, ToleranceError<E>> {
    let jerk = robot.limits().jerk.is_some();
    // With jerk limits, the same stretch within speed and acceleration alone, for comparison.
    let accel_only = jerk
        .then(|| tolerant_motion(robot, path, arc, feeds, settings, check, false))
        .transpose()?
        .map(|m| m.accel_only_s);
    let mut motion = tolerant_motion(robot, path, arc, feeds, settings, check, jerk)?;
    if let Some(accel_only_s) = accel_only {
        motion.accel_only_s = accel_only_s;
    }
    Ok(motion)
}

/// [`plan_within_tolerance`]'s slowing for the tolerance, jerk-limited or not (`jerk`).
fn tolerant_motion<R: Robot, E>(
    robot: &R,
    path: &ToolPath,
    arc: &ArcLength,
    feeds: &FeedSteps,
    settings: &ToleranceSettings,
    check: &mut dyn FnMut(f64) -> Result<(), E>,
    jerk: bool,
) -> Result<TolerantMotion<R::Passive>, ToleranceError<E>> {
    let (tolerance, fit) = (settings.tolerance, settings.fit);
    let mut scale = 1.0;
    loop {
        let motion = plan_at(robot, path, arc, feeds, settings, scale, jerk)?;
        let duration = motion.jerk.as_ref().map_or(motion.accel_only_s, FeedProfile::duration);
        check(duration).map_err(ToleranceError::Refused)?;
        let motion = follow(robot, path, arc, settings, motion)?;
        let d = motion.deviation;
        // The tip's chord error and the axis's own, each against what the fit leaves of its
        // tolerance.
        let over = [
            (tolerance.tip_mm - fit.tip_mm, d.tip_mm - fit.tip_mm),
            (tolerance.axis_rad - fit.axis_rad, d.following_rad),
        ];
        let within =
            d.tip_mm <= tolerance.tip_mm && fit.axis_rad + d.following_rad <= tolerance.axis_rad;
        // How many times what the fit leaves the chord error takes, at worst; infinite where
        // the fit leaves nothing, which no slowing mends.
        let worst = over
            .iter()
            .filter(|(left, chord)| chord > left && *chord > 0.0)
            .map(|(left, chord)| chord / left.max(0.0))
            .fold(0.0, f64::max);
        if within || scale <= MIN_FEED_SCALE || !worst.is_finite() {
            return Ok(motion);
        }
        scale = (scale * (0.9 / worst.sqrt()).clamp(0.1, 0.9)).max(MIN_FEED_SCALE);
    }
}

/// The schedule at `scale` of the feed and the joint limits, checked at the control period,
/// with its trajectory at that period, jerk-limited when `jerk`; the deviation not yet
/// followed.
fn plan_at<R: Robot>(
    robot: &R,
    path: &ToolPath,
    arc: &ArcLength,
    feeds: &FeedSteps,
    settings: &ToleranceSettings,
    scale: f64,
    jerk: bool,
) -> Result<TolerantMotion<R::Passive>, MotionError> {
    let base = settings.schedule;
    let schedule_settings = ScheduleSettings {
        feed: base.feed * scale,
        limit_fraction: base.limit_fraction * scale,
        ..base
    };
    let checked =
        schedule_feed_checked(robot, path, arc, &schedule_settings, &feeds.scaled(scale))?;
    let length = arc.length();
    let slowest = checked.schedule.slowest_cruising(
        &checked.grid,
        robot.limits(),
        base.feed * scale,
        base.path_accel,
        length,
    );
    let min_feed_mm_s =
        checked.schedule.min_cruise_feed(base.feed * scale, base.path_accel, length);
    let accel_only_s = checked.schedule.duration();
    let (trajectory, jerk) = if jerk {
        let feeds = feeds.scaled(scale);
        let motion = jerk_limited_motion(robot, path, arc, &schedule_settings, &feeds, &checked)?;
        (motion.trajectory, Some(motion.law))
    } else {
        (checked.trajectory, None)
    };
    Ok(TolerantMotion {
        schedule: checked.schedule,
        slowest,
        trajectory,
        deviation: MotionDeviation::default(),
        feed_scale: scale,
        min_feed_mm_s,
        accel_only_s,
        jerk,
    })
}

/// The motion with its deviation from the programmed path, the tip followed between control
/// samples at the simulation period.
fn follow<R: Robot>(
    robot: &R,
    path: &ToolPath,
    arc: &ArcLength,
    settings: &ToleranceSettings,
    motion: TolerantMotion<R::Passive>,
) -> Result<TolerantMotion<R::Passive>, MotionError> {
    let period = settings.simulation_period;
    let deviation = if settings.simulate {
        let sim = simulate_machining(robot, path, arc, &motion.trajectory, period)?;
        MotionDeviation {
            tip_mm: sim.max_tip_deviation().tip_mm,
            programmed_axis_rad: sim.max_programmed_axis_deviation(),
            following_rad: sim.max_axis_deviation(),
        }
    } else {
        let d = programmed_deviation(robot, path, &motion.trajectory, period)?;
        MotionDeviation {
            tip_mm: d.tip_mm,
            programmed_axis_rad: d.axis_rad,
            following_rad: d.path_axis_rad,
        }
    };
    Ok(TolerantMotion { deviation, ..motion })
}
