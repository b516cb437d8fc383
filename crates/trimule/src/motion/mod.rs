//! Motion along a tool path: arc length, feed profiles (the paper's trapezoid, the
//! time-optimal schedule within every joint's limits, TOPP-RA, and its jerk-limited law),
//! joint trajectories at the control period, joint rapids (trapezoids or S-curves), their
//! limit check, the machining-error simulation by forward
//! kinematics (Sec. 4), and the motion planned within the tolerance of the programmed path.
//!
//! Uses [`crate::path`], [`crate::spline`], [`crate::robot`] and [`crate::math`].

mod arclength;
mod error;
mod feeds;
mod jerk;
mod limits;
mod profile;
mod rapid;
mod run;
mod schedule;
mod scurve;
mod simulate;
mod tolerance;
mod topp;
mod trajectory;

pub use arclength::ArcLength;
pub use error::MotionError;
pub use feeds::FeedSteps;
pub use jerk::{FilteredSchedule, JERK_CHECK_PERIOD, JerkLimited, jerk_limited_motion};
pub use limits::{
    JointPeak, LimitChecker, LimitKind, LimitReport, LimitViolation, check_joint_limits,
    outside_reach,
};
pub use profile::{FeedProfile, PathState, Trapezoid, sample_times};
pub use rapid::{joint_rapid, joint_rapid_duration};
pub use run::{
    MotionRun, Periods, SIMULATION_STEPS, ScheduledMotion, constant_feed_motion, run_motion,
    scheduled_motion,
};
pub use schedule::{
    CHECK_MARGIN, CheckedSchedule, ScheduleSettings, programmed_feed_profile, schedule_feed,
    schedule_feed_along, schedule_feed_checked,
};
pub use scurve::SCurve;
pub use simulate::{
    Deviation, PathDeviation, Simulation, programmed_deviation, simulate_machining,
};
pub use tolerance::{
    MIN_FEED_SCALE, MotionDeviation, ToleranceError, ToleranceSettings, TolerantMotion,
    plan_within_tolerance,
};
pub use topp::{
    GridPoint, Schedule, ScheduleLimits, Slowest, time_optimal_schedule,
    time_optimal_schedule_with_feeds,
};
pub use trajectory::{JointJump, Trajectory, TrajectorySample, joint_trajectory};
