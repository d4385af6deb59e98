//! Sweeps over params keys and robust placement: every scenario of the
//! `--vary` options ([`vary`]) solved on one grid by continuation ([`run`]),
//! and the one base for all of them ([`robust`], [`refine`]).

pub mod figures;
pub mod refine;
pub mod robust;
pub mod run;
pub mod vary;

pub use refine::{refine_robust, RobustRefined};
pub use robust::{Robust, RobustKind, RobustPoint};
pub use run::{load_scenarios, nominal_index, scenario_solvers, sweep_grid, ScenarioGrid};
pub use vary::{Scenario, Vary};
