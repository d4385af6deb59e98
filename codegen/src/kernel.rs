//! The fused hot-loop kernel: from x = [φ, φ̇, φ̈, x_b, y_b] to θ, θ̇, θ̈,
//! τ and F, composed from the derived polynomials by substituting the
//! atoms with their values from the inverse kinematics.
//!
//! The inverse kinematics is branch-free and needs only sin φ, cos φ and
//! one square root: cos θ2 from the law of cosines (clamped to [−1, 1]
//! so that rounding just outside the workspace cannot give a NaN),
//! sin θ2 = e·√((1 − c)(1 + c)) with the elbow branch e = `arm.elbow`, a
//! runtime parameter (+1: θ2 ≥ 0, the paper's; −1: θ2 ≤ 0, the mirrored
//! elbow; the product (1 − c)(1 + c) keeps its relative accuracy near
//! c = ±1), then sin θ1 and cos θ1 by solving the 2×2 rotation. atan2 is
//! called only to output θ itself.
//!
//! The branch enters only through that one product: e = ±1 makes it
//! exact, and so is every rule the simplifier applies around it, so with
//! e = +1 every output has the bits it had when the branch was built in.

use std::collections::BTreeMap;

use crate::derive::Derived;
use crate::expr::{Arena, Id};

/// The kernel inputs, in order.
pub const INPUTS: [&str; 5] = ["phi", "phi_d", "phi_dd", "x_b", "y_b"];

/// Kernel outputs (in `Derived`'s symbolic parameters).
pub struct Kernel {
    /// The input variables [φ, φ̇, φ̈, x_b, y_b].
    pub inputs: [Id; 5],
    /// [θ1, θ2, θ̇1, θ̇2, θ̈1, θ̈2, τ1, τ2, F1, F2].
    pub values: [Id; 10],
    /// σ* = F·n with n = (cos φ, sin φ), the force along the door.
    pub along: Id,
    /// u = Jᵀn: τ moves by σu when the force along the door moves by σ.
    pub lever: [Id; 2],
    /// K₃, the door row of K.
    pub door: Id,
}

impl Kernel {
    /// [σ*, u1, u2, K₃]: what the per-node limits need besides τ.
    pub fn limit_terms(&self) -> [Id; 4] {
        [self.along, self.lever[0], self.lever[1], self.door]
    }
}

fn var_index(a: &Arena, id: Id) -> u32 {
    a.as_var(id).expect("a variable")
}

