//! Grid search over base locations (Sec. IV-B), in parallel with rayon.
//!
//! Points are x_min + iΔ (by index, so no drift); the far end is included
//! when it lands on the grid to within 1e−9 Δ. Rows run in parallel; along
//! a row each solve is warm-started from its neighbour, so results do not
//! depend on the number of threads.

use rayon::prelude::*;

use crate::base::{BaseResult, BaseSolver};
use crate::dynamics::{Base, Dynamics};

/// A rectangular grid [x_min, x_max] × [y_min, y_max] with step Δ.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct GridSpec {
    pub x: (f64, f64),
    pub y: (f64, f64),
    pub step: f64,
}

/// Why a grid cannot be built.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum GridError {
    #[error("the grid step must be a positive finite number, got {0}")]
    Step(f64),
    #[error("the {axis} range {lo}:{hi} is empty or not finite (need min ≤ max)")]
    Range { axis: char, lo: f64, hi: f64 },
}

impl GridSpec {
    fn axis(lo: f64, hi: f64, step: f64) -> usize {
        ((hi - lo) / step + 1e-9).floor() as usize + 1
    }

    /// Checks the spec; returns (columns, rows).
    pub fn shape(&self) -> Result<(usize, usize), GridError> {
        if !(self.step.is_finite() && self.step > 0.0) {
            return Err(GridError::Step(self.step));
        }
        for (axis, (lo, hi)) in [('x', self.x), ('y', self.y)] {
            if !(lo.is_finite() && hi.is_finite() && lo <= hi) {
                return Err(GridError::Range { axis, lo, hi });
            }
        }
        Ok((
            Self::axis(self.x.0, self.x.1, self.step),
            Self::axis(self.y.0, self.y.1, self.step),
        ))
    }

    /// The number of points.
    pub fn count(&self) -> Result<usize, GridError> {
        self.shape().map(|(a, b)| a * b)
    }

    /// Point (i, j) = (x_min + iΔ, y_min + jΔ), rounded to 1e−12 m so that
    /// reports read −0.1, not −0.09999999999999998.
    pub fn point(&self, i: usize, j: usize) -> Base {
        let at = |lo: f64, k: usize| ((lo + k as f64 * self.step) * 1e12).round() / 1e12;
        [at(self.x.0, i), at(self.y.0, j)]
    }

    /// All points, row by row (y outer, x inner).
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

impl GridResult {
    pub fn best(&self) -> Option<&BaseResult> {
        self.best.map(|i| &self.points[i])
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

/// Solves every point of the grid.
pub fn solve_grid<D: Dynamics>(
    opt: &BaseSolver<'_, D>,
    spec: &GridSpec,
    gopts: &GridOptions,
    progress: Option<Progress<'_>>,
) -> Result<GridResult, GridError> {
    let (nx, ny) = spec.shape()?;
    let rows: Vec<Vec<BaseResult>> = (0..ny)
        .into_par_iter()
        .map(|j| {
            let mut row: Vec<BaseResult> = Vec::with_capacity(nx);
            for i in 0..nx {
                let warm = match row.last() {
                    Some(prev) if gopts.warm_start && prev.status.is_ok() => {
                        prev.report.as_ref().map(|rep| rep.x.clone())
                    }
                    _ => None,
                };
                let r = opt.solve_at(spec.point(i, j), warm.as_deref());
                if let Some(p) = progress {
                    p();
                }
                row.push(r);
            }
            row
        })
        .collect();
    let points: Vec<BaseResult> = rows.into_iter().flatten().collect();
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
