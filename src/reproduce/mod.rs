//! `door-opt reproduce`: every experiment of the paper, with the rows of
//! the summary and the data of every figure.

pub mod actuator;
pub mod figure_data;
pub mod other_arms;
pub mod real_doors;
pub mod robust;
pub mod rows;
pub mod summary;

use std::time::Instant as Clock;

use serde::Serialize;

use crate::dynamics::{Base, Dynamics};
use crate::figures::FigureSet;
use door_params::Source;

use crate::base::history::{history, history_limited, Instant, Instants, Peaks};
use crate::base::{BaseResult, BaseSolver, Options};
use crate::dynamics::evaluator::EvaluatorKind;
use crate::dynamics::generated::GeneratedModel;
use crate::dynamics::handwritten::Handwritten;
use crate::dynamics::reach::Reachability;
use crate::motion::{SplineKind, Trajectory};
use crate::search::{
    coarse_to_fine, fine_around, refine, solve_grid, GridOptions, GridResult, GridSpec,
};
use crate::search::{RefineOptions, Refined};
use crate::singular::{singular_report, SingularReport};

use actuator::{actuator_limits, ActuatorLimits};
use figure_data::{
    cost_map, door_angle, forces, poses, real_doors_sweep, torque_map, torques, torques_limited,
};
use real_doors::{real_doors, RealDoor, SHOWN_SIZE};
use robust::{robust_placement, RobustPlacement};
use rows::{summary_rows, Results, PAPER_BASE};
use summary::Summary;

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
const SAMPLES: usize = 401;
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

