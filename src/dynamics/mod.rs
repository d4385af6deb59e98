//! The arm–door dynamics behind two narrow traits: [`Kernel`], what the
//! optimiser's hot loop evaluates at every quadrature node, and
//! [`Mechanics`], the Sec. VI quantities (M, h, J, g, the terms of (21))
//! that only the singular analysis and the reports need. Both are
//! implemented by the generated evaluators ([`generated`]) and by the
//! hand-written nalgebra baseline ([`handwritten`]); [`reach`] says where
//! a base can hold the knob at all.
//!
//! Conventions (paper Sec. II–IV, docs/model.md):
//! - origin at the hinge, knob at p_e = (−l3 cos φ, −l3 sin φ);
//! - base at (x_b, y_b); inverse kinematics on the elbow branch of
//!   `Mechanism::elbow` (+1: θ2 ≥ 0, the paper's; −1: θ2 ≤ 0, the mirrored
//!   elbow), θ1 from +x;
//! - E (3×2) with Eᵀ = [J, ∂Ψ/∂φ], ∂Ψ/∂φ = (−l3 sin φ, l3 cos φ);
//! - K = [M θ̈ + h; I_hinge φ̈], I_hinge = I_door + m_door·c_door²;
//! - g = (row 1 of Eᵀ) × (row 2 of Eᵀ), so g3 = det J and gᵀE = 0 always;
//! - τ = k [g1, g2] with k = gᵀK / (g1² + g2²) (18–19);
//! - F, the force on the door at the knob, solves E F = [τ; 0] − K in the
//!   least-squares sense, F = (EᵀE)⁻¹Eᵀ([τ; 0] − K): exact, as that system
//!   is consistent, and defined wherever τ is, even at det J = 0.

pub mod arm;
pub mod evaluator;
pub mod force_limit;
pub mod generated;
pub mod handwritten;
pub mod one_sided;
pub mod reach;
pub mod rigid_three;
pub mod two_link;
pub(crate) mod wide;

/// Door state at one instant: [φ, φ̇, φ̈] in rad, rad/s, rad/s².
pub type DoorState = [f64; 3];
/// Robot base location (x_b, y_b) in metres, in the hinge frame.
pub type Base = [f64; 2];
/// Joint angles or their derivatives, [θ1, θ2].
pub type Joints = [f64; 2];
/// Partial derivatives with respect to [φ, φ̇, φ̈, x_b, y_b].
pub type Partials = [f64; 5];

/// Everything one time sample gives: θ, θ̇, θ̈, τ and F.
pub type Sample = ::generated::Kernel<f64>;
/// τ and F alone: a sample without θ, θ̇, θ̈.
pub type TorqueForce = ::generated::TorqueForce<f64>;
/// A sample with ∂τ and ∂F with respect to [φ, φ̇, φ̈, x_b, y_b].
pub type SampleGrad = ::generated::KernelGrad<f64, 5>;
/// τ with its partials with respect to the door state [φ, φ̇, φ̈].
pub type TorqueGrad = ::generated::TorqueGrad<f64, 3>;
/// The line of consistent torques and the door's generalised force, with
/// `N` partials (3: the door state; 5: and the base).
pub type LimitTerms<const N: usize> = ::generated::LimitTerms<f64, N>;
/// The three terms of (21).
pub type FourthDerivativeTerms = ::generated::FourthDerivativeTerms<f64>;

/// States per call of the batched kernels.
pub const LANES: usize = ::generated::math::LANES;
/// One value per state of a batch of [`LANES`].
pub use ::generated::math::Lanes;
/// [`TorqueGrad`] for a batch: lane l is state l.
pub type TorqueGradLanes = ::generated::TorqueGrad<Lanes, 3>;

