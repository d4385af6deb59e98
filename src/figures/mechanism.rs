//! The mechanism to scale (Fig. 6): base, both links and the door at t = 0
//! and at t = T, the hinge and the knob's arc.

use super::data::{BodyShapes, Frame, Mechanism};
use super::error::FigureError;
use super::render::{write_svg_png, Figure};
use super::scale::PngScale;
use super::style::*;
use plotters::coord::Shift;
use plotters::prelude::*;
use std::f64::consts::PI;
use std::path::{Path, PathBuf};

const SIZE: (u32, u32) = (800, 680);
const DOOR_TINT: f64 = 0.45;

/// Draws the end poses of `m` into `dir/<stem>.svg` and `dir/<stem>.png`.
pub fn draw_mechanism(m: &Mechanism, dir: &Path, stem: &str) -> Result<Vec<PathBuf>, FigureError> {
    draw(m, dir, stem, PngScale::ONE)
}

/// [`draw_mechanism`] with the PNG at `scale`.
pub(crate) fn draw(
    m: &Mechanism,
    dir: &Path,
    stem: &str,
    scale: PngScale,
) -> Result<Vec<PathBuf>, FigureError> {
    check(m, stem)?;
    write_svg_png(&EndPoses { m }, dir, stem, scale)
}

/// Positions of one pose, hinge at the origin.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Pose {
    pub base: (f64, f64),
    pub elbow: (f64, f64),
    /// Tip of link 2 of a three-link arm (joint 3).
    pub wrist: Option<(f64, f64)>,
    /// Tip of the last link, which holds the knob.
    pub hand: (f64, f64),
    pub knob: (f64, f64),
}

pub(crate) fn pose(m: &Mechanism, f: &Frame) -> Pose {
    let [l1, l2, l3] = m.lengths;
    let base = (m.base[0], m.base[1]);
    let a = f.theta[0];
    let b = f.theta[0] + f.theta[1];
    let elbow = (base.0 + l1 * a.cos(), base.1 + l1 * a.sin());
    let tip = (elbow.0 + l2 * b.cos(), elbow.1 + l2 * b.sin());
    let (wrist, hand) = match (m.link3, f.theta3) {
        (Some(l), Some(t3)) => {
            let c = b + t3;
            (Some(tip), (tip.0 + l * c.cos(), tip.1 + l * c.sin()))
        }
        _ => (None, tip),
    };
    Pose {
        base,
        elbow,
        wrist,
        hand,
        knob: knob(l3, f.phi),
    }
}

pub(crate) fn knob(l3: f64, phi: f64) -> (f64, f64) {
    (-l3 * phi.cos(), -l3 * phi.sin())
}

/// The knob's arc between the first and last frame's door angles.
pub(crate) fn arc(m: &Mechanism) -> Vec<(f64, f64)> {
    let (a, b) = (m.frames[0].phi, m.frames[m.frames.len() - 1].phi);
    (0..=96)
        .map(|k| knob(m.lengths[2], a + (b - a) * k as f64 / 96.0))
        .collect()
}

/// Data box [x0, x1, y0, y1] around every drawn point, padded.
pub(crate) fn extent(m: &Mechanism, pad: f64) -> [f64; 4] {
    let mut pts = vec![(0.0, 0.0), (m.base[0], m.base[1])];
    if let Some(b) = &m.body {
        let r = b.base_radius;
        pts.extend([
            (m.base[0] - r, m.base[1] - r),
            (m.base[0] + r, m.base[1] + r),
        ]);
    }
    pts.extend(arc(m));
    for f in &m.frames {
        let p = pose(m, f);
        pts.extend([p.elbow, p.hand, p.knob]);
        pts.extend(p.wrist);
    }
    let (mut x0, mut x1, mut y0, mut y1) = (
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    );
    for (x, y) in pts
        .into_iter()
        .filter(|p| p.0.is_finite() && p.1.is_finite())
    {
        (x0, x1, y0, y1) = (x0.min(x), x1.max(x), y0.min(y), y1.max(y));
    }
    [x0 - pad, x1 + pad, y0 - pad, y1 + pad]
}

pub(crate) fn check(m: &Mechanism, stem: &str) -> Result<(), FigureError> {
    let finite = m.lengths.iter().chain(&m.base).all(|v| v.is_finite())
        && m.frames
            .iter()
            .all(|f| f.t.is_finite() && f.phi.is_finite() && f.theta.iter().all(|v| v.is_finite()));
    let reason = if m.frames.is_empty() {
        Some("no frames")
    } else if !finite {
        Some("lengths, base and frames must be finite")
    } else if m.lengths.iter().any(|&l| l <= 0.0) {
        Some("lengths must be positive")
    } else {
        None
    };
    match reason {
        Some(r) => Err(FigureError::InvalidData {
            stem: stem.to_string(),
            reason: r.into(),
        }),
        None => Ok(()),
    }
}

