//! Quasi-Newton search for the door motion at one base (Sec. IV-A): argmin's
//! L-BFGS with a More–Thuente line search on a problem that implements
//! `CostFunction`/`Gradient`.
//!
//! The ordering constraint 0 ≤ φ1 ≤ … ≤ φ_{n−1} ≤ φ_T is built into the
//! coordinates: the n knot gaps are φ_T·softmax(v) with v_0 = 0, so every
//! point the solver can visit satisfies it (an active constraint is a gap
//! driven towards 0). The cost is divided by its value at the start so the
//! tolerances are relative.

use std::cell::{Cell, RefCell};

use argmin::core::{
    CostFunction, Error as ArgminError, Executor, Gradient, State, TerminationReason,
    TerminationStatus,
};
use argmin::solver::linesearch::MoreThuenteLineSearch;
use argmin::solver::quasinewton::LBFGS;

use crate::cost::{Cost, NodeMaps};
use crate::dynamics::{Base, Dynamics};
use crate::spline::{dot, SplineMap, Subspace};
use nalgebra::DMatrix;

/// Stopping criteria and L-BFGS settings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SolverOptions {
    /// Stop when ‖∇(J/J₀)‖ falls below this.
    pub grad_tol: f64,
    /// Stop when |ΔJ|/J₀ between iterations falls below this.
    pub cost_tol: f64,
    pub max_iters: u64,
    /// L-BFGS history length.
    pub memory: usize,
}

impl Default for SolverOptions {
    fn default() -> Self {
        SolverOptions {
            grad_tol: 1e-9,
            cost_tol: 1e-14,
            max_iters: 400,
            memory: 10,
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
    /// Anything else argmin reported.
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
    /// Cost and gradient calls made by argmin.
    pub cost_evals: u64,
    pub grad_evals: u64,
    /// Passes of the model over all nodes behind those calls (one pass
    /// gives cost and gradient, cached for the paired call); the start,
    /// preconditioner and final checks add a few more.
    pub evaluations: u64,
    /// ‖∇(J/J₀)‖ in solver coordinates at the end.
    pub grad_norm: Option<f64>,
    pub stop: StopReason,
}

/// Everything a solve needs besides the model and the base.
pub struct Setup<'a> {
    pub map: &'a SplineMap,
    pub sub: &'a Subspace,
    pub maps: &'a NodeMaps,
}

/// The change of coordinates x = [v_1..v_{n−1}; w] ↔ y = [knots; w].
#[derive(Clone, Copy, Debug)]
pub struct Coordinates {
    pub n_knots: usize,
    pub final_angle: f64,
}

impl Coordinates {
    /// y from x, and the softmax weights s_0..s_{n−1} (scratch of length n).
    pub fn to_y(&self, x: &[f64], y: &mut [f64], s: &mut [f64]) {
        let nk = self.n_knots;
        let vmax = x[..nk].iter().fold(0.0f64, |a, &b| a.max(b));
        s[0] = (-vmax).exp();
        for k in 0..nk {
            s[k + 1] = (x[k] - vmax).exp();
        }
        let sum: f64 = s.iter().sum();
        s.iter_mut().for_each(|v| *v /= sum);
        let mut acc = 0.0;
        for j in 0..nk {
            acc += s[j];
            y[j] = self.final_angle * acc;
        }
        y[nk..].copy_from_slice(&x[nk..]);
    }

    /// ∂J/∂x from ∂J/∂y, given the softmax weights and the knots in y.
    pub fn pull_back(&self, y: &[f64], s: &[f64], gy: &[f64], gx: &mut [f64]) {
        let nk = self.n_knots;
        // ∂knot_j/∂v_l = [l < j]·g_l − s_l·knot_j, with knot_j = y[j−1].
        for l in 1..=nk {
            let gl = self.final_angle * s[l];
            let mut acc = 0.0;
            for j in 1..=nk {
                let mut dk = -s[l] * y[j - 1];
                if l < j {
                    dk += gl;
                }
                acc += gy[j - 1] * dk;
            }
            gx[l - 1] = acc;
        }
        gx[nk..].copy_from_slice(&gy[nk..]);
    }

