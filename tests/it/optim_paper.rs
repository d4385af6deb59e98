//! Issue acceptance for the optimiser library, with the paper's model
//! (params/paper.toml): the Section V coarse grid, a fine grid around its
//! optimum, the continuous refinement, and the singular location S never
//! winning. The fine grid here covers ±0.015 m around the coarse optimum
//! (31 × 31 points, which holds S and the fine optimum) rather than the
//! paper's ±0.05 m, to keep the suite fast; the full window gives the same
//! best point (see the report in the README).

use door::base::PointStatus;
use door::base::{BaseSolver, Options};
use door::dynamics::generated::GeneratedModel;
use door::dynamics::handwritten::Handwritten;
use door::dynamics::Dynamics;
use door::motion::{RestEnds, SplineKind};
use door::search::{coarse_to_fine, solve_grid, GridOptions, GridResult, GridSpec};
use door::search::{refine, RefineOptions, RefineStop};

use crate::support::paper;

fn coarse() -> GridSpec {
    GridSpec {
        x: (-1.0, 0.0),
        y: (-1.0, 0.0),
        step: 0.05,
    }
}

fn near(a: [f64; 2], b: [f64; 2]) -> bool {
    (a[0] - b[0]).abs() < 1e-9 && (a[1] - b[1]).abs() < 1e-9
}

/// Every point has a finite cost or none, and the JSON has no NaN.
fn check_points(g: &GridResult) {
    for p in &g.points {
        assert!(p.cost.is_none_or(f64::is_finite));
        assert_eq!(p.cost.is_some(), p.status.is_ok(), "{p:?}");
    }
    let json = serde_json::to_string(&g.points).unwrap();
    assert!(!json.contains("NaN") && !json.contains("inf"));
    let back: serde_json::Value = serde_json::from_str(&json).unwrap();
    assert_eq!(back.as_array().unwrap().len(), g.points.len());
}

fn section_v<D: Dynamics>(model: &D) -> (GridResult, GridResult) {
    let p = paper();
    let opt = BaseSolver::new(model, &p.mechanism, &p.task, Options::default());
    let (c, f) =
        coarse_to_fine(&opt, &coarse(), 0.001, 0.015, &GridOptions::default(), None).unwrap();
    (c, f.unwrap())
}

#[test]
fn section_v_coarse_and_fine_grids() {
    let p = paper();
    let model = GeneratedModel::for_mechanism(&p.mechanism);
    let (c, f) = section_v(&model);
    check_points(&c);
    check_points(&f);
    assert_eq!(c.points.len(), 441);
    let cb = c.best().unwrap();
    println!(
        "coarse best ({}, {}) J = {:.6}",
        cb.x,
        cb.y,
        cb.cost.unwrap()
    );
    assert!(near(cb.base(), [-0.9, -0.9]), "{cb:?}");
    assert_eq!(f.points.len(), 31 * 31);
    let fb = f.best().unwrap();
    let j = fb.cost.unwrap();
    println!("fine best ({}, {}) J = {j:.6} (paper 6.58)", fb.x, fb.y);
    assert!(near(fb.base(), [-0.911, -0.911]), "{fb:?}");
    // The same J from the independent hand-written baseline (the golden
    // test holds it to the paper's table).
    let h = Handwritten::new(p.mechanism);
    let oh = BaseSolver::new(&h, &p.mechanism, &p.task, Options::default());
    let jh = oh.solve_at(fb.base(), None).cost.unwrap();
    assert!(
        (j - jh).abs() <= 1e-8 * j,
        "generated J = {j}, hand-written {jh}"
    );
    // Statuses on the coarse grid: the region beyond the reach is skipped.
    let count = |l: &str| c.points.iter().filter(|p| p.status.label() == l).count();
    assert!(count("unreachable") > 0 && count("ok") > 300);
    assert_eq!(
        count("ok")
            + count("unreachable")
            + count("singular")
            + count("unresolved")
            + count("failed"),
        441
    );
}

