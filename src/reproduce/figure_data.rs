//! Figure data from optimiser results: cost maps from grids, time
//! histories and arm poses from solved motions.

use crate::base::history::{sample_at, Instant};
use crate::dynamics::{Base, Dynamics};
use crate::figures::{CellStatus, CostMap, Frame, Mechanism, Series, TimeHistory};
use crate::motion::Trajectory;
use crate::search::GridResult;

/// A cost map of a solved grid.
pub fn cost_map(title: &str, g: &GridResult, s: Option<Base>) -> Option<CostMap> {
    let (nx, ny) = g.spec.shape().ok()?;
    let best = g.best()?;
    let x = (0..nx).map(|i| g.spec.point(i, 0)[0]).collect();
    let y = (0..ny).map(|j| g.spec.point(0, j)[1]).collect();
    let mut cost = vec![vec![None; nx]; ny];
    let mut status = vec![vec![CellStatus::Failed; nx]; ny];
    for (k, p) in g.points.iter().enumerate() {
        let (i, j) = (k % nx, k / nx);
        cost[j][i] = p.cost.filter(|c| c.is_finite());
        status[j][i] = match p.status.label() {
            "ok" => CellStatus::Ok,
            "unreachable" => CellStatus::Unreachable,
            "singular" => CellStatus::Singular,
            "infeasible" => CellStatus::Infeasible,
            _ => CellStatus::Failed,
        };
    }
    Some(CostMap {
        title: title.to_owned(),
        x,
        y,
        cost,
        status,
        optimum: best.base(),
        singular_location: s,
        cost_label: "J".to_owned(),
        unit: "N²·m²·s".to_owned(),
    })
}

fn series(name: &str, axis: &str, unit: &str, values: Vec<f64>, t: Option<Vec<f64>>) -> Series {
    Series {
        name: name.to_owned(),
        axis: axis.to_owned(),
        unit: unit.to_owned(),
        values,
        t,
    }
}

fn times(h: &[Instant]) -> Vec<f64> {
    h.iter().map(|i| i.t).collect()
}

/// φ, φ̇, φ̈ (Fig. 4, Fig. 8); a second history, if given, is overlaid.
pub fn door_angle(
    title: &str,
    h: &[Instant],
    other: Option<(&str, &[Instant])>,
    label: &str,
) -> TimeHistory {
    let mut s = Vec::new();
    let mut add = |tag: &str, h: &[Instant], own_t: bool| {
        let t = own_t.then(|| times(h));
        let name = |q: &str| {
            if tag.is_empty() {
                q.to_owned()
            } else {
                format!("{q} {tag}")
            }
        };
        s.push(series(
            &name("φ"),
            "φ",
            "rad",
            h.iter().map(|i| i.phi[0]).collect(),
            t.clone(),
        ));
        s.push(series(
            &name("dφ/dt"),
            "dφ/dt",
            "rad/s",
            h.iter().map(|i| i.phi[1]).collect(),
            t.clone(),
        ));
        s.push(series(
            &name("d²φ/dt²"),
            "d²φ/dt²",
            "rad/s²",
            h.iter().map(|i| i.phi[2]).collect(),
            t,
        ));
    };
    add(if other.is_some() { label } else { "" }, h, false);
    if let Some((tag, o)) = other {
        add(tag, o, true);
    }
    TimeHistory {
        title: title.to_owned(),
        t: times(h),
        series: s,
        hlines: Vec::new(),
    }
}

/// τ1 and τ2 (Fig. 5).
pub fn torques(title: &str, h: &[Instant]) -> TimeHistory {
    let pick = |k: usize| h.iter().map(|i| i.tau.map_or(f64::NAN, |t| t[k])).collect();
    TimeHistory {
        title: title.to_owned(),
        t: times(h),
        series: vec![
            series("τ1", "τ", "N·m", pick(0), None),
            series("τ2", "τ", "N·m", pick(1), None),
        ],
        hlines: Vec::new(),
    }
}

/// ‖F‖ without and, if given, with the force limit (Fig. 9).
pub fn forces(title: &str, free: &[Instant], limited: Option<(&[Instant], f64)>) -> TimeHistory {
    let norm = |h: &[Instant]| {
        h.iter()
            .map(|i| i.force.map_or(f64::NAN, |f| f[0].hypot(f[1])))
            .collect()
    };
    let mut s = vec![series("‖F‖ without limit", "‖F‖", "N", norm(free), None)];
    let mut hlines = Vec::new();
    if let Some((h, fmax)) = limited {
        s.push(series(
            &format!("‖F‖ with F_max = {fmax} N"),
            "‖F‖",
            "N",
            norm(h),
            Some(times(h)),
        ));
        hlines.push(crate::figures::HLine {
            label: "F_max".to_owned(),
            value: fmax,
            axis: "‖F‖".to_owned(),
        });
    }
    TimeHistory {
        title: title.to_owned(),
        t: times(free),
        series: s,
        hlines,
    }
}

/// The arm and door at `frames` instants spread over [0, T].
pub fn poses<D: Dynamics>(
    d: &D,
    title: &str,
    base_label: &str,
    traj: &Trajectory,
    base: Base,
    duration: f64,
    frames: usize,
) -> Mechanism {
    let frames = (0..frames.max(2))
        .map(|k| {
            let t = duration * k as f64 / (frames.max(2) - 1) as f64;
            let s = sample_at(d, traj, base, duration, t);
            Frame {
                t,
                theta: s.theta,
                phi: traj.eval(t)[0],
            }
        })
        .collect();
    Mechanism {
        title: title.to_owned(),
        lengths: d.lengths(),
        base,
        base_label: base_label.to_owned(),
        frames,
    }
}
