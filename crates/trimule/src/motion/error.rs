//! What can go wrong planning or simulating a motion.

use thiserror::Error;

use crate::math::Sig;
use crate::path::PathError;
use crate::robot::KinematicsError;
use crate::spline::SplineError;

/// Errors of motion planning and simulation.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum MotionError {
    /// A setting is out of range.
    #[error("invalid setting: {reason}")]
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
    /// A spline needed for the motion could not be built.
    #[error(transparent)]
    Spline(#[from] SplineError),
}
