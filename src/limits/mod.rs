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
pub mod joint_speed;
pub mod joints;
pub mod lp;
pub mod minmax;
pub mod path;
pub mod piece;
pub mod roots;
pub mod torque_scale;

pub use bound::{check_door_stop, BoundKind, PathBound};

use door_params::ArmLimits;

use constraint::{MotionLimit, Quantity};

/// One limit |q_k(t)| ≤ m_k on the motion at every instant, as the problem
/// lists it: a quantity of the arm and its bounds, one per value.
#[derive(Clone, Debug, PartialEq)]
pub struct InstantLimit {
    /// Its name in outputs ("torque", "joint_speed", "force").
    pub name: &'static str,
    pub quantity: Quantity,
    pub max: Vec<f64>,
}

/// Every registered motion limit.
pub const MOTION_LIMITS: &[MotionLimit] = &[joint_speed::JOINT_SPEED];

/// The motion limit of `key` (params key, keyword or option), if any.
pub fn motion_limit(name: &str) -> Option<&'static MotionLimit> {
    MOTION_LIMITS
        .iter()
        .find(|m| m.key == name || m.keyword() == name || m.option() == name)
}

/// The problem's instant limits: the torque limits, each registered
/// motion limit the arm's lists give, and the hand-force limit `fmax`
/// where the arm has no closed-form transform for it (a rigid grasp: then
/// ‖F(t)‖ ≤ F_max on the minimum-norm wrench).
pub fn instant_limits(
    arm: &ArmLimits,
    fmax: Option<f64>,
    force_transform: bool,
) -> Vec<InstantLimit> {
    let mut out = Vec::new();
    if let Some(t) = &arm.torque_max {
        out.push(InstantLimit {
            name: "torque",
            quantity: Quantity::Torque,
            max: t.clone(),
        });
    }
    for m in MOTION_LIMITS {
        if let Some(max) = arm.motion.get(m.key) {
            out.push(InstantLimit {
                name: m.name,
                quantity: m.quantity,
                max: max.clone(),
            });
        }
    }
    if let Some(f) = fmax.filter(|_| !force_transform) {
        out.push(InstantLimit {
            name: "force",
            quantity: Quantity::ForceNorm,
            max: vec![f],
        });
    }
    out
}
