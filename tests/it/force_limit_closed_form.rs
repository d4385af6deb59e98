//! The closed-form force limit (Sec. VII) against its definition.

use std::path::Path;

use door::dynamics::Dynamics;
use door::force_limit::{limit, LimitModel};
use door::handwritten::Handwritten;

fn setup() -> (Handwritten, LimitModel) {
    let h = Handwritten::new(
        codegen::params::load(Path::new("params/paper.toml"))
            .unwrap()
            .mechanism,
    );
    let lm = LimitModel {
        lengths: h.lengths(),
        hinge_inertia: h.hinge_inertia(),
    };
    (h, lm)
}

const STATES: [([f64; 3], [f64; 2]); 3] = [
    ([0.3, 0.7, -1.1], [-0.9, -0.6]),
    ([1.2, -0.4, 2.0], [-0.5, -0.8]),
    ([0.05, 0.1, 0.3], [-0.7, -0.2]),
];

fn norm(v: [f64; 2]) -> f64 {
    v[0].hypot(v[1])
}

#[test]
fn a_loose_limit_changes_nothing() {
    let (h, lm) = setup();
    for (s, b) in STATES {
        let g = h.sample_grad(&s, &b);
        let l = limit(&lm, &s, &g, 1e9);
        assert_eq!(l.grad, g);
    }
}

#[test]
fn a_tight_limit_holds_and_is_optimal_on_the_line() {
    let (h, lm) = setup();
    for (s, b) in STATES {
        let g = h.sample_grad(&s, &b);
        let unc = norm(g.value.force);
        let f0 = lm.hinge_inertia * s[2].abs() / 0.5;
        let fmax = 0.5 * (unc + f0);
        let l = limit(&lm, &s, &g, fmax);
        assert!(l.excess < 0.0);
        let f = l.grad.value.force;
        assert!(
            (norm(f) - fmax).abs() < 1e-9 * fmax,
            "{} vs {fmax}",
            norm(f)
        );
        // The door still gets its torque about the hinge.
        let p = [-0.5 * s[0].cos(), -0.5 * s[0].sin()];
        let torque = p[0] * f[1] - p[1] * f[0];
        assert!((torque - lm.hinge_inertia * s[2]).abs() < 1e-9 * (1.0 + torque.abs()));
        // Never below the unconstrained torque; every other force on the line
        // within the limit gives a larger torque.
        let tn = norm(l.grad.value.tau);
        assert!(tn >= norm(g.value.tau) - 1e-12);
        let n = [s[0].cos(), s[0].sin()];
        let half = (fmax * fmax - f0 * f0).sqrt();
        let s_now = f[0] * n[0] + f[1] * n[1];
        let th = g.value.theta;
        let (l1, l2) = (0.5, 0.5);
        let (t1, t12) = (th[0], th[0] + th[1]);
        let jac = [
            [-l1 * t1.sin() - l2 * t12.sin(), -l2 * t12.sin()],
            [l1 * t1.cos() + l2 * t12.cos(), l2 * t12.cos()],
        ];
        for k in 0..=20 {
            let sk = -half + 2.0 * half * k as f64 / 20.0;
            let df = [(sk - s_now) * n[0], (sk - s_now) * n[1]];
            let tau = [
                l.grad.value.tau[0] + jac[0][0] * df[0] + jac[1][0] * df[1],
                l.grad.value.tau[1] + jac[0][1] * df[0] + jac[1][1] * df[1],
            ];
            assert!(norm(tau) >= tn - 1e-9 * tn);
        }
    }
}

#[test]
fn limited_partials_match_finite_differences() {
    let (h, lm) = setup();
    for (s, b) in STATES {
        let g = h.sample_grad(&s, &b);
        let fmax = 0.5 * (norm(g.value.force) + lm.hinge_inertia * s[2].abs() / 0.5);
        let l = limit(&lm, &s, &g, fmax);
        let x = [s[0], s[1], s[2], b[0], b[1]];
        for j in 0..5 {
            let eps = 1e-6;
            let at = |d: f64| {
                let mut y = x;
                y[j] += d;
                let (sy, by) = ([y[0], y[1], y[2]], [y[3], y[4]]);
                limit(&lm, &sy, &h.sample_grad(&sy, &by), fmax).grad.value
            };
            let (p, m) = (at(eps), at(-eps));
            for i in 0..2 {
                let fd = (p.tau[i] - m.tau[i]) / (2.0 * eps);
                let an = l.grad.d_tau[i][j];
                assert!(
                    (fd - an).abs() < 1e-5 * (1.0 + an.abs()),
                    "tau{i}/x{j}: {fd} vs {an}"
                );
                let fd = (p.force[i] - m.force[i]) / (2.0 * eps);
                let an = l.grad.d_force[i][j];
                assert!(
                    (fd - an).abs() < 1e-5 * (1.0 + an.abs()),
                    "F{i}/x{j}: {fd} vs {an}"
                );
            }
        }
    }
}
