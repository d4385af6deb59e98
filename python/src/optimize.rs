//! `Model.optimize`: the optimal motion at one base, as `door-opt
//! optimize`, and its result object.

use numpy::{IntoPyArray, PyArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use serde_json::{json, Value};

use door::base::{merge_json, BaseSolver, SolvedMotion};
use door::dynamics::Base;

use crate::grid::json_to_py;
use crate::guard::value_error;
use crate::model::Model;

/// The optimal door motion at one base (`Model.optimize`).
///
/// `status` is "ok", "unreachable", "out_of_range", "singular",
/// "infeasible", "unresolved" or "failed" (with `reason` for all but
/// "ok"); `cost` [N²m²s] is set only for "ok". `to_dict()` is the object
/// `door-opt optimize --json` prints.
#[pyclass(frozen, module = "door_opt")]
pub struct OptimizeResult {
    /// The base (x_b, y_b) [m].
    #[pyo3(get)]
    base: (f64, f64),
    /// J at the optimum [N²m²s] (status "ok" only).
    #[pyo3(get)]
    cost: Option<f64>,
    /// The base's status label.
    #[pyo3(get)]
    status: &'static str,
    /// Why the status is not "ok".
    #[pyo3(get)]
    reason: Option<String>,
    /// J with rest enforced at a singular end (status "singular" only).
    #[pyo3(get)]
    rest_cost: Option<f64>,
    /// Φ of (17): the knots φ_1..φ_{n−1}, then e_i, f_i of every piece.
    #[pyo3(get)]
    phi: Option<Vec<f64>>,
    /// The knot angles φ_1..φ_{n−1} [rad].
    #[pyo3(get)]
    phi_knots: Option<Vec<f64>>,
    /// Quasi-Newton iterations of the solve.
    #[pyo3(get)]
    iterations: Option<u64>,
    /// max_t ‖F(t)‖ [N] of the solved motion, refined in t.
    #[pyo3(get)]
    peak_force: Option<f64>,
    /// The smallest F_max any motion of these splines allows [N] (with
    /// `fmax` only).
    #[pyo3(get)]
    min_fmax: Option<f64>,
    history: Result<History, String>,
    json: Value,
}

/// The solved motion's samples, columns row-major.
struct History {
    t: Vec<f64>,
    phi: [Vec<f64>; 3],
    /// Joints per sample (the arm's N).
    joints: usize,
    theta: Vec<f64>,
    tau: Vec<f64>,
    force: Vec<f64>,
}

impl History {
    fn of<const N: usize>(m: &SolvedMotion<N>) -> History {
        let h = &m.history;
        let nan = |v: Option<[f64; N]>| v.unwrap_or([f64::NAN; N]);
        let nan2 = |v: Option<[f64; 2]>| v.unwrap_or([f64::NAN; 2]);
        History {
            t: h.iter().map(|i| i.t).collect(),
            phi: std::array::from_fn(|k| h.iter().map(|i| i.phi[k]).collect()),
            joints: N,
            theta: m.theta.iter().flat_map(|t| nan(*t)).collect(),
            tau: h.iter().flat_map(|i| nan(i.tau)).collect(),
            force: h.iter().flat_map(|i| nan2(i.force)).collect(),
        }
    }
}

/// Solves at `base` and samples the motion, as the CLI does.
pub fn run(
    model: &Model,
    options: door::base::Options,
    base: Base,
    samples: usize,
) -> OptimizeResult {
    let file = &model.source.file;
    door::with_evaluator!(&model.evaluator, d => {
        let opt = BaseSolver::new(d, &file.mechanism, &file.task, options.clone());
        let r = opt.solve_at(base, None);
        let motion = SolvedMotion::of(&opt, &r, samples);
        let peaks = motion.as_ref().ok().map(|m| m.peaks.clone());
        let mut json = options.run_json(&model.source, &model.evaluator.name());
        merge_json(&mut json, r.optimize_json(opt.min_fmax(), peaks.as_ref()));
        // As `door-opt optimize --json` without --csv.
        merge_json(&mut json, json!({"csv": null, "csv_note": null}));
        let report = r.report.as_ref();
        let knots = file.task.segments.saturating_sub(1);
        OptimizeResult {
            base: (r.x, r.y),
            cost: r.cost,
            status: r.status.label(),
            reason: r.status.reason().map(str::to_owned),
            rest_cost: r.rest_cost(),
            phi: report.map(|rep| rep.phi.clone()),
            phi_knots: report.map(|rep| rep.phi[..knots.min(rep.phi.len())].to_vec()),
            iterations: report.map(|rep| rep.iterations),
            peak_force: peaks.and_then(|p| p.force).map(|f| f.0),
            min_fmax: opt.min_fmax(),
            history: motion.as_ref().map(History::of).map_err(Clone::clone),
            json,
        }
    })
}

#[pymethods]
impl OptimizeResult {
    /// The time histories of the solved motion (of the rest-enforced one
    /// at a singular base): a dict of numpy arrays `t` (k,), `phi`,
    /// `phi_d`, `phi_dd` (k,), `theta`, `tau` (k, N) for N joints, `F` (k, 2); NaN where the
    /// dynamics have no finite value. ValueError when there is no motion.
    fn history<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let h = self.history.as_ref().map_err(value_error)?;
        let k = h.t.len();
        let d = PyDict::new(py);
        let col = |v: &Vec<f64>| v.clone().into_pyarray(py);
        let pairs = |v: &Vec<f64>| col(v).reshape([k, 2]);
        let joints = |v: &Vec<f64>| col(v).reshape([k, h.joints]);
        d.set_item("t", col(&h.t))?;
        d.set_item("phi", col(&h.phi[0]))?;
        d.set_item("phi_d", col(&h.phi[1]))?;
        d.set_item("phi_dd", col(&h.phi[2]))?;
        d.set_item("theta", joints(&h.theta)?)?;
        d.set_item("tau", joints(&h.tau)?)?;
        d.set_item("F", pairs(&h.force)?)?;
        Ok(d)
    }

    /// The object `door-opt optimize --json` prints for the same model,
    /// base and options.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        json_to_py(py, &self.json)
    }

    fn __repr__(&self) -> String {
        let cost = self.cost.map_or("None".to_owned(), |c| format!("{c:.6}"));
        format!(
            "OptimizeResult(base=({}, {}), status={:?}, cost={cost})",
            self.base.0, self.base.1, self.status
        )
    }
}
