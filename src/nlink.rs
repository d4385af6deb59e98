//! The hand-written N-link baseline (issue 22): a planar serial arm of any
//! number of revolute links, typed from the textbook independently of the
//! generator (`codegen/src/nlink.rs`), with nalgebra and ordinary loops.
//!
//! - [`Arm::inverse_dynamics`]: the recursive Newton–Euler algorithm in
//!   link frames (Craig, *Introduction to Robotics*, Sec. 6.5, reduced to
//!   the plane: rotations about z, no gravity);
//! - [`Arm::mass_matrix`]: the composite-rigid-body algorithm (Walker and
//!   Orin's method 3): M_ij for i ≤ j is the moment about joint i needed
//!   to turn the composite of links j…N about joint j at unit rate;
//! - [`Arm::hand_jacobian`]: the geometric Jacobian (column j is the
//!   perpendicular of joint j → hand, and 1 for the hand's angle);
//! - [`min_norm_torque`]: τ = K_θ − A_θᵀλ over the family of λ with
//!   A_φᵀλ = K_φ, its least norm by projection (valid where A_θ loses
//!   rank).
//!
//! Conventions are the generator's: relative joint angles, θ1 from +x,
//! link k's centre of mass `com` along it from joint k, inertias about the
//! centres of mass, the knob at −l3 (cos φ, sin φ) from the hinge, and a
//! rigid grasp holding the last link at α_N = φ + π + grasp_angle.

use nalgebra::{DMatrix, DVector, Rotation2, Vector2};

use door_params::{Grasp, Link};

/// An N-link arm's bodies.
#[derive(Clone, Debug, PartialEq)]
pub struct Arm {
    pub links: Vec<Link>,
}

/// The perpendicular (−y, x): ω × r in the plane is ω·perp(r).
fn perp(r: Vector2<f64>) -> Vector2<f64> {
    Vector2::new(-r.y, r.x)
}

/// The planar cross product r × f (a moment about z).
fn cross(r: Vector2<f64>, f: Vector2<f64>) -> f64 {
    r.x * f.y - r.y * f.x
}

impl Arm {
    pub fn new(links: Vec<Link>) -> Arm {
        assert!(links.len() >= 2, "an arm has at least two links");
        Arm { links }
    }

    /// N.
    pub fn n(&self) -> usize {
        self.links.len()
    }

    /// Joint positions o_1 … o_N and the hand, in the base frame (joint 1
    /// at the origin), and the links' absolute angles.
    pub fn joints(&self, theta: &DVector<f64>) -> (Vec<Vector2<f64>>, Vec<f64>) {
        let mut points = vec![Vector2::zeros()];
        let mut angles = Vec::with_capacity(self.n());
        let mut alpha = 0.0;
        for (k, link) in self.links.iter().enumerate() {
            alpha += theta[k];
            angles.push(alpha);
            let last = points[k];
            points.push(last + Rotation2::new(alpha) * Vector2::new(link.length, 0.0));
        }
        (points, angles)
    }

    /// The hand's pose (x, y, α_N) with joint 1 at `base`.
    pub fn hand_pose(&self, base: Vector2<f64>, theta: &DVector<f64>) -> [f64; 3] {
        let (p, a) = self.joints(theta);
        let h = base + p[self.n()];
        [h.x, h.y, a[self.n() - 1]]
    }

    /// The centres of mass in the base frame.
    pub fn centres(&self, theta: &DVector<f64>) -> Vec<Vector2<f64>> {
        let (p, a) = self.joints(theta);
        self.links
            .iter()
            .enumerate()
            .map(|(k, l)| p[k] + Rotation2::new(a[k]) * Vector2::new(l.com, 0.0))
            .collect()
    }

    /// The geometric Jacobian of the hand's pose, 3 × N.
    pub fn hand_jacobian(&self, theta: &DVector<f64>) -> DMatrix<f64> {
        let (p, _) = self.joints(theta);
        let hand = p[self.n()];
        let mut j = DMatrix::zeros(3, self.n());
        for k in 0..self.n() {
            let col = perp(hand - p[k]);
            j[(0, k)] = col.x;
            j[(1, k)] = col.y;
            j[(2, k)] = 1.0;
        }
        j
    }

    /// τ = M(θ)θ̈ + h(θ, θ̇) by the recursive Newton–Euler algorithm in link
    /// frames: outward, each frame's angular rate, angular acceleration
    /// and origin acceleration; inward, each link's force and moment.
    pub fn inverse_dynamics(
        &self,
        theta: &DVector<f64>,
        theta_d: &DVector<f64>,
        theta_dd: &DVector<f64>,
    ) -> DVector<f64> {
        let n = self.n();
        // Frame k sits at joint k, x along link k; R[k] maps frame k to
        // frame k−1, and p[k] is joint k in frame k−1.
        let rot: Vec<Rotation2<f64>> = (0..n).map(|k| Rotation2::new(theta[k])).collect();
        let offset = |k: usize| {
            if k == 0 {
                Vector2::zeros()
            } else {
                Vector2::new(self.links[k - 1].length, 0.0)
            }
        };
        let (mut w, mut wd) = (0.0, 0.0);
        let mut acc = Vector2::zeros(); // origin of frame k−1, in frame k−1
        let mut force = Vec::with_capacity(n);
        let mut spin = Vec::with_capacity(n);
        for k in 0..n {
            let p = offset(k);
            // The new origin's acceleration, in frame k−1, then in frame k.
            let a_prev = acc + perp(p) * wd - p * (w * w);
            acc = rot[k].inverse() * a_prev;
            w += theta_d[k];
            wd += theta_dd[k];
            let rc = Vector2::new(self.links[k].com, 0.0);
            let a_c = acc + perp(rc) * wd - rc * (w * w);
            force.push(a_c * self.links[k].mass);
            spin.push(self.links[k].inertia * wd);
        }
        let mut tau = DVector::zeros(n);
        let mut f_next = Vector2::zeros(); // f_{k+1} in frame k+1
        let mut n_next = 0.0;
        for k in (0..n).rev() {
            let (f_out, p_next) = if k + 1 < n {
                (rot[k + 1] * f_next, offset(k + 1))
            } else {
                (Vector2::zeros(), Vector2::zeros())
            };
            let rc = Vector2::new(self.links[k].com, 0.0);
            let f = force[k] + f_out;
            let m = spin[k] + n_next + cross(rc, force[k]) + cross(p_next, f_out);
            tau[k] = m;
            f_next = f;
            n_next = m;
        }
        tau
    }

