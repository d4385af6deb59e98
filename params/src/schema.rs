//! The params file as serde reads it: every table and key, nothing else
//! (`deny_unknown_fields`). Ranges are checked by [`crate::validate`].

use std::collections::BTreeMap;

use serde::Deserialize;

use crate::error::Fault;
use crate::ranges::JOINT_LISTS;
use crate::suggest::{expected_names, nearest};

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct Raw {
    pub name: Option<String>,
    pub arm: Arm,
    pub door: Door,
    pub task: Task,
    pub codegen: Option<Codegen>,
    #[serde(default)]
    pub robot: Option<Robot>,
    #[serde(default)]
    pub room: Option<Room>,
    /// The per-joint lists ([`JOINT_LISTS`]), taken out of the table before
    /// serde reads the rest.
    #[serde(skip)]
    pub lists: BTreeMap<&'static str, JointList>,
}

/// One per-joint list as the file gives it: `[arm] key = [...]`, and each
/// `[[arm.link]]`'s `key = v` (None where a link leaves it out).
#[derive(Default, Debug)]
pub(crate) struct JointList {
    pub arm: Option<Vec<f64>>,
    pub links: Vec<Option<f64>>,
}

/// `[robot]`: the mobile base's footprint.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct Robot {
    pub base_radius: Option<f64>,
}

/// `[room]`: the wall in the plane of the closed door.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct Room {
    pub wall: Option<bool>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct Arm {
    // The paper's two-link form; each is required unless the file gives
    // the arm as `[[arm.link]]` tables instead (crate::arm checks which).
    #[serde(default)]
    pub l1: Option<f64>,
    #[serde(default)]
    pub l2: Option<f64>,
    #[serde(default)]
    pub m1: Option<f64>,
    #[serde(default)]
    pub m2: Option<f64>,
    #[serde(default)]
    pub c1: Option<f64>,
    #[serde(default)]
    pub c2: Option<f64>,
    #[serde(default)]
    pub i1: Option<f64>,
    #[serde(default)]
    pub i2: Option<f64>,
    /// `[[arm.link]]`: the N-link form, one table per link from the base.
    #[serde(default)]
    pub link: Option<Vec<Link>>,
    /// `"hinge"` (the paper's, the default) or `"rigid"`.
    #[serde(default)]
    pub grasp: Option<String>,
    /// The rigid grasp's angle from the leaf to the last link [rad].
    #[serde(default)]
    pub grasp_angle: Option<f64>,
    #[serde(default)]
    pub link_radius: Option<f64>,
    #[serde(default)]
    pub hand_length: Option<f64>,
    #[serde(default)]
    pub elbow: Option<String>,
}

/// One `[[arm.link]]` table.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct Link {
    pub length: f64,
    pub mass: f64,
    pub com: f64,
    pub inertia: f64,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct Door {
    pub l3: f64,
    pub mass: f64,
    pub com: f64,
    pub inertia: f64,
    #[serde(default)]
    pub friction_viscous: f64,
    #[serde(default)]
    pub friction_coulomb: f64,
    #[serde(default = "smoothing")]
    pub friction_smoothing: f64,
    #[serde(default)]
    pub closer: Closer,
    #[serde(default)]
    pub width: Option<f64>,
    #[serde(default)]
    pub thickness: Option<f64>,
}

fn smoothing() -> f64 {
    crate::DEFAULT_SMOOTHING
}

