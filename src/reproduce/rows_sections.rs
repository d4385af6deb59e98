//! The summary's rows of the sections beyond the paper: the real doors,
//! the robot's body, the actuator limits, robust placement and the other
//! arms.

use crate::base::history::Peaks;
use crate::base::BaseResult;
use crate::dynamics::Base;

use super::actuator::ActuatorLimits;
use super::commands::{grid_command, optimize_command, point};
use super::other_arms::OtherArm;
use super::real_doors::RealDoor;
use super::robust::RobustPlacement;
use super::summary::Row;

/// The other arms' rows: the zoomed optimum, its J beside the paper's arm
/// on the same door, and the peaks of its motion.
pub fn other_arm_rows(
    rows: &mut Vec<Row>,
    others: &[OtherArm],
    paper: Option<(f64, f64, f64)>,
    size2: Option<(f64, f64, f64)>,
) {
    let sec = "Other arms";
    for (k, a) in others.iter().enumerate() {
        let Some(p) = &a.refined else { continue };
        let two = if k == 0 { paper } else { size2 };
        let two_text = two.map_or(String::new(), |(x, y, j)| {
            format!("; the paper's two-link arm: ({x:.4}, {y:.4}), J = {j:.4}")
        });
        let params = format!("--params {} ", a.params);
        let cmd = format!(
            "{} --refine",
            grid_command(&params, &super::other_arms::GRID, "")
        );
        rows.push(
            Row::new(
                sec,
                &format!(
                    "UR5e joints 2–4 (3 links, rigid grasp), {}: refined optimum (x_b, y_b) [m], \
                     J [N²m²s]",
                    a.door
                ),
                None,
                format!("({:.6}, {:.6}), J = {:.4}{two_text}", p.x, p.y, p.cost),
                cmd.clone(),
            )
            .values([p.x, p.y, p.cost])
            .checked(&cmd, &["/refined/x", "/refined/y", "/refined/cost"]),
        );
        let Some(at) = &a.at_best else { continue };
        let cmd = optimize_command(&params, [at.point.x, at.point.y], "");
        let pk = |k: usize| {
            at.peaks
                .joints
                .get(k)
                .copied()
                .flatten()
                .map_or(f64::NAN, |p| p.0)
        };
        let t = [pk(0), pk(1), pk(2)];
        let (force, moment) = (
            at.peaks.force.map_or(f64::NAN, |p| p.0),
            at.peaks.moment.map_or(f64::NAN, |p| p.0),
        );
        let limits = a.torque_max.as_ref().map_or(String::new(), |l| {
            format!(" (limits {}, {}, {})", l[0], l[1], l[2])
        });
        rows.push(
            Row::new(
                sec,
                &format!(
                    "UR5e, {}: peak torques max_t abs(τ1), abs(τ2), abs(τ3) [N m], peak ‖F‖ \
                     at the knob [N], peak moment of the grasp [N m]",
                    a.door
                ),
                None,
                format!(
                    "{:.3}, {:.3}, {:.3}{limits}; ‖F‖ {:.2}; moment {:.3}",
                    t[0], t[1], t[2], force, moment
                ),
                cmd.clone(),
            )
            .values([t[0], t[1], t[2], force, moment])
            .checked(
                &cmd,
                &[
                    "/peak_torque/0",
                    "/peak_torque/1",
                    "/peak_torque/2",
                    "/peak_force_norm",
                    "/peak_grasp_moment",
                ],
            ),
        );
    }
}

