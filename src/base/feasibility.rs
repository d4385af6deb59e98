//! The path bounds of one subspace: the force limit's motion-only data
//! and the door stop, with a strictly feasible start.

use door_params::Mechanism;

use crate::dynamics::force_limit::ForceLimit;
use crate::limits::minmax::MinMax;
use crate::limits::PathBound;
use crate::motion::{SplineMap, Subspace};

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
    at(crate::numerics::first_holding(&|l| ok(&at(l)), 60))
}
