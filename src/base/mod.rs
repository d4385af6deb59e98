//! One base location end to end: reachability → quadrature rule → motion
//! solve → checks → status ([`status`]); the time histories of a solved
//! motion ([`history`], [`solved`]); the results as JSON. The entry point
//! the grid, the refinement, the CLI and the Python package use.
//!
//! With a force limit (Sec. VII) the cost applies it per node, the motion
//! is constrained to |K₃(t)| < F_max l3 (base-independent, so its min–max
//! motion and feasible start are computed once here), and every solution
//! is checked on a dense uniform time grid. The door stop 0 ≤ φ ≤ φ_T is
//! an active set of one: a solve that passes it is redone within it.

mod check;
pub mod history;
mod json;
mod run_json;
pub mod solved;
mod starts;
pub mod status;
mod torque;

use door_params::{ArmLimits, Mechanism, Task};

use crate::cost::Cost;
use crate::dynamics::reach::{Limit, Reach, Reachability, Where};
use crate::dynamics::{Base, Dynamics};
use crate::limits::force::lever;
use crate::limits::joints::{self, HeadingInterval, OutOfRange};
use crate::limits::minmax::MinMax;
use crate::limits::path::{accel_maxima, quantity_maxima};
use crate::limits::{check_door_stop, ForceLimit, PathBound};
use crate::motion::{
    NodeMaps, QuadOptions, RestEnds, Rule, SplineError, SplineKind, SplineMap, Subspace, Trajectory,
};
use crate::solve::{solve, Bounds, Coordinates, Setup, SolveReport, SolverOptions, StopReason};

pub use check::{Verdict, CHECK_REL, DENSE_REL, MAX_ROUNDS};
use history::sample_at;
pub use run_json::merge_json;
pub use solved::SolvedMotion;
pub use starts::{AUTO_STARTS_WITH_CLOSER, MAX_STARTS, WARPS};
pub use status::{CostGap, PointStatus};
pub use torque::TorqueInfo;
use torque::Unusable;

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
    /// Keep 0 ≤ φ(t) ≤ φ_T (the door frame and the task's end).
    pub door_stop: bool,
    /// Starts per solve, 1 to [`MAX_STARTS`] (see [`starts`]); None: 1 for
    /// a free door, [`AUTO_STARTS_WITH_CLOSER`] with a closer or friction.
    pub starts: Option<usize>,
    /// The arm's torque limits, joint ranges and base heading.
    pub arm: ArmLimits,
    /// Any heading that fits the θ1 range (its interval's middle is
    /// reported) instead of `arm.base_heading`.
    pub heading_any: bool,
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
            door_stop: true,
            starts: None,
            arm: ArmLimits::default(),
            heading_any: false,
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
    /// With a θ1 range: the base headings that keep it (the interval), and
    /// the one used.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub heading: Option<HeadingInterval>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub heading_used: Option<f64>,
    /// With torque limits: how much of them the base needs.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub torque: Option<TorqueInfo>,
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
    force: Option<ForceLimit>,
    /// The dry friction the force bound keeps in reserve [N m].
    coulomb: f64,
    /// No closer, no friction (the paper's door).
    free_door: bool,
    mech: Mechanism,
    task: Task,
    /// The path bounds of the free subspace and of each rest subspace.
    bounds: Feasibility,
    rest_bounds: [Option<Feasibility>; 3],
}

/// The force limit's motion-only data on one subspace.
struct ForceBound {
    bound: PathBound,
    min_max: MinMax,
    /// Strictly within the force bound (and the door stop, when on), as
    /// near the single cubic as the set allows; None when even the
    /// min–max motion violates the limit.
    start: Option<Vec<f64>>,
}

/// The path bounds of one subspace.
struct Feasibility {
    force: Option<ForceBound>,
    /// The door stop: the frame and the open end.
    stop: Option<[PathBound; 2]>,
    /// The single cubic in this subspace: the stop's strictly feasible
    /// start.
    cubic: Vec<f64>,
}

