//! What the binary writes, and how: to a closed pipe, into unwritable or
//! fresh folders, with the umask's modes, and the record that lets a run
//! be re-run from its JSON.

use std::os::unix::process::ExitStatusExt;
use std::process::{Command, Stdio};

use crate::support::*;

/// Runs `door-opt args` with stdout (or stderr) a pipe whose read end is
/// closed before the binary starts; its exit status and what it wrote to
/// the other one.
fn closed_pipe(args: &[&str], close_stderr: bool) -> (std::process::ExitStatus, String) {
    let (reader, writer) = std::io::pipe().unwrap();
    drop(reader);
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_door-opt"));
    cmd.args(args);
    if close_stderr {
        cmd.stderr(writer).stdout(Stdio::piped());
    } else {
        cmd.stdout(writer).stderr(Stdio::piped());
    }
    let o = cmd.output().expect("run door-opt");
    let other = if close_stderr { o.stdout } else { o.stderr };
    (o.status, String::from_utf8_lossy(&other).into_owned())
}

#[test]
fn a_closed_pipe_ends_the_run_quietly() {
    let cases: &[(&[&str], bool)] = &[
        (&["singular", "--json"], false),
        (&["optimize", "--base=-0.911,-0.911"], false),
        (
            &["grid", "--x=-1:0", "--y=-1:0", "--step", "0.25", "--json"],
            false,
        ),
        // An error message to a closed stderr.
        (&["optimize", "--base=5,5"], true),
    ];
    for (args, close_stderr) in cases {
        let (status, other) = closed_pipe(args, *close_stderr);
        assert!(!other.contains("panicked"), "{args:?}: {other}");
        assert_eq!(
            status.signal(),
            Some(libc_sigpipe()),
            "{args:?}: {status:?}, {other}"
        );
    }
}

/// SIGPIPE's number on the platforms the project runs on.
fn libc_sigpipe() -> i32 {
    13
}

#[test]
fn an_unwritable_output_path_is_refused_before_any_solve() {
    // procfs and sysfs refuse new files even to root.
    let cases: &[(&[&str], &str)] = &[
        (
            &["optimize", "--base=-0.911,-0.911", "--csv", "/proc/x.csv"],
            "--csv /proc/x.csv",
        ),
        (
            &[
                "grid",
                "--x=-1:0",
                "--y=-1:0",
                "--step",
                "0.5",
                "--vary",
                "door.mass=15,32.1",
                "--plot",
                "/sys/dplot",
            ],
            "--plot /sys/dplot",
        ),
        (
            &[
                "grid",
                "--x=-1:0",
                "--y=-1:0",
                "--step",
                "0.5",
                "--plot",
                "/sys/gplot",
            ],
            "--plot /sys/gplot",
        ),
        (&["reproduce", "--out", "/proc/out"], "--out /proc/out"),
        (&["plot", "--out", "/sys"], "--out /sys"),
    ];
    for (args, named) in cases {
        let o = door_opt(args);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", text(&o));
        let err = stderr(&o);
        assert!(
            err.contains(named) && err.contains("cannot write"),
            "{args:?}: {err}"
        );
        assert!(
            stdout(&o).is_empty(),
            "{args:?} computed first: {}",
            stdout(&o)
        );
    }
    let left: Vec<_> = std::fs::read_dir("/proc")
        .unwrap()
        .flatten()
        .filter(|e| e.file_name().to_string_lossy().starts_with(".door-opt"))
        .collect();
    assert!(left.is_empty(), "{left:?}");
}

#[test]
fn the_writability_probe_leaves_nothing_behind() {
    let dir = scratch("probe");
    let csv = dir.join("h.csv");
    run_ok(&[
        "optimize",
        "--base=-0.911,-0.911",
        "--csv",
        csv.to_str().unwrap(),
    ]);
    let out = dir.join("out");
    run_ok(&[
        "grid",
        "--x=-1:0",
        "--y=-1:0",
        "--step",
        "0.5",
        "--vary",
        "door.mass=15,32.1",
        "--plot",
        out.to_str().unwrap(),
    ]);
    let mut names: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .flatten()
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    assert_eq!(names, ["h.csv", "out"]);
    assert!(std::fs::read_dir(&out)
        .unwrap()
        .flatten()
        .all(|e| !e.file_name().to_string_lossy().starts_with('.')));
}

