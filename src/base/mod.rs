//! One base location end to end: reachability → quadrature rule → motion
//! solve → checks → status ([`status`]); and the time histories of a
//! solved motion ([`history`]). The entry point the grid, the refinement
//! and the CLI use.
//!
//! With a force limit (Sec. VII) the cost applies it per node, the motion
//! is constrained to max_t |φ̈| < F_max l3/I_h (base-independent, so its
//! min–max motion and feasible start are computed once here), and every
//! solution is checked on a dense uniform time grid.

pub mod history;
pub mod status;

use door_params::{Mechanism, Task};

use crate::cost::Cost;
use crate::dynamics::reach::{Limit, Reach, Reachability, Where};
use crate::dynamics::{Base, Dynamics};
use crate::limits::accel::{accel_maxima, AccelMap};
use crate::limits::force::lever;
use crate::limits::minmax::MinMax;
use crate::limits::ForceLimit;
use crate::motion::{
    NodeMaps, QuadOptions, RestEnds, Rule, SplineError, SplineKind, SplineMap, Subspace, Trajectory,
};
use crate::solve::{solve, AccelBound, Coordinates, Setup, SolveReport, SolverOptions, StopReason};

use history::sample_at;
pub use status::PointStatus;

/// Everything that can be chosen about the optimisation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Options {
    pub kind: SplineKind,
    pub quad: QuadOptions,
    pub solver: SolverOptions,
    /// Relative margin below which a base is singular (see
    /// [`crate::dynamics::reach`]).
    pub singular_tol: f64,
    /// At a base singular only at its ends, also solve with rest enforced
    /// there and report that cost beside the `singular` status.
    pub solve_singular: bool,
    /// The hand-force limit ‖F‖ ≤ F_max [N] of Sec. VII, if any.
    pub fmax: Option<f64>,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            kind: SplineKind::Quintic,
            quad: QuadOptions::default(),
            solver: SolverOptions::default(),
            singular_tol: crate::dynamics::reach::SINGULAR_TOL,
            solve_singular: true,
            fmax: None,
        }
    }
}

/// The outcome at one base.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct BaseResult {
    pub x: f64,
    pub y: f64,
    /// The optimal cost, only for status `ok`.
    pub cost: Option<f64>,
    #[serde(flatten)]
    pub status: PointStatus,
    /// The solve behind `cost` (or behind `rest_cost` for a singular base).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub report: Option<SolveReport>,
    /// Quadrature nodes used.
    pub nodes: usize,
}

impl BaseResult {
    pub fn base(&self) -> Base {
        [self.x, self.y]
    }
}

/// Everything about one base location for one model, task and option
/// set. Cheap to share across threads: it holds the model by reference and
/// immutable tables.
pub struct BaseSolver<'a, D: Dynamics> {
    dynamics: &'a D,
    opts: Options,
    reach: Reachability,
    map: SplineMap,
    free: Subspace,
    regular: NodeMaps,
    /// Rest at start, at end, at both.
    rest: [Result<Subspace, SplineError>; 3],
    limits: Option<Limits>,
}

/// The force limit's motion-only data.
struct Limits {
    force: ForceLimit,
    /// A = F_max l3/I_h [rad/s²].
    amax: f64,
    free: Feasibility,
    /// For each rest subspace that exists.
    rest: [Option<Feasibility>; 3],
}

/// One subspace under |φ̈| < A.
struct Feasibility {
    accel: AccelMap,
    min_max: MinMax,
    /// Strictly feasible, as near the single cubic as the set allows;
    /// None when even the min–max motion violates the limit.
    start: Option<Vec<f64>>,
}

impl Feasibility {
    fn new(map: &SplineMap, sub: &Subspace, amax: f64) -> Self {
        let accel = AccelMap::new(map, sub);
        let cubic = sub.project(&map.scale(&map.initial_phi()));
        let min_max = accel.min_max(&cubic);
        let start = accel.feasible_start(&min_max, &cubic, amax);
        Feasibility {
            accel,
            min_max,
            start,
        }
    }
}

/// Uniform samples of the dense check of ‖F(t)‖ ≤ F_max (plus the exact
/// maximisers of |φ̈|), and its relative slack.
pub const VERIFY_SAMPLES: usize = 2001;
pub const VERIFY_SLACK: f64 = 1e-9;

/// A line gradient tolerance below which a line-search failure is just
/// the rounding floor of a converged solve.
const ROUNDING_FLOOR_GRAD: f64 = 1e-6;

