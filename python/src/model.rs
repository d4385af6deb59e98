//! `Model`: one params file (built in, a TOML file or a dict, with any
//! `with_set` values over it) with its evaluator, and every computation on
//! it as a method. A model pickles as its parameters (never a path: a
//! worker on another machine loads nothing else).

use std::path::Path;

use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};
use serde::{Deserialize, Serialize};
use serde_json::json;

use door::dynamics::evaluator::{Evaluator, EvaluatorKind};
use door::dynamics::generated::GeneratedModel;
use door::dynamics::reach::{Reach, Reachability};
use door::dynamics::Mechanics;
use door::params::toml::Table;
use door::params::{parse_table, parse_table_with, ParamsFile, Set, Source};

use crate::args::{numbers, repr, whole};
use crate::arrays::{self, ArrayIn};
use crate::guard::{guarded, params_error, value_error};
use crate::job::{Job, SweepArgs};
use crate::options::{base_arg, range_arg, step_arg, LimitArgs};
use crate::params_dict::{dict_to_table, table_to_dict};
use crate::run::Reporter;
use crate::{optimize, plan};

/// A model as plain data: its parameters before any `with_set`, where they
/// came from, the values put over them and the evaluator asked for. What a
/// plan carries to another machine.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ModelSpec {
    /// The parameters (a params file's table, every key written out).
    base: serde_json::Value,
    /// How errors name them: the file, "params/paper.toml" for a built-in
    /// one, or "Model.from_dict".
    label: String,
    /// Where they came from, as every output records it.
    origin: String,
    /// `with_set` values, in order: (key, value, list).
    sets: Vec<(String, f64, Option<Vec<f64>>)>,
    evaluator: String,
    /// The SHA-256 of the params file's bytes, as every output records it
    /// (None for a dict).
    #[serde(default)]
    sha256: Option<String>,
}

impl ModelSpec {
    fn new(file: &ParamsFile, label: &str, origin: &str, evaluator: &str) -> ModelSpec {
        ModelSpec {
            sha256: None,
            base: serde_json::to_value(file.to_table()).expect("a table is JSON"),
            label: label.to_owned(),
            origin: origin.to_owned(),
            sets: Vec::new(),
            evaluator: evaluator.to_owned(),
        }
    }

    fn table(&self) -> Table {
        serde_json::from_value(self.base.clone()).expect("a table from to_table")
    }

    pub fn sets(&self) -> Vec<Set> {
        self.sets
            .iter()
            .map(|(key, value, list)| Set {
                key: key.clone(),
                value: *value,
                list: list.clone(),
            })
            .collect()
    }

    /// The parameters with this model's sets and then `more` over them,
    /// checked; the origin says what was set, as `--set` does.
    pub fn source_with(&self, more: &[Set]) -> Result<Source, door::params::ParamsError> {
        let all: Vec<Set> = self
            .sets()
            .into_iter()
            .chain(more.iter().cloned())
            .collect();
        let file = parse_table_with(self.table(), Path::new(&self.label), &all)?;
        let origin = match all.is_empty() {
            true => self.origin.clone(),
            false => {
                let list: Vec<String> = all.iter().map(|s| s.to_string()).collect();
                format!("{} with {}", self.origin, list.join(", "))
            }
        };
        Ok(Source {
            file,
            origin,
            sha256: self.sha256.clone(),
        })
    }

    /// The evaluator this model asks for, for the file `f` (the
    /// three-link arm's is always generated with runtime parameters).
    pub fn evaluator_for(&self, f: &ParamsFile) -> PyResult<Evaluator> {
        let kind = match self.evaluator.as_str() {
            "handwritten" => EvaluatorKind::Handwritten,
            _ => EvaluatorKind::Generated,
        };
        let e = Evaluator::new(kind, f)
            .map_err(|why| value_error(format!("evaluator=\"handwritten\": {why}")))?;
        Ok(match e {
            Evaluator::Generated(_) if self.evaluator == "generic" => {
                Evaluator::Generated(GeneratedModel::generic(&f.mechanism))
            }
            e => e,
        })
    }
}

/// A mechanism, task and evaluator, from a params file.
///
/// Build one with `Model.paper()`, `Model.light_door()`,
/// `Model.door_closer()`, `Model.from_toml(path)` or
/// `Model.from_dict(mapping)`, and put values over it with
/// `model.with_set({"door.closer.preload": 9})` (as the CLI's `--set`).
/// `evaluator` chooses the dynamics as the CLI's `--evaluator` does:
/// "generated" (the default: a folded generated module when the parameters
/// match one exactly, else the generic one), "generic" (the generic
/// generated module even so) or "handwritten" (the nalgebra baseline).
/// Models pickle (as their parameters).
#[pyclass(frozen, module = "door_opt")]
pub struct Model {
    pub spec: ModelSpec,
    pub source: Source,
    pub evaluator: Evaluator,
}

