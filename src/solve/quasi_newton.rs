//! The one quasi-Newton loop of the crate: dense BFGS with the Armijo
//! backtracking line search of [`crate::numerics::line_search`]. It serves the free
//! motion solve, the barrier stages of a limited solve and the continuous
//! refinement of the base alike.
//!
//! Why not argmin's `BFGS` or `LBFGS`: their line search failing is an
//! error that ends the run, they update the inverse Hessian even when
//! sᵀy ≤ 0 (no curvature guard), and they cannot stop on the length of a
//! step (the refinement's criterion, in metres). More–Thuente, the line
//! search argmin pairs them with, also brackets valueless points (the
//! barrier's wall) at many evaluations per step, where backtracking from
//! the full step needs a few. The dimensions here are small (≤ 3n − 1 for
//! the motion, 2 for the base), so the dense inverse Hessian costs
//! nothing next to one evaluation.

use nalgebra::{DMatrix, DVector};

use crate::numerics::line_search::backtrack;

/// What the loop minimises.
pub trait Objective {
    /// The value at x, with the gradient written into `g`; None where x
    /// has no value (it is then never accepted).
    fn eval(&mut self, x: &[f64], g: &mut [f64]) -> Option<f64>;
    /// Called once for each accepted point, after its `eval`.
    fn accepted(&mut self, _x: &[f64]) {}
}

/// The first inverse-Hessian guess, also used whenever the loop resets.
#[derive(Clone, Debug)]
pub enum InitialHessian {
    /// A fixed matrix (from a preconditioner).
    Given(DMatrix<f64>),
    /// (`step`/‖g‖) I at the current gradient g: the first trial step
    /// then has length `step`.
    Scaled { step: f64 },
}

/// When to stop.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Settings {
    /// Converged when ‖∇f‖ < this.
    pub grad_tol: f64,
    /// Converged when |Δf| ≤ this·|f| on two accepted steps in a row.
    pub cost_tol: Option<f64>,
    /// Converged when an accepted step is shorter than this.
    pub step_tol: Option<f64>,
    /// The line search gives up on trial steps shorter than this
    /// (and after 60 halvings in any case).
    pub min_step: f64,
    pub max_iters: u64,
    /// After a failed line search, restart from the current point with the
    /// initial inverse Hessian, at most this often, if the Hessian had
    /// been updated since the last start.
    pub restarts: usize,
}

impl Default for Settings {
    fn default() -> Self {
        Settings {
            grad_tol: 1e-9,
            cost_tol: Some(1e-14),
            step_tol: None,
            min_step: 0.0,
            max_iters: 400,
            restarts: 3,
        }
    }
}

/// Why the loop stopped.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Stop {
    Gradient,
    Cost,
    Step,
    MaxIterations,
    /// No acceptable step along the quasi-Newton direction.
    LineSearch,
}

/// The end of one run.
#[derive(Clone, Debug)]
pub struct Run {
    pub x: Vec<f64>,
    pub value: f64,
    pub grad: Vec<f64>,
    pub iterations: u64,
    /// Calls of `eval`.
    pub evaluations: u64,
    pub stop: Stop,
}

/// Trial steps of one line search: halving from ‖p‖ down to `min_step`.
fn tries(p_norm: f64, min_step: f64) -> usize {
    const MAX: usize = 60;
    if min_step <= 0.0 {
        return MAX;
    }
    if !(p_norm >= min_step) {
        return 0;
    }
    (((p_norm / min_step).log2().floor() as usize) + 1).min(MAX)
}

/// Minimises `f` from `x0`; None when `x0` has no value.
pub fn minimize(
    f: &mut dyn Objective,
    x0: &[f64],
    h0: &InitialHessian,
    set: &Settings,
) -> Option<Run> {
    let d = x0.len();
    let mut x = x0.to_vec();
    let mut g = vec![0.0; d];
    let mut fx = f.eval(&x, &mut g)?;
    f.accepted(&x);
    let mut evaluations = 1u64;
    let initial = |g: &[f64]| -> DMatrix<f64> {
        match h0 {
            InitialHessian::Given(h) => h.clone(),
            InitialHessian::Scaled { step } => {
                let gn = DVector::from_column_slice(g).norm().max(1e-300);
                DMatrix::identity(d, d) * (step / gn)
            }
        }
    };
    let mut h = initial(&g);
    let mut updated = false;
    let mut restarts = 0;
    let mut calm = 0;
    let mut gn = vec![0.0; d];
    let mut iteration = 0;
    let stop = loop {
        if iteration >= set.max_iters {
            break Stop::MaxIterations;
        }
        let gv = DVector::from_column_slice(&g);
        if gv.norm() < set.grad_tol {
            break Stop::Gradient;
        }
        let mut p = -(&h * &gv);
        if !(p.dot(&gv) < 0.0) {
            // Not a descent direction: start the curvature model afresh.
            h = initial(&g);
            updated = false;
            p = -(&h * &gv);
        }
        let mut last_grad = None;
        let mut trial = |xt: &[f64]| -> Option<f64> {
            let v = f.eval(xt, &mut gn)?;
            last_grad = Some(gn.clone());
            Some(v)
        };
        let step = backtrack(
            &mut trial,
            &x,
            fx,
            &g,
            p.as_slice(),
            1e-4,
            tries(p.norm(), set.min_step),
        );
        let (step, evals) = match step {
            Ok(s) => s,
            Err(fail) => {
                evaluations += fail.evaluations as u64;
                if updated && restarts < set.restarts {
                    restarts += 1;
                    h = initial(&g);
                    updated = false;
                    continue;
                }
                break Stop::LineSearch;
            }
        };
        evaluations += evals as u64;
        // The accepted point was evaluated last, so its gradient is the
        // one kept; evaluate again only if the line search did not end on it.
        let g_new = match last_grad {
            Some(gl) if evals > 0 => gl,
            _ => {
                let mut gl = vec![0.0; d];
                f.eval(&step.x, &mut gl)?;
                evaluations += 1;
                gl
            }
        };
        iteration += 1;
        f.accepted(&step.x);
        let s = DVector::from_fn(d, |k, _| step.x[k] - x[k]);
        let y = DVector::from_fn(d, |k, _| g_new[k] - g[k]);
        let sy = s.dot(&y);
        if sy > 1e-12 * s.norm() * y.norm() {
            let rho = 1.0 / sy;
            let hy = &h * &y;
            let yhy = y.dot(&hy);
            h += (&s * s.transpose()) * (rho * (1.0 + rho * yhy))
                - (&hy * s.transpose() + &s * hy.transpose()) * rho;
            updated = true;
        }
        let change = (fx - step.value).abs();
        let step_len = s.norm();
        x = step.x;
        g = g_new;
        fx = step.value;
        if set.step_tol.is_some_and(|tol| step_len < tol) {
            break Stop::Step;
        }
        if let Some(tol) = set.cost_tol {
            calm = if change <= tol * fx.abs().max(1e-300) {
                calm + 1
            } else {
                0
            };
            if calm >= 2 {
                break Stop::Cost;
            }
        }
    };
    Some(Run {
        x,
        value: fx,
        grad: g,
        iterations: iteration,
        evaluations,
        stop,
    })
}
