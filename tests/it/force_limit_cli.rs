//! `--fmax` through the real binary: honest statuses, exit codes, finite
//! JSON, and CSV histories that respect the limit.

use std::path::PathBuf;

use crate::support::{door_opt, text};

/// A file path in this module's scratch folder.
fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("door-it-{}-fl-cli", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

/// Every number in a JSON value is finite (serde_json has no NaN, but a
/// value could still be absurd), and every status is one of the six.
fn check_json(v: &serde_json::Value) {
    match v {
        serde_json::Value::Number(n) => assert!(n.as_f64().unwrap().is_finite()),
        serde_json::Value::Array(a) => a.iter().for_each(check_json),
        serde_json::Value::Object(m) => {
            if let Some(s) = m.get("status").and_then(|s| s.as_str()) {
                assert!(
                    [
                        "ok",
                        "unreachable",
                        "singular",
                        "failed",
                        "infeasible",
                        "unresolved"
                    ]
                    .contains(&s),
                    "{s}"
                );
            }
            m.values().for_each(check_json);
        }
        _ => {}
    }
}

#[test]
fn an_impossible_limit_is_infeasible_with_exit_1() {
    let o = door_opt(&["optimize", "--base=-0.9,-0.9", "--fmax", "10"]);
    assert_eq!(o.status.code(), Some(1), "{}", text(&o));
    let t = text(&o);
    assert!(
        t.contains("infeasible") && t.contains("smallest F_max that would do is 14.3"),
        "{t}"
    );
    let o = door_opt(&["optimize", "--base=-0.9,-0.9", "--fmax", "10", "--json"]);
    assert_eq!(o.status.code(), Some(1));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["status"], "infeasible");
    assert_eq!(v["fmax"], 10.0);
    let min = v["min_fmax"].as_f64().unwrap();
    assert!(min > 10.0 && min < 20.0, "{min}");
    // A whole grid too, for the cubic splines (whose bound is higher).
    let o = door_opt(&[
        "--spline", "cubic", "grid", "--x=-1:0", "--y=-1:0", "--step", "0.25", "--fmax", "15",
    ]);
    assert_eq!(o.status.code(), Some(1), "{}", text(&o));
    assert!(
        text(&o).contains("infeasible at every usable base"),
        "{}",
        text(&o)
    );
}

#[test]
fn a_negative_limit_is_bad_usage() {
    for bad in ["-20", "0", "nan"] {
        let o = door_opt(&[
            "grid",
            "--x=-1:0",
            "--y=-1:0",
            "--step",
            "0.5",
            &format!("--fmax={bad}"),
        ]);
        assert_eq!(o.status.code(), Some(2), "{bad}: {}", text(&o));
        assert!(
            text(&o).contains("must be a positive number of newtons"),
            "{}",
            text(&o)
        );
    }
}

#[test]
fn a_limited_grid_reports_only_honest_statuses_and_finite_numbers() {
    let o = door_opt(&[
        "grid", "--x=-1:0", "--y=-1:0", "--step", "0.1", "--fmax", "20", "--json",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    check_json(&v);
    assert_eq!(v["fmax"], 20.0);
    let pts = v["points"].as_array().unwrap();
    assert_eq!(pts.len(), 121);
    for p in pts {
        let ok = p["status"] == "ok";
        assert_eq!(ok, p["cost"].is_number(), "{p}");
        assert_eq!(ok, p["reason"].is_null(), "{p}");
    }
    assert!(v["best"]["cost"].as_f64().unwrap() > 0.0);
}

#[test]
fn limited_csv_histories_keep_the_limit() {
    let csv = scratch("limited.csv");
    let o = door_opt(&[
        "optimize",
        "--base=-0.91,-0.909",
        "--fmax",
        "20",
        "--samples",
        "4001",
        "--csv",
        csv.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    assert!(text(&o).contains("F_max = 20 N"));
    let body = std::fs::read_to_string(&csv).unwrap();
    let mut peak = 0.0f64;
    for line in body.lines().skip(1) {
        let f: Vec<f64> = line.split(',').map(|x| x.parse().unwrap()).collect();
        peak = peak.max(f[6].hypot(f[7]));
    }
    assert!(peak <= 20.0 * (1.0 + 1e-9) && peak > 19.9, "{peak}");
}
