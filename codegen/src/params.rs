//! Mechanism description files (`params/*.toml`): loading and validation.
//!
//! Every key is required and no unknown key is accepted, so a typo never
//! silently falls back to a default.

use std::path::{Path, PathBuf};

use thiserror::Error;

/// Physical parameters of the arm and door, SI units.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Mechanism {
    pub l1: f64,
    pub l2: f64,
    pub m1: f64,
    pub m2: f64,
    /// Centre of mass of link 1, from joint 1 along the link.
    pub c1: f64,
    /// Centre of mass of link 2, from joint 2 along the link.
    pub c2: f64,
    /// Inertias about the centres of mass.
    pub i1: f64,
    pub i2: f64,
    /// Hinge to knob.
    pub l3: f64,
    pub door_mass: f64,
    /// Door centre of mass, from the hinge along the door.
    pub door_com: f64,
    /// Door inertia about its centre of mass.
    pub door_inertia: f64,
}

/// The door-opening task: boundary conditions (1) and spline size.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Task {
    /// T [s].
    pub duration: f64,
    /// φ_T [rad].
    pub final_angle: f64,
    /// n, the number of spline segments.
    pub segments: usize,
}

/// A whole params file.
#[derive(Clone, Debug, PartialEq)]
pub struct ParamsFile {
    /// Module name in `generated/` (a Rust identifier).
    pub name: String,
    pub mechanism: Mechanism,
    pub task: Task,
    /// Mechanism parameters kept as runtime inputs, as "section.key".
    pub runtime: Vec<String>,
}

/// The largest accepted number of spline segments.
pub const MAX_SEGMENTS: usize = 64;

/// Why a params file was refused. Every variant names the field.
#[derive(Debug, Error)]
pub enum ParamsError {
    // Not named `source`: the message already carries it, and a source
    // would print twice in an error chain.
    #[error("{path}: cannot read: {reason}")]
    Read {
        path: PathBuf,
        reason: std::io::Error,
    },
    #[error("{path}: not valid TOML: {message}")]
    Toml { path: PathBuf, message: String },
    #[error("{path}: missing key `{field}`")]
    Missing { path: PathBuf, field: String },
    #[error("{path}: unknown key `{field}`")]
    Unknown { path: PathBuf, field: String },
    #[error("{path}: `{field}` has the wrong type: expected {expected}")]
    Type {
        path: PathBuf,
        field: String,
        expected: &'static str,
    },
    #[error("{path}: `{field}` = {value}: {problem}")]
    Value {
        path: PathBuf,
        field: String,
        value: String,
        problem: String,
    },
}

/// (section, key) of every mechanism parameter, in `Mechanism` field order.
pub const MECHANISM_KEYS: [(&str, &str); 12] = [
    ("arm", "l1"),
    ("arm", "l2"),
    ("arm", "m1"),
    ("arm", "m2"),
    ("arm", "c1"),
    ("arm", "c2"),
    ("arm", "i1"),
    ("arm", "i2"),
    ("door", "l3"),
    ("door", "mass"),
    ("door", "com"),
    ("door", "inertia"),
];

impl Mechanism {
    /// Values in `MECHANISM_KEYS` order.
    pub fn values(&self) -> [f64; 12] {
        [
            self.l1,
            self.l2,
            self.m1,
            self.m2,
            self.c1,
            self.c2,
            self.i1,
            self.i2,
            self.l3,
            self.door_mass,
            self.door_com,
            self.door_inertia,
        ]
    }

    /// Inverse of [`Mechanism::values`].
    pub fn from_values(v: [f64; 12]) -> Self {
        Mechanism {
            l1: v[0],
            l2: v[1],
            m1: v[2],
            m2: v[3],
            c1: v[4],
            c2: v[5],
            i1: v[6],
            i2: v[7],
            l3: v[8],
            door_mass: v[9],
            door_com: v[10],
            door_inertia: v[11],
        }
    }

    /// Door inertia about the hinge (parallel-axis theorem).
    pub fn hinge_inertia(&self) -> f64 {
        self.door_inertia + self.door_mass * self.door_com * self.door_com
    }
}

