//! Helpers shared by the integration tests: running the real binary,
//! scratch folders, and the params files.

#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use door::params::ParamsFile;
use serde_json::Value;

/// The paper's params file, as text.
pub const PAPER: &str = door::params::PAPER_TOML;

/// The real `door-opt` binary on `args`.
pub fn door_opt(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_door-opt"))
        .args(args)
        .output()
        .expect("run door-opt")
}

pub fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// stdout then stderr.
pub fn text(o: &Output) -> String {
    format!("{}{}", stdout(o), stderr(o))
}

/// `door-opt args`, which must succeed; its stdout.
pub fn run_ok(args: &[&str]) -> String {
    let o = door_opt(args);
    assert!(o.status.success(), "{args:?}: {}", stderr(&o));
    stdout(&o)
}

/// `door-opt args`, which must succeed and print exactly one JSON object.
pub fn door_opt_json(args: &[&str]) -> Value {
    serde_json::from_str(&run_ok(args)).expect("stdout is exactly one JSON object")
}

/// A fresh, empty scratch folder for this process and `name`.
pub fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("door-it-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// A params file of the workspace, by file name.
pub fn params_path(file: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("params")
        .join(file)
}

/// A params file of the workspace, loaded.
pub fn params(file: &str) -> ParamsFile {
    door::params::load(&params_path(file)).unwrap()
}

/// The paper's params file, loaded.
pub fn paper() -> ParamsFile {
    params("paper.toml")
}

/// One fresh `reproduce` of the paper (generated evaluator, default
/// options), shared by every test that needs it.
pub fn reproduction() -> &'static door::reproduce::Reproduction {
    static R: std::sync::OnceLock<door::reproduce::Reproduction> = std::sync::OnceLock::new();
    R.get_or_init(|| {
        door::reproduce::reproduce(
            door::dynamics::evaluator::EvaluatorKind::Generated,
            door::base::Options::default(),
        )
    })
}
