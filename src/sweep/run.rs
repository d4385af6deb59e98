//! Loading every scenario's model and solving the same grid for each, by
//! continuation: a scenario starts each base's solve from its parent
//! scenario's solution there (and from its left neighbour's).

use std::path::Path;
use std::time::Instant;

use door_params::{Set, Source};

use crate::base::{BaseSolver, Options};
use crate::dynamics::{Base, Dynamics};
use crate::search::grid::Progress;
use crate::search::{
    solve_grid, solve_grid_continued, GridError, GridOptions, GridResult, GridSpec,
};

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
pub fn scenario_solvers<'a, D: Dynamics>(
    models: &'a [D],
    loaded: &[(Scenario, Source)],
    opts: Options,
) -> Vec<BaseSolver<'a, D>> {
    models
        .iter()
        .zip(loaded)
        .map(|(d, (_, s))| BaseSolver::new(d, &s.file.mechanism, &s.file.task, opts))
        .collect()
}

/// Solves `spec` for every scenario, `solvers[k]` being scenario k's, in
/// order (a parent always comes first); a scenario continues from its
/// parent where both have the same task (the motion coordinates match).
pub fn sweep_grid<D: Dynamics>(
    solvers: &[BaseSolver<'_, D>],
    scenarios: &[Scenario],
    spec: &GridSpec,
    progress: Option<Progress<'_>>,
) -> Result<Vec<ScenarioGrid>, GridError> {
    let mut out: Vec<ScenarioGrid> = Vec::with_capacity(scenarios.len());
    for (opt, s) in solvers.iter().zip(scenarios) {
        let start = Instant::now();
        let parent = s
            .parent
            .filter(|&p| solvers[p].task() == opt.task())
            .map(|p| &out[p].grid);
        let grid = match parent {
            None => solve_grid(opt, spec, &GridOptions::default(), progress)?,
            Some(par) => solve_grid_continued(opt, spec, par, progress)?,
        };
        out.push(ScenarioGrid {
            grid,
            singular_location: opt.reachability().singular_location(),
            continued: parent.is_some(),
            elapsed_s: start.elapsed().as_secs_f64(),
        });
    }
    Ok(out)
}
