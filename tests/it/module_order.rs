//! The module order of the whole crate, library and binary: every path a
//! file names (`crate::`, `super::`, `super::super::`, `self::`) is
//! resolved to the module it reaches, and in every folder
//! - no two children use each other (a file or a sub-folder, with every
//!   file inside it);
//! - mod.rs and a child do not use each other (mod.rs declaring and
//!   re-exporting a child is no use of it);
//! - where the folder states "Layers, lowest first" (src/lib.rs for the
//!   library, src/cli/mod.rs for the binary's commands), a child uses only
//!   children on lower layers.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

fn src() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("src")
}

/// A module path from the crate root: ["base", "check"].
type ModPath = Vec<String>;

/// One source file: its module path and its code.
struct File {
    module: ModPath,
    /// Whether it is its folder's mod.rs (or a crate root).
    is_mod: bool,
    code: String,
}

/// A file's code: no comments, no test module.
fn code_of(text: &str) -> String {
    let text = text.split("#[cfg(test)]").next().unwrap();
    text.lines()
        .filter(|l| !l.trim_start().starts_with("//"))
        .collect::<Vec<_>>()
        .join("\n")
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

/// Every file of src/, with its module path (lib.rs and main.rs are roots).
fn files() -> Vec<File> {
    let mut paths = Vec::new();
    rust_files(&src(), &mut paths);
    paths
        .into_iter()
        .map(|p| {
            let rel = p.strip_prefix(src()).unwrap();
            let mut module: ModPath = rel
                .components()
                .map(|c| {
                    c.as_os_str()
                        .to_string_lossy()
                        .trim_end_matches(".rs")
                        .to_owned()
                })
                .collect();
            let last = module.last().cloned().unwrap_or_default();
            let is_mod = matches!(last.as_str(), "mod" | "lib" | "main");
            if is_mod {
                module.pop();
            }
            File {
                module,
                is_mod,
                code: code_of(&std::fs::read_to_string(&p).unwrap()),
            }
        })
        .collect()
}

/// The paths after each `start` in `code`: `a::b::{c, d::{e, f}}` gives
/// [a, b, c], [a, b, d, e] and [a, b, d, f].
fn paths_after(code: &str, start: &str) -> Vec<Vec<String>> {
    let mut out = Vec::new();
    for (i, _) in code.match_indices(start) {
        if code[..i]
            .chars()
            .last()
            .is_some_and(|c| c.is_alphanumeric() || c == '_' || c == ':')
        {
            continue;
        }
        let (paths, _) = tree(&code[i + start.len()..]);
        out.extend(paths);
    }
    out
}

/// One use-tree at the start of `s`: its paths and the bytes it took.
fn tree(s: &str) -> (Vec<Vec<String>>, usize) {
    let word: String = s
        .chars()
        .take_while(|c| c.is_alphanumeric() || *c == '_')
        .collect();
    let mut at = word.len();
    if let Some(group) = s[at..].strip_prefix('{') {
        // `{a, b::c}`: each item a tree of its own.
        let mut paths = Vec::new();
        let mut rest = group;
        at += 1;
        loop {
            let trimmed = rest.trim_start();
            at += rest.len() - trimmed.len();
            rest = trimmed;
            if let Some(r) = rest.strip_prefix('}') {
                return (paths, at + rest.len() - r.len());
            }
            let (p, n) = tree(rest);
            if n == 0 {
                return (paths, at);
            }
            paths.extend(p);
            rest = &rest[n..];
            at += n;
            if let Some(r) = rest.strip_prefix(',') {
                rest = r;
                at += 1;
            }
        }
    }
    if word.is_empty() {
        return (Vec::new(), 0);
    }
    match s[at..].strip_prefix("::") {
        Some(r) => {
            let (subs, n) = tree(r);
            if subs.is_empty() {
                return (vec![vec![word]], at);
            }
            let paths = subs
                .into_iter()
                .map(|mut p| {
                    p.insert(0, word.clone());
                    p
                })
                .collect();
            (paths, at + 2 + n)
        }
        None => (vec![vec![word]], at),
    }
}

/// Every module path `f` names, resolved from the crate root; `kids`, the
/// child modules a mod.rs may name by their bare names.
fn references(f: &File, kids: &BTreeSet<String>) -> Vec<ModPath> {
    // A file's `super` is its module's parent; mod.rs's module is its folder.
    let mut out = Vec::new();
    for p in paths_after(&f.code, "crate::") {
        out.push(p);
    }
    for p in paths_after(&f.code, "self::") {
        let mut m = f.module.clone();
        m.extend(p);
        out.push(m);
    }
    if f.is_mod {
        for k in kids {
            for p in paths_after(&f.code, &format!("{k}::")) {
                let mut m = f.module.clone();
                m.push(k.clone());
                m.extend(p);
                out.push(m);
            }
        }
    }
    for p in paths_after(&f.code, "super::") {
        let mut m = f.module.clone();
        m.pop();
        let mut rest = p.as_slice();
        while rest.first().is_some_and(|w| w == "super") {
            m.pop();
            rest = &rest[1..];
        }
        m.extend(rest.iter().cloned());
        out.push(m);
    }
    out
}

/// The lines of a mod.rs that only declare or re-export its children.
fn declares_or_reexports(line: &str) -> bool {
    let l = line.trim_start();
    l.starts_with("mod ")
        || l.starts_with("pub mod ")
        || l.starts_with("pub(crate) mod ")
        || l.starts_with("pub use ")
        || l.starts_with("pub(crate) use ")
}

/// "Layers, lowest first" of a root file: child name → layer.
fn layers(code: &str) -> BTreeMap<String, usize> {
    let mut out = BTreeMap::new();
    for line in code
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

/// What is wrong with the module order of `files`, one line each.
fn violations(files: &[File], layered: &BTreeMap<ModPath, BTreeMap<String, usize>>) -> Vec<String> {
    // Folders and their children.
    let mut children: BTreeMap<ModPath, BTreeSet<String>> = BTreeMap::new();
    for f in files {
        for k in 0..f.module.len() {
            let parent = f.module[..k].to_vec();
            children
                .entry(parent)
                .or_default()
                .insert(f.module[k].clone());
        }
    }
    // The binary (main.rs, cli/) and the library share src/: the crate
    // root's children are the library's modules and `cli`.
    let mut edges: BTreeSet<(ModPath, String, String)> = BTreeSet::new();
    for f in files {
        let code = if f.is_mod {
            f.code
                .lines()
                .filter(|l| !declares_or_reexports(l))
                .collect::<Vec<_>>()
                .join("\n")
        } else {
            f.code.clone()
        };
        let g = File {
            module: f.module.clone(),
            is_mod: f.is_mod,
            code,
        };
        let none = BTreeSet::new();
        let kids = children.get(&f.module).unwrap_or(&none);
        for r in references(&g, kids) {
            for (folder, kids) in &children {
                let n = folder.len();
                if r.len() <= n
                    || r[..n] != folder[..]
                    || f.module.len() < n
                    || f.module[..n] != folder[..]
                {
                    continue;
                }
                let source = match f.module.get(n) {
                    Some(c) => c.clone(),
                    None => "mod.rs".to_owned(),
                };
                let target = match kids.contains(&r[n]) {
                    true => r[n].clone(),
                    false => "mod.rs".to_owned(),
                };
                if source != target {
                    edges.insert((folder.clone(), source, target));
                }
            }
        }
    }
    let mut out = Vec::new();
    let show = |folder: &ModPath| match folder.is_empty() {
        true => "src".to_owned(),
        false => format!("src/{}", folder.join("/")),
    };
    for (folder, a, b) in &edges {
        if a < b && edges.contains(&(folder.clone(), b.clone(), a.clone())) {
            out.push(format!("{}: {a} <-> {b}", show(folder)));
        }
        if let Some(l) = layered.get(folder) {
            if let (Some(la), Some(lb)) = (l.get(a), l.get(b)) {
                if lb >= la {
                    out.push(format!(
                        "{}: {a} (layer {la}) uses {b} (layer {lb})",
                        show(folder)
                    ));
                }
            }
        }
    }
    out
}

/// The folders with a stated layer order: the library's and the commands'.
fn stated_layers(files: &[File]) -> BTreeMap<ModPath, BTreeMap<String, usize>> {
    let mut out = BTreeMap::new();
    let lib = std::fs::read_to_string(src().join("lib.rs")).unwrap();
    out.insert(Vec::new(), layers(&lib));
    let cli = std::fs::read_to_string(src().join("cli/mod.rs")).unwrap();
    out.insert(vec!["cli".to_owned()], layers(&cli));
    // Every child of those folders is on a layer.
    for (folder, l) in &out {
        let kids: BTreeSet<&String> = files
            .iter()
            .filter(|f| f.module.len() > folder.len() && f.module[..folder.len()] == folder[..])
            .map(|f| &f.module[folder.len()])
            .filter(|k| !(folder.is_empty() && *k == "cli"))
            .collect();
        let listed: BTreeSet<&String> = l.keys().collect();
        assert_eq!(
            kids, listed,
            "the layers of {folder:?} list every child, no more"
        );
    }
    out
}

#[test]
fn the_crate_keeps_its_module_order() {
    let files = files();
    let layered = stated_layers(&files);
    let wrong = violations(&files, &layered);
    assert!(wrong.is_empty(), "module order:\n{}", wrong.join("\n"));
}

#[test]
fn a_planted_edge_is_found_in_cli_and_in_base() {
    let files = files();
    let layered = stated_layers(&files);
    let plant = |module: &[&str], line: &str| -> Vec<String> {
        let mut planted: Vec<File> = files
            .iter()
            .map(|f| File {
                module: f.module.clone(),
                is_mod: f.is_mod,
                code: f.code.clone(),
            })
            .collect();
        let f = planted
            .iter_mut()
            .find(|f| f.module == module)
            .expect("the file");
        f.code.push_str(line);
        violations(&planted, &layered)
    };
    // A lower command module using a higher one.
    let v = plant(&["cli", "args"], "\nuse super::grid::run;\n");
    assert!(v.iter().any(|l| l.contains("src/cli: args")), "{v:?}");
    // base/mod.rs using a child that uses it.
    let v = plant(&["base"], "\nfn f() { check::gap(1.0, 1.0); }\n");
    assert!(
        v.iter().any(|l| l.contains("src/base: check <-> mod.rs")),
        "{v:?}"
    );
    // Two siblings through `super::super` from a sub-folder.
    let v = plant(&["figures", "style"], "\nuse super::cost_map::CostMap;\n");
    assert!(
        v.iter()
            .any(|l| l.contains("src/figures: cost_map <-> style")),
        "{v:?}"
    );
}

#[test]
fn the_parser_sees_groups_and_paths() {
    let code =
        "use crate::{base::X, cost, figures::{A, B}};\nlet y = crate::limits::f();\nnot_crate::z";
    let got: BTreeSet<Vec<String>> = paths_after(code, "crate::").into_iter().collect();
    let want: BTreeSet<Vec<String>> = [
        vec!["base", "X"],
        vec!["cost"],
        vec!["figures", "A"],
        vec!["figures", "B"],
        vec!["limits", "f"],
    ]
    .into_iter()
    .map(|v| v.into_iter().map(String::from).collect())
    .collect();
    assert_eq!(got, want);
}
