//! `GeneratedModel::for_mechanism` picks the folded model whose folded
//! values equal the mechanism's exactly, else `generic`, and both agree.

use door::dynamics::generated::GeneratedModel;
use door::dynamics::Kernel;
use door::params;

fn mechanism(file: &str) -> params::Mechanism {
    crate::support::params(file).mechanism
}

#[test]
fn each_params_file_selects_its_folded_model() {
    for (file, name) in [("paper.toml", "paper"), ("light-door.toml", "light_door")] {
        let g = GeneratedModel::for_mechanism(&mechanism(file));
        assert_eq!(g.name(), format!("generated::{name} (folded)"));
    }
}

#[test]
fn a_changed_value_falls_back_to_generic_and_agrees() {
    let mut m = mechanism("paper.toml");
    let folded = GeneratedModel::for_mechanism(&m);
    let generic = GeneratedModel::generic(&m);
    assert_eq!(generic.name(), "generated::generic (runtime parameters)");
    let x = [0.6, 0.4, -1.0, -0.9, -0.9];
    let flat = |k: door::dynamics::SampleGrad| {
        let v = k.value;
        let mut out: Vec<f64> = [v.theta, v.theta_d, v.theta_dd, v.tau, v.force].concat();
        out.extend(k.d_tau.iter().chain(&k.d_force).flatten());
        out
    };
    let (a, b) = (
        flat(folded.model().kernel_grad(&x)),
        flat(generic.model().kernel_grad(&x)),
    );
    for i in 0..30 {
        assert!(
            (a[i] - b[i]).abs() <= 1e-12 * a[i].abs().max(1.0),
            "{i}: {} vs {}",
            a[i],
            b[i]
        );
    }

    // The smallest possible change still misses the folded model.
    m.m2 = f64::from_bits(m.m2.to_bits() + 1);
    let g = GeneratedModel::for_mechanism(&m);
    assert_eq!(g.name(), "generated::generic (runtime parameters)");
    assert_eq!(g.lengths(), [m.l1, m.l2, m.l3]);
    assert!((g.hinge_inertia() - m.hinge_inertia()).abs() <= 1e-15 * m.hinge_inertia());
}

#[test]
fn the_elbow_branch_is_a_runtime_field_of_every_module() {
    // Never folded: one folded module serves both branches, and matching
    // ignores it.
    for (folded, runtime) in [
        (generated::paper::FOLDED, generated::paper::RUNTIME),
        (
            generated::light_door::FOLDED,
            generated::light_door::RUNTIME,
        ),
        (
            generated::door_closer::FOLDED,
            generated::door_closer::RUNTIME,
        ),
        (generated::generic::FOLDED, generated::generic::RUNTIME),
    ] {
        assert!(runtime.contains(&"arm.elbow"), "{runtime:?}");
        assert!(folded.iter().all(|(k, _)| *k != "arm.elbow"), "{folded:?}");
    }
    let x = [0.6, 0.4, -1.0, -0.9, -0.9];
    for (file, name) in [
        ("paper.toml", "paper"),
        ("light-door.toml", "light_door"),
        ("door-closer.toml", "door_closer"),
    ] {
        for elbow in [params::ELBOW_POSITIVE, params::ELBOW_NEGATIVE] {
            let m = params::Mechanism {
                elbow,
                ..mechanism(file)
            };
            let g = GeneratedModel::for_mechanism(&m);
            assert_eq!(g.name(), format!("generated::{name} (folded)"));
            assert_eq!(g.model().elbow(), elbow);
            let theta = g.model().kernel(&x).theta;
            assert!(
                theta[1] * elbow > 0.0,
                "{file}, elbow {elbow}: θ = {theta:?}"
            );
            // The same branch as `generic`, to rounding.
            let generic = GeneratedModel::generic(&m).model().kernel(&x).theta;
            assert!(
                (theta[1] - generic[1]).abs() < 1e-12,
                "{theta:?} vs {generic:?}"
            );
        }
    }
}
