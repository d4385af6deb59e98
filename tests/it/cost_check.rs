//! Every reported J is the integral of its own motion (the issue "quadrature
//! that cannot be fooled near S"): the cases where a landed version
//! reported up to 13 % less than its motion's ∫τ², a force-limited optimum
//! whose kinks the rule missed, and a proptest over closers and bases
//! within 1 cm of S, each against an integral computed here independently
//! of the solver's quadrature and of its dense check.

use door::base::history::Instants;
use door::base::{BaseResult, BaseSolver, Options, PointStatus, CHECK_REL};
use door::dynamics::generated::GeneratedModel;
use door::dynamics::reach::{Reach, Reachability};
use door::dynamics::Dynamics;
use door::motion::quadrature::gauss_legendre;
use door::params::Mechanism;
use proptest::prelude::*;

use crate::support::{door_opt, params, params_path, scratch, stdout};

/// ∫ τ1² + τ2² of the motion of `r` by composite Gauss–Legendre (10 nodes)
/// on 2000 uniform pieces, the first and last graded geometrically down to
/// 1e−12 s, through the scalar sample path of the time histories.
fn independent<D: Dynamics>(opt: &BaseSolver<'_, D, 2>, r: &BaseResult) -> f64 {
    let rep = r.report.as_ref().expect("a solved motion");
    let duration = opt.spline().duration();
    let traj = opt.trajectory(&rep.phi);
    let at = Instants::new(
        opt.dynamics(),
        &traj,
        r.base(),
        duration,
        opt.options().fmax,
    );
    let (x, w) = gauss_legendre(10);
    let n = 2000;
    let h = duration / n as f64;
    let mut cuts: Vec<f64> = (0..=n).map(|k| k as f64 * h).collect();
    for k in 1..40 {
        let d = h * 0.5f64.powi(k);
        cuts.push(d);
        cuts.push(duration - d);
    }
    cuts.sort_by(f64::total_cmp);
    let mut sum = 0.0;
    for p in cuts.windows(2) {
        let (c, r) = (0.5 * (p[0] + p[1]), 0.5 * (p[1] - p[0]));
        for (xi, wi) in x.iter().zip(&w) {
            let tau = at.at(c + r * xi).tau.expect("a finite torque");
            sum += r * wi * (tau[0] * tau[0] + tau[1] * tau[1]);
        }
    }
    sum
}

/// Simpson's rule over the CSV of `door-opt`.
fn csv_integral(csv: &str) -> f64 {
    let rows: Vec<Vec<f64>> = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    let h = rows[1][0] - rows[0][0];
    let f = |r: &Vec<f64>| r[4] * r[4] + r[5] * r[5];
    let n = rows.len() - 1;
    let mut s = f(&rows[0]) + f(&rows[n]);
    for (k, r) in rows.iter().enumerate().take(n).skip(1) {
        s += if k % 2 == 1 { 4.0 } else { 2.0 } * f(r);
    }
    s * h / 3.0
}

#[test]
fn the_issue_s_commands_report_the_integral_of_their_own_motion() {
    // Before the guard: J = 44.48, 73.83, 47.08 against 51.35, 83.03, 48.43.
    let dir = scratch("cost-check");
    let closer = params_path("door-closer.toml");
    let closer = closer.to_str().unwrap();
    for (preload, base) in [
        ("9", "--base=-0.9114,-0.9114"),
        ("13", "--base=-0.9114,-0.9114"),
        ("9", "--base=-0.911,-0.911"),
    ] {
        let csv = dir.join(format!("{preload}{base}.csv"));
        let set = format!("door.closer.preload={preload}");
        let args = [
            "--params",
            closer,
            "--set",
            &set,
            "optimize",
            base,
            "--json",
            "--csv",
            csv.to_str().unwrap(),
            "--samples",
            "20001",
        ];
        let o = door_opt(&args);
        assert!(o.status.success(), "{args:?}");
        let v: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
        let j = v["cost"].as_f64().unwrap();
        let simpson = csv_integral(&std::fs::read_to_string(&csv).unwrap());
        assert!(
            (j - simpson).abs() <= 1e-6 * simpson,
            "preload {preload} {base}: J = {j}, ∫τ² of its CSV = {simpson}"
        );
        let gap = v["cost_check"]["gap"].as_f64().unwrap();
        assert!(gap <= CHECK_REL, "{gap}");
    }
}

