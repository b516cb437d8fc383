//! The jerk-limited time law along a path: the acceleration-limited schedule's arc length
//! `s(t)` filtered by a moving average of length `T = max a_j / J_j` (the path stays exact),
//! then checked at 1 ms, speed, acceleration and jerk, and slowed locally where a joint is
//! over (docs/conventions.md, "Jerk limits").

use crate::motion::limits::LimitViolation;
use crate::motion::schedule::{limit_not_met, planned_limits, within_samples};
use crate::motion::topp::time_optimal_schedule_scaled;
use crate::motion::trajectory::{find_jumps, sample_profile};
use crate::motion::{
    ArcLength, CheckedSchedule, FeedProfile, FeedSteps, GridPoint, MotionError, PathState,
    Schedule, ScheduleSettings, Trajectory, check_joint_limits, joint_trajectory,
};
use crate::path::ToolPath;
use crate::robot::Robot;

/// The period at which a jerk-limited law is checked, s: the servo period of a controller
/// (LinuxCNC's default), or the control period when that is shorter.
pub const JERK_CHECK_PERIOD: f64 = 1e-3;

/// A time law `s_f(t) = (1/T) integral from t - T to t of s(tau) dtau`: the moving average of a
/// schedule's arc length over the last `T` seconds (rest at 0 before the start, at the end
/// after it). Its feed is the average of the schedule's feeds over the window, its
/// acceleration the schedule's change of feed over the window divided by `T`, and its jerk
/// the change of path acceleration over `T` divided by `T`: where the schedule's path
/// acceleration steps (every grid point), the filtered law's ramps within `T`. It lasts `T`
/// longer than the schedule, and follows the same path: only the time changes.
#[derive(Debug, Clone, PartialEq)]
pub struct FilteredSchedule {
    base: Schedule,
    window: f64,
    integrals: Vec<f64>,
}

impl FilteredSchedule {
    /// `base` filtered over `window` seconds (0 leaves it as it is).
    ///
    /// # Errors
    /// [`MotionError::InvalidSettings`] for a window that is negative or not finite.
    ///
    /// ```
    /// use trimule::motion::{FeedProfile, FilteredSchedule, GridPoint, ScheduleLimits, time_optimal_schedule};
    /// // 100 mm along which no joint moves: a trapezoid of 20 mm/s and 200 mm/s^2 ...
    /// let grid: Vec<GridPoint> = (0..=1000).map(|k| GridPoint { s: k as f64 * 0.1, dq: [0.0; 5], ddq: [0.0; 5] }).collect();
    /// let limits = ScheduleLimits { speed: [1.0; 5], accel: [1.0; 5], feed: 20.0, path_accel: 200.0 };
    /// let base = time_optimal_schedule(&grid, &limits)?;
    /// // ... filtered over 50 ms: its path acceleration ramps to 200 mm/s^2 in 50 ms.
    /// let law = FilteredSchedule::new(base.clone(), 0.05)?;
    /// assert!((law.duration() - base.duration() - 0.05).abs() < 1e-12);
    /// assert!((law.state_at(0.025).accel - 100.0).abs() < 1e-6);
    /// assert_eq!(law.state_at(law.duration()).s, 100.0);
    /// # Ok::<(), trimule::motion::MotionError>(())
    /// ```
    pub fn new(base: Schedule, window: f64) -> Result<Self, MotionError> {
        if !(window.is_finite() && window >= 0.0) {
            return Err(MotionError::InvalidSettings {
                reason: format!("a filter window of {window} s"),
            });
        }
        let integrals = base.time_integrals();
        Ok(Self { base, window, integrals })
    }

    /// The schedule filtered: the acceleration-limited law.
    #[must_use]
    pub fn base(&self) -> &Schedule {
        &self.base
    }

    /// The filter's length `T`, s.
    #[must_use]
    pub fn window(&self) -> f64 {
        self.window
    }
}

impl FeedProfile for FilteredSchedule {
    fn length(&self) -> f64 {
        self.base.length()
    }

    fn duration(&self) -> f64 {
        self.base.duration() + self.window
    }

