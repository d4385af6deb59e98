//! Figure data from optimiser results: cost maps from grids, time
//! histories and arm poses from solved motions.

use crate::base::history::{sample_at, Instant};
use crate::dynamics::arm::ArmModel;
use crate::dynamics::Base;
use crate::figures::{CellStatus, CostMap, Door, Frame, HLine, Mechanism, Series, TimeHistory};
use crate::motion::Trajectory;
use crate::search::GridResult;

/// A cost map of a solved grid, with S and the door (`l3`, φ_T) when given.
pub fn cost_map(
    title: &str,
    g: &GridResult,
    s: Option<Base>,
    door: Option<Door>,
) -> Option<CostMap> {
    let (nx, ny) = g.spec.shape().ok()?;
    let best = g.best()?;
    let x = (0..nx).map(|i| g.spec.point(i, 0)[0]).collect();
    let y = (0..ny).map(|j| g.spec.point(0, j)[1]).collect();
    let mut cost = vec![vec![None; nx]; ny];
    let mut status = vec![vec![CellStatus::Failed; nx]; ny];
    for (k, p) in g.points.iter().enumerate() {
        let (i, j) = (k % nx, k / nx);
        cost[j][i] = p.cost.filter(|c| c.is_finite());
        status[j][i] = CellStatus::from_label(p.status.label());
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
        door,
        boundary: None,
        optimum_label: None,
        other: None,
    })
}

/// The least clearance over the motion at every base of `g` [cm], on the
/// bases the grid solved ok (None without geometry).
pub fn clearance_map(title: &str, g: &GridResult, door: Door) -> Option<CostMap> {
    let mut c = cost_map(
        title,
        g,
        None,
        Some(Door {
            footprint: None,
            ..door
        }),
    )?;
    let (nx, _) = g.spec.shape().ok()?;
    let mut any = false;
    for (k, p) in g.points.iter().enumerate() {
        let (i, j) = (k % nx, k / nx);
        c.cost[j][i] = p
            .clearance
            .filter(|_| p.status.is_ok())
            .map(|cl| 100.0 * cl.value);
        any |= c.cost[j][i].is_some();
    }
    c.cost_label = "clearance".to_owned();
    c.unit = "cm".to_owned();
    any.then_some(c)
}

/// Every map of a user's grid (`grid --plot DIR`), as `reproduce` draws
/// them: J, the torque scale s where the arm has torque limits, and the
/// least clearance where the robot has a body.
pub fn grid_maps(
    g: &GridResult,
    s: Option<Base>,
    door: Door,
    what: &str,
) -> Vec<(String, CostMap)> {
    let mut out = Vec::new();
    if let Some(m) = cost_map(&format!("J over the base: {what}"), g, s, Some(door)) {
        out.push(("grid_cost_map".to_owned(), m));
    }
    if let Some(m) = torque_map(&format!("Torque needed, s: {what}"), g, s, Some(door)) {
        out.push(("grid_torque_scale_map".to_owned(), m));
    }
    if door.width.is_some() {
        let title = format!("Least clearance over the motion: {what}");
        if let Some(m) = clearance_map(&title, g, door) {
            out.push(("grid_clearance_map".to_owned(), m));
        }
    }
    out
}

/// The torque scale s over a grid solved with torque limits: the least
/// uniform scale of the limits some motion meets at each base, coloured
/// at every base that has one (within the limits or not), the contour
/// s = 1 bold, and the best feasible base (the least-torque one when none
/// is feasible). None without torque scales.
pub fn torque_map(
    title: &str,
    g: &GridResult,
    s: Option<Base>,
    door: Option<Door>,
) -> Option<CostMap> {
    let (nx, ny) = g.spec.shape().ok()?;
    let x = (0..nx).map(|i| g.spec.point(i, 0)[0]).collect();
    let y = (0..ny).map(|j| g.spec.point(0, j)[1]).collect();
    let mut cost = vec![vec![None; nx]; ny];
    let mut status = vec![vec![CellStatus::Failed; nx]; ny];
    let mut least: Option<(f64, Base)> = None;
    for (k, p) in g.points.iter().enumerate() {
        let (i, j) = (k % nx, k / nx);
        match p.torque.map(|t| t.scale).filter(|v| v.is_finite()) {
            Some(sc) => {
                cost[j][i] = Some(sc);
                status[j][i] = CellStatus::Ok;
                if least.is_none_or(|(v, _)| sc < v) {
                    least = Some((sc, p.base()));
                }
            }
            None => status[j][i] = CellStatus::from_label(p.status.label()),
        }
    }
    least?;
    let (optimum, label) = match g.best() {
        Some(b) => (
            b.base(),
            format!("best feasible base, J = {:.3}", b.cost.unwrap_or(f64::NAN)),
        ),
        None => {
            let (v, b) = least?;
            (b, format!("least torque, s = {v:.3}"))
        }
    };
    Some(CostMap {
        title: title.to_owned(),
        x,
        y,
        cost,
        status,
        optimum,
        singular_location: s,
        cost_label: "s".to_owned(),
        unit: String::new(),
        door,
        boundary: Some(crate::figures::Boundary {
            value: 1.0,
            label: "s = 1 (limits just met)".to_owned(),
        }),
        optimum_label: Some(label),
        other: None,
    })
}