impl<'a, D: Dynamics> BaseSolver<'a, D> {
    pub fn new(dynamics: &'a D, mech: &Mechanism, task: &Task, opts: Options) -> Self {
        let map = SplineMap::new(task);
        let free = Subspace::new(&map, opts.kind, RestEnds::NONE)
            .expect("no rest conditions: always feasible");
        let rule = Rule::uniform(map.duration(), map.segments(), opts.quad.nodes_per_segment);
        let regular = NodeMaps::new(&map, &free, &rule);
        let rest = [(true, false), (false, true), (true, true)]
            .map(|(start, end)| Subspace::new(&map, opts.kind, RestEnds { start, end }));
        let mut reach = Reachability::new(mech, task);
        reach.singular_tol = opts.singular_tol;
        let limits = opts.fmax.map(|fmax| {
            let force = ForceLimit::new(fmax, dynamics.lengths(), dynamics.hinge_inertia());
            let amax = force.max_accel();
            Limits {
                force,
                amax,
                free: Feasibility::new(&map, &free, amax),
                rest: std::array::from_fn(|k| {
                    rest[k]
                        .as_ref()
                        .ok()
                        .map(|sub| Feasibility::new(&map, sub, amax))
                }),
            }
        });
        BaseSolver {
            dynamics,
            opts,
            reach,
            map,
            free,
            regular,
            rest,
            limits,
        }
    }

    /// With a force limit: the smallest F_max [N] that any motion of the
    /// spline family allows (the min–max motion's peak I_h|φ̈|/l3).
    pub fn min_fmax(&self) -> Option<f64> {
        self.limits
            .as_ref()
            .map(|l| l.force.force_for(l.free.min_max.accel))
    }

    /// The motion solve on one subspace, force-limited when asked.
    fn run_solve(
        &self,
        base: Base,
        setup: &Setup<'_>,
        feas: Option<&Feasibility>,
        warm: Option<&[f64]>,
    ) -> SolveReport {
        let window = self.reach.phi_window(&base);
        let bound = match (
            &self.limits,
            feas.and_then(|f| f.start.as_deref().map(|s| (f, s))),
        ) {
            (Some(l), Some((f, start))) => Some(AccelBound {
                accel: &f.accel,
                amax: l.amax,
                start,
            }),
            _ => None,
        };
        solve(
            self.dynamics,
            base,
            window,
            setup,
            &self.opts.solver,
            warm,
            bound,
        )
    }

    /// The dense check of a force-limited solution: ‖F(t)‖ ≤ F_max (within
    /// [`VERIFY_SLACK`]) at [`VERIFY_SAMPLES`] uniform instants and at every
    /// piece's maximiser of |φ̈|. Ok(peak ‖F‖), or why not.
    pub fn verify_force_limit(&self, base: Base, phi: &[f64]) -> Option<Result<f64, String>> {
        let l = self.limits.as_ref()?;
        let duration = self.map.duration();
        let traj = self.map.trajectory(phi);
        let n = VERIFY_SAMPLES.max(2);
        let times = (0..n)
            .map(|k| duration * k as f64 / (n - 1) as f64)
            .chain(accel_maxima(&traj, duration).into_iter().map(|m| m.0));
        let mut peak = 0.0f64;
        for t in times {
            let e = traj.eval(t);
            let s = [e[0], e[1], e[2]];
            let free = sample_at(self.dynamics, &traj, base, duration, t);
            let u = lever(&self.dynamics.jacobian(&free.theta), s[0]);
            let (lim, _) = l
                .force
                .apply_value(s[0], &free, u, self.dynamics.door_load(&s));
            let f = lim.force[0].hypot(lim.force[1]);
            if !f.is_finite() {
                return Some(Err(format!(
                    "the limited force is not finite at t = {t:.6} s"
                )));
            }
            if f > l.force.fmax * (1.0 + VERIFY_SLACK) {
                return Some(Err(format!(
                    "the dense check found ‖F‖ = {f:.9} N > F_max = {} N at t = {t:.6} s \
                     (|φ̈| = {:.9} rad/s², limit {:.9})",
                    l.force.fmax,
                    s[2].abs(),
                    l.amax
                )));
            }
            peak = peak.max(f);
        }
        Some(Ok(peak))
    }

    /// The `infeasible` status, where the limit rules out every motion.
    fn infeasible(&self) -> Option<PointStatus> {
        let l = self.limits.as_ref()?;
        if l.free.start.is_some() {
            return None;
        }
        let min_fmax = l.force.force_for(l.free.min_max.accel);
        let kind = match self.opts.kind {
            SplineKind::Quintic => "quintic",
            SplineKind::Cubic => "cubic",
        };
        let reason = format!(
            "no {kind}-spline motion with n = {} keeps ‖F‖ ≤ F_max = {} N: moving the door \
             needs |F| ≥ I_h|φ̈|/l3, the smallest peak |φ̈| these splines allow is {:.6} rad/s², \
             so the smallest F_max that would do is {} N",
            self.map.segments(),
            l.force.fmax,
            l.free.min_max.accel,
            round_up(min_fmax)
        );
        Some(PointStatus::Infeasible { reason, min_fmax })
    }

