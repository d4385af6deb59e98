//! The batched τ-gradient kernel (`torque_grad_states`, `math::LANES`
//! samples per call, wide vectors where the CPU has them) gives the same
//! bits as the scalar `torque_grad_state` on every lane.

use std::path::Path;

use door::dynamics::{Dynamics, LANES};
use door::generated_model::GeneratedModel;
use proptest::prelude::*;

proptest! {
    #[test]
    fn lanes_equal_scalar_bit_for_bit(
        phi in proptest::collection::vec(0.05f64..1.5, LANES),
        phi_d in proptest::collection::vec(-2.0f64..2.0, LANES),
        phi_dd in proptest::collection::vec(-3.0f64..3.0, LANES),
        generic in any::<bool>(),
    ) {
        let p = codegen::params::load(Path::new("params/paper.toml")).unwrap();
        let g = if generic {
            GeneratedModel::generic(&p.mechanism)
        } else {
            GeneratedModel::for_mechanism(&p.mechanism)
        };
        let base = [-0.911, -0.911];
        let states: [[f64; 3]; LANES] = std::array::from_fn(|l| [phi[l], phi_d[l], phi_dd[l]]);
        let batch = g.torque_grad_states(&states, &base);
        for (s, b) in states.iter().zip(&batch) {
            let k = g.torque_grad_state(&[s[0], s[1], s[2], base[0], base[1]]);
            let want = [k[0], k[1], k[2], k[3], k[4], k[5], k[6], k[7]].map(f64::to_bits);
            let got = [
                b.tau[0], b.tau[1], b.d_tau[0][0], b.d_tau[0][1], b.d_tau[0][2],
                b.d_tau[1][0], b.d_tau[1][1], b.d_tau[1][2],
            ]
            .map(f64::to_bits);
            prop_assert_eq!(got, want);
        }
    }
}