/// The robust-placement rows: the regret-robust base and the nominal
/// optimum's worst ratio, on the same twelve grids.
pub fn robust_rows(rows: &mut Vec<Row>, r: &RobustPlacement) {
    use super::robust::{GRID, VARY};
    let sec = "Robust placement";
    let vary: String = VARY.iter().map(|v| format!(" --vary {v}")).collect();
    let cmd = grid_command("", &GRID, &format!("{vary} --robust regret"));
    let n = r.scenarios.len();
    let optima: Vec<f64> = r.regret.optima.iter().flatten().copied().collect();
    if let (Some(first), Some(last), true) = (optima.first(), optima.last(), optima.len() == n) {
        rows.push(
            Row::new(
                sec,
                "mass {5, 15, 32.1, 45} kg × closer preload {0, 5, 10} N m: own best J* on the grid of the lightest free door and of the heaviest with the strongest closer [N²m²s]",
                None,
                format!("{first:.4} (5 kg, no closer); {last:.4} (45 kg, 10 N m)"),
                cmd.clone(),
            )
            .values([*first, *last])
            .checked(&cmd, &["/robust/base/optima/0", &format!("/robust/base/optima/{}", n - 1)]),
        );
    }
    if let Some(b) = r.regret.best() {
        let score = b.score.unwrap_or(f64::NAN);
        rows.push(
            Row::new(
                sec,
                "robust base under regret (x_b, y_b) [m], its worst J/J*, and bases that work for all doors",
                None,
                format!(
                    "{}, worst J/J* = {score:.4}; {} of {}",
                    point([b.x, b.y]),
                    r.regret.works_everywhere(),
                    r.regret.points.len()
                ),
                cmd.clone(),
            )
            .values([b.x, b.y, score, r.regret.works_everywhere() as f64])
            .checked(&cmd, &["/robust/base/x", "/robust/base/y", "/robust/base/score", "/robust/works_everywhere"]),
        );
    }
    if let Some((k, Some(score))) = r.nominal_optimum() {
        let p = &r.regret.points[k];
        rows.push(
            Row::new(
                sec,
                "the nominal optimum (the paper's door alone) (x_b, y_b) [m] and its worst J/J* over the twelve doors",
                None,
                format!("{}, worst J/J* = {score:.4}", point([p.x, p.y])),
                cmd.clone(),
            )
            .values([p.x, p.y, score])
            .checked(&cmd, &["/robust/nominal/x", "/robust/nominal/y", "/robust/nominal/score"]),
        );
    }
}

/// The actuator-limits rows.
pub fn actuator_rows(
    rows: &mut Vec<Row>,
    a: &ActuatorLimits,
    free_peaks: Option<&Peaks>,
    paper_best: Option<&BaseResult>,
    s_loc: Option<Base>,
) {
    use super::actuator::{CLOSER_GRID, CLOSER_PRELOAD, NEAR_S};
    let sec = "Actuator limits";
    let tau = format!(" --tau-max {},{}", a.torque_max[0], a.torque_max[1]);
    if let Some(p) = free_peaks {
        if let (Some(t1), Some(t2), Some(b)) = (p.joints[0], p.joints[1], paper_best) {
            let cmd = optimize_command("", b.base(), "");
            rows.push(
                Row::new(
                    sec,
                    "peak torques max_t abs(τ1), max_t abs(τ2) of the Sec. V optimum [N m], against the limits",
                    None,
                    format!(
                        "{:.3}, {:.3} against {}, {} ({:.0} %, {:.0} %)",
                        t1.0,
                        t2.0,
                        a.torque_max[0],
                        a.torque_max[1],
                        100.0 * a.torque_max[0] / t1.0,
                        100.0 * a.torque_max[1] / t2.0
                    ),
                    cmd.clone(),
                )
                .values([t1.0, t2.0])
                .checked(&cmd, &["/peak_torque/0", "/peak_torque/1"]),
            );
        }
    }
    let coarse_cmd = grid_command("", &a.coarse.spec, &tau);
    if let Some((s, b)) = a.coarse.least_torque() {
        rows.push(
            Row::new(
                sec,
                "coarse grid: bases where the arm opens the door (s < 1), least torque scale s and where",
                None,
                format!("{} of {}; s = {s:.4} at {}", a.coarse.count("ok"), a.coarse.points.len(), point(b.base())),
                coarse_cmd.clone(),
            )
            .values([a.coarse.count("ok") as f64, s, b.x, b.y])
            .checked(&coarse_cmd, &["/counts/ok", "/least_torque/scale", "/least_torque/x", "/least_torque/y"]),
        );
    }
    let near_cmd = grid_command("", &NEAR_S, &tau);
    let area = a.area_near_s();
    rows.push(
        Row::new(
            sec,
            "near S (Δ = 0.01 m): feasible bases, and the feasible region's area [cm²]",
            None,
            format!(
                "{} of {}; {:.0} cm²",
                a.near_s.count("ok"),
                a.near_s.points.len(),
                area * 1e4
            ),
            near_cmd.clone(),
        )
        .values([a.near_s.count("ok") as f64, area * 1e4])
        .checked(&near_cmd, &["/counts/ok"]),
    );
    if let (Some(b), Some(s)) = (a.near_s.best(), s_loc) {
        let dist = (b.x - s[0]).hypot(b.y - s[1]);
        rows.push(
            Row::new(
                sec,
                "best feasible base (x_b, y_b) [m], its J [N²m²s], and its distance from S [m]",
                None,
                format!(
                    "{}, J = {:.4}, {:.4} m from S",
                    point(b.base()),
                    b.cost.unwrap_or(f64::NAN),
                    dist
                ),
                near_cmd.clone(),
            )
            .values([b.x, b.y, b.cost.unwrap_or(f64::NAN), dist])
            .checked(&near_cmd, &["/best/x", "/best/y", "/best/cost"]),
        );
    }
    if let Some((s, b)) = a.closer.least_torque() {
        let params =
            format!("--params params/door-closer.toml --set door.closer.preload={CLOSER_PRELOAD} ");
        let cmd = grid_command(&params, &CLOSER_GRID, &tau);
        rows.push(
            Row::new(
                sec,
                "with a size 2 closer: bases where the arm opens the door, least torque scale s and where",
                None,
                format!("{} of {}; s = {s:.4} at {}", a.closer.count("ok"), a.closer.points.len(), point(b.base())),
                cmd.clone(),
            )
            .values([a.closer.count("ok") as f64, s, b.x, b.y])
            .checked(&cmd, &["/counts/ok", "/least_torque/scale", "/least_torque/x", "/least_torque/y"]),
        );
    }
}

