//! Sec. V through the real binary: the coarse and fine grids, the
//! refinement, the JSON contract, and the two evaluators agreeing.

use serde_json::Value;

use crate::support::door_opt_json;

fn num(v: &Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("not a number: {v}"))
}

/// Every point has a known status and a finite cost exactly when ok.
fn check_points(g: &Value) {
    for p in g["points"].as_array().unwrap() {
        let status = p["status"].as_str().unwrap();
        assert!(
            [
                "ok",
                "unreachable",
                "singular",
                "failed",
                "infeasible",
                "unresolved"
            ]
            .contains(&status),
            "{p}"
        );
        assert_eq!(p["cost"].is_number(), status == "ok", "{p}");
        if status != "ok" {
            assert!(
                p["reason"].is_string(),
                "a reason for every non-ok point: {p}"
            );
        }
    }
}

#[test]
fn coarse_grid_best_is_minus_0_90_both_axis_forms() {
    let a = door_opt_json(&[
        "grid", "--x", "-1:0", "--y", "-1:0", "--step", "0.05", "--json",
    ]);
    let b = door_opt_json(&["grid", "--x=-1:0", "--y=-1:0", "--step=0.05", "--json"]);
    assert_eq!(a["points"], b["points"]);
    assert_eq!(a["points"].as_array().unwrap().len(), 441);
    check_points(&a);
    assert!(
        (num(&a["best"]["x"]) + 0.90).abs() < 1e-9 && (num(&a["best"]["y"]) + 0.90).abs() < 1e-9,
        "{}",
        a["best"]
    );
    assert!(a["refined"].is_null());
    let singular: Vec<_> = a["points"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|p| p["status"] == "singular")
        .collect();
    assert!(
        !singular.is_empty(),
        "the grid holds singular points, e.g. (−0.5, −1.0)"
    );
}

#[test]
fn fine_grid_best_is_minus_0_911_with_the_papers_cost() {
    // A ±0.01 window around the coarse optimum keeps the test quick; the
    // README's ±0.025 window gives the same best point.
    let g = door_opt_json(&[
        "grid",
        "--x=-0.92:-0.90",
        "--y=-0.92:-0.90",
        "--step",
        "0.001",
        "--refine",
        "--json",
    ]);
    check_points(&g);
    let best = &g["best"];
    assert!(
        (num(&best["x"]) + 0.911).abs() < 1e-9 && (num(&best["y"]) + 0.911).abs() < 1e-9,
        "{best}"
    );
    let j = num(&best["cost"]);
    // `optimize` at the grid's best base gives the grid's J: one solve,
    // whichever command asks (a grid point is warm-started from its
    // neighbour, optimize is not).
    let o = door_opt_json(&["optimize", "--base=-0.911,-0.911", "--json"]);
    let jo = num(&o["cost"]);
    assert!(
        (j - jo).abs() <= 1e-8 * j,
        "grid J = {j}, optimize J = {jo}"
    );
    let r = &g["refined"];
    assert!(
        num(&r["cost"]) <= j + 1e-12,
        "refinement never worsens the grid optimum: {r}"
    );
    let (rx, ry) = (num(&r["x"]), num(&r["y"]));
    assert!(
        (rx + 0.911).abs() < 1e-3 && (ry + 0.911).abs() < 1e-3,
        "{r}"
    );
}

#[test]
fn the_two_evaluators_agree_to_1e_9() {
    for base in [
        "--base=-0.911,-0.911",
        "--base=-0.7,-0.6",
        "--base=-0.85,-0.3",
    ] {
        let g = door_opt_json(&["optimize", base, "--json"]);
        let h = door_opt_json(&["--evaluator", "handwritten", "optimize", base, "--json"]);
        assert_eq!(g["status"], "ok");
        let (a, b) = (num(&g["cost"]), num(&h["cost"]));
        assert!((a - b).abs() <= 1e-9 * a, "{base}: {a} vs {b}");
        assert!(g["evaluator"]
            .as_str()
            .unwrap()
            .starts_with("generated::paper"));
        assert!(h["evaluator"].as_str().unwrap().starts_with("handwritten"));
    }
}

#[test]
fn optimize_reports_what_an_engineer_needs() {
    let dir = std::env::temp_dir().join(format!("door-opt-cli-grid-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let csv = dir.join("h.csv");
    let v = door_opt_json(&[
        "optimize",
        "--base=-0.911,-0.911",
        "--json",
        "--csv",
        csv.to_str().unwrap(),
    ]);
    for key in [
        "cost",
        "peak_force_norm",
        "peak_joint_torque",
        "iterations",
        "cost_evals",
        "grad_evals",
    ] {
        assert!(v[key].is_number(), "{key}: {v}");
    }
    assert_eq!(
        v["phi"].as_array().unwrap().len(),
        11,
        "3n − 1 parameters for n = 4"
    );
    assert!(v["stop"].is_object());
    let text = std::fs::read_to_string(&csv).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(
        lines[0],
        "t,phi,phi_d,phi_dd,tau1,tau2,F1,F2,theta1,theta2,theta1_d,theta2_d,theta1_dd,theta2_dd"
    );
    assert_eq!(lines.len(), 202);
    let t: Vec<f64> = lines[1..]
        .iter()
        .map(|l| l.split(',').next().unwrap().parse().unwrap())
        .collect();
    assert_eq!(t[0], 0.0);
    assert_eq!(*t.last().unwrap(), 2.0);
    for l in &lines[1..] {
        let f: Vec<f64> = l
            .split(',')
            .map(|field| field.parse().expect("every field is a number"))
            .collect();
        assert!(f.iter().all(|x| x.is_finite()));
        // The joints put the hand on the knob (l1 = l2 = l3 = 0.5), on the
        // branch θ2 ≥ 0.
        let (phi, th1, th2) = (f[1], f[8], f[9]);
        let hand = [
            -0.911 + 0.5 * th1.cos() + 0.5 * (th1 + th2).cos(),
            -0.911 + 0.5 * th1.sin() + 0.5 * (th1 + th2).sin(),
        ];
        let knob = [-0.5 * phi.cos(), -0.5 * phi.sin()];
        assert!((hand[0] - knob[0]).hypot(hand[1] - knob[1]) < 1e-10, "{l}");
        assert!(th2 >= 0.0);
    }
    // θ̇ is the derivative of θ: central differences over the 0.01 s grid.
    let rows: Vec<Vec<f64>> = lines[1..]
        .iter()
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    for k in 50..150 {
        for j in 0..2 {
            let fd = (rows[k + 1][8 + j] - rows[k - 1][8 + j]) / (rows[k + 1][0] - rows[k - 1][0]);
            let d = rows[k][10 + j];
            assert!(
                (fd - d).abs() <= 1e-3 * (1.0 + d.abs()),
                "θ̇{}: {fd} vs {d}",
                j + 1
            );
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
}
