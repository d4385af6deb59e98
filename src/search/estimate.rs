//! How long a grid will take, before it runs: a stratified sample of timed
//! solves. A solve's cost spans six orders of magnitude over one grid: an
//! unreachable base is free, a free door's base whose knob passes within
//! a millimetre of the arm's reach limits needs refined quadrature and
//! retries (1–2 s cold, against 0.1 ms at most bases), and those bases lie
//! in thin bands that a handful of probes misses (eight probes estimated
//! 2 minutes for a grid that takes 24).
//!
//! So a census of many points sorts them into strata by a cheap feature
//! (the reach margin, [`reach_stratum`]), which counts each stratum's
//! share of the grid; a pilot times one probe per stratum, and each further
//! probe goes where it shrinks the estimate's variance most per second
//! (Neyman's allocation), until a time budget is spent. The estimate is
//! Σ share × mean cost. Census and probes follow a low-discrepancy sequence
//! (Roberts' R2) over the region, so the same region at a finer step looks
//! at the same places and its estimate grows in proportion to the grid's
//! size. The solve is a closure: a test injects a cost field and checks
//! the estimate against its exact sum.

use rayon::prelude::*;

use crate::dynamics::reach::{Reach, Reachability};
use crate::dynamics::Base;

use super::grid::{GridError, GridSpec};

/// How much the estimate may look at.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Probing {
    /// Places sorted into strata, to count each one's share.
    pub census: usize,
    /// Timed solves at most.
    pub max_probes: usize,
    /// Seconds of timed solves (summed over the threads) after which no
    /// new probe starts. No single solve is assumed to cost more (see
    /// `settle_s`).
    pub budget_s: f64,
    /// Stop probing once the run is sure to take less than this, counting
    /// each stratum not yet probed at `budget_s` a solve: the estimate only
    /// has to be sharp near a limit, and a small grid should not wait for it.
    pub settle_s: Option<f64>,
}

impl Default for Probing {
    fn default() -> Self {
        Probing {
            census: 1 << 16,
            max_probes: 1024,
            budget_s: 4.0,
            settle_s: None,
        }
    }
}

/// An estimate and what it rests on.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Estimate {
    /// Wall-clock seconds of the whole run on `threads` threads.
    pub seconds: f64,
    /// Timed solves, and the seconds they took.
    pub probes: usize,
    pub probe_seconds: f64,
}

/// The timed probes of one stratum.
#[derive(Clone, Copy, Debug, Default)]
struct Timed {
    n: usize,
    sum: f64,
    squares: f64,
}

impl Timed {
    fn add(&mut self, t: f64) {
        self.n += 1;
        self.sum += t;
        self.squares += t * t;
    }

    fn mean(&self) -> f64 {
        self.sum / self.n.max(1) as f64
    }

    /// The sample's standard deviation; the mean itself from one probe (a
    /// solve's cost is heavy-tailed: its spread is of the order of its mean).
    fn sd(&self) -> f64 {
        if self.n < 2 {
            return self.mean();
        }
        let (n, m) = (self.n as f64, self.mean());
        ((self.squares / n - m * m).max(0.0) * n / (n - 1.0)).sqrt()
    }

    /// The drop in the variance of the stratified mean that one more probe
    /// here brings (after `pending` ones not timed yet), per second that
    /// probe is expected to cost.
    fn gain(&self, share: f64, pending: usize) -> f64 {
        let n = (self.n + pending) as f64;
        (share * self.sd()).powi(2) / (n * (n + 1.0)) / self.mean().max(1e-6)
    }
}

/// Roberts' R2 sequence: point `k` of the 2-D low-discrepancy sequence
/// from the plastic number, in [0, 1)². Any prefix is spread evenly.
fn r2(k: usize) -> (f64, f64) {
    const G: f64 = 1.324_717_957_244_746;
    let k = k as f64;
    ((0.5 + k / G).fract(), (0.5 + k / (G * G)).fract())
}

/// Point `k` of the census of `spec` (`nx` × `ny` points): the R2 point
/// in the rectangle the grid spans, on the grid or between its points. The
/// places depend on the region alone, not on the step, so a finer grid of
/// the same region gets the same probes and an estimate in proportion to
/// its size.
fn census_point(k: usize, spec: &GridSpec, nx: usize, ny: usize) -> Base {
    let (u, v) = r2(k);
    let span = |n: usize| (n - 1) as f64 * spec.step;
    [spec.x.0 + u * span(nx), spec.y.0 + v * span(ny)]
}

