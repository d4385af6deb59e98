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

/// xorshift64*: the same random cases on every run.
pub struct Rng(pub u64);

impl Rng {
    pub fn next(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11) as f64 / (1u64 << 53) as f64
    }
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.next()
    }
}

/// The door's row K_φ at (φ, φ̇, φ̈), typed here from docs/model.md: inertia
/// about the hinge, the closer's spring and damping, viscous and smoothed
/// dry friction.
pub fn door_row(m: &door::params::Mechanism, s: &[f64; 3]) -> f64 {
    let inertia = m.door_inertia + m.door_mass * m.door_com * m.door_com;
    inertia * s[2]
        + m.closer_preload
        + m.closer_stiffness * s[0]
        + (m.closer_damping + m.friction_viscous) * s[1]
        + m.friction_coulomb * (s[1] / m.friction_smoothing).tanh()
}
