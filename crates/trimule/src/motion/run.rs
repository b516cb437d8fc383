//! A motion run: a feed profile along a path turned into joints, limit-checked and
//! simulated, at the paper's constant feed or at the feed scheduled within the joint limits.

use crate::motion::{
    ArcLength, FeedProfile, LimitReport, MotionError, ScheduleSettings, Simulation, Trajectory,
    Trapezoid, check_joint_limits, joint_trajectory, outside_reach, schedule_feed,
    simulate_machining,
};
use crate::path::ToolPath;
use crate::robot::{KinematicsError, Robot};

/// The controller and simulation periods of a motion run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Periods {
    /// Interpolation period of the joint commands, s (10 ms in Section 4).
    pub control: f64,
    /// Period of the machining-error simulation, s (1 ms in Section 4).
    pub simulation: f64,
}

impl Default for Periods {
    fn default() -> Self {
        Self { control: 0.01, simulation: 0.001 }
    }
}

/// The most simulation steps [`Periods::for_control`] takes to a control period: the 10 of
/// Section 4 (10 ms and 1 ms).
pub const SIMULATION_STEPS: f64 = 10.0;

impl Periods {
    /// The periods for a control period of `control` s: the simulation's is the default 1 ms,
    /// or half the control period where that is shorter (the simulation follows the motion
    /// between control samples, so it must step between them: at a 1 ms period followed at
    /// its samples alone, a tool axis sweep left the tolerance by 0.45 % halfway between
    /// two), and at most [`SIMULATION_STEPS`] to a control period where it is longer: the
    /// work of following a motion stays within that many times its control samples, which
    /// `--max-samples` caps (a 1 s control period followed every 1 ms took a thousand times
    /// the cap).
    ///
    /// ```
    /// use trimule::motion::Periods;
    /// assert_eq!(Periods::for_control(0.01), Periods::default());
    /// assert_eq!(Periods::for_control(1e-3).simulation, 5e-4);
    /// assert_eq!(Periods::for_control(0.5).simulation, 0.05);
    /// ```
    #[must_use]
    pub fn for_control(control: f64) -> Self {
        let simulation =
            Self::default().simulation.min(control / 2.0).max(control / SIMULATION_STEPS);
        Self { control, simulation }
    }
}

/// What a motion run along a path produces.
#[derive(Debug, Clone, PartialEq)]
pub struct MotionRun<P> {
    /// The joint trajectory at the control period.
    pub trajectory: Trajectory<P>,
    /// Its joint speeds and accelerations against the limits.
    pub limits: LimitReport,
    /// The machining-error simulation.
    pub simulation: Simulation,
}

impl<P> MotionRun<P> {
    /// The time of the last sample, s: the cycle time of the motion.
    ///
    /// ```
    /// use trimule::motion::{MotionRun, Periods, constant_feed_motion};
    /// use trimule::{PaperCase, TriMule};
    /// let path = PaperCase::default().tool_path()?;
    /// let run = constant_feed_motion(&TriMule::default(), &path, 20.0, 200.0, Periods::default())?;
    /// assert!((run.cycle_time() - 8.83).abs() < 0.01); // 174.5 mm at 20 mm/s, 0.1 s ramps
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    #[must_use]
    pub fn cycle_time(&self) -> f64 {
        self.trajectory.samples.last().map_or(0.0, |s| s.t)
    }

    /// The samples the robot cannot reach ([`outside_reach`]: beyond a leg's stroke or not
    /// finite), with what is wrong, in time order.
    ///
    /// ```
    /// use trimule::motion::{Periods, constant_feed_motion};
    /// use trimule::{PaperCase, TriMule};
    /// let robot = TriMule::default();
    /// let run = constant_feed_motion(&robot, &PaperCase::default().tool_path()?, 20.0, 200.0, Periods::default())?;
    /// assert!(run.out_of_reach(&robot).is_empty());
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    #[must_use]
    pub fn out_of_reach<R: Robot>(&self, robot: &R) -> Vec<(f64, KinematicsError)> {
        let samples = self.trajectory.samples.iter().map(|s| (s.t, s.solution.joints));
        outside_reach(robot, samples).collect()
    }

    /// Whether the robot can run the motion: every sample within the stroke and every joint
    /// within its speed and acceleration limits at the control period.
    ///
    /// ```
    /// use trimule::motion::{Periods, constant_feed_motion};
    /// use trimule::{PaperCase, TriMule};
    /// let robot = TriMule::default();
    /// let path = PaperCase::default().tool_path()?;
    /// // The paper's constant 20 mm/s takes the C axis over its acceleration limit at the
    /// // singular pass (Figs. 8-9).
    /// let run = constant_feed_motion(&robot, &path, 20.0, 200.0, Periods::default())?;
    /// assert!(!run.is_safe(&robot) && run.limits.samples_in_violation > 0);
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    #[must_use]
    pub fn is_safe<R: Robot>(&self, robot: &R) -> bool {
        self.limits.samples_in_violation == 0 && self.out_of_reach(robot).is_empty()
    }
}

