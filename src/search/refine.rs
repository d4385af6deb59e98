//! Continuous refinement of the base location from the best grid point.
//!
//! V(b) = min_Φ J(Φ; b) is minimised over b by the crate's quasi-Newton
//! loop ([`crate::solve::quasi_newton`]) in 2-D. Its gradient is ∂J/∂b at
//! the optimal Φ (envelope theorem), from the model's ∂τ/∂(x_b, y_b)
//! columns. Reachability is a constraint: a trial point that is not
//! strictly usable (unreachable, singular, or within `min_margin` of the
//! reach limits) has no value, so the step shrinks and the iterate stays
//! inside.

use crate::base::{BaseResult, BaseSolver};
use crate::dynamics::arm::ArmModel;
use crate::dynamics::reach::Reach;
use crate::solve::quasi_newton::{self, InitialHessian, Objective, Settings, Stop};

/// Refinement settings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RefineOptions {
    /// Stop when an accepted step is shorter than this [m].
    pub step_tol: f64,
    /// Stop when ‖∇V‖ is below this [N²m s].
    pub grad_tol: f64,
    pub max_iters: usize,
    /// The first trial step length [m].
    pub initial_step: f64,
    /// Trial points need at least this relative margin from the reach limits.
    pub min_margin: f64,
}

impl Default for RefineOptions {
    fn default() -> Self {
        RefineOptions {
            step_tol: 1e-7,
            grad_tol: 1e-6,
            max_iters: 100,
            initial_step: 1e-3,
            min_margin: 1e-8,
        }
    }
}

/// Why the refinement stopped.
#[derive(Clone, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum RefineStop {
    /// The last accepted step was below `step_tol`.
    StepTolerance,
    GradientTolerance,
    MaxIterations,
    /// No acceptable step: the iterate is against the reach constraint
    /// (or V is flat to rounding in every trial direction).
    NoProgress,
    /// The starting point is not an `ok` solve.
    BadStart,
}

impl std::fmt::Display for RefineStop {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            RefineStop::StepTolerance => "step below tolerance",
            RefineStop::GradientTolerance => "gradient below tolerance",
            RefineStop::MaxIterations => "iteration limit reached",
            RefineStop::NoProgress => "no further progress",
            RefineStop::BadStart => "the start is not a solved base",
        })
    }
}

/// The refined optimum.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Refined {
    pub x: f64,
    pub y: f64,
    pub cost: f64,
    /// ‖∇V‖ at the result.
    pub grad_norm: f64,
    pub iterations: usize,
    /// Motion solves made (each a full quasi-Newton run).
    pub solves: usize,
    pub stop: RefineStop,
    /// Whether it stopped against the reach limit with J still falling
    /// towards it: the best reachable base is on the boundary of the
    /// reachable set (where the arm reaches its limit), not an interior
    /// optimum.
    pub on_boundary: bool,
    /// Why it counts as on the boundary, in words.
    pub boundary: Option<String>,
    /// The solve at the refined point.
    #[serde(skip)]
    pub result: BaseResult,
}

/// V(b) for the quasi-Newton loop: each evaluation solves the motion at b,
/// warm-started from the last accepted base.
struct Placement<'a, 'b, D: ArmModel<N>, const N: usize> {
    opt: &'a BaseSolver<'b, D, N>,
    min_margin: f64,
    current: BaseResult,
    trial: Option<BaseResult>,
    solves: usize,
}

impl<D: ArmModel<N>, const N: usize> Objective for Placement<'_, '_, D, N> {
    fn eval(&mut self, x: &[f64], g: &mut [f64]) -> Option<f64> {
        let b = [x[0], x[1]];
        self.trial = None;
        match self.opt.reachability().check(&b) {
            Reach::Usable { min_margin, .. } if min_margin > self.min_margin => {}
            _ => return None,
        }
        self.solves += 1;
        let warm = self.current.report.as_ref().map(|r| r.coords.as_slice());
        let r = self.opt.refine_at(b, warm);
        let cost = r.cost.filter(|_| r.status.is_ok())?;
        let (_, grad) = self.opt.base_partials(b, r.report.as_ref()?)?;
        g.copy_from_slice(&grad);
        self.trial = Some(r);
        Some(cost)
    }

    fn accepted(&mut self, _x: &[f64]) {
        if let Some(r) = self.trial.take() {
            self.current = r;
        }
    }
}

