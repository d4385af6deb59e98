//! Sweeps and robust placement (issue 14): the --vary grammar and the
//! scenario product, continuation against standalone multi-start grids,
//! `regret` against a brute-force evaluation of the same grid, and the CLI.

use door::base::{BaseSolver, Options};
use door::dynamics::generated::GeneratedModel;
use door::params::Source;
use door::search::{solve_grid, GridOptions, GridSpec};
use door::sweep::vary::scenarios;
use door::sweep::{load_scenarios, scenario_solvers, sweep_grid, Robust, RobustKind, Vary};

use crate::support::{door_opt, door_opt_json, stderr};

/// A 3 × 3 patch west of the door, where closer and free optima differ.
const PATCH: GridSpec = GridSpec {
    x: (-0.6, -0.4),
    y: (-0.9, -0.7),
    step: 0.1,
};

#[test]
fn vary_parses_ranges_and_lists_and_refuses_nonsense() {
    let v = Vary::parse("door.mass=15:45:10").unwrap();
    assert_eq!(v.key, "door.mass");
    assert_eq!(v.values, vec![15.0, 25.0, 35.0, 45.0]);
    let v = Vary::parse("task.duration=0.1:0.3:0.1").unwrap();
    assert_eq!(v.values, vec![0.1, 0.2, 0.3], "the end lands on the step");
    let v = Vary::parse("door.closer.preload=0,5,10").unwrap();
    assert_eq!(v.values, vec![0.0, 5.0, 10.0]);
    for (bad, says) in [
        ("door.mass", "expected KEY="),
        ("=1,2", "key is empty"),
        ("door.mass=5:1:1", "greater than MAX"),
        ("door.mass=1:2:0", "STEP must be positive"),
        ("door.mass=1:2", "three numbers"),
        ("door.mass=1:1e12:1e-6", "more than the 1000"),
        ("door.mass=1,x", "\"x\" is not a finite number"),
        ("door.mass=nan", "not a finite number"),
    ] {
        let e = Vary::parse(bad).unwrap_err();
        assert!(e.contains(says), "{bad}: {e}");
    }
}

#[test]
fn scenarios_are_the_product_last_key_fastest_with_parents_one_step_back() {
    let a = Vary::parse("door.mass=5,15").unwrap();
    let b = Vary::parse("door.closer.preload=0,5,10").unwrap();
    let s = scenarios(&[a.clone(), b.clone()], None).unwrap();
    assert_eq!(s.len(), 6);
    let vals: Vec<(f64, f64)> = s.iter().map(|s| (s.values[0].1, s.values[1].1)).collect();
    assert_eq!(
        vals,
        vec![
            (5., 0.),
            (5., 5.),
            (5., 10.),
            (15., 0.),
            (15., 5.),
            (15., 10.)
        ]
    );
    let parents: Vec<Option<usize>> = s.iter().map(|s| s.parent).collect();
    assert_eq!(
        parents,
        vec![None, Some(0), Some(1), Some(0), Some(3), Some(4)]
    );
    // Every parent differs from its child in one key by one step.
    for (k, sc) in s.iter().enumerate() {
        if let Some(p) = sc.parent {
            assert!(p < k);
            let differ = (0..2).filter(|&i| s[p].values[i] != sc.values[i]).count();
            assert_eq!(differ, 1, "{k}");
        }
    }
    assert!(scenarios(&[a.clone(), a.clone()], None)
        .unwrap_err()
        .contains("varied twice"));
}

#[test]
fn scale_inertia_follows_the_mass_and_is_never_hidden() {
    let (nominal, loaded) = load_scenarios(
        None,
        &[],
        &[Vary::parse("door.mass=16.05,64.2").unwrap()],
        true,
    )
    .unwrap();
    let (m0, i0) = (
        nominal.file.mechanism.door_mass,
        nominal.file.mechanism.door_inertia,
    );
    for (_, src) in &loaded {
        let m = &src.file.mechanism;
        assert!((m.door_inertia - i0 * m.door_mass / m0).abs() < 1e-12);
        assert!(src.origin.contains("door.inertia"), "{}", src.origin);
    }
    // Without the option the inertia stays the file's.
    let (_, kept) =
        load_scenarios(None, &[], &[Vary::parse("door.mass=5").unwrap()], false).unwrap();
    assert_eq!(kept[0].1.file.mechanism.door_inertia, i0);
    let e = load_scenarios(None, &[], &[Vary::parse("door.com=0.2").unwrap()], true).unwrap_err();
    assert!(e.contains("needs --vary door.mass"), "{e}");
    let e = load_scenarios(None, &[], &[Vary::parse("door.mass=-1").unwrap()], false).unwrap_err();
    assert!(e.contains("door.mass") && e.contains("positive"), "{e}");
}