/// What the optimiser evaluates at every node, at fixed parameters.
///
/// Implementations never panic; off the reachable set or where g1 = g2 = 0
/// they return non-finite numbers, which callers must screen (see
/// [`reach`]).
pub trait Kernel: Sync + Send {
    /// Which implementation this is, for reports ("generated::paper", ...).
    fn name(&self) -> String;
    /// Link lengths [l1, l2, l3].
    fn lengths(&self) -> [f64; 3];
    /// Door inertia about the hinge.
    fn hinge_inertia(&self) -> f64;
    /// One sample: θ, θ̇, θ̈, τ and F.
    fn sample(&self, s: &DoorState, base: &Base) -> Sample;
    /// One sample with ∂τ and ∂F with respect to [φ, φ̇, φ̈, x_b, y_b].
    fn sample_grad(&self, s: &DoorState, base: &Base) -> SampleGrad;
    /// τ and F at [`LANES`] states at once: what array front ends (the
    /// Python package) evaluate. The default takes them from
    /// [`Kernel::sample`].
    fn torque_force_states(&self, s: &[DoorState; LANES], base: &Base) -> [TorqueForce; LANES] {
        s.map(|s| {
            let k = self.sample(&s, base);
            TorqueForce {
                tau: k.tau,
                force: k.force,
            }
        })
    }
    /// τ and ∂τ/∂[φ, φ̇, φ̈] at [`LANES`] states at once: all that the cost
    /// gradient and its Gauss–Newton matrix need. The default takes them
    /// from [`Kernel::sample_grad`].
    fn torque_grad_states(&self, s: &[DoorState; LANES], base: &Base) -> [TorqueGrad; LANES] {
        s.map(|s| {
            let g = self.sample_grad(&s, base);
            let row = |i: usize| [g.d_tau[i][0], g.d_tau[i][1], g.d_tau[i][2]];
            TorqueGrad {
                tau: g.value.tau,
                d_tau: [row(0), row(1)],
            }
        })
    }
    /// [`Kernel::torque_grad_states`] lane-major in and out (component j of
    /// `s` holds φ, φ̇, φ̈ of every state): what the cost gradient's blocked
    /// products read and write. The default goes through the arrays.
    fn torque_grad_lanes(&self, s: &[Lanes; 3], base: &Base) -> TorqueGradLanes {
        let states = std::array::from_fn(|l| s.map(|c| c.0[l]));
        let g = self.torque_grad_states(&states, base);
        let lanes = |f: &dyn Fn(&TorqueGrad) -> f64| Lanes(g.each_ref().map(f));
        TorqueGradLanes {
            tau: [0, 1].map(|i| lanes(&|t| t.tau[i])),
            d_tau: [0, 1].map(|i| [0, 1, 2].map(|r| lanes(&|t| t.d_tau[i][r]))),
        }
    }
    /// The line of consistent torques at one state, with partials w.r.t.
    /// [φ, φ̇, φ̈, x_b, y_b]: what the per-node limits transform.
    fn limit_terms(&self, s: &DoorState, base: &Base) -> LimitTerms<5>;
    /// [`Kernel::limit_terms`] with the door-state partials only, at
    /// [`LANES`] states at once. The default calls it state by state.
    fn limit_terms_states(&self, s: &[DoorState; LANES], base: &Base) -> [LimitTerms<3>; LANES] {
        s.map(|s| state_columns(&self.limit_terms(&s, base)))
    }
}

/// The first three (door-state) partials of limit terms.
pub fn state_columns(t: &LimitTerms<5>) -> LimitTerms<3> {
    let cut = |r: &[f64; 5]| [r[0], r[1], r[2]];
    LimitTerms {
        tau: t.tau,
        d_tau: [cut(&t.d_tau[0]), cut(&t.d_tau[1])],
        along: t.along,
        d_along: cut(&t.d_along),
        lever: t.lever,
        d_lever: [cut(&t.d_lever[0]), cut(&t.d_lever[1])],
        door: t.door,
        d_door: cut(&t.d_door),
    }
}

/// The arm's mechanics at a configuration: what Sec. VI and the one-sided
/// limits at a stretched arm need, where the kernel (which divides by
/// det J) cannot be used.
pub trait Mechanics: Sync + Send {
    /// Link lengths [l1, l2, l3].
    fn arm_lengths(&self) -> [f64; 3];
    /// The elbow branch the kernel's inverse kinematics takes: +1 for
    /// θ2 ≥ 0, −1 for θ2 ≤ 0. What picks the side of a one-sided limit at
    /// a stretched arm.
    fn elbow(&self) -> f64;
    /// Arm mass matrix M(θ).
    fn mass_matrix(&self, theta: &Joints) -> [[f64; 2]; 2];
    /// Arm bias h(θ, θ̇) = Ṁθ̇ − ∂E_a/∂θ.
    fn bias(&self, theta: &Joints, theta_d: &Joints) -> [f64; 2];
    /// J = ∂f2/∂θ (10), `[row][column]`.
    fn jacobian(&self, theta: &Joints) -> [[f64; 2]; 2];
    /// Null vector g of E: gᵀE = 0, from the cross product (valid at det J = 0).
    fn null_vector(&self, theta: &Joints, phi: f64) -> [f64; 3];
    /// The terms of p_e⁽⁴⁾ (21) from θ and its first four derivatives.
    fn fourth_derivative_terms(&self, theta: &[Joints; 5]) -> FourthDerivativeTerms;
    /// K₃ at a door state: the door row of K, the generalised force the
    /// hand must supply to move the door (I_hinge φ̈ for a free door).
    fn door_load(&self, s: &DoorState) -> f64;
}

/// The same evaluator on another elbow branch.
pub trait OnBranch: Sized {
    /// This evaluator with the elbow branch of sign `elbow` (±1).
    fn on_branch(&self, elbow: f64) -> Self;
}

/// The three traits: a whole evaluator.
pub trait Dynamics: Kernel + Mechanics + OnBranch {}
impl<T: Kernel + Mechanics + OnBranch> Dynamics for T {}
