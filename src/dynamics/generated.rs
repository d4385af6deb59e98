//! The generated evaluators behind [`Kernel`] and [`Mechanics`]: a folded
//! model when the mechanism matches one exactly, else `generated::generic`
//! with every parameter at run time. Dispatch is the generated `Model`
//! enum (one `match`, no trait objects), so a new params file needs no
//! change here.

use door_params::{Mechanism, N_PARAMS};
use generated::math::Lanes;
use generated::Model;

use super::wide::{wide, Wide};
use super::{
    Base, DoorState, FourthDerivativeTerms, Joints, Kernel, LimitTerms, Mechanics, OnBranch,
    Sample, SampleGrad, TorqueForce, TorqueGrad, TorqueGradLanes, LANES,
};

/// The generated evaluators for one mechanism.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GeneratedModel {
    model: Model,
    /// The mechanism's values, to select again on another branch.
    values: [f64; N_PARAMS],
}

impl GeneratedModel {
    /// The folded model whose folded parameters equal `m`'s exactly (its
    /// runtime fields, the elbow branch among them, filled from `m`), else
    /// `generic`.
    pub fn for_mechanism(m: &Mechanism) -> GeneratedModel {
        GeneratedModel {
            model: Model::select(&m.values()),
            values: m.values(),
        }
    }

    /// `generic` even when a folded model matches (benchmarks, tests).
    pub fn generic(m: &Mechanism) -> GeneratedModel {
        GeneratedModel {
            model: Model::generic(&m.values()),
            values: m.values(),
        }
    }

    /// The dispatch value, to call any generated function directly.
    pub fn model(&self) -> &Model {
        &self.model
    }
}

/// Lane l of input j is state l's component j; the base is shared.
fn lanes_input(s: &[DoorState; LANES], base: &Base) -> [Lanes; 5] {
    let lanes = |j: usize| Lanes(std::array::from_fn(|l| s[l][j]));
    [
        lanes(0),
        lanes(1),
        lanes(2),
        Lanes::splat(base[0]),
        Lanes::splat(base[1]),
    ]
}

/// Runs a batched generated function with the widest instructions the CPU
/// has (the generated crate compiles each variant for its extension).
/// Plain IEEE operations either way (no FMA contraction), so the results
/// are the same bits on every x86-64 CPU.
macro_rules! batched {
    ($m:expr, $x:expr, $base:ident, $avx2:ident, $avx512:ident) => {
        match wide() {
            // SAFETY: `wide` checked that the CPU has the extension.
            #[cfg(target_arch = "x86_64")]
            Wide::Avx512 => unsafe { $m.$avx512($x) },
            // SAFETY: as above.
            #[cfg(target_arch = "x86_64")]
            Wide::Avx2 => unsafe { $m.$avx2($x) },
            _ => $m.$base($x),
        }
    };
}

fn input(s: &DoorState, base: &Base) -> [f64; 5] {
    [s[0], s[1], s[2], base[0], base[1]]
}

impl Kernel for GeneratedModel {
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

    fn hinge_inertia(&self) -> f64 {
        self.model.hinge_inertia()
    }

    fn sample(&self, s: &DoorState, base: &Base) -> Sample {
        self.model.kernel(&input(s, base))
    }

    fn sample_grad(&self, s: &DoorState, base: &Base) -> SampleGrad {
        self.model.kernel_grad(&input(s, base))
    }

    fn torque_force_states(&self, s: &[DoorState; LANES], base: &Base) -> [TorqueForce; LANES] {
        let x = lanes_input(s, base);
        let k = batched!(
            self.model,
            &x,
            torque_force_lanes,
            torque_force_lanes_avx2,
            torque_force_lanes_avx512
        );
        std::array::from_fn(|l| TorqueForce {
            tau: k.tau.map(|v| v.0[l]),
            force: k.force.map(|v| v.0[l]),
        })
    }

    fn torque_grad_states(&self, s: &[DoorState; LANES], base: &Base) -> [TorqueGrad; LANES] {
        let x = lanes_input(s, base);
        let k = batched!(
            self.model,
            &x,
            torque_grad_state_lanes,
            torque_grad_state_lanes_avx2,
            torque_grad_state_lanes_avx512
        );
        std::array::from_fn(|l| TorqueGrad {
            tau: k.tau.map(|v| v.0[l]),
            d_tau: k.d_tau.map(|row| row.map(|v| v.0[l])),
        })
    }

    fn torque_grad_lanes(&self, s: &[Lanes; 3], base: &Base) -> TorqueGradLanes {
        let x = [
            s[0],
            s[1],
            s[2],
            Lanes::splat(base[0]),
            Lanes::splat(base[1]),
        ];
        batched!(
            self.model,
            &x,
            torque_grad_state_lanes,
            torque_grad_state_lanes_avx2,
            torque_grad_state_lanes_avx512
        )
    }

    fn limit_terms(&self, s: &DoorState, base: &Base) -> LimitTerms<5> {
        self.model.limit_terms(&input(s, base))
    }

    fn limit_terms_states(&self, s: &[DoorState; LANES], base: &Base) -> [LimitTerms<3>; LANES] {
        let x = lanes_input(s, base);
        let k = batched!(
            self.model,
            &x,
            limit_terms_lanes,
            limit_terms_lanes_avx2,
            limit_terms_lanes_avx512
        );
        let pair = |v: [Lanes; 2], l: usize| v.map(|x| x.0[l]);
        let row = |v: [Lanes; 3], l: usize| v.map(|x| x.0[l]);
        std::array::from_fn(|l| LimitTerms {
            tau: pair(k.tau, l),
            d_tau: k.d_tau.map(|r| row(r, l)),
            along: k.along.0[l],
            d_along: row(k.d_along, l),
            lever: pair(k.lever, l),
            d_lever: k.d_lever.map(|r| row(r, l)),
            door: k.door.0[l],
            d_door: row(k.d_door, l),
        })
    }
}

impl OnBranch for GeneratedModel {
    fn on_branch(&self, elbow: f64) -> Self {
        let m = Mechanism {
            elbow,
            ..Mechanism::from_values(self.values)
        };
        if self.model.is_folded() {
            GeneratedModel::for_mechanism(&m)
        } else {
            GeneratedModel::generic(&m)
        }
    }
}

impl Mechanics for GeneratedModel {
    fn arm_lengths(&self) -> [f64; 3] {
        self.model.lengths()
    }

    fn elbow(&self) -> f64 {
        self.model.elbow()
    }

    fn mass_matrix(&self, theta: &Joints) -> [[f64; 2]; 2] {
        self.model.mass_matrix(theta)
    }

    fn bias(&self, theta: &Joints, theta_d: &Joints) -> [f64; 2] {
        self.model.bias(theta, theta_d)
    }

    fn jacobian(&self, theta: &Joints) -> [[f64; 2]; 2] {
        self.model.jacobian(theta)
    }

    fn null_vector(&self, theta: &Joints, phi: f64) -> [f64; 3] {
        self.model.null_vector(theta, phi)
    }

    fn fourth_derivative_terms(&self, theta: &[Joints; 5]) -> FourthDerivativeTerms {
        self.model.fourth_derivative_terms(theta)
    }

    fn door_load(&self, s: &DoorState) -> f64 {
        self.model.door_load(s)
    }
}
