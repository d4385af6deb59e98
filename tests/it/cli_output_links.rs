//! Outputs through symlinks and to stdout: a link is written through, never
//! replaced; `-` is stdout for `--csv` and refused for folders.

use std::os::unix::fs::symlink;

use crate::support::*;

const BASE: &str = "--base=-0.911,-0.911";

fn is_link(p: &std::path::Path) -> bool {
    std::fs::symlink_metadata(p)
        .unwrap()
        .file_type()
        .is_symlink()
}

#[test]
fn the_csv_is_written_through_a_symlink_not_over_it() {
    let dir = scratch("csv-link");
    let target = dir.join("target.csv");
    std::fs::write(&target, "old\n").unwrap();
    let link = dir.join("link.csv");
    symlink("target.csv", &link).unwrap();
    run_ok(&["optimize", BASE, "--csv", link.to_str().unwrap()]);
    assert!(is_link(&link), "the link was replaced by a file");
    let text = std::fs::read_to_string(&target).unwrap();
    assert!(text.starts_with("t,phi,"), "target not written: {text:.40}");

    // A dangling link makes its target, as cp does.
    let dangling = dir.join("dangling.csv");
    symlink(dir.join("new.csv"), &dangling).unwrap();
    run_ok(&["optimize", BASE, "--csv", dangling.to_str().unwrap()]);
    assert!(is_link(&dangling));
    assert!(std::fs::read_to_string(dir.join("new.csv"))
        .unwrap()
        .starts_with("t,phi,"));
    let mut names: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .flatten()
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    assert_eq!(names, ["dangling.csv", "link.csv", "new.csv", "target.csv"]);
}

#[test]
fn csv_dash_is_stdout_and_the_report_goes_to_stderr() {
    let dir = scratch("csv-dash");
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_door-opt"))
        .args(["optimize", BASE, "--csv", "-"])
        .current_dir(&dir)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    let out = stdout(&o);
    assert!(out.starts_with("t,phi,"), "{out:.60}");
    assert_eq!(out.lines().count(), 202, "header and 201 samples only");
    let err = stderr(&o);
    assert!(
        err.contains("cost J =") && err.contains("to stdout"),
        "{err}"
    );
    assert_eq!(
        std::fs::read_dir(&dir).unwrap().count(),
        0,
        "a file named -"
    );

    let o = door_opt(&["optimize", BASE, "--csv", "-", "--json"]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    assert!(stdout(&o).is_empty());
    assert!(stderr(&o).contains("--csv - with --json"), "{}", stderr(&o));
}

#[test]
fn a_csv_through_a_link_to_dev_stdout_is_written_in_place() {
    // A link of our own to /dev/stdout, so that a regression replaces the
    // link in the scratch folder, not the system's /dev/stdout.
    let dir = scratch("csv-dev");
    let link = dir.join("out.csv");
    symlink("/dev/stdout", &link).unwrap();
    let out = run_ok(&["optimize", BASE, "--csv", link.to_str().unwrap()]);
    assert!(out.starts_with("t,phi,"), "{out:.60}");
    assert!(out.contains("cost J ="));
    assert!(is_link(&link), "the link to /dev/stdout was replaced");
}

#[test]
fn folders_take_no_dash_and_follow_symlinks() {
    for args in [
        &["reproduce", "--out", "-"][..],
        &["plot", "--out", "-"],
        &[
            "grid",
            "--x=-1:0",
            "--y=-1:0",
            "--step",
            "0.5",
            "--vary",
            "door.mass=15,32.1",
            "--plot",
            "-",
        ],
    ] {
        let o = door_opt(args);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", text(&o));
        assert!(stderr(&o).contains("takes a folder"), "{}", stderr(&o));
    }
    let dir = scratch("plot-link");
    let real = dir.join("real");
    std::fs::create_dir(&real).unwrap();
    let link = dir.join("plots");
    symlink(&real, &link).unwrap();
    run_ok(&[
        "grid",
        "--x=-1:0",
        "--y=-1:0",
        "--step",
        "0.5",
        "--vary",
        "door.mass=15,32.1",
        "--plot",
        link.to_str().unwrap(),
    ]);
    assert!(is_link(&link));
    assert!(std::fs::read_dir(&real).unwrap().count() > 0);
}
