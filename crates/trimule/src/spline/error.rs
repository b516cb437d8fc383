//! What can go wrong building or interpolating a B-spline.

use thiserror::Error;

/// Errors of B-spline construction and interpolation.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum SplineError {
    /// Not enough data points for the degree.
    #[error("{count} points given, at least {needed} needed")]
    TooFewPoints {
        /// Points given.
        count: usize,
        /// Points needed.
        needed: usize,
    },
    /// Two consecutive data points coincide: the chord between them is zero (Eq. 20).
    #[error("point {index} repeats point {}: consecutive points must differ", index - 1)]
    DuplicatePoint {
        /// 0-based index of the second of the two points.
        index: usize,
    },
    /// A data point has a NaN or infinite component.
    #[error("point {index} is not finite")]
    NonFinite {
        /// 0-based index of the point.
        index: usize,
    },
    /// A data set does not have one value per parameter.
    #[error("{count} values given for {expected} parameters")]
    WrongCount {
        /// Values given.
        count: usize,
        /// Parameters of the interpolation.
        expected: usize,
    },
    /// The knots or control points do not make a valid clamped B-spline.
    #[error("invalid B-spline: {reason}")]
    InvalidKnots {
        /// What is wrong.
        reason: String,
    },
    /// The collocation matrix is singular (the parameters violate Schoenberg-Whitney).
    #[error("the interpolation system is singular at row {row}")]
    SingularSystem {
        /// The row whose pivot vanished.
        row: usize,
    },
}
