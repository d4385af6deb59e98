//! The mirrored elbow (θ2 ≤ 0, `arm.elbow` = −1) against an independent
//! check: the reflection y → −y of the whole plane. It maps the knob at φ
//! to the knob at −φ, the base (x_b, y_b) to (x_b, −y_b), θ to −θ, and so
//! one elbow branch onto the other; every joint rate and torque changes
//! sign, and so does the y component of the hand force. The door's load
//! K₃ = I φ̈ + preload + stiffness φ + (damping + viscous) φ̇ + dry·tanh(φ̇/s)
//! is odd in the door state but for the preload, so for a free door
//!
//!   τ(elbow −1; φ, φ̇, φ̈; x_b, y_b) = −τ(elbow +1; −φ, −φ̇, −φ̈; x_b, −y_b),
//!
//! and with a closer the same holds with the preload negated on the right.
//! Also: the inverse kinematics of every evaluator and of the joint-range
//! check puts the hand on the knob with θ2 ≤ 0, and θ2's range along the
//! arc is the mirror of the other branch's.

use door::dynamics::generated::GeneratedModel;
use door::dynamics::handwritten::Handwritten;
use door::dynamics::{Kernel, Mechanics, SampleGrad};
use door::limits::joints::{theta2_range, theta_at};
use door::params::{Mechanism, Source, ELBOW_NEGATIVE, ELBOW_POSITIVE};
use proptest::prelude::*;

/// Relative to the size of each compared quantity: the reflection maps
/// every operation of both evaluators onto itself up to signs, so only
/// rounding separates the two sides.
const TOL: f64 = 1e-12;

fn on(m: &Mechanism, elbow: f64) -> Mechanism {
    Mechanism { elbow, ..*m }
}

/// The mirror image of `m`'s door load: the preload changes sign.
fn mirrored(m: &Mechanism) -> Mechanism {
    Mechanism {
        elbow: -m.elbow,
        closer_preload: -m.closer_preload,
        ..*m
    }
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

fn close(what: &str, a: &[f64], b: &[f64], ctx: &str) {
    let scale = b.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    for (x, y) in a.iter().zip(b) {
        assert!(
            (x - y).abs() <= TOL * scale.max(1e-300),
            "{what}: {a:?} vs {b:?} ({ctx})"
        );
    }
}

/// The base that holds the knob at φ with the arm at θ.
fn base_for(m: &Mechanism, theta: [f64; 2], phi: f64) -> [f64; 2] {
    let knob = [-m.l3 * phi.cos(), -m.l3 * phi.sin()];
    let (a, b) = (theta[0], theta[0] + theta[1]);
    [
        knob[0] - m.l1 * a.cos() - m.l2 * b.cos(),
        knob[1] - m.l1 * a.sin() - m.l2 * b.sin(),
    ]
}

/// `d` at (s, base) against `mirror` at the reflected state and base:
/// values and partials with respect to [φ, φ̇, φ̈, x_b, y_b].
fn assert_mirror(d: &dyn Kernel, mirror: &dyn Kernel, s: [f64; 3], base: [f64; 2]) {
    let a: SampleGrad = d.sample_grad(&s, &base);
    let b: SampleGrad = mirror.sample_grad(&[-s[0], -s[1], -s[2]], &[base[0], -base[1]]);
    let ctx = format!("{} at s = {s:?}, base = {base:?}", d.name());
    let neg = |v: [f64; 2]| [-v[0], -v[1]];
    let (va, vb) = (&a.value, &b.value);
    for i in 0..2 {
        let diff = angle_diff(va.theta[i], -vb.theta[i]);
        assert!(
            diff.abs() <= TOL * std::f64::consts::PI,
            "θ{}: {:?} vs {:?} ({ctx})",
            i + 1,
            va.theta,
            vb.theta
        );
    }
    close("θ̇", &va.theta_d, &neg(vb.theta_d), &ctx);
    close("θ̈", &va.theta_dd, &neg(vb.theta_dd), &ctx);
    close("τ", &va.tau, &neg(vb.tau), &ctx);
    close("F", &va.force, &[vb.force[0], -vb.force[1]], &ctx);
    // x' = Rx with R = diag(−1, −1, −1, 1, −1), so ∂f/∂x = ∂f'/∂x' R for
    // f = −τ' and f = (F'x, −F'y).
    let r = [-1.0, -1.0, -1.0, 1.0, -1.0];
    let pulled =
        |row: &[f64; 5], sign: f64| -> [f64; 5] { std::array::from_fn(|j| sign * row[j] * r[j]) };
    for i in 0..2 {
        close(
            &format!("∂τ{}", i + 1),
            &a.d_tau[i],
            &pulled(&b.d_tau[i], -1.0),
            &ctx,
        );
        let sign = if i == 0 { 1.0 } else { -1.0 };
        close(
            &format!("∂F{}", i + 1),
            &a.d_force[i],
            &pulled(&b.d_force[i], sign),
            &ctx,
        );
    }
}

/// Both evaluators of `m` against both of its mirror image.
fn check_mirror(m: &Mechanism, s: [f64; 3], theta: [f64; 2]) {
    let base = base_for(m, theta, s[0]);
    let image = mirrored(m);
    let gen = GeneratedModel::for_mechanism(m);
    let gen_image = GeneratedModel::for_mechanism(&image);
    assert_eq!(gen.name(), gen_image.name(), "one module, both branches");
    assert_mirror(&gen, &gen_image, s, base);
    assert_mirror(&Handwritten::new(*m), &Handwritten::new(image), s, base);
}

/// A door state and θ on the elbow branch `elbow`, away from the
/// stretched and folded arm.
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

/// A random valid arm and door (centres of mass inside their links),
/// with a closer and hinge friction when `door_terms`, else a free door.
fn random_mechanism(door_terms: bool) -> impl Strategy<Value = Mechanism> {
    (
        (0.2f64..1.0, 0.2f64..1.0, 0.3f64..1.0),
        (0.5f64..10.0, 0.5f64..10.0, 0.01f64..50.0),
        (0.05f64..0.95, 0.05f64..0.95, 0.05f64..0.95),
        (0.001f64..0.5, 0.001f64..0.5, 0.001f64..3.0),
        (0.0f64..60.0, -20.0f64..20.0, 0.0f64..10.0),
        (0.0f64..2.0, 0.0f64..3.0, 0.01f64..0.5),
    )
        .prop_map(
            move |((l1, l2, l3), (m1, m2, md), (f1, f2, fd), (i1, i2, id), closer, friction)| {
                let k = if door_terms { 1.0 } else { 0.0 };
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
                    k * closer.0,
                    k * closer.1,
                    k * closer.2,
                    k * friction.0,
                    k * friction.1,
                    friction.2,
                    ELBOW_NEGATIVE,
                ])
            },
        )
}

