//! The closed-form force limit (Sec. VII) against its definition.

use door::dynamics::force_limit::ForceLimit;
use door::dynamics::handwritten::Handwritten;
use door::dynamics::{Kernel, SampleGrad};

/// The model's numbers: what `ForceLimit::new` takes besides F_max.
struct LimitModel {
    lengths: [f64; 3],
    hinge_inertia: f64,
}

fn setup() -> (Handwritten, LimitModel) {
    let h = Handwritten::new(crate::support::paper().mechanism);
    let lm = LimitModel {
        lengths: h.lengths(),
        hinge_inertia: h.hinge_inertia(),
    };
    (h, lm)
}

/// The limited sample with all partials at state s and base b.
fn limit(
    h: &Handwritten,
    lm: &LimitModel,
    s: &[f64; 3],
    b: &[f64; 2],
    fmax: f64,
) -> (SampleGrad, f64) {
    let fl = ForceLimit::new(fmax, lm.lengths, lm.hinge_inertia);
    let free = h.sample_grad(s, b);
    let l = fl.apply(&h.limit_terms(s, b));
    let (force, d_force) = fl.force(s[0], &free, &l);
    let mut out = free;
    out.value.tau = l.tau;
    out.value.force = force;
    out.d_tau = l.d_tau;
    out.d_force = d_force;
    (out, l.excess)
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
        let (l, _) = limit(&h, &lm, &s, &b, 1e9);
        assert_eq!(l, g);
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
        let (l, excess) = limit(&h, &lm, &s, &b, fmax);
        assert!(excess < 0.0);
        let f = l.value.force;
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
        let tn = norm(l.value.tau);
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
                l.value.tau[0] + jac[0][0] * df[0] + jac[1][0] * df[1],
                l.value.tau[1] + jac[0][1] * df[0] + jac[1][1] * df[1],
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
        let (l, _) = limit(&h, &lm, &s, &b, fmax);
        let x = [s[0], s[1], s[2], b[0], b[1]];
        for j in 0..5 {
            let eps = 1e-6;
            let at = |d: f64| {
                let mut y = x;
                y[j] += d;
                let (sy, by) = ([y[0], y[1], y[2]], [y[3], y[4]]);
                limit(&h, &lm, &sy, &by, fmax).0.value
            };
            let (p, m) = (at(eps), at(-eps));
            for i in 0..2 {
                let fd = (p.tau[i] - m.tau[i]) / (2.0 * eps);
                let an = l.d_tau[i][j];
                assert!(
                    (fd - an).abs() < 1e-5 * (1.0 + an.abs()),
                    "tau{i}/x{j}: {fd} vs {an}"
                );
                let fd = (p.force[i] - m.force[i]) / (2.0 * eps);
                let an = l.d_force[i][j];
                assert!(
                    (fd - an).abs() < 1e-5 * (1.0 + an.abs()),
                    "F{i}/x{j}: {fd} vs {an}"
                );
            }
        }
    }
}
