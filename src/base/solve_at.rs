//! The entry points: one base solved end to end, from the checks that
//! need no solve to the status.

use door_params::Elbow;

use crate::dynamics::arm::ArmModel;
use crate::dynamics::reach::Reach;
use crate::dynamics::Base;
use crate::limits::base_check::{BaseFacts, PoseOf, Rejection};
use crate::motion::NodeMaps;
use crate::solve::{Setup, SolveReport, SolverOptions, StopReason};

use super::check::Verdict;
use super::instant::Unusable;
use super::starts::AUTO_STARTS_WITH_CLOSER;
use super::{BaseResult, BaseSolver, PointStatus};

impl<D: ArmModel<N>, const N: usize> BaseSolver<'_, D, N> {
    /// The quadrature nodes for a usable base: Ok(None) for the shared
    /// regular table, Err(nodes per piece needed) where no rule within the
    /// cap resolves the interior spike.
    pub(super) fn node_maps(
        &self,
        margins: [f64; 2],
        interior: f64,
    ) -> Result<Option<NodeMaps>, f64> {
        let q = &self.opts.quad;
        if q.is_regular(margins, interior) {
            return Ok(None);
        }
        // Past the cap, start from it: the guard on the solved motion
        // regrades where the integrand peaks, or reports the gap.
        let floor = q.interior_factor / q.max_nodes_per_segment as f64;
        match q.rule(
            self.map.duration(),
            self.map.segments(),
            margins,
            interior.max(floor),
        ) {
            Some(rule) => Ok(Some(NodeMaps::new(&self.map, &self.subspace, &rule))),
            None => Err((q.interior_factor / interior).ceil()),
        }
    }
    /// The rule of a usable base, as [`BaseSolver::node_maps`]: Some(None)
    /// for the shared regular one; None where the base is not usable or
    /// no rule within the cap resolves it.
    pub(super) fn own_rule(&self, base: Base) -> Option<Option<NodeMaps>> {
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
        self.solve_at_retried(base, warm, Retry::OnceMore)
    }

    /// [`Self::solve_at`] for a refinement's trial base: a solve that runs
    /// out of iterations is not retried (a refinement takes it as a failed
    /// step; a map would show a hole).
    pub fn refine_at(&self, base: Base, warm: Option<&[f64]>) -> BaseResult {
        self.solve_at_retried(base, warm, Retry::No)
    }

    fn solve_at_retried(&self, base: Base, warm: Option<&[f64]>, retry: Retry) -> BaseResult {
        match warm {
            Some(x) => self.solve_at_with(base, Start::Warm(x), retry),
            None => self.solve_at_with(base, Start::Cold, retry),
        }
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
        self.continued(base, parent, left, Retry::OnceMore)
    }

    /// [`Self::solve_at_continued`] from `parent` alone for a refinement's
    /// trial base, not retried (see [`Self::refine_at`]).
    pub fn refine_at_continued(&self, base: Base, parent: Option<&[f64]>) -> BaseResult {
        self.continued(base, parent, None, Retry::No)
    }

    fn continued(
        &self,
        base: Base,
        parent: Option<&[f64]>,
        left: Option<&BaseResult>,
        retry: Retry,
    ) -> BaseResult {
        let left = left
            .filter(|r| r.status.is_ok())
            .and_then(|r| r.report.as_ref());
        let parent = parent
            .filter(|phi| phi.len() == self.map.n_params())
            .map(|phi| self.coordinates_of(phi));
        let Some(y) = parent else {
            return self.solve_at_retried(base, left.map(|r| r.coords.as_slice()), retry);
        };
        if !self.multi_start() {
            let warm = left.map(|r| r.coords.as_slice());
            return self.solve_at_with(base, Start::From { cold: &y, warm }, retry);
        }
        let own = left.map(|r| self.coordinates_of(&r.phi));
        let ys: Vec<&[f64]> = std::iter::once(y.as_slice())
            .chain(own.as_deref())
            .collect();
        self.solve_at_with(base, Start::Continued(&ys), retry)
    }

    /// Solves the motion at `base` from the one cold start `start` (y, in
    /// the free subspace: e.g. [`BaseSolver::start_candidate`]), instead
    /// of the structured starts.
    pub fn solve_at_from(&self, base: Base, start: &[f64]) -> BaseResult {
        self.solve_at_with(
            base,
            Start::From {
                cold: start,
                warm: None,
            },
            Retry::OnceMore,
        )
    }

    /// The checks of the base alone, in their order: what they learned, or
    /// the status of the first that rules the base out.
    pub(super) fn pre_checks(&self, base: Base) -> Result<BaseFacts, PointStatus> {
        let mut facts = BaseFacts::default();
        let pose = PoseOf(self.dynamics());
        for c in &self.checks {
            c.check(base, &pose, &mut facts).map_err(rejected)?;
        }
        Ok(facts)
    }

    /// The base on this branch, and with `elbow = "best"` on the mirrored
    /// one too: the better of the two (see [`better`]).
    pub(super) fn solve_at_with(&self, base: Base, start: Start<'_>, retry: Retry) -> BaseResult {
        let mut r = self.solve_branch(base, start, retry);
        if let Some(rep) = r.report.as_mut() {
            rep.elbow = self.elbow;
        }
        match &self.other {
            Some(o) => better(r, o.solve_at_with(base, start, retry)),
            None => r,
        }
    }

    fn solve_branch(&self, base: Base, start: Start<'_>, retry: Retry) -> BaseResult {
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
            limits: Vec::new(),
            elbow: Elbow::of_sign(self.elbow),
            clearance: None,
        };
        let facts = match self.pre_checks(base) {
            Ok(f) => f,
            Err(status) => {
                // A collision still says where and how deep.
                return result(status, None, None, 0);
            }
        };
        let result = |status, cost, report, nodes| BaseResult {
            heading: facts.heading,
            heading_used: facts.heading_used,
            clearance: facts.clearance,
            ..result(status, cost, report, nodes)
        };
        let (margins, interior) = match facts.reach {
            Some(Reach::Usable {
                margins, interior, ..
            }) => (margins, interior),
            Some(Reach::Singular { at }) => return self.singular(base, &at, result),
            _ => unreachable!("the reach check runs first and rejects unreachable bases"),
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
                     resolving that torque spike needs ~{need} nodes per piece, above the cap \
                     of {}",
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
            sub: &self.subspace,
            maps,
            force_limit: self.force.as_ref(),
            cold: None,
        };
        let n = self.start_count();
        let (rep, verdict) = match start {
            Start::From { cold, warm } => {
                let solver = self.opts.solver;
                self.solve_checked(base, &setup, &self.bounds, cold, warm, &solver)
            }
            Start::Continued(warms) => self.run_continued(base, &setup, &self.bounds, warms),
            Start::Warm(x) => {
                self.run_solve(base, &setup, &self.bounds, Some(x), &self.opts.solver, n)
            }
            Start::Cold => self.run_solve(base, &setup, &self.bounds, None, &self.opts.solver, n),
        };
        // An end that ran out of iterations leaves a hole in a map: a
        // neighbour's warm start far from this base's motion, a free door's
        // cubic start that wanders, or a closer's slow barrier stages. A base
        // that converged is untouched.
        let (rep, verdict) = if retry == Retry::OnceMore && ran_out(&rep, &verdict) {
            self.retried(base, &setup, n).unwrap_or((rep, verdict))
        } else {
            (rep, verdict)
        };
        let (rep, why, limits) = if self.limits.is_empty() {
            (rep, verdict.into(), Vec::new())
        } else {
            self.instant_limited(base, &setup, &self.bounds, rep, verdict)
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
            Some(Unusable::Limit {
                reason,
                name,
                scale,
            }) => {
                let fmax = self.opts.fmax.filter(|_| name == "force");
                let status = PointStatus::Infeasible {
                    reason,
                    min_fmax: fmax.map(|f| f * scale),
                    torque_scale: (name == "torque").then_some(scale),
                };
                result(status, None, None, nodes)
            }
        };
        r.torque = limits.iter().find(|l| l.name == "torque").copied();
        r.limits = limits;
        r.locate_clearance(self);
        r
    }

    /// The solve of a base whose `n`-start solve ran out of iterations,
    /// from cold starts with RETRY_ITERS times the budget: the same `n`
    /// first, then a closer's count where `n` was fewer (a free door's one
    /// cubic start can wander) unless `--starts` fixed it; the first usable
    /// end, or None.
    fn retried(&self, base: Base, setup: &Setup<'_>, n: usize) -> Option<(SolveReport, Verdict)> {
        let more = SolverOptions {
            max_iters: self.opts.solver.max_iters * RETRY_ITERS,
            ..self.opts.solver
        };
        let wide = match self.opts.starts {
            Some(_) => n,
            None => n.max(AUTO_STARTS_WITH_CLOSER),
        };
        let tries = [Some(n), (wide > n).then_some(wide)];
        tries.into_iter().flatten().find_map(|starts| {
            let end = self.run_solve(base, setup, &self.bounds, None, &more, starts);
            end.1.is_usable().then_some(end)
        })
    }
}

