//! The figures of the sections beyond the grids of the paper: the real
//! doors, the robot's body, the actuator limits and robust placement.

use crate::base::history::Instant;
use crate::base::BaseResult;
use crate::dynamics::Base;
use crate::figures::{FigureSet, TimeHistory};

use super::actuator::ActuatorLimits;
use super::figure_data::{cost_map, door_angle, series, torque_map, torques, torques_limited};
use super::paper::fmt_point;
use super::real_doors::{self, RealDoor, SHOWN_SIZE};
use super::robust::RobustPlacement;

pub fn paper_door_of(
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
pub fn robust_figures(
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
pub fn actuator_figures(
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
        let cases: Vec<(&str, &[Instant<2>])> = vec![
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
pub fn body_figures(figures: &mut FigureSet, body: &[RealDoor], bare: &[RealDoor]) {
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
    let Some(mut c) = super::figure_data::clearance_map(&title, &d.coarse, door) else {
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
pub fn real_door_figures(
    figures: &mut FigureSet,
    doors: &[RealDoor],
    free: Option<(&BaseResult, &Vec<Instant<2>>)>,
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
    let mut cases: Vec<(&str, &[Instant<2>])> = vec![(name.as_str(), h.as_slice())];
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

/// J*, the refined base's x_b and y_b, and the peak ‖F‖ there, against the
/// closer's closing moment; None without a refined optimum.
pub fn real_doors_sweep(title: &str, doors: &[RealDoor]) -> Option<TimeHistory> {
    let solved: Vec<&RealDoor> = doors.iter().filter(|d| d.refined.is_some()).collect();
    if solved.is_empty() {
        return None;
    }
    let pick = |f: &dyn Fn(&RealDoor) -> Option<f64>| -> Vec<f64> {
        solved.iter().map(|d| f(d).unwrap_or(f64::NAN)).collect()
    };
    let cost = pick(&|d| d.refined.as_ref().map(|r| r.cost));
    let x = pick(&|d| d.refined.as_ref().map(|r| r.x));
    let y = pick(&|d| d.refined.as_ref().map(|r| r.y));
    let force = pick(&|d| d.peaks.as_ref().and_then(|p| p.force).map(|f| f.0));
    Some(TimeHistory {
        title: title.to_owned(),
        t: solved.iter().map(|d| d.preload).collect(),
        series: vec![
            series("J*", "J*", "N²·m²·s", cost, None),
            series("x_b", "best base", "m", x, None),
            series("y_b", "best base", "m", y, None),
            series("peak ‖F‖", "peak ‖F‖", "N", force, None),
        ],
        hlines: Vec::new(),
        x_label: Some("closing moment of the closer [N·m]".to_owned()),
        markers: true,
        points_only: Vec::new(),
        dashed: Vec::new(),
    })
}