/// Loads and validates a params file.
pub fn load(path: &Path) -> Result<ParamsFile, ParamsError> {
    let text = std::fs::read_to_string(path).map_err(|reason| ParamsError::Read {
        path: path.to_owned(),
        reason,
    })?;
    parse(&text, path)
}

/// Parses and validates params text; `path` only labels errors.
pub fn parse(text: &str, path: &Path) -> Result<ParamsFile, ParamsError> {
    let p = || path.to_owned();
    let root: toml::Table = text
        .parse()
        .map_err(|e: toml::de::Error| ParamsError::Toml {
            path: p(),
            message: e.message().to_owned(),
        })?;
    let allowed_top = ["name", "arm", "door", "task", "codegen"];
    for key in root.keys() {
        if !allowed_top.contains(&key.as_str()) {
            return Err(ParamsError::Unknown {
                path: p(),
                field: key.clone(),
            });
        }
    }
    let name = match root.get("name") {
        None => return Err(missing(path, "name")),
        Some(toml::Value::String(s)) => s.clone(),
        Some(_) => return Err(wrong_type(path, "name", "a string")),
    };
    if !is_identifier(&name) {
        return Err(value_err(
            path,
            "name",
            format!("{name:?}"),
            "must be a lowercase Rust identifier ([a-z_][a-z0-9_]*)",
        ));
    }

    let arm = section(
        &root,
        path,
        "arm",
        &["l1", "l2", "m1", "m2", "c1", "c2", "i1", "i2"],
    )?;
    let door = section(&root, path, "door", &["l3", "mass", "com", "inertia"])?;
    let task = section(
        &root,
        path,
        "task",
        &["duration", "final_angle", "segments"],
    )?;
    let codegen = section(&root, path, "codegen", &["runtime"])?;

    let mut values = [0.0; 12];
    for (slot, (sec, key)) in values.iter_mut().zip(MECHANISM_KEYS) {
        let table = if sec == "arm" { arm } else { door };
        *slot = positive(table, path, sec, key)?;
    }
    let mechanism = Mechanism::from_values(values);
    for (field, com, len) in [
        ("arm.c1", mechanism.c1, mechanism.l1),
        ("arm.c2", mechanism.c2, mechanism.l2),
        ("door.com", mechanism.door_com, mechanism.l3),
    ] {
        if com > len {
            return Err(value_err(
                path,
                field,
                com.to_string(),
                format!("the centre of mass lies outside its link (length {len})"),
            ));
        }
    }

    let duration = positive(task, path, "task", "duration")?;
    let final_angle = positive(task, path, "task", "final_angle")?;
    if final_angle >= std::f64::consts::PI {
        return Err(value_err(
            path,
            "task.final_angle",
            final_angle.to_string(),
            "must be below pi: the door cannot swing through the wall",
        ));
    }
    let segments = match task.get("segments") {
        None => return Err(missing(path, "task.segments")),
        Some(toml::Value::Integer(n)) => *n,
        Some(_) => return Err(wrong_type(path, "task.segments", "an integer")),
    };
    if segments < 1 || segments as u64 > MAX_SEGMENTS as u64 {
        return Err(value_err(
            path,
            "task.segments",
            segments.to_string(),
            format!("must be between 1 and {MAX_SEGMENTS}"),
        ));
    }

    let runtime = match codegen.get("runtime") {
        None => return Err(missing(path, "codegen.runtime")),
        Some(toml::Value::Array(items)) => {
            let mut out = Vec::new();
            for item in items {
                let toml::Value::String(s) = item else {
                    return Err(wrong_type(path, "codegen.runtime", "an array of strings"));
                };
                if !MECHANISM_KEYS
                    .iter()
                    .any(|(sec, key)| format!("{sec}.{key}") == *s)
                {
                    return Err(value_err(
                        path,
                        "codegen.runtime",
                        format!("{s:?}"),
                        "not a mechanism parameter (expected e.g. \"door.mass\")",
                    ));
                }
                if !out.contains(s) {
                    out.push(s.clone());
                }
            }
            out
        }
        Some(_) => return Err(wrong_type(path, "codegen.runtime", "an array of strings")),
    };

    Ok(ParamsFile {
        name,
        mechanism,
        task: Task {
            duration,
            final_angle,
            segments: segments as usize,
        },
        runtime,
    })
}

