//! Why a params file was refused. Every variant names the file and the field.

use std::path::{Path, PathBuf};

use thiserror::Error;

/// Why a params file was refused.
#[derive(Debug, Error)]
pub enum ParamsError {
    // Not named `source`: the message already carries it, and a source
    // would print twice in an error chain.
    #[error("{path}: cannot read: {reason}")]
    Read {
        path: PathBuf,
        reason: std::io::Error,
    },
    #[error("{path}: not a door-opt JSON record: {message}")]
    Record { path: PathBuf, message: String },
    #[error("{path}: not valid TOML: {message}")]
    Toml { path: PathBuf, message: String },
    #[error("{path}: missing key `{field}`")]
    Missing { path: PathBuf, field: String },
    /// `hint` is empty or says what was probably meant ("; did you mean …?").
    #[error("{path}: unknown key `{field}`{hint}")]
    Unknown {
        path: PathBuf,
        field: String,
        hint: String,
    },
    #[error("{path}: `{field}` has the wrong type: expected {expected}")]
    Type {
        path: PathBuf,
        field: String,
        expected: String,
    },
    #[error("{path}: `{field}` = {value}: {problem}")]
    Value {
        path: PathBuf,
        field: String,
        value: String,
        problem: String,
    },
}

impl ParamsError {
    /// The "section.key" the error is about, if it is about one.
    pub fn field(&self) -> Option<&str> {
        match self {
            ParamsError::Read { .. } | ParamsError::Record { .. } | ParamsError::Toml { .. } => {
                None
            }
            ParamsError::Missing { field, .. }
            | ParamsError::Unknown { field, .. }
            | ParamsError::Type { field, .. }
            | ParamsError::Value { field, .. } => Some(field),
        }
    }
}

/// A refusal before the file's name is attached.
#[derive(Debug)]
pub(crate) enum Fault {
    Toml(String),
    Missing(String),
    Unknown {
        field: String,
        hint: String,
    },
    Type {
        field: String,
        expected: String,
    },
    Value {
        field: String,
        value: String,
        problem: String,
    },
}

impl Fault {
    pub(crate) fn value(field: &str, value: impl ToString, problem: impl Into<String>) -> Fault {
        Fault::Value {
            field: field.to_owned(),
            value: value.to_string(),
            problem: problem.into(),
        }
    }

    /// An unknown key, with no hint.
    pub(crate) fn unknown(field: &str) -> Fault {
        Fault::Unknown {
            field: field.to_owned(),
            hint: String::new(),
        }
    }

    pub(crate) fn at(self, path: &Path) -> ParamsError {
        let path = path.to_owned();
        match self {
            Fault::Toml(message) => ParamsError::Toml { path, message },
            Fault::Missing(field) => ParamsError::Missing { path, field },
            Fault::Unknown { field, hint } => ParamsError::Unknown { path, field, hint },
            Fault::Type { field, expected } => ParamsError::Type {
                path,
                field,
                expected,
            },
            Fault::Value {
                field,
                value,
                problem,
            } => ParamsError::Value {
                path,
                field,
                value,
                problem,
            },
        }
    }
}