/// The real doors with the robot's body: each size's best collision-free
/// base (refined), J, the least clearance and the elbow there, beside the
/// optimum without the body and how deep the body would overlap there.
pub fn body_rows(rows: &mut Vec<Row>, body: &[RealDoor], bare: &[RealDoor]) {
    let sec = "Real doors, robot's body";
    for (d, b) in body.iter().zip(bare) {
        let params = format!(
            "--params params/door-closer-robot.toml --set door.closer.preload={} ",
            d.preload
        );
        let what = format!("EN 1154 size {} closer ({} N m)", d.size, d.preload);
        let Some(at) = &d.at_best else {
            continue;
        };
        let (Some(c), Some(j)) = (at.clearance, at.cost) else {
            continue;
        };
        let cmd = grid_command(&params, &super::real_doors::GRID, "");
        let bare_text = match &b.refined {
            Some(o) => format!(
                "; without the body ({:.3}, {:.3}), {:.2} m from the hinge",
                o.x,
                o.y,
                o.x.hypot(o.y)
            ),
            None => String::new(),
        };
        rows.push(
            Row::new(
                sec,
                &format!("{what}: best collision-free grid base (x_b, y_b) [m], J [N²m²s]"),
                None,
                format!(
                    "({:.4}, {:.4}), J = {:.4}, {:.2} m from the hinge{bare_text}",
                    at.x,
                    at.y,
                    j,
                    at.x.hypot(at.y)
                ),
                cmd.clone(),
            )
            .values([at.x, at.y, j])
            .checked(&cmd, &["/best/x", "/best/y", "/best/cost"]),
        );
        let rf = at;
        let cmd = optimize_command(&params, [rf.x, rf.y], "");
        rows.push(
            Row::new(
                sec,
                &format!("{what}: least clearance over the motion [m], and where, on which elbow"),
                None,
                format!(
                    "{:.4} ({}), {} elbow",
                    c.value,
                    c.describe(),
                    at.elbow.name()
                ),
                cmd.clone(),
            )
            .values([c.value, c.phi])
            .checked(&cmd, &["/clearance/value", "/clearance/phi"]),
        );
    }
}

/// The real-doors rows: each closer size's refined optimum, and the peaks
/// of the motion there.
pub fn real_door_rows(rows: &mut Vec<Row>, doors: &[RealDoor]) {
    let sec = "Real doors";
    for d in doors {
        let params = format!(
            "--params params/door-closer.toml --set door.closer.preload={} ",
            d.preload
        );
        let what = format!("EN 1154 size {} closer ({} N m)", d.size, d.preload);
        let Some(rf) = &d.refined else { continue };
        let cmd = format!(
            "{} --refine",
            grid_command(&params, &super::real_doors::GRID, "")
        );
        rows.push(
            Row::new(
                sec,
                &format!("{what}: refined optimum (x_b, y_b) [m], J [N²m²s]"),
                None,
                format!("({:.6}, {:.6}), J = {:.4}", rf.x, rf.y, rf.cost),
                cmd.clone(),
            )
            .values([rf.x, rf.y, rf.cost])
            .checked(&cmd, &["/refined/x", "/refined/y", "/refined/cost"]),
        );
        let Some(p) = &d.peaks else { continue };
        let (Some(f), Some(t1), Some(t2)) = (p.force, p.joints[0], p.joints[1]) else {
            continue;
        };
        let cmd = optimize_command(&params, [rf.x, rf.y], "");
        rows.push(
            Row::new(
                sec,
                &format!(
                    "{what}: peak ‖F‖ [N], peak torques max_t abs(τ1), max_t abs(τ2) [N m] there"
                ),
                None,
                format!("{:.3}; {:.3}, {:.3}", f.0, t1.0, t2.0),
                cmd.clone(),
            )
            .values([f.0, t1.0, t2.0])
            .checked(
                &cmd,
                &["/peak_force_norm", "/peak_torque/0", "/peak_torque/1"],
            ),
        );
    }
}
