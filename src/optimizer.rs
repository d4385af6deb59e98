//! One base location end to end: reachability → quadrature rule → motion
//! solve → status. The entry point the grid, the refinement and the CLI use.

use codegen::params::{Mechanism, Task};

use crate::cost::{Cost, NodeMaps};
use crate::dynamics::{Base, Dynamics};
use crate::quadrature::{QuadOptions, Rule};
use crate::reach::{Limit, Reach, Reachability, Where};
use crate::solver::{solve, Coordinates, Setup, SolveReport, SolverOptions, StopReason};
use crate::spline::{RestEnds, SplineError, SplineKind, SplineMap, Subspace, Trajectory};
use crate::status::PointStatus;

/// Everything that can be chosen about the optimisation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Options {
    pub kind: SplineKind,
    pub quad: QuadOptions,
    pub solver: SolverOptions,
    /// Relative margin below which a base is singular (see [`crate::reach`]).
    pub singular_tol: f64,
    /// At a base singular only at its ends, also solve with rest enforced
    /// there and report that cost beside the `singular` status.
    pub solve_singular: bool,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            kind: SplineKind::Quintic,
            quad: QuadOptions::default(),
            solver: SolverOptions::default(),
            singular_tol: crate::reach::SINGULAR_TOL,
            solve_singular: true,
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

/// The optimiser for one model, task and option set. Cheap to share
/// across threads: it holds the model by reference and immutable tables.
pub struct Optimizer<'a, D: Dynamics> {
    dynamics: &'a D,
    opts: Options,
    reach: Reachability,
    map: SplineMap,
    free: Subspace,
    regular: NodeMaps,
    /// Rest at start, at end, at both.
    rest: [Result<Subspace, SplineError>; 3],
}

/// A line gradient tolerance below which a line-search failure is just
/// the rounding floor of a converged solve.
const ROUNDING_FLOOR_GRAD: f64 = 1e-6;

impl<'a, D: Dynamics> Optimizer<'a, D> {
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
        Optimizer {
            dynamics,
            opts,
            reach,
            map,
            free,
            regular,
            rest,
        }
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
                        return result(PointStatus::Failed { reason }, None, None, 0);
                    }
                };
                let maps = own.as_ref().unwrap_or(&self.regular);
                let setup = Setup {
                    map: &self.map,
                    sub: &self.free,
                    maps,
                };
                let window = self.reach.phi_window(&base);
                let rep = solve(self.dynamics, base, window, &setup, &self.opts.solver, warm);
                let nodes = maps.len();
                match classify(&rep) {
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
        let maps = NodeMaps::new(&self.map, sub, &rule);
        let setup = Setup {
            map: &self.map,
            sub,
            maps: &maps,
        };
        let window = self.reach.phi_window(&base);
        let rep = solve(self.dynamics, base, window, &setup, &self.opts.solver, None);
        let rest_cost = if classify(&rep).is_none() {
            rep.cost
        } else {
            None
        };
        reason.push_str(match rest_cost {
            Some(_) => "; rest_cost is the optimum with φ̈ = φ⃛ = 0 at the singular end(s)",
            None => "; the solve with rest at the singular end(s) did not converge",
        });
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
        let cost = Cost {
            dynamics: self.dynamics,
            base,
            maps,
            window: self.reach.phi_window(&base),
        };
        let coords = Coordinates {
            n_knots: self.free.n_knots(),
            final_angle: self.map.final_angle(),
        };
        let mut y = vec![0.0; self.free.dim()];
        let mut s = vec![0.0; coords.n_knots + 1];
        coords.to_y(&report.x, &mut y, &mut s);
        cost.base_partials(&y)
    }
}

/// None for a usable solve, else why not.
fn classify(rep: &SolveReport) -> Option<String> {
    if rep.cost.is_none() {
        return Some(format!("no finite cost: {:?}", rep.stop));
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
        StopReason::LineSearchFailure(m) => Some(format!("line search failed: {m}")),
        other => Some(format!("{other:?}")),
    }
}
