//! A singular base: reported as such, with the rest-enforced optimum
//! (φ̈ = φ⃛ = 0 at the singular end) beside it where that exists.

use crate::dynamics::arm::ArmModel;
use crate::dynamics::reach::{Limit, Where};
use crate::dynamics::Base;
use crate::motion::{NodeMaps, RestEnds, Rule};
use crate::solve::{Setup, SolveReport};
use crate::text::num;

use super::verdict::round_up;
use super::{BaseResult, BaseSolver, PointStatus};

impl<D: ArmModel<N>, const N: usize> BaseSolver<'_, D, N> {
    pub(super) fn singular(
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
                    num(l.fmax),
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
            force_limit: self.force.as_ref(),
            cold: None,
        };
        let (rep, verdict) = self.run_solve(
            base,
            &setup,
            feas,
            None,
            &self.opts.solver,
            self.start_count(),
        );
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
}
