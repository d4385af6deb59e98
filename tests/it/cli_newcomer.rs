//! What a newcomer meets through the real binary: absurd grids and sample
//! counts refused before anything is allocated, output that claims only
//! what it wrote, one exit-code rule, every output saying what it ran with,
//! and messages that name the actual problem.

use std::path::Path;

use serde_json::Value;

use crate::support::{door_opt, scratch, stderr, stdout};

/// S, as `door-opt singular --json` gives it.
fn s_location() -> [f64; 2] {
    let v: Value = serde_json::from_str(&crate::support::run_ok(&["singular", "--json"])).unwrap();
    [
        v["location"][0].as_f64().unwrap(),
        v["location"][1].as_f64().unwrap(),
    ]
}

fn refused(args: &[&str], want: &[&str]) -> String {
    let o = door_opt(args);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
    for w in want {
        assert!(err.contains(w), "{args:?}: {w:?} not in {err}");
    }
    assert!(o.stdout.is_empty(), "{args:?}: printed before refusing");
    err
}

#[test]
fn absurd_steps_are_refused_by_count_not_attempted() {
    fn g(step: &str) -> Vec<&str> {
        vec!["grid", "--x=-1:0", "--y=-1:0", "--step", step]
    }
    refused(&g("1e-6"), &["1.000e6 points", "along one axis"]);
    refused(&g("1e-5"), &["along one axis"]);
    refused(
        &g("1e-4"),
        &["100020001 points", "would take about", "--yes"],
    );
    refused(&g("5e-4"), &["4004001 points", "--yes"]);
    let e = refused(&g("1e-300"), &["1e-300 m is below"]);
    assert!(e.len() < 300, "a number printed in full: {e}");
    refused(&g("2"), &["larger than the x range", "only x = -1"]);
}

#[test]
fn huge_sample_counts_need_yes() {
    let dir = scratch("newcomer-samples");
    let csv = dir.join("big.csv");
    refused(
        &[
            "optimize",
            "--base=-0.9,-0.9",
            "--samples",
            "100000000",
            "--csv",
            csv.to_str().unwrap(),
        ],
        &["--samples 100000000", "--yes"],
    );
    assert!(!csv.exists());
}

