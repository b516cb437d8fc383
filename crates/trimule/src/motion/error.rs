//! What can go wrong planning or simulating a motion.

use thiserror::Error;

use crate::math::Sig;
use crate::motion::LimitKind;
use crate::path::PathError;
use crate::robot::{Joint, KinematicsError};
use crate::spline::SplineError;

/// Errors of motion planning and simulation.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum MotionError {
    /// A setting is out of range.
    #[error("{reason}")]
    InvalidSettings {
        /// What is wrong.
        reason: String,
    },
    /// Kinematics failed at a sample.
    #[error("at t = {t:.3} s: {source}")]
    Kinematics {
        /// Time, s.
        t: f64,
        /// What went wrong.
        source: KinematicsError,
    },
    /// The path failed at a sample.
    #[error("at t = {t:.3} s: {source}")]
    Path {
        /// Time, s.
        t: f64,
        /// What went wrong.
        source: PathError,
    },
    /// Kinematics failed at a point of the path, before any time is assigned to it (the feed
    /// schedule works along the path, not in time).
    #[error("at s = {} mm along the path: {source}", Sig(*s_mm))]
    KinematicsAlongPath {
        /// Arc length from the start of the path, mm.
        s_mm: f64,
        /// What went wrong.
        source: KinematicsError,
    },
    /// The path failed at a point given by its arc length.
    #[error("at s = {} mm along the path: {source}", Sig(*s_mm))]
    PathAlongPath {
        /// Arc length from the start of the path, mm.
        s_mm: f64,
        /// What went wrong.
        source: PathError,
    },
    /// A joint stays over a limit at the control period even where the schedule has slowed
    /// the motion as far as it goes (a joint that would have to jump, or turn in place).
    #[error(
        "at s = {} mm along the path the {} {} is {} against its limit {} ({} % over), even with the motion there slowed to {} % of the joint limits",
        Sig(*s_mm), name, kind_word(*kind), Sig(value.abs()), Sig(*limit),
        Sig(100.0 * (value.abs() / limit - 1.0)), Sig(100.0 * min_scale)
    )]
    LimitNotMet {
        /// Arc length from the start of the path, mm.
        s_mm: f64,
        /// The joint.
        joint: Joint,
        /// Its name ([`crate::robot::JointSpec::name`]).
        name: &'static str,
        /// Speed or acceleration.
        kind: LimitKind,
        /// The value at the control period (signed).
        value: f64,
        /// The limit.
        limit: f64,
        /// The share of the limits the schedule slowed to there.
        min_scale: f64,
    },
    /// Checking a motion would take more samples than allowed
    /// ([`crate::motion::ScheduleSettings::max_samples`]); none were taken.
    #[error(
        "the motion takes {} s, {} samples at {} s, over the cap of {cap}",
        Sig(*duration_s), Sig(*samples), Sig(*period_s)
    )]
    TooManySamples {
        /// The motion's duration, s.
        duration_s: f64,
        /// The sampling period, s.
        period_s: f64,
        /// The samples it would take.
        samples: f64,
        /// The cap.
        cap: usize,
    },
    /// A spline needed for the motion could not be built.
    #[error(transparent)]
    Spline(#[from] SplineError),
}

/// "speed", "acceleration" or "jerk".
fn kind_word(kind: LimitKind) -> &'static str {
    match kind {
        LimitKind::Speed => "speed",
        LimitKind::Accel => "acceleration",
        LimitKind::Jerk => "jerk",
    }
}
