//! The arm–door mechanism description (`params/*.toml`): the one schema of
//! a params file, its loading and its validation.
//!
//! The file is read by serde into [`schema`] with `deny_unknown_fields`,
//! so a typo never silently falls back to a default; [`validate`] then
//! checks every range. Every error names the file and the field.

pub mod arm;
mod error;
mod ranges;
mod record;
mod schema;
pub mod suggest;
mod table;
mod validate;

use std::collections::BTreeMap;
use std::path::Path;

pub use arm::{Arm, Grasp, Link};
pub use error::ParamsError;
pub use ranges::{num, range_of, Range, JOINT_LISTS, RANGES};
pub use record::{sha256, RESOLVED_KEY};
pub use table::{parse_table, parse_table_with};
/// The TOML crate the tables of [`parse_table`] and
/// [`ParamsFile::to_table`] come from.
pub use toml;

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
    /// Door closer: closing moment at φ = 0 [N m] (spring potential
    /// V = preload·φ + ½·stiffness·φ²).
    pub closer_preload: f64,
    /// Door closer spring rate [N m/rad].
    pub closer_stiffness: f64,
    /// Door closer damping [N m s/rad] (Rayleigh D = ½(damping + viscous)φ̇²).
    pub closer_damping: f64,
    /// Hinge viscous friction [N m s/rad].
    pub friction_viscous: f64,
    /// Hinge dry friction [N m], as coulomb·tanh(φ̇/smoothing).
    pub friction_coulomb: f64,
    /// The φ̇ [rad/s] over which the dry friction turns on (tanh scale).
    pub friction_smoothing: f64,
    /// The inverse kinematics' elbow branch: +1 for θ2 ≥ 0 (the paper's),
    /// −1 for θ2 ≤ 0 (the mirrored elbow). A choice, not a property of the
    /// hardware, so the generator never folds it (one folded module serves
    /// both branches). Params files have no key for it yet: loading gives
    /// +1.
    pub elbow: f64,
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
    /// The arm: its links and its grasp.
    pub arm: Arm,
    /// The arm's actuator and joint limits and the base's heading (none of
    /// them enters the dynamics).
    pub limits: ArmLimits,
    /// The solid shapes of the robot, the door leaf and the wall; None
    /// when the file gives none of their keys (the paper's model).
    pub geometry: Option<Geometry>,
    /// `arm.elbow`: the inverse-kinematics branch.
    pub elbow: Elbow,
}

/// Which elbow the arm takes: the branch of the inverse kinematics.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Elbow {
    /// θ2 ≥ 0, the paper's.
    #[default]
    Positive,
    /// θ2 ≤ 0, the mirrored elbow.
    Negative,
    /// Both checked and solved; the better clear one kept.
    Best,
}

impl Elbow {
    /// "positive", "negative" or "best", as the params file spells it.
    pub fn name(&self) -> &'static str {
        match self {
            Elbow::Positive => "positive",
            Elbow::Negative => "negative",
            Elbow::Best => "best",
        }
    }

    /// The branches it tries, as the sign of θ2.
    pub fn signs(&self) -> &'static [f64] {
        match self {
            Elbow::Positive => &[1.0],
            Elbow::Negative => &[-1.0],
            Elbow::Best => &[1.0, -1.0],
        }
    }

    /// The branch of a sign of θ2.
    pub fn of_sign(sign: f64) -> Elbow {
        if sign < 0.0 {
            Elbow::Negative
        } else {
            Elbow::Positive
        }
    }
}

/// The top view's solid shapes (docs/model.md, "The robot's body"): the base a disc
/// about joint 1, each link a capsule, the door leaf a capsule from the
/// hinge to its free edge, the wall the line y = 0 outside the doorway.
/// A length that the file does not give is 0 (a point or a line).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Geometry {
    /// `robot.base_radius` [m].
    pub base_radius: f64,
    /// `arm.link_radius` [m].
    pub link_radius: f64,
    /// `arm.hand_length` [m]: the last part of link 2, at the knob, that
    /// grips the handle; exempt from every check.
    pub hand_length: f64,
    /// `door.width` [m]: hinge to the leaf's free edge (default l3).
    pub door_width: f64,
    /// `door.thickness` [m]: the leaf is a capsule of half this radius.
    pub door_thickness: f64,
    /// `room.wall`.
    pub wall: bool,
}

