//! What a motion solve takes and gives: its stopping criteria, why it
//! stopped, and its report.

use std::fmt;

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
    pub coords: Vec<f64>,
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
