//! One contract for every arm: the same commands on the paper's two-link
//! file and on a three-link rigid-arm file give the same statuses, exit
//! codes and JSON keys, and a run's JSON re-runs either.

use serde_json::Value;

use crate::support::{door_opt, params_path, scratch, stderr, stdout};

/// One arm's inputs to the table.
struct ArmCase {
    /// Files: free door, and one with a body (the closer door).
    file: &'static str,
    body: &'static str,
    /// --set options that give `body` a body, if it has none.
    body_sets: &'static [&'static str],
    ok: &'static str,
    tau_tiny: &'static str,
}

const ARMS: [ArmCase; 2] = [
    ArmCase {
        file: "paper.toml",
        body: "door-closer-robot.toml",
        body_sets: &[],
        ok: "--base=-0.911,-0.911",
        tau_tiny: "0.1,0.1",
    },
    ArmCase {
        file: "ur5e-planar.toml",
        body: "ur5e-planar-closer.toml",
        body_sets: &[
            "--set",
            "robot.base_radius=0.25",
            "--set",
            "arm.link_radius=0.04",
            "--set",
            "arm.hand_length=0.10",
            "--set",
            "door.width=0.5",
            "--set",
            "door.thickness=0.04",
            "--set",
            "room.wall=true",
        ],
        ok: "--base=-0.3,-0.9",
        tau_tiny: "0.1,0.1,0.1",
    },
];

/// `door-opt --params FILE [extra] args`: exit code and JSON (null where
/// stdout is not one JSON object).
fn run(file: &str, extra: &[&str], args: &[&str]) -> (Option<i32>, Value, String) {
    let p = params_path(file);
    let mut all = vec!["--params", p.to_str().unwrap()];
    all.extend(extra);
    all.extend(args);
    let o = door_opt(&all);
    let v = serde_json::from_str(&stdout(&o)).unwrap_or(Value::Null);
    (o.status.code(), v, stderr(&o))
}

fn keys(v: &Value) -> Vec<String> {
    let mut k: Vec<String> = v
        .as_object()
        .map(|o| o.keys().cloned().collect())
        .unwrap_or_default();
    k.sort();
    k
}

#[test]
fn every_arm_keeps_one_contract() {
    // (what, args for an arm, exit code, status of the base or best)
    type Args = fn(&ArmCase) -> Vec<&'static str>;
    let table: [(&str, Args, i32, &str); 6] = [
        ("an ok base", |a| vec!["optimize", a.ok, "--json"], 0, "ok"),
        (
            "an unreachable base",
            |_| vec!["optimize", "--base=3,3", "--json"],
            2,
            "",
        ),
        (
            "a torque limit no motion meets",
            |a| vec!["optimize", a.ok, "--json", "--tau-max", a.tau_tiny],
            1,
            "infeasible",
        ),
        (
            "a grid with a usable base",
            |_| vec!["grid", "--x=-1:0", "--y=-1:0", "--step", "0.5", "--json"],
            0,
            "best",
        ),
        (
            "a grid out of reach",
            |_| vec!["grid", "--x=3:4", "--y=3:4", "--step", "0.5", "--json"],
            2,
            "",
        ),
        (
            "a grid with no usable base",
            |a| {
                vec![
                    "grid",
                    "--x=-1:0",
                    "--y=-1:0",
                    "--step",
                    "0.5",
                    "--json",
                    "--tau-max",
                    a.tau_tiny,
                ]
            },
            1,
            "",
        ),
    ];
    for (what, args, code, status) in table {
        let mut shapes = Vec::new();
        for a in &ARMS {
            let (c, v, err) = run(a.file, &[], &args(a));
            assert_eq!(c, Some(code), "{}: {what}: {err}", a.file);
            match status {
                "" => {}
                // A grid's best point, where it has one.
                "best" => assert!(v["best"]["cost"].is_f64(), "{}: {what}: {v}", a.file),
                s => assert_eq!(v["status"], s, "{}: {what}: {v}", a.file),
            }
            if v.is_object() {
                assert!(v["version"].is_string(), "{}: {what}", a.file);
                assert!(v["params_resolved"].is_object(), "{}: {what}", a.file);
            }
            shapes.push(keys(&v));
        }
        assert_eq!(shapes[0], shapes[1], "{what}: the JSON keys differ by arm");
    }
    // The grid's JSON lists its points, for every arm.
    for a in &ARMS {
        let (_, v, _) = run(
            a.file,
            &[],
            &["grid", "--x=-1:0", "--y=-1:0", "--step", "0.5", "--json"],
        );
        let points = v["points"].as_array().expect("points");
        assert_eq!(points.len(), 9, "{}", a.file);
        assert!(points.iter().all(|p| p["status"].is_string()));
    }
    // A collision is a status with where and how deep, exit 1.
    for a in &ARMS {
        let (c, v, err) = run(
            a.body,
            a.body_sets,
            &["optimize", "--base=-0.2,-0.3", "--json"],
        );
        assert_eq!(c, Some(1), "{}: {err}", a.body);
        assert_eq!(v["status"], "collides", "{}: {v}", a.body);
        assert!(v["collides"]["depth"].as_f64().unwrap() > 0.0);
    }
}

#[test]
fn a_runs_json_re_runs_any_arm() {
    let dir = scratch("contract-rerun");
    for a in &ARMS {
        let (_, v, _) = run(a.file, &[], &["optimize", a.ok, "--json"]);
        let record = dir.join(format!("{}.json", a.file));
        std::fs::write(&record, v.to_string()).unwrap();
        let o = door_opt(&[
            "--params",
            record.to_str().unwrap(),
            "optimize",
            a.ok,
            "--json",
        ]);
        assert!(o.status.success(), "{}: {}", a.file, stderr(&o));
        let again: Value = serde_json::from_slice(&o.stdout).unwrap();
        assert_eq!(again["cost"], v["cost"], "{}", a.file);
        assert_eq!(
            again["peak_torque"].as_array().map(Vec::len),
            v["peak_torque"].as_array().map(Vec::len)
        );
    }
}
