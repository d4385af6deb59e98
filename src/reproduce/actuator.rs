//! "Actuator limits": the paper's arm with joint torque limits a little
//! below what its Sec. V optimum needs (|τ1| ≤ 1.8, |τ2| ≤ 3.5 N m against
//! the optimum's peaks of about 2.03 and 4.14 N m: motors 11 % and 15 %
//! too weak for the paper's motion). Where can it still open the door,
//! where is it best, and with what margin; and the same arm against the
//! size-2 closer of the real-doors section.

use serde::Serialize;

use door_params::{Mechanism, Source, Task};

use crate::base::history::{history, Instant};
use crate::base::{BaseResult, BaseSolver, Options};
use crate::dynamics::{Base, Dynamics};
use crate::search::{solve_grid, GridOptions, GridResult, GridSpec};

use super::real_doors::closer_source;

/// The limits [N m].
pub const TORQUE_MAX: [f64; 2] = [1.8, 3.5];
/// The paper's coarse grid, the region around S at Δ = 0.01 m, and the
/// closer's grid (Δ = 0.1 m: a closer's solve runs 8 starts).
pub const NEAR_S: GridSpec = GridSpec {
    x: (-0.96, -0.86),
    y: (-0.96, -0.86),
    step: 0.01,
};
pub const CLOSER_GRID: GridSpec = GridSpec {
    x: (-1.0, 0.0),
    y: (-1.0, 0.0),
    step: 0.1,
};
/// The closer size of the repeat.
pub const CLOSER_PRELOAD: f64 = 13.0;

#[derive(Serialize)]
pub struct ActuatorLimits {
    pub torque_max: [f64; 2],
    pub coarse: GridResult,
    pub near_s: GridResult,
    pub closer: GridResult,
    /// The best feasible base's limited motion and, at the same base, the
    /// unlimited one.
    #[serde(skip)]
    pub histories: Option<(Base, Vec<Instant<2>>, Vec<Instant<2>>)>,
}

impl ActuatorLimits {
    /// The best feasible base of the two paper grids.
    pub fn best(&self) -> Option<&BaseResult> {
        [self.near_s.best(), self.coarse.best()]
            .into_iter()
            .flatten()
            .min_by(|a, b| {
                a.cost
                    .unwrap_or(f64::INFINITY)
                    .total_cmp(&b.cost.unwrap_or(f64::INFINITY))
            })
    }

    /// The feasible region's area near S [m²]: its ok cells.
    pub fn area_near_s(&self) -> f64 {
        self.near_s.count("ok") as f64 * NEAR_S.step * NEAR_S.step
    }
}

/// Runs the section on the paper's model (`make` builds a mechanism's
/// model) with `coarse` the paper's coarse grid.
pub fn actuator_limits<D: Dynamics>(
    make: &(dyn Fn(&Mechanism) -> D + Sync),
    paper: (&Mechanism, &Task),
    coarse_spec: &GridSpec,
    opts: Options,
    samples: usize,
) -> ActuatorLimits {
    let limited = |o: Options| Options {
        arm: door_params::ArmLimits {
            torque_max: Some(TORQUE_MAX.to_vec()),
            ..o.arm
        },
        ..o
    };
    let go = GridOptions::default();
    let d = make(paper.0);
    let opt = BaseSolver::new(&d, paper.0, paper.1, limited(opts.clone()));
    let coarse = solve_grid(&opt, coarse_spec, &go, None).expect("valid grid");
    let near_s = solve_grid(&opt, &NEAR_S, &go, None).expect("valid grid");
    let src: Source = closer_source(CLOSER_PRELOAD);
    let dc = make(&src.file.mechanism);
    let copt = BaseSolver::new(
        &dc,
        &src.file.mechanism,
        &src.file.task,
        limited(opts.clone()),
    );
    let closer = solve_grid(&copt, &CLOSER_GRID, &go, None).expect("valid grid");
    let mut r = ActuatorLimits {
        torque_max: TORQUE_MAX,
        coarse,
        near_s,
        closer,
        histories: None,
    };
    r.histories = r.best().and_then(|b| {
        let rep = b.report.as_ref()?;
        let traj = opt.trajectory(&rep.phi);
        let lim = history(&d, &traj, b.base(), paper.1.duration, samples);
        let free = BaseSolver::new(&d, paper.0, paper.1, opts.clone()).solve_at(b.base(), None);
        let ft = opt.trajectory(&free.report?.phi);
        let fh = history(&d, &ft, b.base(), paper.1.duration, samples);
        Some((b.base(), lim, fh))
    });
    r
}
