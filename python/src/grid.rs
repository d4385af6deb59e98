//! The results of `Model.grid` and `Model.sweep` (and of a plan's merge):
//! arrays for plotting, the CLI's JSON for the rest. Both pickle.

use numpy::ndarray::{Array2, Array3};
use numpy::IntoPyArray;
use pyo3::prelude::*;
use serde::{Deserialize, Serialize};
use serde_json::Value;

use crate::guard::value_error;
use crate::job::{Finished, Loaded, Rows};

/// A JSON value as Python objects (through `json.loads`, so every float
/// comes back bit for bit).
pub fn json_to_py<'py>(py: Python<'py>, v: &Value) -> PyResult<Bound<'py, PyAny>> {
    py.import("json")?.call_method1("loads", (v.to_string(),))
}

/// What a result holds, as plain data (its pickled state).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Solved {
    pub x: Vec<f64>,
    pub y: Vec<f64>,
    /// One per scenario (one for a grid).
    pub rows: Vec<Rows>,
    pub elapsed_s: f64,
    pub json: Value,
}

impl Solved {
    pub fn new(l: &Loaded, f: Finished) -> Solved {
        Solved {
            x: (0..l.nx).map(|i| l.spec.point(i, 0)[0]).collect(),
            y: (0..l.ny).map(|j| l.spec.point(0, j)[1]).collect(),
            rows: f.rows,
            elapsed_s: f.elapsed_s,
            json: f.json,
        }
    }

    fn state(&self) -> PyResult<String> {
        serde_json::to_string(self).map_err(value_error)
    }

    fn restore(state: &str) -> PyResult<Solved> {
        serde_json::from_str(state).map_err(value_error)
    }

    fn costs(&self) -> Vec<f64> {
        self.rows
            .iter()
            .flat_map(|r| r.cost.iter().map(|c| c.unwrap_or(f64::NAN)))
            .collect()
    }

    fn clearances(&self) -> Vec<f64> {
        self.rows
            .iter()
            .flat_map(|r| {
                let n = r.status.len();
                (0..n).map(move |k| r.clearance.get(k).copied().flatten().unwrap_or(f64::NAN))
            })
            .collect()
    }

    fn statuses<'py>(&self, py: Python<'py>, nested: bool) -> PyResult<Bound<'py, PyAny>> {
        let nx = self.x.len().max(1);
        let grid = |r: &Rows| -> Vec<Vec<String>> {
            r.status.chunks(nx).map(<[String]>::to_vec).collect()
        };
        let np = py.import("numpy")?;
        match nested {
            false => np.call_method1("array", (grid(&self.rows[0]),)),
            true => np.call_method1("array", (self.rows.iter().map(grid).collect::<Vec<_>>(),)),
        }
    }
}

/// A solved grid (`Model.grid`).
///
/// `x` (nx,) and `y` (ny,) are the grid's coordinates [m]; `cost` (ny, nx)
/// holds J at each base (NaN where the status is not "ok") and `status`
/// (ny, nx) the status labels, row j at y[j], column i at x[i] (so
/// `pcolormesh(x, y, cost)` draws the map). `to_dict()` is the object
/// `door-opt grid --json` prints.
#[pyclass(frozen, module = "door_opt")]
pub struct GridResult {
    pub solved: Solved,
}

/// `GridResult` from its pickled state.
#[pyfunction]
pub fn _restore_grid(state: &str) -> PyResult<GridResult> {
    Ok(GridResult {
        solved: Solved::restore(state)?,
    })
}

#[pymethods]
impl GridResult {
    /// The grid's x coordinates [m], (nx,).
    #[getter]
    fn x<'py>(&self, py: Python<'py>) -> Bound<'py, PyAny> {
        self.solved.x.clone().into_pyarray(py).into_any()
    }

    /// The grid's y coordinates [m], (ny,).
    #[getter]
    fn y<'py>(&self, py: Python<'py>) -> Bound<'py, PyAny> {
        self.solved.y.clone().into_pyarray(py).into_any()
    }

    /// J [N²m²s] at each base, (ny, nx); NaN where the status is not "ok".
    #[getter]
    fn cost<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let s = &self.solved;
        let a = Array2::from_shape_vec((s.y.len(), s.x.len()), s.costs()).map_err(value_error)?;
        Ok(a.into_pyarray(py).into_any())
    }

    /// With geometry: the least clearance over the swing [m] at each base,
    /// (ny, nx), negative where the robot collides (by how deep); NaN
    /// where the base was not checked (unreachable, or no geometry).
    #[getter]
    fn clearance<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let s = &self.solved;
        let a =
            Array2::from_shape_vec((s.y.len(), s.x.len()), s.clearances()).map_err(value_error)?;
        Ok(a.into_pyarray(py).into_any())
    }

    /// The status label at each base, (ny, nx), a numpy array of str.
    #[getter]
    fn status<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.solved.statuses(py, false)
    }

    /// The best "ok" grid point: {"x", "y", "cost"}, or None.
    #[getter]
    fn best<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        json_to_py(py, &self.solved.json["best"])
    }

    /// The continuous refinement from the best point (with `refine=True`):
    /// {"x", "y", "cost", "iterations", "stop", "grad_norm"}, or None.
    #[getter]
    fn refined<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        json_to_py(py, &self.solved.json["refined"])
    }

    /// Points per status label (every label, 0 where none).
    #[getter]
    fn counts<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        json_to_py(py, &self.solved.json["counts"])
    }

    /// Seconds the grid (and its refinement) took; for a merged plan, the
    /// shards' seconds added up.
    #[getter]
    fn elapsed_s(&self) -> f64 {
        self.solved.elapsed_s
    }

    /// The object `door-opt grid --json` prints for the same model, grid
    /// and options (`elapsed_s` aside).
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        json_to_py(py, &self.solved.json)
    }

    fn __reduce__<'py>(&self, py: Python<'py>) -> PyResult<(Bound<'py, PyAny>, (String,))> {
        Ok((
            py.import("door_opt")?.getattr("_restore_grid")?,
            (self.solved.state()?,),
        ))
    }

    fn __repr__(&self) -> String {
        let s = &self.solved;
        let best = &s.json["best"];
        format!(
            "GridResult({} x {} points, best={}, elapsed_s={:.3})",
            s.x.len(),
            s.y.len(),
            if best.is_null() {
                "None".to_owned()
            } else {
                best.to_string()
            },
            s.elapsed_s
        )
    }
}