impl Model {
    /// The model `spec` describes (its parameters were checked when it
    /// was made, so only a hand-made state can fail here).
    pub fn from_spec(spec: ModelSpec) -> PyResult<Model> {
        if !["generated", "generic", "handwritten"].contains(&spec.evaluator.as_str()) {
            return Err(value_error(format!(
                "evaluator={:?}: need \"generated\", \"generic\" or \"handwritten\"",
                spec.evaluator
            )));
        }
        let source = spec.source_with(&[]).map_err(|e| params_error(&e))?;
        let evaluator = spec.evaluator_for(&source.file)?;
        Ok(Model {
            spec,
            source,
            evaluator,
        })
    }

    fn new(file: &ParamsFile, label: &str, origin: &str, evaluator: &str) -> PyResult<Model> {
        Model::from_spec(ModelSpec::new(file, label, origin, evaluator))
    }

    /// A loaded file's model, its hash kept for the record.
    fn loaded(src: &Source, label: &str, evaluator: &str) -> PyResult<Model> {
        let mut spec = ModelSpec::new(&src.file, label, &src.origin, evaluator);
        spec.sha256 = src.sha256.clone();
        Model::from_spec(spec)
    }

    fn builtin(src: Source, label: &str, evaluator: &str) -> PyResult<Model> {
        Model::loaded(&src, label, evaluator)
    }

    /// The evaluator's name, as the CLI reports it.
    pub fn evaluator_name(&self) -> String {
        self.evaluator.name()
    }

    /// The error of an array evaluator that only the paper's two-link
    /// arm has.
    fn two_link_only(&self, what: &str) -> PyErr {
        value_error(format!(
            "{what} is the two-link arm's ({} has {} links); optimize, grid and the sweeps \
             take any arm",
            self.source.origin,
            self.source.file.arm.n()
        ))
    }
}

/// `Model` from its pickled state.
#[pyfunction]
pub fn _restore_model(state: &str) -> PyResult<Model> {
    let spec: ModelSpec = serde_json::from_str(state).map_err(value_error)?;
    Model::from_spec(spec)
}

#[pymethods]
impl Model {
    /// The paper's arm and door (Sec. V), built in: `params/paper.toml`.
    #[staticmethod]
    #[pyo3(signature = (evaluator = "generated"))]
    fn paper(evaluator: &str) -> PyResult<Model> {
        Model::builtin(Source::paper(), "params/paper.toml", evaluator)
    }

    /// The light door of Remark 5, built in: `params/light-door.toml`.
    #[staticmethod]
    #[pyo3(signature = (evaluator = "generated"))]
    fn light_door(evaluator: &str) -> PyResult<Model> {
        Model::builtin(Source::light_door(), "params/light-door.toml", evaluator)
    }

    /// The paper's door with an EN 1154 size 2 closer, built in:
    /// `params/door-closer.toml`.
    #[staticmethod]
    #[pyo3(signature = (evaluator = "generated"))]
    fn door_closer(evaluator: &str) -> PyResult<Model> {
        Model::builtin(Source::door_closer(), "params/door-closer.toml", evaluator)
    }

    /// A params file, loaded and checked as `door-opt --params PATH` does.
    ///
    /// A file that cannot be read raises OSError naming the path
    /// (FileNotFoundError when it does not exist); a file that is not a
    /// valid params file raises ValueError naming the file and the field.
    #[staticmethod]
    #[pyo3(signature = (path, evaluator = "generated"))]
    fn from_toml(path: std::path::PathBuf, evaluator: &str) -> PyResult<Model> {
        let source = Source::load(Some(&path)).map_err(|e| params_error(&e))?;
        Model::loaded(&source, &path.display().to_string(), evaluator)
    }

