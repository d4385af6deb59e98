//! The arm–door mechanism description (`params/*.toml`): the one schema of
//! a params file, its loading and its validation.
//!
//! The file is read by serde into [`schema`] with `deny_unknown_fields`,
//! so a typo never silently falls back to a default; [`validate`] then
//! checks every range. Every error names the file and the field.

mod error;
mod schema;
mod validate;

use std::path::Path;

pub use error::ParamsError;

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
    /// The model's name; codegen uses it as the module name in
    /// `generated/` (a lowercase Rust identifier). Optional at run time.
    pub name: Option<String>,
    pub mechanism: Mechanism,
    pub task: Task,
    /// `[codegen] runtime`: mechanism parameters the generator keeps as
    /// runtime inputs, as "section.key" (empty when the section is absent).
    pub runtime: Vec<String>,
}

/// A loaded params file and where it came from.
#[derive(Clone, Debug, PartialEq)]
pub struct Source {
    pub file: ParamsFile,
    /// The path, or "built-in params/paper.toml".
    pub origin: String,
}

/// The paper's params file, built in.
pub const PAPER_TOML: &str = include_str!("../paper.toml");
/// The light-door params file (Remark 5), built in.
pub const LIGHT_DOOR_TOML: &str = include_str!("../light-door.toml");

impl Source {
    /// The paper's model, built in.
    pub fn paper() -> Self {
        Self::builtin(PAPER_TOML, "params/paper.toml")
    }

    /// The light-door model (Remark 5), built in.
    pub fn light_door() -> Self {
        Self::builtin(LIGHT_DOOR_TOML, "params/light-door.toml")
    }

    fn builtin(text: &str, name: &str) -> Self {
        let file = parse(text, Path::new(name)).expect("built-in params file is valid");
        Source {
            file,
            origin: format!("built-in {name}"),
        }
    }

    /// Loads `path`, or the built-in paper model when `None`.
    pub fn load(path: Option<&Path>) -> Result<Self, ParamsError> {
        match path {
            None => Ok(Self::paper()),
            Some(p) => Ok(Source {
                file: load(p)?,
                origin: p.display().to_string(),
            }),
        }
    }

    /// Whether this is one of the files built into the binary.
    pub fn is_builtin(&self) -> bool {
        self.origin.starts_with("built-in ")
    }
}

/// The largest accepted number of spline segments.
pub const MAX_SEGMENTS: usize = 64;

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
    let raw = schema::read(text).map_err(|e| e.at(path))?;
    validate::validate(raw).map_err(|e| e.at(path))
}
