//! Symbolic derivation of the arm–door dynamics and emission of
//! branch-free Rust evaluators. A leaf: nothing at run time depends on it.
//!
//! The pipeline, one module per stage: a params file (`door-params`) →
//! [`derive`] (mechanism → expressions, in the [`expr`] arena with the
//! [`simplify`]ing constructors, [`diff`]erentiation and the [`poly`]
//! normal form) → [`kernel`] (the fused hot-loop evaluator) → [`module`]
//! (folding parameters; outputs named by [`layout`]) → [`cse`]
//! (straight-line code, op counts) → [`emit`] / [`emit_crate`] (Rust
//! source) → [`generate`] (every file of `generated/`).
//!
//! Two ways to use it:
//! - `cargo codegen` regenerates the checked-in `generated/` crate from
//!   every `params/*.toml`;
//! - [`generate()`] writes one self-contained evaluator file from one
//!   params file, for a `build.rs` (see `examples/embed`).

pub mod cse;
pub mod derive;
pub mod diff;
pub mod emit;
pub mod emit_crate;
pub mod expr;
pub mod generate;
pub mod kernel;
pub mod layout;
pub mod module;
pub mod nlink;
pub mod poly;
pub mod simplify;
pub mod stages;
pub mod standalone;

use std::path::{Path, PathBuf};

pub use generate::GenerateError;

/// Derives the evaluators of the params file at `params` and writes them
/// as one file `<out_dir>/<name>.rs`, where `name` is the file's `name`
/// (or its stem). Returns the path written. The file is meant for
/// `include!`: it holds `math`, the output structs, `Params`, `FOLDED`
/// and every evaluator function (`kernel`, `torque_force`, ...), with
/// every parameter folded but those listed under `[codegen] runtime`.
pub fn generate(
    params: impl AsRef<Path>,
    out_dir: impl AsRef<Path>,
) -> Result<PathBuf, GenerateError> {
    let path = params.as_ref();
    let file = door_params::load(path)?;
    let name = file.name.clone().unwrap_or_else(|| {
        let stem = path.file_stem().map(|s| s.to_string_lossy().into_owned());
        stem.unwrap_or_default()
            .chars()
            .map(|c| {
                if c.is_ascii_alphanumeric() {
                    c.to_ascii_lowercase()
                } else {
                    '_'
                }
            })
            .collect()
    });
    let m = module::build(
        &name,
        Some(&path.display().to_string()),
        module::Folding::File {
            mechanism: &file.mechanism,
            runtime: &file.runtime,
        },
    );
    let text = standalone::file(&m, &path.display().to_string());
    let out = out_dir.as_ref().join(format!("{name}.rs"));
    // Unchanged output keeps its mtime, so dependants do not rebuild.
    if std::fs::read_to_string(&out).ok().as_deref() != Some(text.as_str()) {
        std::fs::write(&out, text).map_err(|reason| GenerateError::Write {
            path: out.clone(),
            reason,
        })?;
    }
    Ok(out)
}

/// Derives the N-link evaluators (`door_codegen::nlink`) of the arm of the
/// params file at `params`, in either form and for any N ≥ 2, and writes
/// them as one file `<out_dir>/<name>.rs` for `include!`, with the file's
/// values as `PARAMS` and `HINGE_INERTIA`. Returns the path written.
pub fn generate_arm(
    params: impl AsRef<Path>,
    out_dir: impl AsRef<Path>,
) -> Result<PathBuf, GenerateError> {
    let path = params.as_ref();
    let file = door_params::load_arm(path)?;
    let stem = path
        .file_stem()
        .map(|s| s.to_string_lossy().replace('-', "_"))
        .unwrap_or_default();
    let name = file.name.clone().unwrap_or(stem);
    let m = nlink::build(file.arm.n());
    let text = nlink::standalone_text(&m, &file, &path.display().to_string());
    let out = out_dir.as_ref().join(format!("{name}.rs"));
    if std::fs::read_to_string(&out).ok().as_deref() != Some(text.as_str()) {
        std::fs::write(&out, text).map_err(|reason| GenerateError::Write {
            path: out.clone(),
            reason,
        })?;
    }
    Ok(out)
}
