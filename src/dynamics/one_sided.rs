//! One-sided limits at a singular instant: the arm stretched (θ2 = 0) at
//! rest at t = 0 or t = T, on the degenerate path φ̇ = φ̈ = φ⃛ = 0 there.
//!
//! There θ̇ = J⁻¹ṗ_e is 0/0. From (8)–(9) and (21) at θ̇ = 0: Jθ̈ = p̈_e = 0
//! puts θ̈ = κc in the null space of J, c = (l2, −(l1 + l2)), and the part of
//! (21) along e_θ1, which J cannot reach, gives
//! e_θ1ᵀ p_e⁽⁴⁾ = e_θ1ᵀ(∂J/∂θ1 c1 + ∂J/∂θ2 c2)c · 3κ² with p_e⁽⁴⁾ = ∂p_e/∂φ φ⁽⁴⁾.
//! The sign of κ keeps θ2 on the evaluator's elbow branch (θ2 ≥ 0 for
//! elbow +1, θ2 ≤ 0 for −1). τ and F then follow from (11), (18)–(19);
//! a closer's moment at rest is held by F along the arm, at no torque.

use crate::dynamics::{Base, Mechanics, Sample};

/// Which end of the motion.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum End {
    Start,
    End,
}

/// The limit of the sample at a stretched end, given φ and φ⁽⁴⁾ there.
/// None unless the arm is stretched there (within `tol` of l1 + l2) and
/// the knob moves inwards, as a reachable motion must.
pub fn stretched_limit<D: Mechanics + ?Sized>(
    d: &D,
    base: &Base,
    phi: f64,
    phi4: f64,
    tol: f64,
) -> Option<Sample> {
    let [l1, l2, l3] = d.arm_lengths();
    let big = l1 + l2;
    let (sp, cp) = phi.sin_cos();
    let knob = [-l3 * cp, -l3 * sp];
    let r = [knob[0] - base[0], knob[1] - base[1]];
    if (r[0].hypot(r[1]) - big).abs() > tol * big {
        return None;
    }
    let th1 = r[1].atan2(r[0]);
    let e = [th1.cos(), th1.sin()];
    let dp_dphi = [l3 * sp, -l3 * cp];
    // (∂J/∂θ1 c1 + ∂J/∂θ2 c2)c = −l1 l2 (l1 + l2) e_θ1 at θ2 = 0.
    let along = e[0] * dp_dphi[0] + e[1] * dp_dphi[1];
    let kappa2 = -along * phi4 / (3.0 * l1 * l2 * big);
    if !(kappa2 >= 0.0 && kappa2.is_finite()) {
        return None;
    }
    // θ2 ≈ κ c2 t²/2 with c2 < 0 has the sign of −κ: κ ≤ 0 keeps θ2 ≥ 0
    // (elbow +1), κ ≥ 0 keeps θ2 ≤ 0 (elbow −1).
    let kappa = -d.elbow() * kappa2.sqrt();
    let c = [l2, -big];
    let theta = [th1, 0.0];
    let theta_dd = [kappa * c[0], kappa * c[1]];
    let m = d.mass_matrix(&theta);
    let arm = [
        m[0][0] * theta_dd[0] + m[0][1] * theta_dd[1],
        m[1][0] * theta_dd[0] + m[1][1] * theta_dd[1],
    ];
    // h = 0 at θ̇ = 0; the door row is K₃ at rest: the closer's moment
    // (preload + stiffness·φ), 0 for a free door. It enters τ through g3 =
    // det J, which vanishes here: the stretched arm holds it with no torque.
    let door = d.door_load(&[phi, 0.0, 0.0]);
    let g = d.null_vector(&theta, phi);
    let k = (g[0] * arm[0] + g[1] * arm[1] + g[2] * door) / (g[0] * g[0] + g[1] * g[1]);
    let tau = [k * g[0], k * g[1]];
    // E F = [τ; 0] − K, solved by the normal equations as everywhere else.
    let (s1, c1) = th1.sin_cos();
    let jac = [[-big * s1, -l2 * s1], [big * c1, l2 * c1]];
    let dpsi = [-l3 * sp, l3 * cp];
    let col = |i: usize| [jac[i][0], jac[i][1], dpsi[i]];
    let (a, b) = (col(0), col(1));
    let rhs = [tau[0] - arm[0], tau[1] - arm[1], -door];
    let dot = |u: &[f64; 3], v: &[f64; 3]| u[0] * v[0] + u[1] * v[1] + u[2] * v[2];
    let (aa, ab, bb) = (dot(&a, &a), dot(&a, &b), dot(&b, &b));
    let (ar, br) = (dot(&a, &rhs), dot(&b, &rhs));
    let det = aa * bb - ab * ab;
    let force = [(bb * ar - ab * br) / det, (aa * br - ab * ar) / det];
    let s = Sample {
        theta,
        theta_d: [0.0, 0.0],
        theta_dd,
        tau,
        force,
    };
    let finite = s
        .tau
        .iter()
        .chain(&s.force)
        .chain(&s.theta_dd)
        .all(|v| v.is_finite());
    finite.then_some(s)
}
