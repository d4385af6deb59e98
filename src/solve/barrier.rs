//! The interior-point stages of a limited solve: the quasi-Newton loop on
//! J/J₀ + μB, μ decreasing over warm-started stages. B is the log barrier
//! of every path bound (the force limit's lo < q < hi, the door stop) at a
//! set of instants per bound (smooth: q there is affine in y); after each
//! run the exact extremes of every bound join its instants (exchange).
//! The barrier is smooth on its domain, so the line search meets no
//! cliff; between the instants the motion may pass a bound by about the
//! last exchange's gap, and the end point is moved the least way towards
//! the strictly feasible start that makes it strictly feasible between
//! the instants too (each feasible set is convex in y, so their
//! intersection is).

// Negated comparisons are deliberate: NaN must fail them.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use std::cell::Cell;

use crate::cost::Cost;
use crate::dynamics::Kernel;
use crate::limits::path::Samples;
use crate::limits::torque::{MaximaFn, TorqueSamples};
use crate::limits::PathBound;
use crate::motion::{SplineMap, Subspace};

use super::coords::Coordinates;
use super::precondition::preconditioner;
use super::quasi_newton::{self, InitialHessian, Settings};
use super::{inverse_hessian, stop_reason, Motion, Scratch, SolverOptions, StopReason};

/// The path constraints of a limited solve, each held strictly.
#[derive(Clone)]
pub struct Bounds<'a> {
    pub bounds: Vec<&'a PathBound>,
    /// Strictly within every bound (subspace coordinates y): the cold start.
    pub start: &'a [f64],
    /// The arm's torque limits, if any.
    pub torque: Option<TorqueBound<'a>>,
}

/// The torque limits of a solve: the barrier's first instants, and the
/// motion's local maxima of |τ_i|/m_i (exactly, between any instants) for
/// the exchange and the restoration.
#[derive(Clone)]
pub struct TorqueBound<'a> {
    pub samples: TorqueSamples,
    /// (t, joint index, ratio) of y's motion, largest first; None where
    /// the model has no finite torque.
    pub maxima: MaximaFn<'a>,
    pub map: &'a SplineMap,
    pub sub: &'a Subspace,
}

/// At most this many of the largest local maxima join the torque
/// instants per exchange.
const TORQUE_EXCHANGE: usize = 8;

impl Bounds<'_> {
    /// Strictly within every bound, with `WALL_SLACK` to spare.
    pub fn holds(&self, y: &[f64]) -> bool {
        self.bounds.iter().all(|b| b.holds(y, WALL_SLACK))
    }
}

/// The barrier term of an evaluation: each path bound's instants, the
/// torque instants, and μ.
#[derive(Clone, Copy)]
pub struct Terms<'a> {
    pub paths: &'a [Samples],
    pub torque: Option<&'a TorqueSamples>,
    pub mu: f64,
}
pub type Barrier<'a> = Option<Terms<'a>>;

/// Barrier weights: from `MU_START`, times `MU_FACTOR` per stage, down to
/// `MU_END` (relative to J/J₀ ≈ 1, so the barrier's bias on J is about
/// n·MU_END relative).
const MU_START: f64 = 1e-3;
const MU_FACTOR: f64 = 1e-2;
pub const MU_END: f64 = 1e-9;
/// Quasi-Newton runs per stage at most, each after an exchange that found
/// an exact extreme beyond the sampled ones.
const ROUNDS: usize = 4;
/// Gradient tolerance of the stages before the last.
const STAGE_GRAD_TOL: f64 = 1e-6;
/// A motion counts as feasible only WALL_SLACK of its bound's radius
/// inside every bound, so that an instant added at an extreme is strictly
/// inside the barrier's domain.
pub const WALL_SLACK: f64 = 1e-12;
/// Uniform barrier instants per piece at the start of a bounded solve.
const BARRIER_SAMPLES: usize = 8;
/// Extra final-μ stages while an exact extreme exceeds the sampled one by
/// more than EXCHANGE_TOL of its bound's radius (feasibility never
/// depends on it; only how close to a bound the optimum may go does).
const EXTRA_FINAL_STAGES: usize = 2;
const EXCHANGE_TOL: f64 = 1e-8;
/// A bounded solve may take this many times `max_iters` iterations in
/// all: several barrier stages, each a few runs.
const BOUNDED_ITERS: u64 = 2;

