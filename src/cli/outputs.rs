//! The outputs a command was asked to write, checked before any
//! computation: a file, a CSV (or stdout), a folder or a tree of them.

use std::path::{Path, PathBuf};

use anyhow::anyhow;
use door::io::parent_of;

use super::common::{usage, Failure};

/// An output file the user named: it must not be a folder, and its folder
/// must exist (a missing one is refused, not created, so a typo in the path
/// never makes a tree of folders). A symlink is checked where it points,
/// since the output is written through it (src/io.rs); `-` is stdout, and
/// a device or descriptor must exist. Checked before any computation.
pub fn check_output_file(path: &Path, flag: &str) -> Result<(), Failure> {
    let target =
        door::io::target(path).map_err(|e| usage(anyhow!("--{flag} {}: {e}", path.display())))?;
    let file = match target {
        door::io::Target::Stdout => return Ok(()),
        door::io::Target::InPlace(p) => {
            // Not opened here: a FIFO's open blocks until it has a reader.
            return std::fs::metadata(&p).map(drop).map_err(|e| {
                usage(anyhow!(
                    "--{flag} {}: cannot write {} ({e}); a path under /dev or /proc, \
                     a device or a FIFO is written in place and must exist",
                    path.display(),
                    p.display()
                ))
            });
        }
        door::io::Target::Replace(p) => p,
    };
    if file.is_dir() {
        return Err(usage(anyhow!(
            "--{flag} {}: is a folder; give a file name in it",
            path.display()
        )));
    }
    let parent = parent_of(&file);
    check_existing_dir(parent, path, flag)?;
    check_writable(parent, path, flag)
}

/// `--csv FILE`, checked; true when it is `-` (stdout), where the text
/// report goes to stderr so that stdout is the CSV alone. With `--json`,
/// `-` is refused: both would go to stdout.
pub fn check_csv(csv: Option<&Path>, json: bool) -> Result<bool, Failure> {
    let Some(path) = csv else { return Ok(false) };
    let to_stdout = door::io::is_stdout(path);
    if to_stdout && json {
        return Err(usage(anyhow!(
            "--csv - with --json: both would go to stdout; give the CSV a file name"
        )));
    }
    check_output_file(path, "csv")?;
    Ok(to_stdout)
}

/// An output folder the user named: it may be created, but only inside a
/// folder that exists; where it exists, it must be writable, else its
/// parent must be.
pub fn check_output_dir(path: &Path, flag: &str) -> Result<(), Failure> {
    if door::io::is_stdout(path) {
        return Err(usage(anyhow!(
            "--{flag} -: takes a folder, not stdout; give a folder's name"
        )));
    }
    if path.exists() {
        if path.is_dir() {
            return check_writable(path, path, flag);
        }
        return Err(usage(anyhow!(
            "--{flag} {}: exists and is not a folder",
            path.display()
        )));
    }
    let parent = parent_of(path);
    check_existing_dir(parent, path, flag)?;
    check_writable(parent, path, flag)
}

/// `reproduce`'s and `plot`'s folder and its `figures/` inside, where the
/// folder already exists (a new folder's `figures/` is new too).
pub fn check_output_tree(dir: &Path, flag: &str) -> Result<(), Failure> {
    check_output_dir(dir, flag)?;
    if dir.is_dir() {
        check_output_dir(&dir.join("figures"), flag)?;
    }
    Ok(())
}

/// Creates and removes a file in `dir`, as the output will be written
/// (src/io.rs), so that a read-only or special folder is found before any
/// computation rather than after it.
fn check_writable(dir: &Path, path: &Path, flag: &str) -> Result<(), Failure> {
    let nanos = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.subsec_nanos());
    let probe = dir.join(format!(".door-opt-probe-{}-{nanos}", std::process::id()));
    let made = std::fs::OpenOptions::new()
        .write(true)
        .create_new(true)
        .open(&probe);
    let result = made.and_then(|f| {
        drop(f);
        std::fs::remove_file(&probe)
    });
    result.map_err(|e| {
        usage(anyhow!(
            "--{flag} {}: cannot write in the folder {} (creating a file there fails: {e})",
            path.display(),
            dir.display()
        ))
    })
}

fn check_existing_dir(dir: &Path, path: &Path, flag: &str) -> Result<(), Failure> {
    if dir.is_dir() {
        return Ok(());
    }
    let hint = similar_dir(dir)
        .map(|d| format!(" (did you mean {}?)", d.display()))
        .unwrap_or_default();
    Err(usage(anyhow!(
        "--{flag} {}: the folder {} does not exist{hint}; create it first",
        path.display(),
        dir.display()
    )))
}

/// An existing folder beside `dir` whose name is within two edits of its.
fn similar_dir(dir: &Path) -> Option<PathBuf> {
    let name = dir.file_name()?.to_str()?;
    let parent = match dir.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    };
    let mut best: Option<(usize, PathBuf)> = None;
    for entry in std::fs::read_dir(parent).ok()?.flatten() {
        let path = entry.path();
        let Some(other) = entry.file_name().to_str().map(str::to_owned) else {
            continue;
        };
        let d = door::params::suggest::distance(name, &other);
        if path.is_dir() && d <= 2 && best.as_ref().is_none_or(|(b, _)| d < *b) {
            best = Some((d, path));
        }
    }
    best.map(|(_, p)| p)
}
