//! Atomic file output: a uniquely named temporary file in the same folder
//! (tempfile), then a rename, so an interrupted run never leaves a
//! half-written file and concurrent writers never share a temporary name.
//! The file gets the mode the umask gives any new file.

use std::io::Write;
use std::path::Path;

/// Writes `bytes` to `path` atomically, creating the parent folder.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    std::fs::create_dir_all(dir)?;
    if path.file_name().is_none() {
        return Err(std::io::Error::new(
            std::io::ErrorKind::InvalidInput,
            "no file name",
        ));
    }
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