/// The arm's per-joint lists ([`JOINT_LISTS`]) and `task.base_heading`:
/// all optional; absent means unlimited, as in the paper. Each list has
/// one value per joint, from the base.
#[derive(Clone, Debug, PartialEq)]
pub struct ArmLimits {
    /// |τ_k(t)| bounds [N m].
    pub torque_max: Option<Vec<f64>>,
    /// θ_k ranges [rad] (θ1 in the base frame); ±∞ where absent.
    pub joint_min: Vec<f64>,
    pub joint_max: Vec<f64>,
    /// Further bounds |q_k(t)| ≤ m_k on the motion, by their params key
    /// (each registered by `door::limits`): the joint speeds.
    pub motion: BTreeMap<String, Vec<f64>>,
    /// The base's yaw [rad]: θ1 in the base frame is the world θ1 minus it.
    pub base_heading: f64,
}

impl Default for ArmLimits {
    /// No limits on the paper's two joints.
    fn default() -> Self {
        ArmLimits::unlimited(2)
    }
}

impl ArmLimits {
    /// No limits on an arm of `n` joints.
    pub fn unlimited(n: usize) -> Self {
        ArmLimits {
            torque_max: None,
            joint_min: vec![f64::NEG_INFINITY; n],
            joint_max: vec![f64::INFINITY; n],
            motion: BTreeMap::new(),
            base_heading: 0.0,
        }
    }

    /// Whether any joint range is given.
    pub fn has_joint_ranges(&self) -> bool {
        self.joint_min
            .iter()
            .chain(&self.joint_max)
            .any(|v| v.is_finite())
    }

    /// The number of joints the lists are for.
    pub fn joints(&self) -> usize {
        self.joint_min.len()
    }
}

/// A loaded params file and where it came from.
#[derive(Clone, Debug, PartialEq)]
pub struct Source {
    pub file: ParamsFile,
    /// The path, or "built-in params/paper.toml".
    pub origin: String,
    /// The SHA-256 of the bytes read (the file, or the built-in text), in
    /// hex; `None` for a table a front end built.
    pub sha256: Option<String>,
}

/// The paper's params file, built in.
pub const PAPER_TOML: &str = include_str!("../paper.toml");
/// The light-door params file (Remark 5), built in.
pub const LIGHT_DOOR_TOML: &str = include_str!("../light-door.toml");
/// The paper's door with a closer (the real-doors section), built in.
pub const DOOR_CLOSER_TOML: &str = include_str!("../door-closer.toml");
/// params/ur5e-planar.toml (three links, rigid grasp), built in.
pub const UR5E_PLANAR_TOML: &str = include_str!("../ur5e-planar.toml");
/// params/ur5e-planar-closer.toml, built in.
pub const UR5E_PLANAR_CLOSER_TOML: &str = include_str!("../ur5e-planar-closer.toml");
/// That door with a robot that has a body (the robot-has-a-body issue),
/// built in.
pub const DOOR_CLOSER_ROBOT_TOML: &str = include_str!("../door-closer-robot.toml");

impl Source {
    /// The paper's model, built in.
    pub fn paper() -> Self {
        Self::builtin(PAPER_TOML, "params/paper.toml")
    }

    /// The light-door model (Remark 5), built in.
    pub fn light_door() -> Self {
        Self::builtin(LIGHT_DOOR_TOML, "params/light-door.toml")
    }

    /// The paper's door with an EN 1154 size 2 closer, built in.
    pub fn door_closer() -> Self {
        Self::builtin(DOOR_CLOSER_TOML, "params/door-closer.toml")
    }

