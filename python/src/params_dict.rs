//! A params mapping both ways: Python dict ↔ the TOML table a params file
//! reads as (`door_params::parse_table` checks it exactly like a file).

use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple};

use door::params::toml::{Table, Value};

/// A nested dict → a table; `at` is the dotted key so far, for errors.
pub fn dict_to_table(d: &Bound<'_, PyDict>, at: &str) -> PyResult<Table> {
    let mut t = Table::new();
    for (k, v) in d.iter() {
        let key: String = k.extract().map_err(|_| {
            PyTypeError::new_err(format!(
                "Model.from_dict: the keys of {} must be strings",
                where_(at)
            ))
        })?;
        let path = if at.is_empty() {
            key.clone()
        } else {
            format!("{at}.{key}")
        };
        t.insert(key, to_value(&v, &path)?);
    }
    Ok(t)
}

fn where_(at: &str) -> String {
    if at.is_empty() {
        "the mapping".to_owned()
    } else {
        format!("`{at}`")
    }
}

fn to_value(v: &Bound<'_, PyAny>, path: &str) -> PyResult<Value> {
    // bool before int: Python's bool is an int.
    if v.is_instance_of::<PyBool>() {
        return Ok(Value::Boolean(v.extract()?));
    }
    if v.is_instance_of::<PyInt>() {
        return Ok(match v.extract::<i64>() {
            Ok(i) => Value::Integer(i),
            Err(_) => Value::Float(v.extract()?),
        });
    }
    if v.is_instance_of::<PyFloat>() {
        return Ok(Value::Float(v.extract()?));
    }
    if v.is_instance_of::<PyString>() {
        return Ok(Value::String(v.extract()?));
    }
    if let Ok(d) = v.cast::<PyDict>() {
        return Ok(Value::Table(dict_to_table(d, path)?));
    }
    if v.is_instance_of::<PyList>() || v.is_instance_of::<PyTuple>() {
        let items = v
            .try_iter()?
            .map(|item| to_value(&item?, path))
            .collect::<PyResult<Vec<_>>>()?;
        return Ok(Value::Array(items));
    }
    // numpy scalars and arrays: as the Python values they hold (an
    // np.int64 stays an integer, so that task.segments takes it).
    if v.hasattr("tolist")? {
        let plain = v.call_method0("tolist")?;
        if !plain.is(v) {
            return to_value(&plain, path);
        }
    }
    // Other numbers.
    if let Ok(x) = v.extract::<f64>() {
        return Ok(Value::Float(x));
    }
    Err(PyTypeError::new_err(format!(
        "Model.from_dict: `{path}` is a {}; expected a number, a string, a list or a dict",
        v.get_type().name()?
    )))
}

/// A table → a nested dict.
pub fn table_to_dict<'py>(py: Python<'py>, t: &Table) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    for (k, v) in t {
        d.set_item(k, from_value(py, v)?)?;
    }
    Ok(d)
}

fn from_value<'py>(py: Python<'py>, v: &Value) -> PyResult<Bound<'py, PyAny>> {
    Ok(match v {
        Value::String(s) => s.into_pyobject(py)?.into_any(),
        Value::Integer(i) => i.into_pyobject(py)?.into_any(),
        Value::Float(f) => f.into_pyobject(py)?.into_any(),
        Value::Boolean(b) => b.into_pyobject(py)?.to_owned().into_any(),
        Value::Array(items) => {
            let list = PyList::empty(py);
            for item in items {
                list.append(from_value(py, item)?)?;
            }
            list.into_any()
        }
        Value::Table(t) => table_to_dict(py, t)?.into_any(),
        Value::Datetime(d) => d.to_string().into_pyobject(py)?.into_any(),
    })
}