/// The mode of every file under `dir`.
fn modes(dir: &std::path::Path) -> Vec<(String, u32)> {
    use std::os::unix::fs::PermissionsExt;
    let mut out = Vec::new();
    for e in std::fs::read_dir(dir).unwrap().flatten() {
        let p = e.path();
        if p.is_dir() {
            out.extend(modes(&p));
        } else {
            out.push((
                p.display().to_string(),
                p.metadata().unwrap().permissions().mode() & 0o777,
            ));
        }
    }
    out
}

#[test]
fn output_files_get_the_mode_the_umask_gives() {
    for (umask, want) in [("022", 0o644), ("027", 0o640), ("002", 0o664)] {
        let dir = scratch(&format!("umask-{umask}"));
        let csv = dir.join("h.csv");
        let plot = dir.join("plot");
        let script = format!(
            "umask {umask} && \"$0\" optimize --base=-0.911,-0.911 --csv '{}' && \
             \"$0\" grid --x=-1:0 --y=-1:0 --step 0.5 --vary door.mass=15,32.1 --plot '{}'",
            csv.display(),
            plot.display()
        );
        let o = Command::new("sh")
            .args(["-c", &script, env!("CARGO_BIN_EXE_door-opt")])
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", text(&o));
        let got = modes(&dir);
        assert!(got.len() >= 3, "{got:?}");
        for (path, mode) in got {
            assert_eq!(mode, want, "umask {umask}: {path} is {mode:o}");
        }
    }
}

#[test]
fn the_csv_has_continuous_joint_angles() {
    // From (-0.3, 0.3) the arm points along -x mid-motion, where atan2's
    // theta1 would jump from pi to -pi.
    let dir = scratch("theta");
    let csv = dir.join("h.csv");
    run_ok(&[
        "optimize",
        "--base=-0.3,0.3",
        "--csv",
        csv.to_str().unwrap(),
    ]);
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    let (c1, c2) = (col("theta1"), col("theta2"));
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|f| f.parse().unwrap()).collect())
        .collect();
    let th1: Vec<f64> = rows.iter().map(|r| r[c1]).collect();
    let (lo, hi) = th1
        .iter()
        .fold((f64::MAX, f64::MIN), |(a, b), v| (a.min(*v), b.max(*v)));
    assert!(
        lo < std::f64::consts::PI && hi > std::f64::consts::PI,
        "{lo} {hi}"
    );
    for k in 1..rows.len() {
        for c in [c1, c2] {
            let jump = (rows[k][c] - rows[k - 1][c]).abs();
            assert!(jump < 0.1, "column {c} jumps by {jump} at row {k}");
        }
    }
}

