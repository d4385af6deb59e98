//! `door_opt`: the `door` crate for Python. The generated evaluators run
//! over numpy arrays (batched lanes, without the GIL, in parallel for large
//! arrays), and the optimiser, the grid and the sweeps are one call each,
//! with the CLI's checks, messages and JSON; grids and sweeps also split
//! into row shards for other processes or machines.
//!
//! The pipeline, one module per step: [`model`] (a params file or mapping
//! → mechanism, task and evaluator) → [`arrays`] (the evaluators over
//! arrays) · [`args`] and [`options`] (Python arguments → solver options)
//! → [`optimize`] (one base) · [`job`] (a grid or a sweep: its rows, then
//! its refinement and JSON) → [`plan`] (whole or in shards) → [`grid`]
//! (the results). [`run`] lets Python interrupt and watch a long call;
//! [`guard`] turns every failure into a Python exception.

mod args;
mod arrays;
mod grid;
mod guard;
mod job;
mod model;
mod optimize;
mod options;
mod params_dict;
mod plan;
mod run;

use pyo3::prelude::*;

#[pymodule]
fn door_opt(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<model::Model>()?;
    m.add_class::<optimize::OptimizeResult>()?;
    m.add_class::<grid::GridResult>()?;
    m.add_class::<grid::SweepResult>()?;
    m.add_class::<plan::Plan>()?;
    m.add_class::<plan::Shard>()?;
    // What pickle calls to rebuild each object.
    m.add_function(wrap_pyfunction!(model::_restore_model, m)?)?;
    m.add_function(wrap_pyfunction!(grid::_restore_grid, m)?)?;
    m.add_function(wrap_pyfunction!(grid::_restore_sweep, m)?)?;
    m.add_function(wrap_pyfunction!(plan::_restore_plan, m)?)?;
    m.add_function(wrap_pyfunction!(plan::_restore_shard, m)?)?;
    m.add("LANES", door::dynamics::LANES)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
