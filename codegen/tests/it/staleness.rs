//! The checked-in `generated/` must be what the generator makes now from
//! `params/*.toml`; determinism: two generations are byte-identical, also
//! across processes (whose hash seeds differ).

use std::path::Path;
use std::process::Command;

use door_codegen::emit::REGENERATE;
use door_codegen::generate::{generate_default, opcounts_markdown, workspace_root};

#[test]
fn checked_in_files_are_up_to_date() {
    let out = generate_default().expect("params files load");
    let root = workspace_root();
    let mut expected: Vec<(std::path::PathBuf, String)> = out
        .files
        .iter()
        .map(|(name, text)| (root.join("generated/src").join(name), text.clone()))
        .collect();
    expected.push((
        root.join("generated/OPCOUNTS.md"),
        opcounts_markdown(&out.opcounts),
    ));
    for (path, text) in &expected {
        let on_disk = std::fs::read_to_string(path).unwrap_or_default();
        assert!(
            on_disk == *text,
            "{} is stale or missing: run `{REGENERATE}` and commit the result",
            path.display()
        );
    }
    // No module left over from a params file that is gone.
    for entry in std::fs::read_dir(root.join("generated/src")).unwrap() {
        let path = entry.unwrap().path();
        assert!(
            expected.iter().any(|(p, _)| *p == path),
            "{} is not generated any more: run `{REGENERATE}`",
            path.display()
        );
    }
}

#[test]
fn generation_is_deterministic_in_process() {
    let a = generate_default().unwrap();
    let b = generate_default().unwrap();
    assert_eq!(a.files, b.files);
    assert_eq!(
        opcounts_markdown(&a.opcounts),
        opcounts_markdown(&b.opcounts)
    );
}

fn run_into(dir: &Path) {
    let _ = std::fs::remove_dir_all(dir);
    let status = Command::new(env!("CARGO_BIN_EXE_door-codegen"))
        .arg("--out")
        .arg(dir)
        .output()
        .unwrap();
    assert!(
        status.status.success(),
        "{}",
        String::from_utf8_lossy(&status.stderr)
    );
}

#[test]
fn generation_is_deterministic_across_runs() {
    let base = std::env::temp_dir().join(format!("codegen-determinism-{}", std::process::id()));
    let (a, b) = (base.join("a"), base.join("b"));
    run_into(&a);
    run_into(&b);
    let mut names: Vec<_> = std::fs::read_dir(&a)
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    names.sort();
    assert!(names.len() >= 5, "{names:?}");
    for name in &names {
        let (x, y) = (
            std::fs::read(a.join(name)).unwrap(),
            std::fs::read(b.join(name)).unwrap(),
        );
        assert!(x == y, "{name:?} differs between two runs");
        // And equals the checked-in file.
        let checked = if name == "OPCOUNTS.md" {
            workspace_root().join("generated/OPCOUNTS.md")
        } else {
            workspace_root().join("generated/src").join(name)
        };
        assert!(
            std::fs::read(&checked).unwrap() == x,
            "{name:?}: run `{REGENERATE}`"
        );
    }
    let _ = std::fs::remove_dir_all(&base);
}