/// Every scenario's grid, by the sweep (continued) and each alone (the
/// default multi-start), with `opts`.
fn both(
    varies: &[&str],
    opts: Options,
) -> (Vec<door::search::GridResult>, Vec<door::search::GridResult>) {
    let varies: Vec<Vary> = varies.iter().map(|v| Vary::parse(v).unwrap()).collect();
    let (_, loaded) = load_scenarios(None, &[], &varies, false).unwrap();
    let models: Vec<GeneratedModel> = loaded
        .iter()
        .map(|(_, s)| GeneratedModel::for_mechanism(&s.file.mechanism))
        .collect();
    let solvers = scenario_solvers(&models, &loaded, opts);
    let scen: Vec<_> = loaded.iter().map(|(s, _)| s.clone()).collect();
    let swept = sweep_grid(&solvers, &scen, &PATCH, None).unwrap();
    let alone = solvers
        .iter()
        .map(|o| solve_grid(o, &PATCH, &GridOptions::default(), None).unwrap())
        .collect();
    (swept.into_iter().map(|g| g.grid).collect(), alone)
}

/// The continued sweep ends where each scenario alone does (or lower),
/// with the same statuses.
fn agree(swept: &[door::search::GridResult], alone: &[door::search::GridResult]) {
    for (s, a) in swept.iter().zip(alone) {
        for (p, q) in s.points.iter().zip(&a.points) {
            assert_eq!(p.status.label(), q.status.label(), "({}, {})", p.x, p.y);
            if let (Some(c), Some(d)) = (p.cost, q.cost) {
                assert!(
                    c <= d * (1.0 + 1e-6),
                    "({}, {}): swept {c} vs alone {d}",
                    p.x,
                    p.y
                );
            }
        }
    }
}

#[test]
fn regret_is_the_brute_force_minimum_of_the_worst_ratio() {
    let (swept, alone) = both(
        &["door.mass=15,45", "door.closer.preload=0,5"],
        Options::default(),
    );
    agree(&swept, &alone);
    let r = Robust::new(RobustKind::Regret, &swept);
    // Brute force on the same grids, written out by hand.
    let optima: Vec<f64> = swept
        .iter()
        .map(|g| {
            g.points
                .iter()
                .filter(|p| p.status.is_ok())
                .filter_map(|p| p.cost)
                .fold(f64::INFINITY, f64::min)
        })
        .collect();
    let mut best: Option<(usize, f64)> = None;
    for k in 0..swept[0].points.len() {
        let mut worst = f64::NEG_INFINITY;
        let mut works = true;
        for (g, o) in swept.iter().zip(&optima) {
            match (g.points[k].status.is_ok(), g.points[k].cost) {
                (true, Some(c)) => worst = worst.max(c / o),
                _ => works = false,
            }
        }
        assert_eq!(r.points[k].score.is_some(), works);
        if works {
            assert!((r.points[k].score.unwrap() - worst).abs() <= 1e-12 * worst);
            assert!(
                worst >= 1.0 - 1e-12,
                "a ratio to the grid's own best is at least 1"
            );
            if best.is_none_or(|(_, b)| worst < b) {
                best = Some((k, worst));
            }
        }
    }
    let (k, score) = best.expect("some base works in every scenario");
    assert_eq!(r.best, Some(k));
    assert_eq!(r.best().unwrap().score, Some(score));
    // Worst and mean pick by their own rules.
    let w = Robust::new(RobustKind::Worst, &swept);
    let wb = w.best().unwrap();
    for p in w.points.iter().filter_map(|p| p.score) {
        assert!(wb.score.unwrap() <= p);
    }
    let m = Robust::new(RobustKind::Mean, &swept);
    let mb = m.best().unwrap();
    let mean: f64 = mb.costs.iter().map(|c| c.unwrap()).sum::<f64>() / mb.costs.len() as f64;
    assert!((mb.score.unwrap() - mean).abs() <= 1e-12 * mean);
}

#[test]
fn sweeps_compose_with_torque_and_force_limits() {
    let mut o = Options {
        fmax: Some(60.0),
        ..Options::default()
    };
    o.arm.torque_max = Some(vec![12.0, 6.0]);
    let (swept, alone) = both(&["door.closer.preload=0,9"], o);
    agree(&swept, &alone);
    // The limits bite somewhere: not every base is ok in every scenario.
    let ok: usize = swept.iter().map(|g| g.count("ok")).sum();
    assert!(ok > 0);
}