    fn state_at(&self, t: f64) -> PathState {
        let window = self.window;
        if window == 0.0 {
            return self.base.state_at(t);
        }
        if t >= self.duration() {
            return PathState { s: self.length(), feed: 0.0, accel: 0.0 };
        }
        let integral = |t: f64| self.base.time_integral_at(&self.integrals, t);
        let (now, then) = (self.base.state_at(t), self.base.state_at(t - window));
        let s = ((integral(t) - integral(t - window)) / window).clamp(0.0, self.length());
        PathState { s, feed: (now.s - then.s) / window, accel: (now.feed - then.feed) / window }
    }
}

/// A motion along a path within every joint's speed, acceleration and jerk limits.
#[derive(Debug, Clone, PartialEq)]
pub struct JerkLimited<P> {
    /// The time law.
    pub law: FilteredSchedule,
    /// Its joint trajectory at the control period.
    pub trajectory: Trajectory<P>,
    /// The acceleration-limited schedule's duration it started from, s: the cycle time
    /// without the jerk limits.
    pub accel_only_s: f64,
    /// Rounds of local slowing it took.
    pub rounds: usize,
}

/// Rounds of local slowing at most.
const MAX_ROUNDS: usize = 40;
/// The local slowing keeps at least this share of the planned limits.
const MIN_SCALE: f64 = 1e-3;

/// The jerk-limited motion along `path` from an acceleration-limited schedule checked at the
/// control period (`checked`, [`crate::motion::schedule_feed_checked`]): its schedule solved
/// again on its grid, then filtered by a moving average of `T = max a_j / J_j` over the
/// joints that move (a joint's acceleration then changes by at most `a_j` in `T`, its jerk
/// `J_j`, where the schedule's acceleration steps from 0 to full or back; and the same with
/// the largest accelerations the schedule reaches where those are lower); sampled at
/// [`JERK_CHECK_PERIOD`] (or the control period, if shorter) and every joint's speed,
/// acceleration and jerk checked by finite differences (third differences for the jerk).
/// Where a sample is over, the grid points whose motion it is made of (the filter's window
/// before it and the finite differences' reach) plan for a lower share of the limits (the
/// value's excess, squared where they were lowered before; a time law slowed by `k` has `k`
/// times the speed, `k^2` the acceleration and `k^3` the jerk), the schedule is solved again
/// and filtered, until none is. The path is the same throughout: only the time changes.
///
/// # Errors
/// [`MotionError::InvalidSettings`] when the robot has no jerk limits or the settings no
/// control period; [`MotionError::LimitNotMet`] when a joint stays over a limit with the
/// motion there slowed to 0.1 % of the limits or after the rounds; those of the
/// schedule and of inverse kinematics.
///
/// ```
/// use trimule::motion::{ArcLength, FeedProfile, FeedSteps, ScheduleSettings, check_joint_limits, jerk_limited_motion, schedule_feed_checked};
/// use trimule::path::{CorrectionSettings, correct_path};
/// use trimule::robot::trimule::{LimitsConfig, TriMuleConfig};
/// use trimule::{PaperCase, Robot, TriMule};
/// let config = TriMuleConfig { limits: LimitsConfig::default().with_paper_jerk(), ..TriMuleConfig::default() };
/// let robot = TriMule::from_config(&config);
/// let path = correct_path(&robot, &PaperCase::default().tool_path()?, &CorrectionSettings::default())?.path;
/// let arc = ArcLength::new(path.tip_spline())?;
/// let settings = ScheduleSettings::default();
/// let feeds = FeedSteps::constant(settings.feed);
/// let checked = schedule_feed_checked(&robot, &path, &arc, &settings, &feeds)?;
/// let motion = jerk_limited_motion(&robot, &path, &arc, &settings, &feeds, &checked)?;
/// assert!(motion.law.duration() > motion.accel_only_s);
/// // Checked again at 1 ms, independently: third differences within the jerk limits.
/// let fine = trimule::motion::joint_trajectory(&robot, &path, &arc, &motion.law, 1e-3)?;
/// assert!(check_joint_limits(&fine.joints(), 1e-3, robot.limits()).violations.is_empty());
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn jerk_limited_motion<R: Robot>(
    robot: &R,
    path: &ToolPath,
    arc_length: &ArcLength,
    settings: &ScheduleSettings,
    feeds: &FeedSteps,
    checked: &CheckedSchedule<R::Passive>,
) -> Result<JerkLimited<R::Passive>, MotionError> {
    let limits = robot.limits();
    let (Some(jerk), Some(control)) = (limits.jerk, settings.check_period) else {
        return Err(MotionError::InvalidSettings {
            reason: "a jerk-limited motion needs jerk limits and a control period".into(),
        });
    };
    // The joints' largest accelerations in the schedule (at the control period): a move that
    // keeps below a joint's limit ramps to what it reaches in less time.
    let trajectory = &checked.trajectory;
    let report = check_joint_limits(&trajectory.joints(), trajectory.period, limits);
    let reached: [f64; 5] = std::array::from_fn(|j| report.peaks[j].accel.min(limits.accel[j]));
    let by_limits = filter_window(&checked.grid, &limits.accel, &jerk);
    let by_reached = filter_window(&checked.grid, &reached, &jerk);
    let mut bases = vec![by_limits];
    if by_reached < 0.999 * by_limits {
        bases.push(by_reached);
    }
    let job = Job { robot, path, arc_length, settings, feeds, checked, control };
    let mut best: Option<Result<JerkLimited<R::Passive>, MotionError>> = None;
    for window in bases.iter().flat_map(|b| WINDOWS.map(|share| b * share)) {
        let law = job.law(window);
        best = match (best, law) {
            (Some(Ok(b)), Ok(l)) if l.law.duration() >= b.law.duration() => Some(Ok(b)),
            (Some(Ok(b)), Err(_)) => Some(Ok(b)),
            (Some(Err(e)), Err(_)) => Some(Err(e)),
            (_, law) => Some(law),
        };
    }
    best.expect("a window was tried")
}