    /// h(θ, θ̇): the inverse dynamics at θ̈ = 0.
    pub fn bias(&self, theta: &DVector<f64>, theta_d: &DVector<f64>) -> DVector<f64> {
        self.inverse_dynamics(theta, theta_d, &DVector::zeros(self.n()))
    }

    /// M(θ) by the composite-rigid-body algorithm: for j ≥ i, M_ij =
    /// I_Cj + m_j (C_j − o_i)·(C_j − o_j), with m_j, C_j and I_Cj the mass,
    /// centre of mass and inertia (about C_j) of links j…N together.
    pub fn mass_matrix(&self, theta: &DVector<f64>) -> DMatrix<f64> {
        let n = self.n();
        let (o, _) = self.joints(theta);
        let c = self.centres(theta);
        let mut m = DMatrix::zeros(n, n);
        for j in 0..n {
            let mass: f64 = self.links[j..].iter().map(|l| l.mass).sum();
            let centre = if mass > 0.0 {
                (j..n)
                    .map(|k| c[k] * self.links[k].mass)
                    .sum::<Vector2<f64>>()
                    / mass
            } else {
                o[j]
            };
            let inertia: f64 = (j..n)
                .map(|k| {
                    let l = &self.links[k];
                    l.inertia + l.mass * (c[k] - centre).norm_squared()
                })
                .sum();
            for i in 0..=j {
                let v = inertia + mass * (centre - o[i]).dot(&(centre - o[j]));
                m[(i, j)] = v;
                m[(j, i)] = v;
            }
        }
        m
    }

    /// The kinetic energy ½θ̇ᵀMθ̇.
    pub fn kinetic_energy(&self, theta: &DVector<f64>, theta_d: &DVector<f64>) -> f64 {
        0.5 * theta_d.dot(&(self.mass_matrix(theta) * theta_d))
    }

    /// The constraint Jacobian A = ∂Ψ/∂(θ, φ) of a grasp, m × (N + 1):
    /// Ψ = hand − knob, and for a rigid grasp also α_N − φ − π − angle.
    pub fn constraint_jacobian(
        &self,
        grasp: Grasp,
        l3: f64,
        theta: &DVector<f64>,
        phi: f64,
    ) -> DMatrix<f64> {
        let n = self.n();
        let j = self.hand_jacobian(theta);
        let m = grasp.constraints();
        let mut a = DMatrix::zeros(m, n + 1);
        a.view_mut((0, 0), (m, n)).copy_from(&j.rows(0, m));
        // ∂(hand − knob)/∂φ with knob = −l3 (cos φ, sin φ).
        a[(0, n)] = -l3 * phi.sin();
        a[(1, n)] = l3 * phi.cos();
        if m == 3 {
            a[(2, n)] = -1.0;
        }
        a
    }
}

/// The least-norm τ = K_θ − A_θᵀλ over every λ with A_φᵀλ = K_φ, where
/// A = (A_θ, A_φ) is m × (N + 1) and K = (K_θ, K_φ): λ = λ0 + Zμ with λ0
/// the least-norm solution of the door row and Z spanning the null space
/// of A_φᵀ, and μ by least squares: τ is K_θ − A_θᵀλ0 less its projection
/// onto the range of A_θᵀZ (from an eigendecomposition, so a rank loss of
/// A_θ is fine). None if the door row has no solution (A_φ = 0).
pub fn min_norm_torque(
    a: &DMatrix<f64>,
    k_theta: &DVector<f64>,
    k_phi: f64,
) -> Option<DVector<f64>> {
    let (m, n) = (a.nrows(), a.ncols() - 1);
    let a_theta = a.columns(0, n).into_owned();
    let a_phi: DVector<f64> = a.column(n).into_owned();
    let norm2 = a_phi.norm_squared();
    if norm2 == 0.0 {
        return None;
    }
    let lambda0 = &a_phi * (k_phi / norm2);
    // Z = I − uuᵀ: its columns span the null space of A_φᵀ (rank m − 1).
    let u = &a_phi / norm2.sqrt();
    let z = DMatrix::identity(m, m) - &u * u.transpose();
    let b = a_theta.transpose() * &z;
    let r = k_theta - a_theta.transpose() * &lambda0;
    // τ = r − P r with P the orthogonal projector onto range(B), from
    // the eigenvectors of BBᵀ whose eigenvalues are not zero (nalgebra's
    // SVD solve was seen to miss a rank-1 2×2 case by 0.2 N m).
    let eig = (&b * b.transpose()).symmetric_eigen();
    let top = eig.eigenvalues.max().max(f64::MIN_POSITIVE);
    let mut projected = DVector::zeros(n);
    for (i, &value) in eig.eigenvalues.iter().enumerate() {
        if value > 1e-12 * top {
            let v = eig.eigenvectors.column(i);
            projected += v * v.dot(&r);
        }
    }
    Some(r - projected)
}
