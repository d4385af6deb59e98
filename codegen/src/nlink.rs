//! The N-link planar arm (issue 22): one derivation, written once for any
//! N ≥ 2, emitted as `generated::nlink{N}` for N = 2, 3, 4.
//!
//! Conventions (those of [`crate::derive`], generalised): joint k turns by
//! the relative angle θ_k, link k's absolute angle is α_k = θ_1 + … + θ_k
//! (θ_1 from +x), joint 1 sits at the base (x_b, y_b), link k runs from
//! joint k to joint k+1 (the last one to the hand) and has its centre of
//! mass `com` along it from joint k. The plane is horizontal: no gravity.
//!
//! As in [`crate::derive`], angles enter through atoms s_k = sin θ_k,
//! c_k = cos θ_k, link directions by the angle-sum recurrence on them, and
//! nothing but positions and the kinetic energy is written down:
//! - the hand's pose (x, y, α_N), its Jacobian (the angle row is all ones)
//!   and J̇θ̇, by differentiation of the position;
//! - M(θ) = ∂²T/∂θ̇², h = Ṁθ̇ − ∂T/∂θ by Lagrange, in polynomial normal form
//!   ("closed form", `inverse_dynamics` = Mθ̈ + h);
//! - the same τ by the recursive Newton–Euler algorithm, unrolled into
//!   straight-line code (`inverse_dynamics_rnea`), for comparison of size;
//! - for the arms whose closed chain keeps one degree of freedom (N = 2
//!   with the hinge grasp, N = 3 rigid), the null vector g of the
//!   constraint Jacobian and the minimum-norm torque over the constraint
//!   forces' family, τ = g_θ (gᵀK)/(g_θᵀg_θ).

use std::collections::{BTreeMap, BTreeSet};
use std::time::{Duration, Instant};

use proc_macro2::TokenStream;
use quote::{format_ident, quote};

use crate::cse::Program;
use crate::diff::Seeds;
use crate::emit::{self, header, render};
use crate::expr::{Arena, Id};
use crate::generate::OpRow;
use crate::module::{Arg, Function, Ret};

/// The arms the generated crate carries.
pub const SIZES: [usize; 3] = [2, 3, 4];

/// The per-link parameters, as `link{k}.{key}`.
pub const LINK_KEYS: [&str; 4] = ["length", "mass", "com", "inertia"];

/// The grasp whose closed chain keeps one degree of freedom for `n`
/// links, if any: 2 constraints (hinge) for N = 2, 3 (rigid) for N = 3.
pub fn one_dof_grasp(n: usize) -> Option<&'static str> {
    match n {
        2 => Some("hinge"),
        3 => Some("rigid"),
        _ => None,
    }
}

/// One generated N-link module.
pub struct NLink {
    pub n: usize,
    pub arena: Arena,
    /// Runtime parameters as ("key", "field").
    pub params: Vec<(String, String)>,
    pub functions: Vec<Function>,
    /// How long the derivation and the folding into functions took.
    pub derive_time: Duration,
}

/// The module name of an `n`-link arm.
pub fn module_name(n: usize) -> String {
    format!("nlink{n}")
}

fn leak(s: String) -> &'static str {
    Box::leak(s.into_boxed_str())
}

/// The symbols of an `n`-link derivation.
struct Sym {
    n: usize,
    /// `link[k]` = [length, mass, com, inertia] of link k+1.
    link: Vec<[Id; 4]>,
    l3: Id,
    grasp_angle: Id,
    /// θ, θ̇, θ̈ of each joint.
    q: [Vec<Id>; 3],
    sin: Vec<Id>,
    cos: Vec<Id>,
    phi: Id,
    sin_phi: Id,
    cos_phi: Id,
    k_phi: Id,
    base: [Id; 2],
}

struct D<'a> {
    a: &'a mut Arena,
    s: Sym,
    params: BTreeSet<Id>,
}

