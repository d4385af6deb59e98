//! A grid or a sweep as one job, run whole (`Model.grid`, `Model.sweep`)
//! or in row shards merged later (`Model.plan`): both call the library's
//! row functions ([`solve_rows_watched`], [`sweep_rows`]) and then the same
//! [`finish`], so a merged run is the whole run bit for bit.
//!
//! What a finished run needs beyond its plain rows is the solve itself at a
//! few points: each scenario's best (to refine from) and every scenario at
//! the robust point (its motions start the robust refinement). A whole run
//! still holds them; a merged one solves their rows again, which gives the
//! same solves (a row's warm-start chain and a sweep's continuation chain
//! both stay inside the row).

use std::collections::BTreeMap;
use std::ops::Range;
use std::time::Instant;

use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyString, PyTuple};
use serde::{Deserialize, Serialize};
use serde_json::{json, Value};

use door::base::{merge_json, BaseResult, BaseSolver, Options};
use door::dynamics::arm::ArmModel;
use door::dynamics::evaluator::Evaluator;
use door::params::Source;
use door::search::{
    grid_json, solve_rows_watched, GridError, GridOptions, GridSpec, GridSummary, Watch, LARGE_GRID,
};
use door::sweep::vary::{scenarios, InertiaScale, MAX_VALUES};
use door::sweep::{
    nominal_index, refine_each, refine_robust_from, sweep_rows, Robust, RobustKind, RobustRefined,
    Scenario, ScenarioJson, SweepJson, Vary,
};

use crate::args::{number, numbers, repr};
use crate::guard::{params_error, value_error};
use crate::model::ModelSpec;
use crate::options::LimitArgs;

/// The library's messages name the CLI's flags; here they name keywords.
fn pythonic(msg: &str) -> String {
    msg.replace("--vary-scale-inertia", "scale_inertia=True")
        .replace("--vary ", "vary ")
        .replace("--robust ", "robust=")
}

/// A sweep's keys and values, and what to make of them.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SweepArgs {
    /// (key, values) in the order given; the last varies fastest.
    pub varies: Vec<(String, Vec<f64>)>,
    pub robust: Option<String>,
    pub scale_inertia: bool,
}

impl SweepArgs {
    /// `vary` as given: a dict of key → values (numbers, one number, or
    /// "MIN:MAX:STEP"), or a list of the CLI's "KEY=VALUES" strings.
    pub fn new(
        vary: &Bound<'_, PyAny>,
        robust: Option<&str>,
        scale_inertia: bool,
    ) -> PyResult<SweepArgs> {
        let mut varies = Vec::new();
        let parse = |text: String| Vary::parse(&text).map_err(|e| value_error(pythonic(&e)));
        if let Ok(d) = vary.cast::<PyDict>() {
            for (k, v) in d.iter() {
                let key: String = k.extract().map_err(|_| {
                    value_error(format!(
                        "vary: the key {} is not a string \"section.key\"",
                        repr(&k)
                    ))
                })?;
                let values = if let Ok(text) = v.cast::<PyString>() {
                    parse(format!("{key}={}", text.to_str()?))?.values
                } else if let Some(x) = number(&v) {
                    vec![x]
                } else {
                    numbers(&v).map_err(|what| {
                        value_error(format!(
                            "vary[{}]={}: need numbers, one number or \"MIN:MAX:STEP\"; got {what}",
                            repr(&k),
                            repr(&v)
                        ))
                    })?
                };
                if values.is_empty()
                    || values.len() > MAX_VALUES
                    || !values.iter().all(|x| x.is_finite())
                {
                    return Err(value_error(format!(
                        "vary[{}]={}: need 1 to {MAX_VALUES} finite numbers",
                        repr(&k),
                        repr(&v)
                    )));
                }
                varies.push((key, values));
            }
        } else if vary.is_instance_of::<PyList>() || vary.is_instance_of::<PyTuple>() {
            for item in vary.try_iter()? {
                let item = item?;
                let text: String = item.extract().map_err(|_| {
                    value_error(format!(
                        "vary: {} is not a \"KEY=VALUES\" string",
                        repr(&item)
                    ))
                })?;
                let v = parse(text)?;
                varies.push((v.key, v.values));
            }
        } else {
            return Err(value_error(format!(
                "vary={}: need a dict {{\"section.key\": values}}, e.g. \
                 {{\"door.mass\": [15, 32.1, 45]}}",
                repr(vary)
            )));
        }
        if let Some(r) = robust {
            RobustKind::parse(r).map_err(|e| value_error(pythonic(&e)))?;
        }
        let out = SweepArgs {
            varies,
            robust: robust.map(str::to_owned),
            scale_inertia,
        };
        // The key checks (varied twice, scale_inertia without door.mass).
        scenarios(&out.vary(), None).map_err(|e| value_error(pythonic(&e)))?;
        Ok(out)
    }