    /// dy/dx (row-major dim×dim) at x, given y and the softmax weights.
    pub fn jacobian(&self, y: &[f64], s: &[f64]) -> Vec<f64> {
        let nk = self.n_knots;
        let d = y.len();
        let mut k = vec![0.0; d * d];
        for j in 1..=nk {
            for l in 1..=nk {
                let mut v = -s[l] * y[j - 1];
                if l < j {
                    v += self.final_angle * s[l];
                }
                k[(j - 1) * d + (l - 1)] = v;
            }
        }
        for a in nk..d {
            k[a * d + a] = 1.0;
        }
        k
    }

    /// x from y (knots strictly ordered inside (0, φ_T), else clamped).
    pub fn to_x(&self, y: &[f64]) -> Vec<f64> {
        let nk = self.n_knots;
        let floor = 1e-12 * self.final_angle;
        let mut prev = 0.0;
        let mut gaps = Vec::with_capacity(nk + 1);
        for &k in &y[..nk] {
            gaps.push((k - prev).max(floor));
            prev = k;
        }
        gaps.push((self.final_angle - prev).max(floor));
        let mut x: Vec<f64> = gaps[1..].iter().map(|g| (g / gaps[0]).ln()).collect();
        x.extend_from_slice(&y[nk..]);
        x
    }
}

/// J/J₀ and its gradient in solver coordinates, or None off the window.
fn eval_x<D: Dynamics>(
    cost: &Cost<'_, D>,
    coords: &Coordinates,
    inv_scale: f64,
    x: &[f64],
    sc: &mut Scratch,
    gx: &mut [f64],
) -> Option<f64> {
    let Scratch { y, s, gy } = sc;
    coords.to_y(x, y, s);
    let j = cost.value_grad(y, gy)?;
    coords.pull_back(y, s, gy, gx);
    gx.iter_mut().for_each(|g| *g *= inv_scale);
    Some(j * inv_scale)
}

/// The argmin problem: J/J₀ in solver coordinates, cost and gradient
/// computed together and cached, since More–Thuente asks for both at each
/// trial point.
struct Problem<'a, D: Dynamics> {
    cost: Cost<'a, D>,
    coords: Coordinates,
    inv_scale: f64,
    /// x = x0 + T z: the solver moves in z, preconditioned by T.
    x0: Vec<f64>,
    t: Vec<f64>,
    scratch: RefCell<Scratch>,
    cache: RefCell<Option<Evaluation>>,
    kernel_passes: &'a Cell<u64>,
}

/// (z, J/J₀, ∂/∂z) of the last evaluation.
type Evaluation = (Vec<f64>, f64, Vec<f64>);

struct Scratch {
    y: Vec<f64>,
    s: Vec<f64>,
    gy: Vec<f64>,
}

impl Scratch {
    fn new(dim: usize, n_knots: usize) -> Self {
        Scratch {
            y: vec![0.0; dim],
            s: vec![0.0; n_knots + 1],
            gy: vec![0.0; dim],
        }
    }
}

/// Scaled cost returned where the motion has no cost: a wall the line
/// search backs away from (J/J₀ is O(1) elsewhere).
const WALL: f64 = 1e12;

impl<D: Dynamics> Problem<'_, D> {
    fn x_of(&self, z: &[f64]) -> Vec<f64> {
        x_of_z(&self.x0, &self.t, z)
    }

    fn eval(&self, z: &[f64]) -> (f64, Vec<f64>) {
        if let Some((cz, c, g)) = self.cache.borrow().as_ref() {
            if cz.as_slice() == z {
                return (*c, g.clone());
            }
        }
        self.kernel_passes.set(self.kernel_passes.get() + 1);
        let x = self.x_of(z);
        let d = z.len();
        let mut gx = vec![0.0; d];
        let c = eval_x(
            &self.cost,
            &self.coords,
            self.inv_scale,
            &x,
            &mut self.scratch.borrow_mut(),
            &mut gx,
        )
        .unwrap_or_else(|| {
            gx.iter_mut().for_each(|g| *g = 0.0);
            WALL
        });
        // ∂/∂z = Tᵀ ∂/∂x.
        let gz: Vec<f64> = (0..d)
            .map(|b| (0..d).map(|a| self.t[a * d + b] * gx[a]).sum())
            .collect();
        *self.cache.borrow_mut() = Some((z.to_vec(), c, gz.clone()));
        (c, gz)
    }
}

impl<D: Dynamics> CostFunction for Problem<'_, D> {
    type Param = Vec<f64>;
    type Output = f64;
    fn cost(&self, x: &Vec<f64>) -> Result<f64, ArgminError> {
        Ok(self.eval(x).0)
    }
}

