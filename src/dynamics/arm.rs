//! One interface for every arm (as Pinocchio's one `Model` serves every
//! robot): [`ArmModel`] is what the solve path needs of an arm of `N`
//! joints holding the knob, whatever its grasp. The solver, the checks,
//! the limits, the statuses and the outputs are written once against it;
//! an arm is an adapter: the paper's two links with a hinge grasp (any
//! [`super::Dynamics`], in [`super::two_link`]) and three links with a
//! rigid one ([`super::rigid_three`]).
//!
//! Quantities per instant come in a fixed order: the door state
//! s = [φ, φ̇, φ̈], the base b = [x_b, y_b], joints 1…N from the base.

use door_params::Task;

use super::force_limit::ForceLimit;
use super::reach::Reachability;
use super::{Base, DoorState, Lanes, LANES};
use crate::numerics::golden_max;

/// Everything one instant gives [rad, rad/s, rad/s², N m, N, N m].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sample<const N: usize> {
    /// θ (θ1 in the world frame, from +x).
    pub theta: [f64; N],
    pub theta_d: [f64; N],
    pub theta_dd: [f64; N],
    /// The minimum-norm joint torque.
    pub tau: [f64; N],
    /// The hand's force on the door at the knob.
    pub force: [f64; 2],
    /// The moment the grasp transmits to the leaf (None for a hinge).
    pub moment: Option<f64>,
}

/// τ and ∂τ/∂(φ, φ̇, φ̈) at one instant.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TorqueGrad<const N: usize> {
    pub tau: [f64; N],
    /// `d_tau[i][j]` = ∂τ_i/∂s_j.
    pub d_tau: [[f64; 3]; N],
}

/// [`TorqueGrad`] at [`LANES`] states at once: lane l is state l.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TorqueGradLanes<const N: usize> {
    pub tau: [Lanes; N],
    pub d_tau: [[Lanes; 3]; N],
}

/// τ and ∂τ/∂(φ, φ̇, φ̈, x_b, y_b): what the base's refinement needs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TorqueBaseGrad<const N: usize> {
    pub tau: [f64; N],
    pub d_tau: [[f64; 5]; N],
}

/// θ̇ and ∂θ̇/∂(φ, φ̇, φ̈): the joint rates of the one-degree-of-freedom
/// chain, θ̇ = v(φ) φ̇ with v = dθ/dφ.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RateGrad<const N: usize> {
    pub rate: [f64; N],
    pub d_rate: [[f64; 3]; N],
}

/// An arm of `N` joints holding the knob of one door: the closed chain
/// with one degree of freedom, as the solve path sees it.
///
/// Implementations never panic; off the reachable set they return
/// non-finite numbers, which callers screen with [`ArmModel::reach`].
pub trait ArmModel<const N: usize>: Sync + Send + Sized {
    /// Which implementation this is, for reports.
    fn name(&self) -> String;
    /// The elbow branch of the inverse kinematics (the sign of θ2).
    fn elbow(&self) -> f64;
    /// The same arm on the branch of sign `elbow`.
    fn on_branch(&self, elbow: f64) -> Self;
    /// I_hinge [kg m²].
    fn hinge_inertia(&self) -> f64;
    /// Hinge to knob [m].
    fn knob_distance(&self) -> f64;
    /// The links' lengths [m], from the base.
    fn link_lengths(&self) -> [f64; N];
    /// Where a base can hold the knob along the whole arc, and where the
    /// arm is singular.
    fn reach(&self, task: &Task) -> Reachability;

    /// One instant: θ, θ̇, θ̈, τ, the hand's force and moment.
    fn sample(&self, s: &DoorState, base: &Base) -> Sample<N>;
    /// τ at [`LANES`] states at once (the cost's dense check).
    fn torque_states(&self, s: &[DoorState; LANES], base: &Base) -> [[f64; N]; LANES];
    /// τ and ∂τ/∂s at [`LANES`] states, lane-major: the cost's hot loop.
    fn torque_grad_lanes(&self, s: &[Lanes; 3], base: &Base) -> TorqueGradLanes<N>;
    /// τ and its partials in the state and the base.
    fn torque_base_grad(&self, s: &DoorState, base: &Base) -> TorqueBaseGrad<N>;
    /// θ̇ and its partials in the state.
    fn rate_grad(&self, s: &DoorState, base: &Base) -> RateGrad<N>;
    /// The hand's force on the door F and ∂F/∂s.
    fn force_grad(&self, s: &DoorState, base: &Base) -> ([f64; 2], [[f64; 3]; 2]);
    /// ‖F‖ and ∂‖F‖/∂s (from [`ArmModel::force_grad`]).
    fn force_norm_grad(&self, s: &DoorState, base: &Base) -> (f64, [f64; 3]) {
        let (f, d) = self.force_grad(s, base);
        let n = f[0].hypot(f[1]);
        let inv = if n > 0.0 { 1.0 / n } else { 0.0 };
        (
            n,
            std::array::from_fn(|r| (f[0] * d[0][r] + f[1] * d[1][r]) * inv),
        )
    }