impl D<'_> {
    fn v(&self, id: Id) -> u32 {
        self.a.as_var(id).expect("a variable")
    }

    fn pairs(&self) -> Vec<(Id, Id)> {
        let mut p: Vec<(Id, Id)> = self.s.sin.iter().copied().zip(self.s.cos.clone()).collect();
        p.push((self.s.sin_phi, self.s.cos_phi));
        p
    }

    fn normal(&mut self, e: Id) -> Id {
        let pairs = self.pairs();
        self.a.normalize(e, &pairs, &self.params)
    }

    /// ∂/∂θ_j.
    fn d_theta(&mut self, e: &[Id], j: usize) -> Vec<Id> {
        let one = self.a.constant(1.0);
        let minus_s = self.a.neg(self.s.sin[j]);
        let seeds = Seeds::from([
            (self.v(self.s.q[0][j]), one),
            (self.v(self.s.sin[j]), self.s.cos[j]),
            (self.v(self.s.cos[j]), minus_s),
        ]);
        self.a.derivative(e, &seeds)
    }

    /// d/dt along the arm's motion (θ ↦ θ̇ ↦ θ̈; the door is not moved).
    fn dt(&mut self, e: &[Id]) -> Vec<Id> {
        let mut seeds = Seeds::new();
        for j in 0..self.s.n {
            seeds.insert(self.v(self.s.q[0][j]), self.s.q[1][j]);
            seeds.insert(self.v(self.s.q[1][j]), self.s.q[2][j]);
            let (s, c, w) = (self.s.sin[j], self.s.cos[j], self.s.q[1][j]);
            let ds = self.a.mul(c, w);
            let sw = self.a.mul(s, w);
            let dc = self.a.neg(sw);
            seeds.insert(self.v(s), ds);
            seeds.insert(self.v(c), dc);
        }
        self.a.derivative(e, &seeds)
    }

    fn dot(&mut self, x: &[Id], y: &[Id]) -> Id {
        let terms: Vec<Id> = x.iter().zip(y).map(|(&p, &q)| self.a.mul(p, q)).collect();
        self.a.sum(terms)
    }

    /// (cos α_k, sin α_k) for every link, by the angle-sum recurrence.
    fn directions(&mut self) -> Vec<[Id; 2]> {
        let mut out: Vec<[Id; 2]> = Vec::with_capacity(self.s.n);
        for k in 0..self.s.n {
            let (s, c) = (self.s.sin[k], self.s.cos[k]);
            out.push(match out.last().copied() {
                None => [c, s],
                Some([cp, sp]) => {
                    let cc = self.a.mul(cp, c);
                    let ss = self.a.mul(sp, s);
                    let sc = self.a.mul(sp, c);
                    let cs = self.a.mul(cp, s);
                    [self.a.sub(cc, ss), self.a.add(sc, cs)]
                }
            });
        }
        out
    }

    fn axpy(&mut self, k: Id, u: [Id; 2], p: [Id; 2]) -> [Id; 2] {
        let x = self.a.mul(k, u[0]);
        let y = self.a.mul(k, u[1]);
        [self.a.add(p[0], x), self.a.add(p[1], y)]
    }

    /// x × y (the planar cross product, a scalar).
    fn cross(&mut self, x: [Id; 2], y: [Id; 2]) -> Id {
        let p = self.a.mul(x[0], y[1]);
        let q = self.a.mul(x[1], y[0]);
        self.a.sub(p, q)
    }

    /// The determinant of a square matrix of expressions (Laplace along
    /// the first row; the sizes here are at most 3×3), normalised.
    fn det(&mut self, m: &[Vec<Id>]) -> Id {
        let e = self.det_raw(m);
        self.normal(e)
    }

    fn det_raw(&mut self, m: &[Vec<Id>]) -> Id {
        match m.len() {
            1 => m[0][0],
            n => {
                let mut terms = Vec::with_capacity(n);
                for j in 0..n {
                    let minor: Vec<Vec<Id>> = m[1..]
                        .iter()
                        .map(|row| {
                            row.iter()
                                .enumerate()
                                .filter(|(c, _)| *c != j)
                                .map(|(_, &x)| x)
                                .collect()
                        })
                        .collect();
                    let d = self.det_raw(&minor);
                    let t = self.a.mul(m[0][j], d);
                    terms.push(if j % 2 == 0 { t } else { self.a.neg(t) });
                }
                self.a.sum(terms)
            }
        }
    }
}

/// Everything derived for `n` links (expressions in the atoms).
struct Derived {
    hand: [Id; 3],
    /// 3 × n: the position rows, then the angle row.
    jacobian: Vec<Vec<Id>>,
    jdot_qdot: [Id; 2],
    energy: Id,
    mass: Vec<Vec<Id>>,
    bias: Vec<Id>,
    /// Mθ̈ + h.
    closed: Vec<Id>,
    rnea: Vec<Id>,
    /// The constraint Jacobian's null vector and τ, one-dof arms only.
    null_vector: Option<Vec<Id>>,
    min_norm: Option<Vec<Id>>,
    /// The rigid grasp's wrench on the leaf (F_x, F_y, moment): the hand
    /// pushes the door with −λ, where A_θᵀλ = K_θ − τ.
    wrench: Option<Vec<Id>>,
}

fn symbols(a: &mut Arena, n: usize) -> Sym {
    let link = (1..=n)
        .map(|k| LINK_KEYS.map(|key| a.var(&format!("link{k}.{key}"))))
        .collect();
    let per = |a: &mut Arena, f: &dyn Fn(usize) -> String| -> Vec<Id> {
        (1..=n).map(|k| a.var(&f(k))).collect()
    };
    let q = [
        per(a, &|k| format!("theta{k}")),
        per(a, &|k| format!("theta{k}_d")),
        per(a, &|k| format!("theta{k}_dd")),
    ];
    Sym {
        n,
        link,
        l3: a.var("door.l3"),
        grasp_angle: a.var("arm.grasp_angle"),
        sin: per(a, &|k| format!("sin_theta{k}")),
        cos: per(a, &|k| format!("cos_theta{k}")),
        q,
        phi: a.var("phi"),
        sin_phi: a.var("sin_phi"),
        cos_phi: a.var("cos_phi"),
        k_phi: a.var("k_phi"),
        base: [a.var("x_b"), a.var("y_b")],
    }
}

