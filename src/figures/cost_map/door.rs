//! The door drawn over a cost map: hinge at the origin, the door at φ = 0
//! and at φ_T, and the knob's arc, each clipped to the map's window.

use super::super::data::Door;

/// A polyline in data coordinates [m].
pub type Polyline = Vec<(f64, f64)>;

/// The parts of the door that fall inside a window, in data coordinates.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct DoorOutline {
    /// The door at φ = 0: hinge to knob along −x.
    pub closed: Vec<Polyline>,
    /// The door at φ = φ_T.
    pub open: Vec<Polyline>,
    /// The knob's path (−l3 cos φ, −l3 sin φ), φ ∈ [0, φ_T].
    pub arc: Vec<Polyline>,
    /// The hinge, when inside.
    pub hinge: Option<(f64, f64)>,
    /// The knob at φ = 0 and at φ_T, those inside.
    pub knobs: Vec<(f64, f64)>,
    /// With geometry: the arc the leaf's free edge sweeps, bounding the
    /// sector no base can take.
    pub sector: Vec<Polyline>,
    /// With geometry: the wall outside the doorway.
    pub wall: Vec<Polyline>,
}

impl DoorOutline {
    pub fn is_empty(&self) -> bool {
        self.closed.is_empty() && self.open.is_empty() && self.arc.is_empty()
    }
}

/// Samples along the knob's arc (a quarter turn: under a pixel of chord error).
const ARC_SAMPLES: usize = 180;

/// The door of `door` inside `window` = [x0, x1, y0, y1]. Nothing for
/// a door that is not finite or has no length.
pub fn door_outline(door: &Door, window: [f64; 4]) -> DoorOutline {
    let (l3, phi_t) = (door.length, door.final_angle);
    if !(l3.is_finite() && phi_t.is_finite() && l3 > 0.0) {
        return DoorOutline::default();
    }
    let knob = |phi: f64| (-l3 * phi.cos(), -l3 * phi.sin());
    let arc: Polyline = (0..=ARC_SAMPLES)
        .map(|k| knob(phi_t * k as f64 / ARC_SAMPLES as f64))
        .collect();
    let inside = |p: &(f64, f64)| {
        (window[0]..=window[1]).contains(&p.0) && (window[2]..=window[3]).contains(&p.1)
    };
    let w = door.width.filter(|w| w.is_finite() && *w > 0.0);
    let edge: Polyline = w
        .map(|w| {
            (0..=ARC_SAMPLES)
                .map(|k| {
                    let phi = phi_t * k as f64 / ARC_SAMPLES as f64;
                    (-w * phi.cos(), -w * phi.sin())
                })
                .collect()
        })
        .unwrap_or_default();
    let far = w.unwrap_or(l3);
    let reach = 1e3;
    let wall = if door.wall {
        let mut v = clip(&[(-reach, 0.0), (-far, 0.0)], window);
        v.extend(clip(&[(0.0, 0.0), (reach, 0.0)], window));
        v
    } else {
        Vec::new()
    };
    DoorOutline {
        sector: clip(&edge, window),
        wall,
        closed: clip(&[(0.0, 0.0), knob(0.0)], window),
        open: clip(&[(0.0, 0.0), knob(phi_t)], window),
        arc: clip(&arc, window),
        hinge: Some((0.0, 0.0)).filter(inside),
        knobs: [knob(0.0), knob(phi_t)]
            .into_iter()
            .filter(inside)
            .collect(),
    }
}

/// The pieces of `line` inside `window`, each segment cut at the edges
/// (Liang–Barsky).
pub(crate) fn clip(line: &[(f64, f64)], window: [f64; 4]) -> Vec<Polyline> {
    let mut pieces: Vec<Polyline> = Vec::new();
    let mut current: Polyline = Vec::new();
    for seg in line.windows(2) {
        match clip_segment(seg[0], seg[1], window) {
            Some((a, b)) => {
                if current.last() != Some(&a) {
                    if current.len() > 1 {
                        pieces.push(std::mem::take(&mut current));
                    }
                    current = vec![a];
                }
                current.push(b);
            }
            None => {
                if current.len() > 1 {
                    pieces.push(std::mem::take(&mut current));
                }
                current.clear();
            }
        }
    }
    if current.len() > 1 {
        pieces.push(current);
    }
    pieces
}