fn section<'a>(
    root: &'a toml::Table,
    path: &Path,
    name: &str,
    keys: &[&str],
) -> Result<&'a toml::Table, ParamsError> {
    let table = match root.get(name) {
        None => return Err(missing(path, name)),
        Some(toml::Value::Table(t)) => t,
        Some(_) => return Err(wrong_type(path, name, "a table")),
    };
    for key in table.keys() {
        if !keys.contains(&key.as_str()) {
            return Err(ParamsError::Unknown {
                path: path.to_owned(),
                field: format!("{name}.{key}"),
            });
        }
    }
    Ok(table)
}

fn positive(table: &toml::Table, path: &Path, sec: &str, key: &str) -> Result<f64, ParamsError> {
    let field = format!("{sec}.{key}");
    let v = match table.get(key) {
        None => return Err(missing(path, &field)),
        Some(toml::Value::Float(x)) => *x,
        Some(toml::Value::Integer(i)) => *i as f64,
        Some(_) => return Err(wrong_type(path, &field, "a number")),
    };
    if !v.is_finite() {
        return Err(value_err(
            path,
            &field,
            v.to_string(),
            "must be a finite number",
        ));
    }
    if v <= 0.0 {
        return Err(value_err(path, &field, v.to_string(), "must be positive"));
    }
    Ok(v)
}

fn is_identifier(s: &str) -> bool {
    let mut chars = s.chars();
    matches!(chars.next(), Some('a'..='z' | '_'))
        && chars.all(|c| matches!(c, 'a'..='z' | '0'..='9' | '_'))
}

fn missing(path: &Path, field: &str) -> ParamsError {
    ParamsError::Missing {
        path: path.to_owned(),
        field: field.to_owned(),
    }
}

fn wrong_type(path: &Path, field: &str, expected: &'static str) -> ParamsError {
    ParamsError::Type {
        path: path.to_owned(),
        field: field.to_owned(),
        expected,
    }
}

fn value_err(path: &Path, field: &str, value: String, problem: impl Into<String>) -> ParamsError {
    ParamsError::Value {
        path: path.to_owned(),
        field: field.to_owned(),
        value,
        problem: problem.into(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const PAPER: &str = include_str!("../../params/paper.toml");

    fn err(text: &str) -> String {
        parse(text, Path::new("x.toml")).unwrap_err().to_string()
    }

    #[test]
    fn paper_file_loads() {
        let p = parse(PAPER, Path::new("paper.toml")).unwrap();
        assert_eq!(p.name, "paper");
        assert!((p.mechanism.hinge_inertia() - 4.51625).abs() < 1e-12);
        assert_eq!(p.task.segments, 4);
    }

    #[test]
    fn each_bad_field_is_named() {
        let cases: &[(&str, &str, &str)] = &[
            ("l1 = 0.5 ", "", "missing key `arm.l1`"),
            ("m2 = 1.55", "m2 = 1.55\nm3 = 1.0", "unknown key `arm.m3`"),
            ("l2 = 0.5 ", "l2 = 0.0 ", "`arm.l2` = 0: must be positive"),
            (
                "mass = 32.1",
                "mass = -1.0",
                "`door.mass` = -1: must be positive",
            ),
            (
                "i1 = 0.129",
                "i1 = nan",
                "`arm.i1` = NaN: must be a finite number",
            ),
            ("i2 = 0.0323", "i2 = \"x\"", "`arm.i2` has the wrong type"),
            (
                "c1 = 0.25",
                "c1 = 0.7",
                "`arm.c1` = 0.7: the centre of mass lies outside",
            ),
            ("segments = 4", "segments = 0", "`task.segments` = 0"),
            ("duration = 2.0", "duration = -2.0", "`task.duration` = -2"),
        ];
        for (from, to, want) in cases {
            assert!(PAPER.contains(from), "{from}");
            let got = err(&PAPER.replacen(from, to, 1));
            assert!(got.contains(want), "{from} -> {to}: {got}");
        }
    }

    #[test]
    fn not_toml_is_refused() {
        assert!(err("this is [not toml").contains("not valid TOML"));
    }
}
