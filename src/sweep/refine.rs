//! Continuous refinement of the robust base: Nelder–Mead (argmin) on the
//! robust score, each evaluation solving every scenario at the trial base
//! (warm-started from the robust grid point's motions). The score is a
//! maximum over scenarios, kinked where two of them tie, so the simplex
//! search is used rather than the gradient refinement of one scenario.

use argmin::core::{CostFunction, Error, Executor, State};
use argmin::solver::neldermead::NelderMead;
use rayon::prelude::*;
use serde::Serialize;

use crate::base::{BaseResult, BaseSolver};
use crate::dynamics::arm::ArmModel;
use crate::dynamics::Base;
use crate::search::{refine, RefineOptions, Refined};

use super::robust::RobustKind;
use super::vary::Scenario;

/// Stop when the simplex's scores spread less than this (scores are J or
/// J/J*, of order 1 to 100), or after this many iterations.
const SD_TOL: f64 = 1e-7;
const MAX_ITERS: u64 = 40;

/// The refined robust base.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RobustRefined {
    pub x: f64,
    pub y: f64,
    pub score: f64,
    /// J(b, s) per scenario at the refined base.
    pub costs: Vec<f64>,
    pub iterations: u64,
    /// Bases at which every scenario was solved.
    pub evaluations: usize,
}

/// Every scenario's motion Φ at one trial base.
type Motions = Vec<Option<Vec<f64>>>;

struct Score<'s, 'a, D: ArmModel<N>, const N: usize> {
    solvers: &'s [BaseSolver<'a, D, N>],
    kind: RobustKind,
    optima: &'s [f64],
    warms: &'s [Option<Vec<f64>>],
    /// The best-scoring trial base so far, with its motions: the simplex
    /// moves around it, so they start the next trial nearer than the
    /// grid point's.
    best: std::sync::Mutex<Option<(f64, Motions)>>,
    evaluations: std::sync::atomic::AtomicUsize,
}

impl<D: ArmModel<N>, const N: usize> Score<'_, '_, D, N> {
    /// Every scenario's J at `b` and its motion, or None where one does
    /// not work.
    fn solve(&self, b: Base) -> Option<(Vec<f64>, Motions)> {
        self.evaluations
            .fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        let best = self.best.lock().ok()?.as_ref().map(|(_, m)| m.clone());
        let warms = best.as_deref().unwrap_or(self.warms);
        let ends: Option<Vec<(f64, Option<Vec<f64>>)>> = self
            .solvers
            .par_iter()
            .zip(warms)
            .map(|(opt, w)| {
                // Continued from a nearby motion, as a sweep's solve.
                let r = opt.refine_at_continued(b, w.as_deref());
                let phi = r.report.map(|rep| rep.phi);
                r.cost.filter(|_| r.status.is_ok()).map(|c| (c, phi))
            })
            .collect();
        Some(ends?.into_iter().unzip())
    }
}

impl<D: ArmModel<N>, const N: usize> CostFunction for Score<'_, '_, D, N> {
    type Param = Vec<f64>;
    type Output = f64;
    fn cost(&self, p: &Vec<f64>) -> Result<f64, Error> {
        // A base that fails any scenario is not robust: no finite score.
        let Some((costs, motions)) = self.solve([p[0], p[1]]) else {
            return Ok(f64::INFINITY);
        };
        let score = self.kind.score(&costs, self.optima);
        if let Ok(mut best) = self.best.lock() {
            if best.as_ref().is_none_or(|(s, _)| score < *s) {
                *best = Some((score, motions));
            }
        }
        Ok(score)
    }
}

