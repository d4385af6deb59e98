//! Generated evaluators against the hand-written nalgebra baseline on
//! thousands of random reachable states (proptest), on both elbow
//! branches (θ2 ≥ 0 and the mirrored θ2 ≤ 0), relative error
//! ≤ 1e−12 where the quantities are well conditioned: |sin θ2| ≥ 0.2, so
//! that the baseline's acos-based inverse kinematics loses no accuracy,
//! and a result that cancels (τ = k g with gᵀK ≪ |g||K|, or the baseline's
//! Rθ̇ = p⁽⁴⁾ − …) is judged against the size of the terms it cancels.
//! A partial derivative goes once more through θ's dependence on the
//! state and the base, ∂θ/∂x = J⁻¹ ∂p/∂x, so it is judged with one more
//! factor of cond(J) (about 1/sin θ2): near sin θ2 = 0.2 both evaluators'
//! partials carry ~5e−13 relative rounding error of opposite signs (seen
//! against a 50-digit mpmath evaluation of the same formulas).

use door::dynamics::generated::GeneratedModel;
use door::dynamics::handwritten::Handwritten;
use door::dynamics::{Kernel, Mechanics, SampleGrad};
use door::params::Mechanism;
use proptest::prelude::*;

const TOL: f64 = 1e-12;

fn mechanism(file: &str) -> Mechanism {
    crate::support::params(file).mechanism
}

/// Angle difference wrapped into (−π, π].
fn angle_diff(a: f64, b: f64) -> f64 {
    let d = (a - b).rem_euclid(std::f64::consts::TAU);
    if d > std::f64::consts::PI {
        d - std::f64::consts::TAU
    } else {
        d
    }
}

/// A reachable state: the base placed so that the arm at θ holds the knob at φ.
fn base_for(m: &Mechanism, theta: [f64; 2], phi: f64) -> [f64; 2] {
    let knob = [-m.l3 * phi.cos(), -m.l3 * phi.sin()];
    let a = theta[0];
    let b = theta[0] + theta[1];
    [
        knob[0] - m.l1 * a.cos() - m.l2 * b.cos(),
        knob[1] - m.l1 * a.sin() - m.l2 * b.sin(),
    ]
}

fn norm(v: &[f64]) -> f64 {
    v.iter().fold(0.0f64, |m, x| m.max(x.abs()))
}

/// |a − b|∞ ≤ TOL · max(|b|∞, scale): relative error, except that a
/// result smaller than the terms it is computed from (`scale`) is judged
/// against those terms, as rounding in them is all either side can do.
fn check(what: &str, a: &[f64], b: &[f64], scale: f64, ctx: &str) {
    let err = a
        .iter()
        .zip(b)
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
    let bound = TOL * norm(b).max(scale);
    assert!(
        err <= bound,
        "{what}: {a:?} vs {b:?}: error {err:e} > {bound:e} ({ctx})"
    );
}