    /// params/ur5e-planar.toml: a UR5e's joints 2–4, rigid grasp, on the
    /// paper's door.
    pub fn ur5e_planar() -> Self {
        Self::builtin(UR5E_PLANAR_TOML, "params/ur5e-planar.toml")
    }

    /// params/ur5e-planar-closer.toml: the same on the size 2 closer door.
    pub fn ur5e_planar_closer() -> Self {
        Self::builtin(UR5E_PLANAR_CLOSER_TOML, "params/ur5e-planar-closer.toml")
    }

    /// Loads `path` (or the built-in paper model) with `sets` over it.
    pub fn load_with(path: Option<&Path>, sets: &[Set]) -> Result<Self, ParamsError> {
        if sets.is_empty() {
            return Self::load(path);
        }
        let mut src = match path {
            None => Source {
                file: parse_with(PAPER_TOML, Path::new("params/paper.toml"), sets)?,
                ..Self::paper()
            },
            Some(p) => {
                let (input, sha) = record::read(p)?;
                Source {
                    file: parse_input(input, p, sets)?,
                    origin: p.display().to_string(),
                    sha256: Some(sha),
                }
            }
        };
        let list: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
        src.origin = format!("{} with {}", src.origin, list.join(", "));
        Ok(src)
    }

    /// A built-in file with `sets` over it.
    pub fn builtin_with(text: &str, name: &str, sets: &[Set]) -> Self {
        let mut src = Self::builtin(text, name);
        src.file =
            parse_with(text, Path::new(name), sets).expect("valid override of a built-in file");
        let list: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
        src.origin = format!("{} with {}", src.origin, list.join(", "));
        src
    }

    /// A built-in file.
    ///
    /// # Panics
    /// If it does not load.
    pub fn builtin(text: &str, name: &str) -> Self {
        let file = parse(text, Path::new(name)).expect("built-in params file is valid");
        Source {
            file,
            origin: format!("built-in {name}"),
            sha256: Some(sha256(text.as_bytes())),
        }
    }

    /// Loads `path` (a params file, or a run's JSON record), or the
    /// built-in paper model when `None`.
    pub fn load(path: Option<&Path>) -> Result<Self, ParamsError> {
        match path {
            None => Ok(Self::paper()),
            Some(p) => {
                let (input, sha) = record::read(p)?;
                Ok(Source {
                    file: parse_input(input, p, &[])?,
                    origin: p.display().to_string(),
                    sha256: Some(sha),
                })
            }
        }
    }

    /// Whether this is one of the files built into the binary.
    pub fn is_builtin(&self) -> bool {
        self.origin.starts_with("built-in ")
    }
}

/// The largest accepted number of spline segments.
pub const MAX_SEGMENTS: usize = 64;

/// The number of mechanism parameters.
pub const N_PARAMS: usize = 19;

/// (section, key) of every mechanism parameter, in `Mechanism` field order.
/// The last, "arm.elbow", has no key in a params file yet (it is +1 when
/// loaded) and is a runtime field of every generated module.
pub const MECHANISM_KEYS: [(&str, &str); N_PARAMS] = [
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
    ("door.closer", "preload"),
    ("door.closer", "stiffness"),
    ("door.closer", "damping"),
    ("door", "friction_viscous"),
    ("door", "friction_coulomb"),
    ("door", "friction_smoothing"),
    ("arm", "elbow"),
];

/// The default of `door.friction_smoothing` [rad/s].
pub const DEFAULT_SMOOTHING: f64 = 0.05;

/// The elbow branch θ2 ≥ 0 (the paper's), the value of
/// [`Mechanism::elbow`] a loaded file gets.
pub const ELBOW_POSITIVE: f64 = 1.0;
/// The mirrored elbow branch, θ2 ≤ 0.
pub const ELBOW_NEGATIVE: f64 = -1.0;