/// A motion at the feed scheduled within the joint limits, with what the schedule found.
#[derive(Debug, Clone, PartialEq)]
pub struct ScheduledMotion<P> {
    /// The motion run at the scheduled feed.
    pub motion: MotionRun<P>,
    /// The lowest feed outside the start and stop ramps of the programmed trapezoid, mm/s.
    pub min_feed: f64,
    /// Points of the schedule's grid.
    pub grid_points: usize,
}

impl<P> ScheduledMotion<P> {
    /// The largest joint peak as a fraction of its limit.
    #[must_use]
    pub fn peak_ratio(&self) -> f64 {
        self.motion.limits.peaks.iter().map(crate::motion::JointPeak::ratio).fold(0.0, f64::max)
    }
}

/// The paper's motion: the trapezoid at `feed` mm/s and `accel` mm/s² along the whole path,
/// then [`run_motion`].
///
/// # Errors
/// An arc length that cannot be tabulated, a trapezoid out of range, and those of
/// [`run_motion`].
///
/// ```
/// use trimule::motion::{Periods, constant_feed_motion};
/// use trimule::{PaperCase, TriMule};
/// let path = PaperCase::default().tool_path()?;
/// let run = constant_feed_motion(&TriMule::default(), &path, 20.0, 200.0, Periods::default())?;
/// assert!(!run.trajectory.jumps.is_empty()); // the C axis turns through pi at the crossing
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn constant_feed_motion<R: Robot>(
    robot: &R,
    path: &ToolPath,
    feed: f64,
    accel: f64,
    periods: Periods,
) -> Result<MotionRun<R::Passive>, MotionError> {
    let arc = ArcLength::new(path.tip_spline())?;
    let profile = Trapezoid::try_new(arc.length(), feed, accel)?;
    run_motion(robot, path, &arc, &profile, periods)
}

/// The fastest feed within every joint's limits ([`schedule_feed`]), then [`run_motion`].
///
/// # Errors
/// Those of [`schedule_feed`] and [`run_motion`].
///
/// ```
/// use trimule::motion::{Periods, ScheduleSettings, scheduled_motion};
/// use trimule::path::{CorrectionSettings, correct_path};
/// use trimule::{PaperCase, TriMule};
/// let robot = TriMule::default();
/// let arc = PaperCase::default().tool_path()?;
/// let path = correct_path(&robot, &arc, &CorrectionSettings::default())?.path; // singular before
/// let settings = ScheduleSettings { feed: 20.0, path_accel: 200.0, ..ScheduleSettings::default() };
/// let s = scheduled_motion(&robot, &path, &settings, Periods::default())?;
/// assert!(s.min_feed > 0.0 && s.min_feed <= 20.0);
/// assert_eq!(s.motion.limits.samples_in_violation, 0);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn scheduled_motion<R: Robot>(
    robot: &R,
    path: &ToolPath,
    settings: &ScheduleSettings,
    periods: Periods,
) -> Result<ScheduledMotion<R::Passive>, MotionError> {
    let arc = ArcLength::new(path.tip_spline())?;
    let (schedule, grid) = schedule_feed(robot, path, &arc, settings)?;
    let motion = run_motion(robot, path, &arc, &schedule, periods)?;
    let min_feed = schedule.min_cruise_feed(settings.feed, settings.path_accel, arc.length());
    Ok(ScheduledMotion { motion, min_feed, grid_points: grid.len() })
}

/// A path, a feed profile along it and the periods: joint trajectory, limit check and
/// machining-error simulation in one call.
///
/// # Errors
/// Those of [`joint_trajectory`] and [`simulate_machining`].
///
/// ```
/// use trimule::motion::{ArcLength, Periods, Trapezoid, run_motion};
/// use trimule::{PaperCase, TriMule};
/// let robot = TriMule::default();
/// let path = PaperCase::default().tool_path()?;
/// let arc = ArcLength::new(path.tip_spline())?;
/// let profile = Trapezoid::try_new(arc.length(), 20.0, 200.0)?;
/// let run = run_motion(&robot, &path, &arc, &profile, Periods::default())?;
/// assert!(run.limits.samples_in_violation > 0);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn run_motion<R: Robot>(
    robot: &R,
    path: &ToolPath,
    arc_length: &ArcLength,
    profile: &dyn FeedProfile,
    periods: Periods,
) -> Result<MotionRun<R::Passive>, MotionError> {
    let trajectory = joint_trajectory(robot, path, arc_length, profile, periods.control)?;
    let limits = check_joint_limits(&trajectory.joints(), periods.control, robot.limits());
    let simulation = simulate_machining(robot, path, arc_length, &trajectory, periods.simulation)?;
    Ok(MotionRun { trajectory, limits, simulation })
}
