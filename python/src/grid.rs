//! `Model.grid`: the base-location grid search, as `door-opt grid`, and
//! its result object (arrays for plotting, the CLI's JSON for the rest).

use std::time::Instant;

use numpy::ndarray::Array2;
use numpy::IntoPyArray;
use pyo3::prelude::*;
use serde_json::{json, Value};

use door::base::{merge_json, BaseSolver, Options};
use door::dynamics::Kernel;
use door::search::{
    grid_json, refine, solve_rows, GridOptions, GridSpec, GridSummary, RefineOptions, LARGE_GRID,
};

use crate::guard::value_error;
use crate::model::Model;
use crate::options::range_arg;

/// A JSON value as Python objects (through `json.loads`, so every float
/// comes back bit for bit).
pub fn json_to_py<'py>(py: Python<'py>, v: &Value) -> PyResult<Bound<'py, PyAny>> {
    py.import("json")?.call_method1("loads", (v.to_string(),))
}

/// The grid of `x`, `y` and `step`, checked (and counted) before anything
/// runs.
pub fn spec(x: &[f64], y: &[f64], step: f64, yes: bool) -> PyResult<GridSpec> {
    let spec = GridSpec {
        x: range_arg("x", x)?,
        y: range_arg("y", y)?,
        step,
    };
    let n = spec.count().map_err(value_error)?;
    if n > LARGE_GRID && !yes {
        return Err(value_error(format!(
            "this grid has {n} points, more than the {LARGE_GRID} allowed without yes=True; \
             use a coarser step or a smaller region, or pass yes=True to run it anyway"
        )));
    }
    Ok(spec)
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
    x: Vec<f64>,
    y: Vec<f64>,
    cost: Vec<f64>,
    status: Vec<&'static str>,
    /// Seconds the grid (and its refinement) took.
    #[pyo3(get)]
    elapsed_s: f64,
    json: Value,
}

/// Solves every point (rows in parallel), then refines from the best.
pub fn run(model: &Model, options: Options, spec: GridSpec, refined: bool) -> PyResult<GridResult> {
    let file = &model.source.file;
    let (nx, ny) = spec.shape().map_err(value_error)?;
    door::with_evaluator!(&model.evaluator, d => {
        let opt = BaseSolver::new(d, &file.mechanism, &file.task, options);
        let start = Instant::now();
        let mut summary = GridSummary::default();
        let mut points = Vec::with_capacity(nx * ny);
        let mut cost = Vec::with_capacity(nx * ny);
        let mut status = Vec::with_capacity(nx * ny);
        let mut best = None;
        solve_rows(&opt, &spec, &GridOptions::default(), None, |j, row| {
            for (i, p) in row.iter().enumerate() {
                if summary.add(j * nx + i, p) {
                    best = Some(p.clone());
                }
                points.push(p.point_json());
                cost.push(p.cost.filter(|_| p.status.is_ok()).unwrap_or(f64::NAN));
                status.push(p.status.label());
            }
        })
        .map_err(value_error)?;
        let refined = match (refined, best.as_ref()) {
            (true, Some(b)) => refine(&opt, b, &RefineOptions::default()).ok(),
            _ => None,
        };
        let elapsed_s = start.elapsed().as_secs_f64();
        let mut json = json!({"points": points});
        merge_json(&mut json, options.run_json(&model.source, &d.name()));
        merge_json(&mut json, grid_json(&summary, refined.as_ref(), &spec, opt.min_fmax(), elapsed_s));
        Ok(GridResult {
            x: (0..nx).map(|i| spec.point(i, 0)[0]).collect(),
            y: (0..ny).map(|j| spec.point(0, j)[1]).collect(),
            cost,
            status,
            elapsed_s,
            json,
        })
    })
}

#[pymethods]
impl GridResult {
    /// The grid's x coordinates [m], (nx,).
    #[getter]
    fn x<'py>(&self, py: Python<'py>) -> Bound<'py, PyAny> {
        self.x.clone().into_pyarray(py).into_any()
    }

    /// The grid's y coordinates [m], (ny,).
    #[getter]
    fn y<'py>(&self, py: Python<'py>) -> Bound<'py, PyAny> {
        self.y.clone().into_pyarray(py).into_any()
    }

    /// J [N²m²s] at each base, (ny, nx); NaN where the status is not "ok".
    #[getter]
    fn cost<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let a = Array2::from_shape_vec((self.y.len(), self.x.len()), self.cost.clone())
            .map_err(value_error)?;
        Ok(a.into_pyarray(py).into_any())
    }

    /// The status label at each base, (ny, nx), a numpy array of str.
    #[getter]
    fn status<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let rows: Vec<Vec<&str>> = self
            .status
            .chunks(self.x.len().max(1))
            .map(<[&str]>::to_vec)
            .collect();
        py.import("numpy")?.call_method1("array", (rows,))
    }

    /// The best "ok" grid point: {"x", "y", "cost"}, or None.
    #[getter]
    fn best<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        json_to_py(py, &self.json["best"])
    }

    /// The continuous refinement from the best point (with `refine=True`):
    /// {"x", "y", "cost", "iterations", "stop", "grad_norm"}, or None.
    #[getter]
    fn refined<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        json_to_py(py, &self.json["refined"])
    }

    /// Points per status label (every label, 0 where none).
    #[getter]
    fn counts<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        json_to_py(py, &self.json["counts"])
    }

    /// The object `door-opt grid --json` prints for the same model, grid
    /// and options (`elapsed_s` aside).
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        json_to_py(py, &self.json)
    }

    fn __repr__(&self) -> String {
        let best = &self.json["best"];
        format!(
            "GridResult({} x {} points, best={}, elapsed_s={:.3})",
            self.x.len(),
            self.y.len(),
            if best.is_null() {
                "None".to_owned()
            } else {
                best.to_string()
            },
            self.elapsed_s
        )
    }
}
