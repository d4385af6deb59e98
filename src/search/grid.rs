//! Grid search over base locations (Sec. IV-B), in parallel with rayon.
//!
//! Points are x_min + iΔ (by index, so no drift); the far end is included
//! when it lands on the grid to within 1e−9 Δ. Rows run in parallel; along
//! a row each solve is warm-started from its neighbour, so results do not
//! depend on the number of threads, and any range of rows solved on its
//! own ([`solve_row_range`], a shard on another machine) gives exactly
//! those rows of the whole grid.

use std::ops::Range;
use std::sync::atomic::{AtomicBool, Ordering};

use rayon::prelude::*;

use crate::base::{BaseResult, BaseSolver};
use crate::dynamics::arm::ArmModel;
use crate::dynamics::Base;
use crate::text::num;

use super::in_order::solve_in_order;

/// A rectangular grid [x_min, x_max] × [y_min, y_max] with step Δ.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct GridSpec {
    pub x: (f64, f64),
    pub y: (f64, f64),
    pub step: f64,
}

/// The finest grid step [m]: grid coordinates are rounded to 1e−12 m.
pub const MIN_STEP: f64 = 1e-9;
/// The most points along one axis: a row is solved, and held, at once.
pub const MAX_AXIS_POINTS: usize = 100_000;
/// Grids with more points than this are refused unless asked for
/// (`--yes`, `yes=True`): every front end holds or prints every point.
pub const LARGE_GRID: usize = 1_000_000;

/// Why a grid cannot be built.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum GridError {
    #[error("the grid step must be a positive finite number of metres, got {}", num(*.0))]
    Step(f64),
    #[error(
        "the grid step {} m is below {MIN_STEP:e} m, finer than grid coordinates are kept",
        num(*.0)
    )]
    StepTooFine(f64),
    #[error(
        "the {axis} range {}:{} is empty or not finite (need min ≤ max)",
        num(*lo),
        num(*hi)
    )]
    Range { axis: char, lo: f64, hi: f64 },
    #[error(
        "the grid step {} m is larger than the {axis} range {}:{} ({} m wide): \
         the grid would hold only {axis} = {}",
        num(*step), num(*lo), num(*hi), num(*width), num(*lo)
    )]
    StepExceedsRange {
        axis: char,
        lo: f64,
        hi: f64,
        width: f64,
        step: f64,
    },
    #[error(
        "the {axis} range {}:{} at step {} m has {points:.3e} points, more than \
         {MAX_AXIS_POINTS} along one axis: use a larger --step or a smaller range",
        num(*lo), num(*hi), num(*step)
    )]
    TooManyAlongAxis {
        axis: char,
        lo: f64,
        hi: f64,
        step: f64,
        points: f64,
    },
    #[error("rows {start}..{end} are not a range of the grid's {rows} rows (0..{rows})")]
    Rows {
        start: usize,
        end: usize,
        rows: usize,
    },
    /// [`Watch::stop`] was set: the run ended early and its rows are not kept.
    #[error("interrupted")]
    Interrupted,
}

impl GridSpec {
    /// Points along one axis, counted in f64 so that no step overflows.
    fn axis_count(lo: f64, hi: f64, step: f64) -> f64 {
        ((hi - lo) / step + 1e-9).floor() + 1.0
    }