/// Seconds that `solves_per_point` solves at every point of `spec` take
/// on `threads` threads, from `cost(k, base)`: the seconds of probe `k`, a
/// solve at `base` (a sweep solves a scenario each, e.g. `k % count`).
/// `stratum(base)` sorts the points by how expensive they may be, from
/// the cheapest (0) up; see the module's doc.
pub fn estimate(
    spec: &GridSpec,
    solves_per_point: usize,
    threads: usize,
    probing: Probing,
    stratum: impl Fn(Base) -> usize,
    cost: impl Fn(usize, Base) -> f64 + Sync,
) -> Result<Estimate, GridError> {
    let (nx, ny) = spec.shape()?;
    let census = probing.census.max(1);
    // Each stratum's census points, in sequence order.
    let mut strata: Vec<Vec<Base>> = Vec::new();
    for k in 0..census {
        let b = census_point(k, spec, nx, ny);
        let s = stratum(b);
        if strata.len() <= s {
            strata.resize_with(s + 1, Vec::new);
        }
        strata[s].push(b);
    }
    let share = |s: usize| strata[s].len() as f64 / census as f64;
    // Seconds of the whole run per second of one solve at every point.
    let scale = (nx * ny) as f64 * solves_per_point as f64 / threads.max(1) as f64;
    let mut timed = vec![Timed::default(); strata.len()];
    // The run's seconds from the probes so far, a stratum not yet probed
    // counted at `unprobed` seconds a solve.
    let run_seconds = |timed: &[Timed], unprobed: f64| -> f64 {
        let per_point: f64 = (0..strata.len())
            .map(|s| match timed[s].n {
                0 => share(s) * unprobed,
                _ => share(s) * timed[s].mean(),
            })
            .sum();
        per_point * scale
    };
    let settled = |timed: &[Timed]| {
        probing
            .settle_s
            .is_some_and(|limit| run_seconds(timed, probing.budget_s) < limit)
    };
    let (mut probes, mut seconds) = (0, 0.0);
    // The pilot, one probe per stratum from the cheapest up, whatever the
    // budget; then each probe where it shrinks the variance most per second.
    // `threads` probes at a time, in parallel, as the run itself will solve.
    let mut pilot = (0..strata.len()).filter(|&s| !strata[s].is_empty());
    while probes < probing.max_probes && !settled(&timed) {
        let mut pending = vec![0; strata.len()];
        let mut batch: Vec<(usize, Base)> = Vec::new();
        while batch.len() < threads.max(1) && probes + batch.len() < probing.max_probes {
            let next = pilot.next().or_else(|| {
                (0..strata.len())
                    .filter(|_| seconds < probing.budget_s)
                    .filter(|&s| timed[s].n > 0 && timed[s].n + pending[s] < strata[s].len())
                    .map(|s| (timed[s].gain(share(s), pending[s]), s))
                    .filter(|(g, _)| *g > 0.0)
                    .max_by(|a, b| a.0.total_cmp(&b.0))
                    .map(|(_, s)| s)
            });
            let Some(s) = next else { break };
            batch.push((s, strata[s][timed[s].n + pending[s]]));
            pending[s] += 1;
        }
        if batch.is_empty() {
            break;
        }
        let costs: Vec<f64> = batch
            .par_iter()
            .enumerate()
            .map(|(i, (_, b))| cost(probes + i, *b).max(0.0))
            .collect();
        for ((s, _), t) in batch.iter().zip(costs) {
            timed[*s].add(t);
            probes += 1;
            seconds += t;
        }
    }
    // Settled: a stratum not probed counts at the budget, an upper bound;
    // else (more strata than probes allowed) at the mean of all probes.
    let unprobed = match settled(&timed) {
        true => probing.budget_s,
        false => seconds / probes.max(1) as f64,
    };
    Ok(Estimate {
        seconds: run_seconds(&timed, unprobed),
        probes,
        probe_seconds: seconds,
    })
}

/// The stratum of a base by its reach margin (the knob's nearest approach
/// to the arm's reach limits, over l1 + l2), from the cheapest solve to the
/// dearest: unreachable (0), singular (1), then usable bases from the
/// widest margin (2, above 0.1) to the thinnest (9, below 1e−4).
pub fn reach_stratum(reach: &Reachability, b: Base) -> usize {
    match reach.check(&b) {
        Reach::Unreachable { .. } => 0,
        Reach::Singular { .. } => 1,
        Reach::Usable { min_margin, .. } => {
            2 + [1e-1, 3e-2, 1e-2, 3e-3, 1e-3, 3e-4, 1e-4]
                .iter()
                .filter(|&&edge| min_margin < edge)
                .count()
        }
    }
}
