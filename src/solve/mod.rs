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
pub mod precondition;
pub mod quasi_newton;

use std::cell::Cell;
use std::fmt;

use nalgebra::DMatrix;

use crate::cost::Cost;
use crate::dynamics::{Base, Kernel};
use crate::limits::ForceLimit;
use crate::motion::{NodeMaps, SplineMap, Subspace};

pub use barrier::{Bounds, TorqueBound};
pub use coords::Coordinates;

use barrier::Barrier;
use quasi_newton::{InitialHessian, Objective, Settings, Stop};

/// Stopping criteria.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SolverOptions {
    /// Stop when ‖∇(J/J₀)‖ falls below this.
    pub grad_tol: f64,
    /// Stop when |ΔJ|/J between iterations falls below this, twice.
    pub cost_tol: f64,
    pub max_iters: u64,
}

impl Default for SolverOptions {
    fn default() -> Self {
        SolverOptions {
            grad_tol: 1e-9,
            cost_tol: 1e-14,
            max_iters: 400,
        }
    }
}

/// Why a solve stopped.
#[derive(Clone, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case", tag = "kind", content = "detail")]
pub enum StopReason {
    ConvergedGradient,
    ConvergedCost,
    MaxIterations,
    /// The line search found no acceptable step (often: at a kink or at the
    /// edge of the reachable window).
    LineSearchFailure(String),
    /// The starting motion already has no finite cost.
    InfeasibleStart,
    /// Anything else.
    Failed(String),
    /// Nothing to optimise (the cubic variant with n = 1).
    NoFreeParameters,
}

impl StopReason {
    /// A converged (or trivially optimal) solve.
    pub fn converged(&self) -> bool {
        matches!(
            self,
            StopReason::ConvergedGradient
                | StopReason::ConvergedCost
                | StopReason::NoFreeParameters
        )
    }
}

impl fmt::Display for StopReason {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            StopReason::ConvergedGradient => f.write_str("converged (gradient)"),
            StopReason::ConvergedCost => f.write_str("converged (cost change)"),
            StopReason::MaxIterations => f.write_str("iteration limit reached"),
            StopReason::LineSearchFailure(m) => write!(f, "line search failed: {m}"),
            StopReason::InfeasibleStart => f.write_str("the start has no finite cost"),
            StopReason::Failed(m) => write!(f, "failed: {m}"),
            StopReason::NoFreeParameters => f.write_str("nothing to optimise"),
        }
    }
}

/// The result of one solve. Every number is finite.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct SolveReport {
    /// J at `phi` [N²m²s], None only when the start was infeasible.
    pub cost: Option<f64>,
    /// Φ of (17) in physical units.
    pub phi: Vec<f64>,
    /// The solver coordinates (for warm starts at a neighbouring base).
    #[serde(skip)]
    pub x: Vec<f64>,
    pub iterations: u64,
    /// Cost and gradient evaluations by the solver (one pass gives both).
    pub cost_evals: u64,
    pub grad_evals: u64,
    /// Passes of the model over all nodes behind those calls; the start,
    /// preconditioner and final checks add a few more.
    pub evaluations: u64,
    /// ‖∇(J/J₀)‖ in solver coordinates at the end.
    pub grad_norm: Option<f64>,
    pub stop: StopReason,
    /// When this is the best of several starts: how they ended.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub starts: Option<StartSpread>,
    /// J against the dense integral of this motion (filled by the caller
    /// that checked it, `base`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub check: Option<CostCheck>,
    /// The rule's subintervals (a, b, GL nodes) where the caller graded
    /// the quadrature beyond the base's own rule, which J is over.
    #[serde(skip)]
    pub rule: Option<Vec<(f64, f64, usize)>>,
    /// The elbow branch of the model it was solved with (the caller sets
    /// it where it chose one).
    #[serde(skip)]
    pub elbow: f64,
}

/// How a reported J compares with the dense integral of its own motion.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct CostCheck {
    /// ∫ τ1² + τ2² dt of the motion by adaptive Gauss–Kronrod [N²m²s].
    pub dense: f64,
    /// The dense integral's error estimate [N²m²s].
    pub dense_error: f64,
    /// |J − dense| / dense.
    pub gap: f64,
    /// Rounds of grading the rule and solving again (0: the first passed).
    pub regraded: usize,
    /// Quadrature nodes of the rule behind J.
    pub nodes: usize,
}

/// How the starts of a multi-start solve ended.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct StartSpread {
    /// Starts that ran (structured, pseudo-random, a neighbour's).
    pub count: usize,
    /// Of those, how many ended usable (converged and verified).
    pub usable: usize,
    /// The lowest and the highest usable cost [N²m²s].
    pub best: Option<f64>,
    pub worst: Option<f64>,
    /// Which start gave the best.
    pub winner: String,
}

/// Everything a solve needs besides the model and the base.
pub struct Setup<'a> {
    pub map: &'a SplineMap,
    pub sub: &'a Subspace,
    pub maps: &'a NodeMaps,
    /// The per-node force limit (Sec. VII), if any.
    pub limit: Option<&'a ForceLimit>,
    /// The cold start (subspace coordinates y) of an unbounded solve;
    /// None: the single cubic.
    pub cold: Option<&'a [f64]>,
}