#[test]
fn handwritten_gives_the_same_coarse_grid() {
    let p = paper();
    let g = GeneratedModel::for_mechanism(&p.mechanism);
    let h = Handwritten::new(p.mechanism);
    let og = BaseSolver::new(&g, &p.mechanism, &p.task, Options::default());
    let oh = BaseSolver::new(&h, &p.mechanism, &p.task, Options::default());
    let a = solve_grid(&og, &coarse(), &GridOptions::default(), None).unwrap();
    let b = solve_grid(&oh, &coarse(), &GridOptions::default(), None).unwrap();
    assert_eq!(a.best, b.best);
    let mut skipped = 0;
    for (x, y) in a.points.iter().zip(&b.points) {
        // Next to the arc (the knob passing close to the base mid-motion)
        // the solves are ill-conditioned, and the dual-number baseline has
        // returned NaN partials at φ ≈ 1e−9 where the generated one did not;
        // a few such points may differ in status (costs ~150, far from the
        // optimum).
        if x.status.label() != y.status.label() {
            println!("{:?}: {} / {}", x.base(), x.status, y.status);
            skipped += 1;
            continue;
        }
        if let (Some(u), Some(v)) = (x.cost, y.cost) {
            assert!((u - v).abs() < 1e-9 * u, "{:?}: {u} vs {v}", x.base());
        }
    }
    assert!(skipped <= 3, "{skipped} points differ in status");
}

#[test]
fn singular_location_is_never_the_optimum() {
    let p = paper();
    let model = GeneratedModel::for_mechanism(&p.mechanism);
    let opt = BaseSolver::new(&model, &p.mechanism, &p.task, Options::default());
    let s = opt.reachability().singular_location().unwrap();
    let at_s = opt.solve_at(s, None);
    let PointStatus::Singular { rest_cost, .. } = &at_s.status else {
        panic!("{:?}", at_s.status)
    };
    assert!(at_s.cost.is_none());
    // With rest enforced at both ends, S costs more than the fine optimum.
    let rest = rest_cost.expect("rest solve at S converges");
    let fine_best = opt.solve_at([-0.911, -0.911], None).cost.unwrap();
    println!("S = {s:?}: rest-enforced J = {rest:.6}, fine optimum J = {fine_best:.6}");
    assert!(rest > fine_best);
    // The naive evaluation at S (free ends, impulse unseen) is what must
    // not win; whatever it gives, a grid through S never picks it.
    let grid = GridSpec {
        x: (s[0], s[0] + 0.002),
        y: (s[1], s[1] + 0.002),
        step: 0.001,
    };
    let g = solve_grid(&opt, &grid, &GridOptions::default(), None).unwrap();
    assert_eq!(g.points[0].status.label(), "singular");
    assert_ne!(g.best, Some(0));
    let b = g.best().unwrap();
    assert!(b.status.is_ok() && !near(b.base(), s));
}

#[test]
fn singular_rest_is_unavailable_for_cubic_splines() {
    let p = paper();
    let model = GeneratedModel::for_mechanism(&p.mechanism);
    let opts = Options {
        kind: SplineKind::Cubic,
        ..Options::default()
    };
    let opt = BaseSolver::new(&model, &p.mechanism, &p.task, opts);
    let s = opt.reachability().singular_location().unwrap();
    let r = opt.solve_at(s, None);
    match &r.status {
        PointStatus::Singular {
            reason,
            rest_cost: None,
        } => assert!(reason.contains("cannot rest")),
        other => panic!("{other:?}"),
    }
    let _ = RestEnds::NONE;
}

#[test]
fn refinement_finds_the_continuous_optimum() {
    let p = paper();
    let model = GeneratedModel::for_mechanism(&p.mechanism);
    let opt = BaseSolver::new(&model, &p.mechanism, &p.task, Options::default());
    let start = opt.solve_at([-0.911, -0.911], None);
    let r = refine(&opt, &start, &RefineOptions::default()).unwrap();
    println!(
        "refined ({:.7}, {:.7}) J = {:.7}, ‖∇V‖ = {:.1e}, {} iterations, {:?}",
        r.x, r.y, r.cost, r.grad_norm, r.iterations, r.stop
    );
    assert!(r.cost <= start.cost.unwrap());
    assert!(matches!(
        r.stop,
        RefineStop::StepTolerance | RefineStop::GradientTolerance
    ));
    // From another start the same point, to 1e−6 m.
    let other = opt.solve_at([-0.9, -0.9], None);
    let r2 = refine(&opt, &other, &RefineOptions::default()).unwrap();
    assert!(
        (r.x - r2.x).abs() < 1e-6 && (r.y - r2.y).abs() < 1e-6,
        "{r:?} vs {r2:?}"
    );
    // Interior and usable: the reach constraint is not what stopped it.
    assert!(opt.solve_at([r.x, r.y], None).status.is_ok());
}