fn compare(m: &Mechanism, gen: &GeneratedModel, s: [f64; 3], theta: [f64; 2]) {
    let hand = Handwritten::new(*m);
    let base = base_for(m, theta, s[0]);
    let g: SampleGrad = gen.sample_grad(&s, &base);
    let h: SampleGrad = hand.sample_grad(&s, &base);
    let ctx = format!("{} at s = {s:?}, θ = {theta:?}", gen.name());
    for (i, &want) in theta.iter().enumerate() {
        let d = angle_diff(g.value.theta[i], h.value.theta[i]);
        assert!(d.abs() <= TOL * std::f64::consts::PI, "θ{i}: {d:e} ({ctx})");
        assert!(
            angle_diff(g.value.theta[i], want).abs() < 1e-9,
            "branch ({ctx})"
        );
    }

    // Natural scales: the magnitudes of the terms each result is made of.
    let v = &h.value;
    let model = gen.model();
    let jac = model.jacobian(&theta);
    let det = jac[0][0] * jac[1][1] - jac[0][1] * jac[1][0];
    let jinv = (jac.iter().flatten().fold(0.0f64, |a, x| a.max(x.abs())) / det.abs()) * 2.0;
    let pdd = [
        m.l3 * (s[0].cos() * s[1] * s[1] + s[0].sin() * s[2]),
        m.l3 * (s[0].sin() * s[1] * s[1] - s[0].cos() * s[2]),
    ];
    let jdqd = model.jacobian_dot_theta_dot(&theta, &v.theta_d);
    let s_theta_dd = jinv * (norm(&pdd) + norm(&jdqd));
    let mm = hand.mass_matrix(&theta);
    let bias = hand.bias(&theta, &v.theta_d);
    let k = [
        norm(&mm[0]) * norm(&v.theta_dd) + bias[0].abs(),
        norm(&mm[1]) * norm(&v.theta_dd) + bias[1].abs(),
        (hand.hinge_inertia() * s[2]).abs(),
    ];
    let nv = hand.null_vector(&theta, s[0]);
    let g12 = nv[0].hypot(nv[1]);
    let s_tau = (nv[0].abs() * k[0] + nv[1].abs() * k[1] + nv[2].abs() * k[2]) / g12;
    let e = model.constraint_matrix(&theta, s[0]);
    let (a00, a01, a11) = (
        e.iter().map(|r| r[0] * r[0]).sum::<f64>(),
        e.iter().map(|r| r[0] * r[1]).sum::<f64>(),
        e.iter().map(|r| r[1] * r[1]).sum::<f64>(),
    );
    let mean = 0.5 * (a00 + a11);
    let sigma_min = (mean - (0.25 * (a00 - a11).powi(2) + a01 * a01).sqrt()).sqrt();
    let s_force = (norm(&v.tau) + norm(&k)) / sigma_min;
    // A cancelling result is as ill-conditioned in its derivatives, and
    // they pass through J⁻¹ once more.
    let cond_j = {
        let (a, b, c, d) = (jac[0][0], jac[0][1], jac[1][0], jac[1][1]);
        let fro2 = a * a + b * b + c * c + d * d;
        // σmax/σmin of a 2×2 matrix from its Frobenius norm and determinant.
        let disc = (fro2 * fro2 - 4.0 * det * det).max(0.0).sqrt();
        ((fro2 + disc) / (fro2 - disc).max(f64::MIN_POSITIVE)).sqrt()
    };
    let kappa_tau = (s_tau / norm(&v.tau)).max(1.0) * cond_j;
    let kappa_force = (s_force / norm(&v.force)).max(1.0) * cond_j;

    check("θ̇", &g.value.theta_d, &v.theta_d, 0.0, &ctx);
    check("θ̈", &g.value.theta_dd, &v.theta_dd, s_theta_dd, &ctx);
    check("τ", &g.value.tau, &v.tau, s_tau, &ctx);
    check("F", &g.value.force, &v.force, s_force, &ctx);
    for i in 0..2 {
        let row = &h.d_tau[i];
        check(
            &format!("∂τ{}", i + 1),
            &g.d_tau[i],
            row,
            kappa_tau * norm(row),
            &ctx,
        );
        let row = &h.d_force[i];
        check(
            &format!("∂F{}", i + 1),
            &g.d_force[i],
            row,
            kappa_force * norm(row),
            &ctx,
        );
    }
    // The value-only path agrees with the gradient path exactly.
    assert_eq!(gen.sample(&s, &base), g.value, "{ctx}");

    let td = v.theta_d;
    let flat = |m: [[f64; 2]; 2]| [m[0][0], m[0][1], m[1][0], m[1][1]];
    check("M", &flat(gen.mass_matrix(&theta)), &flat(mm), 0.0, &ctx);
    check("h", &gen.bias(&theta, &td), &bias, 0.0, &ctx);
    check("g", &gen.null_vector(&theta, s[0]), &nv, 0.0, &ctx);
    let derivs = [theta, td, v.theta_dd, [0.7, -1.3], [2.1, 0.4]];
    let terms =
        |t: door::dynamics::FourthDerivativeTerms| [t.j_theta4, t.jacobian_rate, t.r_theta_d];
    let (a, b) = (
        terms(gen.fourth_derivative_terms(&derivs)),
        terms(hand.fourth_derivative_terms(&derivs)),
    );
    // The baseline gets Rθ̇ as p⁽⁴⁾ − Jθ⁽⁴⁾ − 3(…)θ̈: its scale is theirs.
    let total: Vec<f64> = (0..2).map(|i| b[0][i] + b[1][i] + b[2][i]).collect();
    let s21 = norm(&b[0]).max(norm(&b[1])).max(norm(&total));
    for kk in 0..3 {
        check(&format!("(21) term {kk}"), &a[kk], &b[kk], s21, &ctx);
    }
    check(
        "I_hinge",
        &[gen.hinge_inertia()],
        &[hand.hinge_inertia()],
        0.0,
        &ctx,
    );
    assert_eq!(gen.lengths(), hand.lengths());
}

