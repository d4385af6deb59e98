//! Sec. VI-B: the approximations (33), (34), (36) converge to (32) as the
//! hand mass grows, and the stretched arm does ever more work than a regular one.

use door::dynamics::handwritten::Handwritten;
use door::dynamics::Mechanics;
use door::singular::energy::{energy_table, stretched_closed_form, EnergySetting};

fn model() -> Handwritten {
    Handwritten::new(crate::support::paper().mechanism)
}

#[test]
fn approximations_converge_to_the_exact_work() {
    let d = model();
    let masses = [1.0, 10.0, 100.0, 1e3, 1e4, 1e5];
    let rows = energy_table(&d, &masses, &EnergySetting::default());
    let rel = |a: f64, b: f64| (a - b).abs() / b.abs();
    for w in rows.windows(2) {
        assert!(
            rel(w[1].regular_w_j1, w[1].regular_exact) < rel(w[0].regular_w_j1, w[0].regular_exact)
        );
        assert!(
            rel(w[1].stretched_w_j2, w[1].stretched_exact)
                < rel(w[0].stretched_w_j2, w[0].stretched_exact)
        );
        assert!(
            w[1].ratio > w[0].ratio,
            "W_J2/W_J1 must grow with the hand mass"
        );
    }
    let last = rows.last().unwrap();
    assert!(rel(last.regular_w_j1, last.regular_exact) < 1e-3);
    assert!(rel(last.stretched_w_j2, last.stretched_exact) < 1e-3);
    assert!(rel(last.stretched_approx, last.stretched_exact) < 1e-3);
}

#[test]
fn closed_form_34_is_the_exact_work_at_the_stretched_arm() {
    let d = model();
    let set = EnergySetting::default();
    for mh in [0.5, 7.0, 300.0] {
        let tau = [0.3, -0.8];
        let rows = energy_table(
            &d,
            &[mh],
            &EnergySetting {
                torque_norm: 1.0,
                ..set
            },
        );
        let c = [0.5, -1.0];
        let cn: f64 = c[0] * c[0] + c[1] * c[1];
        let along_c = [c[0] / cn.sqrt(), c[1] / cn.sqrt()];
        let exact_c = stretched_closed_form(&d, mh, along_c, set.dt);
        assert!((exact_c - rows[0].stretched_exact).abs() < 1e-12 * exact_c);
        // Any direction: (34) agrees with (32) computed directly here.
        let m = d.mass_matrix(&[0.0, 0.0]);
        let a = nalgebra::Matrix2::new(m[0][0], m[0][1], m[1][0], m[1][1])
            + nalgebra::Matrix2::new(1.0, 0.5, 0.5, 0.25) * mh; // JᵀJ at θ = 0
        let t = nalgebra::Vector2::from(tau);
        let direct = 0.5 * set.dt * set.dt * t.dot(&(a.try_inverse().unwrap() * t));
        let w = stretched_closed_form(&d, mh, tau, set.dt);
        assert!((w - direct).abs() < 1e-12 * direct, "{w} vs {direct}");
    }
}
