//! The one backtracking line search of the crate: argmin's
//! `BacktrackingLineSearch` with the Armijo condition, halving the step.
//!
//! The functions searched here have points without a value (a motion off
//! the reachable window, outside a barrier's domain, an unusable base).
//! argmin's line searches treat an error of the cost function as fatal,
//! so such a point is given the value +∞: it fails the Armijo test and the
//! step shrinks, which is exactly backing away from the wall.

use std::cell::{Cell, RefCell};

use argmin::core::{
    CostFunction, Error as ArgminError, Executor, Gradient, LineSearch, State, TerminationReason,
    TerminationStatus,
};
use argmin::solver::linesearch::condition::ArmijoCondition;
use argmin::solver::linesearch::BacktrackingLineSearch;

/// An accepted step.
#[derive(Clone, Debug, PartialEq)]
pub struct Step {
    /// x + αp.
    pub x: Vec<f64>,
    /// f at `x`.
    pub value: f64,
    /// α.
    pub alpha: f64,
}

/// Why no step was accepted.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct NoStep {
    /// Trial points evaluated.
    pub evaluations: usize,
}

/// A function that may have no value at a point.
type Partial<'f> = &'f mut dyn FnMut(&[f64]) -> Option<f64>;

/// f along the line, for argmin: +∞ where f has no value.
struct Line<'f> {
    f: RefCell<Partial<'f>>,
    evaluations: Cell<usize>,
}

impl CostFunction for Line<'_> {
    type Param = Vec<f64>;
    type Output = f64;
    fn cost(&self, x: &Vec<f64>) -> Result<f64, ArgminError> {
        self.evaluations.set(self.evaluations.get() + 1);
        Ok((self.f.borrow_mut())(x).unwrap_or(f64::INFINITY))
    }
}

impl Gradient for Line<'_> {
    type Param = Vec<f64>;
    type Gradient = Vec<f64>;
    /// The Armijo condition needs the gradient at the start only, which
    /// the caller supplies.
    fn gradient(&self, _x: &Vec<f64>) -> Result<Vec<f64>, ArgminError> {
        Err(ArgminError::msg("the line search needs no gradient"))
    }
}

/// The first of α = 1, 1/2, 1/4, … (at most `tries`) with
/// f(x + αp) ≤ f(x) + c α ∇f(x)ᵀp, where f(x) = `fx` and ∇f(x) = `g`.
/// Returns it with the number of evaluations, or why there is none.
pub fn backtrack(
    f: &mut dyn FnMut(&[f64]) -> Option<f64>,
    x: &[f64],
    fx: f64,
    g: &[f64],
    p: &[f64],
    c: f64,
    tries: usize,
) -> Result<(Step, usize), NoStep> {
    let line = Line {
        f: RefCell::new(f),
        evaluations: Cell::new(0),
    };
    let failed = |line: &Line<'_>| NoStep {
        evaluations: line.evaluations.get(),
    };
    if tries == 0 {
        return Err(failed(&line));
    }
    let solver = (|| -> Result<_, ArgminError> {
        let mut ls = BacktrackingLineSearch::new(ArmijoCondition::new(c)?).rho(0.5)?;
        ls.search_direction(p.to_vec());
        ls.initial_step_length(1.0)?;
        Ok(ls)
    })();
    let Ok(solver) = solver else {
        return Err(failed(&line));
    };
    let run = Executor::new(&line, solver)
        .configure(|st| {
            st.param(x.to_vec())
                .gradient(g.to_vec())
                .cost(fx)
                .max_iters(tries as u64 - 1)
        })
        .timer(false)
        .run();
    let Ok(res) = run else {
        return Err(failed(&line));
    };
    let state = res.state();
    let accepted = matches!(
        state.termination_status,
        TerminationStatus::Terminated(TerminationReason::SolverConverged)
    );
    let evaluations = line.evaluations.get();
    match (accepted, state.get_param()) {
        (true, Some(xn)) if state.get_cost().is_finite() => Ok((
            Step {
                x: xn.clone(),
                value: state.get_cost(),
                alpha: 0.5f64.powi(evaluations as i32 - 1),
            },
            evaluations,
        )),
        _ => Err(NoStep { evaluations }),
    }
}

impl<'a, 'f> CostFunction for &'a Line<'f> {
    type Param = Vec<f64>;
    type Output = f64;
    fn cost(&self, x: &Vec<f64>) -> Result<f64, ArgminError> {
        (*self).cost(x)
    }
}

impl<'a, 'f> Gradient for &'a Line<'f> {
    type Param = Vec<f64>;
    type Gradient = Vec<f64>;
    fn gradient(&self, x: &Vec<f64>) -> Result<Vec<f64>, ArgminError> {
        (*self).gradient(x)
    }
}
