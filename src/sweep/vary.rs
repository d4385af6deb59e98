//! `--vary KEY=MIN:MAX:STEP` or `--vary KEY=V1,V2,…`: the values of one
//! scalar params key, and the scenarios of several (their Cartesian
//! product, the last key varying fastest).

use door_params::{num, Set};

/// The most values one key may take.
pub const MAX_VALUES: usize = 1000;
/// The most scenarios a sweep may have.
pub const MAX_SCENARIOS: usize = 10_000;

/// One varied key and its values, in the order given.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Vary {
    pub key: String,
    pub values: Vec<f64>,
}

impl Vary {
    /// Parses "KEY=MIN:MAX:STEP" (MAX included when it lands on the step to
    /// 1e−9 of it) or "KEY=V1,V2,…". Counts before it allocates.
    pub fn parse(text: &str) -> Result<Vary, String> {
        let err = |why: String| format!("--vary {text:?}: {why}");
        let Some((key, spec)) = text.split_once('=') else {
            return Err(err(
                "expected KEY=MIN:MAX:STEP or KEY=V1,V2,… (e.g. door.mass=15:45:10)".into(),
            ));
        };
        let key = key.trim();
        if key.is_empty() {
            return Err(err("the key is empty".into()));
        }
        let number = |t: &str| {
            if let Some(n) = door_params::word_number(key, t) {
                return n.map_err(err);
            }
            match t.trim().parse::<f64>() {
                Ok(v) if v.is_finite() => Ok(v),
                _ => Err(err(format!("{:?} is not a finite number", t.trim()))),
            }
        };
        let values = if spec.contains(':') {
            let parts: Vec<&str> = spec.split(':').collect();
            let [lo, hi, step] = parts.as_slice() else {
                return Err(err(format!(
                    "a range is MIN:MAX:STEP, three numbers, got {} part(s)",
                    parts.len()
                )));
            };
            let (lo, hi, step) = (number(lo)?, number(hi)?, number(step)?);
            if lo > hi {
                return Err(err(format!(
                    "MIN {} is greater than MAX {}",
                    num(lo),
                    num(hi)
                )));
            }
            if step <= 0.0 {
                return Err(err(format!("STEP must be positive, got {}", num(step))));
            }
            let count = ((hi - lo) / step + 1e-9).floor() + 1.0;
            if count.is_nan() || count > MAX_VALUES as f64 {
                return Err(err(format!(
                    "{count:.3e} values, more than the {MAX_VALUES} allowed for one key"
                )));
            }
            (0..count as usize)
                .map(|k| lo + k as f64 * step)
                .map(|v| (v * 1e12).round() / 1e12)
                .collect()
        } else {
            let parts: Vec<&str> = spec.split(',').collect();
            if parts.len() > MAX_VALUES {
                return Err(err(format!(
                    "{} values, more than the {MAX_VALUES} allowed for one key",
                    parts.len()
                )));
            }
            parts
                .into_iter()
                .map(number)
                .collect::<Result<Vec<_>, _>>()?
        };
        for (i, v) in values.iter().enumerate() {
            if values[..i].contains(v) {
                return Err(err(format!(
                    "{} is given twice: each value is one scenario",
                    num(*v)
                )));
            }
        }
        Ok(Vary {
            key: key.to_owned(),
            values,
        })
    }
}

/// One scenario: a value for every varied key, and what it puts over the
/// params file (the varied keys, plus the inertia that follows a varied
/// mass when asked).
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Scenario {
    /// (key, value) in the order of the `--vary` options.
    pub values: Vec<(String, f64)>,
    #[serde(skip)]
    pub sets: Vec<Set>,
    /// The index of the scenario it continues from (one step back along
    /// one key), if any.
    pub parent: Option<usize>,
}

impl Scenario {
    /// The scenario's values as JSON: {key: value} in `--vary` order.
    pub fn values_json(&self) -> serde_json::Value {
        serde_json::Value::Object(
            self.values
                .iter()
                .map(|(k, v)| (k.clone(), serde_json::json!(v)))
                .collect(),
        )
    }
}

/// A varied value as its key spells it: the word of a word key, else the
/// number.
pub fn value_text(key: &str, v: f64) -> String {
    door_params::word_of(key, v).map_or_else(|| crate::text::num(v), str::to_owned)
}

