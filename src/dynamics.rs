//! The one interface to the arm–door dynamics, shared by the generated
//! evaluators and the hand-written nalgebra baseline.
//!
//! Conventions (paper Sec. II–IV, shared/MODEL.md):
//! - origin at the hinge, knob at p_e = (−l3 cos φ, −l3 sin φ);
//! - base at (x_b, y_b); inverse kinematics on the branch θ2 ≥ 0, θ1 from +x;
//! - E (3×2) with Eᵀ = [J, ∂Ψ/∂φ], ∂Ψ/∂φ = (−l3 sin φ, l3 cos φ);
//! - K = [M θ̈ + h; I_hinge φ̈], I_hinge = I_door + m_door·c_door²;
//! - g = (row 1 of Eᵀ) × (row 2 of Eᵀ), so g3 = det J and gᵀE = 0 always;
//! - τ = k [g1, g2] with k = gᵀK / (g1² + g2²) (18–19);
//! - F, the force on the door at the knob, solves E F = [τ; 0] − K in the
//!   least-squares sense, F = (EᵀE)⁻¹Eᵀ([τ; 0] − K): exact, as that system
//!   is consistent, and defined wherever τ is, even at det J = 0.

/// Door state at one instant: [φ, φ̇, φ̈] in rad, rad/s, rad/s².
pub type DoorState = [f64; 3];
/// Robot base location (x_b, y_b) in metres, in the hinge frame.
pub type Base = [f64; 2];
/// Joint angles or their derivatives, [θ1, θ2].
pub type Joints = [f64; 2];
/// Partial derivatives with respect to [φ, φ̇, φ̈, x_b, y_b].
pub type Partials = [f64; 5];

/// Everything one time sample gives.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Sample {
    /// θ, branch θ2 ≥ 0.
    pub theta: Joints,
    /// θ̇ = J⁻¹ ṗ_e.
    pub theta_d: Joints,
    /// θ̈ = J⁻¹ (p̈_e − J̇θ̇).
    pub theta_dd: Joints,
    /// Minimum-norm joint torque [N m].
    pub tau: [f64; 2],
    /// Force on the door at the knob [N].
    pub force: [f64; 2],
}

/// A sample with the partials of τ and F.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SampleGrad {
    pub value: Sample,
    /// `d_tau[i][j]` = ∂τ_i / ∂x_j, x = [φ, φ̇, φ̈, x_b, y_b].
    pub d_tau: [Partials; 2],
    /// `d_force[i][j]` = ∂F_i / ∂x_j.
    pub d_force: [Partials; 2],
}

/// States per call of [`Dynamics::torque_grad_states`].
pub const LANES: usize = generated::math::LANES;

/// τ with its partials w.r.t. the door state only.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct TorqueGrad {
    /// Minimum-norm joint torque [N m].
    pub tau: [f64; 2],
    /// `d_tau[i][j]` = ∂τ_i / ∂s_j, s = [φ, φ̇, φ̈].
    pub d_tau: [[f64; 3]; 2],
}

/// The arm–door model at fixed parameters.
///
/// Implementations never panic; off the reachable set or where g1 = g2 = 0
/// they return non-finite numbers, which callers must screen (see
/// [`crate::reach`]).
pub trait Dynamics: Sync + Send {
    /// Which implementation this is, for reports ("generated::paper", ...).
    fn name(&self) -> String;
    /// Link lengths [l1, l2, l3].
    fn lengths(&self) -> [f64; 3];
    /// One sample: θ, θ̇, θ̈, τ and F.
    fn sample(&self, s: &DoorState, base: &Base) -> Sample;
    /// One sample with ∂τ and ∂F with respect to [φ, φ̇, φ̈, x_b, y_b].
    fn sample_grad(&self, s: &DoorState, base: &Base) -> SampleGrad;
    /// τ and ∂τ/∂[φ, φ̇, φ̈] at [`LANES`] states at once: all that the cost
    /// gradient and its Gauss–Newton matrix need, so an implementation can
    /// skip θ, F and the base partials and evaluate the states as one
    /// vector. The default takes them from [`Dynamics::sample_grad`].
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
    /// Arm mass matrix M(θ).
    fn mass_matrix(&self, theta: &Joints) -> [[f64; 2]; 2];
    /// Arm bias h(θ, θ̇) = Ṁθ̇ − ∂E_a/∂θ.
    fn bias(&self, theta: &Joints, theta_d: &Joints) -> [f64; 2];
    /// Door inertia about the hinge.
    fn hinge_inertia(&self) -> f64;
    /// Null vector g of E: gᵀE = 0, from the cross product (valid at det J = 0).
    fn null_vector(&self, theta: &Joints, phi: f64) -> [f64; 3];
    /// p_e⁽⁴⁾ of (21) from θ and its first four derivatives, returned as
    /// the three terms [Jθ⁽⁴⁾, 3(∂J/∂θ1 θ̈1 + ∂J/∂θ2 θ̈2)θ̈, Rθ̇].
    fn fourth_derivative_terms(&self, theta: &[Joints; 5]) -> [[f64; 2]; 3];
}