#[test]
fn a_run_records_version_params_hash_and_table_and_reruns_from_its_json() {
    // The hash is SHA-256 (the FIPS 180-2 test vector), of the file's bytes.
    assert_eq!(
        door::params::sha256(b"abc"),
        "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad"
    );
    let closer = params_path("door-closer.toml");
    let first = [
        "--params",
        closer.to_str().unwrap(),
        "--set",
        "door.closer.preload=9",
        "--set",
        "door.mass=20",
        "optimize",
        "--base=-0.45,-0.05",
        "--tau-max",
        "40,40",
        "--json",
    ];
    let v = door_opt_json(&first);
    assert_eq!(v["version"], env!("CARGO_PKG_VERSION"));
    let bytes = std::fs::read(&closer).unwrap();
    assert_eq!(v["params_sha256"], door::params::sha256(&bytes));
    let table = &v[door::params::RESOLVED_KEY];
    assert_eq!(table["door"]["closer"]["preload"], 9.0, "{table}");
    assert_eq!(table["door"]["mass"], 20.0);
    assert_eq!(table["arm"]["torque_max"], serde_json::json!([40.0, 40.0]));
    assert!(v["cost"].is_number(), "{v}");
    // The JSON alone, as --params, gives the same run.
    let dir = scratch("record");
    let record = dir.join("run.json");
    std::fs::write(&record, serde_json::to_string(&v).unwrap()).unwrap();
    let again = door_opt_json(&[
        "--params",
        record.to_str().unwrap(),
        "optimize",
        "--base=-0.45,-0.05",
        "--json",
    ]);
    assert_eq!(again["cost"], v["cost"]);
    assert_eq!(again[door::params::RESOLVED_KEY], *table);
    assert_eq!(again["evaluator"], v["evaluator"]);
    // grid's streamed JSON and singular's are records too.
    let g = run_ok(&[
        "--set",
        "door.mass=20",
        "grid",
        "--x=-1:0",
        "--y=-1:0",
        "--step",
        "0.5",
        "--json",
    ]);
    let grid_record = dir.join("grid.json");
    std::fs::write(&grid_record, &g).unwrap();
    let from_grid = door_opt_json(&[
        "--params",
        grid_record.to_str().unwrap(),
        "grid",
        "--x=-1:0",
        "--y=-1:0",
        "--step",
        "0.5",
        "--json",
    ]);
    let g: serde_json::Value = serde_json::from_str(&g).unwrap();
    assert_eq!(from_grid["best"], g["best"]);
    let s = door_opt_json(&["--set", "door.mass=20", "singular", "--json"]);
    assert_eq!(s[door::params::RESOLVED_KEY]["door"]["mass"], 20.0);
    // A sweep records each scenario's table.
    let sw = door_opt_json(&[
        "grid",
        "--x=-1:0",
        "--y=-1:0",
        "--step",
        "0.5",
        "--vary",
        "door.closer.preload=3,6",
        "--json",
    ]);
    let preloads: Vec<&serde_json::Value> = sw["scenarios"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| &s[door::params::RESOLVED_KEY]["door"]["closer"]["preload"])
        .collect();
    assert_eq!(preloads, [3.0, 6.0]);
    // JSON that is no record is refused naming the file.
    let not = dir.join("not.json");
    std::fs::write(&not, "{\"cost\": 1}").unwrap();
    let o = door_opt(&["--params", not.to_str().unwrap(), "singular"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("not a door-opt JSON record"),
        "{}",
        stderr(&o)
    );
}

#[test]
fn a_plain_grid_draws_its_own_maps() {
    // With torque limits: J where some base is within them, and s.
    let dir = scratch("grid_plot_tau");
    let o = door_opt(&[
        "grid",
        "--x=-1:-0.8",
        "--y=-1:-0.8",
        "--step",
        "0.1",
        "--tau-max",
        "5,5",
        "--plot",
        dir.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", text(&o));
    for stem in ["grid_cost_map", "grid_torque_scale_map"] {
        for ext in ["svg", "png"] {
            let f = dir.join(format!("{stem}.{ext}"));
            assert!(f.is_file(), "{} missing: {}", f.display(), text(&o));
        }
    }
    assert!(!dir.join("grid_clearance_map.svg").exists());
    // With a body: J and the clearance, no s without torque limits.
    let dir = scratch("grid_plot_body");
    let params = params_path("door-closer-robot.toml");
    let o = door_opt(&[
        "--params",
        params.to_str().unwrap(),
        "grid",
        "--x=-0.3:-0.1",
        "--y=-0.9:-0.7",
        "--step",
        "0.1",
        "--plot",
        dir.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", text(&o));
    assert!(dir.join("grid_cost_map.png").is_file(), "{}", text(&o));
    assert!(dir.join("grid_clearance_map.png").is_file(), "{}", text(&o));
    assert!(!dir.join("grid_torque_scale_map.png").exists());
    let svg = std::fs::read_to_string(dir.join("grid_clearance_map.svg")).unwrap();
    assert!(
        svg.contains("clearance"),
        "the clearance map names its quantity"
    );
}
