//! Sec. VII: the minimum-norm torque under the hand-force limit
//! ‖F‖ ≤ F_max, as a per-node transform of the kernel's outputs.
//!
//! The door's row of (11) fixes the force across the door, F·n⊥ = K₃/l3
//! (n = (cos φ, sin φ) along the door), so every force that drives the
//! door as given is F = F* + (σ − σ*)n with σ = F·n free, and the arm rows
//! move τ with it: τ = τ* + (σ − σ*)u, u = Jᵀn. ‖τ‖² is a quadratic in σ
//! whose minimum σ* is the unconstrained minimum-norm solution; the limit
//! keeps |σ| ≤ √(F_max² − (K₃/l3)²), so the constrained minimum is σ*
//! clamped to that interval: a closed form on the kernel's
//! [`LimitTerms`], with exact partials.

use crate::dynamics::{LimitTerms, Sample, SampleGrad};

/// The hand-force limit and the mechanism numbers it needs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ForceLimit {
    /// F_max [N].
    pub fmax: f64,
    /// Hinge to knob [m].
    pub l3: f64,
    /// I_hinge [kg m²].
    pub hinge_inertia: f64,
}

/// The limited torque at one node, with `N` partials.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Limited<const N: usize> {
    /// τ within the limit, as close to the minimum-norm τ* as it allows.
    pub tau: [f64; 2],
    pub d_tau: [[f64; N]; 2],
    /// σ − σ*: how far the force along the door moved.
    pub shift: f64,
    pub d_shift: [f64; N],
    /// |K₃|/l3 − F_max: positive where no force within the limit drives
    /// the door.
    pub excess: f64,
    pub d_excess: [f64; N],
}

impl ForceLimit {
    /// The limit `fmax` for a mechanism with these lengths and I_hinge.
    pub fn new(fmax: f64, lengths: [f64; 3], hinge_inertia: f64) -> Self {
        ForceLimit {
            fmax,
            l3: lengths[2],
            hinge_inertia,
        }
    }

    /// A = F_max l3 / I_h: for a free door (K₃ = I_h φ̈) the largest |φ̈|
    /// any force within the limit drives, so a motion is feasible iff
    /// |φ̈(t)| ≤ A for all t.
    pub fn max_accel(&self) -> f64 {
        self.fmax * self.l3 / self.hinge_inertia
    }

    /// The inverse of [`ForceLimit::max_accel`]: the F_max that |φ̈| = `accel` needs.
    pub fn force_for(&self, accel: f64) -> f64 {
        self.hinge_inertia * accel / self.l3
    }

    /// The limited τ from the line of consistent torques at one node.
    pub fn apply<const N: usize>(&self, t: &LimitTerms<N>) -> Limited<N> {
        let f0 = t.door.abs() / self.l3;
        let excess = f0 - self.fmax;
        let sign = t.door.signum();
        let d_excess: [f64; N] = std::array::from_fn(|j| sign * t.d_door[j] / self.l3);
        let half = (self.fmax * self.fmax - f0 * f0).max(0.0).sqrt();
        // ∂half/∂x = −(f0/half) ∂f0/∂x.
        let d_half: [f64; N] = if half > 0.0 {
            d_excess.map(|d| -f0 / half * d)
        } else {
            [0.0; N]
        };
        let s_star = t.along;
        let (s_lim, ds_lim) = if s_star > half {
            (half, d_half)
        } else if s_star < -half {
            (-half, d_half.map(|d| -d))
        } else {
            (s_star, t.d_along)
        };
        let shift = s_lim - s_star;
        let d_shift: [f64; N] = std::array::from_fn(|j| ds_lim[j] - t.d_along[j]);
        let mut tau = t.tau;
        let mut d_tau = t.d_tau;
        for i in 0..2 {
            tau[i] += shift * t.lever[i];
            for j in 0..N {
                d_tau[i][j] += d_shift[j] * t.lever[i] + shift * t.d_lever[i][j];
            }
        }
        Limited {
            tau,
            d_tau,
            shift,
            d_shift,
            excess,
            d_excess,
        }
    }

    /// The limited sample from a free one, given u = Jᵀn and K₃ at that
    /// instant: value only. Needs no J⁻¹, so it also holds at a stretched
    /// end's one-sided limit. Also returns the excess (see [`Limited`]).
    pub fn apply_value(
        &self,
        phi: f64,
        free: &Sample,
        lever: [f64; 2],
        door: f64,
    ) -> (Sample, f64) {
        let (sp, cp) = phi.sin_cos();
        let n = [cp, sp];
        let f = free.force;
        let s_star = f[0] * n[0] + f[1] * n[1];
        let f0 = door.abs() / self.l3;
        let half = (self.fmax * self.fmax - f0 * f0).max(0.0).sqrt();
        let shift = s_star.clamp(-half, half) - s_star;
        let mut out = *free;
        out.tau = [
            free.tau[0] + shift * lever[0],
            free.tau[1] + shift * lever[1],
        ];
        out.force = [f[0] + shift * n[0], f[1] + shift * n[1]];
        (out, f0 - self.fmax)
    }
}

impl ForceLimit {
    /// The limited force F* + (σ − σ*)n and its partials w.r.t.
    /// [φ, φ̇, φ̈, x_b, y_b], from the free sample and the limited torque
    /// at the same state.
    pub fn force(
        &self,
        phi: f64,
        free: &SampleGrad,
        lim: &Limited<5>,
    ) -> ([f64; 2], [[f64; 5]; 2]) {
        let (sp, cp) = phi.sin_cos();
        let n = [cp, sp];
        let dn_dphi = [-sp, cp];
        let f = free.value.force;
        let force = [f[0] + lim.shift * n[0], f[1] + lim.shift * n[1]];
        let d_force = std::array::from_fn(|i| {
            std::array::from_fn(|j| {
                let dn = if j == 0 { dn_dphi[i] } else { 0.0 };
                free.d_force[i][j] + lim.d_shift[j] * n[i] + lim.shift * dn
            })
        });
        (force, d_force)
    }
}

/// u = Jᵀn for n = (cos φ, sin φ), from J.
pub fn lever(jac: &[[f64; 2]; 2], phi: f64) -> [f64; 2] {
    let (sp, cp) = phi.sin_cos();
    [
        jac[0][0] * cp + jac[1][0] * sp,
        jac[0][1] * cp + jac[1][1] * sp,
    ]
}
