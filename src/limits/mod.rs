//! Limits on the motion and on the torque at each instant (Sec. VII).
//!
//! - [`path`]: bounds on a quantity affine in the door state, held on all
//!   of [0, T] — what the force limit asks of the motion, |K₃| ≤ F_max l3,
//!   and the door stop 0 ≤ φ ≤ φ_T — with exact per-piece extremes (by
//!   [`roots`]) and the barrier instants of a limited solve;
//! - [`minmax`]: the motion with the smallest max |K₃|, hence the smallest
//!   F_max any motion allows, and a strictly feasible start.

pub mod base_check;
pub mod bound;
pub mod clearance;
pub mod constraint;
pub mod instant;
pub mod joints;
pub mod lp;
pub mod minmax;
pub mod path;
pub mod roots;
pub mod torque_scale;

pub use bound::{check_door_stop, BoundKind, PathBound};
