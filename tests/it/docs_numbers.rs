//! The numbers docs/ quotes from runs are the runs' numbers. A page names
//! a run once, in a comment that a reader of the rendered page does not
//! see:
//!
//! ```text
//! <!-- run robust: door-opt grid --x=-1:0 --y=-1:0 --step 0.1 --vary … --robust regret -->
//! ```
//!
//! and follows the numbers it quotes from that run with the JSON pointers
//! (into the command's `--json` output) that give them, one per number,
//! for the last numbers before the comment:
//!
//! ```text
//! 94 of the 121 bases<!-- robust: /robust/works_everywhere /grid/points -->
//! ```
//!
//! A quote matches when the run's value, rounded to the decimals written,
//! is the number written. A pair (command, pointer) that the golden
//! summary checks takes its value from `tests/it/golden/summary.json`
//! (which `golden_every_row_command_gives_its_numbers` holds to the
//! command); any other command runs. A wrong number fails naming the
//! command that gives the right one.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::Command;

use serde_json::Value;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// One number a page quotes from a run.
#[derive(Debug)]
struct Quote {
    page: String,
    line: usize,
    /// As written, and its value.
    text: String,
    value: f64,
    run: String,
    pointer: String,
}

/// The numbers in `text`, in order, as (text, value): ASCII digits with
/// an optional sign (`-` or `−`) and decimals; `1,234`-style groups are
/// not used in docs/.
fn numbers(text: &str) -> Vec<(String, f64)> {
    let chars: Vec<char> = text.chars().collect();
    let mut out = Vec::new();
    let mut i = 0;
    while i < chars.len() {
        let starts = chars[i].is_ascii_digit();
        let prev_word = i > 0 && (chars[i - 1].is_alphanumeric() || chars[i - 1] == '_');
        if !starts || prev_word {
            i += 1;
            continue;
        }
        let negative = i > 0 && (chars[i - 1] == '−' || chars[i - 1] == '-');
        let mut j = i;
        while j < chars.len() && chars[j].is_ascii_digit() {
            j += 1;
        }
        if j + 1 < chars.len() && chars[j] == '.' && chars[j + 1].is_ascii_digit() {
            j += 1;
            while j < chars.len() && chars[j].is_ascii_digit() {
                j += 1;
            }
        }
        let digits: String = chars[i..j].iter().collect();
        let v: f64 = digits.parse().unwrap();
        let sign = if negative { "−" } else { "" };
        out.push((format!("{sign}{digits}"), if negative { -v } else { v }));
        i = j;
    }
    out
}

/// Every page's runs and quotes.
fn quotes() -> (BTreeMap<(String, String), String>, Vec<Quote>) {
    let mut runs = BTreeMap::new();
    let mut quotes = Vec::new();
    let dir = root().join("docs");
    let mut pages: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap()
        .filter_map(|e| Some(e.ok()?.path()))
        .filter(|p| p.extension().is_some_and(|e| e == "md"))
        .collect();
    pages.sort();
    for path in pages {
        let page = path.file_name().unwrap().to_string_lossy().into_owned();
        let text = std::fs::read_to_string(&path).unwrap();
        // The prose since the last comment: where a quote's numbers are.
        let mut since = String::new();
        let mut rest = text.as_str();
        let mut line = 1;
        while let Some(i) = rest.find("<!--") {
            since.push_str(&rest[..i]);
            line += rest[..i].matches('\n').count();
            let end = rest[i..].find("-->").expect("an HTML comment ends") + i;
            let body = rest[i + 4..end].trim();
            rest = &rest[end + 3..];
            if let Some(def) = body.strip_prefix("run ") {
                let (name, command) = def.split_once(':').expect("run NAME: COMMAND");
                let name = name.trim().to_owned();
                let key = (page.clone(), name.clone());
                let command = command.split_whitespace().collect::<Vec<_>>().join(" ");
                assert!(
                    runs.insert(key, command).is_none(),
                    "docs/{page}: run {name} is named twice"
                );
                continue;
            }
            let Some((name, pointers)) = body.split_once(':') else {
                continue;
            };
            let name = name.trim();
            if name.contains(' ') || !runs.contains_key(&(page.clone(), name.to_owned())) {
                continue;
            }
            let pointers: Vec<&str> = pointers.split_whitespace().collect();
            let found = numbers(&since);
            assert!(
                found.len() >= pointers.len(),
                "docs/{page}:{line}: {} pointers for {name}, but only {found:?} before them",
                pointers.len()
            );
            let mine = &found[found.len() - pointers.len()..];
            for ((t, v), p) in mine.iter().zip(&pointers) {
                quotes.push(Quote {
                    page: page.clone(),
                    line,
                    text: t.clone(),
                    value: *v,
                    run: name.to_owned(),
                    pointer: (*p).to_owned(),
                });
            }
            since.clear();
        }
    }
    (runs, quotes)
}

