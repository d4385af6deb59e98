//! The golden test: every number of `door-opt reproduce`'s summary against
//! the checked-in `tests/it/golden/summary.json`, to 1e−9 relative. A change
//! that is meant to move a number updates the file with
//! `DOOR_BLESS=1 cargo test --release golden`, and says why in its commit.

use std::path::Path;

use door::base::Options;
use door::dynamics::evaluator::EvaluatorKind;
use door::params::Source;
use door::reproduce::reproduce;
use serde_json::{json, Value};

const REL: f64 = 1e-9;

fn key(section: &str, quantity: &str) -> String {
    format!("{section} | {quantity}")
}

#[test]
fn golden_summary_numbers_are_unchanged() {
    let r = reproduce(
        EvaluatorKind::Generated,
        &Source::paper(),
        Options::default(),
    );
    let got: Vec<Value> = r
        .summary
        .rows
        .iter()
        .map(|row| json!({"section": row.section, "quantity": row.quantity, "values": row.values}))
        .collect();
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/it/golden/summary.json");
    if std::env::var_os("DOOR_BLESS").is_some() {
        let text = serde_json::to_string_pretty(&got).unwrap() + "\n";
        std::fs::write(&path, text).unwrap();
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
        if gv.len() != wv.len() {
            bad.push(format!(
                "{k}: {} numbers, golden has {}",
                gv.len(),
                wv.len()
            ));
            continue;
        }
        for (a, b) in gv.iter().zip(&wv) {
            if (a - b).abs() > REL * a.abs().max(b.abs()) {
                bad.push(format!("{k}: {a:e} vs golden {b:e}"));
            }
        }
    }
    assert!(bad.is_empty(), "golden numbers moved:\n{}", bad.join("\n"));
}
