//! The summary's rows from the experiments' results: each with the paper's
//! value, ours, the `door-opt` command that gives ours, and for each of its
//! numbers the JSON field of that command's `--json` output that holds it
//! (tests run every command and compare).

use crate::base::history::Peaks;
use crate::dynamics::Base;
use crate::search::{GridResult, GridSpec};
use crate::singular::SingularReport;

use super::summary::Row;
use super::{Approach, ForceLimit, Search, FMAX};

/// Everything the rows are made from.
pub struct Results<'a> {
    pub paper: &'a Search,
    pub cubic: &'a Search,
    pub light: &'a Search,
    pub force: &'a ForceLimit,
    pub approach: &'a [Approach],
    pub singular: &'a SingularReport,
    pub s: Option<Base>,
    /// Peaks of the Sec. V optimum's motion (free) and of the Sec. VII
    /// optimum's (limited), refined in t.
    pub free_peaks: Option<Peaks>,
    pub limited_peaks: Option<Peaks>,
    /// J along the diagonal very near S: (distance, base, J).
    pub near_s: &'a [(f64, Base, Option<f64>)],
    /// The rest-enforced J at S itself.
    pub rest_at_s: Option<f64>,
    /// J at (−0.911, −0.911) with i1 = 0.130, the paper's printed value.
    pub printed_i1: Option<f64>,
    /// The real-doors section.
    pub real_doors: &'a [super::RealDoor],
    pub real_doors_body: &'a [super::RealDoor],
    /// The actuator-limits section.
    pub actuator: &'a super::ActuatorLimits,
    /// The robust-placement section.
    pub robust: &'a super::RobustPlacement,
    /// The other arms: the UR5e's joints 2–4 on the paper's door and on
    /// the size 2 closer door.
    pub other_arms: &'a [super::other_arms::OtherArm],
}

/// The light-door params file, as the commands name it (from the
/// repository's root).
pub const LIGHT: &str = "--params params/light-door.toml ";
/// The paper's model with its printed i1 = 0.130.
pub const PRINTED_I1: &str = "params/variants/paper-i1-0.130.toml";
/// The Sec. V base where the paper reports J.
pub const PAPER_BASE: Base = [-0.911, -0.911];

fn point(p: Base) -> String {
    format!("({:.4}, {:.4})", p[0], p[1])
}

/// `door-opt [prefix]grid` for exactly this grid (bounds as they are).
fn grid_command(prefix: &str, s: &GridSpec, suffix: &str) -> String {
    format!(
        "door-opt {prefix}grid --x={}:{} --y={}:{} --step {}{suffix}",
        s.x.0, s.x.1, s.y.0, s.y.1, s.step
    )
}

/// `door-opt [prefix]optimize --base=X,Y[suffix]`, the base exactly.
fn optimize_command(prefix: &str, b: Base, suffix: &str) -> String {
    format!("door-opt {prefix}optimize --base={},{}{suffix}", b[0], b[1])
}

/// Rows for one search: coarse optimum, fine optimum and its cost.
fn search_rows(rows: &mut Vec<Row>, sec: &str, prefix: &str, s: &Search, paper: [Option<&str>; 3]) {
    if let Some(b) = s.coarse.best() {
        let cmd = grid_command(prefix, &s.coarse.spec, "");
        rows.push(
            Row::new(
                sec,
                "coarse-grid optimum (x_b, y_b) [m]",
                paper[0],
                point(b.base()),
                cmd.clone(),
            )
            .values(b.base())
            .checked(&cmd, &["/best/x", "/best/y"]),
        );
    }
    let Some((g, f)) = s.fine.as_ref().and_then(|g| g.best().map(|f| (g, f))) else {
        return;
    };
    let cmd = grid_command(prefix, &g.spec, "");
    rows.push(
        Row::new(
            sec,
            "fine-grid optimum (x_b, y_b) [m]",
            paper[1],
            point(f.base()),
            cmd.clone(),
        )
        .values(f.base())
        .checked(&cmd, &["/best/x", "/best/y"]),
    );
    if let Some(c) = f.cost {
        let mut row = Row::new(
            sec,
            "J at the fine-grid optimum [N²m²s]",
            paper[2],
            format!("{c:.4}"),
            cmd.clone(),
        )
        .values([c])
        .checked(&cmd, &["/best/cost"]);
        if let Some(p) = paper[2].and_then(|p| p.parse::<f64>().ok()) {
            row = row.compared(c, p);
        }
        rows.push(row);
    }
}

