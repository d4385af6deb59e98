//! The keyword arguments of `optimize` and `grid` as the solver's
//! [`Options`], checked as the CLI checks its flags (each message names the
//! keyword instead of the flag).

use pyo3::prelude::*;

use door::base::{Options, MAX_STARTS};
use door::dynamics::Base;
use door::motion::SplineKind;

use crate::guard::value_error;
use crate::model::Model;

/// The limits and solver choices both `optimize` and `grid` take.
pub struct Limits<'py> {
    pub spline: &'py str,
    pub fmax: Option<f64>,
    pub tau_max: Option<Vec<f64>>,
    pub heading: Option<Bound<'py, PyAny>>,
    pub starts: Option<i64>,
    pub door_stop: bool,
}

impl Limits<'_> {
    /// The options a run at `model` uses: the params file's arm limits,
    /// with these over them.
    pub fn options(&self, model: &Model) -> PyResult<Options> {
        let mut o = Options {
            kind: spline_kind(self.spline)?,
            door_stop: self.door_stop,
            ..Options::for_file(&model.source.file)
        };
        if let Some(why) = o.conflict() {
            return Err(value_error(format!("door_stop=False: {why}")));
        }
        if let Some(f) = self.fmax {
            if !(f.is_finite() && f > 0.0) {
                return Err(value_error(format!(
                    "fmax={f}: the force limit must be a positive number of newtons"
                )));
            }
            o.fmax = Some(f);
        }
        if let Some(t) = &self.tau_max {
            match t.as_slice() {
                [a, b] if [a, b].iter().all(|v| v.is_finite() && **v > 0.0) => {
                    o.arm.torque_max = Some([*a, *b]);
                }
                _ => {
                    return Err(value_error(format!(
                        "tau_max={t:?}: need two positive numbers (A, B) [N m], e.g. \
                         tau_max=(1.8, 3.5)"
                    )))
                }
            }
        }
        if let Some(h) = &self.heading {
            match (h.extract::<f64>(), h.extract::<String>()) {
                (Ok(v), _) if v.is_finite() => o.arm.base_heading = v,
                (_, Ok(s)) if s.trim() == "any" => o.heading_any = true,
                _ => {
                    return Err(value_error(format!(
                        "heading={}: need an angle in rad or \"any\"",
                        h.repr()?
                    )))
                }
            }
        }
        if let Some(n) = self.starts {
            if !(1..=MAX_STARTS as i64).contains(&n) {
                return Err(value_error(format!(
                    "starts={n}: need a whole number from 1 to {MAX_STARTS}"
                )));
            }
            o.starts = Some(n as usize);
        }
        Ok(o)
    }
}

fn spline_kind(s: &str) -> PyResult<SplineKind> {
    match s {
        "quintic" => Ok(SplineKind::Quintic),
        "cubic" => Ok(SplineKind::Cubic),
        _ => Err(value_error(format!(
            "spline={s:?}: need \"quintic\" or \"cubic\""
        ))),
    }
}

/// A base location (x_b, y_b) [m]: two finite numbers.
pub fn base_arg(name: &str, v: &[f64]) -> PyResult<Base> {
    match v {
        [x, y] if x.is_finite() && y.is_finite() => Ok([*x, *y]),
        _ => Err(value_error(format!(
            "{name}={v:?}: need (x_b, y_b), two finite numbers [m], e.g. (-0.9, -0.9)"
        ))),
    }
}

/// A grid axis (min, max) [m].
pub fn range_arg(name: &str, v: &[f64]) -> PyResult<(f64, f64)> {
    match v {
        [lo, hi] => Ok((*lo, *hi)),
        _ => Err(value_error(format!(
            "{name}={v:?}: need (min, max), two numbers [m], e.g. {name}=(-1, 0)"
        ))),
    }
}
