//! The path bounds of one subspace (the force limit's motion-only data,
//! the door stop) and one motion solve within them.

use door_params::Mechanism;

use crate::dynamics::arm::ArmModel;
use crate::dynamics::force_limit::ForceLimit;
use crate::dynamics::Base;
use crate::limits::constraint::PathConstraint;
use crate::limits::minmax::MinMax;
use crate::limits::PathBound;
use crate::motion::{SplineMap, Subspace};
use crate::solve::{solve, Bounds, Setup, SolveReport, SolverOptions};

use super::BaseSolver;

/// The force limit's motion-only data on one subspace.
pub(super) struct ForceBound {
    pub(super) bound: PathBound,
    pub(super) min_max: MinMax,
    /// Strictly within the force bound (and the door stop, when on), as
    /// near the single cubic as the set allows; None when even the
    /// min–max motion violates the limit.
    pub(super) start: Option<Vec<f64>>,
}

/// The path bounds of one subspace.
pub(super) struct Feasibility {
    pub(super) force: Option<ForceBound>,
    /// The door stop: the frame and the open end.
    pub(super) stop: Option<[PathBound; 2]>,
    /// The single cubic in this subspace: the stop's strictly feasible
    /// start.
    pub(super) cubic: Vec<f64>,
}

impl Feasibility {
    pub(super) fn new(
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

/// The point nearest `y` on the segment to `inside` (strictly within
/// `bounds`) that is strictly within them too, with a little room.
pub fn pull_inside(bounds: &[&PathBound], y: &[f64], inside: &[f64]) -> Vec<f64> {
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
