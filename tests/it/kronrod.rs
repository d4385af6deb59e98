//! The adaptive Gauss–Kronrod integral behind the cost check: exact where
//! K15 must be, adaptive to its target on a spike, and honest about
//! non-finite integrands.

use door::motion::kronrod::{integrate, nodes, Target, NODES};

const TARGET: Target = Target {
    rel: 1e-12,
    max_leaves: 400,
    min_width: 1e-15,
};

fn run(parts: &[(f64, f64)], target: &Target, f: impl Fn(f64) -> f64) -> Option<(f64, f64, usize)> {
    let mut g = |t: &[f64], out: &mut [f64]| {
        for (o, &t) in out.iter_mut().zip(t) {
            *o = f(t);
        }
        true
    };
    integrate(parts, target, &mut g).map(|i| (i.value, i.error, i.leaves.len()))
}

#[test]
fn the_nodes_are_sorted_inside_and_symmetric() {
    let x = nodes(0.2, 1.4);
    assert_eq!(x.len(), NODES);
    assert!(x.windows(2).all(|w| w[0] < w[1]));
    assert!(x[0] > 0.2 && x[NODES - 1] < 1.4);
    for k in 0..NODES {
        assert!((x[k] + x[NODES - 1 - k] - 1.6).abs() < 1e-15);
    }
}

#[test]
fn one_interval_is_exact_up_to_degree_22_and_the_estimate_sees_degree_14() {
    // K15 integrates degree 3·7 + 1 = 22 exactly; G7 only up to 13, so
    // the estimate |K15 − G7| is positive for t^14.
    let one = Target {
        max_leaves: 1,
        ..TARGET
    };
    let (a, b) = (0.3f64, 1.7f64);
    for p in [0, 1, 5, 13, 21, 22] {
        let want = (b.powi(p + 1) - a.powi(p + 1)) / f64::from(p + 1);
        let (got, _, _) = run(&[(a, b)], &one, |t| t.powi(p)).unwrap();
        assert!((got - want).abs() <= 1e-14 * want, "t^{p}: {got} vs {want}");
    }
    let (_, err, _) = run(&[(a, b)], &one, |t| t.powi(14)).unwrap();
    assert!(err > 1e-8, "{err}");
}

#[test]
fn a_narrow_spike_is_found_and_integrated_to_the_target() {
    // ∫₀² ε/((t − 0.3)² + ε²) dt, a Lorentzian of width 1e−4 that a 16-node
    // rule on [0, 0.5] would miss by far.
    let eps = 1e-4f64;
    let want = ((2.0f64 - 0.3) / eps).atan() + (0.3 / eps).atan();
    let parts = [(0.0, 0.5), (0.5, 1.0), (1.0, 1.5), (1.5, 2.0)];
    let (got, err, leaves) =
        run(&parts, &TARGET, |t| eps / ((t - 0.3).powi(2) + eps * eps)).unwrap();
    assert!(
        (got - want).abs() <= 1e-11 * want,
        "{got} vs {want} (± {err})"
    );
    assert!(err <= 1e-12 * want && leaves > 8, "{err}, {leaves} leaves");
}

#[test]
fn the_leaves_tile_the_parts() {
    let parts = [(0.0, 0.5), (0.5, 2.0)];
    let mut g = |t: &[f64], out: &mut [f64]| {
        for (o, &t) in out.iter_mut().zip(t) {
            *o = 1.0 / (1e-3 + (t - 1.2).abs());
        }
        true
    };
    let i = integrate(&parts, &TARGET, &mut g).unwrap();
    assert_eq!(i.leaves.first().unwrap().a, 0.0);
    assert_eq!(i.leaves.last().unwrap().b, 2.0);
    assert!(i.leaves.windows(2).all(|w| w[0].b == w[1].a));
    assert!(i
        .leaves
        .iter()
        .all(|l| l.split || (l.a, l.b) == parts[l.part]));
    let sum: f64 = i.leaves.iter().map(|l| l.value).sum();
    assert_eq!(sum, i.value);
}

#[test]
fn a_non_finite_integrand_has_no_integral_and_a_pole_no_small_error() {
    assert!(run(&[(0.0, 1.0)], &TARGET, |t| if t > 0.9 {
        f64::NAN
    } else {
        t
    })
    .is_none());
    // A non-integrable pole off every node: the leaves run out, and the
    // error estimate stays far above the target, so no caller trusts it.
    let (v, err, leaves) = run(&[(0.0, 1.0)], &TARGET, |t| 1.0 / (t - 0.5 - 1e-9).powi(2)).unwrap();
    assert!(
        err > 1e-6 * v.abs() && leaves >= 400,
        "{v} ± {err}, {leaves} leaves"
    );
}
