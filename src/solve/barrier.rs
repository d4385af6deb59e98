//! The interior-point stages of a limited solve: the quasi-Newton loop on
//! J/J₀ + μB, μ decreasing over warm-started stages. B is the log barrier
//! of |φ̈| < A at a set of instants (smooth: φ̈ there is affine in y);
//! after each run the exact per-piece maximisers of |φ̈| join that set
//! (exchange). The barrier is smooth on its domain, so the line search
//! meets no cliff; between the instants the motion may exceed A by about
//! the last exchange's gap, and the end point is moved the least way
//! towards the strictly feasible start that makes it strictly feasible
//! between the instants too (the feasible set is convex in y).

// Negated comparisons are deliberate: NaN must fail them.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use std::cell::Cell;

use crate::cost::Cost;
use crate::dynamics::Kernel;
use crate::limits::accel::{AccelMap, Samples};

use super::coords::Coordinates;
use super::precondition::preconditioner;
use super::quasi_newton::{self, InitialHessian, Settings};
use super::{inverse_hessian, stop_reason, Motion, Scratch, SolverOptions, StopReason};

/// The Sec. VII constraint on the motion: max_t |φ̈(t)| < `amax`.
#[derive(Clone, Copy, Debug)]
pub struct AccelBound<'a> {
    pub accel: &'a AccelMap,
    /// A = F_max l3 / I_h [rad/s²].
    pub amax: f64,
    /// A strictly feasible start (subspace coordinates y): the cold start.
    pub start: &'a [f64],
}

/// The barrier term of an evaluation: the exact maxima (the wall), the
/// barrier's instants, A and μ.
pub type Barrier<'a> = Option<(&'a AccelMap, &'a Samples, f64, f64)>;

/// Barrier weights: from `MU_START`, times `MU_FACTOR` per stage, down to
/// `MU_END` (relative to J/J₀ ≈ 1, so the barrier's bias on J is about
/// n·MU_END relative).
const MU_START: f64 = 1e-3;
const MU_FACTOR: f64 = 1e-2;
pub const MU_END: f64 = 1e-9;
/// Quasi-Newton runs per stage at most, each after an exchange that found
/// the exact max of |φ̈| above the sampled one.
const ROUNDS: usize = 4;
/// Gradient tolerance of the stages before the last.
const STAGE_GRAD_TOL: f64 = 1e-6;
/// A motion counts as feasible only with max |φ̈| < A·WALL_MARGIN, so that
/// an instant added at a maximiser is strictly inside the barrier's domain.
pub const WALL_MARGIN: f64 = 1.0 - 1e-12;
/// Uniform barrier instants per piece at the start of a bounded solve.
const BARRIER_SAMPLES: usize = 8;
/// Extra final-μ stages while the exact maximum of |φ̈| exceeds the
/// sampled one by more than EXCHANGE_TOL·A (feasibility never depends on
/// it: the wall is the exact maximum; only how close to the limit the
/// optimum may go does).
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
    /// The barrier's instants at the end.
    pub samples: Samples,
}

/// Runs the barrier stages from the strictly feasible `x0`.
pub fn stages<K: Kernel>(
    cost: &Cost<'_, K>,
    coords: &Coordinates,
    bound: &AccelBound<'_>,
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
    let accel = bound.accel;
    let mut samples = accel.samples(BARRIER_SAMPLES);
    accel.add_samples(&mut samples, &accel.argmax_points(&y_of(&x0)));

    // Adds the exact maximisers at x to the instants; returns by how much
    // the exact max exceeded the sampled one there.
    let exchange = |samples: &mut Samples, x: &[f64]| -> f64 {
        let y = y_of(x);
        let gap = accel.max_abs(&y) - samples.max_abs(&y);
        accel.add_samples(samples, &accel.argmax_points(&y));
        gap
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
            let barrier = Some((accel, &samples, bound.amax, mu));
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
            x = x_run;
            stop = stop_reason(run.stop);
            let gap = exchange(&mut samples, &x);
            if gap <= EXCHANGE_TOL * bound.amax || stop == StopReason::MaxIterations {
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
        let gap = exchange(&mut samples, &x);
        let again = last && go_on && gap > EXCHANGE_TOL * bound.amax && extra < EXTRA_FINAL_STAGES;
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
    }
}

/// `x` if its exact max |φ̈| is at most the sampled one (and below
/// A·WALL_MARGIN), else the point nearest to it on the segment towards the
/// strictly feasible start where it is.
fn restore(
    coords: &Coordinates,
    bound: &AccelBound<'_>,
    samples: &Samples,
    x: Vec<f64>,
) -> Vec<f64> {
    let mut y = vec![0.0; x.len()];
    let mut s = vec![0.0; coords.n_knots + 1];
    coords.to_y(&x, &mut y, &mut s);
    let target = samples.max_abs(&y).min(bound.amax * WALL_MARGIN);
    let feasible = |y: &[f64]| bound.accel.max_abs(y) <= target;
    if feasible(&y) {
        return x;
    }
    let at = |lam: f64| -> Vec<f64> {
        y.iter()
            .zip(bound.start)
            .map(|(a, b)| a + lam * (b - a))
            .collect()
    };
    // max |φ̈| is convex along the segment and below the limit at its end.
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