impl Mechanism {
    /// Values in `MECHANISM_KEYS` order.
    pub fn values(&self) -> [f64; N_PARAMS] {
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
            self.closer_preload,
            self.closer_stiffness,
            self.closer_damping,
            self.friction_viscous,
            self.friction_coulomb,
            self.friction_smoothing,
            self.elbow,
        ]
    }

    /// Inverse of [`Mechanism::values`].
    pub fn from_values(v: [f64; N_PARAMS]) -> Self {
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
            closer_preload: v[12],
            closer_stiffness: v[13],
            closer_damping: v[14],
            friction_viscous: v[15],
            friction_coulomb: v[16],
            friction_smoothing: v[17],
            elbow: v[18],
        }
    }

    /// Whether the door swings freely (the paper's assumption 1): no
    /// closer and no friction.
    pub fn door_is_free(&self) -> bool {
        [
            self.closer_preload,
            self.closer_stiffness,
            self.closer_damping,
            self.friction_viscous,
            self.friction_coulomb,
        ]
        .iter()
        .all(|v| *v == 0.0)
    }

    /// The door model in words, e.g. "free door" or "closer (preload 20 N m,
    /// stiffness 5 N m/rad, damping 3 N m s/rad), hinge friction (…)".
    pub fn door_model(&self) -> String {
        if self.door_is_free() {
            return "free door (no closer, no friction)".to_owned();
        }
        let mut parts = Vec::new();
        if self.closer_preload != 0.0 || self.closer_stiffness != 0.0 || self.closer_damping != 0.0
        {
            parts.push(format!(
                "closer (preload {} N m, stiffness {} N m/rad, damping {} N m s/rad)",
                num(self.closer_preload),
                num(self.closer_stiffness),
                num(self.closer_damping)
            ));
        }
        if self.friction_viscous != 0.0 || self.friction_coulomb != 0.0 {
            parts.push(format!(
                "hinge friction (viscous {} N m s/rad, dry {} N m over {} rad/s)",
                num(self.friction_viscous),
                num(self.friction_coulomb),
                num(self.friction_smoothing)
            ));
        }
        parts.join(", ")
    }

    /// Door inertia about the hinge (parallel-axis theorem).
    pub fn hinge_inertia(&self) -> f64 {
        self.door_inertia + self.door_mass * self.door_com * self.door_com
    }
}

/// Loads and validates a params file.
pub fn load(path: &Path) -> Result<ParamsFile, ParamsError> {
    let (input, _) = record::read(path)?;
    parse_input(input, path, &[])
}

/// Parses and validates params text; `path` only labels errors.
pub fn parse(text: &str, path: &Path) -> Result<ParamsFile, ParamsError> {
    let raw = schema::read(text).map_err(|e| e.at(path))?;
    validate::validate(raw).map_err(|e| e.at(path))
}

/// Reads the arm of params text in either form (`[[arm.link]]` or the
/// paper's keys), for any N ≥ 2 and either grasp: what the generator and
/// the N-link baseline take. The rest of the file must be well formed too,
/// but only [`parse`] checks it in full, and [`parse`] refuses the arms the
/// runtime does not solve ([`Arm::unsupported`]).
pub fn parse_arm(text: &str, path: &Path) -> Result<Arm, ParamsError> {
    let raw = schema::read(text).map_err(|e| e.at(path))?;
    arm::read(&raw.arm).map_err(|e| e.at(path))
}

/// A params file read for the N-link generator: its name, the arm (any
/// N, either grasp) and the door's knob distance and hinge inertia.
#[derive(Clone, Debug, PartialEq)]
pub struct ArmFile {
    pub name: Option<String>,
    pub arm: Arm,
    /// `door.l3`, hinge to knob [m].
    pub l3: f64,
    /// The door's inertia about the hinge [kg m²].
    pub hinge_inertia: f64,
}