    /// Whether the hand-force limit ‖F‖ ≤ F_max is a per-instant choice
    /// of the torque in closed form (Sec. VII, the hinge grasp): then the
    /// `limited_*` methods apply it. Where it is not, the limit is a
    /// constraint on the motion instead.
    fn force_transform(&self) -> bool {
        false
    }
    /// [`ArmModel::torque_grad_lanes`] under the force limit.
    fn limited_grad_lanes(
        &self,
        s: &[Lanes; 3],
        base: &Base,
        _limit: &ForceLimit,
    ) -> TorqueGradLanes<N> {
        self.torque_grad_lanes(s, base)
    }
    /// [`ArmModel::torque_states`] under the force limit.
    fn limited_states(
        &self,
        s: &[DoorState; LANES],
        base: &Base,
        _limit: &ForceLimit,
    ) -> [[f64; N]; LANES] {
        self.torque_states(s, base)
    }
    /// [`ArmModel::torque_base_grad`] under the force limit; None where no
    /// force within it drives the door.
    fn limited_base_grad(
        &self,
        s: &DoorState,
        base: &Base,
        _limit: &ForceLimit,
    ) -> Option<TorqueBaseGrad<N>> {
        Some(self.torque_base_grad(s, base))
    }
    /// The free sample `free` at state `s` under the force limit, and by
    /// how much the door alone exceeds it (> 0: no force within it drives
    /// the door).
    fn limited(&self, free: &Sample<N>, _s: &DoorState, _limit: &ForceLimit) -> (Sample<N>, f64) {
        (*free, f64::NEG_INFINITY)
    }
    /// Where the force limit switches on or off: a function of the state
    /// whose sign changes there (τ has a kink, which a dense integral must
    /// be cut at).
    fn force_switch(&self, _s: &DoorState, _base: &Base, _limit: &ForceLimit) -> f64 {
        f64::NAN
    }

    /// The sample at an end of the motion where the arm is singular and
    /// the motion rests, given φ⁽⁴⁾ there: its one-sided limit, where the
    /// arm knows it (the regular formulas are 0/0 there).
    fn end_sample(&self, _s: &DoorState, _phi4: f64, _base: &Base) -> Option<Sample<N>> {
        None
    }

    /// θ holding the knob at φ on the arm's branch (θ1 world, wrapped to
    /// (−π, π]): the pose, a function of φ alone.
    fn pose(&self, phi: f64, base: &Base) -> [f64; N];
    /// Joints 1…N in the plane with the hand on the knob at φ (joint 1 is
    /// the base).
    fn joint_points(&self, phi: f64, base: &Base) -> [[f64; 2]; N];
    /// The least and largest value of each joint's angle along the arc
    /// φ ∈ [0, φ_T] (θ1 world and unwrapped from φ = 0).
    fn joint_extremes(&self, task: &Task, base: &Base) -> [[f64; 2]; N] {
        sampled_extremes(&|phi| self.pose(phi, base), task.final_angle)
    }
}

/// Samples of a pose along the arc before refinement.
const ARC_SAMPLES: usize = 2000;

/// Each joint's least and largest angle over φ ∈ [0, φ_T] of `pose`,
/// unwrapped from its value at φ = 0: a scan of [`ARC_SAMPLES`] angles,
/// refined by golden-section search at its interior extremes.
pub fn sampled_extremes<const N: usize>(
    pose: &dyn Fn(f64) -> [f64; N],
    phi_t: f64,
) -> [[f64; 2]; N] {
    let tau = std::f64::consts::TAU;
    let near = |v: f64, prev: f64| v - tau * ((v - prev) / tau).round();
    let dp = phi_t / ARC_SAMPLES as f64;
    let mut vals: Vec<[f64; N]> = Vec::with_capacity(ARC_SAMPLES + 1);
    for k in 0..=ARC_SAMPLES {
        let mut v = pose(k as f64 * dp);
        if let Some(prev) = vals.last() {
            for j in 0..N {
                v[j] = near(v[j], prev[j]);
            }
        }
        vals.push(v);
    }
    std::array::from_fn(|j| {
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for (k, v) in vals.iter().enumerate() {
            let v = v[j];
            lo = lo.min(v);
            hi = hi.max(v);
            if k == 0 || k == ARC_SAMPLES {
                continue;
            }
            let (a, b) = (vals[k - 1][j], vals[k + 1][j]);
            let p = k as f64 * dp;
            let f = |q: f64| near(pose(q)[j], v);
            if v >= a && v >= b {
                hi = hi.max(golden_max(&f, p - dp, p + dp, 0.0).1);
            }
            if v <= a && v <= b {
                lo = lo.min(-golden_max(&|q| -f(q), p - dp, p + dp, 0.0).1);
            }
        }
        [lo, hi]
    })
}
