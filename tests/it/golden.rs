//! The golden tests: every number of `door-opt reproduce`'s summary against
//! the checked-in `tests/it/golden/summary.json` to 1e−9 relative, the
//! README's results table equal to the one `reproduce` makes, and every
//! number of that table given by the command its row names. A change that
//! is meant to move a number updates the file and the README with
//! `DOOR_BLESS=1 cargo test --release golden`, and says why in its commit.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::Command;

use door::reproduce::summary::table;
use serde_json::{json, Value};

const REL: f64 = 1e-9;
const BEGIN: &str = "<!-- results-table -->\n";
const END: &str = "<!-- /results-table -->";

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn key(section: &str, quantity: &str) -> String {
    format!("{section} | {quantity}")
}

fn same(a: f64, b: f64) -> bool {
    (a - b).abs() <= REL * a.abs().max(b.abs())
}

/// The README with its results block replaced by `block`.
fn with_table(readme: &str, block: &str) -> Option<String> {
    let i = readme.find(BEGIN)? + BEGIN.len();
    let j = readme[i..].find(END)? + i;
    Some(format!("{}{block}{}", &readme[..i], &readme[j..]))
}

#[test]
fn golden_summary_numbers_are_unchanged() {
    let r = crate::support::reproduction();
    let got: Vec<Value> = r
        .summary
        .rows
        .iter()
        .map(|row| {
            json!({"section": row.section, "quantity": row.quantity, "values": row.values,
                   "checks": row.checks})
        })
        .collect();
    let path = root().join("tests/it/golden/summary.json");
    let readme_path = root().join("README.md");
    let readme = std::fs::read_to_string(&readme_path).unwrap();
    let fresh = table(&r.summary);
    if std::env::var_os("DOOR_BLESS").is_some() {
        let text = serde_json::to_string_pretty(&got).unwrap() + "\n";
        std::fs::write(&path, text).unwrap();
        let updated = with_table(&readme, &fresh).expect("README has the results markers");
        std::fs::write(&readme_path, updated).unwrap();
        return;
    }
    let text = std::fs::read_to_string(&path)
        .unwrap_or_else(|e| panic!("{}: {e} (bless with DOOR_BLESS=1)", path.display()));
    let want: Vec<Value> = serde_json::from_str(&text).unwrap();
    let keys = |v: &[Value]| -> Vec<String> {
        v.iter()
            .map(|r| {
                key(
                    r["section"].as_str().unwrap(),
                    r["quantity"].as_str().unwrap(),
                )
            })
            .collect()
    };
    assert_eq!(keys(&got), keys(&want), "the summary's rows changed");
    let mut bad = Vec::new();
    for (g, w) in got.iter().zip(&want) {
        let k = key(
            g["section"].as_str().unwrap(),
            g["quantity"].as_str().unwrap(),
        );
        let gv: Vec<f64> = serde_json::from_value(g["values"].clone()).unwrap();
        let wv: Vec<f64> = serde_json::from_value(w["values"].clone()).unwrap();
        assert!(!wv.is_empty(), "{k}: the golden row has no numbers");
        assert_eq!(g["checks"], w["checks"], "{k}: the commands changed");
        if gv.len() != wv.len() {
            bad.push(format!(
                "{k}: {} numbers, golden has {}",
                gv.len(),
                wv.len()
            ));
            continue;
        }
        for (a, b) in gv.iter().zip(&wv) {
            if !same(*a, *b) {
                bad.push(format!("{k}: {a:e} vs golden {b:e}"));
            }
        }
    }
    assert!(bad.is_empty(), "golden numbers moved:\n{}", bad.join("\n"));
    assert_eq!(
        with_table(&readme, &fresh).as_deref(),
        Some(readme.as_str()),
        "README.md's results table is not what reproduce makes (bless with DOOR_BLESS=1)"
    );
}

/// `door-opt … --json` from the repository's root (the commands name
/// params files relative to it); stdout as JSON, whatever the exit code.
fn run_json(command: &str) -> Value {
    let args: Vec<&str> = command
        .strip_prefix("door-opt ")
        .expect("a door-opt command")
        .split_whitespace()
        .chain(["--json"])
        .collect();
    let o = Command::new(env!("CARGO_BIN_EXE_door-opt"))
        .args(&args)
        .current_dir(root())
        .output()
        .unwrap();
    serde_json::from_slice(&o.stdout).unwrap_or_else(|e| {
        panic!(
            "{command}: no JSON ({e}): {}",
            String::from_utf8_lossy(&o.stderr)
        )
    })
}

#[test]
fn golden_every_row_command_gives_its_numbers() {
    let text = std::fs::read_to_string(root().join("tests/it/golden/summary.json")).unwrap();
    let rows: Vec<Value> = serde_json::from_str(&text).unwrap();
    let mut commands: Vec<String> = rows
        .iter()
        .flat_map(|r| r["checks"].as_array().unwrap().iter())
        .map(|c| c["command"].as_str().unwrap().to_owned())
        .collect();
    commands.sort();
    commands.dedup();
    // Two at a time: the machine has two cores.
    let outputs: BTreeMap<String, Value> = std::thread::scope(|s| {
        let handles: Vec<_> = commands
            .chunks(commands.len().div_ceil(2).max(1))
            .map(|chunk| {
                s.spawn(move || {
                    chunk
                        .iter()
                        .map(|c| (c.clone(), run_json(c)))
                        .collect::<Vec<_>>()
                })
            })
            .collect();
        handles
            .into_iter()
            .flat_map(|h| h.join().unwrap())
            .collect()
    });
    let mut bad = Vec::new();
    for r in &rows {
        let name = key(
            r["section"].as_str().unwrap(),
            r["quantity"].as_str().unwrap(),
        );
        let checks = r["checks"].as_array().unwrap();
        assert!(!checks.is_empty(), "{name}: no command checks its numbers");
        for (c, v) in checks.iter().zip(r["values"].as_array().unwrap()) {
            let (cmd, ptr) = (
                c["command"].as_str().unwrap(),
                c["pointer"].as_str().unwrap(),
            );
            let got = outputs[cmd].pointer(ptr).and_then(Value::as_f64);
            let want = v.as_f64().unwrap();
            if !got.is_some_and(|g| same(g, want)) {
                bad.push(format!(
                    "{name}: `{cmd}` {ptr} = {got:?}, the row says {want:e}"
                ));
            }
        }
    }
    assert!(bad.is_empty(), "{}", bad.join("\n"));
    assert!(Path::new(&root().join("README.md")).exists());
}
