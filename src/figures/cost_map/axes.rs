//! The frame of a cost map's plot box, its round ticks (the same step on
//! both axes, as fine as the labels allow) and the axis names.

use super::super::error::FigureError;
use super::super::style::{decimals_for, measure, text, LABEL_PX, TICK_PX};
use super::geometry::{axis_ticks, Geometry};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use plotters::style::FontTransform;

const TICK_LEN: i32 = 5;

pub(super) fn draw_axes<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    g: &Geometry,
) -> Result<(), FigureError> {
    let [p0, q0, p1, q1] = g.plot;
    let [x0, x1, y0, y1] = g.window;
    let ink = BLACK.stroke_width(1);
    root.draw(&Rectangle::new([(p0, q0), (p1, q1)], ink))?;

    let step = g.tick_step();
    let d = decimals_for(step);
    let below = text(TICK_PX).pos(Pos::new(HPos::Center, VPos::Top));
    for v in axis_ticks(x0, x1, step) {
        let x = g.pt(v, y0).0;
        root.draw(&PathElement::new(vec![(x, q1), (x, q1 + TICK_LEN)], ink))?;
        root.draw(&Text::new(
            format!("{v:.d$}"),
            (x, q1 + TICK_LEN + 3),
            below.clone(),
        ))?;
    }
    let left = text(TICK_PX).pos(Pos::new(HPos::Right, VPos::Center));
    let mut widest = 0;
    for v in axis_ticks(y0, y1, step) {
        let y = g.pt(x0, v).1;
        let label = format!("{v:.d$}");
        widest = widest.max(measure(&label, TICK_PX).0);
        root.draw(&PathElement::new(vec![(p0 - TICK_LEN, y), (p0, y)], ink))?;
        root.draw(&Text::new(label, (p0 - TICK_LEN - 3, y), left.clone()))?;
    }

    let h = measure("0", TICK_PX).1;
    root.draw(&Text::new(
        "x_b [m]",
        ((p0 + p1) / 2, q1 + TICK_LEN + 3 + h + 8),
        text(LABEL_PX).pos(Pos::new(HPos::Center, VPos::Top)),
    ))?;
    root.draw(&Text::new(
        "y_b [m]",
        (p0 - TICK_LEN - 3 - widest - 16, (q0 + q1) / 2),
        text(LABEL_PX)
            .transform(FontTransform::Rotate270)
            .pos(Pos::new(HPos::Center, VPos::Center)),
    ))?;
    Ok(())
}
