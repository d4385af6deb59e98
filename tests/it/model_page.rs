//! The model is documented in the repository: docs/model.md exists and
//! covers what the code cites it for, no file cites the notes that once
//! lived outside it, and every link to the page (with its `#section`)
//! resolves.

use std::path::PathBuf;
use std::process::Command;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The repository's tracked files (and new ones not yet committed).
fn files() -> Vec<String> {
    let o = Command::new("git")
        .args([
            "ls-files",
            "-z",
            "--cached",
            "--others",
            "--exclude-standard",
        ])
        .current_dir(root())
        .output()
        .expect("git ls-files");
    assert!(o.status.success(), "git ls-files failed");
    String::from_utf8_lossy(&o.stdout)
        .split('\0')
        .filter(|p| !p.is_empty() && root().join(p).is_file())
        .map(str::to_owned)
        .collect()
}

/// GitHub's anchor for a heading: lower case, spaces to `-`, other
/// punctuation dropped.
fn slug(heading: &str) -> String {
    heading
        .trim()
        .to_lowercase()
        .chars()
        .filter_map(|c| match c {
            ' ' => Some('-'),
            c if c.is_alphanumeric() || c == '-' || c == '_' => Some(c),
            _ => None,
        })
        .collect()
}

#[test]
fn the_model_page_exists_and_is_the_one_cited() {
    let page = root().join("docs/model.md");
    let text = std::fs::read_to_string(&page).expect("docs/model.md exists");
    for topic in [
        "## Frame and kinematics",
        "## The closed chain and the minimum-norm torque",
        "## The cost",
        "## The motion: splines",
        "## The door",
        "## The robot's body",
        "## Limits",
    ] {
        assert!(text.contains(topic), "docs/model.md has no {topic:?}");
    }
    // Spelled in two parts, so that this file does not cite it either.
    let old = ["MODEL", ".md"].concat();
    let citing: Vec<String> = files()
        .into_iter()
        .filter(|f| {
            std::fs::read(root().join(f))
                .map(|b| String::from_utf8_lossy(&b).contains(&old))
                .unwrap_or(false)
        })
        .collect();
    assert!(
        citing.is_empty(),
        "{old} is not in the repository; cite docs/model.md instead, in {citing:?}"
    );
    let anchors: Vec<String> = text
        .lines()
        .filter_map(|l| l.strip_prefix('#'))
        .map(|h| slug(h.trim_start_matches('#')))
        .collect();
    let mut links = 0;
    let mut bad = Vec::new();
    for f in files().iter().filter(|f| f.ends_with(".md")) {
        let body = std::fs::read_to_string(root().join(f)).unwrap();
        let dir = PathBuf::from(f)
            .parent()
            .map(PathBuf::from)
            .unwrap_or_default();
        for chunk in body.split("](").skip(1) {
            let target = chunk.split(')').next().unwrap_or("");
            let (path, anchor) = target.split_once('#').unwrap_or((target, ""));
            if !path.ends_with("model.md") {
                continue;
            }
            links += 1;
            if root().join(&dir).join(path).canonicalize().ok() != page.canonicalize().ok() {
                bad.push(format!("{f} links {target}, which is not docs/model.md"));
            } else if !anchor.is_empty() && !anchors.iter().any(|a| a == anchor) {
                bad.push(format!(
                    "{f} links {target}: docs/model.md has no such section"
                ));
            }
        }
    }
    assert!(links >= 3, "only {links} links to docs/model.md");
    assert!(bad.is_empty(), "{}", bad.join("\n"));
}