impl<D: Dynamics> Gradient for Problem<'_, D> {
    type Param = Vec<f64>;
    type Gradient = Vec<f64>;
    fn gradient(&self, x: &Vec<f64>) -> Result<Vec<f64>, ArgminError> {
        Ok(self.eval(x).1)
    }
}

/// Minimises J over the motion at one base, from `start` (solver
/// coordinates of a previous report, e.g. a neighbour's) or from the
/// single cubic. Never panics; a failure is a [`StopReason`].
pub fn solve<D: Dynamics>(
    dynamics: &D,
    base: Base,
    window: (f64, f64),
    setup: &Setup<'_>,
    opts: &SolverOptions,
    start: Option<&[f64]>,
) -> SolveReport {
    let coords = Coordinates {
        n_knots: setup.sub.n_knots(),
        final_angle: setup.map.final_angle(),
    };
    let make_cost = || Cost {
        dynamics,
        base,
        maps: setup.maps,
        window,
    };
    let cost = make_cost();
    let dim = setup.sub.dim();
    let cold = || {
        let phi_hat = setup.map.scale(&setup.map.initial_phi());
        coords.to_x(&setup.sub.project(&phi_hat))
    };
    let y_of = |x: &[f64]| {
        let mut y = vec![0.0; dim];
        let mut s = vec![0.0; coords.n_knots + 1];
        coords.to_y(x, &mut y, &mut s);
        y
    };
    let phi_of = |x: &[f64]| setup.map.unscale(&setup.sub.phi_hat(&y_of(x)));

    // A warm start is used only if it is feasible and no worse than the cubic.
    let mut x0 = cold();
    // A start needs a finite gradient too: the model's derivatives can
    // overflow where its value does not (θ2 → 0 at a singular end).
    let mut gscratch = vec![0.0; dim];
    let mut feasible = |x: &[f64]| cost.value_grad(&y_of(x), &mut gscratch);
    let mut j0 = feasible(&x0);
    if let Some(w) = start.filter(|w| w.len() == dim) {
        if let Some(jw) = feasible(w) {
            if j0.is_none_or(|j| jw < j) {
                x0 = w.to_vec();
                j0 = Some(jw);
            }
        }
    }
    let passes = Cell::new(0u64);
    let report = |x: Vec<f64>, cost: Option<f64>, stop, it, ce, ge, gn| SolveReport {
        cost,
        phi: phi_of(&x),
        x,
        iterations: it,
        cost_evals: ce,
        grad_evals: ge,
        evaluations: passes.get(),
        grad_norm: gn,
        stop,
    };
    let Some(j0) = j0 else {
        return report(x0, None, StopReason::InfeasibleStart, 0, 1, 0, None);
    };
    if dim == 0 || j0 == 0.0 {
        return report(
            x0,
            Some(j0),
            StopReason::NoFreeParameters,
            0,
            1,
            0,
            Some(0.0),
        );
    }

    // L-BFGS restarts from its best point (with fresh memory) after a
    // line-search failure, as long as that failure followed progress.
    let (mut x, mut j, mut it, mut ce, mut ge) = (x0, j0, 0u64, 1u64, 0u64);
    let mut stop;
    let mut restarts = 0;
    loop {
        let t = preconditioner(&make_cost(), &coords, &x, 1.0 / j0);
        let t_used = t.clone();
        let problem = Problem {
            cost: make_cost(),
            coords,
            inv_scale: 1.0 / j0,
            x0: x.clone(),
            t,
            scratch: RefCell::new(Scratch::new(dim, coords.n_knots)),
            cache: RefCell::new(None),
            kernel_passes: &passes,
        };
        let solver = LBFGS::new(MoreThuenteLineSearch::new(), opts.memory.max(1))
            .with_tolerance_grad(opts.grad_tol.max(0.0))
            .and_then(|s| s.with_tolerance_cost(opts.cost_tol.max(0.0)));
        let solver = match solver {
            Ok(s) => s,
            Err(e) => {
                stop = StopReason::Failed(e.to_string());
                break;
            }
        };
        let left = opts.max_iters.saturating_sub(it);
        let run = Executor::new(problem, solver)
            .configure(|st| st.param(vec![0.0; dim]).max_iters(left).counting(true))
            .run();
        let res = match run {
            Ok(r) => r,
            Err(e) => {
                stop = StopReason::Failed(e.to_string());
                break;
            }
        };
        let state = res.state();
        let count = |k: &str| state.counts.get(k).copied().unwrap_or(0);
        ce += count("cost_count");
        ge += count("gradient_count");
        it += state.get_iter();
        let improved = state.get_best_cost() * j0 < j;
        if let Some(b) = state.get_best_param() {
            if improved {
                x = x_of_z(&x, &t_used, b);
                j = state.get_best_cost() * j0;
            }
        }
        stop = match &state.termination_status {
            TerminationStatus::Terminated(TerminationReason::MaxItersReached) => {
                StopReason::MaxIterations
            }
            TerminationStatus::Terminated(TerminationReason::SolverConverged) => {
                StopReason::ConvergedCost
            }
            TerminationStatus::Terminated(TerminationReason::SolverExit(m))
                if m.contains("Line search") =>
            {
                StopReason::LineSearchFailure(m.clone())
            }
            other => StopReason::Failed(other.to_string()),
        };
        let retry = matches!(stop, StopReason::LineSearchFailure(_))
            && improved
            && restarts < MAX_RESTARTS
            && it < opts.max_iters;
        if !retry {
            break;
        }
        restarts += 1;
    }
    // Re-evaluate the reported point exactly (never trust a cached scaled value).
    let cost = make_cost();
    let mut gx = vec![0.0; dim];
    let mut sc = Scratch::new(dim, coords.n_knots);
    match eval_x(&cost, &coords, 1.0 / j0, &x, &mut sc, &mut gx) {
        Some(scaled) => {
            let gn = gx.iter().map(|v| v * v).sum::<f64>().sqrt();
            if stop == StopReason::ConvergedCost && gn < opts.grad_tol {
                stop = StopReason::ConvergedGradient;
            }
            report(x, Some(scaled * j0), stop, it, ce, ge, Some(gn))
        }
        // The best point had a finite cost; only its gradient can fail.
        None => {
            let stop = StopReason::Failed("non-finite gradient at the solution".into());
            report(x, Some(j), stop, it, ce, ge, None)
        }
    }
}