/// Draws one pose: door, links, joints; colours given by the caller.
pub(crate) fn draw_pose<DB: DrawingBackend, X, Y>(
    chart: &mut ChartContext<'_, DB, Cartesian2d<X, Y>>,
    p: &Pose,
    arm: RGBColor,
    door: RGBColor,
    width: u32,
) -> Result<(), FigureError>
where
    X: Ranged<ValueType = f64>,
    Y: Ranged<ValueType = f64>,
{
    chart.draw_series(std::iter::once(PathElement::new(
        vec![(0.0, 0.0), p.knob],
        door.stroke_width(2 * width + 2),
    )))?;
    let path: Vec<(f64, f64)> = [p.base, p.elbow]
        .into_iter()
        .chain(p.wrist)
        .chain([p.hand])
        .collect();
    chart.draw_series(std::iter::once(PathElement::new(
        path.clone(),
        arm.stroke_width(width),
    )))?;
    for &q in &path[1..] {
        chart.draw_series(std::iter::once(Circle::new(q, width + 2, WHITE.filled())))?;
        chart.draw_series(std::iter::once(Circle::new(
            q,
            width + 2,
            arm.stroke_width(2),
        )))?;
    }
    Ok(())
}

/// The solid shapes of a pose (`body`), to scale at `px_per_m`: the base
/// disc, the links as capsules (the hand, exempt from the checks,
/// thinner), the leaf as a capsule of its thickness and width, the wall.
pub(crate) fn draw_body<DB: DrawingBackend, X, Y>(
    chart: &mut ChartContext<'_, DB, Cartesian2d<X, Y>>,
    p: &Pose,
    body: &BodyShapes,
    px_per_m: f64,
    arm: RGBColor,
    xlim: (f64, f64),
) -> Result<(), FigureError>
where
    X: Ranged<ValueType = f64>,
    Y: Ranged<ValueType = f64>,
{
    let px = |m: f64| ((m * px_per_m).round() as i32).max(1);
    let capsule = |a: (f64, f64), b: (f64, f64), r: f64, c: RGBAColor| {
        let w = 2 * px(r);
        [
            PathElement::new(vec![a, b], c.stroke_width(w as u32)).into_dyn(),
            Circle::new(a, px(r), c.filled()).into_dyn(),
            Circle::new(b, px(r), c.filled()).into_dyn(),
        ]
    };
    if body.wall {
        let (x0, x1) = xlim;
        let wall = RGBColor(90, 90, 90).stroke_width(6);
        for (a, b) in [(x0, -body.door_width), (0.0, x1)] {
            if a < b {
                chart.draw_series(std::iter::once(PathElement::new(
                    vec![(a, 0.0), (b, 0.0)],
                    wall,
                )))?;
            }
        }
    }
    let dir = (
        p.knob.0 / p.knob.0.hypot(p.knob.1),
        p.knob.1 / p.knob.0.hypot(p.knob.1),
    );
    let edge = (dir.0 * body.door_width, dir.1 * body.door_width);
    let leaf = RGBColor(125, 78, 36).mix(0.55);
    chart.draw_series(capsule((0.0, 0.0), edge, 0.5 * body.door_thickness, leaf))?;
    chart.draw_series(std::iter::once(Circle::new(
        p.base,
        px(body.base_radius),
        RGBColor(20, 60, 170).mix(0.18).filled(),
    )))?;
    chart.draw_series(std::iter::once(Circle::new(
        p.base,
        px(body.base_radius),
        RGBColor(20, 60, 170).stroke_width(2),
    )))?;
    let l2 = (p.hand.0 - p.elbow.0).hypot(p.hand.1 - p.elbow.1);
    let keep = ((l2 - body.hand_length) / l2.max(1e-12)).clamp(0.0, 1.0);
    let wrist = (
        p.elbow.0 + keep * (p.hand.0 - p.elbow.0),
        p.elbow.1 + keep * (p.hand.1 - p.elbow.1),
    );
    let link = arm.mix(0.45);
    chart.draw_series(capsule(p.base, p.elbow, body.link_radius, link))?;
    chart.draw_series(capsule(p.elbow, wrist, body.link_radius, link))?;
    chart.draw_series(capsule(wrist, p.hand, 0.4 * body.link_radius, arm.mix(0.3)))?;
    Ok(())
}

/// Hinge (black dot) and base (black square), drawn last.
pub(crate) fn draw_fixed<DB: DrawingBackend, X, Y>(
    chart: &mut ChartContext<'_, DB, Cartesian2d<X, Y>>,
    base: (f64, f64),
    r: i32,
) -> Result<(), FigureError>
where
    X: Ranged<ValueType = f64>,
    Y: Ranged<ValueType = f64>,
{
    chart.draw_series(std::iter::once(Circle::new((0.0, 0.0), r, BLACK.filled())))?;
    let sq =
        EmptyElement::at(base) + Rectangle::new([(-r - 1, -r - 1), (r + 1, r + 1)], BLACK.filled());
    chart.draw_series(std::iter::once(sq))?;
    Ok(())
}

