//! Numerics shared by every layer: a fast, accurate `atan2` and the unwrapping of angles.
//!
//! The bottom layer: it uses nothing of the crate, and any layer may use it.

mod angle;
mod atan2;

pub use angle::unwrap_near;
pub use atan2::fast_atan2;