/// Refines from `start` (normally the best grid point).
pub fn refine<D: ArmModel<N>, const N: usize>(
    opt: &BaseSolver<'_, D, N>,
    start: &BaseResult,
    ro: &RefineOptions,
) -> Result<Refined, RefineStop> {
    // The refinement follows the start's elbow branch: the other is
    // another problem, with its own optimum.
    let opt = opt.branch(start.elbow);
    let (Some(c0), Some(rep0)) = (start.cost.filter(|_| start.status.is_ok()), &start.report)
    else {
        return Err(RefineStop::BadStart);
    };
    let Some((_, g0)) = opt.base_partials(start.base(), rep0) else {
        return Err(RefineStop::BadStart);
    };
    // The start is already solved: its value and gradient are known.
    let mut first = Some((c0, g0));
    let mut placement = Placement {
        opt,
        min_margin: ro.min_margin,
        current: start.clone(),
        trial: None,
        solves: 0,
    };
    struct Start<'p, 'a, 'b, D: ArmModel<N>, const N: usize> {
        inner: &'p mut Placement<'a, 'b, D, N>,
        first: &'p mut Option<(f64, [f64; 2])>,
    }
    impl<D: ArmModel<N>, const N: usize> Objective for Start<'_, '_, '_, D, N> {
        fn eval(&mut self, x: &[f64], g: &mut [f64]) -> Option<f64> {
            if let Some((c, g0)) = self.first.take() {
                g.copy_from_slice(&g0);
                return Some(c);
            }
            self.inner.eval(x, g)
        }
        fn accepted(&mut self, x: &[f64]) {
            self.inner.accepted(x)
        }
    }
    let settings = Settings {
        grad_tol: ro.grad_tol,
        cost_tol: None,
        step_tol: Some(ro.step_tol),
        min_step: 0.1 * ro.step_tol,
        max_iters: ro.max_iters as u64,
        restarts: 0,
    };
    let h0 = InitialHessian::Scaled {
        step: ro.initial_step,
    };
    let mut objective = Start {
        inner: &mut placement,
        first: &mut first,
    };
    let run = quasi_newton::minimize(&mut objective, &start.base(), &h0, &settings)
        .ok_or(RefineStop::BadStart)?;
    let stop = match run.stop {
        Stop::Step => RefineStop::StepTolerance,
        Stop::Gradient => RefineStop::GradientTolerance,
        Stop::MaxIterations => RefineStop::MaxIterations,
        Stop::LineSearch | Stop::Cost => RefineStop::NoProgress,
    };
    let result = placement.current;
    let grad = [run.grad[0], run.grad[1]];
    let boundary = (stop != RefineStop::GradientTolerance)
        .then(|| against_reach_limit(opt, result.base(), grad, run.value))
        .flatten();
    Ok(Refined {
        x: result.x,
        y: result.y,
        cost: run.value,
        grad_norm: grad[0].hypot(grad[1]),
        iterations: run.iterations as usize,
        solves: placement.solves,
        stop,
        on_boundary: boundary.is_some(),
        boundary,
        result,
    })
}

/// V counts as still falling where |∇V| over 1 cm is more than this
/// fraction of V (the paper's refined optimum: 4e-6).
const FALLING: f64 = 1e-3;
/// The reach limit counts as reached within this distance [m].
const NEAR_LIMIT: f64 = 1e-3;

/// Why the refinement stopped against the reach limit, if it did: V still
/// falls there and the limit is within [`NEAR_LIMIT`]. Either the descent
/// leads out of the reachable set, or the torque spike at the limit left
/// the gradient too steep to follow; either way the point is no interior
/// optimum.
fn against_reach_limit<D: ArmModel<N>, const N: usize>(
    opt: &BaseSolver<'_, D, N>,
    b: [f64; 2],
    grad: [f64; 2],
    cost: f64,
) -> Option<String> {
    let g = grad[0].hypot(grad[1]);
    // Written so that a NaN gradient counts as not falling.
    if g * 0.01 <= FALLING * cost.abs() || g.is_nan() {
        return None;
    }
    let reach = opt.reachability();
    let Reach::Usable { min_margin, .. } = reach.check(&b) else {
        return None;
    };
    let dist = min_margin * reach.reach_max();
    if dist > NEAR_LIMIT {
        return None;
    }
    Some(format!(
        "stopped {} m from the reach limit with J still falling (|dJ/db| = {} N^2 m s): the \
         best reachable base found is on the boundary of the reachable set, where the arm \
         reaches its limit, not an interior optimum",
        crate::text::num((dist * 1e9).round() / 1e9),
        crate::text::num((g * 1e4).round() / 1e4)
    ))
}
