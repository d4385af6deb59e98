//! The paper's search: a coarse grid, then a fine grid around its optimum.

use crate::base::BaseSolver;
use crate::dynamics::arm::ArmModel;
use crate::dynamics::Base;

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

/// Moves of the fine window onto its own optimum at most (see
/// [`coarse_to_fine`]).
pub const FOLLOW_MOVES: usize = 4;

/// The fine grid of step `step` over ± `half_width` around `g`'s best
/// point; None when `g` has no `ok` point.
pub fn fine_around<D: ArmModel<N>, const N: usize>(
    opt: &BaseSolver<'_, D, N>,
    g: &GridResult,
    half_width: f64,
    step: f64,
    gopts: &GridOptions,
    progress: Option<Progress<'_>>,
) -> Result<Option<GridResult>, GridError> {
    g.best()
        .map(|b| solve_grid(opt, &fine_spec(b.base(), half_width, step), gopts, progress))
        .transpose()
}

/// Whether `g`'s best point lies within half a step of its window's edge,
/// where the optimum may lie outside the window.
pub fn best_on_edge(g: &GridResult) -> bool {
    let Some(b) = g.best() else { return false };
    [
        b.x - g.spec.x.0,
        g.spec.x.1 - b.x,
        b.y - g.spec.y.0,
        g.spec.y.1 - b.y,
    ]
    .iter()
    .any(|d| *d < 0.5 * g.spec.step)
}

/// The paper's search: a coarse grid, then a fine grid of step `fine_step`
/// over ± `half_width` (e.g. one coarse step) around the coarse optimum.
/// A fine optimum on the window's edge may not be the optimum, so the
/// window moves onto it (up to [`FOLLOW_MOVES`] times) until it lies
/// inside. The fine grid is None when no coarse point is `ok`.
pub fn coarse_to_fine<D: ArmModel<N>, const N: usize>(
    opt: &BaseSolver<'_, D, N>,
    coarse: &GridSpec,
    fine_step: f64,
    half_width: f64,
    gopts: &GridOptions,
    progress: Option<Progress<'_>>,
) -> Result<(GridResult, Option<GridResult>), GridError> {
    let c = solve_grid(opt, coarse, gopts, progress)?;
    let mut fine = fine_around(opt, &c, half_width, fine_step, gopts, progress)?;
    for _ in 0..FOLLOW_MOVES {
        match &fine {
            Some(g) if best_on_edge(g) => {
                fine = fine_around(opt, g, half_width, fine_step, gopts, progress)?;
            }
            _ => break,
        }
    }
    Ok((c, fine))
}
