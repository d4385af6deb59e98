//! The keyword arguments every solving call takes (`optimize`, `grid`,
//! `sweep`, the plans), checked as the CLI checks its flags (each message
//! names the keyword instead of the flag), as plain data: a plan carries
//! them to other machines and builds the same [`Options`] there.

use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use serde::{Deserialize, Serialize};

use door::base::{choices, Options};
use door::dynamics::Base;
use door::motion::SplineKind;
use door::params::ParamsFile;

use crate::args::{number, numbers, pair, repr, whole};
use crate::guard::value_error;

/// A base heading: an angle [rad], or any that fits the θ1 range.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum Heading {
    Angle(f64),
    Any,
}

/// The limits and solver choices, checked.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct LimitArgs {
    pub spline: SplineName,
    pub fmax: Option<f64>,
    /// The torque limits and how the call spelled them.
    pub tau_max: Option<(Vec<f64>, String)>,
    pub heading: Option<Heading>,
    pub starts: Option<usize>,
    pub door_stop: bool,
    /// The motion limits (`door::limits::MOTION_LIMITS`) by params key,
    /// each with how the call spelled it.
    #[serde(default)]
    pub motion: Vec<(String, Vec<f64>, String)>,
}

/// "quintic" or "cubic".
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum SplineName {
    Quintic,
    Cubic,
}

impl LimitArgs {
    /// Checks the keywords as given, for an arm of `joints` joints.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        joints: usize,
        spline: &str,
        fmax: Option<&Bound<'_, PyAny>>,
        tau_max: Option<&Bound<'_, PyAny>>,
        heading: Option<&Bound<'_, PyAny>>,
        starts: Option<&Bound<'_, PyAny>>,
        door_stop: bool,
        motion: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<LimitArgs> {
        let spline = match spline {
            "quintic" => SplineName::Quintic,
            "cubic" => SplineName::Cubic,
            _ => {
                return Err(value_error(format!(
                    "spline={spline:?}: need \"quintic\" or \"cubic\""
                )))
            }
        };
        // The rules are the CLI's (door::base::choices); the messages name
        // the keyword.
        let fmax = match fmax.filter(|f| !f.is_none()) {
            None => None,
            Some(f) => {
                let v = number(f).unwrap_or(f64::NAN);
                if let Some(why) = choices::fmax_problem(v) {
                    return Err(value_error(format!("fmax={}: {why}", repr(f))));
                }
                Some(v)
            }
        };
        let n = joints;
        let count = ["no", "one", "two", "three", "four"]
            .get(n)
            .map_or(n.to_string(), |w| w.to_string());
        let names = ["A", "B", "C", "D", "E", "F", "G"][..n.min(7)].join(", ");
        let example = ["1.8", "3.5", "1.2", "0.8", "0.5", "0.5", "0.5"][..n.min(7)].join(", ");
        let need_tau =
            format!("need {count} positive numbers ({names}) [N m], e.g. tau_max=({example})");
        let tau_max = match tau_max.filter(|t| !t.is_none()) {
            None => None,
            Some(t) => {
                let ab = numbers(t).map_err(|what| {
                    value_error(format!("tau_max={}: {need_tau}; got {what}", repr(t)))
                })?;
                if ab.len() != n {
                    return Err(value_error(format!(
                        "tau_max={}: {need_tau}; got {} number{}",
                        repr(t),
                        ab.len(),
                        if ab.len() == 1 { "" } else { "s" }
                    )));
                }
                if let Some(why) = choices::torque_max_problem(&ab) {
                    return Err(value_error(format!(
                        "tau_max={}: {need_tau}; {why}, each in {}",
                        repr(t),
                        choices::torque_max_range()
                    )));
                }
                Some((ab, repr(t)))
            }
        };
        let heading = match heading.filter(|h| !h.is_none()) {
            None => None,
            Some(h) => match (number(h), h.extract::<String>()) {
                (Some(v), _) => match choices::heading_problem(v) {
                    None => Some(Heading::Angle(v)),
                    Some(why) => {
                        return Err(value_error(format!("heading={}: {why}", repr(h))));
                    }
                },
                (_, Ok(s)) if s.trim() == "any" => Some(Heading::Any),
                _ => {
                    return Err(value_error(format!(
                        "heading={}: need an angle in rad or \"any\"",
                        repr(h)
                    )))
                }
            },
        };
        let starts = match starts.filter(|s| !s.is_none()) {
            None => None,
            Some(s) => {
                let n = whole(s).unwrap_or(0);
                if let Some(why) = choices::starts_problem(n) {
                    return Err(value_error(format!("starts={}: {why}", repr(s))));
                }
                Some(n as usize)
            }
        };
        let mut limits = Vec::new();
        for (k, v) in motion.into_iter().flat_map(|d| d.iter()) {
            let name: String = k.extract()?;
            let Some(m) = door::limits::motion_limit(&name) else {
                let known: Vec<&str> = door::limits::MOTION_LIMITS
                    .iter()
                    .map(|m| m.keyword())
                    .collect();
                return Err(PyTypeError::new_err(format!(
                    "unexpected keyword argument {name:?} (the limits on the motion are: {})",
                    if known.is_empty() {
                        "none".to_owned()
                    } else {
                        known.join(", ")
                    }
                )));
            };
            if v.is_none() {
                continue;
            }
            let values = numbers(&v).map_err(|what| {
                value_error(format!(
                    "{name}={}: need one number per joint; got {what}",
                    repr(&v)
                ))
            })?;
            let range = door::params::range_of(m.key).expect("a params key with a range");
            if let Some((j, why)) = values
                .iter()
                .enumerate()
                .find_map(|(j, x)| range.problem(*x).map(|w| (j, w)))
            {
                return Err(value_error(format!(
                    "{name}={}: joint {} = {} {why} ({})",
                    repr(&v),
                    j + 1,
                    values[j],
                    m.key
                )));
            }
            if values.len() != n {
                return Err(value_error(format!(
                    "{name}={}: need {n} numbers, one per joint of this {n}-joint arm; got {}",
                    repr(&v),
                    values.len()
                )));
            }
            limits.push((m.key.to_owned(), values, repr(&v)));
        }
        Ok(LimitArgs {
            spline,
            fmax,
            tau_max,
            heading,
            starts,
            door_stop,
            motion: limits,
        })
    }

