//! `door-opt reproduce`: every experiment of the paper, with the rows of
//! the summary and the data of every figure.

pub mod actuator;
pub mod commands;
pub mod figure_data;
pub mod other_arms;
pub mod paper;
mod paper_figures;
pub mod real_doors;
pub mod robust;
pub mod rows;
mod rows_sections;
pub mod summary;

pub use paper::{
    printed_i1_mechanism, Approach, ForceLimit, Search, APPROACH, COARSE, FINE_HALF_WIDTH,
    FINE_STEP, FMAX, FMAX_FINE_HALF_WIDTH, FMAX_MEDIUM_STEP, VERY_NEAR_S,
};

use std::time::Instant as Clock;

use serde::Serialize;

use crate::dynamics::{Base, Dynamics};
use crate::figures::FigureSet;
use door_params::Source;

use crate::base::history::{history, history_limited, Instants, Peaks};
use crate::base::{BaseResult, BaseSolver, Options};
use crate::dynamics::evaluator::EvaluatorKind;
use crate::dynamics::generated::GeneratedModel;
use crate::dynamics::handwritten::Handwritten;
use crate::dynamics::reach::Reachability;
use crate::motion::SplineKind;
use crate::singular::{singular_report, SingularReport};

use actuator::{actuator_limits, ActuatorLimits};
use commands::PAPER_BASE;
use figure_data::{cost_map, door_angle, forces, poses, torques};
use paper::{fmt_point, histories_at, search, search_limited, SAMPLES};
use paper_figures::{
    actuator_figures, body_figures, paper_door_of, real_door_figures, robust_figures,
};
use real_doors::{real_doors, RealDoor};
use robust::{robust_placement, RobustPlacement};
use rows::{summary_rows, Results};
use summary::Summary;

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
            ..base_opts.clone()
        },
    );
    let cubic = BaseSolver::new(
        paper_d,
        &f.mechanism,
        &f.task,
        Options {
            kind: SplineKind::Cubic,
            ..base_opts.clone()
        },
    );
    let light_opt = BaseSolver::new(
        light_d,
        &light.file.mechanism,
        &light.file.task,
        Options {
            kind: SplineKind::Quintic,
            ..base_opts.clone()
        },
    );
    let limited = BaseSolver::new(
        paper_d,
        &f.mechanism,
        &f.task,
        Options {
            kind: SplineKind::Quintic,
            fmax: Some(FMAX),
            ..base_opts.clone()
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
            ..base_opts.clone()
        },
    );
    let printed_j = printed.solve_at(PAPER_BASE, None).cost;
    let refined_peaks =
        |opt: &BaseSolver<'_, D, 2>, b: &BaseResult, fmax: Option<f64>| -> Option<Peaks> {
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
                || real_doors(make, base_opts.clone(), SAMPLES, false),
                || real_doors(make, base_opts.clone(), SAMPLES, true),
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
                                base_opts.clone(),
                                SAMPLES,
                            )
                        },
                        || robust_placement(make, base_opts.clone()),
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
