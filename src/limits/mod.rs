//! Limits on the motion and on the torque at each instant (Sec. VII).
//!
//! - [`force`]: the hand-force limit ‖F‖ ≤ F_max as a per-node transform
//!   of the kernel's line of consistent torques (the cost uses it);
//! - [`accel`]: what that limit asks of the motion, |φ̈(t)| ≤ A, with its
//!   exact per-piece maxima and the barrier instants of a limited solve;
//! - [`minmax`]: the motion with the smallest max |φ̈|, hence the smallest
//!   F_max any motion allows, and a strictly feasible start.

pub mod accel;
pub mod force;
pub mod minmax;

pub use force::{ForceLimit, Limited};
