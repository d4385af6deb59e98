//! `Model`: one params file (built in, a TOML file or a dict) with its
//! evaluator, and every computation on it as a method.

use std::path::Path;

use pyo3::prelude::*;
use pyo3::types::PyDict;
use serde_json::json;

use door::dynamics::evaluator::{Evaluator, EvaluatorKind};
use door::dynamics::generated::GeneratedModel;
use door::dynamics::reach::{Reach, Reachability};
use door::dynamics::{Kernel, Mechanics};
use door::params::{parse_table, Source};

use crate::arrays::{self, ArrayIn};
use crate::guard::{guarded, params_error, value_error};
use crate::options::{base_arg, Limits};
use crate::params_dict::{dict_to_table, table_to_dict};
use crate::{grid, optimize};

/// A mechanism, task and evaluator, from a params file.
///
/// Build one with `Model.paper()`, `Model.light_door()`,
/// `Model.door_closer()`, `Model.from_toml(path)` or
/// `Model.from_dict(mapping)`. `evaluator` chooses the dynamics as the
/// CLI's `--evaluator` does: "generated" (the default: a folded generated
/// module when the parameters match one exactly, else the generic one),
/// "generic" (the generic generated module even so) or "handwritten" (the
/// nalgebra baseline).
#[pyclass(frozen, module = "door_opt")]
pub struct Model {
    pub source: Source,
    pub evaluator: Evaluator,
}

impl Model {
    fn new(source: Source, evaluator: &str) -> PyResult<Model> {
        let m = &source.file.mechanism;
        let evaluator = match evaluator {
            "generated" => Evaluator::new(EvaluatorKind::Generated, m),
            "generic" => Evaluator::Generated(GeneratedModel::generic(m)),
            "handwritten" => Evaluator::new(EvaluatorKind::Handwritten, m),
            other => {
                return Err(value_error(format!(
                    "evaluator={other:?}: need \"generated\", \"generic\" or \"handwritten\""
                )))
            }
        };
        Ok(Model { source, evaluator })
    }

    /// The evaluator's name, as the CLI reports it.
    pub fn evaluator_name(&self) -> String {
        door::with_evaluator!(&self.evaluator, d => d.name())
    }
}

#[pymethods]
impl Model {
    /// The paper's arm and door (Sec. V), built in: `params/paper.toml`.
    #[staticmethod]
    #[pyo3(signature = (evaluator = "generated"))]
    fn paper(evaluator: &str) -> PyResult<Model> {
        Model::new(Source::paper(), evaluator)
    }

    /// The light door of Remark 5, built in: `params/light-door.toml`.
    #[staticmethod]
    #[pyo3(signature = (evaluator = "generated"))]
    fn light_door(evaluator: &str) -> PyResult<Model> {
        Model::new(Source::light_door(), evaluator)
    }

    /// The paper's door with an EN 1154 size 2 closer, built in:
    /// `params/door-closer.toml`.
    #[staticmethod]
    #[pyo3(signature = (evaluator = "generated"))]
    fn door_closer(evaluator: &str) -> PyResult<Model> {
        Model::new(Source::door_closer(), evaluator)
    }

    /// A params file, loaded and checked as `door-opt --params PATH` does;
    /// a bad file raises ValueError naming the file and the field.
    #[staticmethod]
    #[pyo3(signature = (path, evaluator = "generated"))]
    fn from_toml(path: std::path::PathBuf, evaluator: &str) -> PyResult<Model> {
        let source = Source::load(Some(&path)).map_err(|e| params_error(&e))?;
        Model::new(source, evaluator)
    }

    /// A mapping shaped like a params file ({"arm": {...}, "door": {...},
    /// "task": {...}}, as `Model.params` returns), checked exactly like a
    /// file: ValueError names the field.
    #[staticmethod]
    #[pyo3(signature = (params, evaluator = "generated"))]
    fn from_dict(params: &Bound<'_, PyDict>, evaluator: &str) -> PyResult<Model> {
        let label = "Model.from_dict";
        let table = dict_to_table(params, "")?;
        let file = parse_table(table, Path::new(label)).map_err(|e| params_error(&e))?;
        let source = Source {
            file,
            origin: label.to_owned(),
            sha256: None,
        };
        Model::new(source, evaluator)
    }

