//! The colour bar of a cost map (aligned with the plot box, its ends
//! labelled with the smallest cost and the top, ≥ when clipped, and the
//! isoline values marked on it) and the legend below it.

use super::super::colour_scale::ColourScale;
use super::super::error::FigureError;
use super::super::style::{measure, text, text_top_left, viridis, LABEL_PX, TICK_PX};
use super::cells::{draw_clip_mark, draw_status_mark, look};
use super::contours::draw_line;
use super::door::{dashes, DOOR};
use super::geometry::{BAR_COLUMN, SIZE};
use super::layout::{fmt_sig, Swatch};
use super::marks::FOOTPRINT;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use plotters::style::FontTransform;

const BAR_W: i32 = 24;
/// Height of the triangle on top of a clipped bar.
const CAP_H: i32 = 16;
const ENTRY_H: i32 = 24;

/// Draws the bar beside a plot box spanning rows `top..bottom` of the canvas.
pub(super) fn draw_bar<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    scale: &ColourScale,
    bar_label: &str,
    legend: &[(Swatch, String)],
    (top, bottom): (i32, i32),
) -> Result<(), FigureError> {
    let x0 = SIZE.0 as i32 - BAR_COLUMN + 14;
    let x1 = x0 + BAR_W;
    let legend_h = if legend.is_empty() {
        0
    } else {
        ENTRY_H * legend.len() as i32 + 18
    };
    let bar_top = if scale.clipped { top + CAP_H } else { top };
    let bar_bottom = (bottom - legend_h).max(bar_top + 140);
    let (lo, hi) = (scale.lo, scale.hi);
    let y_of =
        |u: f64| bar_bottom - ((u - lo) / (hi - lo) * (bar_bottom - bar_top) as f64).round() as i32;

    let n = 256;
    for k in 0..n {
        let (a, b) = (k as f64 / n as f64, (k + 1) as f64 / n as f64);
        root.draw(&Rectangle::new(
            [
                (x0, y_of(lo + (hi - lo) * b)),
                (x1, y_of(lo + (hi - lo) * a)),
            ],
            viridis(0.5 * (a + b)).filled(),
        ))?;
    }
    let frame = BLACK.stroke_width(1);
    if scale.clipped {
        let cap = vec![(x0, bar_top), ((x0 + x1) / 2, top), (x1, bar_top)];
        root.draw(&Polygon::new(cap.clone(), viridis(1.0).filled()))?;
        root.draw(&PathElement::new(cap, frame))?;
        draw_clip_mark(root, [x0, top + 3, x1, bar_top + 1])?;
    }
    root.draw(&Rectangle::new([(x0, bar_top), (x1, bar_bottom)], frame))?;

    // Ticks: the isoline values, drawn in the isoline look across the bar.
    let style = text(TICK_PX).pos(Pos::new(HPos::Left, VPos::Center));
    let label_h = measure("0", TICK_PX).1;
    let (bottom_label, top_label) = {
        let (a, b) = scale.ends();
        let top = if scale.clipped {
            format!("≥ {}", fmt_sig(b))
        } else {
            format!("max {}", fmt_sig(b))
        };
        (format!("min {}", fmt_sig(a)), top)
    };
    let top_y = if scale.clipped {
        top + CAP_H / 2
    } else {
        bar_top
    };
    let mut label_w = 0;
    for (label, y) in [(&bottom_label, bar_bottom), (&top_label, top_y)] {
        root.draw(&PathElement::new(vec![(x1, y), (x1 + 6, y)], frame))?;
        root.draw(&Text::new(label.clone(), (x1 + 10, y), style.clone()))?;
        label_w = label_w.max(measure(label, TICK_PX).0);
    }
    for v in scale.ticks() {
        let y = y_of(scale.fwd(v));
        draw_line(root, &[(x0 + 1, y), (x1 - 1, y)])?;
        root.draw(&PathElement::new(vec![(x1, y), (x1 + 6, y)], frame))?;
        // A value too near an end's label would overprint it.
        if (y - bar_bottom).abs() > label_h && (y - top_y).abs() > label_h {
            let label = super::super::style::fmt_num(v);
            label_w = label_w.max(measure(&label, TICK_PX).0);
            root.draw(&Text::new(label, (x1 + 10, y), style.clone()))?;
        }
    }

    // The bar's name runs along it, right of the tick labels.
    let name = text(LABEL_PX)
        .transform(FontTransform::Rotate90)
        .pos(Pos::new(HPos::Center, VPos::Center));
    root.draw(&Text::new(
        bar_label.to_owned(),
        (x1 + 10 + label_w + 20, (top + bar_bottom) / 2),
        name,
    ))?;

    let mut y = bar_bottom + 18;
    for (swatch, name) in legend {
        draw_swatch(root, swatch, [x0 - 4, y + 2, x0 + 22, y + 20])?;
        root.draw(&Text::new(
            name.clone(),
            (x0 + 30, y + 3),
            text_top_left(TICK_PX),
        ))?;
        y += ENTRY_H;
    }
    Ok(())
}

/// The legend's sample of `swatch` in the box `r`.
fn draw_swatch<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    swatch: &Swatch,
    r: [i32; 4],
) -> Result<(), FigureError> {
    let mid = (r[1] + r[3]) / 2;
    let frame = |root: &DrawingArea<DB, Shift>| -> Result<(), FigureError> {
        root.draw(&Rectangle::new(
            [(r[0], r[1]), (r[2], r[3])],
            BLACK.stroke_width(1),
        ))?;
        Ok(())
    };
    match swatch {
        Swatch::Status(s) => {
            let l = look(*s);
            root.draw(&Rectangle::new(
                [(r[0], r[1]), (r[2], r[3])],
                l.fill.filled(),
            ))?;
            draw_status_mark(root, r, l)?;
            frame(root)?;
        }
        Swatch::Clipped => {
            root.draw(&Rectangle::new(
                [(r[0], r[1]), (r[2], r[3])],
                viridis(1.0).filled(),
            ))?;
            draw_clip_mark(root, r)?;
            frame(root)?;
        }
        Swatch::Door => {
            root.draw(&PathElement::new(
                vec![(r[0], mid), (r[2], mid)],
                DOOR.stroke_width(5),
            ))?;
        }
        Swatch::Knob => {
            for d in dashes(&[(r[0], mid), (r[2], mid)], 7.0, 5.0) {
                root.draw(&PathElement::new(d, DOOR.stroke_width(2)))?;
            }
        }
        Swatch::Hinge => {
            let c = ((r[0] + r[2]) / 2, mid);
            root.draw(&Circle::new(c, 4, BLACK.filled()))?;
        }
        Swatch::Wall => {
            root.draw(&PathElement::new(
                vec![(r[0], mid), (r[2], mid)],
                super::door::WALL.stroke_width(6),
            ))?;
        }
        Swatch::Sector => {
            for d in dashes(&[(r[0], mid), (r[2], mid)], 3.0, 4.0) {
                root.draw(&PathElement::new(d, DOOR.stroke_width(2)))?;
            }
        }
        Swatch::Footprint => {
            let c = ((r[0] + r[2]) / 2, mid);
            root.draw(&Circle::new(c, 6, FOOTPRINT.stroke_width(2)))?;
        }
        Swatch::Boundary => {
            root.draw(&PathElement::new(
                vec![(r[0], mid), (r[2], mid)],
                super::contours::BOUNDARY.stroke_width(3),
            ))?;
        }
    }
    Ok(())
}
