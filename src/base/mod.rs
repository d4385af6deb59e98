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

mod bounded;
mod check;
pub mod choices;
mod feasibility;
pub mod history;
mod instant;
mod json;
mod partials;
mod run_json;
mod singular;
mod solve_at;
pub mod solved;
mod starts;
pub mod status;
mod verdict;

use door_params::{
    ArmLimits, Elbow, Geometry, Mechanism, ParamsFile, Task, ELBOW_NEGATIVE, ELBOW_POSITIVE,
};

use crate::dynamics::arm::ArmModel;
use crate::dynamics::force_limit::ForceLimit;
use crate::dynamics::reach::Reachability;
use crate::dynamics::Base;
use crate::geometry::Scene;
use crate::limits::base_check::{BaseCheck, ClearanceCheck, JointRanges, ReachCheck};
use crate::limits::clearance::Clearance;
use crate::limits::joints::HeadingInterval;
use crate::limits::{instant_limits, InstantLimit};
use crate::motion::{
    NodeMaps, QuadOptions, RestEnds, Rule, SplineError, SplineKind, SplineMap, Subspace, Trajectory,
};
use crate::numerics::first_holding;
use crate::solve::{SolveReport, SolverOptions};

pub use check::{Verdict, CHECK_REL, DENSE_REL, MAX_ROUNDS};
pub use feasibility::pull_inside;
pub use instant::{LimitInfo, TorqueInfo};
pub use run_json::merge_json;
pub use solved::SolvedMotion;
pub use starts::{candidate, AUTO_STARTS_WITH_CLOSER, MAX_STARTS, WARPS};
pub use status::{CostGap, PointStatus};

/// Everything that can be chosen about the optimisation.
#[derive(Clone, Debug, PartialEq)]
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
    /// The robot's and the room's solid shapes, if any (then every base is
    /// checked for collisions before any solve).
    pub geometry: Option<Geometry>,
    /// The elbow branch, or both ("best").
    pub elbow: Elbow,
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
            geometry: None,
            elbow: Elbow::Positive,
        }
    }
}

impl Options {
    /// Why these options cannot run together, if they cannot.
    pub fn conflict(&self) -> Option<String> {
        if self.geometry.is_some() && !self.door_stop {
            return Some(
                "the door stop cannot be turned off with geometry: the clearance is checked \
                 over φ ∈ [0, φ_T], which only the stop keeps the door within"
                    .to_owned(),
            );
        }
        None
    }

    /// The defaults with the params file's arm limits, geometry and elbow.
    pub fn for_file(file: &ParamsFile) -> Self {
        Options {
            arm: file.limits.clone(),
            geometry: file.geometry,
            elbow: file.elbow,
            ..Options::default()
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
    /// How much of each instant limit the base needs (the torque limits'
    /// entry among them), in the problem's order.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub limits: Vec<LimitInfo>,
    /// The elbow branch the result is for.
    pub elbow: Elbow,
    /// With geometry: the least clearance over the motion, where, and
    /// (for a solved motion) when.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub clearance: Option<Clearance>,
}

impl BaseResult {
    pub fn base(&self) -> Base {
        [self.x, self.y]
    }

    /// Fills the instant of the least clearance from the solved motion: the
    /// first time it reaches that door angle.
    fn locate_clearance<D: ArmModel<N>, const N: usize>(&mut self, opt: &BaseSolver<'_, D, N>) {
        let (Some(c), Some(rep)) = (self.clearance.as_mut(), self.report.as_ref()) else {
            return;
        };
        let traj = opt.trajectory(&rep.phi);
        let t_end = opt.map.duration();
        let phi = |t: f64| traj.eval(t)[0];
        let n = 400;
        c.t = (0..=n).map(|k| t_end * k as f64 / n as f64).find_map(|t| {
            (phi(t) >= c.phi).then(|| {
                let below = (t - t_end / n as f64).max(0.0);
                let lam = first_holding(&|l| phi(below + l * (t - below)) >= c.phi, 60);
                below + lam * (t - below)
            })
        });
    }
}

/// Everything about one base location for one model, task and option
/// set. Cheap to share across threads: it holds the model by reference and
/// immutable tables.
pub struct BaseSolver<'a, D: ArmModel<N>, const N: usize> {
    dynamics: Held<'a, D>,
    opts: Options,
    reach: Reachability,
    map: SplineMap,
    subspace: Subspace,
    regular: NodeMaps,
    /// Rest at start, at end, at both.
    rest: [Result<Subspace, SplineError>; 3],
    force: Option<ForceLimit>,
    /// The dry friction the force bound keeps in reserve [N m].
    coulomb: f64,
    /// No closer, no friction (the paper's door).
    free_door: bool,
    /// The door's model (its arm fields are not read).
    door: Mechanism,
    task: Task,
    /// The path bounds of the subspace without rest ends and of each rest subspace.
    bounds: Feasibility,
    rest_bounds: [Option<Feasibility>; 3],
    /// The limits of the base alone, checked in this order before any solve.
    checks: Vec<Box<dyn BaseCheck>>,
    /// The limits on the motion at every instant, held by the solve.
    limits: Vec<InstantLimit>,
    /// The sign of θ2 on the branch solved.
    elbow: f64,
    /// With `elbow = "best"`: the solver of the mirrored branch, whose
    /// results compete with this one's.
    other: Option<Box<BaseSolver<'a, D, N>>>,
}

/// The evaluator a solver runs: the caller's, or its copy on another
/// elbow branch.
enum Held<'a, D> {
    Borrowed(&'a D),
    Owned(D),
}

impl<D> std::ops::Deref for Held<'_, D> {
    type Target = D;
    fn deref(&self) -> &D {
        match self {
            Held::Borrowed(d) => d,
            Held::Owned(d) => d,
        }
    }
}