/// Loads a params file for the N-link generator: [`parse_arm`] plus the
/// door's body, each value range-checked and named.
pub fn load_arm(path: &Path) -> Result<ArmFile, ParamsError> {
    let text = std::fs::read_to_string(path).map_err(|reason| ParamsError::Read {
        path: path.to_owned(),
        reason,
    })?;
    let raw = schema::read(&text).map_err(|e| e.at(path))?;
    let arm = arm::read(&raw.arm).map_err(|e| e.at(path))?;
    let d = &raw.door;
    let door = || -> Result<(f64, f64), error::Fault> {
        let l3 = validate::in_range("door.l3", d.l3)?;
        let mass = validate::in_range("door.mass", d.mass)?;
        let com = validate::in_range("door.com", d.com)?;
        let inertia = validate::in_range("door.inertia", d.inertia)?;
        Ok((l3, inertia + mass * com * com))
    };
    let (l3, hinge_inertia) = door().map_err(|e| e.at(path))?;
    Ok(ArmFile {
        name: raw.name,
        arm,
        l3,
        hinge_inertia,
    })
}

/// One `--set section.key=value` over a params file (a number, or a
/// comma-separated list for an array such as `arm.torque_max=1.8,3.5`).
#[derive(Clone, Debug, PartialEq)]
pub struct Set {
    pub key: String,
    pub value: f64,
    /// The values of a list (`value` is then the first).
    pub list: Option<Vec<f64>>,
}

/// Keys whose value is a word, each word with the number that stands for
/// it in a `--set` or a sweep's scenario (a sweep's values are numbers).
pub const WORD_KEYS: &[(&str, &[(&str, f64)])] = &[
    (
        "arm.elbow",
        &[("positive", 1.0), ("negative", -1.0), ("best", 0.0)],
    ),
    ("room.wall", &[("false", 0.0), ("true", 1.0)]),
];

/// The words of `key`, if it takes words.
fn words_of(key: &str) -> Option<&'static [(&'static str, f64)]> {
    WORD_KEYS.iter().find(|(k, _)| *k == key).map(|(_, w)| *w)
}

/// The number standing for `word` at `key`; Err names the words.
pub fn word_number(key: &str, word: &str) -> Option<Result<f64, String>> {
    let words = words_of(key)?;
    Some(
        words
            .iter()
            .find(|(w, _)| *w == word.trim())
            .map(|(_, v)| *v)
            .ok_or_else(|| {
                let all: Vec<&str> = words.iter().map(|(w, _)| *w).collect();
                format!(
                    "`{key}` takes one of {}, not {:?}",
                    all.join(", "),
                    word.trim()
                )
            }),
    )
}

/// The word that `value` stands for at `key`, if it takes words.
pub fn word_of(key: &str, value: f64) -> Option<&'static str> {
    words_of(key)?
        .iter()
        .find(|(_, v)| *v == value)
        .map(|(w, _)| *w)
}

impl Set {
    /// Parses "section.key=value" (a finite number, or one of a word key's
    /// words, see [`WORD_KEYS`]).
    pub fn parse(text: &str) -> Result<Set, String> {
        let Some((key, value)) = text.split_once('=') else {
            return Err(format!(
                "--set {text:?}: expected section.key=value, e.g. door.closer.preload=26"
            ));
        };
        let key = key.trim().to_owned();
        if let Some(n) = word_number(&key, value) {
            return Ok(Set {
                value: n.map_err(|why| format!("--set {text:?}: {why}"))?,
                key,
                list: None,
            });
        }
        let wants = expects(&key);
        let number = |v: &str| match v.trim().parse::<f64>() {
            Ok(x) if x.is_finite() => Ok(x),
            _ => Err(format!(
                "--set {text:?}: {:?} is not a finite number; {}",
                v.trim(),
                wants
            )),
        };
        if value.contains(',') {
            let list = value
                .split(',')
                .map(number)
                .collect::<Result<Vec<f64>, _>>()?;
            return Ok(Set {
                key,
                value: list[0],
                list: Some(list),
            });
        }
        Ok(Set {
            key,
            value: number(value)?,
            list: None,
        })
    }