fn paper() -> Mechanism {
    Source::paper().file.mechanism
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(1000))]

    #[test]
    fn the_negative_elbow_is_the_mirror_image_of_the_positive_one_for_the_paper(
        (s, theta) in state_on(-1.0),
    ) {
        check_mirror(&on(&paper(), ELBOW_NEGATIVE), s, theta);
    }

    #[test]
    fn the_positive_elbow_is_the_mirror_image_of_the_negative_one_for_the_paper(
        (s, theta) in state_on(1.0),
    ) {
        check_mirror(&paper(), s, theta);
    }

    #[test]
    fn the_mirror_identity_holds_for_any_free_door(
        m in random_mechanism(false),
        (s, theta) in state_on(-1.0),
    ) {
        prop_assert!(m.door_is_free());
        check_mirror(&m, s, theta);
    }

    #[test]
    fn with_a_closer_the_mirror_identity_negates_the_preload(
        m in random_mechanism(true),
        (s, theta) in state_on(-1.0),
    ) {
        check_mirror(&m, s, theta);
        // The folded closer module keeps the preload at run time.
        let closer = on(&Source::door_closer().file.mechanism, ELBOW_NEGATIVE);
        check_mirror(&closer, s, theta);
    }
}

#[test]
fn a_closer_breaks_the_plain_mirror_identity() {
    // The identity's test can fail: without negating the preload, the
    // closer's moment (13 N m) is not mirrored and τ differs.
    let m = on(&Source::door_closer().file.mechanism, ELBOW_NEGATIVE);
    let (s, theta) = ([0.6, 0.8, -1.0], [-1.0, -1.2]);
    let base = base_for(&m, theta, s[0]);
    let a = Handwritten::new(m).sample(&s, &base);
    let b = Handwritten::new(on(&m, ELBOW_POSITIVE))
        .sample(&[-s[0], -s[1], -s[2]], &[base[0], -base[1]]);
    let gap = (a.tau[0] + b.tau[0]).hypot(a.tau[1] + b.tau[1]);
    assert!(gap > 1e-3 * a.tau[0].hypot(a.tau[1]), "{a:?} vs {b:?}");
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(500))]

    /// Any base that reaches the knob with margin: the generated kernel,
    /// the baseline and the joint-range check's inverse kinematics all put
    /// the hand on the knob with θ2 < 0, the mirror of the θ2 > 0 branch.
    #[test]
    fn the_negative_elbow_puts_the_hand_on_the_knob(
        bx in -1.5f64..0.5, by in -1.5f64..1.0, phi in -0.2f64..1.8,
    ) {
        let m = on(&paper(), ELBOW_NEGATIVE);
        let (l1, l2, l3) = (m.l1, m.l2, m.l3);
        let knob = [-l3 * phi.cos(), -l3 * phi.sin()];
        let base = [bx, by];
        let dist = (knob[0] - bx).hypot(knob[1] - by);
        prop_assume!(dist > (l1 - l2).abs() + 1e-3 && dist < l1 + l2 - 1e-3);
        let s = [phi, 0.3, -0.2];
        let gen = GeneratedModel::for_mechanism(&m).sample(&s, &base).theta;
        let hand = Handwritten::new(m).sample(&s, &base).theta;
        let joints = theta_at(&m, &base, phi);
        let positive = theta_at(&paper(), &base, phi);
        for (who, th) in [("generated", gen), ("handwritten", hand), ("joints", joints)] {
            prop_assert!(th[1] < 0.0, "{who}: θ = {th:?}");
            let tip = [
                bx + l1 * th[0].cos() + l2 * (th[0] + th[1]).cos(),
                by + l1 * th[0].sin() + l2 * (th[0] + th[1]).sin(),
            ];
            prop_assert!(
                (tip[0] - knob[0]).abs() < 1e-12 && (tip[1] - knob[1]).abs() < 1e-12,
                "{who}: the hand at {tip:?}, the knob at {knob:?}"
            );
            prop_assert!((th[1] + positive[1]).abs() < 1e-12, "{who}: {th:?} vs {positive:?}");
        }
        prop_assert!(angle_diff(gen[0], hand[0]).abs() < 1e-12);
        prop_assert!(angle_diff(gen[0], joints[0]).abs() < 1e-12);
    }
}

