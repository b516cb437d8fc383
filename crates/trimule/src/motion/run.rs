use crate::{
    ArcLength, FeedProfile, LimitReport, MotionError, Robot, Simulation, ToolPath, Trajectory,
    check_joint_limits, joint_trajectory, simulate_machining,
};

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

/// A path, a feed profile along it and the periods: joint trajectory, limit check and
/// machining-error simulation in one call.
///
/// # Errors
/// Those of [`joint_trajectory`] and [`simulate_machining`].
///
/// ```
/// use trimule::*;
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
