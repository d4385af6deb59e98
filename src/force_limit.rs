//! Sec. VII: the minimum-norm torque under the hand-force limit ‖F‖ ≤ F_max.
//!
//! The door's row of (11) puts F on a line, F = F0 + s n, with n = (cos φ,
//! sin φ) along the door and F0 = I_h φ̈ n⊥/l3 the smallest force that drives
//! it. The arm rows give τ = JᵀF + Mθ̈ + h, so ‖τ‖² is a quadratic in s whose
//! free minimum s* is the unconstrained minimum-norm solution. The limit keeps
//! |s| ≤ √(F_max² − |F0|²): the constrained minimum is s* clamped to that
//! interval, a closed form that needs nothing beyond the unconstrained sample.
//! [`ForceLimited`] wraps a model so every sample it gives is limited.

use crate::dynamics::{Base, DoorState, Dynamics, Joints, Partials, Sample, SampleGrad};

/// A force-limited sample and how far the instant is from feasible.
#[derive(Clone, Copy, Debug)]
pub struct Limited {
    pub grad: SampleGrad,
    /// |F0| − F_max: positive where no force within the limit moves the door.
    pub excess: f64,
    /// ∂excess/∂[φ, φ̇, φ̈, x_b, y_b].
    pub d_excess: Partials,
}

/// Mechanism numbers the limit needs.
#[derive(Clone, Copy, Debug)]
pub struct LimitModel {
    pub lengths: [f64; 3],
    pub hinge_inertia: f64,
}

/// Applies ‖F‖ ≤ `fmax` to an unconstrained sample `unc` taken at state `s`.
pub fn limit(model: &LimitModel, s: &DoorState, unc: &SampleGrad, fmax: f64) -> Limited {
    let [l1, l2, l3] = model.lengths;
    let (sp, cp) = s[0].sin_cos();
    let n = [cp, sp];
    let dn_dphi = [-sp, cp];

    // s* = F·n, since F0 ⊥ n.
    let f = unc.value.force;
    let s_star = f[0] * n[0] + f[1] * n[1];
    let mut ds_star = [0.0; 5];
    for (j, d) in ds_star.iter_mut().enumerate() {
        *d = unc.d_force[0][j] * n[0] + unc.d_force[1][j] * n[1];
    }
    ds_star[0] += f[0] * dn_dphi[0] + f[1] * dn_dphi[1];

    // Half-width of the feasible interval of s.
    let f0 = model.hinge_inertia * s[2].abs() / l3;
    let excess = f0 - fmax;
    let mut d_excess = [0.0; 5];
    d_excess[2] = model.hinge_inertia * s[2].signum() / l3;
    let half = (fmax * fmax - f0 * f0).max(0.0).sqrt();
    let d_half = if half > 0.0 {
        -f0 / half * d_excess[2]
    } else {
        0.0
    };
    let (s_lim, ds_lim) = if s_star > half {
        (half, [0.0, 0.0, d_half, 0.0, 0.0])
    } else if s_star < -half {
        (-half, [0.0, 0.0, -d_half, 0.0, 0.0])
    } else {
        (s_star, ds_star)
    };
    let shift = s_lim - s_star;

    // u = Jᵀn and its partials, through ∂θ/∂x from the inverse kinematics.
    let th = unc.value.theta;
    let (s1, c1) = th[0].sin_cos();
    let (s12, c12) = (th[0] + th[1]).sin_cos();
    let jac = [
        [-l1 * s1 - l2 * s12, -l2 * s12],
        [l1 * c1 + l2 * c12, l2 * c12],
    ];
    let dj = [
        [
            [-l1 * c1 - l2 * c12, -l2 * c12],
            [-l1 * s1 - l2 * s12, -l2 * s12],
        ],
        [[-l2 * c12, -l2 * c12], [-l2 * s12, -l2 * s12]],
    ];
    let det = jac[0][0] * jac[1][1] - jac[0][1] * jac[1][0];
    let jinv = |v: [f64; 2]| {
        [
            (jac[1][1] * v[0] - jac[0][1] * v[1]) / det,
            (-jac[1][0] * v[0] + jac[0][0] * v[1]) / det,
        ]
    };
    let dp_dphi = [l3 * sp, -l3 * cp];
    let dth: [[f64; 2]; 5] = [
        jinv(dp_dphi),
        [0.0; 2],
        [0.0; 2],
        jinv([-1.0, 0.0]),
        jinv([0.0, -1.0]),
    ];
    let jt = |m: &[[f64; 2]; 2], v: [f64; 2]| {
        [
            m[0][0] * v[0] + m[1][0] * v[1],
            m[0][1] * v[0] + m[1][1] * v[1],
        ]
    };
    let u = jt(&jac, n);

    let mut out = *unc;
    out.value.tau = [
        unc.value.tau[0] + shift * u[0],
        unc.value.tau[1] + shift * u[1],
    ];
    out.value.force = [f[0] + shift * n[0], f[1] + shift * n[1]];
    for j in 0..5 {
        let dshift = ds_lim[j] - ds_star[j];
        // ∂u/∂x_j = (Σ_k ∂J/∂θk ∂θk/∂x_j)ᵀ n + Jᵀ ∂n/∂x_j.
        let mut dj_x = [[0.0; 2]; 2];
        for (k, djk) in dj.iter().enumerate() {
            for r in 0..2 {
                for c in 0..2 {
                    dj_x[r][c] += djk[r][c] * dth[j][k];
                }
            }
        }
        let mut du = jt(&dj_x, n);
        let mut dn = [0.0; 2];
        if j == 0 {
            dn = dn_dphi;
            let extra = jt(&jac, dn_dphi);
            du = [du[0] + extra[0], du[1] + extra[1]];
        }
        for i in 0..2 {
            out.d_tau[i][j] = unc.d_tau[i][j] + dshift * u[i] + shift * du[i];
            out.d_force[i][j] = unc.d_force[i][j] + dshift * n[i] + shift * dn[i];
        }
    }
    Limited {
        grad: out,
        excess,
        d_excess,
    }
}