/// `[door.closer]`: every key optional, 0 by default (a free door).
#[derive(Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub(crate) struct Closer {
    #[serde(default)]
    pub preload: f64,
    #[serde(default)]
    pub stiffness: f64,
    #[serde(default)]
    pub damping: f64,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct Task {
    pub duration: f64,
    pub final_angle: f64,
    pub segments: i64,
    #[serde(default)]
    pub base_heading: Option<f64>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct Codegen {
    pub runtime: Vec<String>,
}

/// Parses the text with `sets` ("section.key", value) put over it, as if
/// the file said so; serde's messages become faults naming the field.
pub(crate) fn read_with(text: &str, sets: &[(String, toml::Value)]) -> Result<Raw, Fault> {
    let mut table: toml::Table = text
        .parse()
        .map_err(|e: toml::de::Error| Fault::Toml(e.message().to_owned()))?;
    put_sets(&mut table, sets)?;
    read_table(table)
}

/// Puts `sets` ("section.key", value) over a parsed table, as if the file
/// said so.
pub(crate) fn put_sets(
    table: &mut toml::Table,
    sets: &[(String, toml::Value)],
) -> Result<(), Fault> {
    for (key, value) in sets {
        let mut parts: Vec<&str> = key.split('.').collect();
        let last = parts.pop().unwrap_or_default();
        let mut t = &mut *table;
        let mut i = 0;
        while i < parts.len() {
            if parts[..=i] == ["arm", "link"] && !t.contains_key("link") {
                return Err(no_link_tables(key, parts.get(i + 1), last));
            }
            let entry = t
                .entry(parts[i].to_owned())
                .or_insert_with(|| toml::Value::Table(toml::Table::new()));
            t = match entry {
                toml::Value::Table(inner) => inner,
                // `arm.link.K.key`: the K-th (from 1) `[[arm.link]]` table.
                toml::Value::Array(items) => {
                    let n = items.len();
                    let k = parts
                        .get(i + 1)
                        .and_then(|s| s.parse::<usize>().ok())
                        .filter(|k| (1..=n).contains(k))
                        .ok_or_else(|| Fault::Unknown {
                            field: key.clone(),
                            hint: format!(
                                "; links count from 1: the file has {n} links, `arm.link.1` to \
                                 `arm.link.{n}` (e.g. `arm.link.1.{last}`)"
                            ),
                        })?;
                    i += 1;
                    match &mut items[k - 1] {
                        toml::Value::Table(inner) => inner,
                        _ => return Err(Fault::unknown(key)),
                    }
                }
                _ => return Err(Fault::unknown(key)),
            };
            i += 1;
        }
        t.insert(last.to_owned(), value.clone());
    }
    Ok(())
}

/// `--set arm.link.K.key` on a file in the paper's two-link form: the
/// paper's key for it, where there is one (`arm.link.1.mass` is `arm.m1`).
fn no_link_tables(key: &str, k: Option<&&str>, last: &str) -> Fault {
    let letter = match last {
        "length" => Some("l"),
        "mass" => Some("m"),
        "com" => Some("c"),
        "inertia" => Some("i"),
        _ => None,
    };
    let paper = match (k.copied(), letter) {
        (Some(k @ ("1" | "2")), Some(l)) => format!(": did you mean `arm.{l}{k}`?"),
        _ => String::new(),
    };
    Fault::Unknown {
        field: key.to_owned(),
        hint: format!(
            "; this file gives its arm in the paper's form (arm.l1, arm.m1, …, one key per link), \
             not as `[[arm.link]]` tables{paper}"
        ),
    }
}

/// Reads an already parsed table (a file's, or one a front end built).
pub(crate) fn read_table(table: toml::Table) -> Result<Raw, Fault> {
    let mut table = table;
    let lists = take_lists(&mut table)?;
    let mut raw: Raw =
        serde_path_to_error::deserialize(toml::Value::Table(table)).map_err(|e| {
            let path = e.path().to_string();
            fault(&path, e.inner().message())
        })?;
    raw.lists = lists;
    Ok(raw)
}

/// Parses the text; serde's messages become faults naming the field.
pub(crate) fn read(text: &str) -> Result<Raw, Fault> {
    let table: toml::Table = text
        .parse()
        .map_err(|e: toml::de::Error| Fault::Toml(e.message().to_owned()))?;
    read_table(table)
}

/// Takes every per-joint list out of `[arm]` and its `[[arm.link]]` tables.
fn take_lists(table: &mut toml::Table) -> Result<BTreeMap<&'static str, JointList>, Fault> {
    let mut out = BTreeMap::new();
    let Some(toml::Value::Table(arm)) = table.get_mut("arm") else {
        return Ok(out);
    };
    let number = |field: &str, v: &toml::Value| match v {
        toml::Value::Float(x) => Ok(*x),
        toml::Value::Integer(i) => Ok(*i as f64),
        _ => Err(Fault::Type {
            field: field.to_owned(),
            expected: "a number".to_owned(),
        }),
    };
    for &key in JOINT_LISTS {
        let short = key.strip_prefix("arm.").expect("an arm key");
        let mut list = JointList::default();
        if let Some(v) = arm.remove(short) {
            // A bare number is a list of one (one joint's worth).
            let items = match v {
                toml::Value::Array(items) => items,
                v @ (toml::Value::Float(_) | toml::Value::Integer(_)) => vec![v],
                _ => {
                    return Err(Fault::Type {
                        field: key.to_owned(),
                        expected: "numbers, one per joint".to_owned(),
                    })
                }
            };
            let values = items
                .iter()
                .enumerate()
                .map(|(k, x)| number(&format!("{key}[{k}]"), x))
                .collect::<Result<Vec<f64>, Fault>>()?;
            list.arm = Some(values);
        }
        if let Some(toml::Value::Array(links)) = arm.get_mut("link") {
            for (k, link) in links.iter_mut().enumerate() {
                let v = match link {
                    toml::Value::Table(t) => t.remove(short),
                    _ => None,
                };
                let field = format!("arm.link.{}.{short}", k + 1);
                list.links.push(v.map(|v| number(&field, &v)).transpose()?);
            }
        }
        if list.arm.is_some() || list.links.iter().any(Option::is_some) {
            out.insert(key, list);
        }
    }
    Ok(out)
}

