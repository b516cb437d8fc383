mod arclength;
mod limits;
mod profile;
mod run;
mod schedule;
mod simulate;
mod topp;
pub(crate) mod trajectory;

pub use arclength::ArcLength;
pub use limits::{JointPeak, LimitKind, LimitReport, LimitViolation, check_joint_limits};
pub use profile::{FeedProfile, PathState, Trapezoid, sample_times};
pub use run::{MotionRun, Periods, run_motion};
pub use schedule::{ScheduleSettings, schedule_feed};
pub use simulate::{Deviation, Simulation, simulate_machining};
pub use topp::{GridPoint, Schedule, ScheduleLimits, time_optimal_schedule};
pub use trajectory::{JointJump, Trajectory, TrajectorySample, joint_trajectory};