    /// A mapping shaped like a params file ({"arm": {...}, "door": {...},
    /// "task": {...}}, as `Model.params` returns), checked exactly like a
    /// file: ValueError names the field. Values may be numpy numbers and
    /// arrays.
    #[staticmethod]
    #[pyo3(signature = (params, evaluator = "generated"))]
    fn from_dict(params: &Bound<'_, PyAny>, evaluator: &str) -> PyResult<Model> {
        let label = "Model.from_dict";
        let params = params.cast::<PyDict>().map_err(|_| {
            value_error(format!(
                "Model.from_dict: need a dict shaped like a params file, got {}",
                repr(params)
            ))
        })?;
        let table = dict_to_table(params, "")?;
        let file = parse_table(table, Path::new(label)).map_err(|e| params_error(&e))?;
        Model::new(&file, label, label, evaluator)
    }

    /// This model with params keys set, as the CLI's `--set KEY=VALUE`:
    /// `values` maps "section.key" to a number, or to a sequence of
    /// numbers for a pair such as "arm.torque_max". The new model is
    /// checked like a file (ValueError names the field), and its `origin`
    /// says what was set. Setting a key twice keeps the last value.
    fn with_set(&self, values: &Bound<'_, PyAny>) -> PyResult<Model> {
        let dict = values.cast::<PyDict>().map_err(|_| {
            value_error(format!(
                "with_set({}): need a dict of \"section.key\": value, e.g. \
                 {{\"door.closer.preload\": 9}}",
                repr(values)
            ))
        })?;
        let mut spec = self.spec.clone();
        for (k, v) in dict.iter() {
            let key: String = k.extract().map_err(|_| {
                value_error(format!(
                    "with_set: the key {} is not a string \"section.key\"",
                    repr(&k)
                ))
            })?;
            let entry = match (crate::args::number(&v), numbers(&v)) {
                (Some(x), _) if x.is_finite() => (key.clone(), x, None),
                (None, Ok(list)) if !list.is_empty() && list.iter().all(|x| x.is_finite()) => {
                    (key.clone(), list[0], Some(list))
                }
                _ => {
                    return Err(value_error(format!(
                        "with_set: {key}={}: need a finite number or a sequence of them",
                        repr(&v)
                    )))
                }
            };
            spec.sets.retain(|(k, _, _)| *k != key);
            spec.sets.push(entry);
        }
        let source = spec.source_with(&[]).map_err(|e| match e {
            door::params::ParamsError::Read { .. } => params_error(&e),
            _ => value_error(format!("with_set: {e}")),
        })?;
        let evaluator = spec.evaluator_for(&source.file)?;
        Ok(Model {
            spec,
            source,
            evaluator,
        })
    }