struct EndPoses<'a> {
    m: &'a Mechanism,
}

impl Figure for EndPoses<'_> {
    fn size(&self) -> (u32, u32) {
        SIZE
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), FigureError> {
        let m = self.m;
        root.fill(&WHITE)?;
        let body = root.titled(&m.title, text(TITLE_PX))?;
        let [x0, x1, y0, y1] = extent(m, 0.12);
        let (yl, xl) = (80, 60);
        let [ml, mr, mt, mb] =
            equal_aspect_margins(body.dim_in_pixel(), yl, xl, 14, (x1 - x0) / (y1 - y0));
        let (xt, yt) = (Ticked::nice(x0, x1, 6), Ticked::nice(y0, y1, 6));
        let (xd, yd) = (xt.decimals(), yt.decimals());
        let mut chart = ChartBuilder::on(&body)
            .margin_left(ml)
            .margin_right(mr)
            .margin_top(mt)
            .margin_bottom(mb)
            .x_label_area_size(xl)
            .y_label_area_size(yl)
            .build_cartesian_2d(xt, yt)?;
        chart
            .configure_mesh()
            .light_line_style(TRANSPARENT)
            .bold_line_style(BLACK.mix(0.08))
            .x_desc("x [m]")
            .y_desc("y [m]")
            .axis_desc_style(text(LABEL_PX))
            .label_style(text(TICK_PX))
            .x_label_formatter(&|v| format!("{v:.xd$}"))
            .y_label_formatter(&|v| format!("{v:.yd$}"))
            .draw()?;

        let grey = RGBColor(110, 110, 110);
        chart
            .draw_series(DashedLineSeries::new(arc(m), 8, 5, grey.stroke_width(2)))?
            .label("knob path")
            .legend(move |(x, y)| {
                // A dashed legend sample: two short strokes.
                EmptyElement::at((x, y))
                    + PathElement::new(vec![(0, 0), (9, 0)], grey.stroke_width(2))
                    + PathElement::new(vec![(15, 0), (24, 0)], grey.stroke_width(2))
            });
        let first = m.frames[0];
        let last = m.frames[m.frames.len() - 1];
        let ends = [(first, PALETTE[0]), (last, PALETTE[1])];
        for (f, c) in ends {
            draw_pose(&mut chart, &pose(m, &f), c, lighten(c, DOOR_TINT), 4)?;
            let label = format!(
                "t = {} s: arm, door (φ = {}°)",
                fmt_num(f.t),
                fmt_num((f.phi * 180.0 / PI * 10.0).round() / 10.0)
            );
            chart
                .draw_series(std::iter::empty::<PathElement<(f64, f64)>>())?
                .label(label)
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 24, y)], c.stroke_width(4))
                });
        }
        draw_fixed(&mut chart, (m.base[0], m.base[1]), 6)?;

        // Labels next to the base and the hinge.
        let base_text = format!(
            "{} ({}, {})",
            m.base_label,
            fmt_num(m.base[0]),
            fmt_num(m.base[1])
        );
        let note = text(NOTE_PX);
        let (bx, by) = chart.backend_coord(&(m.base[0], m.base[1]));
        let (hx, hy) = chart.backend_coord(&(0.0, 0.0));
        let (ox, oy) = body.get_base_pixel();
        body.draw(&Text::new(
            base_text,
            (bx - ox + 12, by - oy + 8),
            note.clone(),
        ))?;
        body.draw(&Text::new("hinge", (hx - ox + 10, hy - oy - 26), note))?;

        // Legend where it hides least: sample every drawn line and label.
        let frac = |q: (f64, f64)| ((q.0 - x0) / (x1 - x0), (q.1 - y0) / (y1 - y0));
        let mut pts = densify(&arc(m).into_iter().map(frac).collect::<Vec<_>>());
        for f in [first, last] {
            let p = pose(m, &f);
            pts.extend(densify(&[frac((0.0, 0.0)), frac(p.knob)]));
            pts.extend(densify(&[frac(p.base), frac(p.elbow), frac(p.hand)]));
        }
        for (q, w) in [(m.base, 0.3), ([0.0, 0.0], 0.12)] {
            let a = frac((q[0], q[1]));
            pts.extend(densify(&[(a.0, a.1 - 0.03), (a.0 + w, a.1 - 0.03)]));
        }
        let plot = chart.plotting_area().dim_in_pixel();
        let corner = emptiest_corner(&pts, (330, 3 * 26 + 12), plot);
        chart
            .configure_series_labels()
            .position(corner)
            .margin(10)
            .legend_area_size(34)
            .background_style(WHITE.mix(0.9))
            .border_style(BLACK.mix(0.5))
            .label_font(text(TICK_PX))
            .draw()?;
        Ok(())
    }
}