    /// `key` = `value`.
    pub fn number(key: &str, value: f64) -> Set {
        Set {
            key: key.to_owned(),
            value,
            list: None,
        }
    }

    fn toml(&self) -> toml::Value {
        // A whole number stays an integer, so that task.segments takes it.
        let one = |v: f64| {
            if v.fract() == 0.0 && v.abs() < 1e15 {
                toml::Value::Integer(v as i64)
            } else {
                toml::Value::Float(v)
            }
        };
        match (&self.list, word_of(&self.key, self.value)) {
            (None, Some("true")) => toml::Value::Boolean(true),
            (None, Some("false")) => toml::Value::Boolean(false),
            (None, Some(w)) => toml::Value::String(w.to_owned()),
            // Arrays of numbers are float arrays.
            (Some(l), _) => toml::Value::Array(l.iter().map(|v| toml::Value::Float(*v)).collect()),
            (None, None) => one(self.value),
        }
    }
}

impl std::fmt::Display for Set {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match &self.list {
            Some(l) => {
                let v: Vec<String> = l.iter().map(|x| num(*x)).collect();
                write!(f, "{} = [{}]", self.key, v.join(", "))
            }
            None => match word_of(&self.key, self.value) {
                Some(w) => write!(f, "{} = {w}", self.key),
                None => write!(f, "{} = {}", self.key, num(self.value)),
            },
        }
    }
}

/// What `key` takes, for a `--set` whose value is not a number.
fn expects(key: &str) -> String {
    match key {
        "name" => "`name` takes a string (the generated module's name), which --set cannot \
                   put: --set takes numbers; edit the file"
            .to_owned(),
        "codegen.runtime" => "`codegen.runtime` takes a list of key names, which --set cannot \
                              put: --set takes numbers; edit the file"
            .to_owned(),
        "task.segments" => format!("`task.segments` takes a whole number from 1 to {MAX_SEGMENTS}"),
        k if JOINT_LISTS.contains(&k) => {
            let r = range_of(key)
                .map(|r| format!(" in {}", r.text()))
                .unwrap_or_default();
            let e = match key {
                "arm.torque_max" => "1.8,3.5",
                "arm.joint_min" => "-3.14,0",
                "arm.joint_max" => "3.14,3.14",
                _ => "3,2",
            };
            format!("`{key}` takes one number per joint{r}, e.g. {key}={e} for two joints")
        }
        _ => match range_of(key) {
            Some(r) => format!("`{key}` takes a number in {}", r.text()),
            None => "--set takes a number (or numbers separated by commas)".to_owned(),
        },
    }
}

/// A params path's contents with `sets` put over them, validated.
fn parse_input(input: record::Input, path: &Path, sets: &[Set]) -> Result<ParamsFile, ParamsError> {
    let values: Vec<(String, toml::Value)> =
        sets.iter().map(|s| (s.key.clone(), s.toml())).collect();
    let raw = match input {
        record::Input::Toml(text) if values.is_empty() => schema::read(&text),
        record::Input::Toml(text) => schema::read_with(&text, &values),
        record::Input::Table(table) => {
            let mut table = table;
            schema::put_sets(&mut table, &values).map_err(|e| e.at(path))?;
            schema::read_table(table)
        }
    }
    .map_err(|e| e.at(path))?;
    validate::validate(raw).map_err(|e| e.at(path))
}

/// Parses params text with `sets` put over it, validated as a whole.
pub fn parse_with(text: &str, path: &Path, sets: &[Set]) -> Result<ParamsFile, ParamsError> {
    if sets.is_empty() {
        return parse(text, path);
    }
    let values: Vec<(String, toml::Value)> =
        sets.iter().map(|s| (s.key.clone(), s.toml())).collect();
    let raw = schema::read_with(text, &values).map_err(|e| e.at(path))?;
    validate::validate(raw).map_err(|e| e.at(path))
}
