//! The nalgebra baseline against the equations it claims to solve.

use door::dynamics::handwritten::Handwritten;
use door::dynamics::{Kernel, Mechanics};

fn paper() -> Handwritten {
    let p = crate::support::paper();
    Handwritten::new(p.mechanism)
}

const STATES: [([f64; 3], [f64; 2]); 4] = [
    // The knob straight above the base: atan2 at x = 0 (a num-dual NaN once).
    ([1.72e-9, 9.0e-5, 2.356], [-0.5, -0.15]),
    ([0.3, 0.7, -1.1], [-0.9, -0.6]),
    ([1.2, -0.4, 2.0], [-0.5, -0.8]),
    ([0.05, 0.1, 0.3], [-0.7, -0.2]),
];

#[test]
fn equations_of_motion_hold() {
    let h = paper();
    for (s, b) in STATES {
        let r = h.sample(&s, &b);
        let m = h.mass_matrix(&r.theta);
        let bias = h.bias(&r.theta, &r.theta_d);
        let (l1, l2, l3) = (0.5, 0.5, 0.5);
        let (t1, t12) = (r.theta[0], r.theta[0] + r.theta[1]);
        let jac = [
            [-l1 * t1.sin() - l2 * t12.sin(), -l2 * t12.sin()],
            [l1 * t1.cos() + l2 * t12.cos(), l2 * t12.cos()],
        ];
        // Arm rows (13): τ − JᵀF = Mθ̈ + h.
        for i in 0..2 {
            let jtf = jac[0][i] * r.force[0] + jac[1][i] * r.force[1];
            let lhs = r.tau[i] - jtf;
            let rhs = m[i][0] * r.theta_dd[0] + m[i][1] * r.theta_dd[1] + bias[i];
            assert!(
                (lhs - rhs).abs() < 1e-9 * (1.0 + rhs.abs()),
                "{i}: {lhs} vs {rhs}"
            );
        }
        // Door row: torque of F about the hinge drives the door.
        let p = [-l3 * s[0].cos(), -l3 * s[0].sin()];
        let torque = p[0] * r.force[1] - p[1] * r.force[0];
        let want = h.hinge_inertia() * s[2];
        assert!((torque - want).abs() < 1e-9 * (1.0 + want.abs()));
        // The hand is on the knob.
        let hand = [
            b[0] + l1 * t1.cos() + l2 * t12.cos(),
            b[1] + l1 * t1.sin() + l2 * t12.sin(),
        ];
        assert!((hand[0] - p[0]).abs() < 1e-12 && (hand[1] - p[1]).abs() < 1e-12);
    }
}

#[test]
fn dual_derivatives_match_finite_differences() {
    let h = paper();
    for (s, b) in STATES {
        let g = h.sample_grad(&s, &b);
        let x = [s[0], s[1], s[2], b[0], b[1]];
        for j in 0..5 {
            let eps = 1e-6;
            let at = |d: f64| {
                let mut y = x;
                y[j] += d;
                h.sample(&[y[0], y[1], y[2]], &[y[3], y[4]])
            };
            let (p, m) = (at(eps), at(-eps));
            for i in 0..2 {
                let fd = (p.tau[i] - m.tau[i]) / (2.0 * eps);
                let an = g.d_tau[i][j];
                assert!(
                    (fd - an).abs() < 1e-5 * (1.0 + an.abs()),
                    "tau{i}/x{j}: {fd} vs {an}"
                );
                let fd = (p.force[i] - m.force[i]) / (2.0 * eps);
                let an = g.d_force[i][j];
                assert!(
                    (fd - an).abs() < 1e-5 * (1.0 + an.abs()),
                    "F{i}/x{j}: {fd} vs {an}"
                );
            }
        }
        let v = h.sample(&s, &b);
        for (a, b) in g
            .value
            .tau
            .iter()
            .chain(&g.value.force)
            .zip(v.tau.iter().chain(&v.force))
        {
            assert!((a - b).abs() <= 1e-13 * (1.0 + b.abs()), "{a} vs {b}");
        }
    }
}

#[test]
fn minimum_norm_torque_is_along_g() {
    let h = paper();
    for (s, b) in STATES {
        let r = h.sample(&s, &b);
        let g = h.null_vector(&r.theta, s[0]);
        let cross = r.tau[0] * g[1] - r.tau[1] * g[0];
        assert!(cross.abs() < 1e-9 * (1.0 + r.tau[0].abs() + r.tau[1].abs()));
    }
}