impl LimitModel {
    /// The numbers of a model.
    pub fn of<D: Dynamics + ?Sized>(d: &D) -> Self {
        LimitModel {
            lengths: d.lengths(),
            hinge_inertia: d.hinge_inertia(),
        }
    }

    /// A = F_max l3 / I_h: the largest |φ̈| any force within `fmax` can
    /// drive, so a motion is feasible iff |φ̈(t)| ≤ A for all t.
    pub fn max_accel(&self, fmax: f64) -> f64 {
        fmax * self.lengths[2] / self.hinge_inertia
    }

    /// The inverse of [`LimitModel::max_accel`]: the F_max that |φ̈| = `accel` needs.
    pub fn force_for(&self, accel: f64) -> f64 {
        self.hinge_inertia * accel / self.lengths[2]
    }
}

/// [`limit`] for a sample without partials: (limited sample, excess). Needs
/// no J⁻¹, so it also holds at a stretched end's one-sided limit.
pub fn limit_value(model: &LimitModel, s: &DoorState, unc: &Sample, fmax: f64) -> (Sample, f64) {
    let [l1, l2, l3] = model.lengths;
    let (sp, cp) = s[0].sin_cos();
    let n = [cp, sp];
    let f = unc.force;
    let s_star = f[0] * n[0] + f[1] * n[1];
    let f0 = model.hinge_inertia * s[2].abs() / l3;
    let half = (fmax * fmax - f0 * f0).max(0.0).sqrt();
    let shift = s_star.clamp(-half, half) - s_star;
    let th = unc.theta;
    let (s1, c1) = th[0].sin_cos();
    let (s12, c12) = (th[0] + th[1]).sin_cos();
    // u = Jᵀn.
    let u = [
        (-l1 * s1 - l2 * s12) * n[0] + (l1 * c1 + l2 * c12) * n[1],
        -l2 * s12 * n[0] + l2 * c12 * n[1],
    ];
    let mut out = *unc;
    out.tau = [unc.tau[0] + shift * u[0], unc.tau[1] + shift * u[1]];
    out.force = [f[0] + shift * n[0], f[1] + shift * n[1]];
    (out, f0 - fmax)
}

/// A model with ‖F‖ ≤ F_max applied to every sample: the optimiser's cost,
/// preconditioner and base partials then use the limited τ unchanged.
/// Where an instant is infeasible (|F0| > F_max) τ and F are NaN, which
/// the cost treats like a state off the reachable set.
pub struct ForceLimited<'a, D: Dynamics> {
    pub inner: &'a D,
    pub model: LimitModel,
    pub fmax: f64,
}

impl<'a, D: Dynamics> ForceLimited<'a, D> {
    pub fn new(inner: &'a D, fmax: f64) -> Self {
        ForceLimited {
            inner,
            model: LimitModel::of(inner),
            fmax,
        }
    }
}

impl<D: Dynamics> Dynamics for ForceLimited<'_, D> {
    fn name(&self) -> String {
        format!("{} with ‖F‖ ≤ {} N", self.inner.name(), self.fmax)
    }
    fn lengths(&self) -> [f64; 3] {
        self.inner.lengths()
    }
    fn sample(&self, s: &DoorState, base: &Base) -> Sample {
        let (mut out, excess) = limit_value(&self.model, s, &self.inner.sample(s, base), self.fmax);
        if excess > 0.0 {
            out.tau = [f64::NAN; 2];
            out.force = [f64::NAN; 2];
        }
        out
    }
    fn sample_grad(&self, s: &DoorState, base: &Base) -> SampleGrad {
        let l = limit(&self.model, s, &self.inner.sample_grad(s, base), self.fmax);
        let mut out = l.grad;
        if l.excess > 0.0 {
            out.value.tau = [f64::NAN; 2];
            out.value.force = [f64::NAN; 2];
        }
        out
    }
    fn mass_matrix(&self, theta: &Joints) -> [[f64; 2]; 2] {
        self.inner.mass_matrix(theta)
    }
    fn bias(&self, theta: &Joints, theta_d: &Joints) -> [f64; 2] {
        self.inner.bias(theta, theta_d)
    }
    fn hinge_inertia(&self) -> f64 {
        self.inner.hinge_inertia()
    }
    fn null_vector(&self, theta: &Joints, phi: f64) -> [f64; 3] {
        self.inner.null_vector(theta, phi)
    }
    fn fourth_derivative_terms(&self, theta: &[Joints; 5]) -> [[f64; 2]; 3] {
        self.inner.fourth_derivative_terms(theta)
    }
}