#[test]
fn csv_is_written_only_for_a_solved_motion_and_only_claimed_then() {
    let dir = scratch("newcomer-csv");
    // Folded mid-motion: no motion at all.
    let fold = dir.join("fold.csv");
    let o = door_opt(&[
        "optimize",
        "--base=-0.3,-0.4",
        "--csv",
        fold.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(!fold.exists());
    assert!(
        stdout(&o).contains("no time histories written"),
        "{}",
        stdout(&o)
    );
    assert!(
        !stdout(&o)
            .lines()
            .any(|l| l.starts_with("time histories written")),
        "{}",
        stdout(&o)
    );
    let o = door_opt(&[
        "optimize",
        "--base=-0.3,-0.4",
        "--csv",
        fold.to_str().unwrap(),
        "--json",
    ]);
    let v: Value = serde_json::from_slice(&o.stdout).unwrap();
    assert!(v["csv"].is_null() && v["csv_note"].is_string(), "{v}");
    assert!(!fold.exists());
    // At S the rest-enforced motion exists: its histories are finite.
    let s = s_location();
    let at_s = dir.join("s.csv");
    let base = format!("--base={},{}", s[0], s[1]);
    let o = door_opt(&["optimize", &base, "--csv", at_s.to_str().unwrap(), "--json"]);
    let v: Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["status"], "singular");
    assert_eq!(v["csv"], at_s.to_str().unwrap());
    let text = std::fs::read_to_string(&at_s).unwrap();
    assert_eq!(text.lines().count(), 202);
    for line in text.lines().skip(1) {
        assert!(
            line.split(',')
                .all(|f| f.parse::<f64>().is_ok_and(f64::is_finite)),
            "{line}"
        );
    }
}

#[test]
fn output_paths_in_missing_folders_are_refused_before_the_solve() {
    let dir = scratch("newcomer-paths");
    let missing = dir.join("nonexistent/deeper/h.csv");
    refused(
        &[
            "optimize",
            "--base=-0.9,-0.9",
            "--csv",
            missing.to_str().unwrap(),
        ],
        &["does not exist"],
    );
    assert!(!dir.join("nonexistent").exists());
    refused(
        &[
            "optimize",
            "--base=-0.9,-0.9",
            "--csv",
            dir.to_str().unwrap(),
        ],
        &["is a folder"],
    );
    // A typo of an existing folder gets a suggestion.
    std::fs::create_dir_all(dir.join("results")).unwrap();
    let typo = dir.join("resutls/h.csv");
    refused(
        &[
            "optimize",
            "--base=-0.9,-0.9",
            "--csv",
            typo.to_str().unwrap(),
        ],
        &["did you mean", "results"],
    );
    let out = dir.join("nowhere/out");
    refused(
        &["reproduce", "--out", out.to_str().unwrap()],
        &["does not exist"],
    );
    refused(
        &["plot", "--out", out.to_str().unwrap()],
        &["does not exist"],
    );
    assert!(!dir.join("nowhere").exists());
}

#[test]
fn rest_cost_is_shown_and_the_exit_code_follows_one_rule() {
    let s = s_location();
    let base = format!("--base={},{}", s[0], s[1]);
    let o = door_opt(&["optimize", &base]);
    assert_eq!(o.status.code(), Some(1), "a singular base has no optimum");
    assert!(
        stdout(&o).contains("rest-enforced cost J = 10.22"),
        "{}",
        stdout(&o)
    );
    let o = door_opt(&["optimize", &base, "--json"]);
    assert_eq!(o.status.code(), Some(1));
    let v: Value = serde_json::from_slice(&o.stdout).unwrap();
    assert!(v["cost"].is_null());
    assert!(
        (v["rest_cost"].as_f64().unwrap() - 10.23).abs() < 0.01,
        "{v}"
    );
    // A one-point grid at the same base: the same rule, the same numbers.
    let (x, y) = (
        format!("--x={}:{}", s[0], s[0]),
        format!("--y={}:{}", s[1], s[1]),
    );
    let o = door_opt(&["grid", &x, &y, "--step", "0.1", "--json"]);
    assert_eq!(o.status.code(), Some(1));
    let g: Value = serde_json::from_slice(&o.stdout).unwrap();
    let p = &g["points"][0];
    assert_eq!(p["status"], "singular");
    // Grid coordinates are rounded to 1e−12 m, and next to S the cost moves
    // like the square root of the distance: the same to about 1e−6, or, where
    // the quadrature and the dense integral of that motion differ by more
    // than 1e−6 (the arm rests within 1e−12 m of stretched), no rest_cost
    // and both numbers in the reason.
    let text = o.stdout.clone();
    match p["rest_cost"].as_f64() {
        Some(a) => {
            let b = v["rest_cost"].as_f64().unwrap();
            assert!((a - b).abs() <= 1e-5 * b, "{a} vs {b}");
            assert_eq!(g["lowest_rest_cost"]["rest_cost"], p["rest_cost"]);
            let o = door_opt(&["grid", &x, &y, "--step", "0.1"]);
            assert!(
                stdout(&o).contains("lowest rest-enforced cost"),
                "{}",
                stdout(&o)
            );
        }
        None => {
            let why = p["reason"].as_str().unwrap();
            assert!(
                why.contains("could not be checked") && why.contains("dense integral"),
                "{}",
                String::from_utf8_lossy(&text)
            );
            assert!(g["lowest_rest_cost"].is_null());
        }
    }
    // An ok base exits 0.
    assert_eq!(
        door_opt(&["optimize", "--base=-0.9,-0.9"]).status.code(),
        Some(0)
    );
}

#[test]
fn outputs_record_what_they_ran_with_and_flags_are_honoured_or_refused() {
    let o = door_opt(&["--spline", "cubic", "optimize", "--base=-0.9,-0.9"]);
    let t = stdout(&o);
    assert!(t.contains("spline: cubic"), "{t}");
    // Cubic splines have only their knots free.
    let phi = t.lines().find(|l| l.starts_with("Phi = ")).unwrap();
    assert!(
        phi.contains("e_i = f_i = 0") && phi.matches(',').count() == 2,
        "{phi}"
    );
    let o = door_opt(&[
        "--spline",
        "cubic",
        "optimize",
        "--base=-0.9,-0.9",
        "--json",
    ]);
    let v: Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["spline"], "cubic");
    assert!(v["params"].as_str().unwrap().contains("paper.toml"));
    assert!(v["evaluator"]
        .as_str()
        .unwrap()
        .starts_with("generated::paper"));
    assert!(v.get("fmax").is_some());
    let g = door_opt(&["grid", "--x=-1:0", "--y=-1:0", "--step", "0.25", "--json"]);
    let g: Value = serde_json::from_slice(&g.stdout).unwrap();
    assert_eq!(g["spline"], "quintic");
    assert_eq!(g["grid"]["points"], 25);
    let params = Path::new(env!("CARGO_MANIFEST_DIR")).join("params/light-door.toml");
    refused(
        &["--params", params.to_str().unwrap(), "reproduce"],
        &["does not take --params"],
    );
    refused(
        &["--spline", "cubic", "reproduce"],
        &["does not take --spline"],
    );
    refused(
        &["--evaluator", "handwritten", "plot"],
        &["does not take --evaluator"],
    );
}

