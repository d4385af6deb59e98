//! Failures into Python exceptions: the library's messages as `ValueError`
//! (bad input) and a caught panic as `RuntimeError`, so that nothing
//! unwinds across the boundary and `except Exception` sees everything
//! (PyO3's own `PanicException` derives from `BaseException`).

use std::panic::{catch_unwind, AssertUnwindSafe};

use pyo3::exceptions::{PyOSError, PyRuntimeError, PyValueError};
use pyo3::PyErr;

use door::params::ParamsError;

/// Runs `f`; a panic becomes a `RuntimeError` naming `what`.
pub fn guarded<T>(what: &str, f: impl FnOnce() -> T) -> Result<T, PyErr> {
    catch_unwind(AssertUnwindSafe(f)).map_err(|panic| {
        let msg = panic
            .downcast_ref::<&str>()
            .map(|s| (*s).to_owned())
            .or_else(|| panic.downcast_ref::<String>().cloned())
            .unwrap_or_else(|| "unknown panic".to_owned());
        PyRuntimeError::new_err(format!("{what}: internal error (please report): {msg}"))
    })
}

/// Bad input: `ValueError` with the message as is.
pub fn value_error(msg: impl std::fmt::Display) -> PyErr {
    PyValueError::new_err(msg.to_string())
}

/// A params file or mapping refused: `ValueError` with the CLI's message,
/// which names the file and the field. A file that cannot be read at all
/// is an `OSError` built from its errno, so Python gives the subclass
/// (`FileNotFoundError`, `PermissionError`, `IsADirectoryError`, …) with
/// the path as its `filename`.
pub fn params_error(e: &ParamsError) -> PyErr {
    match e {
        ParamsError::Read { path, reason } => {
            let text = reason.to_string();
            // io::Error's text ends in " (os error N)"; Python shows errno itself.
            let strerror = match text.rfind(" (os error ") {
                Some(i) => text[..i].to_owned(),
                None => text,
            };
            let path = path.display().to_string();
            match reason.raw_os_error() {
                Some(errno) => PyOSError::new_err((errno, strerror, path)),
                None => PyOSError::new_err(format!("{path}: cannot read: {strerror}")),
            }
        }
        _ => PyValueError::new_err(e.to_string()),
    }
}