    fn vary(&self) -> Vec<Vary> {
        self.varies
            .iter()
            .map(|(key, values)| Vary {
                key: key.clone(),
                values: values.clone(),
            })
            .collect()
    }

    fn count(&self) -> usize {
        self.varies.iter().map(|(_, v)| v.len()).product()
    }
}

/// A grid or sweep, as plain data (what a plan pickles).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Job {
    pub model: ModelSpec,
    pub limits: LimitArgs,
    pub x: (f64, f64),
    pub y: (f64, f64),
    pub step: f64,
    pub refine: bool,
    pub sweep: Option<SweepArgs>,
}

impl Job {
    pub fn spec(&self) -> GridSpec {
        GridSpec {
            x: self.x,
            y: self.y,
            step: self.step,
        }
    }

    /// Refuses a bad grid, and more than [`LARGE_GRID`] solves without
    /// `yes`.
    pub fn check_size(&self, yes: bool) -> PyResult<()> {
        let n = self.spec().count().map_err(value_error)?;
        let count = self.sweep.as_ref().map_or(1, SweepArgs::count);
        let total = n.saturating_mul(count);
        if total > LARGE_GRID && !yes {
            let what = match count {
                1 => format!("this grid has {n} points"),
                _ => format!(
                    "this sweep solves {n} points in each of {count} scenarios ({total} solves)"
                ),
            };
            return Err(value_error(format!(
                "{what}, more than the {LARGE_GRID} allowed without yes=True; use a coarser step \
                 or a smaller region, or pass yes=True to run it anyway"
            )));
        }
        Ok(())
    }
}

/// One scenario's model, evaluator and options.
pub struct Setup {
    pub source: Source,
    pub evaluator: Evaluator,
    pub options: Options,
}

impl Setup {
    fn new(spec: &ModelSpec, source: Source, limits: &LimitArgs) -> PyResult<Setup> {
        Ok(Setup {
            evaluator: spec.evaluator_for(&source.file)?,
            options: limits.options(&source.file)?,
            source,
        })
    }

    pub fn evaluator_name(&self) -> String {
        self.evaluator.name()
    }
}

/// A job with every model loaded and checked.
pub struct Loaded {
    pub job: Job,
    pub spec: GridSpec,
    pub nx: usize,
    pub ny: usize,
    /// The model itself (a sweep's nominal params).
    pub nominal: Setup,
    pub varies: Vec<Vary>,
    /// One unnamed scenario for a grid.
    pub scenarios: Vec<Scenario>,
    pub setups: Vec<Setup>,
    pub nominal_at: Option<usize>,
    pub robust: Option<RobustKind>,
}