/// Where a solve starts.
#[derive(Clone, Copy, Debug)]
pub(super) enum Start<'a> {
    /// The single cubic, or the structured starts of a multi-start solve.
    Cold,
    /// As `Cold`, plus a neighbour's solution (solver coordinates x).
    Warm(&'a [f64]),
    /// One cold start y instead of the structured ones, and a warm one.
    From {
        cold: &'a [f64],
        warm: Option<&'a [f64]>,
    },
    /// The cubic, a few structured starts and these (y) of a sweep's
    /// continuation.
    Continued(&'a [&'a [f64]]),
}

/// The better of one base's results on the two elbow branches: the lower
/// `ok` cost; with neither `ok`, the one that got further than the checks
/// before any solve, the first on a tie, its reason naming the other's.
fn better(a: BaseResult, b: BaseResult) -> BaseResult {
    let ok = |r: &BaseResult| r.cost.filter(|_| r.status.is_ok());
    match (ok(&a), ok(&b)) {
        (Some(x), Some(y)) => {
            if y < x {
                b
            } else {
                a
            }
        }
        (Some(_), None) => a,
        (None, Some(_)) => b,
        (None, None) => {
            let ruled_out = |r: &BaseResult| {
                matches!(
                    r.status,
                    PointStatus::Unreachable { .. }
                        | PointStatus::Collides { .. }
                        | PointStatus::OutOfRange { .. }
                )
            };
            let (mut kept, other) = if ruled_out(&a) && !ruled_out(&b) {
                (b, a)
            } else {
                (a, b)
            };
            if !matches!(kept.status, PointStatus::Unreachable { .. }) {
                kept.status.append_reason(&format!(
                    "; on the {} elbow: {}",
                    other.elbow.name(),
                    other.status
                ));
            }
            kept
        }
    }
}

/// The status of a base that a check ruled out.
fn rejected(r: Rejection) -> PointStatus {
    match r {
        Rejection::Unreachable { reason } => PointStatus::Unreachable { reason },
        Rejection::OutOfRange(o) => PointStatus::OutOfRange {
            reason: o.reason,
            joint: o.joint,
            by: o.by,
        },
        Rejection::Collides { reason, clearance } => PointStatus::Collides {
            reason,
            body: clearance.body,
            obstacle: clearance.obstacle,
            phi: clearance.phi,
            depth: -clearance.value,
        },
    }
}

/// Whether a solve that runs out of iterations runs once more.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Retry {
    OnceMore,
    No,
}

/// The iteration budget of the retry of a base whose solve ran out of it,
/// as a multiple of the usual one.
const RETRY_ITERS: u64 = 5;

/// Whether an unusable end stopped at the iteration limit.
fn ran_out(rep: &SolveReport, verdict: &Verdict) -> bool {
    !verdict.is_usable() && rep.stop == StopReason::MaxIterations
}
