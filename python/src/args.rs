//! Python arguments as the numbers they stand for, taking what numpy users
//! pass: Python and numpy numbers (`np.float64`, `np.int64`, 0-d arrays),
//! and tuples, lists or ndarrays for pairs. Every refusal names the
//! keyword and the value as Python shows it, never a Rust type.

use pyo3::prelude::*;
use pyo3::types::{PyBool, PyBytes, PyString};

use crate::guard::value_error;

/// The value as Python shows it.
pub fn repr(obj: &Bound<'_, PyAny>) -> String {
    obj.repr()
        .map(|r| r.to_string())
        .unwrap_or_else(|_| "<unprintable>".to_owned())
}

/// The type's name, for messages.
fn type_name(obj: &Bound<'_, PyAny>) -> String {
    obj.get_type()
        .name()
        .map(|n| n.to_string())
        .unwrap_or_else(|_| "object".to_owned())
}

/// A number (int, float, a numpy scalar or 0-d array), or None. Booleans
/// and strings are not numbers here, and an array with axes is not one.
pub fn number(obj: &Bound<'_, PyAny>) -> Option<f64> {
    if obj.is_instance_of::<PyBool>()
        || obj.is_instance_of::<PyString>()
        || obj.is_instance_of::<PyBytes>()
        || type_name(obj) == "bool_"
    {
        return None;
    }
    if let Ok(ndim) = obj.getattr("ndim").and_then(|n| n.extract::<usize>()) {
        if ndim > 0 {
            return None;
        }
    }
    obj.extract::<f64>().ok()
}

/// A whole number (int, a numpy integer), or None (a float is not one,
/// even 8.0: the CLI refuses "8.0" too).
pub fn whole(obj: &Bound<'_, PyAny>) -> Option<i64> {
    if obj.is_instance_of::<PyBool>() || type_name(obj) == "bool_" {
        return None;
    }
    // `operator.index`: ints and numpy integers, not floats.
    let index = obj.py().import("operator").ok()?.getattr("index").ok()?;
    index.call1((obj,)).ok()?.extract::<i64>().ok()
}

/// The numbers of a sequence (tuple, list, ndarray, range, …), or why not:
/// `Err(what it is instead)`.
pub fn numbers(obj: &Bound<'_, PyAny>) -> Result<Vec<f64>, String> {
    if obj.is_instance_of::<PyString>() || obj.is_instance_of::<PyBytes>() {
        return Err(format!("a {}", type_name(obj)));
    }
    if number(obj).is_some() {
        return Err("a single number".to_owned());
    }
    // ndarrays (any dtype, any shape) as nested lists of Python numbers.
    let list = match obj.hasattr("tolist") {
        Ok(true) => obj
            .call_method0("tolist")
            .map_err(|_| "not a sequence".to_owned())?,
        _ => obj.clone(),
    };
    let Ok(items) = list.try_iter() else {
        return Err(format!("a {}", type_name(obj)));
    };
    let mut out = Vec::new();
    for (k, item) in items.enumerate() {
        let item = item.map_err(|_| "not a sequence".to_owned())?;
        match number(&item) {
            Some(v) => out.push(v),
            None => return Err(format!("item {k} is {}, not a number", repr(&item))),
        }
    }
    Ok(out)
}

/// Two numbers, for `name`; `need` says what they are ("need (x_b, y_b),
/// two finite numbers [m], e.g. (-0.9, -0.9)"). A bare number is refused:
/// no pair argument has an obvious meaning for one.
pub fn pair(name: &str, obj: &Bound<'_, PyAny>, need: &str) -> PyResult<[f64; 2]> {
    match numbers(obj) {
        Ok(v) if v.len() == 2 => Ok([v[0], v[1]]),
        Ok(v) => Err(value_error(format!(
            "{name}={}: {need}; got {} number{}",
            repr(obj),
            v.len(),
            if v.len() == 1 { "" } else { "s" }
        ))),
        Err(what) => Err(value_error(format!(
            "{name}={}: {need}; got {what}",
            repr(obj)
        ))),
    }
}
