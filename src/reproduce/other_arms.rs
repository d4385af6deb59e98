//! "Other arms" (issue 22): a UR5e's joints 2–4 as a three-link arm with a
//! rigid grasp (params/ur5e-planar.toml), on the paper's door and on the
//! EN 1154 size 2 closer door (params/ur5e-planar-closer.toml), through
//! the same path as every arm: the grid, its refinement, the motion at
//! the refined base with its peaks; a map and a motion figure.

use serde::Serialize;

use door_params::Source;

use crate::base::history::Peaks;
use crate::base::{BaseResult, BaseSolver, Options, SolvedMotion};
use crate::dynamics::arm::ArmModel;
use crate::dynamics::rigid_three::RigidThree;
use crate::figures::{CostMap, Door, Mechanism as FigureMechanism};
use crate::search::{refine, solve_grid, GridOptions, GridSpec, RefineOptions};

use super::figure_data::{cost_map, poses};

/// The grid of both doors: the UR5e reaches farther than the paper's arm.
pub const GRID: GridSpec = GridSpec {
    x: (-1.5, 0.5),
    y: (-1.5, 0.0),
    step: 0.1,
};
/// Frames of the motion figure.
const FRAMES: usize = 8;
/// Samples of the motion whose peaks are reported (as `optimize`'s).
const SAMPLES: usize = 201;

/// One solved base, for the summary and figures.
#[derive(Clone, Debug, Serialize)]
pub struct ArmPoint {
    pub x: f64,
    pub y: f64,
    pub cost: f64,
    pub phi: Vec<f64>,
}

/// The motion at the refined base and its true peaks.
#[derive(Clone, Debug, Serialize)]
pub struct AtBest {
    pub point: ArmPoint,
    pub peaks: Peaks,
}

/// One arm on one door.
#[derive(Serialize)]
pub struct OtherArm {
    /// The params file, as the commands name it.
    pub params: &'static str,
    /// The door, in a few words.
    pub door: &'static str,
    /// Bases of the grid, and how many are usable.
    pub bases: usize,
    pub usable: usize,
    pub coarse: Option<ArmPoint>,
    /// The refined optimum from the grid's best (`grid --refine`).
    pub refined: Option<ArmPoint>,
    /// The motion at that base solved afresh, as `optimize` does: its
    /// peaks and the motion figure.
    pub at_best: Option<AtBest>,
    /// |τ_k| limits of the file [N m].
    pub torque_max: Option<Vec<f64>>,
    #[serde(skip)]
    pub map: Option<CostMap>,
    #[serde(skip)]
    pub motion: Option<FigureMechanism>,
}

fn point(r: &BaseResult) -> Option<ArmPoint> {
    Some(ArmPoint {
        x: r.x,
        y: r.y,
        cost: r.cost.filter(|_| r.status.is_ok())?,
        phi: r.report.as_ref()?.phi.clone(),
    })
}

/// Both doors.
pub fn other_arms() -> Vec<OtherArm> {
    [
        (
            "params/ur5e-planar.toml",
            "the paper's door",
            Source::ur5e_planar(),
        ),
        (
            "params/ur5e-planar-closer.toml",
            "the size 2 closer door",
            Source::ur5e_planar_closer(),
        ),
    ]
    .into_iter()
    .map(|(name, door, s)| one(name, door, &s))
    .collect()
}

fn one(params: &'static str, door: &'static str, s: &Source) -> OtherArm {
    let f = &s.file;
    let arm = RigidThree::new(&f.arm, &f.mechanism, f.mechanism.elbow);
    let opt = BaseSolver::new(&arm, &f.mechanism, &f.task, Options::for_file(f));
    let g = solve_grid(&opt, &GRID, &GridOptions::default(), None).expect("a valid grid");
    let best = g.best().cloned();
    let refined = best
        .as_ref()
        .and_then(|b| refine(&opt, b, &RefineOptions::default()).ok());
    let fresh = refined
        .as_ref()
        .map(|r| opt.solve_at([r.x, r.y], None))
        .filter(|r| r.status.is_ok());
    let at_best = fresh.as_ref().and_then(|r| {
        let m = SolvedMotion::of(&opt, r, SAMPLES).ok()?;
        Some(AtBest {
            point: point(r)?,
            peaks: m.peaks,
        })
    });
    let fig_door = Door {
        length: f.mechanism.l3,
        final_angle: f.task.final_angle,
        ..Default::default()
    };
    let title = format!("UR5e joints 2–4, rigid grasp ({door}): J");
    OtherArm {
        params,
        bases: g.points.len(),
        usable: g.points.iter().filter(|p| p.status.is_ok()).count(),
        coarse: best.as_ref().and_then(point),
        torque_max: f.limits.torque_max.clone(),
        map: cost_map(&title, &g, None, Some(fig_door)),
        motion: at_best.as_ref().map(|a| motion(&opt, &a.point, door)),
        refined: refined.map(|r| ArmPoint {
            x: r.x,
            y: r.y,
            cost: r.cost,
            phi: Vec::new(),
        }),
        at_best,
        door,
    }
}

fn motion<D: ArmModel<3>>(opt: &BaseSolver<'_, D, 3>, p: &ArmPoint, door: &str) -> FigureMechanism {
    let traj = opt.trajectory(&p.phi);
    let title = format!(
        "UR5e joints 2–4, rigid grasp, at its optimum ({:.3}, {:.3}) ({door})",
        p.x, p.y
    );
    poses(
        opt.dynamics(),
        &title,
        "optimum",
        &traj,
        [p.x, p.y],
        opt.spline().duration(),
        FRAMES,
    )
}
