//! "Real doors": the paper's arm and door with an overhead closer of each
//! EN 1154 power size 1–4 (params/door-closer.toml, its preload set per
//! size), the door stop on: the best base and J for each, the peaks there,
//! and the histories for size 2, beside the free door's.

use serde::Serialize;

use door_params::{Mechanism, Set, Source, DOOR_CLOSER_ROBOT_TOML, DOOR_CLOSER_TOML};

use crate::base::history::{history, Instant, Instants, Peaks};
use crate::base::{BaseResult, BaseSolver, Options};
use crate::dynamics::Dynamics;
use crate::figures::data::{BodyShapes, Mechanism as FigureMechanism};
use crate::reproduce::figure_data::poses;
use crate::reproduce::paper::fmt_point;
use crate::search::{
    refine, solve_grid, GridOptions, GridResult, GridSpec, RefineOptions, Refined,
};

/// EN 1154 power sizes and their least closing moments [N m] (sizes 1–4:
/// doors up to 1100 mm wide and 80 kg).
pub const CLOSER_SIZES: [(u8, f64); 4] = [(1, 9.0), (2, 13.0), (3, 18.0), (4, 26.0)];
/// The size whose histories are drawn (the paper's 32.1 kg door's).
pub const SHOWN_SIZE: u8 = 2;
/// The search: [−1, 0]² at Δ = 0.1, then the continuous refinement (a
/// closer's solve runs 8 starts, so the paper's Δ = 0.05 would cost four
/// times as much for a map that the refinement does not need).
pub const GRID: GridSpec = GridSpec {
    x: (-1.0, 0.0),
    y: (-1.0, 0.0),
    step: 0.1,
};

/// One closer size.
#[derive(Serialize)]
pub struct RealDoor {
    pub size: u8,
    pub preload: f64,
    pub coarse: GridResult,
    pub refined: Option<Refined>,
    /// The motion at the refined base, solved afresh (as `optimize` does),
    /// and its peaks.
    #[serde(skip)]
    pub at_best: Option<BaseResult>,
    #[serde(skip)]
    pub peaks: Option<Peaks>,
    #[serde(skip)]
    pub history: Option<Vec<Instant<2>>>,
    /// With the body, the shown size's motion drawn with its solid shapes.
    #[serde(skip)]
    pub motion: Option<FigureMechanism>,
}

/// The closer file with size k's preload.
pub fn closer_source(preload: f64) -> Source {
    let set = Set::number("door.closer.preload", preload);
    Source::builtin_with(DOOR_CLOSER_TOML, "params/door-closer.toml", &[set])
}

/// The same door and robot with a body (params/door-closer-robot.toml).
pub fn robot_source(preload: f64) -> Source {
    let set = Set::number("door.closer.preload", preload);
    Source::builtin_with(
        DOOR_CLOSER_ROBOT_TOML,
        "params/door-closer-robot.toml",
        &[set],
    )
}

/// Every size, with `make` building the model of a mechanism; with
/// `body`, the robot of params/door-closer-robot.toml (its geometry, its
/// joint ranges and both elbows).
pub fn real_doors<D: Dynamics>(
    make: &(dyn Fn(&Mechanism) -> D + Sync),
    opts: Options,
    samples: usize,
    body: bool,
) -> Vec<RealDoor> {
    CLOSER_SIZES
        .iter()
        .map(|&(size, preload)| {
            let src = if body {
                robot_source(preload)
            } else {
                closer_source(preload)
            };
            let (m, t) = (&src.file.mechanism, &src.file.task);
            let f = &src.file;
            let opts = Options {
                arm: f.limits.clone(),
                geometry: f.geometry,
                elbow: f.elbow,
                ..opts
            };
            let d = make(m);
            let opt = BaseSolver::new(&d, m, t, opts);
            let coarse = solve_grid(&opt, &GRID, &GridOptions::default(), None)
                .expect("valid real-doors grid");
            // With the body the best base presses against the footprint or a
            // joint range, where the continuous refinement stalls at many
            // multi-start solves: the grid's best stands.
            let refined = if body {
                None
            } else {
                coarse
                    .best()
                    .and_then(|b| refine(&opt, b, &RefineOptions::default()).ok())
            };
            let at_best = match &refined {
                Some(r) => Some(opt.solve_at([r.x, r.y], None)),
                None if body => coarse.best().cloned(),
                None => None,
            };
            let mut motion = None;
            let (peaks, history) =
                match at_best.as_ref().and_then(|b| Some((b, b.report.as_ref()?))) {
                    Some((b, rep)) => {
                        let traj = opt.trajectory(&rep.phi);
                        let d = opt.branch(b.elbow).dynamics();
                        let h = history(d, &traj, b.base(), t.duration, samples);
                        let p =
                            Instants::new(d, &traj, b.base(), t.duration, None).refined_peaks(&h);
                        if let (Some(g), true) = (f.geometry, size == SHOWN_SIZE) {
                            let title = format!(
                                "Size {size} with the robot's body: the motion at {}",
                                fmt_point(b.base())
                            );
                            let mut m = poses(d, &title, "base", &traj, b.base(), t.duration, 8);
                            m.body = Some(body_shapes(&g));
                            motion = Some(m);
                        }
                        (Some(p), Some(h))
                    }
                    None => (None, None),
                };
            RealDoor {
                size,
                preload,
                coarse,
                refined,
                at_best,
                peaks,
                history,
                motion,
            }
        })
        .collect()
}

/// The shapes a pose figure draws, from the params' geometry.
fn body_shapes(g: &door_params::Geometry) -> BodyShapes {
    BodyShapes {
        base_radius: g.base_radius,
        link_radius: g.link_radius,
        hand_length: g.hand_length,
        door_width: g.door_width,
        door_thickness: g.door_thickness,
        wall: g.wall,
    }
}