/// The filter windows tried, as multiples of the longest `a_j / J_j` (with `a_j` the limit,
/// and again with the largest acceleration the schedule reaches, where that is lower): where
/// the schedule's acceleration steps from full to none (or back), `a_j / J_j` gives the jerk
/// limit exactly, and a long straight move its time-optimal S-curve; where it steps from full
/// one way to full the other (braking right after speeding up), twice that; the slowing then
/// makes up the rest. Of the laws with each, the shortest is taken.
const WINDOWS: [f64; 3] = [1.0, 1.5, 2.0];

/// What [`jerk_limited_motion`] works on.
struct Job<'a, R: Robot> {
    robot: &'a R,
    path: &'a ToolPath,
    arc_length: &'a ArcLength,
    settings: &'a ScheduleSettings,
    feeds: &'a FeedSteps,
    checked: &'a CheckedSchedule<R::Passive>,
    control: f64,
}

impl<R: Robot> Job<'_, R> {
    /// The jerk-limited law with the filter `window`, slowed until every sample keeps every
    /// limit.
    fn law(&self, window: f64) -> Result<JerkLimited<R::Passive>, MotionError> {
        let Self { robot, path, arc_length, settings, feeds, checked, control } = *self;
        let limits = robot.limits();
        let grid = &checked.grid;
        let planned = planned_limits(limits, settings);
        let period = control.min(JERK_CHECK_PERIOD);
        let mut scale = vec![1.0; grid.len()];
        for round in 0..MAX_ROUNDS {
            let base = time_optimal_schedule_scaled(grid, &planned, feeds, &|i| scale[i], None)?;
            let law = FilteredSchedule::new(base, window)?;
            within_samples(law.duration(), period, settings.max_samples)?;
            let times = crate::motion::sample_times(&law, period)?;
            let samples = sample_profile(robot, path, arc_length, &law, &times)?;
            let joints: Vec<_> = samples.iter().map(|s| s.solution.joints).collect();
            let report = check_joint_limits(&joints, period, limits);
            if report.violations.is_empty() {
                let trajectory = if period == control {
                    let jumps = find_jumps(&samples, limits.speed, period);
                    Trajectory { period, samples, jumps }
                } else {
                    joint_trajectory(robot, path, arc_length, &law, control)?
                };
                let accel_only_s = checked.schedule.duration();
                return Ok(JerkLimited { law, trajectory, accel_only_s, rounds: round });
            }
            let lowered = slow_down(grid, &law, &mut scale, &report.violations, period, round);
            if !lowered || round + 1 == MAX_ROUNDS {
                let worst = report
                    .violations
                    .iter()
                    .max_by(|a, b| (a.value.abs() / a.limit).total_cmp(&(b.value.abs() / b.limit)))
                    .expect("a violation");
                let s_mm = samples[worst.index].state.s;
                return Err(limit_not_met(robot, grid, &scale, settings, worst, s_mm));
            }
        }
        unreachable!("the last round returns")
    }
}

