//! What can go wrong in a job on a whole program, naming the lines concerned.

use thiserror::Error;

use crate::motion::MotionError;
use crate::path::PathError;
use crate::robot::KinematicsError;

/// Errors of the jobs on a whole cutter-location program, naming the lines concerned.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum CamError {
    /// A CAM point has no pose.
    #[error("line {line}: {source}")]
    Point {
        /// Its line.
        line: u64,
        /// Why.
        source: KinematicsError,
    },
    /// A stretch of a move could not be interpolated or corrected.
    #[error("lines {first_line}-{last_line}: {source}")]
    Path {
        /// First line of the stretch.
        first_line: u64,
        /// Last line of the stretch.
        last_line: u64,
        /// Why.
        source: PathError,
    },
    /// A stretch of a move could not be turned into joint motion.
    #[error("lines {first_line}-{last_line}: {source}")]
    Motion {
        /// First line of the stretch.
        first_line: u64,
        /// Last line of the stretch.
        last_line: u64,
        /// Why.
        source: MotionError,
    },
}