    /// "folded", "generic" or "handwritten": which dynamics run.
    #[getter]
    fn evaluator(&self) -> &'static str {
        match &self.evaluator {
            Evaluator::Generated(g) if g.model().is_folded() => "folded",
            Evaluator::Generated(_) => "generic",
            Evaluator::Handwritten(_) => "handwritten",
            Evaluator::RigidThree(_) => "generic",
        }
    }

    /// The evaluator's full name, as the CLI prints and records it (e.g.
    /// "generated::paper (folded)").
    #[getter(evaluator_name)]
    fn py_evaluator_name(&self) -> String {
        self.evaluator_name()
    }

    /// Where the parameters came from ("built-in params/paper.toml", a
    /// path, or "Model.from_dict"), with what `with_set` put over them.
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
    /// parallel for large arrays. A NaN or infinite input raises
    /// ValueError naming the argument and the first such index; a state
    /// the base cannot hold (the knob out of the arm's reach) gives NaN.
    fn torque_force<'py>(
        &self,
        py: Python<'py>,
        phi: ArrayIn<'py>,
        phi_d: ArrayIn<'py>,
        phi_dd: ArrayIn<'py>,
        base: &Bound<'py, PyAny>,
    ) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>)> {
        let base = base_arg("base", base)?;
        let inputs = [
            ("phi", phi.as_array(), 0),
            ("phi_d", phi_d.as_array(), 0),
            ("phi_dd", phi_dd.as_array(), 0),
        ];
        let out = py.detach(|| {
            guarded("torque_force", || {
                door::with_two_link!(&self.evaluator, d =>
                    arrays::torque_force(d, base, &inputs), _ => Err(self.two_link_only("torque_force")))
            })
        })??;
        arrays::pair(py, out)
    }

    /// τ, ∂τ, F and ∂F at door states (φ, φ̇, φ̈) for the base (x_b, y_b).
    ///
    /// Broadcasts and checks its inputs like `torque_force`; returns
    /// `(tau, d_tau, F, d_F)` of shapes S + (2,), S + (2, 5), S + (2,),
    /// S + (2, 5), where `d_tau[..., i, j]` = ∂τ_i/∂x_j with
    /// x = (φ, φ̇, φ̈, x_b, y_b).
    fn torque_grad<'py>(
        &self,
        py: Python<'py>,
        phi: ArrayIn<'py>,
        phi_d: ArrayIn<'py>,
        phi_dd: ArrayIn<'py>,
        base: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyTuple>> {
        let base = base_arg("base", base)?;
        let inputs = [
            ("phi", phi.as_array(), 0),
            ("phi_d", phi_d.as_array(), 0),
            ("phi_dd", phi_dd.as_array(), 0),
        ];
        let out = py.detach(|| {
            guarded("torque_grad", || {
                door::with_two_link!(&self.evaluator, d =>
                    arrays::torque_grad(d, base, &inputs), _ => Err(self.two_link_only("torque_grad")))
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
                door::with_two_link!(&self.evaluator, d => arrays::mechanics(
                "mass_matrix", &inputs, &[2, 2], |x, o| {
                    let m = d.mass_matrix(&[x[0], x[1]]);
                    o.copy_from_slice(&[m[0][0], m[0][1], m[1][0], m[1][1]]);
                }), _ => Err(self.two_link_only("mass_matrix")))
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
                door::with_two_link!(&self.evaluator, d => arrays::mechanics(
                "bias", &inputs, &[2], |x, o| {
                    o.copy_from_slice(&d.bias(&[x[0], x[1]], &[x[2], x[3]]));
                }), _ => Err(self.two_link_only("bias")))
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
                door::with_two_link!(&self.evaluator, d => arrays::mechanics(
                "null_vector", &inputs, &[3], |x, o| {
                    o.copy_from_slice(&d.null_vector(&[x[0], x[1]], x[2]));
                }), _ => Err(self.two_link_only("null_vector")))
            })
        })??;
        arrays::single(py, out)
    }

    /// Whether the base (x_b, y_b) can hold the knob along its whole arc:
    /// {"verdict": "usable", "margins", "min_margin", "interior"} (relative
    /// to l1 + l2), {"verdict": "unreachable", "excess" [m], "limit"} or
    /// {"verdict": "singular", "at": [[where, limit], ...]}.
    fn reach<'py>(&self, py: Python<'py>, base: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
        let base = base_arg("base", base)?;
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
    /// time histories). Numbers may be numpy numbers, pairs tuples, lists
    /// or arrays; a bare number where a pair is needed is refused. Returns
    /// an `OptimizeResult`; a base without an optimum is a status there,
    /// not an exception.
    #[pyo3(signature = (base, *, spline = "quintic", fmax = None, tau_max = None,
                        heading = None, starts = None, door_stop = true, samples = None,
                        **motion),
           text_signature = "(self, base, *, spline='quintic', fmax=None, tau_max=None, \
                             heading=None, starts=None, door_stop=True, samples=201, **motion)")]
    #[allow(clippy::too_many_arguments)]
    fn optimize<'py>(
        &self,
        py: Python<'py>,
        base: &Bound<'py, PyAny>,
        spline: &str,
        fmax: Option<&Bound<'py, PyAny>>,
        tau_max: Option<&Bound<'py, PyAny>>,
        heading: Option<&Bound<'py, PyAny>>,
        starts: Option<&Bound<'py, PyAny>>,
        door_stop: bool,
        samples: Option<&Bound<'py, PyAny>>,
        motion: Option<&Bound<'py, PyDict>>,
    ) -> PyResult<optimize::OptimizeResult> {
        let base = base_arg("base", base)?;
        let limits = LimitArgs::new(
            self.source.file.arm.n(),
            spline,
            fmax,
            tau_max,
            heading,
            starts,
            door_stop,
            motion,
        )?;
        let options = limits.options(&self.source.file)?;
        if let Some(why) = options.conflict() {
            return Err(value_error(format!("door_stop=False: {why}")));
        }
        let samples = match samples.filter(|s| !s.is_none()) {
            None => 201,
            Some(s) => match whole(s) {
                Some(n) if n >= 2 => n as usize,
                _ => {
                    return Err(value_error(format!(
                        "samples={}: need a whole number, at least 2",
                        repr(s)
                    )))
                }
            },
        };
        py.detach(|| guarded("optimize", || optimize::run(self, options, base, samples)))
    }

    /// The base-location grid search, as `door-opt grid` (with
    /// `refine=True`, refined continuously from its best point, as
    /// `--refine`).
    ///
    /// `x` and `y` are (min, max) [m], `step` [m]; the keywords are
    /// `optimize`'s, and `yes=True` allows more than a million points.
    /// `progress` is None, True (a line on stderr) or a callable
    /// `progress(done, total)` called with solves done so far (from this
    /// thread, at most five times a second). Ctrl-C stops the grid within
    /// one solve per thread and raises KeyboardInterrupt. Returns a
    /// `GridResult`.
    #[pyo3(signature = (x = None, y = None, step = None, refine = false, *,
                        spline = "quintic", fmax = None, tau_max = None, heading = None,
                        starts = None, door_stop = true, progress = None, yes = false,
                        **motion),
           text_signature = "(self, x=(-1.0, 0.0), y=(-1.0, 0.0), step=0.05, refine=False, *, \
                             spline='quintic', fmax=None, tau_max=None, heading=None, \
                             starts=None, door_stop=True, progress=None, yes=False, **motion)")]
    #[allow(clippy::too_many_arguments)]
    fn grid<'py>(
        &self,
        py: Python<'py>,
        x: Option<&Bound<'py, PyAny>>,
        y: Option<&Bound<'py, PyAny>>,
        step: Option<&Bound<'py, PyAny>>,
        refine: bool,
        spline: &str,
        fmax: Option<&Bound<'py, PyAny>>,
        tau_max: Option<&Bound<'py, PyAny>>,
        heading: Option<&Bound<'py, PyAny>>,
        starts: Option<&Bound<'py, PyAny>>,
        door_stop: bool,
        progress: Option<&Bound<'py, PyAny>>,
        yes: bool,
        motion: Option<&Bound<'py, PyDict>>,
    ) -> PyResult<Py<PyAny>> {
        let job = self.job(
            x,
            y,
            step,
            refine,
            None,
            (spline, fmax, tau_max, heading, starts, door_stop, motion),
            yes,
        )?;
        let reporter = Reporter::new(progress, "grid")?;
        plan::Plan::new(job)?.run_all(py, &reporter)
    }

    /// A sweep over params keys on one grid, as `door-opt grid --vary …`
    /// (with `robust`, as `--robust`: the one base for every scenario).
    ///
    /// `vary` maps "section.key" to its values, in order (the last key
    /// varies fastest): a sequence of numbers (a list, an ndarray, a
    /// range), one number, or "MIN:MAX:STEP" as the CLI takes it. `robust`
    /// is None, "worst", "regret" or "mean"; `scale_inertia=True` scales
    /// door.inertia with a varied door.mass (`--vary-scale-inertia`).
    /// The other arguments are `grid`'s. Returns a `SweepResult`, whose
    /// `to_dict()` is `door-opt grid --vary … --points --json`'s object.
    #[pyo3(signature = (vary, x = None, y = None, step = None, refine = false, *, robust = None,
                        scale_inertia = false, spline = "quintic", fmax = None, tau_max = None,
                        heading = None, starts = None, door_stop = true, progress = None,
                        yes = false, **motion),
           text_signature = "(self, vary, x=(-1.0, 0.0), y=(-1.0, 0.0), step=0.05, refine=False, \
                             *, robust=None, scale_inertia=False, spline='quintic', fmax=None, \
                             tau_max=None, heading=None, starts=None, door_stop=True, \
                             progress=None, yes=False, **motion)")]
    #[allow(clippy::too_many_arguments)]
    fn sweep<'py>(
        &self,
        py: Python<'py>,
        vary: &Bound<'py, PyAny>,
        x: Option<&Bound<'py, PyAny>>,
        y: Option<&Bound<'py, PyAny>>,
        step: Option<&Bound<'py, PyAny>>,
        refine: bool,
        robust: Option<&str>,
        scale_inertia: bool,
        spline: &str,
        fmax: Option<&Bound<'py, PyAny>>,
        tau_max: Option<&Bound<'py, PyAny>>,
        heading: Option<&Bound<'py, PyAny>>,
        starts: Option<&Bound<'py, PyAny>>,
        door_stop: bool,
        progress: Option<&Bound<'py, PyAny>>,
        yes: bool,
        motion: Option<&Bound<'py, PyDict>>,
    ) -> PyResult<Py<PyAny>> {
        let sweep = SweepArgs::new(vary, robust, scale_inertia)?;
        let job = self.job(
            x,
            y,
            step,
            refine,
            Some(sweep),
            (spline, fmax, tau_max, heading, starts, door_stop, motion),
            yes,
        )?;
        let reporter = Reporter::new(progress, "sweep")?;
        plan::Plan::new(job)?.run_all(py, &reporter)
    }

    /// A grid (as `grid`) or, with `vary`, a sweep (as `sweep`) planned to
    /// be solved in shards of rows, on other processes or machines: a
    /// `Plan`. `plan.solve(rows)` solves the rows of one shard,
    /// `plan.merge(shards)` gives exactly what `grid` or `sweep` would
    /// (bit for bit). The plan, its shards and the result pickle.
    #[pyo3(signature = (x = None, y = None, step = None, refine = false, *, vary = None,
                        robust = None, scale_inertia = false, spline = "quintic", fmax = None,
                        tau_max = None, heading = None, starts = None, door_stop = true,
                        yes = false, **motion),
           text_signature = "(self, x=(-1.0, 0.0), y=(-1.0, 0.0), step=0.05, refine=False, *, \
                             vary=None, robust=None, scale_inertia=False, spline='quintic', \
                             fmax=None, tau_max=None, heading=None, starts=None, \
                             door_stop=True, yes=False, **motion)")]
    #[allow(clippy::too_many_arguments)]
    fn plan<'py>(
        &self,
        x: Option<&Bound<'py, PyAny>>,
        y: Option<&Bound<'py, PyAny>>,
        step: Option<&Bound<'py, PyAny>>,
        refine: bool,
        vary: Option<&Bound<'py, PyAny>>,
        robust: Option<&str>,
        scale_inertia: bool,
        spline: &str,
        fmax: Option<&Bound<'py, PyAny>>,
        tau_max: Option<&Bound<'py, PyAny>>,
        heading: Option<&Bound<'py, PyAny>>,
        starts: Option<&Bound<'py, PyAny>>,
        door_stop: bool,
        yes: bool,
        motion: Option<&Bound<'py, PyDict>>,
    ) -> PyResult<plan::Plan> {
        let sweep = match vary.filter(|v| !v.is_none()) {
            Some(v) => Some(SweepArgs::new(v, robust, scale_inertia)?),
            None if robust.is_some() || scale_inertia => {
                return Err(value_error(
                    "robust= and scale_inertia= need vary={\"section.key\": values}, a sweep",
                ))
            }
            None => None,
        };
        let job = self.job(
            x,
            y,
            step,
            refine,
            sweep,
            (spline, fmax, tau_max, heading, starts, door_stop, motion),
            yes,
        )?;
        plan::Plan::new(job)
    }

    fn __reduce__<'py>(&self, py: Python<'py>) -> PyResult<(Bound<'py, PyAny>, (String,))> {
        let restore = py.import("door_opt")?.getattr("_restore_model")?;
        let state = serde_json::to_string(&self.spec).map_err(value_error)?;
        Ok((restore, (state,)))
    }

    fn __repr__(&self) -> String {
        format!(
            "Model(origin={:?}, evaluator={:?})",
            self.source.origin,
            self.evaluator_name()
        )
    }
}