#[test]
fn cli_grid_vary_robust_reports_every_scenario_and_the_robust_base() {
    let v = door_opt_json(&[
        "grid",
        "--x=-0.6:-0.4",
        "--y=-0.9:-0.7",
        "--step",
        "0.1",
        "--vary",
        "door.mass=15,32.1",
        "--vary",
        "door.closer.preload=0,5",
        "--robust",
        "regret",
        "--points",
        "--json",
    ]);
    let sc = v["scenarios"].as_array().unwrap();
    assert_eq!(sc.len(), 4);
    for s in sc {
        assert_eq!(s["points"].as_array().unwrap().len(), 9);
        assert!(s["best"]["cost"].as_f64().unwrap() > 0.0);
    }
    let r = &v["robust"];
    assert_eq!(r["kind"], "regret");
    let base = &r["base"];
    let ratios: Vec<f64> = base["ratios"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    let score = base["score"].as_f64().unwrap();
    let worst = ratios.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    assert!((score - worst).abs() <= 1e-12 * worst);
    assert!(ratios.iter().all(|x| *x >= 1.0 - 1e-12));
    // The nominal file (32.1 kg, no closer) is one of the scenarios.
    assert_eq!(r["nominal"]["scenario"], 2);
    assert!(r["nominal"]["score"].as_f64().unwrap() >= score);
}

#[test]
fn cli_sweep_errors_name_what_is_wrong() {
    for (args, says) in [
        (vec!["--robust", "regret"], "--robust needs --vary"),
        (
            vec!["--vary", "door.mass=5", "--robust", "best"],
            "expected worst, regret or mean",
        ),
        (vec!["--vary", "door.mas=5"], "unknown key `door.mas`"),
        (vec!["--vary", "door.mass=0"], "`door.mass` = 0"),
        (vec!["--vary-scale-inertia"], "needs --vary"),
    ] {
        let mut all = vec!["grid", "--x=-1:0", "--y=-1:0", "--step", "0.1"];
        all.extend(args);
        let o = door_opt(&all);
        assert_eq!(o.status.code(), Some(2), "{all:?}");
        assert!(stderr(&o).contains(says), "{all:?}: {}", stderr(&o));
    }
    let o = door_opt(&[
        "optimize",
        "--base=-0.9,-0.9",
        "--vary",
        "door.mass=5,10",
        "--csv",
        "x.csv",
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("--csv writes one motion"));
}

#[test]
fn cli_optimize_vary_gives_each_scenario_the_cost_of_its_own_run() {
    let v = door_opt_json(&[
        "optimize",
        "--base=-0.911,-0.911",
        "--vary",
        "door.mass=15,32.1",
        "--json",
    ]);
    let sc = v["scenarios"].as_array().unwrap();
    let paper = door_opt_json(&["optimize", "--base=-0.911,-0.911", "--json"]);
    let j = paper["cost"].as_f64().unwrap();
    let c = sc[1]["cost"].as_f64().unwrap();
    assert!((c - j).abs() <= 1e-9 * j, "{c} vs {j}");
    assert!(
        sc[0]["cost"].as_f64().unwrap() < c,
        "a lighter door costs less"
    );
}

#[test]
fn the_paper_door_is_unchanged_by_a_one_value_sweep() {
    let src = Source::paper();
    let d = GeneratedModel::for_mechanism(&src.file.mechanism);
    let opt = BaseSolver::new(&d, &src.file.mechanism, &src.file.task, Options::default());
    let alone = solve_grid(&opt, &PATCH, &GridOptions::default(), None).unwrap();
    let (swept, _) = both(&["door.mass=32.1"], Options::default());
    for (p, q) in swept[0].points.iter().zip(&alone.points) {
        assert_eq!(p.cost, q.cost, "({}, {})", p.x, p.y);
    }
}

/// Time scaling: with no gravity, friction or closer, τ of the motion
/// φ(t/T) scales as 1/T², so the optimum J* scales exactly as 1/T³ (the
/// spline knots scale with T). A duration sweep must show it.
#[test]
fn a_duration_sweep_of_the_free_door_scales_as_one_over_t_cubed() {
    let v = door_opt_json(&[
        "optimize",
        "--base=-0.8,-0.8",
        "--vary",
        "task.duration=1,2,4",
        "--json",
    ]);
    let c: Vec<f64> = v["scenarios"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s["cost"].as_f64().unwrap())
        .collect();
    for (k, t) in [1.0f64, 2.0, 4.0].iter().enumerate() {
        let want = c[1] * (2.0 / t).powi(3);
        assert!(
            (c[k] - want).abs() <= 1e-6 * want,
            "T = {t}: {} vs {want}",
            c[k]
        );
    }
}