/// Refines from the robust grid point `start`, with a first simplex of
/// side `step / 2`; `warms[s]` is scenario s's motion Φ there.
pub fn refine_robust<D: ArmModel<N>, const N: usize>(
    solvers: &[BaseSolver<'_, D, N>],
    kind: RobustKind,
    optima: &[f64],
    start: Base,
    warms: &[Option<Vec<f64>>],
    step: f64,
) -> Option<RobustRefined> {
    let h = 0.5 * step;
    let simplex = vec![
        vec![start[0], start[1]],
        vec![start[0] + h, start[1]],
        vec![start[0], start[1] + h],
    ];
    let problem = Score {
        solvers,
        kind,
        optima,
        warms,
        best: std::sync::Mutex::new(None),
        evaluations: 0.into(),
    };
    let solver = NelderMead::new(simplex).with_sd_tolerance(SD_TOL).ok()?;
    let res = Executor::new(problem, solver)
        .configure(|s| s.max_iters(MAX_ITERS))
        .run()
        .ok()?;
    let state = res.state();
    let best = state.get_best_param()?.clone();
    let iterations = state.get_iter();
    let problem = res.problem.problem.as_ref()?;
    let b = [best[0], best[1]];
    let (costs, _) = problem.solve(b)?;
    let score = kind.score(&costs, optima);
    Some(RobustRefined {
        x: b[0],
        y: b[1],
        score,
        costs,
        iterations,
        evaluations: problem
            .evaluations
            .load(std::sync::atomic::Ordering::Relaxed),
    })
}

/// The robust refinement of a solved sweep, from its robust grid point:
/// regret is taken against each scenario's refined optimum where it has
/// one (`refined_optima[s]`, else its grid best), so that the refined
/// ratios stay at least 1; `warms[s]` is scenario s's motion Φ at the
/// robust grid point. None without a robust point.
pub fn refine_robust_sweep<D: ArmModel<N>, const N: usize>(
    solvers: &[BaseSolver<'_, D, N>],
    robust: &super::Robust,
    refined_optima: &[Option<f64>],
    warms: &[Option<Vec<f64>>],
    step: f64,
) -> Option<RobustRefined> {
    let p = robust.best()?;
    let optima: Option<Vec<f64>> = robust
        .optima
        .iter()
        .zip(refined_optima)
        .map(|(o, rf)| rf.or(*o))
        .collect();
    refine_robust(solvers, robust.kind, &optima?, [p.x, p.y], warms, step)
}

/// Every scenario refined from its own grid best (`bests[s]`), as
/// `grid --vary --refine` and the Python sweep report them; None where a
/// scenario has no best or its refinement fails. The scenarios are
/// independent (each refinement is serial), so they run side by side.
pub fn refine_each<D: ArmModel<N>, const N: usize>(
    solvers: &[BaseSolver<'_, D, N>],
    bests: &[Option<&BaseResult>],
) -> Vec<Option<Refined>> {
    solvers
        .par_iter()
        .zip(bests)
        .map(|(opt, b)| b.and_then(|b| refine(opt, b, &RefineOptions::default()).ok()))
        .collect()
}

/// [`refine_robust_sweep`] from each scenario's result at the robust grid
/// point (`at_robust[s]`, whose motion warm-starts it) and the scenarios'
/// refined optima.
pub fn refine_robust_from<D: ArmModel<N>, const N: usize>(
    solvers: &[BaseSolver<'_, D, N>],
    robust: &super::Robust,
    refined: &[Option<Refined>],
    at_robust: &[&BaseResult],
    step: f64,
) -> Option<RobustRefined> {
    let warms: Vec<Option<Vec<f64>>> = at_robust
        .iter()
        .map(|r| r.report.as_ref().map(|rep| rep.phi.clone()))
        .collect();
    let optima: Vec<Option<f64>> = refined
        .iter()
        .map(|rf| rf.as_ref().map(|rf| rf.cost))
        .collect();
    refine_robust_sweep(solvers, robust, &optima, &warms, step)
}

/// The motion at one base in every scenario, each continued from its
/// parent scenario's (when that solved ok on the same task), as `optimize
/// --vary` reports them.
pub fn optimize_continued<D: ArmModel<N>, const N: usize>(
    solvers: &[BaseSolver<'_, D, N>],
    scenarios: &[Scenario],
    base: Base,
) -> Vec<BaseResult> {
    let mut results: Vec<BaseResult> = Vec::with_capacity(solvers.len());
    for (opt, sc) in solvers.iter().zip(scenarios) {
        let parent: Option<&[f64]> = sc
            .parent
            .filter(|&p| solvers[p].task() == opt.task())
            .and_then(|p| {
                results[p]
                    .report
                    .as_ref()
                    .filter(|_| results[p].status.is_ok())
            })
            .map(|rep| rep.phi.as_slice());
        let r = opt.solve_at_continued(base, parent, None);
        results.push(r);
    }
    results
}