#[test]
fn theta2_range_on_the_negative_elbow_is_the_mirror_of_the_positive_one() {
    let src = Source::paper();
    let (m, t) = (&on(&src.file.mechanism, ELBOW_NEGATIVE), &src.file.task);
    for b in [[-0.9, -0.9], [-0.6, -0.3], [-1.1, 0.2], [0.1, -0.7]] {
        let neg = theta2_range(m, t, &b);
        let pos = theta2_range(&src.file.mechanism, t, &b);
        assert!(neg[1] <= 0.0 && pos[0] >= 0.0, "{neg:?}, {pos:?} at {b:?}");
        assert_eq!(neg, [-pos[1], -pos[0]], "at {b:?}");
        // Against a dense sweep along the arc: the closed form bounds every
        // sample, and the samples come within their resolution of it (an
        // extreme inside the arc is missed by O(Δφ²), here up to ~2e−9).
        let dense = (0..=20000).map(|k| theta_at(m, &b, t.final_angle * k as f64 / 20000.0)[1]);
        let (mn, mx) = dense.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, c), v| {
            (a.min(v), c.max(v))
        });
        assert!(
            mn >= neg[0] - 1e-12 && mx <= neg[1] + 1e-12,
            "{neg:?} vs {mn}, {mx} at {b:?}"
        );
        assert!(
            mn - neg[0] < 1e-8 && neg[1] - mx < 1e-8,
            "{neg:?} vs {mn}, {mx} at {b:?}"
        );
    }
}

#[test]
fn both_branches_report_their_elbow() {
    for elbow in [ELBOW_POSITIVE, ELBOW_NEGATIVE] {
        let m = on(&paper(), elbow);
        assert_eq!(GeneratedModel::for_mechanism(&m).elbow(), elbow);
        assert_eq!(Handwritten::new(m).elbow(), elbow);
    }
}
