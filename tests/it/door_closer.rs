//! The door closer and the hinge friction (the real-doors issue): the
//! generated door row K₃ against its definition and the hand-written one,
//! the kernel's partials against finite differences with the closer on,
//! and the work–energy balance of a rest-to-rest motion, an independent
//! check of the whole derivation.

use door::dynamics::generated::GeneratedModel;
use door::dynamics::handwritten::Handwritten;
use door::dynamics::{Kernel, Mechanics};
use door::motion::quadrature::Rule;
use door::motion::{RestEnds, SplineKind, SplineMap, Subspace};
use door::params::Mechanism;
use proptest::prelude::*;

/// The paper's arm and door with a closer and hinge friction.
fn with_closer(preload: f64, stiffness: f64, damping: f64, viscous: f64, dry: f64) -> Mechanism {
    Mechanism {
        closer_preload: preload,
        closer_stiffness: stiffness,
        closer_damping: damping,
        friction_viscous: viscous,
        friction_coulomb: dry,
        friction_smoothing: 0.05,
        ..door::params::Source::paper().file.mechanism
    }
}

#[test]
fn the_door_row_is_inertia_spring_damping_and_dry_friction() {
    let m = with_closer(20.0, 4.0, 3.0, 0.5, 1.5);
    let gen = GeneratedModel::for_mechanism(&m);
    let hand = Handwritten::new(m);
    assert!(gen.name().contains("generic"), "{}", gen.name());
    for s in [[0.3, 0.8, -1.2], [1.2, -0.2, 0.4], [0.0, 0.0, 0.0]] {
        let want =
            m.hinge_inertia() * s[2] + 20.0 + 4.0 * s[0] + 3.5 * s[1] + 1.5 * (s[1] / 0.05).tanh();
        for got in [gen.door_load(&s), hand.door_load(&s)] {
            assert!(
                (got - want).abs() <= 1e-13 * want.abs().max(1.0),
                "{got} vs {want}"
            );
        }
    }
}

