//! `Plan`: a grid or sweep split into shards by row index of the parent
//! grid, to map over processes or machines (Dask, or anything that pickles)
//! and merge into exactly the whole run. A row is solved left to right,
//! each point warm-started from its left neighbour, and a sweep's scenario
//! continues from its parent scenario at the same point, so both chains
//! stay inside a row: any split by rows gives the same solves. (A split by
//! `x` windows would not: it cuts the warm-start chain, and x_min + iΔ
//! rounds differently from another x_min.)
//!
//! A plan pickles as its parameters and options (no path, nothing
//! generated: a worker parses the parameters and picks the evaluator, as
//! `Model.from_dict` would), a shard as its rows' plain data.

use std::time::Instant;

use pyo3::prelude::*;
use serde::{Deserialize, Serialize};

use door::search::GridError;

use crate::args::{repr, whole};
use crate::grid::{GridResult, Solved, SweepResult};
use crate::guard::value_error;
use crate::job::{finish, solve_rows_of, solvers, Finished, Job, Loaded, Memory, Rows};
use crate::run::{interruptible, Reporter};

/// A grid error as Python sees it (an interrupted run never gets here:
/// the signal's own exception is raised instead).
fn grid_error(e: GridError) -> PyErr {
    value_error(e)
}

/// A grid or sweep to solve in shards of rows (`Model.plan`).
///
/// `rows` is the grid's row count (ny); `shards(n)` splits them into n
/// ranges; `solve(rows)` solves one range (on any machine: the plan
/// pickles), giving a `Shard`; `merge(shards)` puts the shards of every
/// row together, refines (solving the rows it refines from again) and
/// gives the `GridResult` or `SweepResult` that `Model.grid` or
/// `Model.sweep` gives, bit for bit. `run()` is the whole run here.
#[pyclass(frozen, module = "door_opt")]
pub struct Plan {
    state: String,
    loaded: Loaded,
}

/// `Plan` from its pickled state.
#[pyfunction]
pub fn _restore_plan(state: &str) -> PyResult<Plan> {
    let job: Job = serde_json::from_str(state).map_err(value_error)?;
    Plan::new(job)
}

impl Plan {
    pub fn new(job: Job) -> PyResult<Plan> {
        let state = serde_json::to_string(&job).map_err(value_error)?;
        Ok(Plan {
            state,
            loaded: Loaded::new(job)?,
        })
    }

    fn what(&self) -> &'static str {
        if self.loaded.is_sweep() {
            "sweep"
        } else {
            "grid"
        }
    }

    fn result(&self, py: Python<'_>, f: Finished) -> PyResult<Py<PyAny>> {
        let solved = Solved::new(&self.loaded, f);
        Ok(match self.loaded.is_sweep() {
            true => Py::new(py, SweepResult { solved })?.into_any(),
            false => Py::new(py, GridResult { solved })?.into_any(),
        })
    }

    /// The whole run on this machine, holding the solves it refines from.
    pub fn run_all(&self, py: Python<'_>, reporter: &Reporter) -> PyResult<Py<PyAny>> {
        let l = &self.loaded;
        let f = interruptible(py, self.what(), l.solves(), reporter, |watch| {
            door::with_evaluators!(l.setups.iter().map(|s| &s.evaluator), models => {
                let solvers = solvers(&models, &l.setups);
                let start = Instant::now();
                let (rows, memory) = solve_rows_of(l, &solvers, 0..l.ny, watch, true)?;
                let spent = start.elapsed().as_secs_f64();
                finish(l, &solvers, rows, &memory, watch, spent)
            })
        })?
        .map_err(grid_error)?;
        self.result(py, f)
    }
}

