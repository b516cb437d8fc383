//! Motion along a tool path: arc length, feed profiles (the paper's trapezoid and the
//! time-optimal schedule within every joint's limits, TOPP-RA), joint trajectories at the
//! control period, their limit check, and the machining-error simulation by forward
//! kinematics (Sec. 4).
//!
//! Uses [`crate::path`], [`crate::spline`], [`crate::robot`] and [`crate::math`].

mod arclength;
mod error;
mod feeds;
mod limits;
mod profile;
mod run;
mod schedule;
mod simulate;
mod topp;
mod trajectory;

pub use arclength::ArcLength;
pub use error::MotionError;
pub use feeds::FeedSteps;
pub use limits::{
    JointPeak, LimitChecker, LimitKind, LimitReport, LimitViolation, check_joint_limits,
    outside_reach,
};
pub use profile::{FeedProfile, PathState, Trapezoid, sample_times};
pub use run::{
    MotionRun, Periods, ScheduledMotion, constant_feed_motion, run_motion, scheduled_motion,
};
pub use schedule::{
    CheckedSchedule, ScheduleSettings, programmed_feed_profile, schedule_feed, schedule_feed_along,
    schedule_feed_checked,
};
pub use simulate::{
    Deviation, PathDeviation, Simulation, programmed_deviation, simulate_machining,
};
pub use topp::{
    GridPoint, Schedule, ScheduleLimits, Slowest, time_optimal_schedule,
    time_optimal_schedule_with_feeds,
};
pub use trajectory::{JointJump, Trajectory, TrajectorySample, joint_trajectory};