#[test]
fn peaks_are_named_for_what_they_are() {
    let o = door_opt(&["optimize", "--base=-0.911,-0.911", "--json"]);
    let v: Value = serde_json::from_slice(&o.stdout).unwrap();
    let norm = v["peak_force_norm"].as_f64().unwrap();
    let joint = v["peak_joint_torque"].as_f64().unwrap();
    let each = v["peak_torque"].as_array().unwrap();
    assert_eq!(each.len(), 2);
    assert_eq!(
        joint,
        each[0].as_f64().unwrap().max(each[1].as_f64().unwrap())
    );
    assert!(norm > 36.0 && norm < 37.0, "{norm}");
    // True maxima in t: the same with 201 or 4001 samples.
    let o = door_opt(&[
        "optimize",
        "--base=-0.911,-0.911",
        "--samples",
        "4001",
        "--json",
    ]);
    let w: Value = serde_json::from_slice(&o.stdout).unwrap();
    let fine = w["peak_force_norm"].as_f64().unwrap();
    assert!((fine - norm).abs() <= 1e-9 * norm, "{fine} vs {norm}");
    let t = stdout(&door_opt(&["optimize", "--base=-0.911,-0.911"]));
    assert!(
        t.contains("peak ||F|| = ") && t.contains("peak |tau1| = ") && t.contains("peak |tau2| = "),
        "{t}"
    );
    // Stop reasons in words, not JSON or Rust debug.
    let stop = t.lines().find(|l| l.starts_with("iterations:")).unwrap();
    assert!(stop.contains("stop: converged"), "{stop}");
    assert!(!stop.contains('{') && !stop.contains("Converged"), "{stop}");
}

#[test]
fn messages_name_the_actual_problem() {
    refused(
        &["grid", "--x=-1:0:1", "--y=-1:0", "--step", "0.1"],
        &["MIN:MAX", "3 part"],
    );
    refused(
        &["optimize", "--base", "-0.9,-0.9,0.1"],
        &["X,Y", "3 number"],
    );
    refused(
        &["optimize", "--base=-0.9,-0.9", "--fmax", "1e400"],
        &["not a finite number"],
    );
    let o = door_opt(&["optimize", "--base=1e300,1e300"]);
    assert_eq!(o.status.code(), Some(2));
    let all = format!("{}{}", stdout(&o), stderr(&o));
    assert!(
        all.contains("1e300") && !all.contains("0000000000"),
        "{all}"
    );
    let help = stdout(&door_opt(&["singular", "--help"]));
    assert!(help.contains("--json") && help.contains("JSON"), "{help}");
}

