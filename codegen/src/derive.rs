//! Mechanism → expressions: the arm–door model derived from its geometry
//! and mass description (paper Sec. II–IV, VI-A; conventions of
//! `src/dynamics.rs`). No textbook formula is typed in: positions are
//! written down, everything else comes from differentiation.
//!
//! Angles enter through atoms s_i = sin θ_i, c_i = cos θ_i (and sin φ,
//! cos φ), with their derivatives given as seeds (∂s_i/∂θ_i = c_i, …), so
//! that results are polynomials the normal form of [`crate::poly`] can
//! simplify, and so that the kernel can supply the atoms algebraically
//! from the inverse kinematics instead of calling sin and cos.
//! Parameters are symbolic here; [`crate::model`] folds them.

use std::collections::BTreeSet;

use crate::diff::Seeds;
use crate::expr::{Arena, Id};
use door_params::{MECHANISM_KEYS, N_PARAMS};

/// The variables of the derivation.
pub struct Symbols {
    /// Mechanism parameters, in `MECHANISM_KEYS` order, named "arm.l1", ….
    pub params: [Id; N_PARAMS],
    /// `theta[k][j]`: the k-th time derivative of θ_{j+1}, k = 0..=4.
    pub theta: [[Id; 2]; 5],
    /// sin θ_j, cos θ_j.
    pub sin: [Id; 2],
    pub cos: [Id; 2],
    /// sin φ, cos φ.
    pub sin_phi: Id,
    pub cos_phi: Id,
    /// φ, φ̇, φ̈, φ⃛.
    pub phi: [Id; 4],
    /// Base (x_b, y_b).
    pub base: [Id; 2],
}

impl Symbols {
    fn new(a: &mut Arena) -> Symbols {
        let params = MECHANISM_KEYS.map(|(sec, key)| a.var(&format!("{sec}.{key}")));
        let theta = [0, 1, 2, 3, 4].map(|k| [1, 2].map(|j| a.var(&format!("theta{j}^({k})"))));
        Symbols {
            params,
            theta,
            sin: [a.var("sin_theta1"), a.var("sin_theta2")],
            cos: [a.var("cos_theta1"), a.var("cos_theta2")],
            sin_phi: a.var("sin_phi"),
            cos_phi: a.var("cos_phi"),
            phi: [
                a.var("phi"),
                a.var("phi_d"),
                a.var("phi_dd"),
                a.var("phi_ddd"),
            ],
            base: [a.var("x_b"), a.var("y_b")],
        }
    }

    /// A parameter by its "section.key" name.
    pub fn param(&self, name: &str) -> Id {
        let i = MECHANISM_KEYS
            .iter()
            .position(|(s, k)| format!("{s}.{k}") == name)
            .unwrap_or_else(|| panic!("no parameter {name}"));
        self.params[i]
    }

    /// The (sin, cos) pairs for the Pythagorean identity.
    pub fn pairs(&self) -> [(Id, Id); 3] {
        [
            (self.sin[0], self.cos[0]),
            (self.sin[1], self.cos[1]),
            (self.sin_phi, self.cos_phi),
        ]
    }
}