/// The end of the stages.
pub struct Staged {
    pub x: Vec<f64>,
    pub iterations: u64,
    pub evaluations: u64,
    pub stop: StopReason,
    /// Each bound's barrier instants at the end, and the torque ones.
    pub samples: Vec<Samples>,
    pub torque: Option<TorqueSamples>,
}

/// Runs the barrier stages from the strictly feasible `x0`.
pub fn stages<K: Kernel>(
    cost: &Cost<'_, K>,
    coords: &Coordinates,
    bound: &Bounds<'_>,
    x0: Vec<f64>,
    inv_scale: f64,
    opts: &SolverOptions,
    passes: &Cell<u64>,
) -> Staged {
    let dim = x0.len();
    let y_of = |x: &[f64]| {
        let mut y = vec![0.0; dim];
        let mut s = vec![0.0; coords.n_knots + 1];
        coords.to_y(x, &mut y, &mut s);
        y
    };
    let mut mus = Vec::new();
    let mut mu = MU_START;
    while mu > MU_END * (1.0 + 1e-9) {
        mus.push(mu);
        mu *= MU_FACTOR;
    }
    mus.push(MU_END);
    let y0 = y_of(&x0);
    let mut samples: Vec<Samples> = bound
        .bounds
        .iter()
        .map(|b| {
            let mut s = b.samples(BARRIER_SAMPLES);
            b.map.add_samples(&mut s, &b.extreme_points(&y0));
            s
        })
        .collect();

    // Adds every bound's exact extremes at x to its instants; returns
    // whether some exact extreme was beyond the sampled ones by more than
    // EXCHANGE_TOL of its bound's radius.
    let exchange = |samples: &mut [Samples], x: &[f64]| -> bool {
        let y = y_of(x);
        let mut far = false;
        for (b, s) in bound.bounds.iter().zip(samples.iter_mut()) {
            far |= b.exchange(s, &y) > EXCHANGE_TOL * b.radius();
        }
        far
    };
    // The torque instants: uniform, and the start's maxima.
    let mut tsamp: Option<TorqueSamples> = bound.torque.as_ref().map(|tb| {
        let more: Vec<f64> = (tb.maxima)(&y0)
            .unwrap_or_default()
            .iter()
            .take(TORQUE_EXCHANGE)
            .map(|m| m.0)
            .collect();
        tb.samples.with(tb.map, tb.sub, &more)
    });
    // The torque exchange: the largest local maxima join the instants,
    // then x moves towards the start until no instant is too near the
    // limit (below).
    let torque_step = |ts: &mut Option<TorqueSamples>, x: Vec<f64>| -> (Vec<f64>, bool) {
        let (Some(tb), Some(cur)) = (&bound.torque, ts.as_mut()) else {
            return (x, false);
        };
        let y = y_of(&x);
        let Some(maxima) = (tb.maxima)(&y) else {
            return (x, false);
        };
        let exact = maxima.first().map_or(0.0, |m| m.2);
        let sampled = cur.ratio(cost, &y).unwrap_or(f64::INFINITY);
        let far = exact - sampled > EXCHANGE_TOL;
        let times: Vec<f64> = maxima.iter().take(TORQUE_EXCHANGE).map(|m| m.0).collect();
        *cur = cur.with(tb.map, tb.sub, &times);
        // The new instants sit at the exact maxima. They may lie nearer the
        // limit than the instants the run balanced, but no more than
        // halfway from those to it: the barrier stays moderate there, and
        // the motion keeps what the run gained (the maxima move as the
        // motion does, so a stricter target would undo every run).
        let target = (sampled + 0.5 * (1.0 - sampled)).min(1.0 - WALL_SLACK);
        let ok = |y: &[f64]| cur.ratio(cost, y).is_some_and(|r| r <= target);
        if ok(&y) {
            return (x, far);
        }
        let at = |lam: f64| -> Vec<f64> {
            y.iter()
                .zip(bound.start)
                .map(|(a, b)| a + lam * (b - a))
                .collect()
        };
        let (mut lo, mut hi) = (0.0, 1.0);
        for _ in 0..50 {
            let mid = 0.5 * (lo + hi);
            if ok(&at(mid)) {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        (coords.to_x(&at(hi)), far)
    };
    let (mut x, mut it, mut evals) = (x0, 0u64, 1u64);
    let mut stop = StopReason::NoFreeParameters;
    let (mut stage, mut extra) = (0, 0);
    while stage < mus.len() {
        let mu = mus[stage];
        let last = stage + 1 == mus.len();
        let grad_tol = if last {
            opts.grad_tol
        } else {
            opts.grad_tol.max(STAGE_GRAD_TOL)
        };
        let mut failed_start = false;
        for _round in 0..ROUNDS {
            let barrier: Barrier<'_> = Some(Terms {
                paths: &samples,
                torque: tsamp.as_ref(),
                mu,
            });
            let t = preconditioner(cost, coords, &x, inv_scale, barrier);
            let mut problem = Motion {
                cost,
                coords,
                inv_scale,
                barrier,
                scratch: Scratch::new(dim, coords.n_knots),
                passes,
            };
            let settings = Settings {
                grad_tol,
                cost_tol: Some(opts.cost_tol),
                max_iters: (BOUNDED_ITERS * opts.max_iters).saturating_sub(it),
                restarts: 0,
                ..Settings::default()
            };
            let h0 = InitialHessian::Given(inverse_hessian(&t, dim));
            let Some(run) = quasi_newton::minimize(&mut problem, &x, &h0, &settings) else {
                failed_start = true;
                break;
            };
            it += run.iterations;
            evals += run.evaluations;
            // Instants join at the exact maximisers, which must lie inside
            // the barrier's domain, no nearer the limit than the instants
            // the run balanced: restore that first.
            let x_run = restore(coords, bound, &samples, run.x.clone());
            stop = stop_reason(run.stop);
            let (x_t, far_t) = torque_step(&mut tsamp, x_run);
            x = x_t;
            let far = exchange(&mut samples, &x) | far_t;
            if !far || stop == StopReason::MaxIterations {
                break;
            }
        }
        if failed_start {
            stop = StopReason::Failed("the barrier stage's start has no finite value".into());
            break;
        }
        // An earlier stage may end on a line-search failure at its rounding
        // floor; the next, smaller μ goes on from its best point.
        let go_on = matches!(
            stop,
            StopReason::ConvergedCost
                | StopReason::ConvergedGradient
                | StopReason::LineSearchFailure(_)
        );
        // The last stage runs again while the exact maximisers were far
        // above the sampled max.
        let (x_t, far_t) = torque_step(&mut tsamp, x);
        x = x_t;
        let far = exchange(&mut samples, &x) | far_t;
        let again = last && go_on && far && extra < EXTRA_FINAL_STAGES;
        if !last && !go_on {
            break;
        }
        if again {
            extra += 1;
        } else {
            stage += 1;
        }
    }
    Staged {
        x,
        iterations: it,
        evaluations: evals,
        stop,
        samples,
        torque: tsamp,
    }
}

