//! Grid search over base locations (Sec. IV-B), in parallel with rayon.
//!
//! Points are x_min + iΔ (by index, so no drift); the far end is included
//! when it lands on the grid to within 1e−9 Δ. Rows run in parallel; along
//! a row each solve is warm-started from its neighbour, so results do not
//! depend on the number of threads.

use rayon::prelude::*;

use crate::base::{BaseResult, BaseSolver, PointStatus};
use crate::dynamics::{Base, Dynamics};
use crate::text::num;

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

/// A solved point's motion (`report.x`), to warm-start another solve.
fn solution(p: &BaseResult) -> Option<&[f64]> {
    match p.status.is_ok() {
        true => p.report.as_ref().map(|rep| rep.x.as_slice()),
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

/// One row of the grid, each solve warm-started from its left neighbour
/// (and, in a sweep, continued from the same point of `parent`, the grid
/// of a neighbouring scenario).
fn solve_row<D: Dynamics>(
    opt: &BaseSolver<'_, D>,
    spec: &GridSpec,
    gopts: &GridOptions,
    progress: Option<Progress<'_>>,
    j: usize,
    nx: usize,
    parent: Option<&[BaseResult]>,
) -> Vec<BaseResult> {
    let mut row: Vec<BaseResult> = Vec::with_capacity(nx);
    for i in 0..nx {
        let left = row.last().filter(|_| gopts.warm_start).and_then(solution);
        let r = match parent {
            None => opt.solve_at(spec.point(i, j), left),
            Some(par) => {
                opt.solve_at_continued(spec.point(i, j), motion(&par[j * nx + i]), row.last())
            }
        };
        if let Some(p) = progress {
            p();
        }
        row.push(r);
    }
    row
}

/// Solves the grid in chunks of rows (the rows of a chunk in parallel) and
/// hands each row to `on_row(j, row)` in order, so memory holds one chunk
/// whatever the grid's size. Results do not depend on the chunking.
pub fn solve_rows<D: Dynamics>(
    opt: &BaseSolver<'_, D>,
    spec: &GridSpec,
    gopts: &GridOptions,
    progress: Option<Progress<'_>>,
    mut on_row: impl FnMut(usize, Vec<BaseResult>),
) -> Result<(), GridError> {
    let (nx, ny) = spec.shape()?;
    let chunk = 4 * rayon::current_num_threads().max(1);
    for start in (0..ny).step_by(chunk) {
        let rows: Vec<Vec<BaseResult>> = (start..(start + chunk).min(ny))
            .into_par_iter()
            .map(|j| solve_row(opt, spec, gopts, progress, j, nx, None))
            .collect();
        for (k, row) in rows.into_iter().enumerate() {
            on_row(start + k, row);
        }
    }
    Ok(())
}

/// Solves every point of the grid and keeps them all.
pub fn solve_grid<D: Dynamics>(
    opt: &BaseSolver<'_, D>,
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
pub fn solve_grid_continued<D: Dynamics>(
    opt: &BaseSolver<'_, D>,
    spec: &GridSpec,
    parent: &GridResult,
    progress: Option<Progress<'_>>,
) -> Result<GridResult, GridError> {
    let (nx, ny) = spec.shape()?;
    assert_eq!(parent.spec, *spec, "a continuation needs the same grid");
    let gopts = GridOptions::default();
    let rows: Vec<Vec<BaseResult>> = (0..ny)
        .into_par_iter()
        .map(|j| solve_row(opt, spec, &gopts, progress, j, nx, Some(&parent.points)))
        .collect();
    let points: Vec<BaseResult> = rows.into_iter().flatten().collect();
    let best = best_index(&points);
    Ok(GridResult {
        spec: *spec,
        points,
        best,
    })
}

/// What a grid found without keeping its points: status counts and the
/// best `ok` point.
#[derive(Clone, Debug, Default)]
pub struct GridSummary {
    /// Points per status label, in the order first seen.
    pub counts: Vec<(&'static str, usize)>,
    pub best: Option<BaseResult>,
    /// With torque limits: the least torque scale s and where.
    pub least_torque: Option<(f64, [f64; 2])>,
    /// The lowest rest-enforced cost at a singular point, and where (never
    /// a candidate optimum; information only).
    pub lowest_rest: Option<(f64, [f64; 2])>,
}

impl GridSummary {
    /// Adds one point; ties keep the earlier best.
    pub fn add(&mut self, p: &BaseResult) {
        if let Some(s) = p.torque.map(|t| t.scale).filter(|s| s.is_finite()) {
            if self.least_torque.is_none_or(|(b, _)| s < b) {
                self.least_torque = Some((s, p.base()));
            }
        }
        if let PointStatus::Singular {
            rest_cost: Some(c), ..
        } = &p.status
        {
            if self.lowest_rest.is_none_or(|(b, _)| *c < b) {
                self.lowest_rest = Some((*c, p.base()));
            }
        }
        let label = p.status.label();
        match self.counts.iter_mut().find(|(l, _)| *l == label) {
            Some((_, n)) => *n += 1,
            None => self.counts.push((label, 1)),
        }
        if let (true, Some(c)) = (p.status.is_ok(), p.cost) {
            if self
                .best
                .as_ref()
                .and_then(|b| b.cost)
                .is_none_or(|b| c < b)
            {
                self.best = Some(p.clone());
            }
        }
    }

    /// Points with this status label.
    pub fn count(&self, label: &str) -> usize {
        self.counts
            .iter()
            .find(|(l, _)| *l == label)
            .map_or(0, |(_, n)| *n)
    }

    /// All points.
    pub fn total(&self) -> usize {
        self.counts.iter().map(|(_, n)| n).sum()
    }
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
