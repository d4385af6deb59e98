//! Optimal base placement and door motion for a two-link arm opening a door.

pub mod atomic;
pub mod cost;
pub mod degenerate;
pub mod dynamics;
pub mod energy;
pub mod feasible;
pub mod figures;
pub mod force_limit;
pub mod generated_model;
pub mod grid;
pub mod handwritten;
pub mod history;
pub mod model;
pub mod optimizer;
pub mod quadrature;
pub mod reach;
pub mod refine;
pub mod reproduce;
pub mod singular_limit;
pub mod singular_report;
pub mod solver;
pub mod spline;
pub mod status;
