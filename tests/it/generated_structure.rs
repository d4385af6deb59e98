//! Structural properties of the generated model: gᵀE = 0 (also where the
//! arm is stretched or folded), M symmetric positive definite, and (21)
//! against an independent fourth derivative of f2(θ(t)) for polynomial
//! θ(t), computed with truncated Taylor series written here.

use generated::{generic, paper, Model};
use proptest::prelude::*;

const P: paper::Params = paper::Params { arm_elbow: 1.0 };

fn g_dot_e(g: [f64; 3], e: [[f64; 2]; 3]) -> [f64; 2] {
    [0, 1].map(|c| (0..3).map(|r| g[r] * e[r][c]).sum())
}

fn assert_null(theta: [f64; 2], phi: f64) {
    let g = paper::null_vector(&P, &theta, phi);
    let e = paper::constraint_matrix(&P, &theta, phi);
    let scale = g.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    for v in g_dot_e(g, e) {
        assert!(
            v.abs() <= 1e-15 * scale.max(1.0),
            "gᵀE = {v} at θ = {theta:?}, φ = {phi}"
        );
    }
    // E has rank 2, so g ≠ 0, unless every column of Eᵀ is parallel: with
    // the arm stretched or folded, when the arm lies along the door.
    let aligned = theta[1].sin().abs() < 1e-12 && (theta[0] - phi).sin().abs() < 1e-9;
    assert!(
        aligned || scale > 1e-12,
        "g = {g:?} at θ = {theta:?}, φ = {phi}"
    );
    // g3 = det J.
    let j = paper::jacobian(&P, &theta);
    let det = j[0][0] * j[1][1] - j[0][1] * j[1][0];
    assert!((g[2] - det).abs() <= 1e-15, "g3 {} vs det J {det}", g[2]);
}

#[test]
fn null_vector_at_the_singular_configurations() {
    for theta2 in [0.0, std::f64::consts::PI] {
        for k in 0..24 {
            let theta1 = -3.0 + 0.25 * f64::from(k);
            for phi in [0.0, 0.4, std::f64::consts::FRAC_PI_2] {
                assert_null([theta1, theta2], phi);
                let g = paper::null_vector(&P, &[theta1, theta2], phi);
                assert!(g[2].abs() <= 1e-16, "det J = {} at θ2 = {theta2}", g[2]);
            }
        }
    }
}

/// A truncated Taylor series Σ c_k t^k, k = 0..=4.
#[derive(Clone, Copy)]
struct Series([f64; 5]);

impl Series {
    fn add(self, o: Series) -> Series {
        Series(std::array::from_fn(|k| self.0[k] + o.0[k]))
    }

    fn scale(self, k: f64) -> Series {
        Series(self.0.map(|c| k * c))
    }

    /// (sin x, cos x) by the recurrences s' = c x', c' = −s x'.
    fn sin_cos(self) -> (Series, Series) {
        let x = self.0;
        let mut s = [x[0].sin(), 0.0, 0.0, 0.0, 0.0];
        let mut c = [x[0].cos(), 0.0, 0.0, 0.0, 0.0];
        for n in 1..5 {
            // n s_n = Σ_{k=1..n} k x_k c_{n−k}, likewise for c.
            let (mut sn, mut cn) = (0.0, 0.0);
            for k in 1..=n {
                sn += k as f64 * x[k] * c[n - k];
                cn -= k as f64 * x[k] * s[n - k];
            }
            s[n] = sn / n as f64;
            c[n] = cn / n as f64;
        }
        (Series(s), Series(c))
    }
}

/// θ(t) = Σ θ⁽ᵏ⁾ tᵏ/k!, so its derivatives at 0 are exactly `d`.
fn taylor(d: &[[f64; 2]; 5], j: usize) -> Series {
    Series([
        d[0][j],
        d[1][j],
        d[2][j] / 2.0,
        d[3][j] / 6.0,
        d[4][j] / 24.0,
    ])
}

fn fourth_derivative_of_hand(l: [f64; 3], d: &[[f64; 2]; 5]) -> [f64; 2] {
    let a = taylor(d, 0);
    let b = a.add(taylor(d, 1));
    let (sa, ca) = a.sin_cos();
    let (sb, cb) = b.sin_cos();
    let x = ca.scale(l[0]).add(cb.scale(l[1]));
    let y = sa.scale(l[0]).add(sb.scale(l[1]));
    // p⁽⁴⁾(0) = 4! · [t⁴].
    [24.0 * x.0[4], 24.0 * y.0[4]]
}

