//! Loading every scenario's model and solving the same grid for each, by
//! continuation: a scenario starts each base's solve from its parent
//! scenario's solution there (and from its left neighbour's).

use std::ops::Range;
use std::path::Path;
use std::time::Instant;

use door_params::{Set, Source};

use crate::base::{BaseResult, BaseSolver, Options};
use crate::dynamics::arm::ArmModel;
use crate::dynamics::Base;
use crate::search::grid::{best_index, Progress};
use crate::search::{solve_row_range, GridError, GridResult, GridSpec, Watch};

use super::vary::{scenarios, InertiaScale, Scenario, Vary};

/// Loads the params (`path` with `sets` over it), then every scenario's
/// model, each checked like the file. No solve runs before all load.
pub fn load_scenarios(
    path: Option<&Path>,
    sets: &[Set],
    varies: &[Vary],
    scale_inertia: bool,
) -> Result<(Source, Vec<(Scenario, Source)>), String> {
    let nominal = Source::load_with(path, sets).map_err(|e| e.to_string())?;
    let scale = scale_inertia.then_some(InertiaScale {
        mass: nominal.file.mechanism.door_mass,
        inertia: nominal.file.mechanism.door_inertia,
    });
    let list = scenarios(varies, scale)?;
    let loaded = list
        .into_iter()
        .map(|s| {
            let all: Vec<Set> = sets.iter().cloned().chain(s.sets.iter().cloned()).collect();
            match Source::load_with(path, &all) {
                Ok(src) => Ok((s, src)),
                Err(e) => Err(format!("--vary scenario {}: {e}", s.label())),
            }
        })
        .collect::<Result<Vec<_>, String>>()?;
    Ok((nominal, loaded))
}

/// The index of the scenario whose varied values are the nominal file's,
/// if the sweep holds it.
pub fn nominal_index(nominal: &Source, loaded: &[(Scenario, Source)]) -> Option<usize> {
    loaded.iter().position(|(_, src)| {
        src.file.mechanism == nominal.file.mechanism && src.file.task == nominal.file.task
    })
}

/// One scenario's grid.
#[derive(Clone, Debug, serde::Serialize)]
pub struct ScenarioGrid {
    pub grid: GridResult,
    /// The singular location S of this scenario's arm and task.
    pub singular_location: Option<Base>,
    /// Whether it was continued from its parent scenario.
    pub continued: bool,
    pub elapsed_s: f64,
}

impl AsRef<GridResult> for ScenarioGrid {
    fn as_ref(&self) -> &GridResult {
        &self.grid
    }
}

/// Every scenario's solver with `opts`, `models[k]` being the model of
/// `loaded[k]`.
pub fn scenario_solvers<'a, D: ArmModel<N>, const N: usize>(
    models: &'a [D],
    loaded: &[(Scenario, Source)],
    opts: Options,
) -> Vec<BaseSolver<'a, D, N>> {
    models
        .iter()
        .zip(loaded)
        .map(|(d, (_, s))| BaseSolver::new(d, &s.file.mechanism, &s.file.task, opts.clone()))
        .collect()
}

