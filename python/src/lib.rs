//! `door_opt`: the `door` crate for Python. The generated evaluators run
//! over numpy arrays (batched lanes, without the GIL, in parallel for large
//! arrays), and the optimiser and the grid are one call each, with the
//! CLI's checks, messages and JSON.
//!
//! The pipeline, one module per step: [`model`] (a params file or mapping
//! → mechanism, task and evaluator) → [`arrays`] (the evaluators over
//! arrays) · [`options`] (keyword limits → solver options) → [`optimize`]
//! (one base) · [`grid`] (the base grid). [`guard`] turns every failure
//! into a Python exception.

mod arrays;
mod grid;
mod guard;
mod model;
mod optimize;
mod options;
mod params_dict;

use pyo3::prelude::*;

#[pymodule]
fn door_opt(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<model::Model>()?;
    m.add_class::<optimize::OptimizeResult>()?;
    m.add_class::<grid::GridResult>()?;
    m.add("LANES", door::dynamics::LANES)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
