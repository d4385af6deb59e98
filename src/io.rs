//! File output that never clobbers a link: a path through a symlink is
//! written through it, as `cp` and `tee` do. A regular file is replaced
//! atomically (a uniquely named temporary file beside the link's target,
//! then a rename), so an interrupted run never leaves a half-written file;
//! a device, a FIFO or a path under /dev or /proc is written in place,
//! never renamed over. `-` is stdout.

use std::io::Write;
use std::path::{Path, PathBuf};

/// Symlinks followed before giving up, as Linux's own limit (ELOOP).
const MAX_LINKS: usize = 40;

/// Where the bytes for a path the user named go.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Target {
    /// `-`.
    Stdout,
    /// A device, FIFO, socket or a path under /dev or /proc: opened and
    /// written where it is (appending, so a regular file behind
    /// /dev/stdout keeps what the run printed before).
    InPlace(PathBuf),
    /// A regular file, new or existing, after following every link:
    /// replaced atomically.
    Replace(PathBuf),
}

/// True for `-`, which means stdout.
pub fn is_stdout(path: &Path) -> bool {
    path.as_os_str() == "-"
}

/// Where writing `path` puts the bytes; no file is touched.
pub fn target(path: &Path) -> std::io::Result<Target> {
    if is_stdout(path) {
        return Ok(Target::Stdout);
    }
    if is_special(path) {
        return Ok(Target::InPlace(path.to_path_buf()));
    }
    let resolved = resolve_links(path)?;
    if is_special(&resolved) {
        return Ok(Target::InPlace(resolved));
    }
    match std::fs::metadata(&resolved) {
        Ok(m) if !m.is_file() && !m.is_dir() => Ok(Target::InPlace(resolved)),
        _ => Ok(Target::Replace(resolved)),
    }
}

/// Writes `bytes` to `path` (see [`Target`]), creating a regular file's
/// folder if needed.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    match target(path)? {
        Target::Stdout => {
            let mut out = std::io::stdout().lock();
            out.write_all(bytes)?;
            out.flush()
        }
        Target::InPlace(p) => {
            let mut f = std::fs::OpenOptions::new().append(true).open(p)?;
            f.write_all(bytes)?;
            f.flush()
        }
        Target::Replace(p) => replace(&p, bytes),
    }
}

/// A path under /dev or /proc, by its text: these are devices and
/// descriptors (/dev/stdout → /proc/self/fd/1 → a pipe), never files to
/// rename over.
fn is_special(path: &Path) -> bool {
    let abs = if path.is_absolute() {
        path.to_path_buf()
    } else {
        match std::env::current_dir() {
            Ok(d) => d.join(path),
            Err(_) => return false,
        }
    };
    abs.starts_with("/dev") || abs.starts_with("/proc")
}

/// `path` with its last component's symlinks followed, even to a target
/// that does not exist yet (a dangling link makes its target, as `cp`
/// does), up to the first path under /dev or /proc (whose links, such as
/// /proc/self/fd/1 → `pipe:[…]`, are not paths). A relative link is read
/// from the link's folder.
fn resolve_links(path: &Path) -> std::io::Result<PathBuf> {
    let mut p = path.to_path_buf();
    for _ in 0..MAX_LINKS {
        if is_special(&p) {
            return Ok(p);
        }
        match std::fs::symlink_metadata(&p) {
            Ok(m) if m.file_type().is_symlink() => {
                let to = std::fs::read_link(&p)?;
                p = if to.is_absolute() {
                    to
                } else {
                    parent_of(&p).join(to)
                };
            }
            _ => return Ok(p),
        }
    }
    Err(std::io::Error::other(format!(
        "{}: more than {MAX_LINKS} symlinks in a row",
        path.display()
    )))
}

/// The folder a file named by `path` lives in (`.` for a bare name).
pub fn parent_of(path: &Path) -> &Path {
    match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    }
}

fn replace(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    if path.file_name().is_none() {
        return Err(std::io::Error::new(
            std::io::ErrorKind::InvalidInput,
            "no file name",
        ));
    }
    let dir = parent_of(path);
    std::fs::create_dir_all(dir)?;
    let mut builder = tempfile::Builder::new();
    builder.prefix(".door-opt-").suffix(".tmp");
    // tempfile creates 0600 files; an output gets a new file's usual mode,
    // 0666 less the umask (open(2) applies it).
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        builder.permissions(std::fs::Permissions::from_mode(0o666));
    }
    let mut tmp = builder.tempfile_in(dir)?;
    tmp.write_all(bytes)?;
    tmp.as_file().sync_all()?;
    tmp.persist(path).map_err(|e| e.error)?;
    Ok(())
}