fn search<D: Dynamics>(opt: &BaseSolver<'_, D>, with_refine: bool) -> Search {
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

fn search_limited<D: Dynamics>(opt: &BaseSolver<'_, D>, fmax: f64) -> ForceLimit {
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

/// Everything a reproduction computed.
#[derive(Serialize)]
pub struct Reproduction {
    pub summary: Summary,
    pub paper: Search,
    pub cubic: Search,
    pub light_door: Search,
    pub force_limit: ForceLimit,
    pub approach: Vec<Approach>,
    pub singular: SingularReport,
    /// The paper's arm and door with EN 1154 closers of sizes 1–4.
    pub real_doors: Vec<RealDoor>,
    /// The same with the robot's body (params/door-closer-robot.toml).
    pub real_doors_body: Vec<RealDoor>,
    /// The paper's arm with torque limits below its optimum's peaks.
    pub actuator_limits: ActuatorLimits,
    pub robust_placement: RobustPlacement,
    /// A UR5e's joints 2–4 as a three-link arm with a rigid grasp.
    pub other_arms: Vec<other_arms::OtherArm>,
    #[serde(skip)]
    pub figures: FigureSet,
}

pub(crate) fn fmt_point(p: Base) -> String {
    format!("({:.4}, {:.4})", p[0], p[1])
}

/// Solved motion histories at a grid optimum.
fn histories_at<D: Dynamics>(
    opt: &BaseSolver<'_, D>,
    b: &BaseResult,
    duration: f64,
) -> Option<(Trajectory, Vec<Instant>)> {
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

fn run<D: Dynamics, L: Dynamics>(
    paper_d: &D,
    light_d: &L,
    printed_i1: &D,
    make: &(dyn Fn(&door_params::Mechanism) -> D + Sync),
    src: &Source,
    base_opts: Options,
) -> Reproduction {
    let clock = Clock::now();
    let f = &src.file;
    let light = Source::light_door();
    let quintic = BaseSolver::new(
        paper_d,
        &f.mechanism,
        &f.task,
        Options {
            kind: SplineKind::Quintic,
            ..base_opts
        },
    );
    let cubic = BaseSolver::new(
        paper_d,
        &f.mechanism,
        &f.task,
        Options {
            kind: SplineKind::Cubic,
            ..base_opts
        },
    );
    let light_opt = BaseSolver::new(
        light_d,
        &light.file.mechanism,
        &light.file.task,
        Options {
            kind: SplineKind::Quintic,
            ..base_opts
        },
    );
    let limited = BaseSolver::new(
        paper_d,
        &f.mechanism,
        &f.task,
        Options {
            kind: SplineKind::Quintic,
            fmax: Some(FMAX),
            ..base_opts
        },
    );
    let s_loc = Reachability::new(&f.mechanism, &f.task).singular_location();

    // The sections are independent: rayon runs them side by side, which
    // fills the cores that one grid's last rows leave idle.
    let ((paper, cubic_s), (light_s, force_s)) = rayon::join(
        || rayon::join(|| search(&quintic, true), || search(&cubic, false)),
        || {
            rayon::join(
                || search(&light_opt, false),
                || search_limited(&limited, FMAX),
            )
        },
    );
    let singular = singular_report(paper_d, &f.mechanism, &f.task);

    let mut figures = FigureSet::default();
    let duration = f.task.duration;
    let opt_hist = paper
        .best()
        .and_then(|b| histories_at(&quintic, b, duration).map(|(t, h)| (b.clone(), t, h)));
    // Sec. VII: its optimum and the histories there with the limit.
    let limited_hist = force_s.best().and_then(|b| {
        let rep = b.report.as_ref()?;
        let traj = limited.trajectory(&rep.phi);
        let h = history_limited(paper_d, &traj, b.base(), duration, SAMPLES, FMAX);
        Some((b.clone(), h))
    });
    if let Some((b, traj, h)) = &opt_hist {
        let at = fmt_point(b.base());
        figures.histories.push((
            "fig4_door_angle".into(),
            door_angle(
                &format!("Door motion at the optimum {at} (Fig. 4)"),
                &[("", h.as_slice())],
            ),
        ));
        figures.histories.push((
            "fig5_torque".into(),
            torques(&format!("Joint torques at the optimum {at} (Fig. 5)"), h),
        ));
        let free_case = format!("without limit, base {at}");
        let limited_case = limited_hist
            .as_ref()
            .map(|(lb, _)| format!("with Fₘₐₓ = {FMAX} N, base {}", fmt_point(lb.base())));
        let mut cases = vec![(free_case.as_str(), h.as_slice())];
        if let (Some(name), Some((_, l))) = (&limited_case, &limited_hist) {
            cases.push((name.as_str(), l.as_slice()));
        }
        figures.histories.push((
            "fig9_force".into(),
            forces(
                &format!("Hand force F without and with Fₘₐₓ = {FMAX} N (Fig. 9)"),
                &cases,
                limited_hist.as_ref().map(|_| FMAX),
            ),
        ));
        if limited_hist.is_some() {
            figures.histories.push((
                "fig8_door_angle_force_limit".into(),
                door_angle(
                    &format!("Door motion without and with Fₘₐₓ = {FMAX} N (Fig. 8)"),
                    &cases,
                ),
            ));
        }
        figures.motions.push((
            "motion_at_optimum".into(),
            poses(
                paper_d,
                &format!("Arm motion at the optimum {}", fmt_point(b.base())),
                "optimum",
                traj,
                b.base(),
                duration,
                8,
            ),
        ));
    }

    let approach: Vec<Approach> = s_loc
        .map(|s| {
            APPROACH
                .iter()
                .map(|&dist| {
                    let base = [s[0] + dist / 2f64.sqrt(), s[1] + dist / 2f64.sqrt()];
                    Approach {
                        distance: dist,
                        base,
                        quintic: quintic.solve_at(base, None).cost,
                        cubic: cubic.solve_at(base, None).cost,
                    }
                })
                .collect()
        })
        .unwrap_or_default();
    // Very near S, and at S with rest enforced (Sec. VI-A).
    let near_s: Vec<(f64, Base, Option<f64>)> = s_loc
        .map(|s| {
            VERY_NEAR_S
                .iter()
                .map(|&d| {
                    let b = [s[0] + d / 2f64.sqrt(), s[1] + d / 2f64.sqrt()];
                    (d, b, quintic.solve_at(b, None).cost)
                })
                .collect()
        })
        .unwrap_or_default();
    let rest_at_s = s_loc.and_then(|s| match quintic.solve_at(s, None).status {
        crate::base::PointStatus::Singular { rest_cost, .. } => rest_cost,
        _ => None,
    });
    let printed = BaseSolver::new(
        printed_i1,
        &printed_i1_mechanism(&f.mechanism),
        &f.task,
        Options {
            kind: SplineKind::Quintic,
            ..base_opts
        },
    );
    let printed_j = printed.solve_at(PAPER_BASE, None).cost;
    let refined_peaks =
        |opt: &BaseSolver<'_, D>, b: &BaseResult, fmax: Option<f64>| -> Option<Peaks> {
            let rep = b.report.as_ref()?;
            let traj = opt.trajectory(&rep.phi);
            let h = match fmax {
                Some(fm) => history_limited(paper_d, &traj, b.base(), duration, SAMPLES, fm),
                None => history(paper_d, &traj, b.base(), duration, SAMPLES),
            };
            Some(Instants::new(paper_d, &traj, b.base(), duration, fmax).refined_peaks(&h))
        };
    let free_peaks = paper.best().and_then(|b| refined_peaks(&quintic, b, None));
    let limited_peaks = force_s
        .best()
        .and_then(|b| refined_peaks(&limited, b, Some(FMAX)));
    let ((doors, doors_body), ((act, robust), others)) = rayon::join(
        || {
            rayon::join(
                || real_doors(make, base_opts, SAMPLES, false),
                || real_doors(make, base_opts, SAMPLES, true),
            )
        },
        || {
            rayon::join(
                || {
                    rayon::join(
                        || {
                            actuator_limits(
                                make,
                                (&f.mechanism, &f.task),
                                &COARSE,
                                base_opts,
                                SAMPLES,
                            )
                        },
                        || robust_placement(make, base_opts),
                    )
                },
                other_arms::other_arms,
            )
        },
    );
    let rows = summary_rows(&Results {
        paper: &paper,
        cubic: &cubic_s,
        light: &light_s,
        force: &force_s,
        approach: &approach,
        singular: &singular,
        s: s_loc,
        free_peaks,
        limited_peaks,
        near_s: &near_s,
        rest_at_s,
        printed_i1: printed_j,
        real_doors: &doors,
        real_doors_body: &doors_body,
        actuator: &act,
        robust: &robust,
        other_arms: &others,
    });
    for (k, a) in others.iter().enumerate() {
        let stem = ["other_arms_ur5e", "other_arms_ur5e_closer"][k];
        if let Some(m) = &a.map {
            figures.maps.push((format!("{stem}_map"), m.clone()));
        }
        if let Some(m) = &a.motion {
            figures.motions.push((format!("{stem}_motion"), m.clone()));
        }
    }
    actuator_figures(
        &mut figures,
        &act,
        s_loc,
        paper_door_of(&f.mechanism, &f.task),
    );
    robust_figures(
        &mut figures,
        &robust,
        s_loc,
        paper_door_of(&f.mechanism, &f.task),
    );
    real_door_figures(
        &mut figures,
        &doors,
        opt_hist.as_ref().map(|(b, _, h)| (b, h)),
    );
    body_figures(&mut figures, &doors_body, &doors);

    // Figures of the grids and of the mechanism at S.
    let door_of = |m: &door_params::Mechanism, t: &door_params::Task| {
        Some(crate::figures::Door {
            length: m.l3,
            final_angle: t.final_angle,
            ..Default::default()
        })
    };
    let paper_door = door_of(&f.mechanism, &f.task);
    if let Some(m) = cost_map(
        "Optimal cost J over the base location (Fig. 2)",
        &paper.coarse,
        s_loc,
        paper_door,
    ) {
        figures.maps.push(("fig2_cost_coarse".into(), m));
    }
    if let Some(m) = paper
        .fine
        .as_ref()
        .and_then(|g| cost_map("Optimal cost J near S (Fig. 3)", g, s_loc, paper_door))
    {
        figures.maps.push(("fig3_cost_fine".into(), m));
    }
    if let Some(m) = cost_map(
        &format!("Optimal cost J with Fₘₐₓ = {FMAX} N (Sec. VII)"),
        &force_s.coarse,
        s_loc,
        paper_door,
    ) {
        figures.maps.push(("fig7_force_limit_map".into(), m));
    }
    if let Some(m) = cost_map(
        "Light door (Remark 5): J over the base location",
        &light_s.coarse,
        s_loc,
        door_of(&light.file.mechanism, &light.file.task),
    ) {
        figures.maps.push(("light_door_map".into(), m));
    }
    if let Some(m) = cubic_s
        .fine
        .as_ref()
        .and_then(|g| cost_map("Cubic splines (Remark 4): J near S", g, s_loc, paper_door))
    {
        figures.maps.push(("cubic_map_fine".into(), m));
    }
    if let Some(s) = s_loc {
        let r = quintic.solve_at(s, None);
        if let Some(rep) = &r.report {
            let traj = quintic.trajectory(&rep.phi);
            figures.mechanisms.push((
                "fig6_mechanism_at_s".into(),
                poses(
                    paper_d,
                    "The arm at S, stretched at t = 0 and t = T (Fig. 6)",
                    "S",
                    &traj,
                    s,
                    duration,
                    2,
                ),
            ));
        }
    }

    let summary = Summary {
        version: env!("CARGO_PKG_VERSION").to_owned(),
        params: src.origin.clone(),
        evaluator: paper_d.name(),
        rows,
        elapsed_s: clock.elapsed().as_secs_f64(),
    };
    Reproduction {
        summary,
        paper,
        cubic: cubic_s,
        light_door: light_s,
        force_limit: force_s,
        approach,
        singular,
        real_doors: doors,
        real_doors_body: doors_body,
        actuator_limits: act,
        robust_placement: robust,
        other_arms: others,
        figures,
    }
}

fn paper_door_of(
    m: &door_params::Mechanism,
    t: &door_params::Task,
) -> Option<crate::figures::Door> {
    Some(crate::figures::Door {
        length: m.l3,
        final_angle: t.final_angle,
        ..Default::default()
    })
}

/// The robust-placement figures: the sweep figure and the regret map.
fn robust_figures(
    figures: &mut FigureSet,
    r: &RobustPlacement,
    s_loc: Option<Base>,
    door: Option<crate::figures::Door>,
) {
    use crate::sweep::figures::{robust_map, sweep_figure};
    let n = r.scenarios.len();
    if let Some(h) = sweep_figure(
        "Best base and J* against the door's mass, per closer preload (Δ = 0.1 m grid)",
        &r.varies,
        &r.scenarios,
        &r.grids,
    ) {
        figures.histories.push(("robust_sweep".into(), h));
    }
    let title = format!(
        "Regret max J/J* over {n} doors (mass 5–45 kg, closer 0–10 N·m); coloured: works for all"
    );
    if let Some(m) = robust_map(&title, &r.regret, &r.grids, s_loc, door) {
        figures.maps.push(("robust_regret_map".into(), m));
    }
}

/// The actuator-limits figures: the torque scale over the base plane
/// (coarse, near S, with a closer) and the limited motion's torques
/// against the limits.
fn actuator_figures(
    figures: &mut FigureSet,
    act: &ActuatorLimits,
    s_loc: Option<Base>,
    door: Option<crate::figures::Door>,
) {
    let lim = format!(
        "|τ₁| ≤ {} N·m, |τ₂| ≤ {} N·m",
        act.torque_max[0], act.torque_max[1]
    );
    for (stem, title, g) in [
        (
            "torque_scale_map",
            format!("Torque needed to open the door from here, s (limits {lim})"),
            &act.coarse,
        ),
        (
            "torque_scale_near_s",
            format!("Torque needed near S, s (limits {lim})"),
            &act.near_s,
        ),
        (
            "torque_scale_closer",
            format!("Torque needed with a size 2 closer, s (limits {lim})"),
            &act.closer,
        ),
    ] {
        if let Some(m) = torque_map(&title, g, s_loc, door) {
            figures.maps.push((stem.into(), m));
        }
    }
    if let Some((b, lim_h, free_h)) = &act.histories {
        let at = fmt_point(*b);
        let cases: Vec<(&str, &[Instant])> = vec![
            ("within the limits", lim_h.as_slice()),
            ("without limits", free_h.as_slice()),
        ];
        figures.histories.push((
            "torque_limited".into(),
            torques_limited(
                &format!("Joint torques at the best feasible base {at}, limits dashed"),
                &cases,
                act.torque_max,
            ),
        ));
    }
}

/// The real door of the shown size with the robot's body: the cost map of
/// its grid with the best collision-free base (its footprint drawn) and
/// the optimum without the body, the leaf's swept sector and the wall; and
/// the least clearance over the motion at each base.
fn body_figures(figures: &mut FigureSet, body: &[RealDoor], bare: &[RealDoor]) {
    let find = |v: &'_ [RealDoor]| -> Option<usize> { v.iter().position(|d| d.size == SHOWN_SIZE) };
    let (Some(d), Some(b)) = (find(body).map(|i| &body[i]), find(bare).map(|i| &bare[i])) else {
        return;
    };
    let src = real_doors::robot_source(d.preload);
    let Some(g) = src.file.geometry else { return };
    let door = crate::figures::Door {
        length: src.file.mechanism.l3,
        final_angle: src.file.task.final_angle,
        width: Some(g.door_width),
        wall: g.wall,
        footprint: Some(g.base_radius),
    };
    let title = format!(
        "Size {} closer ({} N m) with the robot's body: J over the base",
        d.size, d.preload
    );
    let Some(mut m) = cost_map(&title, &d.coarse, None, Some(door)) else {
        return;
    };
    m.optimum_label = Some("best clear base".to_owned());
    m.other = b
        .refined
        .as_ref()
        .map(|r| ([r.x, r.y], "optimum without the body".to_owned()));
    let label = m.optimum_label.clone();
    figures.maps.push(("real_doors_body_map".into(), m));
    let title = format!(
        "Size {} closer with the robot's body: least clearance over the motion",
        d.size
    );
    let Some(mut c) = figure_data::clearance_map(&title, &d.coarse, door) else {
        return;
    };
    c.optimum_label = label;
    figures.maps.push(("real_doors_clearance_map".into(), c));
    if let Some(m) = &d.motion {
        figures
            .motions
            .push(("real_doors_body_motion".into(), m.clone()));
    }
}

/// The real-doors figures: J*, the best base and the peak force against
/// the closing moment, and the motion for one size beside the free door's.
fn real_door_figures(
    figures: &mut FigureSet,
    doors: &[RealDoor],
    free: Option<(&BaseResult, &Vec<Instant>)>,
) {
    if let Some(h) = real_doors_sweep(
        "Real doors: the best base and J* against the closer size (EN 1154 sizes 1–4)",
        doors,
    ) {
        figures.histories.push(("real_doors_sweep".into(), h));
    }
    let Some(shown) = doors.iter().find(|d| d.size == SHOWN_SIZE) else {
        return;
    };
    let (Some(b), Some(h)) = (&shown.at_best, &shown.history) else {
        return;
    };
    let name = format!(
        "size {} closer ({} N m), base {}",
        shown.size,
        shown.preload,
        fmt_point(b.base())
    );
    let mut cases: Vec<(&str, &[Instant])> = vec![(name.as_str(), h.as_slice())];
    let free_name = free.map(|(fb, _)| format!("free door, base {}", fmt_point(fb.base())));
    if let (Some(n), Some((_, fh))) = (&free_name, free) {
        cases.push((n.as_str(), fh.as_slice()));
    }
    figures.histories.push((
        "real_door_angle".into(),
        door_angle(
            &format!("Door motion with a size {SHOWN_SIZE} closer, at its optimum (cf. Fig. 4)"),
            &cases,
        ),
    ));
    figures.histories.push((
        "real_door_torque".into(),
        torques(
            &format!(
                "Joint torques with a size {SHOWN_SIZE} closer, at its optimum {} (cf. Fig. 5)",
                fmt_point(b.base())
            ),
            h,
        ),
    ));
}

/// The paper's mechanism with link 1's inertia as the paper prints it,
/// 0.130 kg m² (docs/model.md fixes the uniform rod's 0.129).
pub fn printed_i1_mechanism(m: &door_params::Mechanism) -> door_params::Mechanism {
    door_params::Mechanism { i1: 0.130, ..*m }
}

/// Runs every experiment of the paper (its model, and the light door of
/// Remark 5) with the chosen evaluator.
pub fn reproduce(kind: EvaluatorKind, opts: Options) -> Reproduction {
    let src = Source::paper();
    let m = src.file.mechanism;
    let light = Source::light_door().file.mechanism;
    let printed = printed_i1_mechanism(&m);
    match kind {
        EvaluatorKind::Generated => run(
            &GeneratedModel::for_mechanism(&m),
            &GeneratedModel::for_mechanism(&light),
            &GeneratedModel::for_mechanism(&printed),
            &|m| GeneratedModel::for_mechanism(m),
            &src,
            opts,
        ),
        EvaluatorKind::Handwritten => run(
            &Handwritten::new(m),
            &Handwritten::new(light),
            &Handwritten::new(printed),
            &|m| Handwritten::new(*m),
            &src,
            opts,
        ),
    }
}
