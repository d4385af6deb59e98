//! Bad input through the real `door-opt` binary: a clear message naming
//! what is wrong, exit code 2, and no output file left behind.

use std::path::Path;

use crate::support::{door_opt, scratch, stderr, PAPER};

/// Runs `optimize --csv` with a params file and checks the refusal.
fn refuses_params(name: &str, text: &str, want: &[&str]) {
    let dir = scratch(name);
    let file = dir.join("bad.toml");
    std::fs::write(&file, text).unwrap();
    let csv = dir.join("out.csv");
    let o = door_opt(&[
        "--params",
        file.to_str().unwrap(),
        "optimize",
        "--base=-0.9,-0.9",
        "--csv",
        csv.to_str().unwrap(),
    ]);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{name}: {err}");
    assert!(
        err.contains("bad.toml"),
        "{name}: the message names the file: {err}"
    );
    for w in want {
        assert!(err.contains(w), "{name}: expected {w:?} in {err:?}");
    }
    assert!(!csv.exists(), "{name}: no output on bad input");
    let _ = std::fs::remove_dir_all(&dir);
}

fn edit(from: &str, to: &str) -> String {
    assert!(PAPER.contains(from), "{from}");
    PAPER.replacen(from, to, 1)
}

#[test]
fn bad_params_files_are_refused_naming_the_field() {
    let cases: Vec<(&str, String, Vec<&str>)> = vec![
        ("not-toml", "name = [".into(), vec!["not valid TOML"]),
        (
            "missing-key",
            edit("l1 = 0.5 ", ""),
            vec!["missing key", "arm.l1"],
        ),
        (
            "unknown-key",
            edit("m2 = 1.55", "m2 = 1.55\nm3 = 2.0"),
            vec!["unknown key", "arm.m3"],
        ),
        (
            "wrong-type",
            edit("m1 = 6.19", "m1 = \"heavy\""),
            vec!["arm.m1", "wrong type"],
        ),
        (
            // A zero-length link is admitted (N-link arms); a negative one not.
            "negative-length",
            edit("l2 = 0.5 ", "l2 = -0.5 "),
            vec!["arm.l2", "positive"],
        ),
        (
            "negative-mass",
            edit("mass = 32.1", "mass = -32.1"),
            vec!["door.mass", "positive"],
        ),
        (
            "nan-inertia",
            edit("i1 = 0.129", "i1 = nan"),
            vec!["arm.i1", "finite"],
        ),
        (
            "zero-inertia",
            edit("inertia = 2.51", "inertia = 0.0"),
            vec!["door.inertia", "positive"],
        ),
        (
            "com-outside",
            edit("c2 = 0.25", "c2 = 0.75"),
            vec!["arm.c2", "outside its link"],
        ),
        (
            "door-com-outside",
            edit("com = 0.25", "com = 0.6"),
            vec!["door.com", "outside"],
        ),
        (
            "zero-duration",
            edit("duration = 2.0", "duration = 0.0"),
            vec!["task.duration", "positive"],
        ),
        (
            "negative-angle",
            edit("final_angle = 1.5707963267948966", "final_angle = -1.0"),
            vec!["task.final_angle"],
        ),
        (
            "angle-too-large",
            edit("final_angle = 1.5707963267948966", "final_angle = 3.5"),
            vec!["task.final_angle", "pi"],
        ),
        (
            "zero-segments",
            edit("segments = 4", "segments = 0"),
            vec!["task.segments"],
        ),
        (
            "huge-segments",
            edit("segments = 4", "segments = 100000"),
            vec!["task.segments", "between 1 and"],
        ),
    ];
    for (name, text, want) in cases {
        refuses_params(name, &text, &want);
    }
}

#[test]
fn a_missing_params_file_is_named() {
    let o = door_opt(&["--params", "/nonexistent/arm.toml", "singular"]);
    assert_eq!(o.status.code(), Some(2));
    let err = stderr(&o);
    assert!(
        err.contains("/nonexistent/arm.toml") && err.contains("cannot read"),
        "{err}"
    );
}

#[test]
fn bad_grids_are_refused() {
    let cases: [(&[&str], &str); 5] = [
        (&["grid", "--x=-1:0", "--y=-1:0", "--step", "0"], "step"),
        (&["grid", "--x=-1:0", "--y=-1:0", "--step=-0.1"], "step"),
        (
            &["grid", "--x", "0:-1", "--y=-1:0", "--step", "0.1"],
            "greater than MAX",
        ),
        (
            &["grid", "--x", "a:b", "--y=-1:0", "--step", "0.1"],
            "not a finite number",
        ),
        (
            &["grid", "--x=-1:0", "--y=-1:0", "--step", "0.0001"],
            "--yes",
        ),
    ];
    for (args, want) in cases {
        let o = door_opt(args);
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(want), "{args:?}: expected {want:?} in {err:?}");
    }
}