fn x_of_z(x0: &[f64], t: &[f64], z: &[f64]) -> Vec<f64> {
    let d = z.len();
    (0..d)
        .map(|a| x0[a] + dot(&t[a * d..(a + 1) * d], z))
        .collect()
}

/// T with Tᵀ H T ≈ I for the Gauss–Newton Hessian H of J/J₀ in x at x0
/// (T = L⁻ᵀ, H = L Lᵀ). J is close to quadratic in the motion (τ is
/// affine in φ̈), so the first quasi-Newton step is nearly a Newton step
/// and the stiff boundary-layer directions near S stop dominating the
/// iteration count. Falls back to the identity if H is not usable.
fn preconditioner<D: Dynamics>(
    cost: &Cost<'_, D>,
    coords: &Coordinates,
    x0: &[f64],
    inv_scale: f64,
) -> Vec<f64> {
    let d = x0.len();
    let identity = || {
        let mut t = vec![0.0; d * d];
        (0..d).for_each(|a| t[a * d + a] = 1.0);
        t
    };
    let mut y = vec![0.0; d];
    let mut s = vec![0.0; coords.n_knots + 1];
    coords.to_y(x0, &mut y, &mut s);
    let Some(hy) = cost.gauss_newton(&y) else {
        return identity();
    };
    let k = DMatrix::from_row_slice(d, d, &coords.jacobian(&y, &s));
    let hy = DMatrix::from_row_slice(d, d, &hy) * inv_scale;
    let mut hx = k.transpose() * hy * &k;
    let trace = hx.trace();
    if !(trace.is_finite() && trace > 0.0) {
        return identity();
    }
    for a in 0..d {
        hx[(a, a)] += 1e-10 * trace / d as f64;
    }
    let Some(ch) = hx.cholesky() else {
        return identity();
    };
    // T = L⁻ᵀ: solve Lᵀ T = I.
    let lt = ch.l().transpose();
    match lt.solve_upper_triangular(&DMatrix::identity(d, d)) {
        Some(t) if t.iter().all(|v| v.is_finite()) => {
            (0..d * d).map(|i| t[(i / d, i % d)]).collect()
        }
        _ => identity(),
    }
}

/// How often a solve restarts L-BFGS after a line-search failure.
const MAX_RESTARTS: usize = 3;