    pub fn options(&self) -> &Options {
        &self.opts
    }
    pub fn reachability(&self) -> &Reachability {
        &self.reach
    }
    pub fn spline(&self) -> &SplineMap {
        &self.map
    }
    pub fn dynamics(&self) -> &D {
        self.dynamics
    }
    /// The motion of a report (Φ in physical units).
    pub fn trajectory(&self, phi: &[f64]) -> Trajectory {
        self.map.trajectory(phi)
    }

    /// The quadrature nodes for a usable base: Ok(None) for the shared
    /// regular table, Err(nodes per piece needed) where no rule within the
    /// cap resolves the interior spike.
    fn node_maps(&self, margins: [f64; 2], interior: f64) -> Result<Option<NodeMaps>, f64> {
        let q = &self.opts.quad;
        if q.is_regular(margins, interior) {
            return Ok(None);
        }
        match q.rule(self.map.duration(), self.map.segments(), margins, interior) {
            Some(rule) => Ok(Some(NodeMaps::new(&self.map, &self.free, &rule))),
            None => Err((q.interior_factor / interior).ceil()),
        }
    }

    /// Solves the motion at `base`, optionally warm-started from a
    /// neighbour's `report.x`. Never panics.
    pub fn solve_at(&self, base: Base, warm: Option<&[f64]>) -> BaseResult {
        let result = |status, cost, report, nodes| BaseResult {
            x: base[0],
            y: base[1],
            cost,
            status,
            report,
            nodes,
        };
        if !(base[0].is_finite() && base[1].is_finite()) {
            let reason = "the base coordinates are not finite".to_owned();
            return result(PointStatus::Unreachable { reason }, None, None, 0);
        }
        match self.reach.check(&base) {
            Reach::Unreachable { excess, limit } => {
                let what = match limit {
                    Limit::Stretched => "farther than l1 + l2",
                    Limit::Folded => "nearer than |l1 − l2|",
                };
                let reason =
                    format!("part of the knob's arc is {what} from the base (by {excess:.3e} m)");
                result(PointStatus::Unreachable { reason }, None, None, 0)
            }
            Reach::Singular { at } => self.singular(base, &at, result),
            Reach::Usable {
                margins, interior, ..
            } => {
                // No motion at all is feasible: that outranks anything else.
                if let Some(status) = self.infeasible() {
                    return result(status, None, None, 0);
                }
                let own = match self.node_maps(margins, interior) {
                    Ok(own) => own,
                    Err(need) => {
                        let reason = format!(
                            "the knob passes within {:.2e} m of the arm's reach limit mid-motion: \
                             resolving that torque spike needs ~{need} nodes per piece, above \
                             the cap of {}",
                            interior * self.reach.reach_max(),
                            self.opts.quad.max_nodes_per_segment
                        );
                        return result(PointStatus::Unresolved { reason }, None, None, 0);
                    }
                };
                let maps = own.as_ref().unwrap_or(&self.regular);
                let setup = Setup {
                    map: &self.map,
                    sub: &self.free,
                    maps,
                    limit: self.limits.as_ref().map(|l| &l.force),
                };
                let feas = self.limits.as_ref().map(|l| &l.free);
                let rep = self.run_solve(base, &setup, feas, warm);
                let nodes = maps.len();
                let verdict =
                    classify(&rep).or_else(|| match self.verify_force_limit(base, &rep.phi) {
                        Some(Err(why)) => Some(why),
                        _ => None,
                    });
                match verdict {
                    None => {
                        let cost = rep.cost;
                        result(PointStatus::Ok, cost, Some(rep), nodes)
                    }
                    Some(reason) => result(PointStatus::Failed { reason }, None, Some(rep), nodes),
                }
            }
        }
    }

