//! Clamped B-splines (The NURBS Book's algorithms): evaluation and exact derivative curves,
//! centripetal parameters and averaged knots, and global interpolation through points solved
//! by banded elimination (Eqs. 19-21), and a span in power form for many evaluations inside it.
//!
//! Uses nothing of the crate but [`crate::math`]; the path and motion layers build on it.

mod banded;
mod bspline;
mod error;
mod interpolate;
mod parameters;
mod power;

pub use bspline::{BSpline, MAX_DEGREE};
pub(crate) use bspline::{cubic_and_quadratic_basis, span_from};
pub use error::SplineError;
pub use interpolate::Interpolation;
pub use parameters::{averaged_knots, centripetal_parameters};
pub use power::PowerSpan;
