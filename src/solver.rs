//! Quasi-Newton search for the door motion at one base (Sec. IV-A): argmin's
//! L-BFGS with a More–Thuente line search on a problem that implements
//! `CostFunction`/`Gradient`.
//!
//! The ordering constraint 0 ≤ φ1 ≤ … ≤ φ_{n−1} ≤ φ_T is built into the
//! coordinates: the n knot gaps are φ_T·softmax(v) with v_0 = 0, so every
//! point the solver can visit satisfies it (an active constraint is a gap
//! driven towards 0). The cost is divided by its value at the start so the
//! tolerances are relative.
//!
//! The Sec. VII constraint max_t |φ̈| < A ([`AccelBound`]) is kept by an
//! interior-point method: L-BFGS on J/J₀ + μB, μ decreasing over
//! warm-started stages. B is the log barrier of |φ̈| < A at a set of
//! instants (smooth: φ̈ there is affine in y); after each stage the exact
//! per-piece maximisers of |φ̈| join that set ([`crate::feasible`]). A
//! trial point whose exact max |φ̈| is not below A has no value, so the
//! line search backs off and every iterate is strictly feasible, between
//! the instants too.

// Negated comparisons are deliberate: NaN must fail them.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use std::cell::{Cell, RefCell};

use argmin::core::{
    CostFunction, Error as ArgminError, Executor, Gradient, State, TerminationReason,
    TerminationStatus,
};
use argmin::solver::linesearch::MoreThuenteLineSearch;
use argmin::solver::quasinewton::LBFGS;

use crate::cost::{Cost, NodeMaps};
use crate::dynamics::{Base, Dynamics};
use crate::feasible::{AccelMap, Samples};
use crate::spline::{dot, SplineMap, Subspace};
use nalgebra::{DMatrix, DVector};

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

/// The Sec. VII constraint on the motion: max_t |φ̈(t)| < `amax`.
#[derive(Clone, Copy, Debug)]
pub struct AccelBound<'a> {
    pub accel: &'a AccelMap,
    /// A = F_max l3 / I_h [rad/s²].
    pub amax: f64,
    /// A strictly feasible start (subspace coordinates y): the cold start.
    pub start: &'a [f64],
}

/// Barrier weights: from `MU_START`, times `MU_FACTOR` per stage, down to
/// `MU_END` (relative to J/J₀ ≈ 1, so the barrier's bias on J is about
/// n·MU_END relative).
const MU_START: f64 = 1e-3;
const MU_FACTOR: f64 = 1e-2;
const MU_END: f64 = 1e-9;
/// BFGS runs per bounded stage at most, each after an exchange that found
/// the exact max of |φ̈| above the sampled one.
const BFGS_ROUNDS: usize = 4;
/// Gradient tolerance of the stages before the last.
const STAGE_GRAD_TOL: f64 = 1e-6;

/// Points count as feasible only with max |φ̈| < A·WALL_MARGIN, so that an
/// instant added at a maximiser is strictly inside the barrier's domain.
const WALL_MARGIN: f64 = 1.0 - 1e-12;
/// Uniform barrier instants per piece at the start of a bounded solve.
const BARRIER_SAMPLES: usize = 8;
/// Extra final-μ stages while the exact maximum of |φ̈| exceeds the
/// sampled one by more than EXCHANGE_TOL·A (feasibility never depends on
/// it: the wall is the exact maximum; only how close to the limit the
/// optimum may go does).
const EXTRA_FINAL_STAGES: usize = 2;
const EXCHANGE_TOL: f64 = 1e-8;
/// A bounded solve may take this many times `max_iters` iterations in
/// all: several barrier stages, each a few BFGS runs.
const BOUNDED_ITERS: u64 = 2;

/// The barrier term of an evaluation: the exact maxima (the wall), the
/// barrier's instants, A and μ.
type Barrier<'a> = Option<(&'a AccelMap, &'a Samples, f64, f64)>;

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

