//! The door motion at one base (Sec. IV-A): J over the spline's free
//! coordinates by the quasi-Newton loop of [`quasi_newton`], in the
//! ordered coordinates of [`coords`], preconditioned by the Gauss–Newton
//! Hessian ([`precondition`]). The cost is divided by its value at the
//! start, so the tolerances are relative.
//!
//! Under path bounds (the Sec. VII force limit, the door stop) the motion
//! is also kept strictly within them by the interior-point stages of
//! [`barrier`].

// Negated comparisons are deliberate: NaN must fail them.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

pub mod barrier;
pub mod coords;
mod objective;
pub mod precondition;
pub mod quasi_newton;
mod report;

use std::cell::Cell;

use crate::cost::Cost;
use crate::dynamics::arm::ArmModel;
use crate::dynamics::force_limit::ForceLimit;
use crate::dynamics::Base;
use crate::motion::{NodeMaps, SplineMap, Subspace};

pub use barrier::Bounds;
pub use coords::Coordinates;

pub use report::{CostCheck, SolveReport, SolverOptions, StartSpread, StopReason};

use objective::{eval_x, Motion, Penalty, Scratch, Terms};
pub use objective::{inverse_hessian, stop_reason};
use quasi_newton::{InitialHessian, Settings};

/// Everything a solve needs besides the model and the base.
pub struct Setup<'a> {
    pub map: &'a SplineMap,
    pub sub: &'a Subspace,
    pub maps: &'a NodeMaps,
    /// The per-node force limit (Sec. VII), if any.
    pub force_limit: Option<&'a ForceLimit>,
    /// The cold start (subspace coordinates y) of an unbounded solve;
    /// None: the single cubic.
    pub cold: Option<&'a [f64]>,
}

/// How often a solve restarts the quasi-Newton model after a failed line
/// search that followed progress.
const MAX_RESTARTS: usize = 3;