/// How often a solve restarts the quasi-Newton model after a failed line
/// search that followed progress.
const MAX_RESTARTS: usize = 3;

/// Scratch space of one evaluation.
pub(crate) struct Scratch {
    y: Vec<f64>,
    s: Vec<f64>,
    gy: Vec<f64>,
}

impl Scratch {
    pub(crate) fn new(dim: usize, n_knots: usize) -> Self {
        Scratch {
            y: vec![0.0; dim],
            s: vec![0.0; n_knots + 1],
            gy: vec![0.0; dim],
        }
    }
}

/// J/J₀ (+ μB) and its gradient in solver coordinates, or None off the
/// window or outside the barrier's domain.
fn eval_x<K: Kernel>(
    cost: &Cost<'_, K>,
    coords: &Coordinates,
    inv_scale: f64,
    barrier: Barrier<'_>,
    x: &[f64],
    sc: &mut Scratch,
    gx: &mut [f64],
) -> Option<f64> {
    let Scratch { y, s, gy } = sc;
    coords.to_y(x, y, s);
    let mut extra = None;
    if let Some(terms) = barrier {
        // First: it is cheap, and outside its domain the model is not needed.
        let mut gb = vec![0.0; y.len()];
        let mut b = 0.0;
        let mut gf = vec![0.0; y.len()];
        for samples in terms.paths {
            b += samples.barrier(y, &mut gf)?;
            gb.iter_mut().zip(&gf).for_each(|(g, v)| *g += v);
        }
        if let Some(ts) = terms.torque {
            b += ts.barrier(cost, y, 1.0, &mut gf)?.0;
            gb.iter_mut().zip(&gf).for_each(|(g, v)| *g += v);
        }
        extra = Some((terms.mu * b, gb, terms.mu));
    }
    let j = cost.value_grad(y, gy)?;
    coords.pull_back(y, s, gy, gx);
    gx.iter_mut().for_each(|g| *g *= inv_scale);
    let mut value = j * inv_scale;
    if let Some((b, gb, mu)) = extra {
        let mut gbx = vec![0.0; gx.len()];
        coords.pull_back(y, s, &gb, &mut gbx);
        for (g, v) in gx.iter_mut().zip(&gbx) {
            *g += mu * v;
        }
        value += b;
    }
    Some(value)
}

/// The motion problem for the quasi-Newton loop.
struct Motion<'a, 'b, K: Kernel> {
    cost: &'a Cost<'a, K>,
    coords: &'a Coordinates,
    inv_scale: f64,
    barrier: Barrier<'b>,
    scratch: Scratch,
    passes: &'a Cell<u64>,
}

impl<K: Kernel> Objective for Motion<'_, '_, K> {
    fn eval(&mut self, x: &[f64], g: &mut [f64]) -> Option<f64> {
        self.passes.set(self.passes.get() + 1);
        eval_x(
            self.cost,
            self.coords,
            self.inv_scale,
            self.barrier,
            x,
            &mut self.scratch,
            g,
        )
    }
}

/// T Tᵀ as a matrix, from the row-major T of the preconditioner.
fn inverse_hessian(t: &[f64], d: usize) -> DMatrix<f64> {
    let tm = DMatrix::from_row_slice(d, d, t);
    &tm * tm.transpose()
}

fn stop_reason(s: Stop) -> StopReason {
    match s {
        Stop::Gradient => StopReason::ConvergedGradient,
        Stop::Cost | Stop::Step => StopReason::ConvergedCost,
        Stop::MaxIterations => StopReason::MaxIterations,
        Stop::LineSearch => StopReason::LineSearchFailure("backtracking found no decrease".into()),
    }
}

/// Minimises J over the motion at one base, from `start` (solver
/// coordinates of a previous report, e.g. a neighbour's) or from the
/// single cubic; strictly within the path bounds of `bound` when given
/// (then a start must be strictly feasible and the cold start is
/// `bound.start`).
/// The reported cost is J itself, without any barrier. Never panics; a
/// failure is a [`StopReason`].
pub fn solve<K: Kernel>(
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
        limit: setup.limit,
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
        x,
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
    let (x, it, evals, stop, samples, torque) = match &bound {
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
                    None,
                ),
                None => (x0, 0, 1, StopReason::InfeasibleStart, None, None),
            }
        }
        Some(b) => {
            let out = barrier::stages(&cost, &coords, b, x0, inv_scale, opts, &passes);
            (
                out.x,
                out.iterations,
                out.evaluations,
                out.stop,
                Some(out.samples),
                out.torque,
            )
        }
    };
    // Re-evaluate the reported point exactly (never trust a cached scaled
    // value): J without the barrier, the gradient of the last objective.
    let final_barrier: Barrier<'_> = samples.as_deref().map(|s| barrier::Terms {
        paths: s,
        torque: torque.as_ref(),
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
fn start_point<K: Kernel>(
    cost: &Cost<'_, K>,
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
        if bound.is_some_and(|b| !b.holds(&y)) {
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