// Index loops over links read several per-link arrays at once.
#[allow(clippy::needless_range_loop)]
fn derive(d: &mut D) -> Derived {
    let n = d.s.n;
    let u = d.directions();
    // Joints, hand and centres of mass (absolute positions).
    let mut joint = d.s.base;
    let mut coms = Vec::with_capacity(n);
    for k in 0..n {
        let [len, _, com, _] = d.s.link[k];
        coms.push(d.axpy(com, u[k], joint));
        joint = d.axpy(len, u[k], joint);
    }
    let angle = d.a.sum(d.s.q[0].clone());
    let hand = [d.normal(joint[0]), d.normal(joint[1]), angle];

    let mut jacobian: Vec<Vec<Id>> = vec![Vec::new(); 3];
    for j in 0..n {
        let col = d.d_theta(&hand, j);
        for (i, row) in jacobian.iter_mut().enumerate() {
            row.push(d.normal(col[i]));
        }
    }
    let mut jdot_qdot = [hand[0]; 2];
    for (i, out) in jdot_qdot.iter_mut().enumerate() {
        let rate = d.dt(&jacobian[i]);
        let e = d.dot(&rate, &d.s.q[1].clone());
        *out = d.normal(e);
    }

    // T = Σ ½ m_k |v_k|² + ½ I_k ω_k², ω_k = α̇_k.
    let half = d.a.constant(0.5);
    let mut terms = Vec::new();
    let mut alpha = d.a.constant(0.0);
    for k in 0..n {
        let [_, mass, _, inertia] = d.s.link[k];
        alpha = d.a.add(alpha, d.s.q[0][k]);
        let v = d.dt(&coms[k]);
        let w = d.dt(&[alpha])[0];
        let vv = d.dot(&v, &v);
        let ww = d.a.mul(w, w);
        let t = d.a.mul(mass, vv);
        let r = d.a.mul(inertia, ww);
        let both = d.a.add(t, r);
        terms.push(d.a.mul(half, both));
    }
    let energy = d.a.sum(terms);
    let energy = d.normal(energy);
    let qd = d.s.q[1].clone();
    let mut mass = vec![vec![energy; n]; n];
    for i in 0..n {
        let di = d.a.diff(&[energy], qd[i])[0];
        for j in i..n {
            let dij = d.a.diff(&[di], qd[j])[0];
            mass[i][j] = d.normal(dij);
            mass[j][i] = mass[i][j];
        }
    }
    let mut bias = Vec::with_capacity(n);
    for i in 0..n {
        let mdot = d.dt(&mass[i]);
        let coriolis = d.dot(&mdot, &qd);
        let de = d.d_theta(&[energy], i)[0];
        let h = d.a.sub(coriolis, de);
        bias.push(d.normal(h));
    }
    let qdd = d.s.q[2].clone();
    let closed: Vec<Id> = (0..n)
        .map(|i| {
            let m = d.dot(&mass[i], &qdd);
            d.a.add(m, bias[i])
        })
        .collect();
    let rnea = rnea(d, &u);

    let (null_vector, min_norm, wrench) = match one_dof_grasp(n) {
        None => (None, None, None),
        Some(grasp) => {
            // A = ∂Ψ/∂(θ, φ), m × (n+1): Ψ = hand − knob (knob =
            // −l3 (cos φ, sin φ)), and for the rigid grasp
            // α_N − (φ + π + grasp_angle).
            let l3 = d.s.l3;
            let (sp, cp) = (d.s.sin_phi, d.s.cos_phi);
            let l3s = d.a.mul(l3, sp);
            let knob_phi = [d.a.neg(l3s), d.a.mul(l3, cp)];
            let mut rows: Vec<Vec<Id>> = (0..2)
                .map(|i| {
                    let mut r = jacobian[i].clone();
                    r.push(knob_phi[i]);
                    r
                })
                .collect();
            if grasp == "rigid" {
                let mut r = jacobian[2].clone();
                r.push(d.a.constant(-1.0));
                rows.push(r);
            }
            // g_i = (−1)^i det(A without column i): Ag = 0, and g is the
            // cross product of A's rows for N = 2 (as in `derive`).
            let g: Vec<Id> = (0..=n)
                .map(|i| {
                    let minor: Vec<Vec<Id>> = rows
                        .iter()
                        .map(|r| {
                            r.iter()
                                .enumerate()
                                .filter(|(c, _)| *c != i)
                                .map(|(_, &x)| x)
                                .collect()
                        })
                        .collect();
                    let det = d.det(&minor);
                    if i % 2 == 0 {
                        det
                    } else {
                        d.a.neg(det)
                    }
                })
                .collect();
            // τ = g_θ (gᵀK)/(g_θᵀg_θ), K = (Mθ̈ + h, K_φ).
            let mut k = closed.clone();
            k.push(d.s.k_phi);
            let gk = d.dot(&g, &k);
            let gg = d.dot(&g[..n], &g[..n]);
            let scale = d.a.div(gk, gg);
            let tau: Vec<Id> = g[..n].iter().map(|&gi| d.a.mul(scale, gi)).collect();
            // λ by Cramer's rule on A_θᵀλ = K_θ − τ (square for the rigid
            // grasp; A_θ is the hand's Jacobian, invertible off singularity).
            let wrench = (grasp == "rigid").then(|| {
                let at: Vec<Vec<Id>> = (0..n)
                    .map(|i| (0..n).map(|j| rows[j][i]).collect())
                    .collect();
                let rhs: Vec<Id> = (0..n).map(|i| d.a.sub(closed[i], tau[i])).collect();
                let det = d.det(&at);
                (0..n)
                    .map(|c| {
                        let m: Vec<Vec<Id>> = at
                            .iter()
                            .enumerate()
                            .map(|(i, row)| {
                                let mut r = row.clone();
                                r[c] = rhs[i];
                                r
                            })
                            .collect();
                        let num = d.det_raw(&m);
                        let lam = d.a.div(num, det);
                        d.a.neg(lam)
                    })
                    .collect()
            });
            (Some(g), Some(tau), wrench)
        }
    };

    Derived {
        hand,
        jacobian,
        jdot_qdot,
        energy,
        mass,
        bias,
        closed,
        rnea,
        null_vector,
        min_norm,
        wrench,
    }
}