/// Minimises J over the motion at one base, from `start` (solver
/// coordinates of a previous report, e.g. a neighbour's) or from the
/// single cubic; strictly within the path bounds of `bound` when given
/// (then a start must be strictly feasible and the cold start is
/// `bound.start`).
/// The reported cost is J itself, without any barrier. Never panics; a
/// failure is a [`StopReason`].
pub fn solve<K: ArmModel<N>, const N: usize>(
    kernel: &K,
    base: Base,
    window: (f64, f64),
    setup: &Setup<'_>,
    opts: &SolverOptions,
    start: Option<&[f64]>,
    bound: Option<Bounds<'_>>,
) -> SolveReport {
    let coords = Coordinates {
        n_knots: setup.sub.n_knots(),
        final_angle: setup.map.final_angle(),
    };
    let cost = Cost {
        kernel,
        base,
        maps: setup.maps,
        window,
        force_limit: setup.force_limit,
    };
    let dim = setup.sub.dim();
    let y_of = |x: &[f64]| {
        let mut y = vec![0.0; dim];
        let mut s = vec![0.0; coords.n_knots + 1];
        coords.to_y(x, &mut y, &mut s);
        y
    };
    let phi_of = |x: &[f64]| setup.map.unscale(&setup.sub.phi_hat(&y_of(x)));
    let passes = Cell::new(0u64);
    let report = |x: Vec<f64>, cost: Option<f64>, stop, it, evals, gn| SolveReport {
        cost,
        phi: phi_of(&x),
        coords: x,
        iterations: it,
        cost_evals: evals,
        grad_evals: evals,
        evaluations: passes.get(),
        grad_norm: gn,
        stop,
        starts: None,
        check: None,
        rule: None,
        elbow: 1.0,
    };

    let (x0, j0) = start_point(&cost, &coords, setup, start, bound.as_ref(), &y_of);
    let Some(j0) = j0 else {
        return report(x0, None, StopReason::InfeasibleStart, 0, 1, None);
    };
    if dim == 0 || j0 == 0.0 {
        return report(x0, Some(j0), StopReason::NoFreeParameters, 0, 1, Some(0.0));
    }
    let inv_scale = 1.0 / j0;
    let (x, it, evals, stop, barriers) = match &bound {
        None => {
            let t = precondition::preconditioner(&cost, &coords, &x0, inv_scale, None);
            let mut problem = Motion {
                cost: &cost,
                coords: &coords,
                inv_scale,
                barrier: None,
                scratch: Scratch::new(dim, coords.n_knots),
                passes: &passes,
            };
            let settings = Settings {
                grad_tol: opts.grad_tol,
                cost_tol: Some(opts.cost_tol),
                max_iters: opts.max_iters,
                restarts: MAX_RESTARTS,
                ..Settings::default()
            };
            let h0 = InitialHessian::Given(inverse_hessian(&t, dim));
            match quasi_newton::minimize(&mut problem, &x0, &h0, &settings) {
                Some(run) => (
                    run.x,
                    run.iterations,
                    run.evaluations,
                    stop_reason(run.stop),
                    None,
                ),
                None => (x0, 0, 1, StopReason::InfeasibleStart, None),
            }
        }
        Some(b) => {
            let out = barrier::stages(&cost, &coords, b, x0, inv_scale, opts, &passes);
            (
                out.x,
                out.iterations,
                out.evaluations,
                out.stop,
                Some(out.barriers),
            )
        }
    };
    // Re-evaluate the reported point exactly (never trust a cached scaled
    // value): J without the barrier, the gradient of the last objective.
    let final_barrier: Penalty<'_, '_> = barriers.as_deref().map(|b| Terms {
        barriers: b,
        mu: barrier::MU_END,
    });
    let mut gx = vec![0.0; dim];
    let mut sc = Scratch::new(dim, coords.n_knots);
    let mut gy = vec![0.0; dim];
    let exact = cost.value_grad(&y_of(&x), &mut gy);
    let scaled = eval_x(
        &cost,
        &coords,
        inv_scale,
        final_barrier,
        &x,
        &mut sc,
        &mut gx,
    );
    match (exact, scaled) {
        (Some(jx), Some(_)) => {
            let gn = gx.iter().map(|v| v * v).sum::<f64>().sqrt();
            let stop = if stop == StopReason::ConvergedCost && gn < opts.grad_tol {
                StopReason::ConvergedGradient
            } else {
                stop
            };
            report(x, Some(jx), stop, it, evals, Some(gn))
        }
        // The best point had a finite cost; only its gradient can fail.
        (jx, _) => {
            let stop = StopReason::Failed("non-finite gradient at the solution".into());
            let j = jx.or_else(|| cost.value(&y_of(&x)));
            report(x, j, stop, it, evals, None)
        }
    }
}

/// The start: the cold one (the single cubic, or the bound's feasible
/// start), or `warm` where it is feasible and no worse. Returns it with
/// its cost, None when even the cold start has no finite cost.
fn start_point<K: ArmModel<N>, const N: usize>(
    cost: &Cost<'_, K, N>,
    coords: &Coordinates,
    setup: &Setup<'_>,
    warm: Option<&[f64]>,
    bound: Option<&Bounds<'_>>,
    y_of: &dyn Fn(&[f64]) -> Vec<f64>,
) -> (Vec<f64>, Option<f64>) {
    let cold = match bound {
        Some(b) => coords.to_x(b.start),
        None => match setup.cold {
            Some(y) => coords.to_x(y),
            None => {
                let phi_hat = setup.map.scale(&setup.map.initial_phi());
                coords.to_x(&setup.sub.project(&phi_hat))
            }
        },
    };
    // A start needs a finite gradient too: the model's derivatives can
    // overflow where its value does not (θ2 → 0 at a singular end).
    let mut scratch = vec![0.0; setup.sub.dim()];
    let mut feasible = |x: &[f64]| {
        let y = y_of(x);
        if bound.is_some_and(|b| !b.holds(cost, &y)) {
            return None;
        }
        cost.value_grad(&y, &mut scratch)
    };
    let mut x0 = cold.clone();
    let mut j0 = feasible(&cold);
    if let Some(w) = warm.filter(|w| w.len() == cold.len()) {
        if let Some(jw) = feasible(w) {
            if j0.is_none_or(|j| jw < j) {
                x0 = w.to_vec();
                j0 = Some(jw);
            }
        }
    }
    (x0, j0)
}
