//! The summary's rows from the experiments' results: each with the paper's
//! value, ours, the `door-opt` command that gives ours, and for each of its
//! numbers the JSON field of that command's `--json` output that holds it
//! (tests run every command and compare).

use crate::base::history::Peaks;
use crate::dynamics::Base;
use crate::search::GridResult;
use crate::singular::SingularReport;

use super::actuator::ActuatorLimits;
use super::commands::{grid_command, optimize_command, point, LIGHT, PAPER_BASE, PRINTED_I1};
use super::other_arms::OtherArm;
use super::paper::{Approach, ForceLimit, Search, FMAX};
use super::real_doors::RealDoor;
use super::robust::RobustPlacement;
use super::rows_sections::{actuator_rows, body_rows, other_arm_rows, real_door_rows, robust_rows};
use super::summary::Row;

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
    pub real_doors: &'a [RealDoor],
    pub real_doors_body: &'a [RealDoor],
    /// The actuator-limits section.
    pub actuator: &'a ActuatorLimits,
    /// The robust-placement section.
    pub robust: &'a RobustPlacement,
    /// The other arms: the UR5e's joints 2–4 on the paper's door and on
    /// the size 2 closer door.
    pub other_arms: &'a [OtherArm],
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
    actuator_rows(
        &mut rows,
        r.actuator,
        r.free_peaks.as_ref(),
        r.paper.best(),
        r.s,
    );
    robust_rows(&mut rows, r.robust);
    let size2 = r
        .real_doors
        .iter()
        .find(|d| d.size == 2)
        .and_then(|d| d.refined.as_ref())
        .map(|t| (t.x, t.y, t.cost));
    let paper = r.paper.refined.as_ref().map(|t| (t.x, t.y, t.cost));
    other_arm_rows(&mut rows, r.other_arms, paper, size2);
    rows
}
