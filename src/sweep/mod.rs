//! Sweeps over params keys and robust placement: every scenario of the
//! `--vary` options ([`vary`]) solved on one grid by continuation ([`run`]),
//! and the one base for all of them ([`robust`], [`refine`]); the result as
//! JSON ([`json`]).

pub mod figures;
pub mod json;
pub mod refine;
pub mod robust;
pub mod run;
pub mod vary;

pub use json::{ScenarioJson, SweepJson};
pub use refine::{
    optimize_continued, refine_each, refine_robust, refine_robust_from, refine_robust_sweep,
    RobustRefined,
};
pub use robust::{Robust, RobustKind, RobustPoint};
pub use run::{
    load_scenarios, nominal_index, scenario_solvers, sweep_grid, sweep_grid_watched, sweep_rows,
    ScenarioGrid, ScenarioRows,
};
pub use vary::{Scenario, Vary};