    /// Checks the spec; returns (columns, rows). Counts before anything is
    /// allocated, so an absurd step is refused, not attempted.
    pub fn shape(&self) -> Result<(usize, usize), GridError> {
        let step = self.step;
        if !(step.is_finite() && step > 0.0) {
            return Err(GridError::Step(step));
        }
        if step < MIN_STEP {
            return Err(GridError::StepTooFine(step));
        }
        let mut shape = [0usize; 2];
        for (slot, (axis, (lo, hi))) in shape.iter_mut().zip([('x', self.x), ('y', self.y)]) {
            if !(lo.is_finite() && hi.is_finite() && lo <= hi) {
                return Err(GridError::Range { axis, lo, hi });
            }
            let width = hi - lo;
            if width > 0.0 && step > width * (1.0 + 1e-9) {
                return Err(GridError::StepExceedsRange {
                    axis,
                    lo,
                    hi,
                    width,
                    step,
                });
            }
            let points = Self::axis_count(lo, hi, step);
            // Also refuses a NaN count.
            if points.is_nan() || points > MAX_AXIS_POINTS as f64 {
                return Err(GridError::TooManyAlongAxis {
                    axis,
                    lo,
                    hi,
                    step,
                    points,
                });
            }
            *slot = points as usize;
        }
        Ok((shape[0], shape[1]))
    }

    /// The number of points (at most `MAX_AXIS_POINTS`², no overflow).
    pub fn count(&self) -> Result<usize, GridError> {
        self.shape().map(|(a, b)| a * b)
    }

    /// Point (i, j) = (x_min + iΔ, y_min + jΔ), rounded to 1e−12 m so that
    /// reports read −0.1, not −0.09999999999999998.
    pub fn point(&self, i: usize, j: usize) -> Base {
        let at = |lo: f64, k: usize| ((lo + k as f64 * self.step) * 1e12).round() / 1e12;
        [at(self.x.0, i), at(self.y.0, j)]
    }

    /// All points, row by row (y outer, x inner). Allocates them all: the
    /// CLI counts and streams instead ([`solve_rows`]).
    pub fn points(&self) -> Result<Vec<Base>, GridError> {
        let (nx, ny) = self.shape()?;
        Ok((0..ny)
            .flat_map(|j| (0..nx).map(move |i| self.point(i, j)))
            .collect())
    }
}

/// All points of a grid and the best one.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct GridResult {
    pub spec: GridSpec,
    /// Row by row, as [`GridSpec::points`].
    pub points: Vec<BaseResult>,
    /// Index of the lowest cost among `ok` points (never a singular,
    /// unreachable or failed one), if any.
    pub best: Option<usize>,
}

impl AsRef<GridResult> for GridResult {
    fn as_ref(&self) -> &GridResult {
        self
    }
}

impl GridResult {
    pub fn best(&self) -> Option<&BaseResult> {
        self.best.map(|i| &self.points[i])
    }

    /// With torque limits: the least torque scale s and its point.
    pub fn least_torque(&self) -> Option<(f64, &BaseResult)> {
        self.points
            .iter()
            .filter_map(|p| p.torque.map(|t| (t.scale, p)))
            .filter(|(s, _)| s.is_finite())
            .min_by(|a, b| a.0.total_cmp(&b.0))
    }

    /// Points with this status label.
    pub fn count(&self, label: &str) -> usize {
        self.points
            .iter()
            .filter(|p| p.status.label() == label)
            .count()
    }
}

/// Solver-side grid options.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GridOptions {
    /// Warm-start each solve from its left neighbour's solution (used only
    /// where that start is cheaper than the single cubic).
    pub warm_start: bool,
}

impl Default for GridOptions {
    fn default() -> Self {
        GridOptions { warm_start: true }
    }
}

/// A progress callback: called once per finished point, from any thread.
pub type Progress<'p> = &'p (dyn Fn() + Sync);

/// A long grid watched from outside: `tick` after every solved point
/// (from any thread), and `stop`, read before every solve: once it is set
/// no new solve starts, and the run ends with [`GridError::Interrupted`]
/// (a front end's Ctrl-C; a solve already running finishes first).
#[derive(Clone, Copy, Default)]
pub struct Watch<'a> {
    pub tick: Option<Progress<'a>>,
    pub stop: Option<&'a AtomicBool>,
}