/// The keyword arguments of the limits, as the methods take them.
type LimitKw<'a, 'py> = (
    &'a str,
    Option<&'a Bound<'py, PyAny>>,
    Option<&'a Bound<'py, PyAny>>,
    Option<&'a Bound<'py, PyAny>>,
    Option<&'a Bound<'py, PyAny>>,
    bool,
    Option<&'a Bound<'py, PyDict>>,
);

impl Model {
    /// A grid or sweep job on this model, every argument checked.
    #[allow(clippy::too_many_arguments)]
    fn job(
        &self,
        x: Option<&Bound<'_, PyAny>>,
        y: Option<&Bound<'_, PyAny>>,
        step: Option<&Bound<'_, PyAny>>,
        refine: bool,
        sweep: Option<SweepArgs>,
        (spline, fmax, tau_max, heading, starts, door_stop, motion): LimitKw<'_, '_>,
        yes: bool,
    ) -> PyResult<Job> {
        let limits = LimitArgs::new(
            self.source.file.arm.n(),
            spline,
            fmax,
            tau_max,
            heading,
            starts,
            door_stop,
            motion,
        )?;
        if let Some(why) = limits.options(&self.source.file)?.conflict() {
            return Err(value_error(format!("door_stop=False: {why}")));
        }
        let step = match step.filter(|s| !s.is_none()) {
            None => 0.05,
            Some(s) => step_arg(s)?,
        };
        let job = Job {
            model: self.spec.clone(),
            limits,
            x: range_arg("x", x, (-1.0, 0.0))?,
            y: range_arg("y", y, (-1.0, 0.0))?,
            step,
            refine,
            sweep,
        };
        job.check_size(yes)?;
        Ok(job)
    }
}
