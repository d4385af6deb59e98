//! The spline map of (15)–(17): continuity, boundary conditions, linearity,
//! the cubic variant and the rest (degenerate-path) option.

use door::motion::{RestEnds, SplineError, SplineKind, SplineMap, Subspace};
use door::params::Task;
use proptest::prelude::*;

fn task(n: usize) -> Task {
    Task {
        duration: 2.0,
        final_angle: std::f64::consts::FRAC_PI_2,
        segments: n,
    }
}

/// Left and right limits of [φ, φ̇, φ̈, φ⃛] at knot j.
fn at_knot(tr: &door::motion::Trajectory, h: f64, j: usize) -> ([f64; 4], [f64; 4]) {
    let c = tr.coefficients();
    let left = {
        let p = &c[j - 1];
        let d = |k: usize| -> f64 {
            (k..6)
                .map(|m| {
                    let f: f64 = ((m - k + 1)..=m).map(|v| v as f64).product();
                    f * p[m] * h.powi((m - k) as i32)
                })
                .sum()
        };
        [d(0), d(1), d(2), d(3)]
    };
    let p = &c[j];
    let right = [p[0], p[1], 2.0 * p[2], 6.0 * p[3]];
    (left, right)
}

fn check_conditions(map: &SplineMap, phi: &[f64]) {
    let n = map.segments();
    let h = map.step();
    let tr = map.trajectory(phi);
    let tol = 1e-9;
    let s0 = tr.eval(0.0);
    let st = tr.eval(map.duration());
    // (1): rest at both ends, φ from 0 to φ_T.
    assert!(s0[0].abs() < tol && s0[1].abs() < tol, "{s0:?}");
    assert!(
        (st[0] - map.final_angle()).abs() < tol && st[1].abs() < tol,
        "{st:?}"
    );
    for j in 1..n {
        let (l, r) = at_knot(&tr, h, j);
        let scale = 1.0 + l.iter().map(|v| v.abs()).fold(0.0, f64::max);
        // (16): φ, φ̇, φ̈ continuous; the knot value is Φ's φ_j.
        for k in 0..3 {
            assert!(
                (l[k] - r[k]).abs() < tol * scale,
                "knot {j} derivative {k}: {l:?} {r:?}"
            );
        }
        assert!((r[0] - phi[j - 1]).abs() < tol);
    }
}

proptest! {
    #[test]
    fn quintic_conditions_hold_for_any_phi(
        n in 1usize..7,
        raw in prop::collection::vec(-3.0f64..3.0, 20),
    ) {
        let map = SplineMap::new(&task(n));
        let phi: Vec<f64> = raw[..map.n_params()].to_vec();
        check_conditions(&map, &phi);
    }

    #[test]
    fn the_map_is_affine(
        n in 1usize..6,
        a in prop::collection::vec(-2.0f64..2.0, 17),
        b in prop::collection::vec(-2.0f64..2.0, 17),
        w in -2.0f64..2.0,
    ) {
        let map = SplineMap::new(&task(n));
        let np = map.n_params();
        let (a, b) = (&a[..np], &b[..np]);
        let mix: Vec<f64> = a.iter().zip(b).map(|(x, y)| w * x + (1.0 - w) * y).collect();
        let (ca, cb, cm) = (
            map.trajectory(a).coefficients(),
            map.trajectory(b).coefficients(),
            map.trajectory(&mix).coefficients(),
        );
        for i in 0..n {
            for k in 0..6 {
                let want = w * ca[i][k] + (1.0 - w) * cb[i][k];
                prop_assert!((cm[i][k] - want).abs() < 1e-8 * (1.0 + want.abs()));
            }
        }
    }

    #[test]
    fn rest_subspace_rests(
        n in 2usize..7,
        raw in prop::collection::vec(-1.0f64..1.0, 20),
        ends in 1usize..4,
    ) {
        let map = SplineMap::new(&task(n));
        let rest = RestEnds { start: ends & 1 != 0, end: ends & 2 != 0 };
        let sub = Subspace::new(&map, SplineKind::Quintic, rest).unwrap();
        prop_assert_eq!(sub.dim(), map.n_params() - 2 * (rest.start as usize + rest.end as usize));
        let y = &raw[..sub.dim()];
        let phi = map.unscale(&sub.phi_hat(y));
        check_conditions(&map, &phi);
        let tr = map.trajectory(&phi);
        // The knots are the leading coordinates of y.
        for j in 1..n {
            prop_assert!((tr.eval(j as f64 * map.step())[0] - y[j - 1]).abs() < 1e-9);
        }
        for (on, t) in [(rest.start, 0.0), (rest.end, map.duration())] {
            if on {
                let s = tr.eval(t);
                prop_assert!(s[2].abs() < 1e-8 && s[3].abs() < 1e-8, "{:?}", s);
            }
        }
    }
}

