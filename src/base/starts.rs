//! Several starts for one motion solve. With a closer the motion problem
//! at one base has local minima tens of per cent apart: on the closer's
//! coarse grid, random starts found costs 18 % below the best of five
//! structured ones. So a solve runs from each of several candidates and
//! keeps the best usable end, with how the ends spread:
//! - the single cubic, earlier and later openings (time-warped cubics),
//!   then pseudo-random starts (sorted uniform knots, small e, f), the same
//!   at every base, plus a neighbour's solution when there is one;
//! - by default 8 for a door with a closer or friction: on that grid 8
//!   and 16 starts end equal at every base (1 for the paper's free door,
//!   whose motion problem showed one minimum).

use crate::dynamics::arm::ArmModel;
use crate::dynamics::Base;
use crate::motion::{SplineMap, Subspace};
use crate::solve::{Setup, SolveReport, SolverOptions, StartSpread};

use super::check::Verdict;
use super::{BaseSolver, Feasibility};

/// The structured starts, by name and the time warp p of
/// [`SplineMap::warped_phi`].
pub const WARPS: [(&str, f64); 5] = [
    ("cubic", 1.0),
    ("early", 0.6),
    ("late", 1.7),
    ("earlier", 0.4),
    ("later", 2.5),
];
/// The structured starts a continued solve runs besides the cubic and its
/// warm starts (unless `--starts` asks for all): "late", "later" and
/// "random 1", the winners of the full 8-start solve at most of the bases
/// where continuation alone ended in a worse minimum (the paper's door,
/// mass 5–45 kg × preload 5 and 10 N m, coarse grid; see BENCHMARKS.md).
const CONTINUED: [usize; 3] = [2, 4, 5];
/// Starts by default for a door with a closer or friction, and at most.
pub const AUTO_STARTS_WITH_CLOSER: usize = 8;
pub const MAX_STARTS: usize = 64;
/// The pseudo-random starts' e, f are uniform in ±E_F_RANGE (physical
/// units; optimal ones reach tens).
const E_F_RANGE: f64 = 2.0;

/// A deterministic uniform number in [0, 1) (splitmix64 of k).
fn uniform(k: u64) -> f64 {
    let mut z = k.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
}

/// Candidate k in `sub` (y) and its name.
pub fn candidate(map: &SplineMap, sub: &Subspace, k: usize) -> (String, Vec<f64>) {
    if let Some((name, p)) = WARPS.get(k) {
        return (
            (*name).to_owned(),
            sub.project(&map.scale(&map.warped_phi(*p))),
        );
    }
    let n = map.segments();
    let seed = 1000 * k as u64;
    let mut knots: Vec<f64> = (0..n - 1)
        .map(|j| uniform(seed + j as u64) * map.final_angle())
        .collect();
    knots.sort_by(f64::total_cmp);
    let mut phi = vec![0.0; map.n_params()];
    phi[..n - 1].copy_from_slice(&knots);
    for (j, v) in phi.iter_mut().enumerate().skip(n - 1) {
        *v = E_F_RANGE * (2.0 * uniform(seed + 100 + j as u64) - 1.0);
    }
    (
        format!("random {}", k - WARPS.len() + 1),
        sub.project(&map.scale(&phi)),
    )
}

