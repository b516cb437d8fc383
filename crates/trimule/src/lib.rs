//! Non-singular tool paths for hybrid machining robots with an A/C wrist, starting with the
//! TriMule.
//!
//! The crate follows the paper *Inverse Kinematics of a 5-Axis Hybrid Robot with Non-singular
//! Tool Path Generation* section by section; functions that implement an equation cite it.
//! Conventions (NOTES.md): millimetres and radians; the tool axis `w` points from the spindle
//! to the tool tip, so CAM axes (tip to spindle) are negated on the way in.
//!
//! ```
//! use nalgebra::Vector3;
//! use trimule::{Pose, Robot, TriMule};
//!
//! let robot = TriMule::default();
//! // The paper's Section 4 arc at theta = 1 degree, in {R0}.
//! let theta = 1f64.to_radians();
//! let tip = Vector3::new(0.0, 1000.0 * theta.sin(), 1350.0 + 1000.0 * (1.0 - theta.cos()));
//! let axis = Vector3::new(0.0, -theta.sin(), theta.cos());
//! let ik = robot.inverse(&Pose::new(tip, axis))?;
//! assert!((ik.joints.q2 - ik.joints.q3).abs() < 1e-9); // the y0-z0 plane is symmetric
//! # Ok::<(), trimule::KinematicsError>(())
//! ```

mod cam;
mod config;
mod error;
mod formats;
mod motion;
mod path;
mod robot;
mod spline;
mod trimule;

pub use cam::{
    CamSettings, DomainFinding, JumpFinding, LimitSummary, MoveCheck, MoveFix, OperationCheck,
    PathSegment, PlannedMove, PointFinding, ProgramCheck, ProgramFix, ProgramPlan, Progress,
    auto_placement, check_program, check_program_with, count_singular_domains, fix_program,
    fix_program_with, joint_rapid, path_segments, plan_program, plan_program_with,
};
pub use config::{DEFAULT_ROBOT_TOML, LimitsConfig, RobotConfig, WorkpieceConfig};
pub use error::{
    CamError, ConfigError, KinematicsError, MotionError, ParseError, PathError, SplineError,
};
pub use formats::{
    AxisChange, AxisSource, Circle, ClPoint, ClProgram, ClsfFile, Cntrl,
    DEFAULT_CHORD_TOLERANCE_MM, Feed, FeedRate, FeedUnit, Frame, Goto, Move, Msys, NumericRow,
    Operation, ProgramOptions, ProgramSettings, Record, RecordKind, Tldata, ToolPathHeader,
    UnexpandedCurve, Units, WriteError, WriteSummary, parse_clsf, parse_joint_program, read_cl_csv,
    read_numeric_csv, rewrite_cl_csv, write_joint_program, write_trajectory_csv,
};
pub use motion::{
    ArcLength, Deviation, FeedProfile, GridPoint, JointJump, JointPeak, LimitKind, LimitReport,
    LimitViolation, MotionRun, PathState, Periods, Schedule, ScheduleLimits, ScheduleSettings,
    Simulation, Trajectory, TrajectorySample, Trapezoid, check_joint_limits, joint_trajectory,
    run_motion, sample_times, schedule_feed, simulate_machining, time_optimal_schedule,
};
pub use path::{
    AxisRotation, Correction, CorrectionMethod, CorrectionSettings, KnotSpan, PAPER_FIGURES,
    PATH_DEGREE, PaperCase, PaperFigures, PathSample, RotationAxisRule, SingularDomain, ToolPath,
    WorkpieceFrame, correct_path, covering_knot_span, find_singular_domains, singular_domains,
    surface_error,
};
pub use robot::{
    ForwardSolution, Joint, JointLimits, Joints, NutationSample, Pose, Robot,
    SingularNeighbourhood, Solution, cone_angle, floating_frame, precession_nutation,
};
pub use spline::{BSpline, Interpolation, MAX_DEGREE, averaged_knots, centripetal_parameters};
pub use trimule::{
    BatchError, ForwardSettings, Geometry, InverseBatch, MuSample, PassiveLimb, PoseSlices, Stroke,
    TaskWorkspace, TriMule, fast_atan2,
};
