//! The entry points: one base solved end to end, from the checks that
//! need no solve to the status.

use crate::dynamics::reach::{Limit, Reach};
use crate::dynamics::{Base, Dynamics};
use crate::limits::joints::{self, HeadingInterval, OutOfRange};
use crate::motion::NodeMaps;
use crate::solve::Setup;

use super::torque::Unusable;
use super::{BaseResult, BaseSolver, PointStatus};

impl<D: Dynamics> BaseSolver<'_, D> {
    /// The joint ranges at a usable base: Ok(heading interval, heading
    /// used), both None without a θ1 range.
    pub(super) fn joint_check(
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
        match q.rule(self.map.duration(), self.map.segments(), margins, interior) {
            Some(rule) => Ok(Some(NodeMaps::new(&self.map, &self.free, &rule))),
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
    /// Solves the motion at `base` from the one cold start `start` (y, in
    /// the free subspace: e.g. [`BaseSolver::structured_start`]), instead
    /// of the structured starts.
    pub fn solve_at_from(&self, base: Base, start: &[f64]) -> BaseResult {
        self.solve_at_with(base, None, Some(start), &[])
    }

    pub(super) fn solve_at_with(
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
}