fn last_grid(f: &ForceLimit) -> Option<&GridResult> {
    f.fine.as_ref().or(f.medium.as_ref())
}

/// Every row of the summary, in the order of the paper.
pub fn summary_rows(r: &Results<'_>) -> Vec<Row> {
    let mut rows = Vec::new();
    let sec5 = "Sec. V";
    search_rows(
        &mut rows,
        sec5,
        "",
        r.paper,
        [Some("(-0.9, -0.9)"), Some("(-0.911, -0.911)"), Some("6.58")],
    );
    if let (Some(rf), Some(g)) = (&r.paper.refined, &r.paper.fine) {
        let cmd = format!("{} --refine", grid_command("", &g.spec, ""));
        rows.push(
            Row::new(
                sec5,
                "refined optimum (x_b, y_b) [m], J [N²m²s]",
                None,
                format!("({:.6}, {:.6}), J = {:.4}", rf.x, rf.y, rf.cost),
                cmd.clone(),
            )
            .values([rf.x, rf.y, rf.cost])
            .checked(&cmd, &["/refined/x", "/refined/y", "/refined/cost"]),
        );
    }
    if let Some(j) = r.printed_i1 {
        let cmd = optimize_command(&format!("--params {PRINTED_I1} "), PAPER_BASE, "");
        rows.push(
            Row::new(
                sec5,
                "J at (−0.911, −0.911) with the paper's printed i1 = 0.130 [N²m²s]",
                Some("6.58"),
                format!("{j:.4}"),
                cmd.clone(),
            )
            .compared(j, 6.58)
            .values([j])
            .checked(&cmd, &["/cost"]),
        );
    }
    if let Some(s) = r.s {
        let cmd = "door-opt singular".to_owned();
        rows.push(
            Row::new(
                "Sec. V / Fig. 6",
                "singular location S [m]",
                Some("(-0.9114, -0.9114)"),
                format!("({}, {})", s[0], s[1]),
                cmd.clone(),
            )
            .compared(s[0], -0.9114)
            .values(s)
            .checked(&cmd, &["/location/0", "/location/1"]),
        );
        if let Some(j) = r.rest_at_s {
            let cmd = optimize_command("", s, "");
            rows.push(
                Row::new(
                    "Sec. V / VI-A",
                    "J at S itself, with rest enforced at both ends (φ̈ = φ⃛ = 0) [N²m²s]",
                    None,
                    format!("{j:.4}"),
                    cmd.clone(),
                )
                .values([j])
                .checked(&cmd, &["/rest_cost"]),
            );
        }
        let shown: Vec<&(f64, Base, Option<f64>)> =
            r.near_s.iter().filter(|n| n.2.is_some()).collect();
        if !shown.is_empty() {
            let text: Vec<String> = shown
                .iter()
                .map(|(d, _, j)| format!("{:.4} at {d:e} m", j.unwrap_or_default()))
                .collect();
            let mut row = Row::new(
                sec5,
                "J very near S, along the diagonal (distance d from S) [N²m²s]",
                None,
                text.join(", "),
                optimize_command("", shown[0].1, ""),
            )
            .values(shown.iter().filter_map(|n| n.2).collect::<Vec<f64>>());
            for (_, b, _) in &shown {
                row = row.checked(&optimize_command("", *b, ""), &["/cost"]);
            }
            rows.push(row);
        }
    }

    let sec7 = "Sec. VII";
    let fsuffix = format!(" --fmax {FMAX}");
    if let Some(b) = r.force.coarse.best() {
        let cmd = grid_command("", &r.force.coarse.spec, &fsuffix);
        rows.push(
            Row::new(
                sec7,
                &format!("coarse-grid optimum (x_b, y_b) with F_max = {FMAX} N [m]"),
                None,
                point(b.base()),
                cmd.clone(),
            )
            .values(b.base())
            .checked(&cmd, &["/best/x", "/best/y"]),
        );
    }
    if let (Some(g), Some(b)) = (last_grid(r.force), r.force.best()) {
        let cmd = grid_command("", &g.spec, &fsuffix);
        rows.push(
            Row::new(
                sec7,
                &format!("grid optimum (x_b, y_b) with F_max = {FMAX} N [m]"),
                None,
                point(b.base()),
                cmd.clone(),
            )
            .values(b.base())
            .checked(&cmd, &["/best/x", "/best/y"]),
        );
        if let Some(c) = b.cost {
            rows.push(
                Row::new(
                    sec7,
                    &format!("J with F_max = {FMAX} N, at that optimum [N²m²s]"),
                    None,
                    format!("{c:.4}"),
                    cmd.clone(),
                )
                .values([c])
                .checked(&cmd, &["/best/cost"]),
            );
        }
    }
    if let Some(b) = r.force.best() {
        let cmd = optimize_command("", b.base(), &fsuffix);
        if let Some((pk, t)) = r.limited_peaks.as_ref().and_then(|p| p.force) {
            rows.push(
                Row::new(
                    sec7,
                    &format!("peak ‖F‖ with the limit F_max = {FMAX} N, at its optimum [N]"),
                    None,
                    format!("{pk:.6} at t = {t:.4} s"),
                    cmd.clone(),
                )
                .values([pk])
                .checked(&cmd, &["/peak_force_norm"]),
            );
        }
        if let Some(m) = r.force.min_fmax {
            rows.push(
                Row::new(
                    sec7,
                    "smallest F_max any quintic motion allows (n = 4) [N]",
                    None,
                    format!("{m:.4}"),
                    cmd.clone(),
                )
                .values([m])
                .checked(&cmd, &["/min_fmax"]),
            );
        }
    }
    if let (Some(b), Some((fpk, t))) = (r.paper.best(), r.free_peaks.as_ref().and_then(|p| p.force))
    {
        let cmd = optimize_command("", b.base(), "");
        rows.push(
            Row::new(
                sec7,
                "peak ‖F‖ without the limit, at the Sec. V optimum [N]",
                None,
                format!("{fpk:.3} at t = {t:.4} s"),
                cmd.clone(),
            )
            .values([fpk, t])
            .checked(&cmd, &["/peak_force_norm", "/peak_force_norm_t"]),
        );
    }

    let rem4 = "Remark 4 (cubic)";
    search_rows(
        &mut rows,
        rem4,
        "--spline cubic ",
        r.cubic,
        [None, None, None],
    );
    if let (Some(first), Some(last)) = (r.approach.first(), r.approach.last()) {
        let show = |v: Option<f64>| v.map_or("none".to_owned(), |c| format!("{c:.3}"));
        let mut row = Row::new(
            rem4,
            "J cubic / quintic as the base nears S (distance d from S)",
            None,
            format!(
                "d = {}: {} / {}; d = {}: {} / {}",
                first.distance,
                show(first.cubic),
                show(first.quintic),
                last.distance,
                show(last.cubic),
                show(last.quintic)
            ),
            optimize_command("--spline cubic ", last.base, ""),
        );
        let mut values = Vec::new();
        for a in [first, last] {
            for (prefix, v) in [("--spline cubic ", a.cubic), ("", a.quintic)] {
                if let Some(v) = v {
                    values.push(v);
                    row = row.checked(&optimize_command(prefix, a.base, ""), &["/cost"]);
                }
            }
        }
        rows.push(row.values(values));
    }

    let rem5 = "Remark 5 (light door)";
    search_rows(&mut rows, rem5, LIGHT, r.light, [None, None, None]);
    if let (Some(s), Some(b), Some(g)) = (r.s, r.light.best(), &r.light.fine) {
        let dist = (b.x - s[0]).hypot(b.y - s[1]);
        let cmd = grid_command(LIGHT, &g.spec, "");
        // The distance follows from the optimum checked here and S above.
        rows.push(
            Row::new(
                rem5,
                "distance of the light-door optimum from S [m]",
                None,
                format!("{dist:.4}"),
                cmd.clone(),
            )
            .values([b.x, b.y, dist])
            .checked(&cmd, &["/best/x", "/best/y"]),
        );
    }

    let v = &r.singular.vi_a;
    rows.push(
        Row::new(
            "Sec. VI-A",
            "e_θ1ᵀ(ṗ_e, p̈_e, p_e⁽⁴⁾) at θ2 = 0, θ̇ = 0, bounded τ",
            Some("(0, 0, ≠ 0)"),
            format!(
                "({:.1e}, {:.1e}, {:.4})",
                v.along_velocity, v.along_acceleration, v.along_fourth
            ),
            "door-opt singular".to_owned(),
        )
        // The two zeros are rounding noise; tests/it/degenerate_vi_a.rs checks them.
        .values([v.along_fourth])
        .checked("door-opt singular", &["/vi_a/along_fourth"]),
    );
    if let (Some(a), Some(z)) = (r.singular.energy.first(), r.singular.energy.last()) {
        let pointers: Vec<String> = (0..r.singular.energy.len())
            .map(|k| format!("/energy/{k}/ratio"))
            .collect();
        let pointers: Vec<&str> = pointers.iter().map(String::as_str).collect();
        rows.push(
            Row::new(
                "Sec. VI-B",
                "W_J2/W_J1 for m̂3 from small to large",
                Some("grows with m̂3"),
                format!(
                    "{:.3} at {} kg … {:.1} at {} kg",
                    a.ratio, a.hand_mass, z.ratio, z.hand_mass
                ),
                "door-opt singular".to_owned(),
            )
            .values(
                r.singular
                    .energy
                    .iter()
                    .map(|e| e.ratio)
                    .collect::<Vec<f64>>(),
            )
            .checked("door-opt singular", &pointers),
        );
    }
    real_door_rows(&mut rows, r.real_doors);
    body_rows(&mut rows, r.real_doors_body, r.real_doors);
    actuator_rows(&mut rows, r);
    robust_rows(&mut rows, r.robust);
    other_arm_rows(&mut rows, r);
    rows
}