#[test]
fn a_force_limited_optimum_is_checked_at_the_limit_s_kinks() {
    // The limit clamps τ, so τ² has kinks where it switches; the base
    // rule missed them by 3.2e−6 here before the guard.
    let file = params("paper.toml");
    let (m, t) = (&file.mechanism, &file.task);
    let d = GeneratedModel::for_mechanism(m);
    let opts = Options {
        fmax: Some(20.0),
        ..Options::default()
    };
    let opt = BaseSolver::new(&d, m, t, opts);
    for base in [[-0.91, -0.909], [-0.65, -0.6]] {
        let r = opt.solve_at(base, None);
        assert_eq!(r.status, PointStatus::Ok, "{base:?}: {}", r.status);
        let (j, want) = (r.cost.unwrap(), independent(&opt, &r));
        assert!(
            (j - want).abs() <= 1e-7 * want,
            "{base:?}: J = {j}, ∫τ² = {want}"
        );
    }
}

/// The door of `params/door-closer.toml` with another closer.
fn closer(preload: f64, stiffness: f64, damping: f64) -> Mechanism {
    Mechanism {
        closer_preload: preload,
        closer_stiffness: stiffness,
        closer_damping: damping,
        ..params("door-closer.toml").mechanism
    }
}

/// A closer and a base at (r, a) in polar coordinates about S.
type Case = (f64, f64, f64, f64, f64);

fn case() -> impl Strategy<Value = Case> {
    (
        0.0..30.0,
        0.0..5.0,
        0.0..2.0,
        1e-6f64..1e-2,
        0.0..std::f64::consts::TAU,
    )
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 1, ..ProptestConfig::default() })]

    /// 20 random closers, each at a random reachable base within 1 cm of
    /// S: every `ok` J is the independent integral of its motion to 1e−6,
    /// and at most 1 in 20 ends without a checked J (`unresolved` with
    /// both numbers, or `failed`).
    #[test]
    fn near_s_with_closers_every_j_is_its_motion_s_integral(
        cases in prop::collection::vec(case(), 100)
    ) {
        let file = params("door-closer.toml");
        let s = Reachability::new(&file.mechanism, &file.task)
            .singular_location()
            .expect("the paper's arm has S");
        let mut tried = 0;
        let mut regraded = 0;
        let mut unchecked = Vec::new();
        for (preload, stiffness, damping, r, a) in cases {
            let m = closer(preload, stiffness, damping);
            let base = [s[0] + r * a.cos(), s[1] + r * a.sin()];
            let reach = Reachability::new(&m, &file.task);
            if !matches!(reach.check(&base), Reach::Usable { .. }) {
                continue;
            }
            tried += 1;
            let d = GeneratedModel::for_mechanism(&m);
            let opt = BaseSolver::new(&d, &m, &file.task, Options::default());
            let res = opt.solve_at(base, None);
            match &res.status {
                PointStatus::Ok => {
                    regraded += usize::from(res.report.as_ref().and_then(|r| r.check.as_ref()).is_some_and(|c| c.regraded > 0));
                    let (j, want) = (res.cost.unwrap(), independent(&opt, &res));
                    prop_assert!(
                        (j - want).abs() <= CHECK_REL * want,
                        "closer {preload}, {stiffness}, {damping} at {base:?}: J = {j}, ∫τ² = {want}"
                    );
                }
                other => unchecked.push(format!("{base:?}: {other}")),
            }
            if tried == 20 {
                break;
            }
        }
        eprintln!("near S: {tried} bases, {regraded} regraded, unchecked {unchecked:?}");
        prop_assert!(tried >= 10, "only {tried} reachable bases");
        prop_assert!(unchecked.len() * 20 <= tried, "{} of {tried}: {unchecked:#?}", unchecked.len());
    }
}