/// A solved sweep (`Model.sweep`): every scenario on one grid, and with
/// `robust` the one base for all of them.
///
/// `scenarios` lists each scenario's values ({"door.mass": 15.0, ...}),
/// in order; `cost` and `status` are (scenarios, ny, nx); `best` and
/// `refined` list each scenario's; `robust` is the robust placement (the
/// `robust` object of the CLI's JSON) and `score` (ny, nx) its score at
/// each base (NaN where a base does not work in every scenario).
/// `to_dict()` is the object `door-opt grid --vary … --points --json`
/// prints.
#[pyclass(frozen, module = "door_opt")]
pub struct SweepResult {
    pub solved: Solved,
}

/// `SweepResult` from its pickled state.
#[pyfunction]
pub fn _restore_sweep(state: &str) -> PyResult<SweepResult> {
    Ok(SweepResult {
        solved: Solved::restore(state)?,
    })
}

impl SweepResult {
    fn each<'py>(&self, py: Python<'py>, key: &str) -> PyResult<Bound<'py, PyAny>> {
        let list: Vec<Value> = self
            .scenarios_json()
            .iter()
            .map(|s| s[key].clone())
            .collect();
        json_to_py(py, &Value::Array(list))
    }

    fn scenarios_json(&self) -> &[Value] {
        self.solved.json["scenarios"]
            .as_array()
            .map_or(&[], Vec::as_slice)
    }
}

#[pymethods]
impl SweepResult {
    /// The grid's x coordinates [m], (nx,).
    #[getter]
    fn x<'py>(&self, py: Python<'py>) -> Bound<'py, PyAny> {
        self.solved.x.clone().into_pyarray(py).into_any()
    }

    /// The grid's y coordinates [m], (ny,).
    #[getter]
    fn y<'py>(&self, py: Python<'py>) -> Bound<'py, PyAny> {
        self.solved.y.clone().into_pyarray(py).into_any()
    }

    /// Each scenario's values: a list of {"section.key": value}.
    #[getter]
    fn scenarios<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.each(py, "values")
    }

    /// J [N²m²s], (scenarios, ny, nx); NaN where the status is not "ok".
    #[getter]
    fn cost<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let s = &self.solved;
        let shape = (s.rows.len(), s.y.len(), s.x.len());
        let a = Array3::from_shape_vec(shape, s.costs()).map_err(value_error)?;
        Ok(a.into_pyarray(py).into_any())
    }

    /// The status labels, (scenarios, ny, nx).
    #[getter]
    fn status<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.solved.statuses(py, true)
    }

    /// Each scenario's best grid point {"x", "y", "cost"} (None where no
    /// base works).
    #[getter]
    fn best<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.each(py, "best")
    }

    /// Each scenario's refined optimum (with `refine=True`), or None.
    #[getter]
    fn refined<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.each(py, "refined")
    }

    /// The robust placement: {"kind", "works_everywhere", "base",
    /// "nominal", "refined", "points"}, or None without `robust`.
    #[getter]
    fn robust<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        json_to_py(py, &self.solved.json["robust"])
    }

    /// The robust score at each base, (ny, nx) (NaN where the base does not
    /// work in every scenario), or None without `robust`.
    #[getter]
    fn score<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyAny>>> {
        let s = &self.solved;
        let Some(points) = s.json["robust"]["points"].as_array() else {
            return Ok(None);
        };
        let v: Vec<f64> = points
            .iter()
            .map(|p| p["score"].as_f64().unwrap_or(f64::NAN))
            .collect();
        let a = Array2::from_shape_vec((s.y.len(), s.x.len()), v).map_err(value_error)?;
        Ok(Some(a.into_pyarray(py).into_any()))
    }

    /// Seconds the sweep took; for a merged plan, the shards' seconds added up.
    #[getter]
    fn elapsed_s(&self) -> f64 {
        self.solved.elapsed_s
    }

    /// The object `door-opt grid --vary … --points --json` prints for the
    /// same model, sweep and options (the `elapsed_s` fields aside).
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        json_to_py(py, &self.solved.json)
    }

    fn __reduce__<'py>(&self, py: Python<'py>) -> PyResult<(Bound<'py, PyAny>, (String,))> {
        Ok((
            py.import("door_opt")?.getattr("_restore_sweep")?,
            (self.solved.state()?,),
        ))
    }

    fn __repr__(&self) -> String {
        let s = &self.solved;
        let robust = &s.json["robust"]["base"];
        format!(
            "SweepResult({} scenarios on {} x {} points, robust base={}, elapsed_s={:.3})",
            s.rows.len(),
            s.x.len(),
            s.y.len(),
            if robust.is_null() {
                "None".to_owned()
            } else {
                robust.to_string()
            },
            s.elapsed_s
        )
    }
}