impl Loaded {
    pub fn new(job: Job) -> PyResult<Loaded> {
        let spec = job.spec();
        let (nx, ny) = spec.shape().map_err(value_error)?;
        let source = job.model.source_with(&[]).map_err(|e| params_error(&e))?;
        let nominal = Setup::new(&job.model, source, &job.limits)?;
        let (varies, scenarios, setups, nominal_at, robust) = match &job.sweep {
            None => {
                let only = Scenario {
                    values: Vec::new(),
                    sets: Vec::new(),
                    parent: None,
                };
                let s = Setup::new(&job.model, nominal.source.clone(), &job.limits)?;
                (Vec::new(), vec![only], vec![s], None, None)
            }
            Some(sw) => {
                let varies = sw.vary();
                let m = &nominal.source.file.mechanism;
                let scale = sw.scale_inertia.then_some(InertiaScale {
                    mass: m.door_mass,
                    inertia: m.door_inertia,
                });
                let list = scenarios(&varies, scale).map_err(|e| value_error(pythonic(&e)))?;
                let mut loaded = Vec::with_capacity(list.len());
                for s in list {
                    let src = job
                        .model
                        .source_with(&s.sets)
                        .map_err(|e| value_error(format!("vary scenario {}: {e}", s.label())))?;
                    loaded.push((s, src));
                }
                let at = nominal_index(&nominal.source, &loaded);
                let mut scen = Vec::with_capacity(loaded.len());
                let mut setups = Vec::with_capacity(loaded.len());
                for (s, src) in loaded {
                    setups.push(Setup::new(&job.model, src, &job.limits)?);
                    scen.push(s);
                }
                let robust = match &sw.robust {
                    Some(r) => Some(RobustKind::parse(r).map_err(|e| value_error(pythonic(&e)))?),
                    None => None,
                };
                (varies, scen, setups, at, robust)
            }
        };
        Ok(Loaded {
            job,
            spec,
            nx,
            ny,
            nominal,
            varies,
            scenarios,
            setups,
            nominal_at,
            robust,
        })
    }

    pub fn is_sweep(&self) -> bool {
        self.job.sweep.is_some()
    }

    /// Solves in all: points × scenarios.
    pub fn solves(&self) -> usize {
        self.nx * self.ny * self.scenarios.len()
    }
}

/// Every scenario's solver.
pub fn solvers<'a, D: ArmModel<N>, const N: usize>(
    models: &[&'a D],
    setups: &'a [Setup],
) -> Vec<BaseSolver<'a, D, N>> {
    models
        .iter()
        .zip(setups)
        .map(|(d, s)| {
            let f = &s.source.file;
            BaseSolver::new(*d, &f.mechanism, &f.task, s.options.clone())
        })
        .collect()
}

/// One scenario's rows of the grid as plain data: what a shard sends back.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Rows {
    /// Every point's JSON, as `door-opt grid --json` prints it.
    pub points: Vec<Value>,
    /// J where the point is "ok".
    pub cost: Vec<Option<f64>>,
    pub status: Vec<String>,
    /// With geometry: the least clearance over the swing [m] (negative:
    /// how deep a colliding base overlaps).
    #[serde(default)]
    pub clearance: Vec<Option<f64>>,
    pub summary: GridSummary,
    pub continued: bool,
    pub elapsed_s: f64,
}

impl Rows {
    /// Adds point `index` of the whole grid; true when it is the new best.
    fn add(&mut self, index: usize, p: &BaseResult) -> bool {
        self.points.push(p.point_json());
        self.cost.push(p.cost.filter(|_| p.status.is_ok()));
        self.status.push(p.status.label().to_owned());
        let depth = match &p.status {
            door::base::PointStatus::Collides { depth, .. } => Some(-depth),
            _ => None,
        };
        self.clearance.push(p.clearance.map(|c| c.value).or(depth));
        self.summary.add(index, p)
    }

    /// These rows followed by `later`'s.
    pub fn append(&mut self, later: Rows) {
        self.points.extend(later.points);
        self.cost.extend(later.cost);
        self.status.extend(later.status);
        self.clearance.extend(later.clearance);
        self.summary.merge(&later.summary);
        self.continued = later.continued;
        self.elapsed_s += later.elapsed_s;
    }
}

/// The solves a whole run still holds.
pub enum Memory {
    /// A merged run: none.
    Nothing,
    /// A grid: its best point.
    Best(Option<Box<BaseResult>>),
    /// A sweep: every scenario's points.
    All(Vec<Vec<BaseResult>>),
}

