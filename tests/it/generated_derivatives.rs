//! Every generated derivative against central finite differences of the
//! generated functions themselves: the kernel's partials, θ̇ and θ̈ as time
//! derivatives of θ (both on either elbow branch), J, ∂J/∂θ, J̇θ̇, E, and h
//! from M by Lagrange's equations.

use generated::paper;
use proptest::prelude::*;

const P: paper::Params = paper::Params { arm_elbow: 1.0 };
/// The same folded module on the mirrored elbow, θ2 ≤ 0.
const NEGATIVE: paper::Params = paper::Params { arm_elbow: -1.0 };

/// The kernel's outputs in order [θ, θ̇, θ̈, τ, F], for differencing.
fn flat(k: &generated::Kernel<f64>) -> [f64; 10] {
    let parts = [k.theta, k.theta_d, k.theta_dd, k.tau, k.force];
    std::array::from_fn(|i| parts[i / 2][i % 2])
}

/// Central difference of `f` at `x` along coordinate `j`, with one
/// Richardson step (steps h and h/2), so the error is O(h⁴).
fn central<const N: usize, const M: usize>(
    f: impl Fn(&[f64; N]) -> [f64; M],
    x: &[f64; N],
    j: usize,
    h: f64,
) -> [f64; M] {
    let d = |h: f64| -> [f64; M] {
        let (mut up, mut down) = (*x, *x);
        up[j] += h;
        down[j] -= h;
        let (a, b) = (f(&up), f(&down));
        std::array::from_fn(|i| (a[i] - b[i]) / (2.0 * h))
    };
    let (coarse, fine) = (d(h), d(0.5 * h));
    std::array::from_fn(|i| (4.0 * fine[i] - coarse[i]) / 3.0)
}

fn assert_close(what: &str, exact: f64, fd: f64, scale: f64) {
    // Extrapolated differences with h = 1e−4 are good to about 1e−9 relative.
    let tol = 1e-7 * scale.max(exact.abs()).max(1e-3);
    assert!(
        (exact - fd).abs() <= tol,
        "{what}: exact {exact} vs fd {fd} (tol {tol:e})"
    );
}

/// A reachable kernel input for the paper's arm, from θ and φ (on either
/// branch: the arm's geometry does not depend on it).
fn input(theta: [f64; 2], s: [f64; 3]) -> [f64; 5] {
    let l = paper::lengths(&P);
    let knob = paper::knob(&P, s[0]);
    let (a, b) = (theta[0], theta[0] + theta[1]);
    [
        s[0],
        s[1],
        s[2],
        knob[0] - l[0] * a.cos() - l[1] * b.cos(),
        knob[1] - l[0] * a.sin() - l[1] * b.sin(),
    ]
}

/// θ with θ2 of the sign `elbow`, and a door state.
fn state_on(elbow: f64) -> impl Strategy<Value = ([f64; 2], [f64; 3])> {
    (
        -3.0f64..3.0,
        0.3f64..2.8,
        -0.2f64..1.8,
        -2.0f64..2.0,
        -4.0f64..4.0,
    )
        .prop_map(move |(t1, t2, p, pd, pdd)| ([t1, elbow * t2], [p, pd, pdd]))
}

fn state() -> impl Strategy<Value = ([f64; 2], [f64; 3])> {
    state_on(1.0)
}

/// The kernel's partials against differences of the kernel, at `p`'s branch.
fn kernel_partials(p: &paper::Params, theta: [f64; 2], s: [f64; 3]) -> Result<(), TestCaseError> {
    let x = input(theta, s);
    let grad = paper::kernel_grad(p, &x);
    let state = paper::kernel_grad_state(p, &x);
    let value = paper::kernel(p, &x);
    // The branch asked for, at the θ the base was built from.
    prop_assert!(
        (value.theta[1] - theta[1]).abs() < 1e-9,
        "{:?} vs {theta:?}",
        value.theta
    );
    // The three entry points agree exactly on what they share.
    prop_assert_eq!(grad.value, value);
    prop_assert_eq!(state.value, value);
    let rows = [
        grad.d_tau[0],
        grad.d_tau[1],
        grad.d_force[0],
        grad.d_force[1],
    ];
    let state_rows = [
        state.d_tau[0],
        state.d_tau[1],
        state.d_force[0],
        state.d_force[1],
    ];
    // The kernel's higher derivatives grow as the elbow straightens (like
    // 1/sin θ2), so the step shrinks with sin θ2 to keep the same accuracy.
    let h = 1e-4 * theta[1].sin().abs().min(1.0);
    for i in 0..4 {
        let row = &rows[i];
        let scale = row.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        for j in 0..5 {
            let fd = central(|x| flat(&paper::kernel(p, x)), &x, j, h)[6 + i];
            assert_close(&format!("∂out{i}/∂x{j}"), row[j], fd, scale);
            if j < 3 {
                prop_assert_eq!(state_rows[i][j], row[j]);
            }
        }
    }
    Ok(())
}