#[test]
fn a_huge_grid_says_how_long_it_would_take() {
    let o = door_opt(&["grid", "--x=-1:0", "--y=-1:0", "--step", "0.0001", "--json"]);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        err.contains("would take about") && (err.contains("hours") || err.contains("minutes")),
        "{err}"
    );
    assert!(o.stdout.is_empty(), "nothing on stdout when refused");
}

#[test]
fn bad_usage_exits_2() {
    for args in [
        &["optimize", "--base", "abc"][..],
        &["optimize", "--base=-0.9,-0.9", "--fmax=-1"][..],
        &["optimize", "--base=-0.9,-0.9", "--fmax", "nan"][..],
        &["optimize"][..],
        &["no-such-command"][..],
    ] {
        let o = door_opt(args);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        assert!(!stderr(&o).is_empty());
    }
}

#[test]
fn plot_without_a_reproduction_is_a_clear_error() {
    let dir = scratch("plot");
    let o = door_opt(&["plot", "--out", dir.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("figures.json"), "{}", stderr(&o));
    assert!(!Path::new(&dir.join("figures")).exists());
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn out_of_reach_inputs_are_bad_input() {
    let o = door_opt(&["optimize", "--base", "3,3", "--json"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("unreachable"), "{}", stderr(&o));
    let o = door_opt(&["grid", "--x", "5:6", "--y", "5:6", "--step", "0.1"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("can reach the knob's whole path"),
        "{}",
        stderr(&o)
    );
}

#[test]
fn set_puts_a_value_over_the_params_file_or_says_what_is_wrong() {
    use crate::support::{door_opt, door_opt_json, stderr};
    let v = door_opt_json(&[
        "--params",
        crate::support::params_path("door-closer.toml")
            .to_str()
            .unwrap(),
        "--set",
        "door.closer.preload=26",
        "singular",
        "--json",
    ]);
    assert_eq!(v["holds"][0]["door_load"].as_f64(), Some(26.0), "{v}");
    let o = door_opt_json(&[
        "--set",
        "door.closer.preload=5",
        "optimize",
        "--base=-0.45,-0.05",
        "--json",
        "--starts",
        "1",
    ]);
    assert_eq!(o["door"]["closer"]["preload"].as_f64(), Some(5.0));
    assert!(
        o["params"]
            .as_str()
            .unwrap()
            .contains("door.closer.preload = 5"),
        "{o}"
    );
    for (arg, says) in [
        ("door.closr.preload=3", "unknown key `door.closr`"),
        ("door.closer.preload=-3", "must be positive or zero"),
        ("task.segments=2.5", "`task.segments` has the wrong type"),
        ("arm.l1", "expected section.key=value"),
        ("arm.l1=nan", "not a finite number"),
    ] {
        let out = door_opt(&["--set", arg, "optimize", "--base=-0.9,-0.9"]);
        assert_eq!(out.status.code(), Some(2), "{arg}");
        let e = stderr(&out);
        assert!(e.contains(says) && e.contains("--set"), "{arg}: {e}");
    }
    let out = door_opt(&["--set", "door.closer.preload=5", "reproduce"]);
    assert_eq!(out.status.code(), Some(2));
}

#[test]
fn arm_limit_options_are_checked_and_recorded() {
    use crate::support::{door_opt, door_opt_json, stderr};
    for (args, says) in [
        (vec!["--tau-max", "1.8"], "need two positive numbers"),
        (vec!["--tau-max", "1.8,-3"], "need two positive numbers"),
        (vec!["--tau-max", "a,b"], "need two positive numbers"),
        (vec!["--heading", "north"], "need an angle in rad or `any`"),
        (vec!["--heading", "inf"], "need an angle in rad or `any`"),
    ] {
        let mut a = vec!["optimize", "--base=-0.9,-0.9"];
        a.extend(args.iter().copied());
        let out = door_opt(&a);
        assert_eq!(out.status.code(), Some(2), "{a:?}");
        assert!(stderr(&out).contains(says), "{a:?}: {}", stderr(&out));
    }
    for (set, says) in [
        ("arm.torque_max=0,3", "arm.torque_max[0]"),
        ("arm.joint_min=1,0", "arm.joint_max[0]"),
    ] {
        let out = door_opt(&[
            "--set",
            set,
            "--set",
            "arm.joint_max=0.5,3",
            "optimize",
            "--base=-0.9,-0.9",
        ]);
        assert_eq!(out.status.code(), Some(2), "{set}");
        assert!(stderr(&out).contains(says), "{set}: {}", stderr(&out));
    }
    let v = door_opt_json(&[
        "optimize",
        "--base=-0.911,-0.911",
        "--tau-max",
        "1.8,3.5",
        "--json",
    ]);
    assert_eq!(v["arm"]["torque_max"][1].as_f64(), Some(3.5), "{v}");
    assert_eq!(v["status"], "ok");
    let t = &v["torque"];
    assert!(
        t["scale"].as_f64().unwrap() < 1.0 && t["peak"].as_f64().unwrap() <= 1.0 + 1e-9,
        "{t}"
    );
    // A base out of its joint range: exit 1 with the status and the joint.
    let out = door_opt(&[
        "--set",
        "arm.joint_min=-3,0.5",
        "--set",
        "arm.joint_max=3,3",
        "optimize",
        "--base=-0.9,-0.9",
        "--json",
    ]);
    assert_eq!(out.status.code(), Some(1));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["status"], "out_of_range");
    assert!(v["reason"].as_str().unwrap().contains("θ2"), "{v}");
}

#[test]
fn params_ranges_doc_matches_the_code() {
    let doc =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/docs/params.md")).unwrap();
    let table = doc
        .split("<!-- ranges -->")
        .nth(1)
        .and_then(|t| t.split("<!-- /ranges -->").next())
        .expect("docs/params.md has the ranges table");
    let rows: Vec<String> = table
        .lines()
        .filter(|l| l.starts_with("| `"))
        .map(str::to_owned)
        .collect();
    let want: Vec<String> = door::params::RANGES
        .iter()
        .map(|r| format!("| `{}` | {} |", r.key, r.text()))
        .collect();
    assert_eq!(
        rows, want,
        "docs/params.md's table is not params/src/ranges.rs"
    );
}

/// Whether `s` holds a run of more than 17 digits (a number printed in full).
fn has_long_number(s: &str) -> bool {
    let mut run = 0;
    s.chars().any(|c| {
        run = if c.is_ascii_digit() { run + 1 } else { 0 };
        run > 17
    })
}

#[test]
fn values_outside_their_plausible_range_are_refused_naming_field_and_range() {
    let cases: &[(&[&str], &[&str])] = &[
        (
            &["--set", "door.closer.preload=1e300"],
            &["`door.closer.preload` = 1e300", "[0, 500] N m"],
        ),
        (
            &["--set", "door.mass=1e300"],
            &["`door.mass` = 1e300", "[1e-6, 100000] kg"],
        ),
        (
            &["--set", "door.mass=1e-300"],
            &["`door.mass` = 1e-300", "plausible range"],
        ),
        (
            &["--set", "arm.joint_max=180,3"],
            &["`arm.joint_max[0]` = 180", "rad"],
        ),
        (
            &["--set", "task.duration=1e-300"],
            &["`task.duration`", "[0.01, 10000] s"],
        ),
        (
            &["--vary", "door.mass=15,1e300"],
            &["`door.mass` = 1e300", "--vary"],
        ),
        (
            &["--tau-max", "1e300,1e300"],
            &["--tau-max", "1e300", "[0.001, 100000] N m"],
        ),
        (
            &["--tau-max", "1e-300,1"],
            &["--tau-max", "1e-300", "[0.001, 100000] N m"],
        ),
        (&["--fmax", "1e300"], &["--fmax 1e300", "at most 1000000"]),
        (&["--heading", "1e300"], &["--heading", "[-1000, 1000] rad"]),
    ];
    for (extra, says) in cases {
        let (global, local): (Vec<&str>, Vec<&str>) = if extra[0] == "--set" {
            (extra.to_vec(), vec![])
        } else {
            (vec![], extra.to_vec())
        };
        let mut args = global;
        args.extend(["optimize", "--base=-0.911,-0.911"]);
        args.extend(local);
        let o = door_opt(&args);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        let e = stderr(&o);
        for s in *says {
            assert!(e.contains(s), "{args:?}: wants {s:?} in {e}");
        }
        assert!(!has_long_number(&e), "{args:?}: {e}");
        assert!(o.stdout.is_empty(), "{args:?} solved first");
    }
}

#[test]
fn the_ranges_admit_the_papers_cases_and_a_massless_zero_length_link() {
    use crate::support::{params_path, run_ok, text};
    // The light door (3.87 g), a 10 t door (Sec. VI-B's largest mass) and
    // the largest one the range admits.
    let light = params_path("light-door.toml");
    run_ok(&[
        "--params",
        light.to_str().unwrap(),
        "optimize",
        "--base=-0.826,-0.894",
    ]);
    run_ok(&["--set", "door.mass=10000", "singular"]);
    run_ok(&["--set", "door.mass=100000", "singular"]);
    // A massless, zero-length first link: a valid model, on which no base
    // of a two-link arm works; no NaN or infinity in any output.
    let link = [
        "--set", "arm.l1=0", "--set", "arm.c1=0", "--set", "arm.m1=0", "--set", "arm.i1=0",
    ];
    for cmd in [
        vec!["singular"],
        vec!["singular", "--json"],
        vec!["grid", "--x=-1:0", "--y=-1:0", "--step", "0.1"],
        vec!["grid", "--x=-1:0", "--y=-1:0", "--step", "0.1", "--json"],
    ] {
        let mut args = link.to_vec();
        args.extend(cmd.iter().copied());
        let o = door_opt(&args);
        assert!(
            matches!(o.status.code(), Some(0 | 1)),
            "{args:?}: {}",
            text(&o)
        );
        let t = text(&o);
        let words: Vec<&str> = t.split(|c: char| !c.is_ascii_alphanumeric()).collect();
        for bad in ["NaN", "nan", "inf", "Infinity"] {
            assert!(!words.contains(&bad), "{args:?}: {bad} in {t}");
        }
        assert!(!t.contains("panicked"), "{t}");
    }
    let s = run_ok(&[&link[..], &["singular"]].concat());
    assert!(
        s.contains("VI-B") && s.contains("not defined for this arm"),
        "{s}"
    );
    // Massless links of positive length: the door alone costs torque.
    let massless = [
        "--set", "arm.m1=0", "--set", "arm.i1=0", "--set", "arm.m2=0", "--set", "arm.i2=0",
    ];
    let v = crate::support::door_opt_json(
        &[
            &massless[..],
            &["optimize", "--base=-0.911,-0.911", "--json"],
        ]
        .concat(),
    );
    assert!(v["cost"].as_f64().unwrap() > 0.0, "{v}");
}

#[test]
fn repeated_or_pointless_sweep_and_set_options_are_refused() {
    let grid = ["grid", "--x=-1:0", "--y=-1:0", "--step", "0.5"];
    let cases: &[(&[&str], &[&str])] = &[
        (
            &[
                "--set",
                "door.mass=10",
                "--set",
                "door.mass=20",
                "optimize",
                "--base=-0.9,-0.9",
            ],
            &["--set door.mass", "set twice"],
        ),
        (
            &[&grid[..], &["--vary", "door.mass=10,10"]].concat(),
            &["door.mass", "10 is given twice"],
        ),
        (
            &[
                "optimize",
                "--base=-0.9,-0.9",
                "--vary",
                "door.mass=10,20,10",
            ],
            &["given twice"],
        ),
        (
            &[
                &["--set", "door.mass=5"][..],
                &grid[..],
                &["--vary", "door.mass=10,20"],
            ]
            .concat(),
            &["--vary door.mass and --set door.mass"],
        ),
        (
            &[&grid[..], &["--vary", "door.mass=10", "--robust", "regret"]].concat(),
            &["--robust needs at least 2 scenarios", "give 1"],
        ),
        (
            &["--set", "name=foo", "optimize", "--base=-0.9,-0.9"],
            &["`name` takes a string"],
        ),
        (
            &["--set", "door.mass=heavy", "optimize", "--base=-0.9,-0.9"],
            &["`door.mass` takes a number in [1e-6, 100000] kg"],
        ),
        (
            &[
                "--set",
                "arm.joint_min=1,2,3",
                "optimize",
                "--base=-0.9,-0.9",
            ],
            &["`arm.joint_min` = 3 values: takes 2 values, one per joint"],
        ),
        (
            &["--set", "arm.joint_max=1", "optimize", "--base=-0.9,-0.9"],
            &["`arm.joint_max` = 1 value: takes 2 values, one per joint"],
        ),
    ];
    for (args, says) in cases {
        let o = door_opt(args);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        let e = stderr(&o);
        for s in *says {
            assert!(e.contains(s), "{args:?}: wants {s:?} in {e}");
        }
        assert!(!e.contains("expected fewer elements"), "{e}");
        assert!(o.stdout.is_empty(), "{args:?} solved first");
    }
}