/// Everything derived, as polynomials in the atoms (normal form).
pub struct Derived {
    pub sym: Symbols,
    /// f1(φ) (5), the knob.
    pub knob: [Id; 2],
    /// f2(θ) (6), the hand.
    pub hand: [Id; 2],
    /// Ψ = f2 − f1 (7).
    pub constraint: [Id; 2],
    /// J[i][j] = ∂f2_i/∂θ_j (10).
    pub jacobian: [[Id; 2]; 2],
    /// [k][i][j] = ∂J_ij/∂θ_k (22–23).
    pub jacobian_partials: [[[Id; 2]; 2]; 2],
    /// J̇θ̇.
    pub jacobian_dot_theta_dot: [Id; 2],
    /// ∂Ψ/∂φ.
    pub constraint_phi: [Id; 2],
    /// E (12), 3×2: rows of Jᵀ, then ∂Ψ/∂φ.
    pub constraint_matrix: [[Id; 2]; 3],
    /// g = (row 1 of Eᵀ) × (row 2 of Eᵀ), so g3 = det J.
    pub null_vector: [Id; 3],
    /// E_a, the arm's kinetic energy (14).
    pub kinetic_energy: Id,
    /// M(θ) = ∂²E_a/∂θ̇∂θ̇.
    pub mass_matrix: [[Id; 2]; 2],
    /// h = Ṁθ̇ − ∂E_a/∂θ.
    pub bias: [Id; 2],
    /// [Jθ⁽⁴⁾, 3(∂J/∂θ1 θ̈1 + ∂J/∂θ2 θ̈2)θ̈, Rθ̇] of (21).
    pub fourth_derivative_terms: [[Id; 2]; 3],
    /// I_door + m_door c_door².
    pub hinge_inertia: Id,
    /// V(φ) = preload·φ + ½·stiffness·φ², the closer's spring potential.
    pub door_potential: Id,
    /// D(φ̇) = ½(damping + viscous)·φ̇², the closer's and hinge's Rayleigh
    /// dissipation function.
    pub dissipation: Id,
    /// K₃ = I_hinge φ̈ + ∂V/∂φ + ∂D/∂φ̇ + coulomb·tanh(φ̇/smoothing): the door
    /// row of K in (11), in φ, φ̇, φ̈.
    pub door_load: Id,
}

/// The derivation's working state: the arena and the seeds.
pub struct Deriver<'a> {
    pub a: &'a mut Arena,
    pub sym: Symbols,
    param_set: BTreeSet<Id>,
}

impl<'a> Deriver<'a> {
    pub fn new(a: &'a mut Arena) -> Self {
        let sym = Symbols::new(a);
        let param_set = sym.params.iter().copied().collect();
        Deriver { a, sym, param_set }
    }

    fn v(&self, id: Id) -> u32 {
        self.a.as_var(id).expect("a variable")
    }

    /// Seeds of ∂/∂θ_j.
    fn seeds_theta(&mut self, j: usize) -> Seeds {
        let (s, c) = (self.sym.sin[j], self.sym.cos[j]);
        let one = self.a.constant(1.0);
        let minus_s = self.a.neg(s);
        Seeds::from([
            (self.v(self.sym.theta[0][j]), one),
            (self.v(s), c),
            (self.v(c), minus_s),
        ])
    }

    /// Seeds of ∂/∂φ.
    fn seeds_phi(&mut self) -> Seeds {
        let (s, c) = (self.sym.sin_phi, self.sym.cos_phi);
        let one = self.a.constant(1.0);
        let minus_s = self.a.neg(s);
        Seeds::from([
            (self.v(self.sym.phi[0]), one),
            (self.v(s), c),
            (self.v(c), minus_s),
        ])
    }

    /// Seeds of d/dt: each derivative variable maps to the next one, and
    /// an atom to its chain-rule derivative.
    fn seeds_time(&mut self) -> Seeds {
        let mut seeds = Seeds::new();
        for k in 0..4 {
            for j in 0..2 {
                seeds.insert(self.v(self.sym.theta[k][j]), self.sym.theta[k + 1][j]);
            }
        }
        for k in 0..3 {
            seeds.insert(self.v(self.sym.phi[k]), self.sym.phi[k + 1]);
        }
        let rates = [
            (self.sym.sin[0], self.sym.cos[0], self.sym.theta[1][0]),
            (self.sym.sin[1], self.sym.cos[1], self.sym.theta[1][1]),
            (self.sym.sin_phi, self.sym.cos_phi, self.sym.phi[1]),
        ];
        for (s, c, rate) in rates {
            let ds = self.a.mul(c, rate);
            let sr = self.a.mul(s, rate);
            let dc = self.a.neg(sr);
            seeds.insert(self.v(s), ds);
            seeds.insert(self.v(c), dc);
        }
        seeds
    }