/// serde's path with the `[[arm.link]]` tables counted from 1, as
/// `--set arm.link.K` and every other message counts them:
/// "arm.link[0].mas" is "arm.link.1.mas".
fn link_from_1(path: &str) -> String {
    let Some(rest) = path.strip_prefix("arm.link[") else {
        return path.to_owned();
    };
    match rest.split_once(']') {
        Some((k, tail)) => match k.parse::<usize>() {
            Ok(k) => format!("arm.link.{}{tail}", k + 1),
            Err(_) => path.to_owned(),
        },
        None => path.to_owned(),
    }
}

/// Classifies one of serde's standard messages at `path` ("." is the root).
fn fault(path: &str, message: &str) -> Fault {
    let path = link_from_1(path);
    let path = path.as_str();
    let join = |key: &str| {
        if path == "." || path.is_empty() {
            key.to_owned()
        } else {
            format!("{path}.{key}")
        }
    };
    let quoted = |rest: &str| rest.split('`').next().unwrap_or_default().to_owned();
    if let Some(rest) = message.strip_prefix("missing field `") {
        return Fault::Missing(join(&quoted(rest)));
    }
    if message.starts_with("unknown field `") {
        // serde_path_to_error's path already ends at the unknown key.
        let (parent, typed) = path.rsplit_once('.').unwrap_or(("", path));
        let hint = match nearest(typed, &expected_names(message)) {
            Some(near) if parent.is_empty() => format!("; did you mean `{near}`?"),
            Some(near) => format!("; did you mean `{parent}.{near}`?"),
            None => String::new(),
        };
        return Fault::Unknown {
            field: path.to_owned(),
            hint,
        };
    }
    // serde's "invalid length 3, expected fewer elements in array": the
    // only fixed-length arrays are the per-joint pairs.
    if let Some(rest) = message.strip_prefix("invalid length ") {
        let n = rest.split(',').next().unwrap_or_default();
        return Fault::Value {
            field: path.to_owned(),
            value: format!("{n} value{}", if n == "1" { "" } else { "s" }),
            problem: "takes 2 values, one per joint".to_owned(),
        };
    }
    if let Some(rest) = message.strip_prefix("invalid type: ") {
        let expected = rest.rsplit(", expected ").next().unwrap_or_default();
        return Fault::Type {
            field: path.to_owned(),
            expected: plain(expected).to_owned(),
        };
    }
    Fault::Toml(format!("`{path}`: {message}"))
}

/// serde's name of an expected type in words.
fn plain(expected: &str) -> &str {
    match expected {
        "f64" => "a number",
        "i64" => "an integer",
        "a string" => "a string",
        "a boolean" => "true or false",
        "a sequence" => "an array of strings",
        "an array of length 2" => "2 numbers, one per joint",
        e if e.starts_with("struct ") => "a table",
        e => e,
    }
}
