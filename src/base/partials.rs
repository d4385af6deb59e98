//! The envelope partials ∂J/∂(x_b, y_b) of a solved motion, for the
//! continuous refinement of the base.

use crate::cost::Cost;
use door_params::Elbow;

use crate::dynamics::arm::ArmModel;
use crate::dynamics::Base;
use crate::motion::{NodeMaps, Rule};
use crate::solve::{Coordinates, SolveReport};

use super::BaseSolver;

impl<D: ArmModel<N>, const N: usize> BaseSolver<'_, D, N> {
    /// J and ∂J/∂(x_b, y_b) at `base` for the motion of `report` (fixed Φ),
    /// with the rule the base itself would use. None where the base is not
    /// usable or the motion leaves the reachable window there.
    pub fn base_partials(&self, base: Base, report: &SolveReport) -> Option<(f64, [f64; 2])> {
        let me = self.branch(Elbow::of_sign(report.elbow));
        if !std::ptr::eq(me, self) {
            return me.base_partials(base, report);
        }
        if report.coords.len() != self.subspace.dim() {
            return None;
        }
        // The rule J was solved over: the report's graded one, if any.
        let own = match (self.own_rule(base)?, &report.rule) {
            (_, Some(p)) => Some(NodeMaps::new(
                &self.map,
                &self.subspace,
                &Rule::from_parts(p.clone()),
            )),
            (own, None) => own,
        };
        let maps = own.as_ref().unwrap_or(&self.regular);
        let window = self.reach.phi_window(&base);
        let coords = Coordinates {
            n_knots: self.subspace.n_knots(),
            final_angle: self.map.final_angle(),
        };
        let mut y = vec![0.0; self.subspace.dim()];
        let mut s = vec![0.0; coords.n_knots + 1];
        coords.to_y(&report.coords, &mut y, &mut s);
        Cost {
            kernel: self.dynamics(),
            base,
            maps,
            window,
            force_limit: self.force.as_ref(),
        }
        .base_partials(&y)
    }
}