impl<D: ArmModel<N>, const N: usize> BaseSolver<'_, D, N> {
    /// Whether a solve runs several starts.
    pub fn multi_start(&self) -> bool {
        self.start_count() > 1
    }

    /// Start `k` of a multi-start solve in the subspace without rest ends (y).
    pub fn start_candidate(&self, k: usize) -> Vec<f64> {
        candidate(&self.map, &self.subspace, k).1
    }

    /// How many starts a solve runs.
    pub(super) fn start_count(&self) -> usize {
        let n = match self.opts.starts {
            Some(n) => n,
            None if self.free_door => 1,
            None => AUTO_STARTS_WITH_CLOSER,
        };
        n.clamp(1, MAX_STARTS)
    }

    /// The motion solve on one subspace, within its bounds: from the single
    /// cubic (and `warm`, a neighbour's solution) for `n` = 1 start, else
    /// screened over the first `n` candidates, each end checked against the
    /// dense integral of its motion before the pick, each within the
    /// stopping criteria `solver`. Returns the kept report with its verdict.
    pub(super) fn run_solve(
        &self,
        base: Base,
        setup: &Setup<'_>,
        feas: &Feasibility,
        warm: Option<&[f64]>,
        solver: &SolverOptions,
        n: usize,
    ) -> (SolveReport, Verdict) {
        let solver = *solver;
        if n == 1 {
            return self.solve_checked(base, setup, feas, &feas.cubic, warm, &solver);
        }
        let mut ends: Vec<End> = (0..n)
            .map(|k| {
                let (name, y) = if k == 0 {
                    ("cubic".to_owned(), feas.cubic.clone())
                } else {
                    candidate(&self.map, setup.sub, k)
                };
                let (rep, verdict) = self.solve_checked(base, setup, feas, &y, None, &solver);
                (name, rep, verdict)
            })
            .collect();
        if let Some(w) = warm {
            let (rep, verdict) =
                self.solve_checked(base, setup, feas, &feas.cubic, Some(w), &solver);
            ends.push(("neighbour".to_owned(), rep, verdict));
        }
        best_end(ends)
    }

    /// The continuation solve of a sweep: from the cubic and from each of
    /// `warms` (a neighbouring scenario's and a neighbouring base's
    /// solutions), the best usable end kept.
    pub(super) fn run_continued(
        &self,
        base: Base,
        setup: &Setup<'_>,
        feas: &Feasibility,
        warms: &[&[f64]],
    ) -> (SolveReport, Verdict) {
        let solver = self.opts.solver;
        let mut ends: Vec<End> = Vec::with_capacity(warms.len() + 1 + CONTINUED.len());
        let (rep, verdict) = self.solve_checked(base, setup, feas, &feas.cubic, None, &solver);
        ends.push(("cubic".to_owned(), rep, verdict));
        // With --starts N given, every structured start runs as well.
        let structured: Vec<usize> = match self.opts.starts {
            Some(n) => (1..n).collect(),
            None => CONTINUED.to_vec(),
        };
        for k in structured.into_iter().filter(|&k| k < self.start_count()) {
            let (name, y) = candidate(&self.map, setup.sub, k);
            let (rep, verdict) = self.solve_checked(base, setup, feas, &y, None, &solver);
            ends.push((name, rep, verdict));
        }
        for (k, w) in warms.iter().enumerate() {
            let (rep, verdict) = self.solve_checked(base, setup, feas, w, None, &solver);
            ends.push((format!("warm {}", k + 1), rep, verdict));
        }
        best_end(ends)
    }
}

/// A start's name, its report and its verdict.
type End = (String, SolveReport, Verdict);

/// The best usable end, with how the ends spread; with none usable, the
/// end whose cost could not be checked with the lowest dense cost, else
/// the first.
fn best_end(mut ends: Vec<End>) -> (SolveReport, Verdict) {
    let usable: Vec<f64> = ends
        .iter()
        .filter(|e| e.2.is_usable())
        .filter_map(|e| e.1.cost)
        .collect();
    let lowest = |key: &dyn Fn(&End) -> Option<f64>| {
        ends.iter()
            .enumerate()
            .filter_map(|(i, e)| key(e).map(|k| (i, k)))
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .map(|(i, _)| i)
    };
    let gap_dense = |e: &End| match e.2 {
        Verdict::CostGap { dense, .. } => Some(dense),
        _ => None,
    };
    let best_at = lowest(&|e| e.1.cost.filter(|_| e.2.is_usable()))
        .or_else(|| lowest(&gap_dense))
        .unwrap_or(0);
    let spread = StartSpread {
        count: ends.len(),
        usable: usable.len(),
        best: usable.iter().copied().reduce(f64::min),
        worst: usable.iter().copied().reduce(f64::max),
        winner: ends[best_at].0.clone(),
    };
    let (_, mut rep, verdict) = ends.swap_remove(best_at);
    rep.starts = Some(spread);
    (rep, verdict)
}
