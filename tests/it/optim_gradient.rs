//! The exact gradients against central finite differences: ∂J/∂y through
//! the spline map, ∂J/∂(x_b, y_b) at fixed motion, and the knot-ordering
//! change of coordinates.

use door::cost::Cost;
use door::dynamics::generated::GeneratedModel;
use door::dynamics::handwritten::Handwritten;
use door::dynamics::reach::{Reach, Reachability};
use door::dynamics::Dynamics;
use door::motion::quadrature::QuadOptions;
use door::motion::NodeMaps;
use door::motion::{RestEnds, SplineKind, SplineMap, Subspace};
use door::solve::Coordinates;

use crate::support::paper;

/// Checks ∂J/∂y and ∂J/∂b at a few motions around the single cubic.
fn check<D: Dynamics>(d: &D, base: [f64; 2], kind: SplineKind, rest: RestEnds) {
    let p = paper();
    let map = SplineMap::new(&p.task);
    let sub = Subspace::new(&map, kind, rest).unwrap();
    let reach = Reachability::new(&p.mechanism, &p.task);
    let Reach::Usable {
        margins, interior, ..
    } = reach.check(&base)
    else {
        panic!("{base:?} not usable")
    };
    let rule = QuadOptions::default()
        .rule(map.duration(), map.segments(), margins, interior)
        .unwrap();
    let maps = NodeMaps::new(&map, &sub, &rule);
    let window = reach.phi_window(&base);
    let y0 = sub.project(&map.scale(&map.initial_phi()));
    for k in 0..3 {
        // Deterministic perturbations of the start, small enough to stay
        // inside the reachable window.
        let y: Vec<f64> = y0
            .iter()
            .enumerate()
            .map(|(i, v)| v + 0.01 * k as f64 * ((i * 7 + k * 3) as f64).sin())
            .collect();
        let cost = Cost {
            kernel: d,
            base,
            maps: &maps,
            window,
            force_limit: None,
        };
        let mut g = vec![0.0; y.len()];
        let j = cost.value_grad(&y, &mut g).unwrap();
        assert!((j - cost.value(&y).unwrap()).abs() < 1e-12 * j);
        for i in 0..y.len() {
            let h = 1e-6;
            let (mut yp, mut ym) = (y.clone(), y.clone());
            yp[i] += h;
            ym[i] -= h;
            let fd = (cost.value(&yp).unwrap() - cost.value(&ym).unwrap()) / (2.0 * h);
            let scale = g.iter().map(|v| v.abs()).fold(0.0, f64::max);
            assert!(
                (fd - g[i]).abs() < 1e-6 * scale,
                "{base:?} y[{i}]: exact {} fd {fd} (scale {scale})",
                g[i]
            );
        }
        let (jb, gb) = cost.base_partials(&y).unwrap();
        assert!((jb - j).abs() < 1e-12 * j);
        for c in 0..2 {
            let h = 1e-7;
            let (mut bp, mut bm) = (base, base);
            bp[c] += h;
            bm[c] -= h;
            let at = |b: [f64; 2]| {
                Cost {
                    kernel: d,
                    base: b,
                    maps: &maps,
                    window,
                    force_limit: None,
                }
                .value(&y)
                .unwrap()
            };
            let fd = (at(bp) - at(bm)) / (2.0 * h);
            let scale = gb[0].abs().max(gb[1].abs());
            assert!(
                (fd - gb[c]).abs() < 1e-5 * scale,
                "{base:?} base[{c}]: exact {} fd {fd}",
                gb[c]
            );
        }
    }
}

#[test]
fn cost_gradient_matches_finite_differences() {
    let p = paper();
    let hw = Handwritten::new(p.mechanism);
    let gen = GeneratedModel::for_mechanism(&p.mechanism);
    for base in [[-0.6, -0.7], [-0.9, -0.9], [-0.3, -0.9]] {
        check(&hw, base, SplineKind::Quintic, RestEnds::NONE);
        check(&gen, base, SplineKind::Quintic, RestEnds::NONE);
    }
    check(&gen, [-0.7, -0.8], SplineKind::Cubic, RestEnds::NONE);
    check(
        &gen,
        [-0.7, -0.8],
        SplineKind::Quintic,
        RestEnds {
            start: true,
            end: true,
        },
    );
}

#[test]
fn ordering_coordinates_pull_back_exactly() {
    let c = Coordinates {
        n_knots: 4,
        final_angle: 1.3,
    };
    // A smooth test function of y: Σ a_i y_i + Σ y_i² y_{i+1}.
    let f = |y: &[f64]| -> (f64, Vec<f64>) {
        let d = y.len();
        let mut v = 0.0;
        let mut g = vec![0.0; d];
        for i in 0..d {
            v += (i as f64 + 0.5) * y[i];
            g[i] += i as f64 + 0.5;
            if i + 1 < d {
                v += y[i] * y[i] * y[i + 1];
                g[i] += 2.0 * y[i] * y[i + 1];
                g[i + 1] += y[i] * y[i];
            }
        }
        (v, g)
    };
    let x = vec![0.3, -0.2, 0.8, 0.1, 0.5, -1.5];
    let eval = |x: &[f64]| {
        let mut y = vec![0.0; 6];
        let mut s = vec![0.0; 5];
        c.to_y(x, &mut y, &mut s);
        (y, s)
    };
    let (y, s) = eval(&x);
    // Ordered inside (0, φ_T).
    assert!(y[0] > 0.0 && y[..4].windows(2).all(|w| w[0] < w[1]) && y[3] < 1.3);
    let (_, gy) = f(&y);
    let mut gx = vec![0.0; 6];
    c.pull_back(&y, &s, &gy, &mut gx);
    for i in 0..6 {
        let h = 1e-6;
        let (mut xp, mut xm) = (x.clone(), x.clone());
        xp[i] += h;
        xm[i] -= h;
        let fd = (f(&eval(&xp).0).0 - f(&eval(&xm).0).0) / (2.0 * h);
        assert!((fd - gx[i]).abs() < 1e-8, "x[{i}]: {} vs {fd}", gx[i]);
    }
    // to_x inverts to_y.
    let back = c.to_x(&y);
    for (a, b) in x.iter().zip(&back) {
        assert!((a - b).abs() < 1e-12);
    }
}
