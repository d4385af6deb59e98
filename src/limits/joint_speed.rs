//! The joint speed limits |θ̇_k(t)| ≤ W_k on all of [0, T]: every real
//! joint has one (URDF's `<limit velocity>`; the UR5e's 180°/s). θ̇ comes
//! from the arm's inverse kinematics along the arc, θ̇ = v(φ) φ̇ with
//! v = dθ/dφ, so the limit depends on the arm and the base, not on the
//! door alone; it is an instant limit on the arm's joint rates, held,
//! started and verified as every instant limit is.

use super::constraint::{MotionLimit, Quantity};

/// `arm.joint_speed_max = [W1, …, WN]` [rad/s], `--joint-speed-max`,
/// Python's `joint_speed_max=`.
pub const JOINT_SPEED: MotionLimit = MotionLimit {
    key: "arm.joint_speed_max",
    name: "joint_speed",
    quantity: Quantity::JointRate,
};