fn derivs() -> impl Strategy<Value = [[f64; 2]; 5]> {
    prop::array::uniform5(prop::array::uniform2(-2.0f64..2.0)).prop_map(|mut d| {
        d[0] = [d[0][0] * 1.5, d[0][1] * 1.5];
        d
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(1000))]

    #[test]
    fn null_vector_annihilates_e(t1 in -3.2f64..3.2, t2 in 0.0f64..3.2, phi in -0.3f64..1.9) {
        assert_null([t1, t2], phi);
    }

    #[test]
    fn mass_matrix_is_symmetric_positive_definite(
        t1 in -3.2f64..3.2,
        t2 in -3.2f64..3.2,
        values in prop::array::uniform12(0.01f64..5.0),
    ) {
        let mut models = vec![Model::select(&paper_values())];
        // Any valid mechanism: centres of mass inside their links (the
        // door's closer and friction do not enter M).
        let mut v = paper_values();
        v[..12].copy_from_slice(&values);
        v[4] = v[4].min(v[0]);
        v[5] = v[5].min(v[1]);
        v[10] = v[10].min(v[8]);
        models.push(Model::generic(&v));
        for model in models {
            let m = model.mass_matrix(&[t1, t2]);
            prop_assert_eq!(m[0][1], m[1][0]);
            prop_assert!(m[0][0] > 0.0);
            prop_assert!(m[0][0] * m[1][1] - m[0][1] * m[1][0] > 0.0);
        }
    }

    #[test]
    fn fourth_derivative_terms_sum_to_the_fourth_derivative(d in derivs()) {
        let l = paper::lengths(&P);
        let want = fourth_derivative_of_hand(l, &d);
        let t = paper::fourth_derivative_terms(&P, &d);
        let t = [t.j_theta4, t.jacobian_rate, t.r_theta_d];
        let scale = want.iter().chain(t.iter().flatten()).fold(1.0f64, |m, x| m.max(x.abs()));
        for i in 0..2 {
            let got = t[0][i] + t[1][i] + t[2][i];
            prop_assert!((got - want[i]).abs() <= 1e-13 * scale, "p⁽⁴⁾_{}: {} vs {}", i, got, want[i]);
        }
        // The first two terms as (21) writes them, from J and ∂J/∂θ.
        let j = paper::jacobian(&P, &d[0]);
        let dj = paper::jacobian_partials(&P, &d[0]);
        for i in 0..2 {
            let t1 = j[i][0] * d[4][0] + j[i][1] * d[4][1];
            let mid: f64 = (0..2)
                .map(|c| (dj[0][i][c] * d[2][0] + dj[1][i][c] * d[2][1]) * d[2][c])
                .sum();
            prop_assert!((t[0][i] - t1).abs() <= 1e-14 * scale);
            prop_assert!((t[1][i] - 3.0 * mid).abs() <= 1e-14 * scale);
        }
        // Rθ̇ vanishes with θ̇.
        let mut still = d;
        still[1] = [0.0, 0.0];
        let r = paper::fourth_derivative_terms(&P, &still).r_theta_d;
        prop_assert_eq!(r, [0.0, 0.0]);
    }

    #[test]
    fn generic_equals_folded_at_the_paper_values(t1 in -3.2f64..3.2, t2 in 0.2f64..2.9, pd in -2.0f64..2.0) {
        let values = paper_values();
        let gp = generic::Params::from_fn(|k| value(&values, k));
        let theta = [t1, t2];
        let td = [pd, -pd * 0.5];
        let a = paper::bias(&P, &theta, &td);
        let b = generic::bias(&gp, &theta, &td);
        for i in 0..2 {
            prop_assert!((a[i] - b[i]).abs() <= 1e-14 * a[i].abs().max(1.0));
        }
    }
}

/// The paper's values: its folded ones, and the runtime elbow of `P`.
fn paper_values() -> [f64; door::params::N_PARAMS] {
    std::array::from_fn(|i| {
        let key = generated::KEYS[i];
        if key == "arm.elbow" {
            return P.arm_elbow;
        }
        paper::FOLDED.iter().find(|(k, _)| *k == key).unwrap().1
    })
}

fn value(values: &[f64; door::params::N_PARAMS], key: &str) -> f64 {
    values[generated::KEYS.iter().position(|k| *k == key).unwrap()]
}

#[test]
fn off_the_reachable_set_the_kernel_is_not_finite() {
    // Bases more than l1 + l2 = 1 m from the knob: the clamp keeps the
    // inverse kinematics free of NaN, then det J = 0 makes τ and F
    // non-finite, which is what callers screen for.
    for x in [[0.0, 0.0, 0.0, 0.7, 0.0], [0.3, 0.5, 0.1, 0.8, 0.2]] {
        let k = paper::kernel_grad(&P, &x);
        let rest = [k.value.tau, k.value.force].concat();
        let rest = rest
            .iter()
            .chain(k.d_tau.iter().chain(&k.d_force).flatten());
        assert!(rest.clone().any(|v| !v.is_finite()), "{x:?}: {k:?}");
    }
}