#[test]
fn a_heading_says_what_it_does_and_one_in_degrees_is_flagged() {
    use crate::support::door_opt_json;
    let base = "--base=-0.911,-0.911";
    // Without joint ranges the heading changes nothing, and says so.
    let o = door_opt(&["optimize", base, "--heading", "90"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let (out, err) = (stdout(&o), stderr(&o));
    assert!(
        out.contains("base heading: no effect without joint ranges"),
        "{out}"
    );
    assert!(
        err.contains("warning") && err.contains("radians") && err.contains("1.5708 rad"),
        "{err}"
    );
    let v = door_opt_json(&["optimize", base, "--heading", "90", "--json"]);
    let v0 = door_opt_json(&["optimize", base, "--json"]);
    assert_eq!(v["arm"]["heading_matters"], false, "{v}");
    assert_eq!(v["cost"], v0["cost"]);
    // A heading in radians draws no warning; with joint ranges it matters.
    let ranges = ["--set", "arm.joint_min=-3,0", "--set", "arm.joint_max=3,3"];
    let o = door_opt(&[&ranges[..], &["optimize", base, "--heading", "1", "--json"]].concat());
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(!stderr(&o).contains("warning"), "{}", stderr(&o));
    let v: Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["arm"]["heading_matters"], true, "{v}");
    let o = door_opt(
        &[
            &ranges[..],
            &[
                "grid",
                "--x=-1:0",
                "--y=-1:0",
                "--step",
                "0.5",
                "--heading=-400",
            ],
        ]
        .concat(),
    );
    assert!(stderr(&o).contains("more than a turn"), "{}", stderr(&o));
}

#[test]
fn sweep_headers_describe_the_scenarios_not_the_base_file() {
    let grid = ["grid", "--x=-1:0", "--y=-1:0", "--step", "0.5"];
    let o = crate::support::run_ok(&[&grid[..], &["--vary", "door.closer.preload=0,5"]].concat());
    let door = o.lines().find(|l| l.starts_with("door:")).unwrap();
    assert!(
        door.contains("1 of 2 free, 1 with a closer") && !door.contains("free door (no closer"),
        "{o}"
    );
    assert!(door.contains("8 with a closer"), "{door}");
    assert!(o.contains("continued: 1 of 2 scenarios"), "{o}");
    let o = crate::support::run_ok(&[&grid[..], &["--vary", "door.closer.preload=5,9"]].concat());
    let door = o.lines().find(|l| l.starts_with("door:")).unwrap();
    assert!(
        door.contains("0 of 2 free") && !door.contains("1 start per solve;"),
        "{door}"
    );
    let o = door_opt(&[
        "optimize",
        "--base=-0.9,-0.9",
        "--vary",
        "door.closer.preload=0,5",
    ]);
    let out = stdout(&o);
    let door = out.lines().find(|l| l.starts_with("door:")).unwrap();
    assert!(door.contains("1 with a closer"), "{out}");
    // All free: the one door, said to hold for every scenario.
    let o = crate::support::run_ok(&[&grid[..], &["--vary", "door.mass=15,32.1"]].concat());
    assert!(o.contains("free door (no closer, no friction)") && o.contains("(every scenario)"));
}

#[test]
fn a_grid_without_a_best_point_says_what_happened() {
    let closer = crate::support::params_path("door-closer.toml");
    let args = [
        "--params",
        closer.to_str().unwrap(),
        "grid",
        "--x=-1:0",
        "--y=-1:0",
        "--step",
        "0.25",
        "--tau-max",
        "1.8,3.5",
    ];
    let o = door_opt(&args);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let v: Value =
        serde_json::from_slice(&door_opt(&[&args[..], &["--json"]].concat()).stdout).unwrap();
    let infeasible = v["counts"]["infeasible"].as_u64().unwrap();
    assert!(infeasible > 0 && v["best"].is_null(), "{v}");
    let out = stdout(&o);
    assert!(
        out.contains(&format!(
            "none of the {infeasible} solved bases is feasible"
        )),
        "{out}"
    );
    assert!(!out.contains("could be solved"), "{out}");
}

#[test]
fn a_refinement_stopped_at_the_reach_limit_says_it_is_on_the_boundary() {
    // From (-0.6, -0.95) the refinement runs into the outer reach limit
    // near S with J still falling.
    let edge = [
        "grid",
        "--x=-0.6:-0.3",
        "--y=-1:-0.9",
        "--step",
        "0.05",
        "--refine",
    ];
    let v: Value =
        serde_json::from_str(&crate::support::run_ok(&[&edge[..], &["--json"]].concat())).unwrap();
    let r = &v["refined"];
    assert_eq!(r["on_boundary"], true, "{r}");
    assert!(
        r["boundary"].as_str().unwrap().contains("reach limit"),
        "{r}"
    );
    let text = crate::support::run_ok(&edge);
    assert!(
        text.contains("refined point:")
            && text.contains("on the boundary")
            && !text.contains("refined optimum"),
        "{text}"
    );
    // The paper's refined optimum is inside.
    let fine = [
        "grid",
        "--x=-0.925:-0.875",
        "--y=-0.925:-0.875",
        "--step",
        "0.025",
        "--refine",
    ];
    let v: Value =
        serde_json::from_str(&crate::support::run_ok(&[&fine[..], &["--json"]].concat())).unwrap();
    assert_eq!(v["refined"]["on_boundary"], false, "{v}");
    assert!(v["refined"]["boundary"].is_null());
    assert!(crate::support::run_ok(&fine).contains("refined optimum:"));
}
