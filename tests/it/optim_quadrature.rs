//! Convergence of the cost in the number of quadrature nodes, at the
//! optimal motion of a regular base and of bases close to the singular
//! location S, where the torque has a sharp boundary layer at t = 0 and T.
//! Run with `--nocapture` to see the tables.

use door::base::{BaseSolver, Options};
use door::cost::Cost;
use door::dynamics::generated::GeneratedModel;
use door::dynamics::reach::Reach;
use door::motion::quadrature::{Grading, QuadOptions, Rule};
use door::motion::NodeMaps;
use door::motion::{RestEnds, SplineKind, Subspace};
use door::solve::Coordinates;

#[test]
fn cost_converges_to_1e_minus_9_regular_and_near_s() {
    let p = crate::support::paper();
    let model = GeneratedModel::for_mechanism(&p.mechanism);
    let opt = BaseSolver::new(&model, &p.mechanism, &p.task, Options::default());
    let map = opt.spline();
    let sub = Subspace::new(map, SplineKind::Quintic, RestEnds::NONE).unwrap();
    let s = opt.reachability().singular_location().unwrap();
    let bases = [
        ("regular", [-0.6, -0.7]),
        ("coarse optimum", [-0.9, -0.9]),
        ("fine optimum", [-0.911, -0.911]),
        ("S + 1e-6", [s[0] + 1e-6, s[1] + 1e-6]),
    ];
    for (label, base) in bases {
        let r = opt.solve_at(base, None);
        let rep = r.report.as_ref().unwrap();
        let Reach::Usable {
            margins, interior, ..
        } = opt.reachability().check(&base)
        else {
            panic!()
        };
        let coords = Coordinates {
            n_knots: 3,
            final_angle: map.final_angle(),
        };
        let mut y = vec![0.0; sub.dim()];
        let mut sm = vec![0.0; 4];
        coords.to_y(&rep.coords, &mut y, &mut sm);
        let window = opt.reachability().phi_window(&base);
        let j = |rule: &Rule| {
            let maps = NodeMaps::new(map, &sub, rule);
            Cost {
                kernel: &model,
                base,
                maps: &maps,
                window,
                force_limit: None,
            }
            .value(&y)
            .unwrap()
        };
        // Reference: far more levels and nodes than any default.
        let g = |levels, ratio, nodes| {
            Some(Grading {
                levels,
                ratio,
                nodes,
            })
        };
        let reference = j(&Rule::graded(2.0, 4, 30, g(60, 0.3, 20), g(60, 0.3, 20)));
        println!(
            "{label} {base:?}: margin {:.2e}, J_ref = {reference:.12}",
            margins[0]
        );
        let mut errors = Vec::new();
        for m in [4, 6, 8, 10, 12] {
            let q = QuadOptions {
                nodes_per_segment: m,
                near_nodes_per_segment: m,
                graded_nodes: m,
                // The sweep shows the end grading alone; the interior rule
                // would raise small m.
                interior_factor: 0.0,
                ..QuadOptions::default()
            };
            let rule = q.rule(2.0, 4, margins, interior).unwrap();
            let e = (j(&rule) - reference).abs() / reference;
            println!(
                "  {m:2} nodes per (sub)interval: {:4} nodes, rel. error {e:.1e}",
                rule.len()
            );
            errors.push(e);
        }
        let rule = QuadOptions::default()
            .rule(2.0, 4, margins, interior)
            .unwrap();
        let e = (j(&rule) - reference).abs() / reference;
        println!("  default rule: {} nodes, rel. error {e:.1e}", rule.len());
        assert!(e < 1e-9, "{label}: {e:e}");
        assert!(errors[4] < errors[0], "{label}: no convergence {errors:?}");
        if label.starts_with('S') {
            // Without grading the boundary layer is not resolved at all.
            let u = (j(&Rule::uniform(2.0, 4, 12)) - reference).abs() / reference;
            println!("  uniform 12 per piece: rel. error {u:.1e}");
            assert!(u > 1e-6);
        }
    }
}

// Moved from the unit tests of src/motion/quadrature.rs.
mod unit {
    use door::motion::quadrature::{gauss_legendre, Grading, Rule};

    #[test]
    fn gauss_legendre_integrates_polynomials_exactly() {
        for m in 1..=20 {
            let (x, w) = gauss_legendre(m);
            for deg in 0..(2 * m) {
                let got: f64 = x.iter().zip(&w).map(|(x, w)| w * x.powi(deg as i32)).sum();
                let want = if deg % 2 == 1 {
                    0.0
                } else {
                    2.0 / (deg as f64 + 1.0)
                };
                assert!(
                    (got - want).abs() < 1e-13,
                    "m={m} deg={deg}: {got} vs {want}"
                );
            }
        }
    }

    #[test]
    fn graded_rule_is_sorted_inside_and_sums_to_t() {
        let g = Grading {
            levels: 12,
            ratio: 0.2,
            nodes: 6,
        };
        for n in [1, 2, 4] {
            for (s, e) in [(Some(g), None), (None, Some(g)), (Some(g), Some(g))] {
                let r = Rule::graded(2.0, n, 5, s, e);
                assert!(r.t.windows(2).all(|p| p[0] < p[1]));
                assert!(r.t[0] > 0.0 && *r.t.last().unwrap() < 2.0);
                assert!(r.t[0] < 1e-6 || s.is_none());
                let sum: f64 = r.w.iter().sum();
                assert!((sum - 2.0).abs() < 1e-13);
                // t³ exactly.
                let i3: f64 = r.t.iter().zip(&r.w).map(|(t, w)| w * t * t * t).sum();
                assert!((i3 - 4.0).abs() < 1e-12);
            }
        }
    }
}