impl<'a> Watch<'a> {
    /// Progress only, never stopped.
    pub fn ticking(tick: Option<Progress<'a>>) -> Watch<'a> {
        Watch { tick, stop: None }
    }

    fn stopped(&self) -> bool {
        self.stop.is_some_and(|s| s.load(Ordering::Relaxed))
    }

    fn tick(&self) {
        if let Some(t) = self.tick {
            t();
        }
    }
}

/// A solved point's motion (`report.x`), to warm-start another solve.
fn solution(p: &BaseResult) -> Option<&[f64]> {
    match p.status.is_ok() {
        true => p.report.as_ref().map(|rep| rep.coords.as_slice()),
        false => None,
    }
}

/// A solved point's motion Φ, to start a solve in another scenario.
fn motion(p: &BaseResult) -> Option<&[f64]> {
    match p.status.is_ok() {
        true => p.report.as_ref().map(|rep| rep.phi.as_slice()),
        false => None,
    }
}

/// Row `j` of the grid, each solve warm-started from its left neighbour
/// (and, in a sweep, continued from the same point of `parent`, this row
/// of a neighbouring scenario's grid). Every grid, row range and shard
/// solves its rows here, so they cannot drift apart. None once stopped.
fn solve_row<D: ArmModel<N>, const N: usize>(
    opt: &BaseSolver<'_, D, N>,
    spec: &GridSpec,
    gopts: &GridOptions,
    watch: Watch<'_>,
    j: usize,
    nx: usize,
    parent: Option<&[BaseResult]>,
) -> Option<Vec<BaseResult>> {
    let mut row: Vec<BaseResult> = Vec::with_capacity(nx);
    for i in 0..nx {
        if watch.stopped() {
            return None;
        }
        let left = row.last().filter(|_| gopts.warm_start).and_then(solution);
        let r = match parent {
            None => opt.solve_at(spec.point(i, j), left),
            Some(par) => opt.solve_at_continued(spec.point(i, j), motion(&par[i]), row.last()),
        };
        watch.tick();
        row.push(r);
    }
    Some(row)
}

/// Checks that `rows` is a range of the grid's rows; returns (nx, ny).
fn check_rows(spec: &GridSpec, rows: &Range<usize>) -> Result<(usize, usize), GridError> {
    let (nx, ny) = spec.shape()?;
    if rows.start > rows.end || rows.end > ny {
        return Err(GridError::Rows {
            start: rows.start,
            end: rows.end,
            rows: ny,
        });
    }
    Ok((nx, ny))
}

/// Solves the grid's rows in parallel and hands each row to
/// `on_row(j, row)` in order as soon as it and the rows before it are
/// done, with at most a few rows per thread held, so memory holds those
/// whatever the grid's size. Results do not depend on the scheduling.
pub fn solve_rows<D: ArmModel<N>, const N: usize>(
    opt: &BaseSolver<'_, D, N>,
    spec: &GridSpec,
    gopts: &GridOptions,
    progress: Option<Progress<'_>>,
    on_row: impl FnMut(usize, Vec<BaseResult>),
) -> Result<(), GridError> {
    let (_, ny) = spec.shape()?;
    solve_rows_watched(opt, spec, 0..ny, gopts, Watch::ticking(progress), on_row)
}

/// [`solve_rows`] for the rows `rows` of the grid only (a shard: exactly
/// those rows of the whole grid), watched by `watch`. Once stopped, the
/// rows finished before the first unfinished one have been handed over and
/// the run ends with [`GridError::Interrupted`].
pub fn solve_rows_watched<D: ArmModel<N>, const N: usize>(
    opt: &BaseSolver<'_, D, N>,
    spec: &GridSpec,
    rows: Range<usize>,
    gopts: &GridOptions,
    watch: Watch<'_>,
    mut on_row: impl FnMut(usize, Vec<BaseResult>),
) -> Result<(), GridError> {
    let (nx, _) = check_rows(spec, &rows)?;
    let chunk = 4 * rayon::current_num_threads().max(1);
    let solve = |j| solve_row(opt, spec, gopts, watch, j, nx, None);
    if rayon::current_thread_index().is_none() {
        return match solve_in_order(rows, chunk, watch.stop, solve, on_row) {
            true => Ok(()),
            false => Err(GridError::Interrupted),
        };
    }
    // On one of rayon's workers (a grid inside `reproduce`'s joins), which
    // must not block waiting for the others: chunks of rows, each chunk in
    // parallel and handed over when all of it is done.
    for start in rows.clone().step_by(chunk) {
        let solved: Vec<Option<Vec<BaseResult>>> = (start..(start + chunk).min(rows.end))
            .into_par_iter()
            .map(solve)
            .collect();
        for (k, row) in solved.into_iter().enumerate() {
            on_row(start + k, row.ok_or(GridError::Interrupted)?);
        }
    }
    Ok(())
}

/// The rows `rows` of the grid, all in parallel, row by row; with
/// `parent` (the same rows of a neighbouring scenario's grid, row by row)
/// each solve is continued from the parent's point (see
/// [`BaseSolver::solve_at_continued`]).
pub fn solve_row_range<D: ArmModel<N>, const N: usize>(
    opt: &BaseSolver<'_, D, N>,
    spec: &GridSpec,
    rows: Range<usize>,
    parent: Option<&[BaseResult]>,
    watch: Watch<'_>,
) -> Result<Vec<BaseResult>, GridError> {
    let (nx, _) = check_rows(spec, &rows)?;
    if let Some(par) = parent {
        assert_eq!(
            par.len(),
            rows.len() * nx,
            "a continuation needs the same rows"
        );
    }
    let gopts = GridOptions::default();
    let first = rows.start;
    let solved: Option<Vec<Vec<BaseResult>>> = rows
        .into_par_iter()
        .map(|j| {
            let par = parent.map(|p| &p[(j - first) * nx..(j - first + 1) * nx]);
            solve_row(opt, spec, &gopts, watch, j, nx, par)
        })
        .collect();
    Ok(solved
        .ok_or(GridError::Interrupted)?
        .into_iter()
        .flatten()
        .collect())
}

/// Solves every point of the grid and keeps them all.
pub fn solve_grid<D: ArmModel<N>, const N: usize>(
    opt: &BaseSolver<'_, D, N>,
    spec: &GridSpec,
    gopts: &GridOptions,
    progress: Option<Progress<'_>>,
) -> Result<GridResult, GridError> {
    let mut points = Vec::with_capacity(spec.count()?);
    solve_rows(opt, spec, gopts, progress, |_, row| points.extend(row))?;
    let best = best_index(&points);
    Ok(GridResult {
        spec: *spec,
        points,
        best,
    })
}

/// Solves every point of the grid by continuation from `parent`, the same
/// grid solved for a neighbouring scenario (see
/// [`BaseSolver::solve_at_continued`]).
pub fn solve_grid_continued<D: ArmModel<N>, const N: usize>(
    opt: &BaseSolver<'_, D, N>,
    spec: &GridSpec,
    parent: &GridResult,
    progress: Option<Progress<'_>>,
) -> Result<GridResult, GridError> {
    let (_, ny) = spec.shape()?;
    assert_eq!(parent.spec, *spec, "a continuation needs the same grid");
    let points = solve_row_range(
        opt,
        spec,
        0..ny,
        Some(&parent.points),
        Watch::ticking(progress),
    )?;
    let best = best_index(&points);
    Ok(GridResult {
        spec: *spec,
        points,
        best,
    })
}

/// The lowest-cost `ok` point; ties go to the earlier point.
pub fn best_index(points: &[BaseResult]) -> Option<usize> {
    let mut best: Option<(usize, f64)> = None;
    for (k, p) in points.iter().enumerate() {
        if let (true, Some(c)) = (p.status.is_ok(), p.cost) {
            if best.is_none_or(|(_, b)| c < b) {
                best = Some((k, c));
            }
        }
    }
    best.map(|(k, _)| k)
}