    fn singular(
        &self,
        base: Base,
        at: &[(Where, Limit)],
        result: impl Fn(PointStatus, Option<f64>, Option<SolveReport>, usize) -> BaseResult,
    ) -> BaseResult {
        let names: Vec<String> = at
            .iter()
            .map(|(w, l)| {
                let w = match w {
                    Where::Start => "at t = 0",
                    Where::End => "at t = T",
                    Where::Interior => "mid-motion",
                };
                let l = match l {
                    Limit::Stretched => "stretched",
                    Limit::Folded => "folded",
                };
                format!("{l} {w}")
            })
            .collect();
        let mut reason = format!("the arm is {}", names.join(" and "));
        let interior = at.iter().any(|(w, _)| *w == Where::Interior);
        let rest = RestEnds {
            start: at.iter().any(|(w, _)| *w == Where::Start),
            end: at.iter().any(|(w, _)| *w == Where::End),
        };
        // Folded with l1 = l2 puts the knob on the base: θ1 is undefined there.
        let through_base =
            self.reach.folds_to_zero() && at.iter().any(|(_, l)| *l == Limit::Folded);
        if through_base {
            reason.push_str(" (the knob passes through the base, θ1 is undefined)");
        }
        if interior || through_base || !self.opts.solve_singular || !rest.any() {
            let status = PointStatus::Singular {
                reason,
                rest_cost: None,
            };
            return result(status, None, None, 0);
        }
        let idx = match (rest.start, rest.end) {
            (true, false) => 0,
            (false, true) => 1,
            _ => 2,
        };
        let sub = match &self.rest[idx] {
            Ok(s) => s,
            Err(e) => {
                reason.push_str(&format!("; {e}"));
                let status = PointStatus::Singular {
                    reason,
                    rest_cost: None,
                };
                return result(status, None, None, 0);
            }
        };
        // The rest conditions make the integrand smooth at the singular end,
        // so no grading (which would put nodes where θ2 ≈ 0 loses precision).
        let q = &self.opts.quad;
        let rule = Rule::uniform(
            self.map.duration(),
            self.map.segments(),
            q.near_nodes_per_segment,
        );
        let feas = self.limits.as_ref().and_then(|l| l.rest[idx].as_ref());
        if let (Some(l), Some(f)) = (&self.limits, feas) {
            if f.start.is_none() {
                reason.push_str(&format!(
                    "; no motion resting there keeps ‖F‖ ≤ F_max = {} N (that needs F_max ≥ {} N)",
                    l.force.fmax,
                    round_up(l.force.force_for(f.min_max.accel))
                ));
                let status = PointStatus::Singular {
                    reason,
                    rest_cost: None,
                };
                return result(status, None, None, 0);
            }
        }
        let maps = NodeMaps::new(&self.map, sub, &rule);
        let setup = Setup {
            map: &self.map,
            sub,
            maps: &maps,
            limit: self.limits.as_ref().map(|l| &l.force),
        };
        let rep = self.run_solve(base, &setup, feas, None);
        let verdict = classify(&rep).or_else(|| match self.verify_force_limit(base, &rep.phi) {
            Some(Err(why)) => Some(why),
            _ => None,
        });
        let rest_cost = match &verdict {
            None => rep.cost,
            Some(_) => None,
        };
        match (&verdict, rest_cost) {
            (_, Some(_)) => {
                reason.push_str("; rest_cost is the optimum with φ̈ = φ⃛ = 0 at the singular end(s)")
            }
            (Some(why), None) => reason.push_str(&format!(
                "; the solve with rest at the singular end(s) has no usable result: {why}"
            )),
            (None, None) => {
                reason.push_str("; the solve with rest at the singular end(s) did not converge")
            }
        }
        let status = PointStatus::Singular { reason, rest_cost };
        result(status, None, Some(rep), maps.len())
    }

    /// J and ∂J/∂(x_b, y_b) at `base` for the motion of `report` (fixed Φ),
    /// with the rule the base itself would use. None where the base is not
    /// usable or the motion leaves the reachable window there.
    pub fn base_partials(&self, base: Base, report: &SolveReport) -> Option<(f64, [f64; 2])> {
        let Reach::Usable {
            margins, interior, ..
        } = self.reach.check(&base)
        else {
            return None;
        };
        if report.x.len() != self.free.dim() {
            return None;
        }
        let own = self.node_maps(margins, interior).ok()?;
        let maps = own.as_ref().unwrap_or(&self.regular);
        let window = self.reach.phi_window(&base);
        let coords = Coordinates {
            n_knots: self.free.n_knots(),
            final_angle: self.map.final_angle(),
        };
        let mut y = vec![0.0; self.free.dim()];
        let mut s = vec![0.0; coords.n_knots + 1];
        coords.to_y(&report.x, &mut y, &mut s);
        Cost {
            kernel: self.dynamics,
            base,
            maps,
            window,
            limit: self.limits.as_ref().map(|l| &l.force),
        }
        .base_partials(&y)
    }
}

/// A force in N for a message, rounded up at 1e−4 N so that it does.
fn round_up(f: f64) -> String {
    format!("{:.4}", (f * 1e4).ceil() / 1e4)
}

/// None for a usable solve, else why not.
fn classify(rep: &SolveReport) -> Option<String> {
    if rep.cost.is_none() {
        return Some(format!("no finite cost: {}", rep.stop));
    }
    match &rep.stop {
        s if s.converged() => None,
        StopReason::LineSearchFailure(_)
            if rep.grad_norm.is_some_and(|g| g < ROUNDING_FLOOR_GRAD) =>
        {
            None
        }
        StopReason::MaxIterations => Some(format!(
            "iteration limit ({}) reached, gradient norm {:.2e}",
            rep.iterations,
            rep.grad_norm.unwrap_or(f64::NAN)
        )),
        other => Some(other.to_string()),
    }
}