#[test]
fn cubic_variant_has_only_knots_free() {
    let map = SplineMap::new(&task(4));
    let sub = Subspace::new(&map, SplineKind::Cubic, RestEnds::NONE).unwrap();
    assert_eq!(sub.dim(), 3);
    let phi = map.unscale(&sub.phi_hat(&[0.1, 0.9, 1.2]));
    for i in 0..4 {
        assert_eq!(phi[3 + 2 * i], 0.0);
        assert_eq!(phi[4 + 2 * i], 0.0);
    }
    check_conditions(&map, &phi);
    for piece in map.trajectory(&phi).coefficients() {
        assert!(piece[4] == 0.0 && piece[5] == 0.0);
    }
}

#[test]
fn cubic_cannot_rest_at_an_end() {
    let map = SplineMap::new(&task(4));
    for rest in [
        RestEnds {
            start: true,
            end: false,
        },
        RestEnds {
            start: true,
            end: true,
        },
    ] {
        assert!(matches!(
            Subspace::new(&map, SplineKind::Cubic, rest),
            Err(SplineError::RestInfeasible { .. })
        ));
    }
}

#[test]
fn initial_guess_is_one_cubic_and_projects_into_the_rest_subspace() {
    let map = SplineMap::new(&task(4));
    let phi0 = map.initial_phi();
    assert_eq!(phi0.len(), 11);
    assert!(phi0[3..].iter().all(|&v| v == 0.0));
    assert!(phi0[..3].windows(2).all(|w| w[0] < w[1]));
    let both = RestEnds {
        start: true,
        end: true,
    };
    let sub = Subspace::new(&map, SplineKind::Quintic, both).unwrap();
    let y = sub.project(&map.scale(&phi0));
    assert_eq!(&y[..3], &phi0[..3]);
    let s = map.trajectory(&map.unscale(&sub.phi_hat(&y))).eval(0.0);
    assert!(s[2].abs() < 1e-9 && s[3].abs() < 1e-9);
}

#[test]
fn scaling_round_trips() {
    let map = SplineMap::new(&task(5));
    let phi: Vec<f64> = (0..map.n_params())
        .map(|i| (i as f64 * 0.7).sin())
        .collect();
    let back = map.unscale(&map.scale(&phi));
    for (a, b) in phi.iter().zip(&back) {
        assert!((a - b).abs() < 1e-12 * (1.0 + a.abs()));
    }
}

// Moved from the unit tests of src/motion/spline.rs.
mod unit {
    use door::motion::spline::SplineMap;
    use door::params::Task;

    fn task(n: usize) -> Task {
        Task {
            duration: 2.0,
            final_angle: std::f64::consts::FRAC_PI_2,
            segments: n,
        }
    }

    #[test]
    fn initial_phi_is_the_single_cubic() {
        for n in [1, 2, 4, 7] {
            let map = SplineMap::new(&task(n));
            let tr = map.trajectory(&map.initial_phi());
            for k in 0..=40 {
                let t = 2.0 * k as f64 / 40.0;
                let s = t / 2.0;
                let want = std::f64::consts::FRAC_PI_2 * s * s * (3.0 - 2.0 * s);
                assert!((tr.eval(t)[0] - want).abs() < 1e-12, "n={n} t={t}");
            }
        }
    }
}