/// The recursive Newton–Euler algorithm in the world frame, unrolled:
/// forward, each joint's and centre of mass's acceleration; backward, the
/// force f_k that link k−1 exerts on link k and the moment about joint k,
/// whose value is τ_k. Not normalised: the recursion's sharing is what
/// keeps it small.
#[allow(clippy::needless_range_loop)]
fn rnea(d: &mut D, u: &[[Id; 2]]) -> Vec<Id> {
    let n = d.s.n;
    let zero = d.a.constant(0.0);
    let mut w = zero;
    let mut wd = zero;
    let mut acc = [zero, zero];
    let mut com_acc = Vec::with_capacity(n);
    let mut arms = Vec::with_capacity(n);
    for k in 0..n {
        let [len, _, com, _] = d.s.link[k];
        w = d.a.add(w, d.s.q[1][k]);
        wd = d.a.add(wd, d.s.q[2][k]);
        // ω̇ n_k − ω² u_k, n_k = (−sin α_k, cos α_k).
        let nk = [d.a.neg(u[k][1]), u[k][0]];
        let w2 = d.a.mul(w, w);
        let rel: [Id; 2] = std::array::from_fn(|i| {
            let t = d.a.mul(wd, nk[i]);
            let r = d.a.mul(w2, u[k][i]);
            d.a.sub(t, r)
        });
        let r_com = d.axpy(com, rel, acc);
        com_acc.push((r_com, wd));
        arms.push(u[k]);
        acc = d.axpy(len, rel, acc);
    }
    let mut f = [zero, zero];
    let mut moment = zero;
    let mut tau = vec![zero; n];
    for k in (0..n).rev() {
        let [len, mass, com, inertia] = d.s.link[k];
        let (a_c, wd_k) = com_acc[k];
        let ma = [d.a.mul(mass, a_c[0]), d.a.mul(mass, a_c[1])];
        // Moment about joint k: the next joint's, its force at l_k u_k,
        // and link k's own inertia forces.
        let r_next = [d.a.mul(len, arms[k][0]), d.a.mul(len, arms[k][1])];
        let r_com = [d.a.mul(com, arms[k][0]), d.a.mul(com, arms[k][1])];
        let m_next = d.cross(r_next, f);
        let m_com = d.cross(r_com, ma);
        let spin = d.a.mul(inertia, wd_k);
        // n_k = n_{k+1} + l_k u_k × f_{k+1} + c_k u_k × m_k a_ck + I_k ω̇_k
        // (planar: no gyroscopic term), then f_k = f_{k+1} + m_k a_ck.
        moment = d.a.sum([moment, m_next, m_com, spin]);
        f = [d.a.add(f[0], ma[0]), d.a.add(f[1], ma[1])];
        tau[k] = moment;
    }
    tau
}

/// Derives and builds the functions of the `n`-link module.
/// |w|², cos θ2 and sin θ2 of links 1–2 reaching `w` (from joint 1) on the
/// branch sign θ2 = `elbow`; cos θ2 clamped to ±1 out of reach.
fn elbow_atoms(a: &mut Arena, w: [Id; 2], (l1, l2): (Id, Id), elbow: Id) -> (Id, Id, Id) {
    let x2 = a.mul(w[0], w[0]);
    let y2 = a.mul(w[1], w[1]);
    let d2 = a.add(x2, y2);
    let l1s = a.mul(l1, l1);
    let l2s = a.mul(l2, l2);
    let num = a.sub(d2, l1s);
    let num = a.sub(num, l2s);
    let two = a.constant(2.0);
    let l1l2 = a.mul(l1, l2);
    let den = a.mul(two, l1l2);
    let c2 = a.div(num, den);
    let c2 = a.clamp(c2, -1.0, 1.0);
    let one = a.constant(1.0);
    let c2s = a.mul(c2, c2);
    let r = a.sub(one, c2s);
    let root = a.sqrt(r);
    (d2, c2, a.mul(elbow, root))
}