/// A row range as given: (start, end) or a `range` with step 1.
fn row_range(obj: &Bound<'_, PyAny>, ny: usize) -> PyResult<(usize, usize)> {
    let need = || {
        value_error(format!(
            "rows={}: need (start, end) or range(start, end), whole numbers with \
             0 <= start <= end <= {ny} (the grid's rows)",
            repr(obj)
        ))
    };
    let (a, b) = if let (Ok(a), Ok(b), Ok(s)) = (
        obj.getattr("start"),
        obj.getattr("stop"),
        obj.getattr("step"),
    ) {
        if whole(&s) != Some(1) {
            return Err(need());
        }
        (whole(&a), whole(&b))
    } else {
        let items: Vec<Bound<'_, PyAny>> = match obj.try_iter() {
            Ok(it) => it.collect::<PyResult<_>>().map_err(|_| need())?,
            Err(_) => return Err(need()),
        };
        match items.as_slice() {
            [a, b] => (whole(a), whole(b)),
            _ => return Err(need()),
        }
    };
    match (a, b) {
        (Some(a), Some(b)) if 0 <= a && a <= b && b as usize <= ny => Ok((a as usize, b as usize)),
        _ => Err(need()),
    }
}

#[pymethods]
impl Plan {
    /// The grid's rows (ny): shards are ranges of these.
    #[getter]
    fn rows(&self) -> usize {
        self.loaded.ny
    }

    /// Points per row (nx).
    #[getter]
    fn columns(&self) -> usize {
        self.loaded.nx
    }

    /// Scenarios (1 for a grid).
    #[getter]
    fn scenarios(&self) -> usize {
        self.loaded.scenarios.len()
    }

    /// `n` row ranges (start, end) of near-equal size that cover the grid
    /// in order (fewer when the grid has fewer rows).
    fn shards(&self, n: &Bound<'_, PyAny>) -> PyResult<Vec<(usize, usize)>> {
        let ny = self.loaded.ny;
        let n = match whole(n) {
            Some(k) if k >= 1 => (k as usize).min(ny.max(1)),
            _ => {
                return Err(value_error(format!(
                    "shards({}): need a whole number of shards, at least 1",
                    repr(n)
                )))
            }
        };
        Ok((0..n).map(|k| (k * ny / n, (k + 1) * ny / n)).collect())
    }