/// J/J₀ (+ μB) and its gradient in solver coordinates, or None off the
/// window or outside the barrier's domain.
fn eval_x<D: Dynamics>(
    cost: &Cost<'_, D>,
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
    if let Some((am, samples, amax, mu)) = barrier {
        // First: it is cheap, and outside its domain the model is not needed.
        if !(am.max_abs(y) < amax * WALL_MARGIN) {
            return None;
        }
        let mut gb = vec![0.0; y.len()];
        let b = samples.barrier(y, amax, &mut gb)?;
        extra = Some((mu * b, gb, mu));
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

/// The argmin problem: J/J₀ in solver coordinates, cost and gradient
/// computed together and cached, since More–Thuente asks for both at each
/// trial point.
struct Problem<'a, D: Dynamics> {
    cost: Cost<'a, D>,
    coords: Coordinates,
    inv_scale: f64,
    barrier: Barrier<'a>,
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
            self.barrier,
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
    solve_bounded(dynamics, base, window, setup, opts, start, None)
}

/// [`solve`] subject to max_t |φ̈| < A when `bound` is given (the model is
/// then normally [`crate::force_limit::ForceLimited`]): a start must be
/// strictly feasible, the cold start is `bound.start`, and the reported
/// cost is J itself, without the barrier.
pub fn solve_bounded<D: Dynamics>(
    dynamics: &D,
    base: Base,
    window: (f64, f64),
    setup: &Setup<'_>,
    opts: &SolverOptions,
    start: Option<&[f64]>,
    bound: Option<AccelBound<'_>>,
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
    let cold = || match &bound {
        Some(b) => coords.to_x(b.start),
        None => {
            let phi_hat = setup.map.scale(&setup.map.initial_phi());
            coords.to_x(&setup.sub.project(&phi_hat))
        }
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
    let mut feasible = |x: &[f64]| {
        let y = y_of(x);
        if let Some(b) = &bound {
            if !(b.accel.max_abs(&y) < b.amax * WALL_MARGIN) {
                return None;
            }
        }
        cost.value_grad(&y, &mut gscratch)
    };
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

    // Barrier stages (one stage with μ = 0 without a bound).
    let mut mus = Vec::new();
    if bound.is_some() {
        let mut mu = MU_START;
        while mu > MU_END * (1.0 + 1e-9) {
            mus.push(mu);
            mu *= MU_FACTOR;
        }
        mus.push(MU_END);
    } else {
        mus.push(0.0);
    }
    let mut samples = bound.as_ref().map(|b| {
        let mut s = b.accel.samples(BARRIER_SAMPLES);
        b.accel
            .add_samples(&mut s, &b.accel.argmax_points(&y_of(&x0)));
        s
    });

    // Adds the exact maximisers at x to the instants; returns by how much
    // the exact max exceeded the sampled one there.
    let exchange = |samples: &mut Option<Samples>, x: &[f64]| -> f64 {
        match (&bound, samples.as_mut()) {
            (Some(b), Some(s)) => {
                let y = y_of(x);
                let gap = b.accel.max_abs(&y) - s.max_abs(&y);
                b.accel.add_samples(s, &b.accel.argmax_points(&y));
                gap
            }
            _ => 0.0,
        }
    };
    let (mut x, mut it, mut ce, mut ge) = (x0, 0u64, 1u64, 0u64);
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
        if let Some(b) = &bound {
            // Bounded: dense BFGS, with the instants refreshed between runs.
            for _round in 0..BFGS_ROUNDS {
                let barrier: Barrier<'_> = samples.as_ref().map(|s| (b.accel, s, b.amax, mu));
                let f = |x: &[f64], gx: &mut [f64]| {
                    passes.set(passes.get() + 1);
                    let mut sc = Scratch::new(dim, coords.n_knots);
                    eval_x(&make_cost(), &coords, 1.0 / j0, barrier, x, &mut sc, gx)
                };
                let t = preconditioner(&make_cost(), &coords, &x, 1.0 / j0, barrier);
                let left = (BOUNDED_ITERS * opts.max_iters).saturating_sub(it);
                let Some(run) = bfgs(&f, &x, &t, grad_tol, opts.cost_tol, left) else {
                    failed_start = true;
                    break;
                };
                it += run.iterations;
                ce += run.evaluations;
                ge += run.evaluations;
                x = run.x;
                stop = run.stop;
                let gap = exchange(&mut samples, &x);
                if gap <= EXCHANGE_TOL * b.amax || stop == StopReason::MaxIterations {
                    break;
                }
            }
        } else {
            // L-BFGS restarts from its best point (with fresh memory) after a
            // line-search failure, as long as that failure followed progress.
            let mut restarts = 0;
            let mut j = j0;
            loop {
                let barrier: Barrier<'_> = None;
                let t = preconditioner(&make_cost(), &coords, &x, 1.0 / j0, barrier);
                let t_used = t.clone();
                let problem = Problem {
                    cost: make_cost(),
                    coords,
                    inv_scale: 1.0 / j0,
                    barrier,
                    x0: x.clone(),
                    t,
                    scratch: RefCell::new(Scratch::new(dim, coords.n_knots)),
                    cache: RefCell::new(None),
                    kernel_passes: &passes,
                };
                let solver = LBFGS::new(MoreThuenteLineSearch::new(), opts.memory.max(1))
                    .with_tolerance_grad(grad_tol.max(0.0))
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
        // Exchange: the exact maximisers join the barrier's instants; the
        // last stage runs again while they were far above the sampled max.
        let gap = exchange(&mut samples, &x);
        let again = last
            && go_on
            && bound.as_ref().is_some_and(|b| gap > EXCHANGE_TOL * b.amax)
            && extra < EXTRA_FINAL_STAGES;
        if !last && !go_on {
            break;
        }
        if again {
            extra += 1;
        } else {
            stage += 1;
        }
    }
    // Re-evaluate the reported point exactly (never trust a cached scaled
    // value): J without the barrier, the gradient of the last objective.
    let final_barrier: Barrier<'_> = match (&bound, &samples) {
        (Some(b), Some(s)) => Some((b.accel, s, b.amax, MU_END)),
        _ => None,
    };
    let cost = make_cost();
    let mut gx = vec![0.0; dim];
    let mut sc = Scratch::new(dim, coords.n_knots);
    let mut gy = vec![0.0; dim];
    let exact = cost.value_grad(&y_of(&x), &mut gy);
    let scaled = eval_x(
        &cost,
        &coords,
        1.0 / j0,
        final_barrier,
        &x,
        &mut sc,
        &mut gx,
    );
    match (exact, scaled) {
        (Some(jx), Some(_)) => {
            let gn = gx.iter().map(|v| v * v).sum::<f64>().sqrt();
            if stop == StopReason::ConvergedCost && gn < opts.grad_tol {
                stop = StopReason::ConvergedGradient;
            }
            report(x, Some(jx), stop, it, ce, ge, Some(gn))
        }
        // The best point had a finite cost; only its gradient can fail.
        (jx, _) => {
            let stop = StopReason::Failed("non-finite gradient at the solution".into());
            let j = jx.or_else(|| cost.value(&y_of(&x)));
            report(x, j, stop, it, ce, ge, None)
        }
    }
}

/// x ↦ value, with the gradient written into the second argument.
type Objective<'a> = dyn Fn(&[f64], &mut [f64]) -> Option<f64> + 'a;

/// The end of one [`bfgs`] run.
struct BfgsRun {
    x: Vec<f64>,
    iterations: u64,
    evaluations: u64,
    stop: StopReason,
}

/// Dense BFGS with Armijo backtracking, for the bounded stages (small
/// dimension). Near an active limit the quasi-Newton step usually lands
/// past the barrier's singularity; More–Thuente then spends many
/// evaluations bracketing valueless points for a short step, where plain
/// backtracking from the full step does it in a few. `t` is the
/// preconditioner: the first inverse-Hessian guess is T Tᵀ. None when the
/// start has no value.
fn bfgs(
    f: &Objective<'_>,
    x0: &[f64],
    t: &[f64],
    grad_tol: f64,
    cost_tol: f64,
    max_iters: u64,
) -> Option<BfgsRun> {
    let d = x0.len();
    let tm = DMatrix::from_row_slice(d, d, t);
    let h0 = &tm * tm.transpose();
    let mut h = h0.clone();
    let mut x = x0.to_vec();
    let mut g = vec![0.0; d];
    let mut fx = f(&x, &mut g)?;
    let mut evaluations = 1;
    let mut gn = vec![0.0; d];
    let mut xn = vec![0.0; d];
    let mut calm = 0;
    for iteration in 0..max_iters {
        let gv = DVector::from_column_slice(&g);
        if gv.norm() < grad_tol {
            let stop = StopReason::ConvergedGradient;
            return Some(BfgsRun {
                x,
                iterations: iteration,
                evaluations,
                stop,
            });
        }
        let mut p = -(&h * &gv);
        let mut slope = p.dot(&gv);
        if !(slope < 0.0) {
            h = h0.clone();
            p = -(&h * &gv);
            slope = p.dot(&gv);
        }
        let mut alpha = 1.0;
        let mut accepted = None;
        for _ in 0..60 {
            for k in 0..d {
                xn[k] = x[k] + alpha * p[k];
            }
            evaluations += 1;
            if let Some(fnew) = f(&xn, &mut gn) {
                if fnew <= fx + 1e-4 * alpha * slope {
                    accepted = Some(fnew);
                    break;
                }
            }
            alpha *= 0.5;
        }
        let Some(fnew) = accepted else {
            let stop = StopReason::LineSearchFailure("backtracking found no decrease".into());
            return Some(BfgsRun {
                x,
                iterations: iteration,
                evaluations,
                stop,
            });
        };
        let s = DVector::from_fn(d, |k, _| xn[k] - x[k]);
        let y = DVector::from_fn(d, |k, _| gn[k] - g[k]);
        let sy = s.dot(&y);
        if sy > 1e-12 * s.norm() * y.norm() {
            let rho = 1.0 / sy;
            let hy = &h * &y;
            let yhy = y.dot(&hy);
            h += (&s * s.transpose()) * (rho * (1.0 + rho * yhy))
                - (&hy * s.transpose() + &s * hy.transpose()) * rho;
        }
        let change = (fx - fnew).abs();
        x.copy_from_slice(&xn);
        g.copy_from_slice(&gn);
        fx = fnew;
        calm = if change <= cost_tol * fx.abs().max(1e-300) {
            calm + 1
        } else {
            0
        };
        if calm >= 2 {
            let stop = StopReason::ConvergedCost;
            return Some(BfgsRun {
                x,
                iterations: iteration + 1,
                evaluations,
                stop,
            });
        }
    }
    let stop = StopReason::MaxIterations;
    Some(BfgsRun {
        x,
        iterations: max_iters,
        evaluations,
        stop,
    })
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
    barrier: Barrier<'_>,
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
    let mut hy = DMatrix::from_row_slice(d, d, &hy) * inv_scale;
    // The barrier's stiff directions near the bound (Gauss–Newton part).
    if let Some(hb) = barrier.and_then(|(_, samples, amax, mu)| {
        samples
            .hessian(&y, amax)
            .map(|h| DMatrix::from_row_slice(d, d, &h) * mu)
    }) {
        hy += hb;
    }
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