/// The other arms' rows: the zoomed optimum, its J beside the paper's arm
/// on the same door, and the peaks of its motion.
fn other_arm_rows(rows: &mut Vec<Row>, r: &Results<'_>) {
    let sec = "Other arms";
    for (k, a) in r.other_arms.iter().enumerate() {
        let Some(p) = &a.refined else { continue };
        let two = if k == 0 {
            r.paper.refined.as_ref().map(|t| (t.x, t.y, t.cost))
        } else {
            r.real_doors
                .iter()
                .find(|d| d.size == 2)
                .and_then(|d| d.refined.as_ref())
                .map(|t| (t.x, t.y, t.cost))
        };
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
fn robust_rows(rows: &mut Vec<Row>, r: &super::RobustPlacement) {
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
fn actuator_rows(rows: &mut Vec<Row>, r: &Results<'_>) {
    use super::actuator::{CLOSER_GRID, CLOSER_PRELOAD, NEAR_S};
    let sec = "Actuator limits";
    let a = r.actuator;
    let tau = format!(" --tau-max {},{}", a.torque_max[0], a.torque_max[1]);
    if let Some(p) = &r.free_peaks {
        if let (Some(t1), Some(t2), Some(b)) = (p.joints[0], p.joints[1], r.paper.best()) {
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
    if let (Some(b), Some(s)) = (a.near_s.best(), r.s) {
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
fn body_rows(rows: &mut Vec<Row>, body: &[super::RealDoor], bare: &[super::RealDoor]) {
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
fn real_door_rows(rows: &mut Vec<Row>, doors: &[super::RealDoor]) {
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