use feasibility::Feasibility;
pub use verdict::{VERIFY_SAMPLES, VERIFY_SLACK};

impl<'a, D: ArmModel<N>, const N: usize> BaseSolver<'a, D, N> {
    /// The solver for `dynamics` on the elbow branch `opts.elbow` asks for
    /// (with "best", this branch, the paper's, and a second solver for the
    /// mirrored one).
    pub fn new(dynamics: &'a D, door: &Mechanism, task: &Task, opts: Options) -> Self {
        let sign = match opts.elbow {
            Elbow::Negative => ELBOW_NEGATIVE,
            Elbow::Positive | Elbow::Best => ELBOW_POSITIVE,
        };
        let held = if dynamics.elbow() == sign {
            Held::Borrowed(dynamics)
        } else {
            Held::Owned(dynamics.on_branch(sign))
        };
        let mut solver = Self::on_branch(held, door, task, opts.clone());
        if opts.elbow == Elbow::Best {
            let mirrored = Options {
                elbow: Elbow::Negative,
                ..opts
            };
            let d = Held::Owned(dynamics.on_branch(ELBOW_NEGATIVE));
            solver.other = Some(Box::new(Self::on_branch(d, door, task, mirrored)));
        }
        solver
    }

    /// The solver on the branch of `dynamics`; `door` gives the door's
    /// model (its arm fields are not read: the arm is `dynamics`).
    fn on_branch(dynamics: Held<'a, D>, door: &Mechanism, task: &Task, opts: Options) -> Self {
        let map = SplineMap::new(task);
        let subspace = Subspace::new(&map, opts.kind, RestEnds::NONE)
            .expect("no rest conditions: always feasible");
        let rule = Rule::uniform(map.duration(), map.segments(), opts.quad.nodes_per_segment);
        let regular = NodeMaps::new(&map, &subspace, &rule);
        let rest = [(true, false), (false, true), (true, true)]
            .map(|(start, end)| Subspace::new(&map, opts.kind, RestEnds { start, end }));
        let mut reach = dynamics.reach(task);
        reach.singular_tol = opts.singular_tol;
        let force = opts
            .fmax
            .filter(|_| dynamics.force_transform())
            .map(|fmax| ForceLimit {
                fmax,
                l3: dynamics.knob_distance(),
                hinge_inertia: dynamics.hinge_inertia(),
            });
        let feas =
            |sub: &Subspace| Feasibility::new(&map, sub, door, force.as_ref(), opts.door_stop);
        let bounds = feas(&subspace);
        let rest_bounds = std::array::from_fn(|k| rest[k].as_ref().ok().map(feas));
        // The limits of the base alone. A collision outranks a joint range:
        // where the door hits the robot, the arm's range does not matter.
        let mut checks: Vec<Box<dyn BaseCheck>> = vec![Box::new(ReachCheck(reach))];
        if let Some(g) = &opts.geometry {
            checks.push(Box::new(ClearanceCheck {
                scene: Scene::new(door, g),
                task: *task,
            }));
        }
        if opts.arm.has_joint_ranges() {
            checks.push(Box::new(JointRanges {
                task: *task,
                joint_min: opts.arm.joint_min.to_vec(),
                joint_max: opts.arm.joint_max.to_vec(),
                heading: (!opts.heading_any).then_some(opts.arm.base_heading),
            }));
        }
        let elbow = dynamics.elbow();
        let limits = instant_limits(&opts.arm, opts.fmax, dynamics.force_transform());
        BaseSolver {
            dynamics,
            opts,
            reach,
            map,
            subspace,
            regular,
            rest,
            force,
            coulomb: door.friction_coulomb,
            free_door: door.door_is_free(),
            door: *door,
            task: *task,
            bounds,
            rest_bounds,
            checks,
            limits,
            elbow,
            other: None,
        }
    }

    /// The solver of the branch `elbow` (this one, or the mirrored one of
    /// an `elbow = "best"` solver): the one whose model a result of that
    /// branch must be sampled with.
    pub fn branch(&self, elbow: Elbow) -> &Self {
        match &self.other {
            Some(o) if Elbow::of_sign(self.elbow) != elbow => o,
            _ => self,
        }
    }

    /// The F_max [N] that a peak |K₃|/I_h of `accel` needs (the force bound
    /// keeps the dry friction in reserve).
    pub(super) fn force_for(&self, f: &ForceLimit, accel: f64) -> f64 {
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
        &self.dynamics
    }
    /// The motion of a report (Φ in physical units).
    pub fn trajectory(&self, phi: &[f64]) -> Trajectory {
        self.map.trajectory(phi)
    }

    /// The coordinates of Φ (physical units) in the subspace without rest ends.
    pub fn coordinates_of(&self, phi: &[f64]) -> Vec<f64> {
        self.subspace.project(&self.map.scale(phi))
    }
}
