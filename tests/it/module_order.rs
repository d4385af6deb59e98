//! The module order that `src/lib.rs` states: every `crate::m` a module
//! names is on a lower layer, and no two files of one folder name each
//! other (`super::a` in b and `super::b` in a).

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

fn src() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("src")
}

/// The layers of lib.rs's "Layers, lowest first" list.
fn layers(lib: &str) -> BTreeMap<String, usize> {
    let mut out = BTreeMap::new();
    for line in lib
        .lines()
        .skip_while(|l| !l.contains("Layers, lowest first"))
    {
        let Some(rest) = line.strip_prefix("//! ") else {
            break;
        };
        let Some((n, mods)) = rest.split_once(". ") else {
            continue;
        };
        let Ok(n) = n.trim().parse::<usize>() else {
            continue;
        };
        for m in mods.split(',') {
            out.insert(m.trim().trim_matches('`').to_owned(), n);
        }
    }
    out
}

/// A file's code: no comments, no test module.
fn code(path: &Path) -> String {
    let text = std::fs::read_to_string(path).unwrap();
    let text = text.split("#[cfg(test)]").next().unwrap();
    text.lines()
        .filter(|l| !l.trim_start().starts_with("//"))
        .collect::<Vec<_>>()
        .join("\n")
}

/// The names right after `prefix::`, and the top-level names of a
/// `prefix::{a, b::c, d}` group.
fn named_after(code: &str, prefix: &str) -> BTreeSet<String> {
    let mut out = BTreeSet::new();
    let pat = format!("{prefix}::");
    for (i, _) in code.match_indices(&pat) {
        let before = code[..i].chars().last();
        if before.is_some_and(|c| c.is_alphanumeric() || c == '_') {
            continue;
        }
        let rest = &code[i + pat.len()..];
        if let Some(group) = rest.strip_prefix('{') {
            let (mut depth, mut word, mut top) = (0, String::new(), true);
            for c in group.chars() {
                match c {
                    '{' => depth += 1,
                    '}' if depth == 0 => break,
                    '}' => depth -= 1,
                    ',' if depth == 0 => top = true,
                    c if c.is_alphanumeric() || c == '_' => {
                        if top && depth == 0 {
                            word.push(c)
                        }
                    }
                    _ => {
                        if !word.is_empty() {
                            out.insert(std::mem::take(&mut word));
                        }
                        if depth == 0 && c == ':' {
                            top = false;
                        }
                    }
                }
            }
            if !word.is_empty() {
                out.insert(word);
            }
        } else {
            let word: String = rest
                .chars()
                .take_while(|c| c.is_alphanumeric() || *c == '_')
                .collect();
            out.insert(word);
        }
    }
    out
}

fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        if p.is_dir() {
            rust_files(&p, out);
        } else if p.extension().is_some_and(|x| x == "rs") {
            out.push(p);
        }
    }
}

/// The top-level module a file of src/ belongs to.
fn module_of(path: &Path) -> String {
    let rel = path.strip_prefix(src()).unwrap();
    let first = rel
        .components()
        .next()
        .unwrap()
        .as_os_str()
        .to_string_lossy();
    first.trim_end_matches(".rs").to_owned()
}

#[test]
fn every_module_uses_only_lower_layers() {
    let lib = std::fs::read_to_string(src().join("lib.rs")).unwrap();
    let layer = layers(&lib);
    let declared: BTreeSet<String> = lib
        .lines()
        .filter_map(|l| l.strip_prefix("pub mod "))
        .map(|m| m.trim_end_matches(';').to_owned())
        .collect();
    let listed: BTreeSet<String> = layer.keys().cloned().collect();
    assert_eq!(
        declared, listed,
        "lib.rs's layers list every `pub mod`, no more"
    );

    let mut files = Vec::new();
    rust_files(&src(), &mut files);
    let mut wrong = Vec::new();
    for f in &files {
        let m = module_of(f);
        let Some(&own) = layer.get(&m) else { continue };
        for dep in named_after(&code(f), "crate") {
            match layer.get(&dep) {
                Some(&l) if dep != m && l >= own => wrong.push(format!(
                    "{} (layer {own}) uses crate::{dep} (layer {l})",
                    f.strip_prefix(src()).unwrap().display()
                )),
                _ => {}
            }
        }
    }
    assert!(wrong.is_empty(), "back-edges:\n{}", wrong.join("\n"));
}

#[test]
fn no_two_files_of_a_folder_use_each_other() {
    let mut dirs = vec![src()];
    let mut cycles = Vec::new();
    while let Some(dir) = dirs.pop() {
        let mut siblings = BTreeMap::new();
        for e in std::fs::read_dir(&dir).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                dirs.push(p.clone());
                if p.join("mod.rs").exists() {
                    let name = p.file_name().unwrap().to_string_lossy().into_owned();
                    siblings.insert(name, p.join("mod.rs"));
                }
            } else if p.extension().is_some_and(|x| x == "rs") {
                let name = p.file_stem().unwrap().to_string_lossy().into_owned();
                if name != "mod" && name != "lib" && name != "main" {
                    siblings.insert(name, p);
                }
            }
        }
        let uses: BTreeMap<&String, BTreeSet<String>> = siblings
            .iter()
            .map(|(n, p)| (n, named_after(&code(p), "super")))
            .collect();
        for (a, ua) in &uses {
            for (b, ub) in &uses {
                if a < b && ua.contains(*b) && ub.contains(*a) {
                    cycles.push(format!("{}: {a} <-> {b}", dir.display()));
                }
            }
        }
    }
    assert!(
        cycles.is_empty(),
        "files that use each other:\n{}",
        cycles.join("\n")
    );
}

#[test]
fn the_parser_sees_groups_and_paths() {
    let code =
        "use crate::{base::X, cost, figures::{A, B}};\nlet y = crate::limits::f();\nnot_crate::z";
    let got = named_after(code, "crate");
    let want: BTreeSet<String> = ["base", "cost", "figures", "limits"]
        .map(String::from)
        .into();
    assert_eq!(got, want);
}