/// `x` if every bound's exact extreme is no farther out than its sampled
/// one (and strictly inside by WALL_SLACK), else the point nearest to it
/// on the segment towards the strictly feasible start where that holds.
fn restore(coords: &Coordinates, bound: &Bounds<'_>, samples: &[Samples], x: Vec<f64>) -> Vec<f64> {
    let mut y = vec![0.0; x.len()];
    let mut s = vec![0.0; coords.n_knots + 1];
    coords.to_y(&x, &mut y, &mut s);
    let targets: Vec<f64> = bound
        .bounds
        .iter()
        .zip(samples)
        .map(|(b, s)| {
            // A bound the run kept within its instants (to rounding) only
            // needs to stay strictly inside; it does along the segment (both
            // ends are). Otherwise its extremes go back to the sampled ones,
            // or to the start's where the start itself is nearer the bound
            // (the segment must end within every target).
            let balanced = s.measure(&y).min(b.wall(WALL_SLACK));
            if b.measure(&y) <= balanced + 1e-12 * b.radius() {
                b.wall(WALL_SLACK)
            } else {
                balanced.max(b.measure(bound.start))
            }
        })
        .collect();
    let feasible = |y: &[f64]| {
        bound
            .bounds
            .iter()
            .zip(&targets)
            .all(|(b, t)| b.measure(y) <= *t)
    };
    if feasible(&y) {
        return x;
    }
    let at = |lam: f64| -> Vec<f64> {
        y.iter()
            .zip(bound.start)
            .map(|(a, b)| a + lam * (b - a))
            .collect()
    };
    // Each measure is convex along the segment and below its target at
    // its end.
    let (mut lo, mut hi) = (0.0, 1.0);
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if feasible(&at(mid)) {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    coords.to_x(&at(hi))
}
