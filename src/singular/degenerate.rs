//! Sec. VI-A as a check: at the stretched arm at rest (θ2 = 0, θ̇ = 0) the
//! knob's velocity and acceleration along the arm vanish (20), while a bounded
//! torque still gives a fourth derivative along it through (21).

use nalgebra::{Matrix2, Vector2};
use serde::Serialize;

use crate::dynamics::Mechanics;

/// Components along e_θ1 = (cos θ1, sin θ1) of the knob's derivatives.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct DegenerateCheck {
    pub theta1: f64,
    pub tau: [f64; 2],
    /// θ̈ = M⁻¹τ, the arm's response at rest.
    pub theta_dd: [f64; 2],
    /// e_θ1ᵀ ṗ_e, e_θ1ᵀ p̈_e and e_θ1ᵀ p_e⁽⁴⁾.
    pub along_velocity: f64,
    pub along_acceleration: f64,
    pub along_fourth: f64,
    /// The three terms of (21), [Jθ⁽⁴⁾, 3(∂J/∂θ1 θ̈1 + ∂J/∂θ2 θ̈2)θ̈, Rθ̇].
    pub terms: [[f64; 2]; 3],
}

/// Evaluates (20) and (21) at θ = (θ1, 0), θ̇ = 0 under the torque `tau`.
pub fn degenerate_check(d: &dyn Mechanics, theta1: f64, tau: [f64; 2]) -> DegenerateCheck {
    let th = [theta1, 0.0];
    let m = d.mass_matrix(&th);
    let m = Matrix2::new(m[0][0], m[0][1], m[1][0], m[1][1]);
    let thdd = m.try_inverse().unwrap_or(Matrix2::zeros()) * Vector2::from(tau);
    // θ⃛ and θ⁽⁴⁾ are any bounded values: with θ̇ = 0 they have no e_θ1 part.
    let theta_dd = [thdd[0], thdd[1]];
    let derivs = [th, [0.0, 0.0], theta_dd, [0.3, -0.2], [1.0, 2.0]];
    let terms = d.fourth_derivative_terms(&derivs);
    let e = [theta1.cos(), theta1.sin()];
    let along = |v: [f64; 2]| e[0] * v[0] + e[1] * v[1];
    let [l1, l2, _] = d.arm_lengths();
    let (s1, c1) = theta1.sin_cos();
    // J at the stretched arm; ṗ = Jθ̇ = 0 and p̈ = Jθ̈ + J̇θ̇ = Jθ̈.
    let jac = [[-(l1 + l2) * s1, -l2 * s1], [(l1 + l2) * c1, l2 * c1]];
    let times = |v: [f64; 2]| {
        [
            jac[0][0] * v[0] + jac[0][1] * v[1],
            jac[1][0] * v[0] + jac[1][1] * v[1],
        ]
    };
    let pd = times(derivs[1]);
    let pdd = times(theta_dd);
    let terms = [terms.j_theta4, terms.jacobian_rate, terms.r_theta_d];
    let p4 = [
        terms[0][0] + terms[1][0] + terms[2][0],
        terms[0][1] + terms[1][1] + terms[2][1],
    ];
    DegenerateCheck {
        theta1,
        tau,
        theta_dd,
        along_velocity: along(pd),
        along_acceleration: along(pdd),
        along_fourth: along(p4),
        terms,
    }
}