impl Scenario {
    /// "door.mass = 15, door.closer.preload = 5".
    pub fn label(&self) -> String {
        self.values
            .iter()
            .map(|(k, v)| format!("{k} = {}", value_text(k, *v)))
            .collect::<Vec<_>>()
            .join(", ")
    }
}

/// Scale `door.inertia` with a varied `door.mass`: the file's inertia and
/// mass, I = I₀ m / m₀ (a door of the same shape and another density).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct InertiaScale {
    pub mass: f64,
    pub inertia: f64,
}

/// Every scenario of `varies`, the last key varying fastest. Checks the
/// count before building any.
pub fn scenarios(varies: &[Vary], scale: Option<InertiaScale>) -> Result<Vec<Scenario>, String> {
    if varies.is_empty() {
        return Err("no --vary given".into());
    }
    for (i, v) in varies.iter().enumerate() {
        if varies[..i].iter().any(|u| u.key == v.key) {
            return Err(format!("--vary {}: the key is varied twice", v.key));
        }
    }
    if scale.is_some() {
        if varies.iter().any(|v| v.key == "door.inertia") {
            return Err(
                "--vary-scale-inertia sets door.inertia from door.mass, so door.inertia cannot \
                 also be varied"
                    .into(),
            );
        }
        if !varies.iter().any(|v| v.key == "door.mass") {
            return Err("--vary-scale-inertia needs --vary door.mass=…".into());
        }
    }
    let count = varies
        .iter()
        .try_fold(1usize, |n, v| n.checked_mul(v.values.len()))
        .filter(|n| *n <= MAX_SCENARIOS)
        .ok_or_else(|| {
            let n: f64 = varies.iter().map(|v| v.values.len() as f64).product();
            format!(
                "the --vary options give {n:.0} scenarios, more than the {MAX_SCENARIOS} allowed"
            )
        })?;
    // Strides of the mixed-radix index, last key fastest.
    let mut strides = vec![1usize; varies.len()];
    for k in (0..varies.len().saturating_sub(1)).rev() {
        strides[k] = strides[k + 1] * varies[k + 1].values.len();
    }
    Ok((0..count)
        .map(|idx| {
            let digits: Vec<usize> = (0..varies.len())
                .map(|k| idx / strides[k] % varies[k].values.len())
                .collect();
            let values: Vec<(String, f64)> = varies
                .iter()
                .zip(&digits)
                .map(|(v, &d)| (v.key.clone(), v.values[d]))
                .collect();
            let mut sets: Vec<Set> = values.iter().map(|(k, v)| Set::number(k, *v)).collect();
            if let Some(s) = scale {
                let m = values.iter().find(|(k, _)| k == "door.mass").map(|p| p.1);
                if let Some(m) = m {
                    sets.push(Set::number("door.inertia", s.inertia * m / s.mass));
                }
            }
            // One step back along the last key that is not at its start.
            let parent = (0..varies.len())
                .rev()
                .find(|&k| digits[k] > 0)
                .map(|k| idx - strides[k]);
            Scenario {
                values,
                sets,
                parent,
            }
        })
        .collect())
}

/// The unit of a params key, where the file defines one.
pub fn unit(key: &str) -> Option<&'static str> {
    Some(match key {
        "door.mass" | "arm.m1" | "arm.m2" => "kg",
        "door.inertia" | "arm.i1" | "arm.i2" => "kg·m²",
        "door.com" | "door.l3" | "arm.l1" | "arm.l2" | "arm.c1" | "arm.c2" => "m",
        "door.closer.preload" | "door.friction_coulomb" => "N·m",
        "door.closer.stiffness" => "N·m/rad",
        "door.closer.damping" | "door.friction_viscous" => "N·m·s/rad",
        "door.friction_smoothing" => "rad/s",
        "task.duration" => "s",
        "task.final_angle" | "task.base_heading" => "rad",
        _ => return None,
    })
}

/// "door.mass [kg]", or the key alone.
pub fn key_label(key: &str) -> String {
    match unit(key) {
        Some(u) => format!("{key} [{u}]"),
        None => key.to_owned(),
    }
}

/// " kg", or nothing.
pub fn unit_suffix(key: &str) -> String {
    unit(key).map_or(String::new(), |u| format!(" {u}"))
}
