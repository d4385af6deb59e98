//! The paper's search: a coarse grid, then a fine grid around its optimum.

use crate::base::BaseSolver;
use crate::dynamics::{Base, Dynamics};

use super::grid::{solve_grid, GridError, GridOptions, GridResult, GridSpec, Progress};

/// The fine grid around a point: [c − w, c + w]² at step δ, with the
/// window's corners on multiples of δ from the centre, rounded to 1e−12 m
/// as grid points are (so a command can name them as they print).
pub fn fine_spec(center: Base, half_width: f64, step: f64) -> GridSpec {
    let k = (half_width / step + 1e-9).floor();
    let r = |v: f64| (v * 1e12).round() / 1e12;
    GridSpec {
        x: (r(center[0] - k * step), r(center[0] + k * step)),
        y: (r(center[1] - k * step), r(center[1] + k * step)),
        step,
    }
}

/// The paper's search: a coarse grid, then a fine grid of step `fine_step`
/// over ± `half_width` (e.g. one coarse step) around the coarse optimum.
/// The fine grid is None when no coarse point is `ok`.
pub fn coarse_to_fine<D: Dynamics>(
    opt: &BaseSolver<'_, D>,
    coarse: &GridSpec,
    fine_step: f64,
    half_width: f64,
    gopts: &GridOptions,
    progress: Option<Progress<'_>>,
) -> Result<(GridResult, Option<GridResult>), GridError> {
    let c = solve_grid(opt, coarse, gopts, progress)?;
    let fine = match c.best() {
        Some(b) => Some(solve_grid(
            opt,
            &fine_spec(b.base(), half_width, fine_step),
            gopts,
            progress,
        )?),
        None => None,
    };
    Ok((c, fine))
}