pub fn series(name: &str, axis: &str, unit: &str, values: Vec<f64>, t: Option<Vec<f64>>) -> Series {
    Series {
        name: name.to_owned(),
        axis: axis.to_owned(),
        unit: unit.to_owned(),
        values,
        t,
        case: None,
    }
}

fn times(h: &[Instant<2>]) -> Vec<f64> {
    h.iter().map(|i| i.t).collect()
}

/// One solved motion of a figure that compares several: its name in the
/// legend (e.g. "without limit, base (−0.9110, −0.9110)") and its samples.
pub type Case<'a> = (&'a str, &'a [Instant<2>]);

/// A plotted quantity: its name (also its panel's axis), unit and value at an instant.
type Quantity = (&'static str, &'static str, fn(&Instant<2>) -> f64);

/// `quantities` of every case, each quantity a (name, unit, value) triple;
/// the first case's times are the history's. With several cases every
/// series carries its case, so a case keeps one colour in every panel.
fn by_case(title: &str, cases: &[Case<'_>], quantities: &[Quantity]) -> TimeHistory {
    let mut s = Vec::new();
    for (k, &(name, h)) in cases.iter().enumerate() {
        for &(q, unit, value) in quantities {
            let mut one = series(q, q, unit, h.iter().map(value).collect(), None);
            if k > 0 {
                one.t = Some(times(h));
            }
            if cases.len() > 1 {
                one.name = format!("{q}, {name}");
                one.case = Some(name.to_owned());
            }
            s.push(one);
        }
    }
    TimeHistory {
        title: title.to_owned(),
        t: cases.first().map_or_else(Vec::new, |c| times(c.1)),
        series: s,
        hlines: Vec::new(),
        x_label: None,
        markers: false,
        points_only: Vec::new(),
        dashed: Vec::new(),
    }
}

/// φ, φ̇, φ̈ of each case, one panel each (Fig. 4 with one case, Fig. 8
/// with two).
pub fn door_angle(title: &str, cases: &[Case<'_>]) -> TimeHistory {
    by_case(
        title,
        cases,
        &[
            ("φ", "rad", |i| i.phi[0]),
            ("dφ/dt", "rad/s", |i| i.phi[1]),
            ("d²φ/dt²", "rad/s²", |i| i.phi[2]),
        ],
    )
}

/// τ₁ and τ₂ (Fig. 5).
pub fn torques(title: &str, h: &[Instant<2>]) -> TimeHistory {
    let pick = |k: usize| h.iter().map(|i| i.tau.map_or(f64::NAN, |t| t[k])).collect();
    TimeHistory {
        title: title.to_owned(),
        t: times(h),
        series: vec![
            series("τ₁", "τ", "N·m", pick(0), None),
            series("τ₂", "τ", "N·m", pick(1), None),
        ],
        hlines: Vec::new(),
        x_label: None,
        markers: false,
        points_only: Vec::new(),
        dashed: Vec::new(),
    }
}

/// τ₁ and τ₂ of each case, one panel per joint, against the limits ±m_i.
pub fn torques_limited(title: &str, cases: &[Case<'_>], max: [f64; 2]) -> TimeHistory {
    let mut h = by_case(
        title,
        cases,
        &[
            ("τ₁", "N·m", |i| i.tau.map_or(f64::NAN, |t| t[0])),
            ("τ₂", "N·m", |i| i.tau.map_or(f64::NAN, |t| t[1])),
        ],
    );
    for (k, axis) in ["τ₁", "τ₂"].iter().enumerate() {
        for sign in [1.0, -1.0] {
            h.hlines.push(HLine {
                // Named by joint: the two limits share the dashed style.
                label: format!("|{axis}| ≤ {} N·m", crate::text::num(max[k])),
                value: sign * max[k],
                axis: (*axis).to_owned(),
            });
        }
    }
    h
}

/// The force F = [F₁, F₂] the arm applies to the door at Joint 3, and
/// ‖F‖, of each case, one panel per quantity (Fig. 9); the limit Fₘₐₓ, if
/// given, is a dashed line on the ‖F‖ panel.
pub fn forces(title: &str, cases: &[Case<'_>], fmax: Option<f64>) -> TimeHistory {
    let mut h = by_case(
        title,
        cases,
        &[
            ("F₁", "N", |i| i.force.map_or(f64::NAN, |f| f[0])),
            ("F₂", "N", |i| i.force.map_or(f64::NAN, |f| f[1])),
            ("‖F‖", "N", |i| {
                i.force.map_or(f64::NAN, |f| f[0].hypot(f[1]))
            }),
        ],
    );
    if let Some(fmax) = fmax {
        h.hlines.push(HLine {
            label: format!("Fₘₐₓ = {fmax} N"),
            value: fmax,
            axis: "‖F‖".to_owned(),
        });
    }
    h
}

/// The arm and door at `frames` instants spread over [0, T].
pub fn poses<D: ArmModel<N>, const N: usize>(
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
                theta: [s.theta[0], s.theta[1]],
                theta3: s.theta.get(2).copied(),
                phi: traj.eval(t)[0],
            }
        })
        .collect();
    let l = d.link_lengths();
    Mechanism {
        title: title.to_owned(),
        lengths: [l[0], l[1], d.knob_distance()],
        link3: l.get(2).copied(),
        base,
        base_label: base_label.to_owned(),
        frames,
        body: None,
    }
}
