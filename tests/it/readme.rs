//! The README stays a true front door: every file it links (figures,
//! docs/ pages) exists, as does every file a docs/ page links; every docs/
//! page is linked from it; every time it (or a docs/ page) quotes is the
//! one in BENCHMARKS.md's table of current numbers; and its layout names
//! every folder of the repository and of `src/`.
//!
//! The convention for times: the README writes a measured time as
//! ``about VALUE (BENCHMARKS.md: `KEY`)``, and the first table of
//! BENCHMARKS.md has a row whose first cell is `` `KEY` `` and whose value
//! cell is VALUE, word for word. Any other time in the README's prose (a
//! number followed by ns, µs, ms, s or min) fails, except a value of the
//! model written after "=" (T = 2 s) and the results table and code blocks.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};
use std::process::Command;

const UNITS: [&str; 5] = ["ns", "µs", "ms", "s", "min"];

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn read(path: &Path) -> String {
    std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

fn readme() -> String {
    read(&root().join("README.md"))
}

/// `text` without its fenced code blocks (```), line by line.
fn prose(text: &str) -> String {
    let mut out = String::new();
    let mut fenced = false;
    for line in text.lines() {
        if line.trim_start().starts_with("```") {
            fenced = !fenced;
            continue;
        }
        if !fenced {
            out.push_str(line);
            out.push('\n');
        }
    }
    out
}

/// `text` without the results table that the golden test writes.
fn without_results(text: &str) -> String {
    let (begin, end) = ("<!-- results-table -->", "<!-- /results-table -->");
    match (text.find(begin), text.find(end)) {
        (Some(i), Some(j)) if i < j => format!("{}{}", &text[..i], &text[j + end.len()..]),
        _ => panic!("README.md has lost the results-table markers"),
    }
}

/// The targets of the Markdown links and images `[..](target)` in `text`
/// that name a file of the repository (no scheme, no bare anchor), with
/// any `#anchor` cut off.
fn local_links(text: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut rest = text;
    while let Some(i) = rest.find("](") {
        rest = &rest[i + 2..];
        let Some(j) = rest.find(')') else { break };
        let target = rest[..j].trim();
        let target = target.split('#').next().unwrap_or("");
        if !target.is_empty() && !target.contains("://") && !target.starts_with("mailto:") {
            out.push(target.to_owned());
        }
    }
    out
}

fn docs_pages() -> BTreeSet<String> {
    std::fs::read_dir(root().join("docs"))
        .unwrap()
        .filter_map(|e| e.ok()?.file_name().into_string().ok())
        .filter(|n| n.ends_with(".md"))
        .collect()
}

#[test]
fn readme_links_resolve_and_every_docs_page_is_linked() {
    let text = prose(&readme());
    let links = local_links(&text);
    let mut bad: Vec<String> = links
        .iter()
        .filter(|l| !root().join(l).exists())
        .map(|l| format!("README.md links {l}, which does not exist"))
        .collect();
    let images = links.iter().filter(|l| l.ends_with(".png")).count();
    assert!(images >= 1, "README.md shows no picture");
    for page in docs_pages() {
        if !links.contains(&format!("docs/{page}")) {
            bad.push(format!("docs/{page} is not linked from README.md"));
        }
        let page_text = prose(&read(&root().join("docs").join(&page)));
        for l in local_links(&page_text) {
            if !root().join("docs").join(&l).exists() {
                bad.push(format!("docs/{page} links {l}, which does not exist"));
            }
        }
    }
    assert!(bad.is_empty(), "{}", bad.join("\n"));
}

/// BENCHMARKS.md's first table: key (the first cell, in backticks) → the
/// value cell; every row must name its command and a date.
fn benchmark_table() -> BTreeMap<String, String> {
    let text = read(&root().join("BENCHMARKS.md"));
    let rows: Vec<Vec<String>> = text
        .lines()
        .skip_while(|l| !l.starts_with('|'))
        .take_while(|l| l.starts_with('|'))
        .map(|l| {
            l.trim_matches('|')
                .split(" | ")
                .map(|c| c.trim().to_owned())
                .collect()
        })
        .collect();
    assert!(rows.len() > 2, "BENCHMARKS.md does not open with a table");
    let head = &rows[0];
    let col = |name: &str| {
        head.iter()
            .position(|h| h == name)
            .unwrap_or_else(|| panic!("BENCHMARKS.md's first table has no `{name}` column"))
    };
    let (key, value, command, date) = (col("key"), col("value"), col("command"), col("date"));
    let mut table = BTreeMap::new();
    for row in &rows[2..] {
        assert_eq!(row.len(), head.len(), "BENCHMARKS.md row {row:?}");
        let k = row[key].trim_matches('`').to_owned();
        assert!(
            row[command].contains('`'),
            "BENCHMARKS.md row `{k}` gives no command"
        );
        let d = &row[date];
        let dated = d.len() >= 10
            && d[..10].chars().enumerate().all(|(i, c)| {
                if i == 4 || i == 7 {
                    c == '-'
                } else {
                    c.is_ascii_digit()
                }
            });
        assert!(
            dated,
            "BENCHMARKS.md row `{k}`: its date {d:?} is not YYYY-MM-DD"
        );
        assert!(
            table.insert(k.clone(), row[value].clone()).is_none(),
            "BENCHMARKS.md has two rows `{k}`"
        );
    }
    table
}

/// The README's prose with its whitespace collapsed to single spaces.
fn flat(text: &str) -> String {
    text.split_whitespace().collect::<Vec<_>>().join(" ")
}

/// Every quoted time `about VALUE (BENCHMARKS.md: `KEY`)` as (KEY, VALUE),
/// and `text` with those quotes cut out.
fn quoted_times(text: &str) -> (Vec<(String, String)>, String) {
    const TAG: &str = " (BENCHMARKS.md: `";
    let mut quotes = Vec::new();
    let mut rest = String::new();
    let mut s = text;
    while let Some(i) = s.find(TAG) {
        let after = &s[i + TAG.len()..];
        let key_end = after.find("`)").expect("a BENCHMARKS.md tag ends with `)");
        let key = after[..key_end].to_owned();
        let start = s[..i]
            .rfind("about ")
            .unwrap_or_else(|| panic!("the time quoted for `{key}` must read `about VALUE`"));
        quotes.push((key, s[start + "about ".len()..i].trim().to_owned()));
        rest.push_str(&s[..start]);
        s = &after[key_end + 2..];
    }
    rest.push_str(s);
    (quotes, rest)
}

/// Times in `text` (a number, then a unit) not written after "=" nor
/// closing a range.
fn loose_times(text: &str) -> Vec<String> {
    let words: Vec<&str> = text.split_whitespace().collect();
    let clean = |w: &str| {
        w.trim_matches(|c: char| "()[],;:.*_".contains(c))
            .to_owned()
    };
    let mut out = Vec::new();
    for (i, pair) in words.windows(2).enumerate() {
        let number = clean(pair[0]);
        let number = number.replace(['–', '-'], "");
        let is_number = !number.is_empty() && number.parse::<f64>().is_ok();
        let unit = clean(pair[1]);
        let after_equals = i > 0 && words[i - 1] == "=";
        // The end of a range, `[0.01, 10000] s`, is a value of the model.
        let range_end = pair[0].ends_with(']');
        if is_number && UNITS.contains(&unit.as_str()) && !after_equals && !range_end {
            let from = i.saturating_sub(4);
            out.push(words[from..(i + 2).min(words.len())].join(" "));
        }
    }
    out
}

#[test]
fn readme_times_are_benchmarks_table_rows() {
    let table = benchmark_table();
    let text = flat(&prose(&without_results(&readme())));
    let (quotes, rest) = quoted_times(&text);
    assert!(
        quotes.iter().any(|(k, _)| k == "reproduce"),
        "README.md quotes no time for `reproduce` as about VALUE (BENCHMARKS.md: `reproduce`)"
    );
    let mut bad = Vec::new();
    for (key, value) in &quotes {
        match table.get(key) {
            None => bad.push(format!(
                "README.md quotes `{key}`, which BENCHMARKS.md's table has no row for"
            )),
            Some(v) if v != value => bad.push(format!(
                "README.md says `{key}` takes about {value}; BENCHMARKS.md's table says {v}"
            )),
            Some(_) => {}
        }
    }
    for t in loose_times(&rest) {
        bad.push(format!(
            "README.md quotes a time outside the convention: \"…{t}\" \
             (write about VALUE (BENCHMARKS.md: `KEY`) with a row in its table)"
        ));
    }
    assert!(bad.is_empty(), "{}", bad.join("\n"));
}

/// docs/ follows the README's convention for times: each one a quote of
/// BENCHMARKS.md's table (the numbers a run gives are held by
/// `docs_numbers`).
#[test]
fn docs_times_are_benchmarks_table_rows() {
    let table = benchmark_table();
    let mut bad = Vec::new();
    for page in docs_pages() {
        let text = flat(&prose(&read(&root().join("docs").join(&page))));
        let (quotes, rest) = quoted_times(&text);
        for (key, value) in &quotes {
            match table.get(key) {
                None => bad.push(format!(
                    "docs/{page} quotes `{key}`, which BENCHMARKS.md's table has no row for"
                )),
                Some(v) if v != value => bad.push(format!(
                    "docs/{page} says `{key}` takes about {value}; BENCHMARKS.md's table says {v}"
                )),
                Some(_) => {}
            }
        }
        for t in loose_times(&rest) {
            bad.push(format!(
                "docs/{page} quotes a time outside the convention: \"…{t}\" \
                 (write about VALUE (BENCHMARKS.md: `KEY`) with a row in its table)"
            ));
        }
    }
    assert!(bad.is_empty(), "{}", bad.join("\n"));
}

/// The repository's tracked files (git), or its files on disk without
/// `target/` and dot-folders where there is no git checkout.
fn tracked_files() -> Vec<String> {
    let git = Command::new("git")
        .args(["ls-files", "-z"])
        .current_dir(root())
        .output();
    if let Ok(o) = git {
        if o.status.success() && !o.stdout.is_empty() {
            return String::from_utf8_lossy(&o.stdout)
                .split('\0')
                .filter(|p| !p.is_empty())
                .map(str::to_owned)
                .collect();
        }
    }
    fn walk(dir: &Path, rel: &str, out: &mut Vec<String>) {
        for e in std::fs::read_dir(dir).unwrap().flatten() {
            let name = e.file_name().to_string_lossy().into_owned();
            if name.starts_with('.') || (rel.is_empty() && name == "target") {
                continue;
            }
            let path = if rel.is_empty() {
                name
            } else {
                format!("{rel}/{name}")
            };
            if e.path().is_dir() {
                walk(&e.path(), &path, out);
            } else {
                out.push(path);
            }
        }
    }
    let mut out = Vec::new();
    walk(&root(), "", &mut out);
    out
}

/// The lines of the first code block under the README's "## Layout".
fn layout_block() -> Vec<String> {
    let text = readme();
    let start = text
        .find("\n## Layout")
        .expect("README.md has a \"## Layout\" section");
    text[start..]
        .lines()
        .skip_while(|l| !l.starts_with("```"))
        .skip(1)
        .take_while(|l| !l.starts_with("```"))
        .map(str::to_owned)
        .collect()
}

#[test]
fn readme_layout_names_every_folder() {
    let files = tracked_files();
    let mut top = BTreeSet::new();
    let mut src = BTreeSet::new();
    for f in &files {
        let parts: Vec<&str> = f.split('/').collect();
        if parts.len() > 1 && !parts[0].starts_with('.') {
            top.insert(parts[0].to_owned());
        }
        if parts.len() > 2 && parts[0] == "src" {
            for n in 2..parts.len() {
                src.insert(parts[1..n].join("/"));
            }
        }
    }
    assert!(
        top.contains("src") && !src.is_empty(),
        "no folders found in {files:?}"
    );
    let block = layout_block();
    let first_words: Vec<(bool, &str)> = block
        .iter()
        .filter_map(|l| Some((l.starts_with(' '), l.split_whitespace().next()?)))
        .collect();
    let mut missing = Vec::new();
    for t in &top {
        let named = first_words
            .iter()
            .any(|(indented, w)| !indented && w.starts_with(&format!("{t}/")));
        if !named {
            missing.push(format!("{t}/"));
        }
    }
    for d in &src {
        let last = d.rsplit('/').next().unwrap();
        let named = first_words.iter().any(|(indented, w)| {
            (*indented && *w == format!("{last}/")) || *w == format!("src/{d}/")
        });
        if !named {
            missing.push(format!("src/{d}/"));
        }
    }
    assert!(
        missing.is_empty(),
        "README.md's layout does not name {} (one line each, in the code block under \"## Layout\")",
        missing.join(", ")
    );
}