/// (command, pointer) → value, from the golden summary's checks.
fn golden() -> BTreeMap<(String, String), f64> {
    let text = std::fs::read_to_string(root().join("tests/it/golden/summary.json")).unwrap();
    let rows: Vec<Value> = serde_json::from_str(&text).unwrap();
    let mut out = BTreeMap::new();
    for r in &rows {
        for (c, v) in r["checks"]
            .as_array()
            .unwrap()
            .iter()
            .zip(r["values"].as_array().unwrap())
        {
            let key = (
                c["command"].as_str().unwrap().to_owned(),
                c["pointer"].as_str().unwrap().to_owned(),
            );
            out.insert(key, v.as_f64().unwrap());
        }
    }
    out
}

/// `door-opt … --json` from the repository's root; stdout as JSON.
fn run_json(command: &str) -> Value {
    let args: Vec<&str> = command
        .strip_prefix("door-opt ")
        .unwrap_or_else(|| panic!("{command}: a run is a door-opt command"))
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
            "{command} --json: no JSON ({e}): {}",
            String::from_utf8_lossy(&o.stderr)
        )
    })
}

/// Whether `value` rounds to `written` at the decimals `written` has.
fn rounds_to(value: f64, written: &str, number: f64) -> bool {
    let decimals = written.split_once('.').map_or(0, |(_, d)| d.len()) as i32;
    (value - number).abs() <= 0.5 * 10f64.powi(-decimals) * (1.0 + 1e-9)
}

#[test]
fn docs_numbers_are_the_numbers_of_the_runs_they_name() {
    let (runs, quotes) = quotes();
    assert!(
        quotes.len() >= 10,
        "docs/ quotes only {} numbers from runs",
        quotes.len()
    );
    let golden = golden();
    // The commands to run: those with a quote the golden summary lacks.
    let mut commands: Vec<&String> = quotes
        .iter()
        .map(|q| (&runs[&(q.page.clone(), q.run.clone())], &q.pointer))
        .filter(|(c, p)| !golden.contains_key(&((*c).clone(), (*p).clone())))
        .map(|(c, _)| c)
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
                        .map(|c| ((*c).clone(), run_json(c)))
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
    for q in &quotes {
        let command = &runs[&(q.page.clone(), q.run.clone())];
        let got = match golden.get(&(command.clone(), q.pointer.clone())) {
            Some(v) => Some(*v),
            None => outputs[command].pointer(&q.pointer).and_then(Value::as_f64),
        };
        match got {
            Some(v) if rounds_to(v, &q.text, q.value) => {}
            Some(v) => bad.push(format!(
                "docs/{}:{}: says {}, but `{command} --json` gives {} = {v}",
                q.page, q.line, q.text, q.pointer
            )),
            None => bad.push(format!(
                "docs/{}:{}: `{command} --json` has no number at {}",
                q.page, q.line, q.pointer
            )),
        }
    }
    assert!(bad.is_empty(), "{}", bad.join("\n"));
    assert!(Path::new(&root().join("docs")).is_dir());
}
