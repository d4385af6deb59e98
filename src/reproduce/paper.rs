//! The paper's own experiments: the coarse and fine grids of Sec. V with
//! their refinement, the Sec. VII force-limited search, and the grids,
//! distances and bases they use.

use serde::Serialize;

use crate::base::history::{history, Instant};
use crate::base::{BaseResult, BaseSolver};
use crate::dynamics::{Base, Dynamics};
use crate::motion::Trajectory;
use crate::search::{
    coarse_to_fine, fine_around, refine, solve_grid, GridOptions, GridResult, GridSpec,
    RefineOptions, Refined,
};

/// The coarse grid of Sec. V (docs/model.md): [−1, 0]² at Δ = 0.05.
pub const COARSE: GridSpec = GridSpec {
    x: (-1.0, 0.0),
    y: (-1.0, 0.0),
    step: 0.05,
};
/// The fine grid: Δ = 0.001 over ± half a coarse step around the coarse optimum.
pub const FINE_STEP: f64 = 0.001;
pub const FINE_HALF_WIDTH: f64 = 0.025;
/// Sec. VII.
pub const FMAX: f64 = 20.0;
/// Sec. VII searches coarse → medium → fine, each around the previous
/// optimum: Δ = 0.005 over ± half a coarse step, then Δ = 0.001 over ± one
/// medium step. That finds the fine optimum of a full Δ = 0.001 window
/// around the coarse one with a tenth of its solves (the limited solves
/// cost several times the free ones).
pub const FMAX_MEDIUM_STEP: f64 = 0.005;
pub const FMAX_FINE_HALF_WIDTH: f64 = 0.005;
/// Samples of the time histories.
pub const SAMPLES: usize = 401;
/// Distances from S along the diagonal for the Remark 4 table [m].
pub const APPROACH: [f64; 8] = [0.05, 0.02, 0.01, 0.005, 0.002, 0.001, 5e-4, 2e-4];
/// Distances from S along the diagonal where the quintic optimum's cost
/// rises again [m].
pub const VERY_NEAR_S: [f64; 2] = [1e-6, 1e-8];

/// Coarse grid, fine grid around its optimum, refinement from the fine one.
#[derive(Serialize)]
pub struct Search {
    pub coarse: GridResult,
    pub fine: Option<GridResult>,
    pub refined: Option<Refined>,
}

impl Search {
    pub fn best(&self) -> Option<&BaseResult> {
        self.fine
            .as_ref()
            .and_then(|f| f.best())
            .or(self.coarse.best())
    }
}

pub fn search<D: Dynamics>(opt: &BaseSolver<'_, D, 2>, with_refine: bool) -> Search {
    let go = GridOptions::default();
    let (coarse, fine) = coarse_to_fine(opt, &COARSE, FINE_STEP, FINE_HALF_WIDTH, &go, None)
        .expect("valid coarse and fine grids");
    let refined = match (with_refine, fine.as_ref().and_then(|f| f.best())) {
        (true, Some(b)) => refine(opt, b, &RefineOptions::default()).ok(),
        _ => None,
    };
    Search {
        coarse,
        fine,
        refined,
    }
}

/// The Sec. VII experiment.
#[derive(Serialize)]
pub struct ForceLimit {
    pub fmax: f64,
    /// The smallest F_max any quintic motion allows [N].
    pub min_fmax: Option<f64>,
    pub coarse: GridResult,
    pub medium: Option<GridResult>,
    pub fine: Option<GridResult>,
    /// max ‖F‖ at the limited optimum, on the dense check's grid [N].
    pub peak_force: Option<f64>,
}

impl ForceLimit {
    pub fn best(&self) -> Option<&BaseResult> {
        [&self.fine, &self.medium]
            .iter()
            .find_map(|g| g.as_ref().and_then(|g| g.best()))
            .or(self.coarse.best())
    }
}

pub fn search_limited<D: Dynamics>(opt: &BaseSolver<'_, D, 2>, fmax: f64) -> ForceLimit {
    let go = GridOptions::default();
    let coarse = solve_grid(opt, &COARSE, &go, None).expect("valid coarse grid");
    let around = |g: Option<&GridResult>, half: f64, step: f64| {
        g.and_then(|g| fine_around(opt, g, half, step, &go, None).expect("valid grid"))
    };
    let medium = around(Some(&coarse), COARSE.step / 2.0, FMAX_MEDIUM_STEP);
    let fine = around(medium.as_ref(), FMAX_FINE_HALF_WIDTH, FINE_STEP);
    let mut r = ForceLimit {
        fmax,
        min_fmax: opt.min_fmax(),
        coarse,
        medium,
        fine,
        peak_force: None,
    };
    r.peak_force = r.best().and_then(|b| {
        let rep = b.report.as_ref()?;
        opt.verify_force_limit(b.base(), &rep.phi)?.ok()
    });
    r
}

/// Costs of the quintic and cubic optima as the base approaches S.
#[derive(Serialize)]
pub struct Approach {
    pub distance: f64,
    pub base: Base,
    pub quintic: Option<f64>,
    pub cubic: Option<f64>,
}

pub fn fmt_point(p: Base) -> String {
    format!("({:.4}, {:.4})", p[0], p[1])
}

/// Solved motion histories at a grid optimum.
pub fn histories_at<D: Dynamics>(
    opt: &BaseSolver<'_, D, 2>,
    b: &BaseResult,
    duration: f64,
) -> Option<(Trajectory, Vec<Instant<2>>)> {
    let rep = b.report.as_ref()?;
    let traj = opt.trajectory(&rep.phi);
    let h = history(
        opt.branch(b.elbow).dynamics(),
        &traj,
        b.base(),
        duration,
        SAMPLES,
    );
    Some((traj, h))
}

/// The paper's mechanism with link 1's inertia as the paper prints it,
/// 0.130 kg m² (docs/model.md fixes the uniform rod's 0.129).
pub fn printed_i1_mechanism(m: &door_params::Mechanism) -> door_params::Mechanism {
    door_params::Mechanism { i1: 0.130, ..*m }
}