/// The rows `rows` of every scenario; with `keep`, the solves a finished
/// run needs too.
pub fn solve_rows_of<D: ArmModel<N>, const N: usize>(
    l: &Loaded,
    solvers: &[BaseSolver<'_, D, N>],
    rows: Range<usize>,
    watch: Watch<'_>,
    keep: bool,
) -> Result<(Vec<Rows>, Memory), GridError> {
    let nx = l.nx;
    if !l.is_sweep() {
        let start = Instant::now();
        let mut r = Rows::default();
        let mut best = None;
        solve_rows_watched(
            &solvers[0],
            &l.spec,
            rows,
            &GridOptions::default(),
            watch,
            |j, row| {
                for (i, p) in row.iter().enumerate() {
                    if r.add(j * nx + i, p) && keep {
                        best = Some(Box::new(p.clone()));
                    }
                }
            },
        )?;
        r.elapsed_s = start.elapsed().as_secs_f64();
        return Ok((vec![r], Memory::Best(best)));
    }
    let first = rows.start * nx;
    let out = sweep_rows(solvers, &l.scenarios, &l.spec, rows, None, watch)?;
    let mut all = Vec::with_capacity(out.len());
    let mut plain = Vec::with_capacity(out.len());
    for s in out {
        let s = s.expect("every scenario is solved");
        let mut r = Rows {
            continued: s.continued,
            elapsed_s: s.elapsed_s,
            ..Rows::default()
        };
        for (k, p) in s.points.iter().enumerate() {
            r.add(first + k, p);
        }
        plain.push(r);
        if keep {
            all.push(s.points);
        }
    }
    let memory = if keep {
        Memory::All(all)
    } else {
        Memory::Nothing
    };
    Ok((plain, memory))
}

/// The solves at `wanted` (scenario, point index), from `memory` where it
/// holds them, else by solving their rows again.
fn lookup<D: ArmModel<N>, const N: usize>(
    l: &Loaded,
    solvers: &[BaseSolver<'_, D, N>],
    memory: &Memory,
    wanted: &[(usize, usize)],
    watch: Watch<'_>,
) -> Result<BTreeMap<(usize, usize), BaseResult>, GridError> {
    let mut found = BTreeMap::new();
    let mut by_row: BTreeMap<usize, Vec<(usize, usize)>> = BTreeMap::new();
    for &(s, k) in wanted {
        let held = match memory {
            Memory::Best(Some(b)) if !l.is_sweep() && s == 0 => {
                (b.base() == l.spec.point(k % l.nx, k / l.nx)).then(|| (**b).clone())
            }
            Memory::All(all) => Some(all[s][k].clone()),
            _ => None,
        };
        match held {
            Some(p) => {
                found.insert((s, k), p);
            }
            None => by_row.entry(k / l.nx).or_default().push((s, k)),
        }
    }
    for (j, list) in by_row {
        if !l.is_sweep() {
            solve_rows_watched(
                &solvers[0],
                &l.spec,
                j..j + 1,
                &GridOptions::default(),
                watch,
                |_, row| {
                    for &(s, k) in &list {
                        found.insert((s, k), row[k % l.nx].clone());
                    }
                },
            )?;
            continue;
        }
        let mut want = vec![false; solvers.len()];
        for &(s, _) in &list {
            want[s] = true;
        }
        let out = sweep_rows(solvers, &l.scenarios, &l.spec, j..j + 1, Some(&want), watch)?;
        for &(s, k) in &list {
            let row = out[s].as_ref().expect("a wanted scenario is solved");
            found.insert((s, k), row.points[k % l.nx].clone());
        }
    }
    Ok(found)
}

/// A finished grid or sweep: its rows, and the object its CLI command
/// prints.
pub struct Finished {
    pub rows: Vec<Rows>,
    pub json: Value,
    pub elapsed_s: f64,
}

/// Refines and scores the run whose rows (all of them, in order) are
/// `rows`, as the CLI does after its grid; `spent` is the time its rows
/// took.
pub fn finish<D: ArmModel<N>, const N: usize>(
    l: &Loaded,
    solvers: &[BaseSolver<'_, D, N>],
    rows: Vec<Rows>,
    memory: &Memory,
    watch: Watch<'_>,
    spent: f64,
) -> Result<Finished, GridError> {
    let start = Instant::now();
    let (nx, n) = (l.nx, l.nx * l.ny);
    let bests: Vec<Option<usize>> = rows
        .iter()
        .map(|r| r.summary.best.map(|b| b.index))
        .collect();
    let robust = l.robust.map(|kind| {
        let bases: Vec<_> = (0..n).map(|k| l.spec.point(k % nx, k / nx)).collect();
        let costs: Vec<Vec<Option<f64>>> = rows.iter().map(|r| r.cost.clone()).collect();
        let optima = rows
            .iter()
            .map(|r| r.summary.best.map(|b| b.cost))
            .collect();
        Robust::from_costs(kind, &bases, &costs, optima)
    });
    let robust_at = robust
        .as_ref()
        .and_then(|r| r.best)
        .filter(|_| l.job.refine);
    let mut wanted: Vec<(usize, usize)> = Vec::new();
    if l.job.refine {
        wanted.extend(
            bests
                .iter()
                .enumerate()
                .filter_map(|(s, b)| b.map(|k| (s, k))),
        );
    }
    if let Some(k) = robust_at {
        wanted.extend((0..solvers.len()).map(|s| (s, k)));
    }
    let solved = lookup(l, solvers, memory, &wanted, watch)?;
    let at_best: Vec<Option<&BaseResult>> = bests
        .iter()
        .enumerate()
        .map(|(s, b)| b.filter(|_| l.job.refine).map(|k| &solved[&(s, k)]))
        .collect();
    let refined = refine_each(solvers, &at_best);
    let robust_refined: Option<RobustRefined> = match (&robust, robust_at) {
        (Some(r), Some(k)) => {
            let at: Vec<&BaseResult> = (0..solvers.len()).map(|s| &solved[&(s, k)]).collect();
            refine_robust_from(solvers, r, &refined, &at, l.spec.step)
        }
        _ => None,
    };
    let elapsed_s = spent + start.elapsed().as_secs_f64();
    let json = match &l.job.sweep {
        None => {
            let r = &rows[0];
            let mut v = json!({"points": r.points});
            merge_json(
                &mut v,
                l.nominal
                    .options
                    .run_json(&l.nominal.source, &l.nominal.evaluator_name()),
            );
            merge_json(
                &mut v,
                grid_json(
                    &r.summary,
                    refined[0].as_ref(),
                    &l.spec,
                    solvers[0].min_fmax(),
                    elapsed_s,
                ),
            );
            v
        }
        Some(_) => SweepJson {
            run: l
                .nominal
                .options
                .run_json(&l.nominal.source, &l.nominal.evaluator_name()),
            varies: &l.varies,
            spec: l.spec,
            n,
            scenarios: rows
                .iter()
                .enumerate()
                .map(|(s, r)| ScenarioJson {
                    scenario: &l.scenarios[s],
                    origin: &l.setups[s].source.origin,
                    evaluator: l.setups[s].evaluator_name(),
                    resolved: l.setups[s].options.resolved_table(&l.setups[s].source),
                    summary: &r.summary,
                    refined: refined[s].as_ref(),
                    singular_location: solvers[s].reachability().singular_location(),
                    continued: r.continued,
                    elapsed_s: r.elapsed_s,
                    points: Some(&r.points),
                })
                .collect(),
            robust: robust.as_ref(),
            nominal_at: l.nominal_at,
            robust_refined: robust_refined.as_ref(),
            points: true,
            elapsed_s,
        }
        .to_json(),
    };
    Ok(Finished {
        rows,
        json,
        elapsed_s,
    })
}