/// The filter's length: the longest `accel_j / J_j` of the joints that move along the grid,
/// s.
fn filter_window(grid: &[GridPoint], accel: &[f64; 5], jerk: &[f64; 5]) -> f64 {
    (0..5)
        .filter(|&j| grid.iter().any(|p| p.dq[j] != 0.0 || p.ddq[j] != 0.0))
        .map(|j| accel[j] / jerk[j])
        .fold(0.0, f64::max)
}

/// Lowers the share of the limits at the grid points whose motion makes each violation:
/// the filter window before its sample and the finite differences' reach, `round` samples
/// more each way. Each point is lowered once a round, by the largest excess of the
/// violations it takes part in (squared where it was lowered before), and 1 % more. Whether
/// any share was lowered.
fn slow_down(
    grid: &[GridPoint],
    law: &FilteredSchedule,
    scale: &mut [f64],
    violations: &[LimitViolation],
    period: f64,
    round: usize,
) -> bool {
    let base = law.base();
    #[allow(clippy::cast_precision_loss)]
    let widen = (round.min(8) + 2) as f64 * period;
    let mut factor = vec![1.0f64; grid.len()];
    for v in violations {
        let (from, to) = (v.t - law.window() - widen - period, v.t + widen);
        let (s_from, s_to) = (base.state_at(from).s, base.state_at(to).s);
        let first = grid.partition_point(|p| p.s <= s_from).saturating_sub(1);
        let last = grid.partition_point(|p| p.s < s_to).min(grid.len() - 1);
        let excess = v.limit / v.value.abs();
        for f in &mut factor[first..=last] {
            *f = f.min(excess);
        }
    }
    let mut lowered = false;
    for (s, f) in scale.iter_mut().zip(factor) {
        if f < 1.0 {
            let f = if *s < 1.0 { f * f } else { f };
            let new = (*s * f * 0.99).max(MIN_SCALE);
            lowered |= new < *s;
            *s = new;
        }
    }
    lowered
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::motion::{ScheduleLimits, time_optimal_schedule};

    #[test]
    fn the_filtered_law_is_the_moving_average_of_the_schedule() {
        let grid: Vec<GridPoint> = (0..=200)
            .map(|k| GridPoint { s: f64::from(k) * 0.05, dq: [0.0; 5], ddq: [0.0; 5] })
            .collect();
        let limits =
            ScheduleLimits { speed: [1.0; 5], accel: [1.0; 5], feed: 20.0, path_accel: 200.0 };
        let base = time_optimal_schedule(&grid, &limits).unwrap();
        let law = FilteredSchedule::new(base.clone(), 0.04).unwrap();
        for k in 0..60 {
            let t = f64::from(k) * 0.011;
            // The average by the midpoint rule over 4000 pieces.
            let n = 4000;
            let average: f64 = (0..n)
                .map(|i| base.state_at(t - 0.04 + 0.04 * (f64::from(i) + 0.5) / f64::from(n)).s)
                .sum::<f64>()
                / f64::from(n);
            let state = law.state_at(t);
            assert!((state.s - average).abs() < 1e-6, "{t}: {} vs {average}", state.s);
        }
        assert!(law.state_at(law.duration() - 1e-9).s <= 10.0);
    }
}