    fn normal(&mut self, id: Id) -> Id {
        let pairs = self.sym.pairs();
        self.a.normalize(id, &pairs, &self.param_set)
    }

    fn normal_n<const N: usize>(&mut self, ids: [Id; N]) -> [Id; N] {
        ids.map(|id| self.normal(id))
    }

    fn d_theta(&mut self, e: Id, j: usize) -> Id {
        let seeds = self.seeds_theta(j);
        self.a.derivative(&[e], &seeds)[0]
    }

    fn dt_vec<const N: usize>(&mut self, v: [Id; N]) -> [Id; N] {
        let seeds = self.seeds_time();
        let out = self.a.derivative(&v, &seeds);
        std::array::from_fn(|i| out[i])
    }

    fn dot(&mut self, x: &[Id], y: &[Id]) -> Id {
        let terms: Vec<Id> = x.iter().zip(y).map(|(&p, &q)| self.a.mul(p, q)).collect();
        self.a.sum(terms)
    }

    /// `k · (x, y)`.
    fn scaled(&mut self, k: Id, v: [Id; 2]) -> [Id; 2] {
        v.map(|c| self.a.mul(k, c))
    }

    fn add2(&mut self, u: [Id; 2], v: [Id; 2]) -> [Id; 2] {
        [self.a.add(u[0], v[0]), self.a.add(u[1], v[1])]
    }

    /// Unit vectors along link 1 and link 2 (absolute angle θ1 + θ2),
    /// the latter by the angle-sum formulas on the atoms.
    fn link_directions(&mut self) -> ([Id; 2], [Id; 2]) {
        let [s1, s2] = self.sym.sin;
        let [c1, c2] = self.sym.cos;
        let c1c2 = self.a.mul(c1, c2);
        let s1s2 = self.a.mul(s1, s2);
        let s1c2 = self.a.mul(s1, c2);
        let c1s2 = self.a.mul(c1, s2);
        let c12 = self.a.sub(c1c2, s1s2);
        let s12 = self.a.add(s1c2, c1s2);
        ([c1, s1], [c12, s12])
    }

