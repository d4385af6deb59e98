//! The generated evaluators behind [`Dynamics`]: a folded model when the
//! mechanism matches one exactly, else `generated::generic` with every
//! parameter at run time. Dispatch is the generated `Model` enum (one
//! `match`, no trait objects), so a new params file needs no change here.

use codegen::params::Mechanism;
use generated::Model;

use generated::math::Lanes;

use crate::dynamics::{
    Base, DoorState, Dynamics, Joints, Partials, Sample, SampleGrad, TorqueGrad, LANES,
};

/// The generated evaluators for one mechanism.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GeneratedModel {
    model: Model,
}

impl GeneratedModel {
    /// The folded model whose folded parameters equal `m`'s exactly (its
    /// runtime fields filled from `m`), else `generic`.
    pub fn for_mechanism(m: &Mechanism) -> GeneratedModel {
        GeneratedModel {
            model: Model::select(&m.values()),
        }
    }

    /// `generic` even when a folded model matches (benchmarks, tests).
    pub fn generic(m: &Mechanism) -> GeneratedModel {
        GeneratedModel {
            model: Model::generic(&m.values()),
        }
    }

    /// The dispatch value, to call any generated function directly.
    pub fn model(&self) -> &Model {
        &self.model
    }

    /// The raw kernel: x = [φ, φ̇, φ̈, x_b, y_b] ↦ [θ1, θ2, θ̇1, θ̇2, θ̈1,
    /// θ̈2, τ1, τ2, F1, F2].
    #[inline]
    pub fn kernel(&self, x: &[f64; 5]) -> [f64; 10] {
        self.model.kernel(x)
    }

    /// The raw kernel with ∂τ1, ∂τ2, ∂F1, ∂F2 w.r.t. [φ, φ̇, φ̈] at
    /// index 10 + 3i + j: the optimiser's hot loop.
    #[inline]
    pub fn kernel_grad_state(&self, x: &[f64; 5]) -> [f64; 22] {
        self.model.kernel_grad_state(x)
    }

    /// [τ1, τ2, F1, F2] only: the kernel without θ, so without atan2.
    #[inline]
    pub fn torque_force(&self, x: &[f64; 5]) -> [f64; 4] {
        self.model.torque_force(x)
    }

    /// [τ1, τ2], then ∂τ_i/∂[φ, φ̇, φ̈] at index 2 + 3i + j.
    #[inline]
    pub fn torque_grad_state(&self, x: &[f64; 5]) -> [f64; 8] {
        self.model.torque_grad_state(x)
    }

    /// The raw kernel with all partials at index 10 + 5i + j.
    #[inline]
    pub fn kernel_grad(&self, x: &[f64; 5]) -> [f64; 30] {
        self.model.kernel_grad(x)
    }
}

/// The batched τ-gradient kernel, with AVX-512 or AVX2 where the CPU has
/// it: the generated code is inlined into a function compiled for that
/// extension, so each `Lanes` operation is one or two wide instructions
/// instead of four SSE2 ones.
/// Plain IEEE operations either way (no FMA contraction), so the results
/// are the same bits on every x86-64 CPU.
fn torque_grad_state_lanes(m: &Model, x: &[Lanes; 5]) -> [Lanes; 8] {
    #[cfg(target_arch = "x86_64")]
    {
        #[target_feature(enable = "avx2")]
        fn avx2(m: &Model, x: &[Lanes; 5]) -> [Lanes; 8] {
            m.torque_grad_state_lanes(x)
        }
        #[target_feature(enable = "avx512f")]
        fn avx512(m: &Model, x: &[Lanes; 5]) -> [Lanes; 8] {
            m.torque_grad_state_lanes(x)
        }
        if std::is_x86_feature_detected!("avx512f") {
            // SAFETY: the CPU supports AVX-512F (checked just above).
            return unsafe { avx512(m, x) };
        }
        if std::is_x86_feature_detected!("avx2") {
            // SAFETY: the CPU supports AVX2 (checked just above).
            return unsafe { avx2(m, x) };
        }
    }
    m.torque_grad_state_lanes(x)
}

fn input(s: &DoorState, base: &Base) -> [f64; 5] {
    [s[0], s[1], s[2], base[0], base[1]]
}

fn sample_of(k: &[f64]) -> Sample {
    Sample {
        theta: [k[0], k[1]],
        theta_d: [k[2], k[3]],
        theta_dd: [k[4], k[5]],
        tau: [k[6], k[7]],
        force: [k[8], k[9]],
    }
}

impl Dynamics for GeneratedModel {
    fn name(&self) -> String {
        let how = if self.model.is_folded() {
            "folded"
        } else {
            "runtime parameters"
        };
        format!("generated::{} ({how})", self.model.module())
    }

    fn lengths(&self) -> [f64; 3] {
        self.model.lengths()
    }

    fn sample(&self, s: &DoorState, base: &Base) -> Sample {
        sample_of(&self.model.kernel(&input(s, base)))
    }

    fn sample_grad(&self, s: &DoorState, base: &Base) -> SampleGrad {
        let k = self.model.kernel_grad(&input(s, base));
        let row = |i: usize| -> Partials { std::array::from_fn(|j| k[10 + 5 * i + j]) };
        SampleGrad {
            value: sample_of(&k),
            d_tau: [row(0), row(1)],
            d_force: [row(2), row(3)],
        }
    }

    fn torque_grad_states(&self, s: &[DoorState; LANES], base: &Base) -> [TorqueGrad; LANES] {
        let lanes = |j: usize| Lanes(std::array::from_fn(|l| s[l][j]));
        let x = [
            lanes(0),
            lanes(1),
            lanes(2),
            Lanes::splat(base[0]),
            Lanes::splat(base[1]),
        ];
        let k = torque_grad_state_lanes(&self.model, &x);
        std::array::from_fn(|l| TorqueGrad {
            tau: [k[0].0[l], k[1].0[l]],
            d_tau: [
                [k[2].0[l], k[3].0[l], k[4].0[l]],
                [k[5].0[l], k[6].0[l], k[7].0[l]],
            ],
        })
    }

    fn mass_matrix(&self, theta: &Joints) -> [[f64; 2]; 2] {
        self.model.mass_matrix(theta)
    }

    fn bias(&self, theta: &Joints, theta_d: &Joints) -> [f64; 2] {
        self.model.bias(theta, theta_d)
    }

    fn hinge_inertia(&self) -> f64 {
        self.model.hinge_inertia()
    }

    fn null_vector(&self, theta: &Joints, phi: f64) -> [f64; 3] {
        self.model.null_vector(theta, phi)
    }

    fn fourth_derivative_terms(&self, theta: &[Joints; 5]) -> [[f64; 2]; 3] {
        self.model.fourth_derivative_terms(theta)
    }
}
