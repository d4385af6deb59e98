//! A params file as a TOML table, both ways: for front ends that hold the
//! parameters as a nested mapping (the Python package's `Model.params` and
//! `Model.from_dict`), checked exactly like a file.

use std::path::Path;

use toml::{Table, Value};

use crate::{schema, validate, ParamsError, ParamsFile, Set};

/// Reads and validates a table shaped like a params file; `label` stands
/// for the file's name in errors.
pub fn parse_table(table: Table, label: &Path) -> Result<ParamsFile, ParamsError> {
    let raw = schema::read_table(table).map_err(|e| e.at(label))?;
    validate::validate(raw).map_err(|e| e.at(label))
}

/// [`parse_table`] with `sets` put over the table first, exactly as
/// [`parse_with`](crate::parse_with) puts them over a file's text (the
/// Python package's `Model.with_set` and its sweeps' scenarios).
pub fn parse_table_with(
    mut table: Table,
    label: &Path,
    sets: &[Set],
) -> Result<ParamsFile, ParamsError> {
    let values: Vec<(String, Value)> = sets.iter().map(|s| (s.key.clone(), s.toml())).collect();
    schema::put_sets(&mut table, &values).map_err(|e| e.at(label))?;
    parse_table(table, label)
}

impl ParamsFile {
    /// The file as a table with every key the schema knows (defaults
    /// written out, absent limits left out), so that [`parse_table`] gives
    /// it back.
    pub fn to_table(&self) -> Table {
        let m = &self.mechanism;
        let l = &self.limits;
        let num = |v: f64| Value::Float(v);
        let list = |v: &[f64]| Value::Array(v.iter().map(|x| Value::Float(*x)).collect());
        let table = |entries: Vec<(&str, Value)>| {
            Value::Table(
                entries
                    .into_iter()
                    .map(|(k, v)| (k.to_owned(), v))
                    .collect(),
            )
        };
        let mut arm = if self.arm.link_form {
            let links = self
                .arm
                .links
                .iter()
                .map(|k| {
                    table(vec![
                        ("length", num(k.length)),
                        ("mass", num(k.mass)),
                        ("com", num(k.com)),
                        ("inertia", num(k.inertia)),
                    ])
                })
                .collect();
            vec![("link", Value::Array(links))]
        } else {
            vec![
                ("l1", num(m.l1)),
                ("l2", num(m.l2)),
                ("m1", num(m.m1)),
                ("m2", num(m.m2)),
                ("c1", num(m.c1)),
                ("c2", num(m.c2)),
                ("i1", num(m.i1)),
                ("i2", num(m.i2)),
            ]
        };
        if let crate::Grasp::Rigid { angle } = self.arm.grasp {
            arm.push(("grasp", Value::String("rigid".to_owned())));
            arm.push(("grasp_angle", num(angle)));
        }
        if let Some(t) = &l.torque_max {
            arm.push(("torque_max", list(t)));
        }
        // A range given is finite at every joint; an absent one is ±∞.
        if l.joint_min.iter().all(|v| v.is_finite()) {
            arm.push(("joint_min", list(&l.joint_min)));
        }
        if l.joint_max.iter().all(|v| v.is_finite()) {
            arm.push(("joint_max", list(&l.joint_max)));
        }
        for (key, v) in &l.motion {
            arm.push((key.strip_prefix("arm.").unwrap_or(key), list(v)));
        }
        if self.elbow != crate::Elbow::Positive {
            arm.push(("elbow", Value::String(self.elbow.name().to_owned())));
        }
        let mut door = vec![
            ("l3", num(m.l3)),
            ("mass", num(m.door_mass)),
            ("com", num(m.door_com)),
            ("inertia", num(m.door_inertia)),
            ("friction_viscous", num(m.friction_viscous)),
            ("friction_coulomb", num(m.friction_coulomb)),
            ("friction_smoothing", num(m.friction_smoothing)),
            (
                "closer",
                table(vec![
                    ("preload", num(m.closer_preload)),
                    ("stiffness", num(m.closer_stiffness)),
                    ("damping", num(m.closer_damping)),
                ]),
            ),
        ];
        if let Some(g) = &self.geometry {
            arm.push(("link_radius", num(g.link_radius)));
            arm.push(("hand_length", num(g.hand_length)));
            door.push(("width", num(g.door_width)));
            door.push(("thickness", num(g.door_thickness)));
        }
        let task = vec![
            ("duration", num(self.task.duration)),
            ("final_angle", num(self.task.final_angle)),
            ("segments", Value::Integer(self.task.segments as i64)),
            ("base_heading", num(l.base_heading)),
        ];
        let mut out = Table::new();
        if let Some(name) = &self.name {
            out.insert("name".to_owned(), Value::String(name.clone()));
        }
        out.insert("arm".to_owned(), table(arm));
        out.insert("door".to_owned(), table(door));
        out.insert("task".to_owned(), table(task));
        if let Some(g) = &self.geometry {
            out.insert(
                "robot".to_owned(),
                table(vec![("base_radius", num(g.base_radius))]),
            );
            out.insert(
                "room".to_owned(),
                table(vec![("wall", Value::Boolean(g.wall))]),
            );
        }
        if !self.runtime.is_empty() {
            let runtime = self.runtime.iter().cloned().map(Value::String).collect();
            out.insert(
                "codegen".to_owned(),
                table(vec![("runtime", Value::Array(runtime))]),
            );
        }
        out
    }
}
