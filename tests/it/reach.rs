//! Moved from the unit tests of src/dynamics/reach.rs.

use std::f64::consts::PI;

use door::dynamics::reach::{Limit, Reach, Reachability, Where};
use door::params::{Mechanism, Task};

fn paper() -> Reachability {
    let m = Mechanism {
        l1: 0.5,
        l2: 0.5,
        m1: 6.19,
        m2: 1.55,
        c1: 0.25,
        c2: 0.25,
        i1: 0.129,
        i2: 0.0323,
        l3: 0.5,
        door_mass: 32.1,
        door_com: 0.25,
        door_inertia: 2.51,
        ..door::params::Source::paper().file.mechanism
    };
    let task = Task {
        duration: 2.0,
        final_angle: std::f64::consts::FRAC_PI_2,
        segments: 4,
    };
    Reachability::new(&m, &task)
}

#[test]
fn singular_location_matches_the_paper() {
    let r = paper();
    let s = r.singular_location().unwrap();
    // Exact value: −1/4 − √(7/8)/√2 on both axes.
    let want = -0.25 - (7.0f64 / 8.0).sqrt() / 2f64.sqrt();
    assert!((s[0] - want).abs() < 1e-15 && (s[1] - want).abs() < 1e-15);
    assert!((s[0] + 0.9114).abs() < 1e-4);
    assert!((r.distance(&s, 0.0) - 1.0).abs() < 1e-15);
    assert!((r.distance(&s, std::f64::consts::FRAC_PI_2) - 1.0).abs() < 1e-15);
    match r.check(&s) {
        Reach::Singular { at } => {
            assert_eq!(
                at,
                vec![
                    (Where::Start, Limit::Stretched),
                    (Where::End, Limit::Stretched)
                ]
            )
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn ends_reachable_but_middle_not() {
    let r = paper();
    // A base in the first quadrant: the farthest knob point is mid-arc.
    // At b = (0.3, 0.3) the ends are at distance √(0.8² + 0.3²) = 0.854,
    // but the point at φ = π/4 is at 0.5 + 0.424 = 0.924 — choose a
    // base slightly farther out so only the middle leaves the reach.
    let b = [0.36, 0.36];
    assert!(r.distance(&b, 0.0) < 1.0);
    assert!(r.distance(&b, std::f64::consts::FRAC_PI_2) < 1.0);
    assert!(r.distance(&b, std::f64::consts::FRAC_PI_4) > 1.0);
    assert!(matches!(
        r.check(&b),
        Reach::Unreachable {
            limit: Limit::Stretched,
            ..
        }
    ));
}

#[test]
fn usable_far_from_limits_and_window_contains_arc() {
    let r = paper();
    let b = [-0.6, -0.7];
    let Reach::Usable {
        margins,
        min_margin,
        interior,
    } = r.check(&b)
    else {
        panic!()
    };
    assert!(min_margin > 0.01 && margins[0] >= min_margin && margins[1] >= min_margin);
    // The nearest knob point is mid-arc, at |ρ − l3|.
    assert!((interior - (0.6f64.hypot(0.7) - 0.5)).abs() < 1e-12);
    let (lo, hi) = r.phi_window(&b);
    assert!(lo < 0.0 && hi > std::f64::consts::FRAC_PI_2);
    // At the window's edges the knob is exactly at the reach limit.
    for phi in [lo, hi] {
        if phi > -PI && phi < std::f64::consts::FRAC_PI_2 + PI {
            assert!(r.margin(r.distance(&b, phi)).abs() < 1e-12, "{phi}");
        }
    }
}

#[test]
fn base_on_the_arc_is_folded_mid_motion() {
    let r = paper();
    let b = [-0.3, -0.4];
    match r.check(&b) {
        Reach::Singular { at } => assert!(at.contains(&(Where::Interior, Limit::Folded))),
        other => panic!("{other:?}"),
    }
}

#[test]
fn beyond_s_is_unreachable() {
    let r = paper();
    let s = r.singular_location().unwrap();
    assert!(matches!(
        r.check(&[s[0] - 1e-6, s[1] - 1e-6]),
        Reach::Unreachable { .. }
    ));
    assert!(matches!(
        r.check(&[s[0] + 1e-6, s[1] + 1e-6]),
        Reach::Usable { .. }
    ));
}