fn clip_segment(
    a: (f64, f64),
    b: (f64, f64),
    [x0, x1, y0, y1]: [f64; 4],
) -> Option<((f64, f64), (f64, f64))> {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    for (p, q) in [
        (-dx, a.0 - x0),
        (dx, x1 - a.0),
        (-dy, a.1 - y0),
        (dy, y1 - a.1),
    ] {
        if p == 0.0 {
            if q < 0.0 {
                return None;
            }
        } else {
            let r = q / p;
            if p < 0.0 {
                t0 = t0.max(r);
            } else {
                t1 = t1.min(r);
            }
        }
    }
    if t0 > t1 {
        return None;
    }
    let at = |t: f64| (a.0 + dx * t, a.1 + dy * t);
    Some((
        if t0 == 0.0 { a } else { at(t0) },
        if t1 == 1.0 { b } else { at(t1) },
    ))
}

/// The wall's colour: a concrete grey, darker than the unreachable cells.
pub(super) const WALL: plotters::style::RGBColor = plotters::style::RGBColor(90, 90, 90);

/// The door's colour: a wood brown, outside viridis and the status fills.
pub(super) const DOOR: plotters::style::RGBColor = plotters::style::RGBColor(125, 78, 36);

/// Draws the clipped door of `outline` (in data coordinates) through `pt`.
pub(super) fn draw_door<DB: plotters::prelude::DrawingBackend>(
    root: &plotters::prelude::DrawingArea<DB, plotters::coord::Shift>,
    outline: &DoorOutline,
    pt: impl Fn(f64, f64) -> (i32, i32),
) -> Result<(), super::super::error::FigureError> {
    use plotters::prelude::*;
    let px = |line: &Polyline| -> Vec<(i32, i32)> { line.iter().map(|&(x, y)| pt(x, y)).collect() };
    // The wall, a thick grey line, and the leaf's swept sector, dotted.
    for line in &outline.wall {
        let p = px(line);
        root.draw(&PathElement::new(p.clone(), WHITE.stroke_width(9)))?;
        root.draw(&PathElement::new(p, WALL.stroke_width(6)))?;
    }
    for line in &outline.sector {
        let p = px(line);
        for dash in dashes(&p, 3.0, 4.0) {
            root.draw(&PathElement::new(dash, DOOR.stroke_width(2)))?;
        }
    }
    // The knob's path, dashed, on a faint white edge.
    for line in &outline.arc {
        let p = px(line);
        root.draw(&PathElement::new(p.clone(), WHITE.stroke_width(4)))?;
        for dash in dashes(&p, 7.0, 5.0) {
            root.draw(&PathElement::new(dash, DOOR.stroke_width(2)))?;
        }
    }
    // The door leaf at both ends of the motion, white-edged.
    for line in outline.closed.iter().chain(&outline.open) {
        let p = px(line);
        root.draw(&PathElement::new(p.clone(), WHITE.stroke_width(8)))?;
        root.draw(&PathElement::new(p, DOOR.stroke_width(5)))?;
    }
    for &(x, y) in &outline.knobs {
        let c = pt(x, y);
        root.draw(&Circle::new(c, 4, WHITE.filled()))?;
        root.draw(&Circle::new(c, 4, DOOR.stroke_width(2)))?;
    }
    if let Some((x, y)) = outline.hinge {
        let c = pt(x, y);
        root.draw(&Circle::new(c, 6, WHITE.filled()))?;
        root.draw(&Circle::new(c, 4, BLACK.filled()))?;
    }
    Ok(())
}

/// Dashes of `on` units every `on + off` units along a pixel polyline,
/// each dash a polyline that follows the bends.
pub(super) fn dashes(p: &[(i32, i32)], on: f64, off: f64) -> Vec<Vec<(i32, i32)>> {
    let period = on + off;
    let mut out = Vec::new();
    let mut dash: Vec<(i32, i32)> = Vec::new();
    let mut pos = 0.0f64;
    for w in p.windows(2) {
        let (a, b) = (w[0], w[1]);
        let len = ((b.0 - a.0) as f64).hypot((b.1 - a.1) as f64);
        let at = |s: f64| {
            let t = if len > 0.0 { s / len } else { 0.0 };
            (
                a.0 + ((b.0 - a.0) as f64 * t).round() as i32,
                a.1 + ((b.1 - a.1) as f64 * t).round() as i32,
            )
        };
        let mut s = 0.0;
        while s < len {
            let phase = pos % period;
            let step = if phase < on {
                let step = (on - phase).min(len - s);
                if dash.is_empty() {
                    dash.push(at(s));
                }
                dash.push(at(s + step));
                if phase + step >= on - 1e-9 {
                    out.push(std::mem::take(&mut dash));
                }
                step
            } else {
                (period - phase).min(len - s)
            };
            s += step;
            pos += step;
        }
    }
    if dash.len() > 1 {
        out.push(dash);
    }
    out
}