/// The scenario each continues from: its parent, where both have the same
/// task (the motion coordinates match).
fn continued_from<D: ArmModel<N>, const N: usize>(
    solvers: &[BaseSolver<'_, D, N>],
    scenarios: &[Scenario],
) -> Vec<Option<usize>> {
    solvers
        .iter()
        .zip(scenarios)
        .map(|(opt, s)| s.parent.filter(|&p| solvers[p].task() == opt.task()))
        .collect()
}

/// Solves `spec` for every scenario, `solvers[k]` being scenario k's, in
/// order (a parent always comes first); a scenario continues from its
/// parent where both have the same task (the motion coordinates match).
pub fn sweep_grid<D: ArmModel<N>, const N: usize>(
    solvers: &[BaseSolver<'_, D, N>],
    scenarios: &[Scenario],
    spec: &GridSpec,
    progress: Option<Progress<'_>>,
) -> Result<Vec<ScenarioGrid>, GridError> {
    let (grids, _) = sweep_grid_watched(solvers, scenarios, spec, Watch::ticking(progress))?;
    Ok(grids)
}

/// [`sweep_grid`] watched by `watch`: once it is stopped, the scenarios
/// solved before (a prefix, in order) and `true`.
pub fn sweep_grid_watched<D: ArmModel<N>, const N: usize>(
    solvers: &[BaseSolver<'_, D, N>],
    scenarios: &[Scenario],
    spec: &GridSpec,
    watch: Watch<'_>,
) -> Result<(Vec<ScenarioGrid>, bool), GridError> {
    let (_, ny) = spec.shape()?;
    let (rows, stopped) = sweep_rows_until(solvers, scenarios, spec, 0..ny, None, watch)?;
    let grids = rows
        .into_iter()
        .zip(solvers)
        .map_while(|(r, opt)| {
            let r = r?;
            let best = best_index(&r.points);
            Some(ScenarioGrid {
                grid: GridResult {
                    spec: *spec,
                    points: r.points,
                    best,
                },
                singular_location: opt.reachability().singular_location(),
                continued: r.continued,
                elapsed_s: r.elapsed_s,
            })
        })
        .collect();
    Ok((grids, stopped))
}

/// Rows of one scenario's grid ([`sweep_rows`]).
#[derive(Clone, Debug)]
pub struct ScenarioRows {
    /// The points of the rows, row by row.
    pub points: Vec<BaseResult>,
    /// Whether they were continued from the parent scenario's.
    pub continued: bool,
    pub elapsed_s: f64,
}

/// The rows `rows` of `spec` for every scenario (as [`sweep_grid`] solves
/// them, so a sweep split by rows into shards gives exactly the whole
/// sweep's points), or only for those with `want[k]` and the scenarios
/// they continue from (None for the others). The continuation runs from a
/// parent's point to the same point of its child, so it stays inside
/// the rows.
pub fn sweep_rows<D: ArmModel<N>, const N: usize>(
    solvers: &[BaseSolver<'_, D, N>],
    scenarios: &[Scenario],
    spec: &GridSpec,
    rows: Range<usize>,
    want: Option<&[bool]>,
    watch: Watch<'_>,
) -> Result<Vec<Option<ScenarioRows>>, GridError> {
    match sweep_rows_until(solvers, scenarios, spec, rows, want, watch)? {
        (_, true) => Err(GridError::Interrupted),
        (out, false) => Ok(out),
    }
}

/// [`sweep_rows`], keeping the scenarios solved before a stop: those
/// (None from the first unsolved one on) and whether it stopped.
fn sweep_rows_until<D: ArmModel<N>, const N: usize>(
    solvers: &[BaseSolver<'_, D, N>],
    scenarios: &[Scenario],
    spec: &GridSpec,
    rows: Range<usize>,
    want: Option<&[bool]>,
    watch: Watch<'_>,
) -> Result<(Vec<Option<ScenarioRows>>, bool), GridError> {
    let from = continued_from(solvers, scenarios);
    let mut need: Vec<bool> = match want {
        Some(w) => w.to_vec(),
        None => vec![true; solvers.len()],
    };
    // Parents come first, so one pass from the end marks every ancestor.
    for k in (0..need.len()).rev() {
        if let (true, Some(p)) = (need[k], from[k]) {
            need[p] = true;
        }
    }
    let mut out: Vec<Option<ScenarioRows>> = Vec::with_capacity(solvers.len());
    for (k, opt) in solvers.iter().enumerate() {
        if !need[k] {
            out.push(None);
            continue;
        }
        let start = Instant::now();
        let parent = from[k].map(|p| {
            out[p]
                .as_ref()
                .expect("a parent is solved before its child")
                .points
                .as_slice()
        });
        let points = match solve_row_range(opt, spec, rows.clone(), parent, watch) {
            Err(GridError::Interrupted) => {
                out.resize_with(solvers.len(), || None);
                return Ok((out, true));
            }
            solved => solved?,
        };
        out.push(Some(ScenarioRows {
            points,
            continued: parent.is_some(),
            elapsed_s: start.elapsed().as_secs_f64(),
        }));
    }
    Ok((out, false))
}