/// θ̇ and θ̈ against differences of θ along φ(t), at `p`'s branch.
fn joint_rates(p: &paper::Params, theta: [f64; 2], s: [f64; 3]) {
    // Along φ(t) = φ + φ̇ t + ½ φ̈ t², θ(t) from the kernel.
    let x = input(theta, s);
    let at = |t: f64| {
        let mut y = x;
        y[0] = s[0] + s[1] * t + 0.5 * s[2] * t * t;
        y[1] = s[1] + s[2] * t;
        flat(&paper::kernel(p, &y))
    };
    let mid = at(0.0);
    let fd = central(|t: &[f64; 1]| at(t[0]), &[0.0], 0, 1e-4);
    for j in 0..2 {
        assert_close("θ̇", mid[2 + j], fd[j], mid[2].abs().max(mid[3].abs()));
        assert_close("θ̈", mid[4 + j], fd[2 + j], mid[4].abs().max(mid[5].abs()));
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    #[test]
    fn kernel_partials_match_finite_differences((theta, s) in state()) {
        kernel_partials(&P, theta, s)?;
    }

    #[test]
    fn kernel_partials_match_finite_differences_on_the_negative_elbow(
        (theta, s) in state_on(-1.0),
    ) {
        kernel_partials(&NEGATIVE, theta, s)?;
    }

    #[test]
    fn joint_rates_are_time_derivatives_of_the_joint_angles((theta, s) in state()) {
        joint_rates(&P, theta, s);
    }

    #[test]
    fn joint_rates_are_time_derivatives_on_the_negative_elbow((theta, s) in state_on(-1.0)) {
        joint_rates(&NEGATIVE, theta, s);
    }

    #[test]
    fn kinematic_derivatives_match_finite_differences(
        (theta, s) in state(),
        td in prop::array::uniform2(-2.0f64..2.0),
    ) {
        let base = [0.1, -0.2];
        let j = paper::jacobian(&P, &theta);
        let dj = paper::jacobian_partials(&P, &theta);
        for k in 0..2 {
            let fd = central(|t| paper::forward_kinematics(&P, t, &base), &theta, k, 1e-4);
            for i in 0..2 {
                assert_close("J", j[i][k], fd[i], 1.0);
            }
            let fd = central(|t| {
                let m = paper::jacobian(&P, t);
                [m[0][0], m[0][1], m[1][0], m[1][1]]
            }, &theta, k, 1e-4);
            for i in 0..2 {
                for c in 0..2 {
                    assert_close("∂J/∂θ", dj[k][i][c], fd[2 * i + c], 1.0);
                }
            }
        }
        // J̇θ̇ = d/dε J(θ + ε θ̇) θ̇.
        let along = |e: &[f64; 1]| {
            let m = paper::jacobian(&P, &[theta[0] + e[0] * td[0], theta[1] + e[0] * td[1]]);
            [m[0][0] * td[0] + m[0][1] * td[1], m[1][0] * td[0] + m[1][1] * td[1]]
        };
        let fd = central(along, &[0.0], 0, 1e-4);
        let jd = paper::jacobian_dot_theta_dot(&P, &theta, &td);
        for i in 0..2 {
            assert_close("J̇θ̇", jd[i], fd[i], 1.0);
        }
        // E: rows ∂Ψ/∂θ1, ∂Ψ/∂θ2, ∂Ψ/∂φ.
        let e = paper::constraint_matrix(&P, &theta, s[0]);
        let psi = |v: &[f64; 3]| paper::constraint(&P, &[v[0], v[1]], v[2], &base);
        let v = [theta[0], theta[1], s[0]];
        for (r, row) in e.iter().enumerate() {
            let fd = central(psi, &v, r, 1e-4);
            for c in 0..2 {
                assert_close("E", row[c], fd[c], 1.0);
            }
        }
    }

    #[test]
    fn bias_follows_from_the_mass_matrix_by_lagrange(
        (theta, _s) in state(),
        td in prop::array::uniform2(-2.0f64..2.0),
    ) {
        // h = Ṁθ̇ − ∂E_a/∂θ with E_a = ½ θ̇ᵀ M(θ) θ̇, all by differences of M.
        let m = |t: &[f64; 2]| paper::mass_matrix(&P, t);
        let energy = |t: &[f64; 2]| {
            let mm = m(t);
            0.5 * (0..2).flat_map(|i| (0..2).map(move |j| (i, j)))
                .map(|(i, j)| td[i] * mm[i][j] * td[j])
                .sum::<f64>()
        };
        let h = 1e-4;
        let up = m(&[theta[0] + h * td[0], theta[1] + h * td[1]]);
        let down = m(&[theta[0] - h * td[0], theta[1] - h * td[1]]);
        let bias = paper::bias(&P, &theta, &td);
        for i in 0..2 {
            let mdot_td: f64 = (0..2).map(|j| (up[i][j] - down[i][j]) / (2.0 * h) * td[j]).sum();
            let de = central(|t| [energy(t)], &theta, i, h)[0];
            assert_close("h", bias[i], mdot_td - de, 1.0);
        }
    }
}
