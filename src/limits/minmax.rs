//! The min–max motion of Sec. VII: the motion of a subspace with the
//! smallest max_t |q(t)| for the force limit's quantity q (φ̈ for a free
//! door, K₃/I with a closer), hence the smallest F_max any motion of the
//! spline family allows, optionally within the door stop; and a strictly
//! feasible start for a given limit.

// Negated comparisons are deliberate: NaN must fail them.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use super::lp::{epigraph, HardRows};
use super::path::PathMap;
use super::piece::critical_points;
use super::PathBound;
use crate::numerics::{first_holding, last_holding};

/// Uniform samples per piece that the min–max LP starts from, its exchange
/// rounds at most, and the relative gap between the sampled and the exact
/// max |φ̈| at which it stops.
const MINMAX_SAMPLES: usize = 32;
const MINMAX_ROUNDS: usize = 30;
const MINMAX_TOL: f64 = 1e-8;

/// The min–max motion of a subspace.
#[derive(Clone, Debug, PartialEq)]
pub struct MinMax {
    /// Its coordinates y.
    pub y: Vec<f64>,
    /// Its exact max |q| (rad/s² for φ̈): no motion of the subspace does
    /// better than this by more than ~1e−8 relative.
    pub accel: f64,
}

/// Hard bounds of an LP: path bounds and their instants.
type Hard<'a> = Vec<(&'a PathBound, Vec<(usize, f64)>)>;

impl PathMap {
    /// The motion with the smallest max |q|, a convex problem: an LP over
    /// sampled instants (z ≥ ±q(t_j)) solved by a log-barrier Newton
    /// method, with the exact per-piece maximisers added to the samples
    /// until the sampled and the exact maxima agree. The motion also keeps
    /// within the `hard` bounds (the door stop), held the same way. `y0`
    /// is any start strictly inside them.
    pub fn min_max(&self, y0: &[f64], hard: &[PathBound]) -> MinMax {
        let mut pts: Vec<(usize, f64)> = (0..self.pieces())
            .flat_map(|i| (0..=MINMAX_SAMPLES).map(move |k| (i, k as f64 / MINMAX_SAMPLES as f64)))
            .collect();
        let mut hard: Hard<'_> = hard
            .iter()
            .map(|h| (h, h.instants(MINMAX_SAMPLES)))
            .collect();
        let mut y = y0.to_vec();
        let (mut t0, mut want) = (1.0, 1e-4);
        for _round in 0..MINMAX_ROUNDS {
            let z = self.lp(&pts, &hard, &mut y, t0, want);
            let exact = self.max_abs(&y);
            let gap = exact - z;
            // The hard bounds' exact extremes join their instants while
            // they are outside.
            let hard_ok = hard.iter().all(|(h, _)| h.holds(&y, 0.0));
            for (h, hp) in &mut hard {
                hp.extend(h.extreme_points(&y));
            }
            if !hard_ok {
                // The next LP must start strictly inside: back towards y0,
                // which is.
                y = toward_inside(&hard, &y, y0);
            }
            if gap <= MINMAX_TOL * exact.max(1e-300) && hard_ok {
                break;
            }
            // Every critical point of φ̈ on every piece joins the samples.
            for i in 0..self.pieces() {
                pts.extend(
                    critical_points(&self.piece(i, &y))
                        .into_iter()
                        .map(|s| (i, s)),
                );
            }
            // The next LP starts near its optimum, on the central path where
            // the duality gap is about the sampling gap just found, and
            // needs to be a little more precise than that gap.
            t0 = (2.0 * pts.len() as f64 / (10.0 * gap)).max(1.0);
            want = (0.01 * gap / exact).max(0.1 * MINMAX_TOL);
        }
        let accel = self.max_abs(&y);
        MinMax { y, accel }
    }

    /// min z s.t. |q(t_j)| ≤ z over `pts` (and within the hard bound at its
    /// instants), from y (updated) and barrier parameter t0, to a duality
    /// gap below `rel_gap`·z; returns z.
    fn lp(
        &self,
        pts: &[(usize, f64)],
        hard: &Hard<'_>,
        y: &mut [f64],
        t0: f64,
        rel_gap: f64,
    ) -> f64 {
        let d = self.dim();
        let m = pts.len();
        let mut a = vec![0.0; m * d];
        let mut b = vec![0.0; m];
        for (j, &(i, s)) in pts.iter().enumerate() {
            b[j] = self.affine_at(i, s, &mut a[j * d..(j + 1) * d]);
        }
        // The hard bounds lo < q_h < hi at their instants, in the same
        // barrier (a side only where it is finite).
        let mut hard_rows = HardRows::default();
        let mut row = vec![0.0; d];
        for (h, hp) in hard {
            for &(i, s) in hp {
                let c = h.map.affine_at(i, s, &mut row);
                hard_rows.push(&row, c, h.lo, h.hi);
            }
        }
        epigraph(&a, &b, d, &hard_rows, y, t0, rel_gap, None)
    }

    /// A strictly feasible start for |q| ≤ `amax`, as close to `preferred`
    /// as the convex feasible set allows along the segment from the
    /// min–max motion `mm`: its max |q| is at most halfway from mm's to A.
    /// None when even the min–max motion is not below `amax`. (Both ends
    /// within a convex hard bound keep the segment within it.)
    pub fn feasible_start(&self, mm: &MinMax, preferred: &[f64], amax: f64) -> Option<Vec<f64>> {
        if !(mm.accel < amax) {
            return None;
        }
        let target = mm.accel + 0.5 * (amax - mm.accel);
        let at = |lam: f64| -> Vec<f64> {
            mm.y.iter()
                .zip(preferred)
                .map(|(a, b)| a + lam * (b - a))
                .collect()
        };
        if self.max_abs(&at(1.0)) <= target {
            return Some(at(1.0));
        }
        // max |q| is convex along the segment and below target at 0.
        Some(at(last_holding(&|l| self.max_abs(&at(l)) <= target, 60)))
    }
}

/// The point nearest `y` on the segment to `inside` (strictly within the
/// hard bounds) that is strictly within them too (each is convex in y).
fn toward_inside(hard: &Hard<'_>, y: &[f64], inside: &[f64]) -> Vec<f64> {
    let at = |lam: f64| -> Vec<f64> {
        y.iter()
            .zip(inside)
            .map(|(a, b)| a + lam * (b - a))
            .collect()
    };
    at(first_holding(
        &|l| hard.iter().all(|(h, _)| h.holds(&at(l), 1e-9)),
        60,
    ))
}