    /// Solves the rows `rows` ((start, end) or a range) of every scenario,
    /// as the whole run solves them; returns a `Shard`. `progress` as in
    /// `Model.grid`.
    #[pyo3(signature = (rows, *, progress = None))]
    fn solve(
        &self,
        py: Python<'_>,
        rows: &Bound<'_, PyAny>,
        progress: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Shard> {
        let l = &self.loaded;
        let (start, end) = row_range(rows, l.ny)?;
        let reporter = Reporter::new(progress, self.what())?;
        let total = (end - start) * l.nx * l.scenarios.len();
        let rows = interruptible(py, self.what(), total, &reporter, |watch| {
            door::with_evaluators!(l.setups.iter().map(|s| &s.evaluator), models => {
                let solvers = solvers(&models, &l.setups);
                solve_rows_of(l, &solvers, start..end, watch, false).map(|(rows, _)| rows)
            })
        })?
        .map_err(grid_error)?;
        Ok(Shard {
            plan: self.state.clone(),
            start,
            end,
            rows,
        })
    }

    /// The shards of every row, in any order, as one result: exactly the
    /// `GridResult` or `SweepResult` of the whole run (its `elapsed_s`
    /// adds the shards' up). Refining solves again the rows of the points
    /// it refines from (one row per refined scenario, every scenario's at
    /// the robust point).
    fn merge(&self, py: Python<'_>, shards: &Bound<'_, PyAny>) -> PyResult<Py<PyAny>> {
        let l = &self.loaded;
        let mut list: Vec<(usize, usize, Vec<Rows>)> = Vec::new();
        let items = shards
            .try_iter()
            .map_err(|_| value_error("merge: need a list of the plan's shards"))?;
        for item in items {
            let item = item?;
            let s = item
                .cast::<Shard>()
                .map_err(|_| value_error(format!("merge: {} is not a Shard", repr(&item))))?;
            let s = s.get();
            if s.plan != self.state {
                return Err(value_error(format!(
                    "merge: the shard of rows {}..{} belongs to another plan (another model, \
                     grid or options)",
                    s.start, s.end
                )));
            }
            list.push((s.start, s.end, s.rows.clone()));
        }
        list.sort_by_key(|(a, b, _)| (*a, *b));
        let mut next = 0;
        for (a, b, _) in &list {
            if *a != next {
                return Err(value_error(match *a < next {
                    true => format!(
                        "merge: rows {a}..{b} overlap the shard before them (up to row {next})"
                    ),
                    false => format!("merge: no shard holds rows {next}..{a}"),
                }));
            }
            next = *b;
        }
        if next != l.ny {
            return Err(value_error(format!(
                "merge: no shard holds rows {next}..{} (the grid has {} rows)",
                l.ny, l.ny
            )));
        }
        let mut merged: Vec<Rows> = vec![Rows::default(); l.scenarios.len()];
        for (_, _, rows) in list {
            for (m, r) in merged.iter_mut().zip(rows) {
                m.append(r);
            }
        }
        let spent: f64 = match l.is_sweep() {
            true => merged.iter().map(|r| r.elapsed_s).sum(),
            false => merged[0].elapsed_s,
        };
        let f = interruptible(py, self.what(), 0, &Reporter::Quiet, |watch| {
            door::with_evaluators!(l.setups.iter().map(|s| &s.evaluator), models => {
                let solvers = solvers(&models, &l.setups);
                finish(l, &solvers, merged, &Memory::Nothing, watch, spent)
            })
        })?
        .map_err(grid_error)?;
        self.result(py, f)
    }

    /// The whole run here: what `Model.grid` or `Model.sweep` returns.
    #[pyo3(signature = (*, progress = None))]
    fn run(&self, py: Python<'_>, progress: Option<&Bound<'_, PyAny>>) -> PyResult<Py<PyAny>> {
        let reporter = Reporter::new(progress, self.what())?;
        self.run_all(py, &reporter)
    }

    fn __reduce__<'py>(&self, py: Python<'py>) -> PyResult<(Bound<'py, PyAny>, (String,))> {
        Ok((
            py.import("door_opt")?.getattr("_restore_plan")?,
            (self.state.clone(),),
        ))
    }

    fn __repr__(&self) -> String {
        let l = &self.loaded;
        format!(
            "Plan({}: {} rows of {} points, {} scenario{}, params {:?})",
            self.what(),
            l.ny,
            l.nx,
            l.scenarios.len(),
            if l.scenarios.len() == 1 { "" } else { "s" },
            l.nominal.source.origin
        )
    }
}

/// The rows of one shard of a plan (`Plan.solve`), every scenario's, as
/// plain data; `Plan.merge` takes them back. Pickles.
#[pyclass(frozen, module = "door_opt")]
#[derive(Serialize, Deserialize)]
pub struct Shard {
    plan: String,
    start: usize,
    end: usize,
    rows: Vec<Rows>,
}

/// `Shard` from its pickled state.
#[pyfunction]
pub fn _restore_shard(state: &str) -> PyResult<Shard> {
    serde_json::from_str(state).map_err(value_error)
}

#[pymethods]
impl Shard {
    /// The shard's rows (start, end) of the plan's grid.
    #[getter]
    fn rows(&self) -> (usize, usize) {
        (self.start, self.end)
    }

    /// Seconds its solves took (its scenarios' added up).
    #[getter]
    fn elapsed_s(&self) -> f64 {
        self.rows.iter().map(|r| r.elapsed_s).sum()
    }

    fn __reduce__<'py>(&self, py: Python<'py>) -> PyResult<(Bound<'py, PyAny>, (String,))> {
        let state = serde_json::to_string(self).map_err(value_error)?;
        Ok((py.import("door_opt")?.getattr("_restore_shard")?, (state,)))
    }

    fn __repr__(&self) -> String {
        let points: usize = self.rows.iter().map(|r| r.points.len()).sum();
        format!(
            "Shard(rows {}..{}, {points} points, elapsed_s={:.3})",
            self.start,
            self.end,
            self.elapsed_s()
        )
    }
}
