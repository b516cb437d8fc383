mod banded;
mod bspline;
mod interpolate;
mod parameters;

pub use bspline::{BSpline, MAX_DEGREE};
pub use interpolate::Interpolation;
pub use parameters::{averaged_knots, centripetal_parameters};