    /// The options a run on `file` (of the arm these were checked for)
    /// uses: its arm limits, geometry and elbow, with these over them (as
    /// the CLI's `Setup::apply`).
    pub fn options(&self, file: &ParamsFile) -> PyResult<Options> {
        let mut o = Options {
            kind: match self.spline {
                SplineName::Quintic => SplineKind::Quintic,
                SplineName::Cubic => SplineKind::Cubic,
            },
            door_stop: self.door_stop,
            fmax: self.fmax,
            starts: self.starts,
            ..Options::for_file(file)
        };
        if let Some((t, _)) = &self.tau_max {
            o.arm.torque_max = Some(t.clone());
        }
        for (key, values, _) in &self.motion {
            o.arm.motion.insert(key.clone(), values.clone());
        }
        match self.heading {
            Some(Heading::Angle(v)) => o.arm.base_heading = v,
            Some(Heading::Any) => o.heading_any = true,
            None => {}
        }
        Ok(o)
    }
}

/// A base location (x_b, y_b) [m]: two finite numbers.
pub fn base_arg(name: &str, v: &Bound<'_, PyAny>) -> PyResult<Base> {
    let need = "need (x_b, y_b), two finite numbers [m], e.g. (-0.9, -0.9)";
    let b = pair(name, v, need)?;
    if !b.iter().all(|x| x.is_finite()) {
        return Err(value_error(format!("{name}={}: {need}", repr(v))));
    }
    Ok(b)
}

/// A grid axis (min, max) [m], `default` when None.
pub fn range_arg(
    name: &str,
    v: Option<&Bound<'_, PyAny>>,
    default: (f64, f64),
) -> PyResult<(f64, f64)> {
    match v.filter(|v| !v.is_none()) {
        None => Ok(default),
        Some(v) => {
            let need = format!("need (min, max), two numbers [m], e.g. {name}=(-1, 0)");
            let [lo, hi] = pair(name, v, &need)?;
            Ok((lo, hi))
        }
    }
}

/// A grid step [m] (its range is checked with the grid).
pub fn step_arg(v: &Bound<'_, PyAny>) -> PyResult<f64> {
    number(v).ok_or_else(|| {
        value_error(format!(
            "step={}: need the grid step, a positive number of metres, e.g. step=0.05",
            repr(v)
        ))
    })
}
