//! Continuous refinement of the base location from the best grid point.
//!
//! V(b) = min_Φ J(Φ; b) is minimised over b by a 2-D BFGS with
//! backtracking. Its gradient is ∂J/∂b at the optimal Φ (envelope theorem),
//! from the model's ∂τ/∂(x_b, y_b) columns. Reachability is a constraint:
//! a trial point that is not strictly usable (unreachable, singular, or
//! within `min_margin` of the reach limits) is treated like a failed
//! Armijo test, so the step shrinks and the iterate stays inside.

use crate::dynamics::{Base, Dynamics};
use crate::optimizer::{BaseResult, Optimizer};
use crate::reach::Reach;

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

/// The refined optimum.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Refined {
    pub x: f64,
    pub y: f64,
    pub cost: f64,
    /// ‖∇V‖ at the result.
    pub grad_norm: f64,
    pub iterations: usize,
    /// Motion solves made (each a full L-BFGS run).
    pub solves: usize,
    pub stop: RefineStop,
    /// The solve at the refined point.
    #[serde(skip)]
    pub result: BaseResult,
}

/// Refines from `start` (normally the best grid point).
pub fn refine<D: Dynamics>(
    opt: &Optimizer<'_, D>,
    start: &BaseResult,
    ro: &RefineOptions,
) -> Result<Refined, RefineStop> {
    let mut solves = 0;
    let eval =
        |b: Base, warm: &BaseResult, solves: &mut usize| -> Option<(BaseResult, f64, [f64; 2])> {
            match opt.reachability().check(&b) {
                Reach::Usable { min_margin, .. } if min_margin > ro.min_margin => {}
                _ => return None,
            }
            *solves += 1;
            let warm_x = warm.report.as_ref().map(|r| r.x.as_slice());
            let r = opt.solve_at(b, warm_x);
            let cost = r.cost.filter(|_| r.status.is_ok())?;
            let (_, g) = opt.base_partials(b, r.report.as_ref()?)?;
            Some((r, cost, g))
        };
    let (Some(c0), Some(rep0)) = (start.cost.filter(|_| start.status.is_ok()), &start.report)
    else {
        return Err(RefineStop::BadStart);
    };
    let Some((_, g0)) = opt.base_partials(start.base(), rep0) else {
        return Err(RefineStop::BadStart);
    };
    let (mut cur, mut v, mut g) = (start.clone(), c0, g0);
    let norm = |a: [f64; 2]| a[0].hypot(a[1]);
    // Inverse Hessian, first scaled so the first trial step is `initial_step`.
    let gn = norm(g).max(1e-300);
    let mut h = [[ro.initial_step / gn, 0.0], [0.0, ro.initial_step / gn]];
    let mut stop = RefineStop::MaxIterations;
    let mut it = 0;
    while it < ro.max_iters {
        if norm(g) < ro.grad_tol {
            stop = RefineStop::GradientTolerance;
            break;
        }
        it += 1;
        let mut d = [
            -(h[0][0] * g[0] + h[0][1] * g[1]),
            -(h[1][0] * g[0] + h[1][1] * g[1]),
        ];
        let mut slope = d[0] * g[0] + d[1] * g[1];
        if slope >= 0.0 {
            // Not a descent direction: reset to steepest descent.
            let s = ro.initial_step / norm(g);
            h = [[s, 0.0], [0.0, s]];
            d = [-s * g[0], -s * g[1]];
            slope = d[0] * g[0] + d[1] * g[1];
        }
        let mut alpha = 1.0;
        let mut accepted = None;
        while alpha * norm(d) >= 0.1 * ro.step_tol {
            let b = [cur.x + alpha * d[0], cur.y + alpha * d[1]];
            if let Some((r, c, gn)) = eval(b, &cur, &mut solves) {
                if c <= v + 1e-4 * alpha * slope {
                    accepted = Some((r, c, gn, alpha));
                    break;
                }
            }
            alpha *= 0.5;
        }
        let Some((r, c, gnew, alpha)) = accepted else {
            stop = RefineStop::NoProgress;
            break;
        };
        let s = [alpha * d[0], alpha * d[1]];
        let y = [gnew[0] - g[0], gnew[1] - g[1]];
        let sy = s[0] * y[0] + s[1] * y[1];
        if sy > 1e-12 * norm(s) * norm(y) {
            h = bfgs_update(h, s, y, sy);
        }
        cur = r;
        v = c;
        g = gnew;
        if norm(s) < ro.step_tol {
            stop = RefineStop::StepTolerance;
            break;
        }
    }
    Ok(Refined {
        x: cur.x,
        y: cur.y,
        cost: v,
        grad_norm: norm(g),
        iterations: it,
        solves,
        stop,
        result: cur,
    })
}

/// H⁺ = (I − ρ s yᵀ) H (I − ρ y sᵀ) + ρ s sᵀ, ρ = 1/(sᵀy).
fn bfgs_update(h: [[f64; 2]; 2], s: [f64; 2], y: [f64; 2], sy: f64) -> [[f64; 2]; 2] {
    let rho = 1.0 / sy;
    let mut a = [[0.0; 2]; 2]; // I − ρ s yᵀ
    for i in 0..2 {
        for j in 0..2 {
            a[i][j] = f64::from(u8::from(i == j)) - rho * s[i] * y[j];
        }
    }
    let mut out = [[0.0; 2]; 2];
    for i in 0..2 {
        for j in 0..2 {
            let mut acc = 0.0;
            for k in 0..2 {
                for l in 0..2 {
                    acc += a[i][k] * h[k][l] * a[j][l];
                }
            }
            out[i][j] = acc + rho * s[i] * s[j];
        }
    }
    out
}