/// A usable base and a door state there, from θ (as the other tests do).
fn base_for(m: &Mechanism, theta: [f64; 2], phi: f64) -> [f64; 2] {
    let knob = [-m.l3 * phi.cos(), -m.l3 * phi.sin()];
    let (a, b) = (theta[0], theta[0] + theta[1]);
    [
        knob[0] - m.l1 * a.cos() - m.l2 * b.cos(),
        knob[1] - m.l1 * a.sin() - m.l2 * b.sin(),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    #[test]
    fn kernel_partials_with_a_closer_match_finite_differences(
        (p, pd, pdd) in (-0.2f64..1.7, -2.0f64..2.0, -4.0f64..4.0),
        (t1, t2) in (-3.0f64..3.0, 0.4f64..2.7),
        closer in (0.0f64..40.0, 0.0f64..10.0, 0.0f64..8.0, 0.0f64..2.0, 0.0f64..3.0),
    ) {
        let m = with_closer(closer.0, closer.1, closer.2, closer.3, closer.4);
        let g = GeneratedModel::for_mechanism(&m);
        let b = base_for(&m, [t1, t2], p);
        let x = [p, pd, pdd, b[0], b[1]];
        let k = g.model().kernel_grad(&x);
        let at = |x: [f64; 5]| g.model().torque_force(&x);
        // Fourth-order central differences (Richardson): with a strong
        // closer the torques are tens of N m and their third derivatives
        // large, so the second-order rule's truncation error alone reached
        // 3e-5 relative at a CI seed's case.
        for j in 0..5 {
            let h = 1e-4 * x[j].abs().max(1.0);
            let shifted = |k: f64| {
                let mut v = x;
                v[j] += k * h;
                at(v)
            };
            let (p1, m1, p2, m2) = (shifted(1.0), shifted(-1.0), shifted(2.0), shifted(-2.0));
            let d4 = |f: &dyn Fn(&generated::TorqueForce<f64>) -> f64| {
                (8.0 * (f(&p1) - f(&m1)) - (f(&p2) - f(&m2))) / (12.0 * h)
            };
            for i in 0..2 {
                for (what, exact, fd) in [
                    ("τ", k.d_tau[i][j], d4(&|o| o.tau[i])),
                    ("F", k.d_force[i][j], d4(&|o| o.force[i])),
                ] {
                    let scale = exact.abs().max(1.0);
                    prop_assert!(
                        (exact - fd).abs() <= 1e-5 * scale,
                        "∂{what}{i}/∂x{j}: {exact} vs {fd} at {x:?}"
                    );
                }
            }
        }
    }

    /// ∫ τᵀθ̇ dt over a rest-to-rest motion equals the closer's ΔV plus the
    /// energy the damping and friction dissipate (no kinetic energy is left).
    #[test]
    fn the_arms_work_pays_the_spring_and_the_losses(
        closer in (0.0f64..40.0, 0.0f64..10.0, 0.0f64..8.0, 0.0f64..2.0, 0.0f64..3.0),
        base in (-0.75f64..-0.55, -0.8f64..-0.6),
        wiggle in prop::collection::vec(-0.05f64..0.05, 11),
    ) {
        let m = with_closer(closer.0, closer.1, closer.2, closer.3, closer.4);
        let task = door::params::Source::paper().file.task;
        let g = GeneratedModel::for_mechanism(&m);
        let map = SplineMap::new(&task);
        let sub = Subspace::new(&map, SplineKind::Quintic, RestEnds::NONE).unwrap();
        // The single cubic, bent a little: still rest to rest, by (1).
        let mut y = sub.project(&map.scale(&map.initial_phi()));
        for (v, w) in y.iter_mut().zip(&wiggle) {
            *v += w * 0.2;
        }
        let traj = SplineMap::trajectory(&map, &map.unscale(&sub.phi_hat(&y)));
        let rule = Rule::uniform(task.duration, task.segments, 60);
        let b = [base.0, base.1];
        let (mut work, mut lost, mut scale) = (0.0, 0.0, 0.0);
        for (t, w) in rule.t.iter().zip(&rule.w) {
            let e = traj.eval(*t);
            let s = g.sample(&[e[0], e[1], e[2]], &b);
            let power = s.tau[0] * s.theta_d[0] + s.tau[1] * s.theta_d[1];
            work += w * power;
            scale += w * power.abs();
            let damping = (m.closer_damping + m.friction_viscous) * e[1] * e[1];
            let dry = m.friction_coulomb * (e[1] / m.friction_smoothing).tanh() * e[1];
            lost += w * (damping + dry);
        }
        let phi_t = task.final_angle;
        let spring = m.closer_preload * phi_t + 0.5 * m.closer_stiffness * phi_t * phi_t;
        let balance = work - spring - lost;
        prop_assert!(
            balance.abs() <= 1e-9 * (scale + spring + lost),
            "work {work}, ΔV {spring}, dissipated {lost}: off by {balance:e}"
        );
    }
}

#[test]
fn the_stretched_arm_holds_the_closer_at_s_with_no_torque() {
    // At S the arm is stretched at both ends: a force along it costs no
    // torque, and the door's row needs F·n⊥ = K₃/l3. The static hold is
    // that force, along the arm, with τ = 0; a free door needs none.
    use door::singular::report::singular_report;
    let src = door::params::Source::paper();
    let free = singular_report(
        &Handwritten::new(src.file.mechanism),
        &src.file.mechanism,
        &src.file.task,
    );
    assert!(free.holds.is_empty());
    let m = with_closer(13.0, 4.0, 1.0, 0.05, 0.3);
    let r = singular_report(&Handwritten::new(m), &m, &src.file.task);
    assert_eq!(r.holds.len(), 2);
    let s = r.location.unwrap();
    for h in &r.holds {
        let k3 = 13.0 + 4.0 * h.phi;
        assert!((h.door_load - k3).abs() < 1e-12);
        let knob = [-m.l3 * h.phi.cos(), -m.l3 * h.phi.sin()];
        let arm = [knob[0] - s[0], knob[1] - s[1]];
        let len = arm[0].hypot(arm[1]);
        // Along the arm, of the size the door's row asks for.
        let cross = (h.force[0] * arm[1] - h.force[1] * arm[0]) / len;
        assert!(cross.abs() < 1e-9, "{h:?}");
        let normal = [h.phi.sin(), -h.phi.cos()];
        let across = h.force[0] * normal[0] + h.force[1] * normal[1];
        assert!((across.abs() - k3 / m.l3).abs() < 1e-9, "{h:?}");
        assert!(h.tau.iter().all(|t| t.abs() < 1e-9), "{h:?}");
    }
}