    /// "folded", "generic" or "handwritten": which dynamics run.
    #[getter]
    fn evaluator(&self) -> &'static str {
        match &self.evaluator {
            Evaluator::Generated(g) if g.model().is_folded() => "folded",
            Evaluator::Generated(_) => "generic",
            Evaluator::Handwritten(_) => "handwritten",
        }
    }

    /// The evaluator's full name, as the CLI prints and records it (e.g.
    /// "generated::paper (folded)").
    #[getter(evaluator_name)]
    fn py_evaluator_name(&self) -> String {
        self.evaluator_name()
    }

    /// Where the parameters came from ("built-in params/paper.toml", a
    /// path, or "Model.from_dict").
    #[getter]
    fn origin(&self) -> &str {
        &self.source.origin
    }

    /// The parameters as a nested dict shaped like the params file (every
    /// key, defaults written out); `Model.from_dict` takes it back.
    #[getter]
    fn params<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        table_to_dict(py, &self.source.file.to_table())
    }

    /// τ [N m] and F [N] at door states (φ, φ̇, φ̈) for the base (x_b, y_b).
    ///
    /// `phi`, `phi_d` and `phi_dd` are numbers or arrays that broadcast to
    /// one shape S (numpy's rules); returns `(tau, F)`, each of shape
    /// S + (2,). Runs the batched generated kernel without the GIL, in
    /// parallel for large arrays; NaN where the base cannot hold the knob.
    fn torque_force<'py>(
        &self,
        py: Python<'py>,
        phi: ArrayIn<'py>,
        phi_d: ArrayIn<'py>,
        phi_dd: ArrayIn<'py>,
        base: Vec<f64>,
    ) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>)> {
        let base = base_arg("base", &base)?;
        let inputs = [
            ("phi", phi.as_array(), 0),
            ("phi_d", phi_d.as_array(), 0),
            ("phi_dd", phi_dd.as_array(), 0),
        ];
        let out = py.detach(|| {
            guarded("torque_force", || {
                door::with_evaluator!(&self.evaluator, d =>
                    arrays::torque_force(d, base, &inputs))
            })
        })??;
        arrays::pair(py, out)
    }

    /// τ, ∂τ, F and ∂F at door states (φ, φ̇, φ̈) for the base (x_b, y_b).
    ///
    /// Broadcasts like `torque_force`; returns `(tau, d_tau, F, d_F)` of
    /// shapes S + (2,), S + (2, 5), S + (2,), S + (2, 5), where
    /// `d_tau[..., i, j]` = ∂τ_i/∂x_j with x = (φ, φ̇, φ̈, x_b, y_b).
    fn torque_grad<'py>(
        &self,
        py: Python<'py>,
        phi: ArrayIn<'py>,
        phi_d: ArrayIn<'py>,
        phi_dd: ArrayIn<'py>,
        base: Vec<f64>,
    ) -> PyResult<Bound<'py, pyo3::types::PyTuple>> {
        let base = base_arg("base", &base)?;
        let inputs = [
            ("phi", phi.as_array(), 0),
            ("phi_d", phi_d.as_array(), 0),
            ("phi_dd", phi_dd.as_array(), 0),
        ];
        let out = py.detach(|| {
            guarded("torque_grad", || {
                door::with_evaluator!(&self.evaluator, d =>
                    arrays::torque_grad(d, base, &inputs))
            })
        })??;
        arrays::tuple(py, out)
    }

    /// The arm's mass matrix M(θ): `theta` of shape S + (2,) gives S + (2, 2).
    fn mass_matrix<'py>(
        &self,
        py: Python<'py>,
        theta: ArrayIn<'py>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let inputs = [("theta", theta.as_array(), 2)];
        let out = py.detach(|| {
            guarded("mass_matrix", || {
                door::with_evaluator!(&self.evaluator, d => arrays::mechanics(
                "mass_matrix", &inputs, &[2, 2], |x, o| {
                    let m = d.mass_matrix(&[x[0], x[1]]);
                    o.copy_from_slice(&[m[0][0], m[0][1], m[1][0], m[1][1]]);
                }))
            })
        })??;
        arrays::single(py, out)
    }

    /// The arm's bias h(θ, θ̇) = Ṁθ̇ − ∂E_a/∂θ: S + (2,) each, broadcast.
    fn bias<'py>(
        &self,
        py: Python<'py>,
        theta: ArrayIn<'py>,
        theta_d: ArrayIn<'py>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let inputs = [
            ("theta", theta.as_array(), 2),
            ("theta_d", theta_d.as_array(), 2),
        ];
        let out = py.detach(|| {
            guarded("bias", || {
                door::with_evaluator!(&self.evaluator, d => arrays::mechanics(
                "bias", &inputs, &[2], |x, o| {
                    o.copy_from_slice(&d.bias(&[x[0], x[1]], &[x[2], x[3]]));
                }))
            })
        })??;
        arrays::single(py, out)
    }

    /// The null vector g of E (gᵀE = 0, valid at det J = 0) at joint
    /// angles θ (S + (2,)) and door angle φ (S): S + (3,).
    fn null_vector<'py>(
        &self,
        py: Python<'py>,
        theta: ArrayIn<'py>,
        phi: ArrayIn<'py>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let inputs = [("theta", theta.as_array(), 2), ("phi", phi.as_array(), 0)];
        let out = py.detach(|| {
            guarded("null_vector", || {
                door::with_evaluator!(&self.evaluator, d => arrays::mechanics(
                "null_vector", &inputs, &[3], |x, o| {
                    o.copy_from_slice(&d.null_vector(&[x[0], x[1]], x[2]));
                }))
            })
        })??;
        arrays::single(py, out)
    }

    /// Whether the base (x_b, y_b) can hold the knob along its whole arc:
    /// {"verdict": "usable", "margins", "min_margin", "interior"} (relative
    /// to l1 + l2), {"verdict": "unreachable", "excess" [m], "limit"} or
    /// {"verdict": "singular", "at": [[where, limit], ...]}.
    fn reach<'py>(&self, py: Python<'py>, base: Vec<f64>) -> PyResult<Bound<'py, PyAny>> {
        let base = base_arg("base", &base)?;
        let f = &self.source.file;
        let v = match Reachability::new(&f.mechanism, &f.task).check(&base) {
            Reach::Usable {
                margins,
                min_margin,
                interior,
            } => json!({"verdict": "usable", "margins": margins, "min_margin": min_margin,
                        "interior": interior.is_finite().then_some(interior)}),
            Reach::Unreachable { excess, limit } => {
                json!({"verdict": "unreachable", "excess": excess, "limit": limit})
            }
            Reach::Singular { at } => json!({"verdict": "singular", "at": at}),
        };
        crate::grid::json_to_py(py, &v)
    }

    /// S, the base location where the arm is stretched at both ends of the
    /// motion (Sec. V), or None where there is none.
    fn singular_location(&self) -> Option<(f64, f64)> {
        let f = &self.source.file;
        Reachability::new(&f.mechanism, &f.task)
            .singular_location()
            .map(|s| (s[0], s[1]))
    }

    /// The optimal door motion at one base, as `door-opt optimize`.
    ///
    /// Keywords: `spline` ("quintic" or "cubic"), `fmax` (the hand-force
    /// limit [N]), `tau_max` ((A, B) [N m]), `heading` (the base's yaw
    /// [rad] or "any"), `starts` (1 to 64), `door_stop`, `samples` (of the
    /// time histories). Returns an `OptimizeResult`; a base without an
    /// optimum is a status there, not an exception.
    #[pyo3(signature = (base, *, spline = "quintic", fmax = None, tau_max = None,
                        heading = None, starts = None, door_stop = true, samples = 201))]
    #[allow(clippy::too_many_arguments)]
    fn optimize<'py>(
        &self,
        py: Python<'py>,
        base: Vec<f64>,
        spline: &'py str,
        fmax: Option<f64>,
        tau_max: Option<Vec<f64>>,
        heading: Option<Bound<'py, PyAny>>,
        starts: Option<i64>,
        door_stop: bool,
        samples: i64,
    ) -> PyResult<optimize::OptimizeResult> {
        let base = base_arg("base", &base)?;
        let limits = Limits {
            spline,
            fmax,
            tau_max,
            heading,
            starts,
            door_stop,
        };
        let options = limits.options(self)?;
        if samples < 2 {
            return Err(value_error(format!("samples={samples}: need at least 2")));
        }
        py.detach(|| {
            guarded("optimize", || {
                optimize::run(self, options, base, samples as usize)
            })
        })
    }

    /// The base-location grid search, as `door-opt grid` (optionally
    /// refined continuously from its best point).
    ///
    /// `x` and `y` are (min, max) [m], `step` [m]; the keywords are
    /// `optimize`'s, and `yes=True` allows more than a million points.
    /// Returns a `GridResult`.
    #[pyo3(signature = (x = vec![-1.0, 0.0], y = vec![-1.0, 0.0], step = 0.05, refine = false, *,
                        spline = "quintic", fmax = None, tau_max = None, heading = None,
                        starts = None, door_stop = true, yes = false))]
    #[allow(clippy::too_many_arguments)]
    fn grid<'py>(
        &self,
        py: Python<'py>,
        x: Vec<f64>,
        y: Vec<f64>,
        step: f64,
        refine: bool,
        spline: &'py str,
        fmax: Option<f64>,
        tau_max: Option<Vec<f64>>,
        heading: Option<Bound<'py, PyAny>>,
        starts: Option<i64>,
        door_stop: bool,
        yes: bool,
    ) -> PyResult<grid::GridResult> {
        let limits = Limits {
            spline,
            fmax,
            tau_max,
            heading,
            starts,
            door_stop,
        };
        let options = limits.options(self)?;
        let spec = grid::spec(&x, &y, step, yes)?;
        py.detach(|| guarded("grid", || grid::run(self, options, spec, refine)))?
    }

    fn __repr__(&self) -> String {
        format!(
            "Model(origin={:?}, evaluator={:?})",
            self.source.origin,
            self.evaluator_name()
        )
    }
}
