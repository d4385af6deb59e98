//! The generated evaluators behind [`Dynamics`]: a folded model when the
//! mechanism matches one exactly, else `generated::generic` with every
//! parameter at run time. Dispatch is the generated `Model` enum (one
//! `match`, no trait objects), so a new params file needs no change here.

use codegen::params::Mechanism;
use generated::Model;

use crate::dynamics::{Base, DoorState, Dynamics, Joints, Partials, Sample, SampleGrad};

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

    /// The raw kernel with all partials at index 10 + 5i + j.
    #[inline]
    pub fn kernel_grad(&self, x: &[f64; 5]) -> [f64; 30] {
        self.model.kernel_grad(x)
    }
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