pub fn build(n: usize) -> NLink {
    assert!(n >= 2, "an arm has at least two links");
    let start = Instant::now();
    let mut arena = Arena::new();
    let s = symbols(&mut arena, n);
    let params: BTreeSet<Id> = s
        .link
        .iter()
        .flatten()
        .copied()
        .chain([s.l3, s.grasp_angle])
        .collect();
    let mut d = D {
        a: &mut arena,
        s,
        params,
    };
    let dv = derive(&mut d);
    let s = d.s;

    // Atoms as functions of the angles.
    let mut angle_map: BTreeMap<u32, Id> = BTreeMap::new();
    for j in 0..n {
        let th = s.q[0][j];
        let (sn, cs) = (arena.sin(th), arena.cos(th));
        angle_map.insert(arena.as_var(s.sin[j]).expect("var"), sn);
        angle_map.insert(arena.as_var(s.cos[j]).expect("var"), cs);
    }
    let (sp, cp) = (arena.sin(s.phi), arena.cos(s.phi));
    angle_map.insert(arena.as_var(s.sin_phi).expect("var"), sp);
    angle_map.insert(arena.as_var(s.cos_phi).expect("var"), cp);

    let mut params = Vec::new();
    let mut p_vars = Vec::new();
    for (k, ids) in s.link.iter().enumerate() {
        for (key, &id) in LINK_KEYS.iter().zip(ids) {
            let field = format!("link{}_{key}", k + 1);
            p_vars.push((id, format!("p.{field}")));
            params.push((format!("link{}.{key}", k + 1), field));
        }
    }
    for (key, id) in [("door.l3", s.l3), ("arm.grasp_angle", s.grasp_angle)] {
        let field = key.replace('.', "_");
        p_vars.push((id, format!("p.{field}")));
        params.push((key.to_owned(), field));
    }
    let p = || Arg {
        name: "p",
        ty: "&Params",
        vars: p_vars.clone(),
    };
    let vec_ty = leak(format!("&[f64; {n}]"));
    let joints = |name: &'static str, ids: &[Id]| Arg {
        name,
        ty: vec_ty,
        vars: ids
            .iter()
            .enumerate()
            .map(|(j, &id)| (id, format!("{name}[{j}]")))
            .collect(),
    };
    let theta = || joints("theta", &s.q[0]);
    let theta_d = || joints("theta_d", &s.q[1]);
    let theta_dd = || joints("theta_dd", &s.q[2]);
    let base = || Arg {
        name: "base",
        ty: "&[f64; 2]",
        vars: vec![(s.base[0], "base[0]".into()), (s.base[1], "base[1]".into())],
    };
    let scalar = |name: &'static str, id: Id| Arg {
        name,
        ty: "f64",
        vars: vec![(id, name.to_owned())],
    };

    // The one-dof arms' inverse kinematics: the wrist (joint N−1's
    // successor for a rigid grasp, the hand for a hinge one) is fixed by
    // the knob and the grasp, and the first two links reach it on the
    // elbow branch sign(θ2) = `elbow`.
    let elbow = arena.var("elbow");
    let ik: Option<Vec<Id>> = one_dof_grasp(n).map(|grasp| {
        let a = &mut arena;
        let minus_l3 = a.neg(s.l3);
        let knob = [a.mul(minus_l3, cp), a.mul(minus_l3, sp)];
        // α_N = φ + π + grasp_angle, written through β = φ + grasp_angle
        // (cos α = −cos β, sin α = −sin β) so that no π literal is needed.
        let beta = a.add(s.phi, s.grasp_angle);
        let mut wrist = [a.sub(knob[0], s.base[0]), a.sub(knob[1], s.base[1])];
        if grasp == "rigid" {
            let last = s.link[n - 1][0];
            let (cb, sb) = (a.cos(beta), a.sin(beta));
            let dx = a.mul(last, cb);
            let dy = a.mul(last, sb);
            wrist = [a.add(wrist[0], dx), a.add(wrist[1], dy)];
        }
        let (l1, l2) = (s.link[0][0], s.link[1][0]);
        let (_, c2, s2) = elbow_atoms(a, wrist, (l1, l2), elbow);
        let t2 = a.atan2(s2, c2);
        let l2s2 = a.mul(l2, s2);
        let l2c2 = a.mul(l2, c2);
        let reach = a.add(l1, l2c2);
        let to_wrist = a.atan2(wrist[1], wrist[0]);
        let inner = a.atan2(l2s2, reach);
        let t1 = a.sub(to_wrist, inner);
        let mut out = vec![t1, t2];
        if grasp == "rigid" {
            // θ3 = α_N − θ1 − θ2, wrapped to (−π, π]: atan2(−sin δ, −cos δ)
            // with δ = β − θ1 − θ2.
            let sum = a.add(t1, t2);
            let delta = a.sub(beta, sum);
            let (sd, cd) = (a.sin(delta), a.cos(delta));
            let (nsd, ncd) = (a.neg(sd), a.neg(cd));
            out.push(a.atan2(nsd, ncd));
        }
        out
    });

    // The rigid grasp's kernel: τ as a function of the door's state, with
    // its partials, in one straight-line function (the hot loop's call).
    // The pose enters through its atoms, algebraically: with the wrist
    // w = knob + l_N e(β) − base (β = φ + grasp_angle), cos θ2 = c2 from
    // |w|², sin θ2 = elbow·√(1 − c2²), and θ1 = arg w − arg(l1 + l2 c2,
    // l2 s2) by the angle-difference formulas (both vectors have length
    // |w|, so no root); θ3 = β + π − θ12 likewise. Then θ̇12 = J12⁻¹ẇ,
    // θ̈12 = J12⁻¹(ẅ − J̇12θ̇12), θ̇3 = φ̇ − θ̇1 − θ̇2, θ̈3 likewise, and the
    // minimum-norm torque with all of them substituted, differentiated by
    // φ, φ̇, φ̈ and K_φ. Five transcendental calls (sin and cos of φ and β,
    // one root) instead of the inverse kinematics' atan2 chains.
    let phi_d = arena.var("phi_d");
    let phi_dd = arena.var("phi_dd");
    let rigid: Option<[Vec<Id>; 3]> = match (&dv.min_norm, &dv.wrench) {
        (Some(tau), Some(wrench)) if n == 3 => {
            let a = &mut arena;
            let (l1, l2, last) = (s.link[0][0], s.link[1][0], s.link[2][0]);
            let beta = a.add(s.phi, s.grasp_angle);
            let (cb, sb) = (a.cos(beta), a.sin(beta));
            let minus_l3 = a.neg(s.l3);
            let knob = [a.mul(minus_l3, cp), a.mul(minus_l3, sp)];
            let lc = a.mul(last, cb);
            let ls = a.mul(last, sb);
            let w = {
                let x = a.sub(knob[0], s.base[0]);
                let y = a.sub(knob[1], s.base[1]);
                [a.add(x, lc), a.add(y, ls)]
            };
            let (d2, c2, s2) = elbow_atoms(a, w, (l1, l2), elbow);
            let bx = {
                let x = a.mul(l2, c2);
                a.add(l1, x)
            };
            let by = a.mul(l2, s2);
            // cos(arg w − arg b) and sin(…), |w| = |b|.
            let c1 = {
                let x = a.mul(w[0], bx);
                let y = a.mul(w[1], by);
                let z = a.add(x, y);
                a.div(z, d2)
            };
            let s1 = {
                let x = a.mul(w[1], bx);
                let y = a.mul(w[0], by);
                let z = a.sub(x, y);
                a.div(z, d2)
            };
            let c12 = {
                let x = a.mul(c1, c2);
                let y = a.mul(s1, s2);
                a.sub(x, y)
            };
            let s12 = {
                let x = a.mul(s1, c2);
                let y = a.mul(c1, s2);
                a.add(x, y)
            };
            // θ3 = β + π − θ12: cos θ3 = −cos(β − θ12), sin θ3 = −sin(β − θ12).
            let c3 = {
                let x = a.mul(cb, c12);
                let y = a.mul(sb, s12);
                let z = a.add(x, y);
                a.neg(z)
            };
            let s3 = {
                let x = a.mul(sb, c12);
                let y = a.mul(cb, s12);
                let z = a.sub(x, y);
                a.neg(z)
            };
            // u = dw/dφ and u' = d²w/dφ².
            let l3s = a.mul(s.l3, sp);
            let l3c = a.mul(s.l3, cp);
            let u = [a.sub(l3s, ls), a.sub(lc, l3c)];
            let du = [a.sub(l3c, lc), a.sub(l3s, ls)];
            let j = {
                let x = a.mul(l1, s1);
                let y = a.mul(l2, s12);
                let z = a.add(x, y);
                let j00 = a.neg(z);
                let j01 = a.neg(y);
                let x = a.mul(l1, c1);
                let y = a.mul(l2, c12);
                [[j00, j01], [a.add(x, y), y]]
            };
            let det = {
                let x = a.mul(j[0][0], j[1][1]);
                let y = a.mul(j[0][1], j[1][0]);
                a.sub(x, y)
            };
            let solve = |a: &mut Arena, r: [Id; 2]| -> [Id; 2] {
                let x0 = a.mul(j[1][1], r[0]);
                let y0 = a.mul(j[0][1], r[1]);
                let n0 = a.sub(x0, y0);
                let x1 = a.mul(j[0][0], r[1]);
                let y1 = a.mul(j[1][0], r[0]);
                let n1 = a.sub(x1, y1);
                [a.div(n0, det), a.div(n1, det)]
            };
            let wd = [a.mul(u[0], phi_d), a.mul(u[1], phi_d)];
            let td = solve(a, wd);
            let w1 = a.mul(td[0], td[0]);
            let sum = a.add(td[0], td[1]);
            let w12 = a.mul(sum, sum);
            let pd2 = a.mul(phi_d, phi_d);
            let mut acc = Vec::with_capacity(2);
            for k in 0..2 {
                let (sk, ck) = if k == 0 { (c1, c12) } else { (s1, s12) };
                // ẅ − J̇θ̇, J̇θ̇ = −(l1 (c1, s1) θ̇1² + l2 (c12, s12)(θ̇1 + θ̇2)²).
                let x = a.mul(l1, sk);
                let x = a.mul(x, w1);
                let y = a.mul(l2, ck);
                let y = a.mul(y, w12);
                let jd = a.add(x, y);
                let ua = a.mul(u[k], phi_dd);
                let ub = a.mul(du[k], pd2);
                let wdd = a.add(ua, ub);
                acc.push(a.add(wdd, jd));
            }
            let tdd = solve(a, [acc[0], acc[1]]);
            let td3 = {
                let x = a.sub(phi_d, td[0]);
                a.sub(x, td[1])
            };
            let tdd3 = {
                let x = a.sub(phi_dd, tdd[0]);
                a.sub(x, tdd[1])
            };
            let mut map: BTreeMap<u32, Id> = BTreeMap::new();
            let var = |a: &Arena, id: Id| a.as_var(id).expect("var");
            for (k, (sn, cs)) in [(s1, c1), (s2, c2), (s3, c3)].into_iter().enumerate() {
                map.insert(var(a, s.sin[k]), sn);
                map.insert(var(a, s.cos[k]), cs);
            }
            map.insert(var(a, s.sin_phi), sp);
            map.insert(var(a, s.cos_phi), cp);
            for (k, (&d1, &d2)) in [td[0], td[1], td3]
                .iter()
                .zip(&[tdd[0], tdd[1], tdd3])
                .enumerate()
            {
                map.insert(var(a, s.q[1][k]), d1);
                map.insert(var(a, s.q[2][k]), d2);
            }
            let tau = a.substitute(tau, &map);
            let wrench = a.substitute(wrench, &map);
            // Rows (value, ∂/∂x for x in `by`) of each of `v`.
            let rows = |a: &mut Arena, v: &[Id], by: &[Id]| -> Vec<Id> {
                let cols: Vec<Vec<Id>> = by.iter().map(|&x| a.diff(v, x)).collect();
                (0..v.len())
                    .flat_map(|i| {
                        std::iter::once(v[i]).chain(cols.iter().map(|c| c[i]).collect::<Vec<_>>())
                    })
                    .collect()
            };
            let state = [s.phi, phi_d, phi_dd, s.k_phi];
            Some([
                rows(a, &tau, &state),
                rows(a, &tau, &s.base),
                rows(a, &wrench, &state),
            ])
        }
        _ => None,
    };

    // ∂τ/∂(θ, θ̇, θ̈, φ, K_φ) of the minimum-norm torque, differentiated
    // after the atoms became sin θ_k, cos θ_k (so the chain rule sees θ).
    let min_norm_grad: Option<Vec<Id>> = dv.min_norm.as_ref().map(|tau| {
        let tau = arena.substitute(tau, &angle_map);
        let inputs: Vec<Id> =
            s.q.iter()
                .flatten()
                .copied()
                .chain([s.phi, s.k_phi])
                .collect();
        let columns: Vec<Vec<Id>> = inputs.iter().map(|&x| arena.diff(&tau, x)).collect();
        (0..n)
            .flat_map(|i| columns.iter().map(move |c| c[i]))
            .collect()
    });

    let mut functions = Vec::new();
    let mut add =
        |name: &'static str, doc: String, args: Vec<Arg>, dims: Vec<usize>, ids: Vec<Id>| {
            let outputs = arena.substitute(&ids, &angle_map);
            // A function of `Lanes` inputs is evaluated lane-wise.
            let batched = args.iter().any(|arg| arg.ty.contains("Lanes"));
            functions.push(Function {
                name,
                doc,
                args,
                ret: Ret::Array(dims),
                outputs,
                batched,
            });
        };
    add(
        "hand",
        "The hand's pose (x, y, α_N): its position and the last link's absolute angle \
         α_N = θ1 + … + θN [m, m, rad]."
            .into(),
        vec![p(), base(), theta()],
        vec![3],
        dv.hand.to_vec(),
    );
    add(
        "jacobian",
        "The hand's pose Jacobian ∂(x, y, α_N)/∂θ: two position rows, then the angle row \
         (all ones; the rigid grasp's third constraint)."
            .into(),
        vec![p(), theta()],
        vec![3, n],
        dv.jacobian.iter().flatten().copied().collect(),
    );
    add(
        "jacobian_dot_theta_dot",
        "J̇θ̇ of the hand's position [m/s²] (the angle row's is 0).".into(),
        vec![p(), theta(), theta_d()],
        vec![2],
        dv.jdot_qdot.to_vec(),
    );
    add(
        "kinetic_energy",
        "The arm's kinetic energy T = ½θ̇ᵀM(θ)θ̇ [J].".into(),
        vec![p(), theta(), theta_d()],
        vec![],
        vec![dv.energy],
    );
    add(
        "mass_matrix",
        "M(θ) = ∂²T/∂θ̇² [kg m²], symmetric, independent of θ1.".into(),
        vec![p(), theta()],
        vec![n, n],
        dv.mass.iter().flatten().copied().collect(),
    );
    add(
        "bias",
        "h(θ, θ̇) = Ṁθ̇ − ∂T/∂θ [N m]: Coriolis and centrifugal torques (no gravity).".into(),
        vec![p(), theta(), theta_d()],
        vec![n],
        dv.bias.clone(),
    );
    add(
        "inverse_dynamics",
        "τ = M(θ)θ̈ + h(θ, θ̇) of the open chain, from the closed forms [N m].".into(),
        vec![p(), theta(), theta_d(), theta_dd()],
        vec![n],
        dv.closed.clone(),
    );
    add(
        "inverse_dynamics_rnea",
        "The same τ by the recursive Newton–Euler algorithm, unrolled [N m].".into(),
        vec![p(), theta(), theta_d(), theta_dd()],
        vec![n],
        dv.rnea.clone(),
    );
    if let (Some(g), Some(tau), Some(grasp)) = (dv.null_vector, dv.min_norm, one_dof_grasp(n)) {
        add(
            "null_vector",
            format!(
                "g, with A g = 0 for the {grasp} grasp's constraint Jacobian A = ∂Ψ/∂(θ, φ) \
                 (g_i = (−1)^i det A without column i): the closed chain's one direction of \
                 motion, (θ̇, φ̇) ∝ g."
            ),
            vec![p(), theta(), scalar("phi", s.phi)],
            vec![n + 1],
            g,
        );
        add(
            "min_norm_torque",
            format!(
                "The minimum-norm τ over the {grasp} grasp's constraint forces: τ = K_θ − A_θᵀλ \
                 with A_φᵀλ = K_φ is the plane g_θᵀτ = gᵀK, whose least-norm point is \
                 τ = g_θ (gᵀK)/(g_θᵀg_θ), K = (Mθ̈ + h, K_φ). Valid wherever g_θ ≠ 0, also where \
                 A_θ loses rank. `k_phi` is the door's row K_φ (I_hinge φ̈ + closer + friction) [N m]."
            ),
            vec![
                p(),
                theta(),
                theta_d(),
                theta_dd(),
                scalar("phi", s.phi),
                scalar("k_phi", s.k_phi),
            ],
            vec![n],
            tau,
        );
    }
    if let (Some(ik), Some(grasp)) = (ik, one_dof_grasp(n)) {
        add(
            "inverse_kinematics",
            format!(
                "θ holding the knob at door angle φ with the {grasp} grasp, joint 1 at `base`: \
                 {}the first two links reach it on the branch sign θ2 = `elbow` (+1 or −1){}. \
                 Out of reach, cos θ2 is clamped to ±1 (the arm stretched or folded toward it).",
                if grasp == "rigid" {
                    "the last link points at α_N = φ + π + grasp_angle, which fixes its joint; "
                } else {
                    "the hand is on the knob; "
                },
                if grasp == "rigid" {
                    ", and θ3 is wrapped to (−π, π]"
                } else {
                    ""
                }
            ),
            vec![p(), base(), scalar("phi", s.phi), scalar("elbow", elbow)],
            vec![n],
            ik,
        );
    }
    if let Some([k, base_grad, wrench]) = rigid {
        let state = |name: &'static str, ty: &'static str| Arg {
            name,
            ty,
            vars: [s.phi, phi_d, phi_dd, s.k_phi, s.base[0], s.base[1], elbow]
                .iter()
                .enumerate()
                .map(|(i, &id)| (id, format!("{name}[{i}]")))
                .collect(),
        };
        let doc = "The rigid grasp's torque as a function of the door's state, for the hot \
                   loop: x = (φ, φ̇, φ̈, K_φ, x_b, y_b, elbow); row i is (τ_i, ∂τ_i/∂φ, \
                   ∂τ_i/∂φ̇, ∂τ_i/∂φ̈, ∂τ_i/∂K_φ) with θ, θ̇, θ̈ by the inverse kinematics \
                   (the door's K_φ and its own partials are the caller's).";
        add(
            "rigid_kernel",
            doc.into(),
            vec![p(), state("x", "&[f64; 7]")],
            vec![3, 5],
            k.clone(),
        );
        add(
            "rigid_kernel_lanes",
            "`rigid_kernel` for `math::LANES` states at once (lane l of each input and \
             output is state l), bit-identical to it lane by lane."
                .into(),
            vec![p(), state("x", "&[math::Lanes; 7]")],
            vec![3, 5],
            k,
        );
        add(
            "rigid_base_grad",
            "The rigid grasp's torque with its partials in the base, x as for \
             `rigid_kernel`: row i is (τ_i, ∂τ_i/∂x_b, ∂τ_i/∂y_b), what the base's \
             refinement needs."
                .into(),
            vec![p(), state("x", "&[f64; 7]")],
            vec![3, 3],
            base_grad,
        );
        add(
            "rigid_wrench",
            "The wrench the hand applies to the leaf at the minimum-norm torque, x as for \
             `rigid_kernel`: rows (F_x, F_y, moment) [N, N, N m], each (value, ∂/∂φ, ∂/∂φ̇, \
             ∂/∂φ̈, ∂/∂K_φ); the constraint forces λ solve A_θᵀλ = K_θ − τ, and the hand \
             pushes the door with −λ."
                .into(),
            vec![p(), state("x", "&[f64; 7]")],
            vec![3, 5],
            wrench,
        );
    }
    if let Some(grad) = min_norm_grad {
        add(
            "min_norm_torque_grad",
            format!(
                "∂τ_i/∂x_j of `min_norm_torque`, x = (θ1…θ{n}, θ̇1…θ̇{n}, θ̈1…θ̈{n}, φ, K_φ): \
                 the building block of the cost's gradient through the inverse kinematics."
            ),
            vec![
                p(),
                theta(),
                theta_d(),
                theta_dd(),
                scalar("phi", s.phi),
                scalar("k_phi", s.k_phi),
            ],
            vec![n, 3 * n + 2],
            grad,
        );
    }
    NLink {
        n,
        arena,
        params,
        functions,
        derive_time: start.elapsed(),
    }
}

