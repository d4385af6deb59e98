//! One motion solve at a base within the path bounds of its subspace:
//! the free door unbounded first, a door with a closer or friction
//! within the door stop at once.

use crate::dynamics::arm::ArmModel;
use crate::dynamics::Base;
use crate::limits::constraint::PathConstraint;
use crate::limits::PathBound;
use crate::solve::{solve, Bounds, Setup, SolveReport, SolverOptions};

use super::feasibility::{pull_inside, Feasibility};
use super::BaseSolver;

impl<D: ArmModel<N>, const N: usize> BaseSolver<'_, D, N> {
    /// One motion solve from the cold start `cold` (y, strictly within the
    /// door stop) or `warm`. A free door is solved without the stop and
    /// again within it only if its motion passes it (its optima are
    /// monotone); a door with a closer or friction, which wants to pass
    /// it, is solved within it at once.
    pub(super) fn solve_from(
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
            solve(self.dynamics(), base, window, &setup, solver, warm, bounds)
        };
        let stop_first = stop.is_some() && !self.free_door;
        if !stop_first {
            let first = go(force.map(|(b, start)| Bounds {
                constraints: vec![b as &dyn PathConstraint],
                start,
            }));
            if stop.is_none() || self.door_stop_check(&first.phi).is_ok() {
                return first;
            }
        }
        let (mut constraints, start): (Vec<&dyn PathConstraint>, _) = match force {
            Some((b, start)) => (vec![b], start),
            None => (Vec::new(), cold),
        };
        constraints.extend(stop.into_iter().flatten().map(|b| b as &dyn PathConstraint));
        go(Some(Bounds { constraints, start }))
    }
}