impl Feasibility {
    fn new(
        map: &SplineMap,
        sub: &Subspace,
        mech: &Mechanism,
        force: Option<&ForceLimit>,
        door_stop: bool,
    ) -> Self {
        let cubic = sub.project(&map.scale(&map.initial_phi()));
        let stop = door_stop.then(|| PathBound::door_stop(map, sub));
        let force = force.map(|f| {
            let bound = PathBound::force(map, sub, mech, f.fmax, f.l3, f.hinge_inertia);
            let mut min_max = bound.map.min_max(&cubic, &[]);
            // Only when the least-force motion passes the stop does the
            // min–max keep within it too.
            if let Some(stop) = &stop {
                let within = |y: &[f64]| stop.iter().all(|b| b.holds(y, 0.0));
                if !within(&min_max.y) && within(&cubic) {
                    min_max = bound.map.min_max(&cubic, stop);
                }
            }
            let start = bound.map.feasible_start(&min_max, &cubic, bound.hi);
            ForceBound {
                bound,
                min_max,
                start,
            }
        });
        Feasibility { force, stop, cubic }
    }
}

/// Uniform samples of the dense check of ‖F(t)‖ ≤ F_max (plus the exact
/// maximisers of |K₃|), and its relative slack.
pub const VERIFY_SAMPLES: usize = 2001;
pub const VERIFY_SLACK: f64 = 1e-9;
/// Uniform samples of the dense check of the door stop.
pub const STOP_SAMPLES: usize = 20001;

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
        let force = opts
            .fmax
            .map(|fmax| ForceLimit::new(fmax, dynamics.lengths(), dynamics.hinge_inertia()));
        let feas =
            |sub: &Subspace| Feasibility::new(&map, sub, mech, force.as_ref(), opts.door_stop);
        let bounds = feas(&free);
        let rest_bounds = std::array::from_fn(|k| rest[k].as_ref().ok().map(feas));
        BaseSolver {
            dynamics,
            opts,
            reach,
            map,
            free,
            regular,
            rest,
            force,
            coulomb: mech.friction_coulomb,
            free_door: mech.door_is_free(),
            mech: *mech,
            task: *task,
            bounds,
            rest_bounds,
        }
    }

    /// The F_max [N] that a peak |K₃|/I_h of `accel` needs (the force bound
    /// keeps the dry friction in reserve).
    fn force_for(&self, f: &ForceLimit, accel: f64) -> f64 {
        f.force_for(accel) + self.coulomb / f.l3
    }

    /// With a force limit: the smallest F_max [N] that any motion of the
    /// spline family allows (the min–max motion's peak |K₃|/l3; with dry
    /// friction, an upper bound by at most friction_coulomb/l3).
    pub fn min_fmax(&self) -> Option<f64> {
        let f = self.force.as_ref()?;
        let mm = &self.bounds.force.as_ref()?.min_max;
        Some(self.force_for(f, mm.accel))
    }

    /// One motion solve from the cold start `cold` (y, strictly within the
    /// door stop) or `warm`. A free door is solved without the stop and
    /// again within it only if its motion passes it (its optima are
    /// monotone); a door with a closer or friction, which wants to pass
    /// it, is solved within it at once.
    fn solve_from(
        &self,
        base: Base,
        setup: &Setup<'_>,
        feas: &Feasibility,
        cold: &[f64],
        warm: Option<&[f64]>,
        solver: &SolverOptions,
    ) -> SolveReport {
        let window = self.reach.phi_window(&base);
        let setup = Setup {
            cold: Some(cold),
            ..*setup
        };
        let force = feas
            .force
            .as_ref()
            .and_then(|f| f.start.as_deref().map(|s| (&f.bound, s)));
        // A start strictly within the bounds: the cold one pulled towards
        // the force bound's own feasible start (or the cubic) as far as it
        // must be. The cubic is within the stop, and the force bound's
        // start within both.
        let stop = feas.stop.as_ref();
        let mut all: Vec<&PathBound> = force.iter().map(|f| f.0).collect();
        all.extend(stop.into_iter().flatten());
        let pulled;
        let (force, cold) = if cold == feas.cubic.as_slice() {
            (force, cold)
        } else {
            let inside = force.map_or(feas.cubic.as_slice(), |f| f.1);
            pulled = pull_inside(&all, cold, inside);
            (
                force.map(|(b, _)| (b, pulled.as_slice())),
                pulled.as_slice(),
            )
        };
        let go = |bounds: Option<Bounds<'_>>| {
            solve(self.dynamics, base, window, &setup, solver, warm, bounds)
        };
        let stop_first = stop.is_some() && !self.free_door;
        if !stop_first {
            let first = go(force.map(|(b, start)| Bounds {
                bounds: vec![b],
                start,
                torque: None,
            }));
            if stop.is_none() || self.door_stop_check(&first.phi).is_ok() {
                return first;
            }
        }
        let (mut bounds, start) = match force {
            Some((b, start)) => (vec![b], start),
            None => (Vec::new(), cold),
        };
        bounds.extend(stop.into_iter().flatten());
        go(Some(Bounds {
            bounds,
            start,
            torque: None,
        }))
    }

    /// The dense check of the door stop: 0 ≤ φ ≤ φ_T (to 1e−9 rad) at
    /// [`STOP_SAMPLES`] uniform instants and at every interior extreme.
    pub fn door_stop_check(&self, phi: &[f64]) -> Result<(), String> {
        let traj = self.map.trajectory(phi);
        check_door_stop(
            &traj,
            self.map.duration(),
            self.map.final_angle(),
            STOP_SAMPLES,
        )
    }

    /// The dense check of a force-limited solution: ‖F(t)‖ ≤ F_max (within
    /// [`VERIFY_SLACK`]) at [`VERIFY_SAMPLES`] uniform instants and at every
    /// piece's maximiser of |K₃| (of |φ̈| for a free door). Ok(peak ‖F‖),
    /// or why not.
    pub fn verify_force_limit(&self, base: Base, phi: &[f64]) -> Option<Result<f64, String>> {
        let l = self.force.as_ref()?;
        let duration = self.map.duration();
        let traj = self.map.trajectory(phi);
        let n = VERIFY_SAMPLES.max(2);
        let peaks = match self.bounds.force.as_ref().map(|f| f.bound.map.weights()) {
            Some((w, c)) if w != [0.0, 0.0, 1.0] || c != 0.0 => {
                quantity_maxima(&traj, duration, w, c)
            }
            _ => accel_maxima(&traj, duration),
        };
        let times = (0..n)
            .map(|k| duration * k as f64 / (n - 1) as f64)
            .chain(peaks.into_iter().map(|m| m.0));
        let mut peak = 0.0f64;
        for t in times {
            let e = traj.eval(t);
            let s = [e[0], e[1], e[2]];
            let free = sample_at(self.dynamics, &traj, base, duration, t);
            let u = lever(&self.dynamics.jacobian(&free.theta), s[0]);
            let k3 = self.dynamics.door_load(&s);
            let (lim, _) = l.apply_value(s[0], &free, u, k3);
            let f = lim.force[0].hypot(lim.force[1]);
            if !f.is_finite() {
                return Some(Err(format!(
                    "the limited force is not finite at t = {t:.6} s"
                )));
            }
            if f > l.fmax * (1.0 + VERIFY_SLACK) {
                return Some(Err(format!(
                    "the dense check found ‖F‖ = {f:.9} N > F_max = {} N at t = {t:.6} s \
                     (|K₃|/l3 = {:.9} N)",
                    l.fmax,
                    k3.abs() / l.l3
                )));
            }
            peak = peak.max(f);
        }
        Some(Ok(peak))
    }

    /// The joint ranges at a usable base: Ok(heading interval, heading
    /// used), both None without a θ1 range.
    fn joint_check(
        &self,
        base: Base,
    ) -> Result<(Option<HeadingInterval>, Option<f64>), OutOfRange> {
        let arm = &self.opts.arm;
        if !arm.has_joint_ranges() {
            return Ok((None, None));
        }
        let fixed = (!self.opts.heading_any).then_some(arm.base_heading);
        let c = joints::check(&self.mech, &self.task, &base, arm, fixed)?;
        let used = c.heading.map(|iv| {
            if self.opts.heading_any {
                iv.middle()
            } else {
                arm.base_heading
            }
        });
        Ok((c.heading, used))
    }

    /// None for a usable solution (converged, and verified against every
    /// limit on dense instants), else why not.
    fn verdict(&self, base: Base, rep: &SolveReport) -> Option<String> {
        classify(rep)
            .or_else(|| match self.verify_force_limit(base, &rep.phi) {
                Some(Err(why)) => Some(why),
                _ => None,
            })
            .or_else(|| {
                self.opts
                    .door_stop
                    .then(|| self.door_stop_check(&rep.phi).err())
                    .flatten()
            })
    }

    /// The `infeasible` status, where the limit rules out every motion.
    fn infeasible(&self) -> Option<PointStatus> {
        let l = self.force.as_ref()?;
        let fb = self.bounds.force.as_ref()?;
        if fb.start.is_some() {
            return None;
        }
        let min_fmax = self.force_for(l, fb.min_max.accel);
        let kind = match self.opts.kind {
            SplineKind::Quintic => "quintic",
            SplineKind::Cubic => "cubic",
        };
        let needs = if self.coulomb == 0.0 && fb.bound.map.weights() == ([0.0, 0.0, 1.0], 0.0) {
            format!(
                "moving the door needs |F| ≥ I_h|φ̈|/l3, the smallest peak |φ̈| these splines \
                 allow is {:.6} rad/s²",
                fb.min_max.accel
            )
        } else {
            format!(
                "moving the door needs |F| ≥ |K₃|/l3 with the closer and friction, the smallest \
                 peak |K₃| these splines allow is {:.6} N m",
                fb.min_max.accel * l.hinge_inertia + self.coulomb
            )
        };
        let reason = format!(
            "no {kind}-spline motion with n = {} keeps ‖F‖ ≤ F_max = {} N: {needs}, \
             so the smallest F_max that would do is {} N",
            self.map.segments(),
            l.fmax,
            round_up(min_fmax)
        );
        Some(PointStatus::Infeasible {
            reason,
            min_fmax: Some(min_fmax),
            torque_scale: None,
        })
    }

    pub fn options(&self) -> &Options {
        &self.opts
    }
    /// The task the solver was built for.
    pub fn task(&self) -> &Task {
        &self.task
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

    /// The rule of a usable base, as [`BaseSolver::node_maps`]: Some(None)
    /// for the shared regular one; None where the base is not usable or
    /// no rule within the cap resolves it.
    fn own_rule(&self, base: Base) -> Option<Option<NodeMaps>> {
        let Reach::Usable {
            margins, interior, ..
        } = self.reach.check(&base)
        else {
            return None;
        };
        self.node_maps(margins, interior).ok()
    }

    /// Solves the motion at `base`, optionally warm-started from a
    /// neighbour's `report.x`. Never panics.
    pub fn solve_at(&self, base: Base, warm: Option<&[f64]>) -> BaseResult {
        self.solve_at_with(base, warm, None, &[])
    }

    /// Solves the motion at `base` by continuation: from `parent`, the
    /// motion (Φ) of the same base in a neighbouring scenario, and from
    /// `left`, the solved neighbouring base of this scenario. A multi-start
    /// solve runs the cubic, a few structured starts and both instead of
    /// all its structured starts; a single-start one starts from the parent
    /// or the neighbour, whichever costs less there (as any warm start).
    pub fn solve_at_continued(
        &self,
        base: Base,
        parent: Option<&[f64]>,
        left: Option<&BaseResult>,
    ) -> BaseResult {
        let left = left
            .filter(|r| r.status.is_ok())
            .and_then(|r| r.report.as_ref());
        let parent = parent
            .filter(|phi| phi.len() == self.map.n_params())
            .map(|phi| self.coordinates_of(phi));
        let Some(y) = parent else {
            return self.solve_at(base, left.map(|r| r.x.as_slice()));
        };
        if !self.multi_start() {
            return self.solve_at_with(base, left.map(|r| r.x.as_slice()), Some(&y), &[]);
        }
        let own = left.map(|r| self.coordinates_of(&r.phi));
        let ys: Vec<&[f64]> = std::iter::once(y.as_slice())
            .chain(own.as_deref())
            .collect();
        self.solve_at_with(base, None, None, &ys)
    }

    /// Whether a solve runs several starts.
    pub fn multi_start(&self) -> bool {
        self.start_count() > 1
    }

    /// Solves the motion at `base` from the one cold start `start` (y, in
    /// the free subspace: e.g. [`BaseSolver::structured_start`]), instead
    /// of the structured starts.
    pub fn solve_at_from(&self, base: Base, start: &[f64]) -> BaseResult {
        self.solve_at_with(base, None, Some(start), &[])
    }

    /// Start `k` of a multi-start solve in the free subspace (y).
    pub fn start_candidate(&self, k: usize) -> Vec<f64> {
        starts::candidate(&self.map, &self.free, k).1
    }

    /// The free subspace's coordinates of Φ (physical units).
    pub fn coordinates_of(&self, phi: &[f64]) -> Vec<f64> {
        self.free.project(&self.map.scale(phi))
    }

    fn solve_at_with(
        &self,
        base: Base,
        warm: Option<&[f64]>,
        start: Option<&[f64]>,
        warms: &[&[f64]],
    ) -> BaseResult {
        let result = |status, cost, report, nodes| BaseResult {
            x: base[0],
            y: base[1],
            cost,
            status,
            report,
            nodes,
            heading: None,
            heading_used: None,
            torque: None,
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
                // The joint ranges depend on the base alone.
                let (heading, heading_used) = match self.joint_check(base) {
                    Ok(h) => h,
                    Err(o) => {
                        let status = PointStatus::OutOfRange {
                            reason: o.reason,
                            joint: o.joint,
                            by: o.by,
                        };
                        return result(status, None, None, 0);
                    }
                };
                let result = |status, cost, report, nodes| BaseResult {
                    heading,
                    heading_used,
                    ..result(status, cost, report, nodes)
                };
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
                        let status = PointStatus::Unresolved { reason, gap: None };
                        return result(status, None, None, 0);
                    }
                };
                let maps = own.as_ref().unwrap_or(&self.regular);
                let setup = Setup {
                    map: &self.map,
                    sub: &self.free,
                    maps,
                    limit: self.force.as_ref(),
                    cold: None,
                };
                let (rep, verdict) = match start {
                    Some(y) => {
                        let solver = self.opts.solver;
                        self.solve_checked(base, &setup, &self.bounds, y, warm, &solver)
                    }
                    None if !warms.is_empty() => {
                        self.run_continued(base, &setup, &self.bounds, warms)
                    }
                    None => self.run_solve(base, &setup, &self.bounds, warm),
                };
                let (rep, why, torque) = match self.opts.arm.torque_max {
                    Some(max) => self.torque_limited(base, &setup, &self.bounds, rep, verdict, max),
                    None => (rep, verdict.into(), None),
                };
                let nodes = rep.check.as_ref().map_or(maps.len(), |c| c.nodes);
                let mut r = match why {
                    None => {
                        let cost = rep.cost;
                        result(PointStatus::Ok, cost, Some(rep), nodes)
                    }
                    Some(Unusable::Failed(reason)) => {
                        result(PointStatus::Failed { reason }, None, Some(rep), nodes)
                    }
                    Some(Unusable::CostGap { reason, gap }) => {
                        let status = PointStatus::Unresolved {
                            reason,
                            gap: Some(gap),
                        };
                        result(status, None, Some(rep), nodes)
                    }
                    Some(Unusable::Torque { reason, scale }) => {
                        let status = PointStatus::Infeasible {
                            reason,
                            min_fmax: None,
                            torque_scale: Some(scale),
                        };
                        result(status, None, None, nodes)
                    }
                };
                r.torque = torque;
                r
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
        let feas = self.rest_bounds[idx]
            .as_ref()
            .expect("a rest subspace that exists has its bounds");
        if let (Some(l), Some(f)) = (&self.force, &feas.force) {
            if f.start.is_none() {
                reason.push_str(&format!(
                    "; no motion resting there keeps ‖F‖ ≤ F_max = {} N (that needs F_max ≥ {} N)",
                    l.fmax,
                    round_up(self.force_for(l, f.min_max.accel))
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
            limit: self.force.as_ref(),
            cold: None,
        };
        let (rep, verdict) = self.run_solve(base, &setup, feas, None);
        let nodes = rep.check.as_ref().map_or(maps.len(), |c| c.nodes);
        let rest_cost = rep.cost.filter(|_| verdict.is_usable());
        match (verdict.reason(), rest_cost) {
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
        result(status, None, Some(rep), nodes)
    }

    /// J and ∂J/∂(x_b, y_b) at `base` for the motion of `report` (fixed Φ),
    /// with the rule the base itself would use. None where the base is not
    /// usable or the motion leaves the reachable window there.
    pub fn base_partials(&self, base: Base, report: &SolveReport) -> Option<(f64, [f64; 2])> {
        if report.x.len() != self.free.dim() {
            return None;
        }
        // The rule J was solved over: the report's graded one, if any.
        let own = match (self.own_rule(base)?, &report.rule) {
            (_, Some(p)) => Some(NodeMaps::new(
                &self.map,
                &self.free,
                &Rule::from_parts(p.clone()),
            )),
            (own, None) => own,
        };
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
            limit: self.force.as_ref(),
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

/// The point nearest `y` on the segment to `inside` (strictly within
/// `bounds`) that is strictly within them too, with a little room.
fn pull_inside(bounds: &[&PathBound], y: &[f64], inside: &[f64]) -> Vec<f64> {
    let at = |lam: f64| -> Vec<f64> {
        y.iter()
            .zip(inside)
            .map(|(a, b)| a + lam * (b - a))
            .collect()
    };
    let ok = |v: &[f64]| bounds.iter().all(|b| b.holds(v, 1e-6));
    if ok(y) {
        return y.to_vec();
    }
    let (mut lo, mut hi) = (0.0, 1.0);
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if ok(&at(mid)) {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    at(hi)
}