/// The op-count rows of a module.
pub fn opcounts(m: &NLink) -> Vec<OpRow> {
    m.functions
        .iter()
        .map(|f| {
            let p = Program::new(&m.arena, &f.outputs);
            OpRow {
                module: module_name(m.n),
                function: f.name.to_owned(),
                before: p.counts_before(&m.arena),
                after: p.counts_after(&m.arena),
            }
        })
        .collect()
}

/// The module's doc line.
fn doc(m: &NLink) -> String {
    let n = m.n;
    format!(
        " The {n}-link planar arm (issue 22): hand pose and Jacobian, M(θ), h(θ, θ̇), the \
         inverse dynamics in closed form and by unrolled recursive Newton–Euler{}. Every \
         parameter is a runtime field of [`Params`]; see `docs/nlink.md`.",
        match one_dof_grasp(n) {
            Some(g) => format!(", and the minimum-norm torque of the {g} grasp"),
            None => String::new(),
        }
    )
}

/// The module's items: `N`, `KEYS`, `Params` and every function. They
/// name `math` unqualified, so the caller puts it in scope.
fn items(m: &NLink) -> TokenStream {
    let n = m.n;
    let keys = m.params.iter().map(|(k, _)| k);
    let count = proc_macro2::Literal::usize_unsuffixed(m.params.len());
    let fields = m.params.iter().map(|(k, f)| {
        let f = format_ident!("{}", f);
        let unit = match k.rsplit('.').next() {
            Some("mass") => "kg",
            Some("inertia") => "kg m²",
            Some("grasp_angle") => "rad",
            _ => "m",
        };
        let doc = format!(" `{k}` [{unit}]");
        quote!(#[doc = #doc] pub #f: f64,)
    });
    let inits = m.params.iter().map(|(k, f)| {
        let f = format_ident!("{}", f);
        quote!(#f: get(#k),)
    });
    let n_lit = proc_macro2::Literal::usize_unsuffixed(n);
    let functions: Vec<TokenStream> = m
        .functions
        .iter()
        .map(|f| emit::function(&m.arena, f))
        .collect();
    quote! {
        /// The number of links (= joints).
        pub const N: usize = #n_lit;

        /// The runtime parameters as "key", in field order: per link
        /// `link{k}.length`, `.mass`, `.com` (from joint k along the link),
        /// `.inertia` (about the centre of mass), then `door.l3` and
        /// `arm.grasp_angle`.
        pub const KEYS: [&str; #count] = [#(#keys),*];

        /// The arm's (and the door's) parameters, SI units.
        #[derive(Clone, Copy, Debug, PartialEq)]
        pub struct Params {
            #(#fields)*
        }

        impl Params {
            /// Reads each field from `get("key")` (see [`KEYS`]).
            pub fn from_fn(mut get: impl FnMut(&str) -> f64) -> Params {
                Params { #(#inits)* }
            }
        }

        #(#functions)*
    }
}

/// The source of `generated/src/nlink{n}.rs`.
pub fn module_text(m: &NLink) -> String {
    let doc = doc(m);
    let items = items(m);
    let tokens = quote! {
        #![doc = #doc]
        #![doc = ""]
        #![doc = " All functions are branch-free straight-line code (see `OPCOUNTS.md`)."]
        #![cfg_attr(rustfmt, rustfmt::skip)]

        use crate::math;

        #items
    };
    render(
        &header("the N-link derivation (codegen/src/nlink.rs)"),
        tokens,
    )
}

/// One self-contained file for `include!` (as [`crate::standalone`]): the
/// `math` helpers, the `n`-link items, and the file's values as `PARAMS`
/// and `HINGE_INERTIA`.
pub fn standalone_text(m: &NLink, file: &door_params::ArmFile, label: &str) -> String {
    let items = items(m);
    let values = m.params.iter().map(|(key, field)| {
        let f = format_ident!("{}", field);
        let v = match key.as_str() {
            "door.l3" => file.l3,
            "arm.grasp_angle" => match file.arm.grasp {
                door_params::Grasp::Rigid { angle } => angle,
                door_params::Grasp::Hinge => 0.0,
            },
            k => {
                let (link, field) = k
                    .strip_prefix("link")
                    .and_then(|r| r.split_once('.'))
                    .expect("a link key");
                let l = file.arm.links[link.parse::<usize>().expect("a link number") - 1];
                match field {
                    "length" => l.length,
                    "mass" => l.mass,
                    "com" => l.com,
                    _ => l.inertia,
                }
            }
        };
        let v = emit::literal(v);
        quote!(#f: #v,)
    });
    let hinge = emit::literal(file.hinge_inertia);
    let body = render(
        "",
        quote! {
            #items

            /// The params file's values (an angle may be ±π/2 to the digit).
            #[allow(clippy::approx_constant)]
            pub const PARAMS: Params = Params { #(#values)* };

            /// The params file's door inertia about the hinge [kg m²].
            pub const HINGE_INERTIA: f64 = #hinge;
        },
    );
    format!(
        "// @generated by door-codegen from {label}; do not edit.\n\
         // Written at build time by `door_codegen::generate_arm`.\n\
         //{}\n\n{}\n\n{body}",
        doc(m),
        crate::standalone::math_module()
    )
}