/// A door state and an arm configuration on the elbow branch `elbow`
/// (θ2 of its sign).
fn state_on(elbow: f64) -> impl Strategy<Value = ([f64; 3], [f64; 2])> {
    (
        -0.3f64..1.9,
        -3.0f64..3.0,
        -6.0f64..6.0,
        -3.2f64..3.2,
        0.2f64..(std::f64::consts::PI - 0.2),
    )
        .prop_map(move |(p, pd, pdd, t1, t2)| ([p, pd, pdd], [t1, elbow * t2]))
}

fn state() -> impl Strategy<Value = ([f64; 3], [f64; 2])> {
    state_on(1.0)
}

/// `m` on the mirrored elbow branch, θ2 ≤ 0.
fn negative(m: Mechanism) -> Mechanism {
    Mechanism {
        elbow: door::params::ELBOW_NEGATIVE,
        ..m
    }
}

/// A random but valid mechanism (centres of mass inside their links), with
/// a random door closer and hinge friction.
fn random_mechanism() -> impl Strategy<Value = Mechanism> {
    (
        (0.2f64..1.0, 0.2f64..1.0, 0.3f64..1.0),
        (0.5f64..10.0, 0.5f64..10.0, 0.01f64..50.0),
        (0.05f64..0.95, 0.05f64..0.95, 0.05f64..0.95),
        (0.001f64..0.5, 0.001f64..0.5, 0.001f64..3.0),
        (0.0f64..60.0, 0.0f64..20.0, 0.0f64..10.0),
        (0.0f64..2.0, 0.0f64..3.0, 0.01f64..0.5),
    )
        .prop_map(
            |((l1, l2, l3), (m1, m2, md), (f1, f2, fd), (i1, i2, id), closer, friction)| {
                Mechanism::from_values([
                    l1,
                    l2,
                    m1,
                    m2,
                    f1 * l1,
                    f2 * l2,
                    i1,
                    i2,
                    l3,
                    md,
                    fd * l3,
                    id,
                    closer.0,
                    closer.1,
                    closer.2,
                    friction.0,
                    friction.1,
                    friction.2,
                    1.0,
                ])
            },
        )
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]

    #[test]
    fn paper_model_matches_handwritten((s, theta) in state()) {
        let m = mechanism("paper.toml");
        let gen = GeneratedModel::for_mechanism(&m);
        prop_assert_eq!(gen.name(), "generated::paper (folded)");
        compare(&m, &gen, s, theta);
    }

    #[test]
    fn light_door_model_matches_handwritten((s, theta) in state()) {
        let m = mechanism("light-door.toml");
        let gen = GeneratedModel::for_mechanism(&m);
        prop_assert_eq!(gen.name(), "generated::light_door (folded)");
        compare(&m, &gen, s, theta);
    }

    #[test]
    fn generic_model_matches_handwritten(m in random_mechanism(), (s, theta) in state()) {
        let gen = GeneratedModel::for_mechanism(&m);
        prop_assert_eq!(gen.name(), "generated::generic (runtime parameters)");
        compare(&m, &gen, s, theta);
    }

    // The mirrored elbow: the same folded modules, with the branch at run
    // time.
    #[test]
    fn paper_model_matches_handwritten_on_the_negative_elbow((s, theta) in state_on(-1.0)) {
        let m = negative(mechanism("paper.toml"));
        let gen = GeneratedModel::for_mechanism(&m);
        prop_assert_eq!(gen.name(), "generated::paper (folded)");
        compare(&m, &gen, s, theta);
    }

    #[test]
    fn door_closer_model_matches_handwritten_on_the_negative_elbow((s, theta) in state_on(-1.0)) {
        let m = negative(mechanism("door-closer.toml"));
        let gen = GeneratedModel::for_mechanism(&m);
        prop_assert_eq!(gen.name(), "generated::door_closer (folded)");
        compare(&m, &gen, s, theta);
    }

    #[test]
    fn generic_model_matches_handwritten_on_the_negative_elbow(
        m in random_mechanism(),
        (s, theta) in state_on(-1.0),
    ) {
        let m = negative(m);
        let gen = GeneratedModel::for_mechanism(&m);
        prop_assert_eq!(gen.name(), "generated::generic (runtime parameters)");
        compare(&m, &gen, s, theta);
    }
}