    /// Runs the whole derivation.
    pub fn derive(mut self) -> Derived {
        let p = |d: &Self, n: &str| d.sym.param(n);
        let (l1, l2, l3) = (p(&self, "arm.l1"), p(&self, "arm.l2"), p(&self, "door.l3"));
        let (m1, m2) = (p(&self, "arm.m1"), p(&self, "arm.m2"));
        let (cm1, cm2) = (p(&self, "arm.c1"), p(&self, "arm.c2"));
        let (i1, i2) = (p(&self, "arm.i1"), p(&self, "arm.i2"));
        let (md, cd, id) = (
            p(&self, "door.mass"),
            p(&self, "door.com"),
            p(&self, "door.inertia"),
        );

        // Kinematics (5)–(7).
        let (u1, u2) = self.link_directions();
        let elbow = self.scaled(l1, u1);
        let reach = self.scaled(l2, u2);
        let arm = self.add2(elbow, reach);
        let hand = self.add2(self.sym.base, arm);
        let hand = self.normal_n(hand);
        let minus_l3 = self.a.neg(l3);
        let knob = [
            self.a.mul(minus_l3, self.sym.cos_phi),
            self.a.mul(minus_l3, self.sym.sin_phi),
        ];
        let psi = [self.a.sub(hand[0], knob[0]), self.a.sub(hand[1], knob[1])];
        let constraint = self.normal_n(psi);

        // J (10) and its partials (22)–(23).
        let mut jacobian = [[hand[0]; 2]; 2];
        for (i, row) in jacobian.iter_mut().enumerate() {
            for (j, entry) in row.iter_mut().enumerate() {
                let d = self.d_theta(hand[i], j);
                *entry = self.normal(d);
            }
        }
        let mut jacobian_partials = [[[hand[0]; 2]; 2]; 2];
        for (k, mat) in jacobian_partials.iter_mut().enumerate() {
            for i in 0..2 {
                for j in 0..2 {
                    let d = self.d_theta(jacobian[i][j], k);
                    mat[i][j] = self.normal(d);
                }
            }
        }
        let theta_d = self.sym.theta[1];
        let mut jdqd = [hand[0]; 2];
        for (i, out) in jdqd.iter_mut().enumerate() {
            let row = self.dt_vec(jacobian[i]);
            let e = self.dot(&row, &theta_d);
            *out = self.normal(e);
        }

        // E (12) and its null vector by the cross product.
        let seeds = self.seeds_phi();
        let dpsi = self.a.derivative(&constraint, &seeds);
        let constraint_phi = self.normal_n([dpsi[0], dpsi[1]]);
        let et = [
            [jacobian[0][0], jacobian[0][1], constraint_phi[0]],
            [jacobian[1][0], jacobian[1][1], constraint_phi[1]],
        ];
        let constraint_matrix = [
            [et[0][0], et[1][0]],
            [et[0][1], et[1][1]],
            [et[0][2], et[1][2]],
        ];
        let cross = |d: &mut Self, a: usize, b: usize| {
            let x = d.a.mul(et[0][a], et[1][b]);
            let y = d.a.mul(et[0][b], et[1][a]);
            let c = d.a.sub(x, y);
            d.normal(c)
        };
        let null_vector = [
            cross(&mut self, 1, 2),
            cross(&mut self, 2, 0),
            cross(&mut self, 0, 1),
        ];

        // Kinetic energy of the links; M and h by Lagrange (13)–(14).
        let com1 = self.scaled(cm1, u1);
        let along2 = self.scaled(cm2, u2);
        let com2 = self.add2(elbow, along2);
        let v1 = self.dt_vec(com1);
        let v2 = self.dt_vec(com2);
        let abs1 = self.sym.theta[0][0];
        let abs2 = self.a.add(self.sym.theta[0][0], self.sym.theta[0][1]);
        let [w1, w2] = self.dt_vec([abs1, abs2]);
        let half = self.a.constant(0.5);
        let mut energy = self.a.constant(0.0);
        for (m, i, v, w) in [(m1, i1, v1, w1), (m2, i2, v2, w2)] {
            let vv = self.dot(&v, &v);
            let ww = self.a.mul(w, w);
            let t = self.a.mul(m, vv);
            let r = self.a.mul(i, ww);
            let both = self.a.add(t, r);
            let e = self.a.mul(half, both);
            energy = self.a.add(energy, e);
        }
        let kinetic_energy = self.normal(energy);
        let mut mass_matrix = [[energy; 2]; 2];
        for i in 0..2 {
            let di = self.a.diff(&[kinetic_energy], theta_d[i])[0];
            for j in 0..2 {
                let dij = self.a.diff(&[di], theta_d[j])[0];
                mass_matrix[i][j] = self.normal(dij);
            }
        }
        let mut bias = [energy; 2];
        for (i, out) in bias.iter_mut().enumerate() {
            let mdot = self.dt_vec(mass_matrix[i]);
            let coriolis = self.dot(&mdot, &theta_d);
            let de = self.d_theta(kinetic_energy, i);
            let h = self.a.sub(coriolis, de);
            *out = self.normal(h);
        }

        // (21): p_e⁽⁴⁾ by four time derivatives, minus the first two terms.
        let mut p4 = hand;
        for _ in 0..4 {
            p4 = self.dt_vec(p4);
        }
        let [q2, q4] = [self.sym.theta[2], self.sym.theta[4]];
        let mut term1 = [hand[0]; 2];
        let mut term2 = [hand[0]; 2];
        let mut term3 = [hand[0]; 2];
        let three = self.a.constant(3.0);
        for i in 0..2 {
            let t1 = self.dot(&jacobian[i], &q4);
            term1[i] = self.normal(t1);
            // Σ_k ∂J/∂θ_k θ̈_k, row i, times θ̈.
            let mut row = [hand[0]; 2];
            for (j, r) in row.iter_mut().enumerate() {
                let parts = [jacobian_partials[0][i][j], jacobian_partials[1][i][j]];
                *r = self.dot(&parts, &q2);
            }
            let t2 = self.dot(&row, &q2);
            let t2 = self.a.mul(three, t2);
            term2[i] = self.normal(t2);
            let rest = self.a.sub(p4[i], term1[i]);
            let rest = self.a.sub(rest, term2[i]);
            term3[i] = self.normal(rest);
        }

        let cd2 = self.a.mul(cd, cd);
        let parallel = self.a.mul(md, cd2);
        let hinge_inertia = self.a.add(id, parallel);

        // The door row: Lagrange's equation of the door with the closer's
        // spring V and the Rayleigh dissipation D, plus the dry friction.
        let [phi, phi_d, phi_dd, _] = self.sym.phi;
        let preload = p(&self, "door.closer.preload");
        let stiffness = p(&self, "door.closer.stiffness");
        let damping = p(&self, "door.closer.damping");
        let viscous = p(&self, "door.friction_viscous");
        let coulomb = p(&self, "door.friction_coulomb");
        let smoothing = p(&self, "door.friction_smoothing");
        let half = self.a.constant(0.5);
        let lin = self.a.mul(preload, phi);
        let phi2 = self.a.mul(phi, phi);
        let k_phi2 = self.a.mul(stiffness, phi2);
        let quad = self.a.mul(half, k_phi2);
        let door_potential = self.a.add(lin, quad);
        let c = self.a.add(damping, viscous);
        let phid2 = self.a.mul(phi_d, phi_d);
        let c_phid2 = self.a.mul(c, phid2);
        let dissipation = self.a.mul(half, c_phid2);
        let seeds = self.seeds_phi();
        let dv = self.a.derivative(&[door_potential], &seeds)[0];
        let dd = self.a.diff(&[dissipation], phi_d)[0];
        let rate = self.a.div(phi_d, smoothing);
        let th = self.a.tanh(rate);
        let dry = self.a.mul(coulomb, th);
        let inertial = self.a.mul(hinge_inertia, phi_dd);
        let sum = self.a.sum([inertial, dv, dd, dry]);
        let door_load = self.normal(sum);

        Derived {
            sym: self.sym,
            knob,
            hand,
            constraint,
            jacobian,
            jacobian_partials,
            jacobian_dot_theta_dot: jdqd,
            constraint_phi,
            constraint_matrix,
            null_vector,
            kinetic_energy,
            mass_matrix,
            bias,
            fourth_derivative_terms: [term1, term2, term3],
            hinge_inertia,
            door_potential,
            dissipation,
            door_load,
        }
    }
}

/// Derives the model in `a`.
pub fn derive(a: &mut Arena) -> Derived {
    Deriver::new(a).derive()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn textbook_forms_come_out() {
        let mut a = Arena::new();
        let d = derive(&mut a);
        // det J = l1 l2 sin θ2, with no cancellation left.
        assert_eq!(
            a.display(d.null_vector[2]),
            "(* sin_theta2 (* arm.l1 arm.l2))"
        );
        // M depends on θ2 only, and is symmetric.
        assert_eq!(d.mass_matrix[0][1], d.mass_matrix[1][0]);
        for row in d.mass_matrix {
            for e in row {
                let text = a.display(e);
                assert!(!text.contains("theta1"), "{text}");
            }
        }
    }

    #[test]
    fn r_theta_dot_has_a_theta_dot_in_every_term() {
        let mut a = Arena::new();
        let d = derive(&mut a);
        let pairs = d.sym.pairs();
        for e in d.fourth_derivative_terms[2] {
            let p = a.to_poly(e, &pairs);
            assert!(!p.is_empty());
            assert!(p.every_term_has_one_of(&d.sym.theta[1]));
        }
    }
}