/// Builds the kernel from the derivation.
pub fn build(a: &mut Arena, d: &Derived) -> Kernel {
    let s = &d.sym;
    let [phi, phi_d, phi_dd, _] = s.phi;
    let [x_b, y_b] = s.base;
    let l1 = s.param("arm.l1");
    let l2 = s.param("arm.l2");
    let elbow = s.param("arm.elbow");

    // The knob and its derivatives, with sin φ and cos φ evaluated once.
    let sin_phi = a.sin(phi);
    let cos_phi = a.cos(phi);
    let mut atoms: BTreeMap<u32, Id> = BTreeMap::from([
        (var_index(a, s.sin_phi), sin_phi),
        (var_index(a, s.cos_phi), cos_phi),
    ]);
    let time = time_seeds(a, d);
    let knob_d = a.derivative(&d.knob, &time);
    let knob_dd = a.derivative(&knob_d, &time);
    let pe = a.substitute(&d.knob, &atoms);
    let pe_d = a.substitute(&knob_d, &atoms);
    let pe_dd = a.substitute(&knob_dd, &atoms);

    // Inverse kinematics on the elbow branch sign(sin θ2) = e.
    let dx = a.sub(pe[0], x_b);
    let dy = a.sub(pe[1], y_b);
    let dx2 = a.mul(dx, dx);
    let dy2 = a.mul(dy, dy);
    let r2 = a.add(dx2, dy2);
    let l1sq = a.mul(l1, l1);
    let l2sq = a.mul(l2, l2);
    let lsq = a.add(l1sq, l2sq);
    let num = a.sub(r2, lsq);
    let two = a.constant(2.0);
    let l1l2 = a.mul(l1, l2);
    let den = a.mul(two, l1l2);
    let c2_raw = a.div(num, den);
    let c2 = a.clamp(c2_raw, -1.0, 1.0);
    let one = a.constant(1.0);
    let omc = a.sub(one, c2);
    let opc = a.add(one, c2);
    let prod = a.mul(omc, opc);
    let root = a.sqrt(prod);
    let s2 = a.mul(elbow, root);
    // (dx, dy) = R(θ1) (k1, k2) with k1 = l1 + l2 c2, k2 = l2 s2, and
    // k1² + k2² = r², so (c1, s1) = (k1 dx + k2 dy, k1 dy − k2 dx) / r².
    let l2c2 = a.mul(l2, c2);
    let k1 = a.add(l1, l2c2);
    let k2 = a.mul(l2, s2);
    let inv_r2 = a.div(one, r2);
    let k1dx = a.mul(k1, dx);
    let k2dy = a.mul(k2, dy);
    let k1dy = a.mul(k1, dy);
    let k2dx = a.mul(k2, dx);
    let cn = a.add(k1dx, k2dy);
    let sn = a.sub(k1dy, k2dx);
    let c1 = a.mul(cn, inv_r2);
    let s1 = a.mul(sn, inv_r2);
    let theta1 = a.atan2(s1, c1);
    let theta2 = a.atan2(s2, c2);
    atoms.insert(var_index(a, s.sin[0]), s1);
    atoms.insert(var_index(a, s.cos[0]), c1);
    atoms.insert(var_index(a, s.sin[1]), s2);
    atoms.insert(var_index(a, s.cos[1]), c2);

    // θ̇ = J⁻¹ ṗ_e and θ̈ = J⁻¹ (p̈_e − J̇θ̇), with det J from its normal
    // form l1 l2 sin θ2 (no cancellation).
    let jac: Vec<Id> = d.jacobian.iter().flatten().copied().collect();
    let j = a.substitute(&jac, &atoms);
    let det = a.substitute(&[d.null_vector[2]], &atoms)[0];
    let inv_det = a.div(one, det);
    let solve = |a: &mut Arena, rhs: [Id; 2]| -> [Id; 2] {
        let x0 = a.mul(j[3], rhs[0]);
        let x1 = a.mul(j[1], rhs[1]);
        let y0 = a.mul(j[0], rhs[1]);
        let y1 = a.mul(j[2], rhs[0]);
        let n0 = a.sub(x0, x1);
        let n1 = a.sub(y0, y1);
        [a.mul(n0, inv_det), a.mul(n1, inv_det)]
    };
    let theta_d = solve(a, [pe_d[0], pe_d[1]]);
    atoms.insert(var_index(a, s.theta[1][0]), theta_d[0]);
    atoms.insert(var_index(a, s.theta[1][1]), theta_d[1]);
    let jdqd = a.substitute(&d.jacobian_dot_theta_dot, &atoms);
    let r0 = a.sub(pe_dd[0], jdqd[0]);
    let r1 = a.sub(pe_dd[1], jdqd[1]);
    let theta_dd = solve(a, [r0, r1]);

    // K = [M θ̈ + h; I_hinge φ̈].
    let mm: Vec<Id> = d.mass_matrix.iter().flatten().copied().collect();
    let m = a.substitute(&mm, &atoms);
    let h = a.substitute(&d.bias, &atoms);
    let mut k = [h[0]; 3];
    for i in 0..2 {
        let p = a.mul(m[2 * i], theta_dd[0]);
        let q = a.mul(m[2 * i + 1], theta_dd[1]);
        let pq = a.add(p, q);
        k[i] = a.add(pq, h[i]);
    }
    k[2] = d.door_load;

    // τ = k_τ [g1, g2] with k_τ = gᵀK / (g1² + g2²) (18)–(19).
    let g = a.substitute(&d.null_vector, &atoms);
    let gk: Vec<Id> = (0..3).map(|i| a.mul(g[i], k[i])).collect();
    let gtk = a.sum(gk);
    let g1s = a.mul(g[0], g[0]);
    let g2s = a.mul(g[1], g[1]);
    let g3s = a.mul(g[2], g[2]);
    let g12 = a.add(g1s, g2s);
    let k_tau = a.div(gtk, g12);
    let tau = [a.mul(k_tau, g[0]), a.mul(k_tau, g[1])];

    // F = (EᵀE)⁻¹ Eᵀ ([τ; 0] − K). det(EᵀE) = |g|² (Lagrange's identity:
    // the columns of E are the rows of Eᵀ whose cross product is g), which
    // has no cancellation, unlike the 2×2 determinant.
    let psi = a.substitute(&d.constraint_phi, &atoms);
    let rows = [[j[0], j[1], psi[0]], [j[2], j[3], psi[1]]];
    let w0 = a.sub(tau[0], k[0]);
    let w1 = a.sub(tau[1], k[1]);
    let w2 = a.neg(k[2]);
    let w = [w0, w1, w2];
    let dot3 = |a: &mut Arena, x: [Id; 3], y: [Id; 3]| {
        let t: Vec<Id> = (0..3).map(|i| a.mul(x[i], y[i])).collect();
        a.sum(t)
    };
    let b0 = dot3(a, rows[0], w);
    let b1 = dot3(a, rows[1], w);
    let a00 = dot3(a, rows[0], rows[0]);
    let a01 = dot3(a, rows[0], rows[1]);
    let a11 = dot3(a, rows[1], rows[1]);
    let gg = a.add(g12, g3s);
    let inv_gg = a.div(one, gg);
    let f0a = a.mul(a11, b0);
    let f0b = a.mul(a01, b1);
    let f1a = a.mul(a00, b1);
    let f1b = a.mul(a01, b0);
    let f0 = a.sub(f0a, f0b);
    let f1 = a.sub(f1a, f1b);
    let force = [a.mul(f0, inv_gg), a.mul(f1, inv_gg)];

    // Along the door, n = (cos φ, sin φ) ⊥ ∂Ψ/∂φ: the door row fixes F·n⊥,
    // so every force that moves the door is F + σn, and τ then moves by
    // σ Jᵀn (the arm rows).
    let fc = a.mul(force[0], cos_phi);
    let fs = a.mul(force[1], sin_phi);
    let along = a.add(fc, fs);
    let lever: [Id; 2] = std::array::from_fn(|c| {
        let x = a.mul(j[c], cos_phi);
        let y = a.mul(j[2 + c], sin_phi);
        a.add(x, y)
    });

    Kernel {
        inputs: [phi, phi_d, phi_dd, x_b, y_b],
        values: [
            theta1,
            theta2,
            theta_d[0],
            theta_d[1],
            theta_dd[0],
            theta_dd[1],
            tau[0],
            tau[1],
            force[0],
            force[1],
        ],
        along,
        lever,
        door: k[2],
    }
}

/// Time seeds for the door side only: φ ↦ φ̇ ↦ φ̈, sin φ ↦ cos φ φ̇, ….
fn time_seeds(a: &mut Arena, d: &Derived) -> BTreeMap<u32, Id> {
    let s = &d.sym;
    let ds = a.mul(s.cos_phi, s.phi[1]);
    let sr = a.mul(s.sin_phi, s.phi[1]);
    let dc = a.neg(sr);
    BTreeMap::from([
        (var_index(a, s.phi[0]), s.phi[1]),
        (var_index(a, s.phi[1]), s.phi[2]),
        (var_index(a, s.sin_phi), ds),
        (var_index(a, s.cos_phi), dc),
    ])
}
