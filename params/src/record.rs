//! Reading a params path: a TOML file, or the JSON a `door-opt` run wrote,
//! whose `params_resolved` table (every value as the run used it) is the
//! params file again, so `door-opt --params run.json …` re-runs it. The
//! bytes read are hashed (SHA-256, as `sha256sum` prints it) for the record.

use std::path::Path;

use sha2::{Digest, Sha256};

use crate::ParamsError;

/// The key of a run's JSON that holds its resolved params table.
pub const RESOLVED_KEY: &str = "params_resolved";

/// What a params path holds.
pub(crate) enum Input {
    Toml(String),
    /// A run's record: its resolved table.
    Table(toml::Table),
}

/// Reads `path`: its contents and the SHA-256 of its bytes.
pub(crate) fn read(path: &Path) -> Result<(Input, String), ParamsError> {
    let text = std::fs::read_to_string(path).map_err(|reason| ParamsError::Read {
        path: path.to_owned(),
        reason,
    })?;
    let sha = sha256(text.as_bytes());
    // A TOML document cannot start with `{`; a run's JSON always does.
    if !text.trim_start().starts_with('{') {
        return Ok((Input::Toml(text), sha));
    }
    let bad = |message: String| ParamsError::Record {
        path: path.to_owned(),
        message,
    };
    let v: serde_json::Value =
        serde_json::from_str(&text).map_err(|e| bad(format!("not valid JSON: {e}")))?;
    let table = v.get(RESOLVED_KEY).ok_or_else(|| {
        bad(format!(
            "no `{RESOLVED_KEY}` (the JSON of `door-opt optimize --json` or `grid --json` has it)"
        ))
    })?;
    let table: toml::Table = serde_json::from_value(table.clone())
        .map_err(|e| bad(format!("`{RESOLVED_KEY}` is not a params table: {e}")))?;
    Ok((Input::Table(table), sha))
}

/// The SHA-256 of `bytes` in lowercase hex.
pub fn sha256(bytes: &[u8]) -> String {
    Sha256::digest(bytes)
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect()
}
