//! The optimum and S on a cost map, and every placed label: the markers'
//! names (with leader lines when set apart) and the isolines' values.

use super::super::error::FigureError;
use super::super::style::{text, NOTE_PX};
use super::layout::{Label, LabelKind, Mark, MarkKind, ISOLINE_PX, MARK_R};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

/// Colour of the robot's footprint: a deep blue, apart from the door's
/// brown and the cells.
pub(crate) const FOOTPRINT: RGBColor = RGBColor(20, 60, 170);

/// Colour of S, the singular location.
pub(super) const S_COLOUR: RGBColor = RGBColor(220, 20, 60);

/// The optimum: a white ring with a black edge and centre.
pub(super) fn draw_optimum<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    p: (i32, i32),
    r: i32,
) -> Result<(), FigureError> {
    root.draw(&Circle::new(p, r as u32, WHITE.filled()))?;
    root.draw(&Circle::new(p, r as u32, BLACK.stroke_width(2)))?;
    root.draw(&Circle::new(p, 2, BLACK.filled()))?;
    Ok(())
}

/// S: a crimson cross on a white edge.
pub(super) fn draw_s<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    p: (i32, i32),
    r: i32,
) -> Result<(), FigureError> {
    for (c, w) in [(WHITE, 4), (S_COLOUR, 2)] {
        let st = c.stroke_width(w);
        root.draw(&PathElement::new(
            vec![(p.0 - r, p.1 - r), (p.0 + r, p.1 + r)],
            st,
        ))?;
        root.draw(&PathElement::new(
            vec![(p.0 - r, p.1 + r), (p.0 + r, p.1 - r)],
            st,
        ))?;
    }
    Ok(())
}

/// The optimum and S (the hinge is drawn with the door).
pub(super) fn draw_marks<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    marks: &[Mark],
) -> Result<(), FigureError> {
    // The optimum is often the grid point next to S, a few pixels away:
    // S's thin cross on top leaves the ring under it visible.
    for m in marks.iter().filter(|m| m.kind == MarkKind::Other) {
        root.draw(&Circle::new(
            m.at,
            (MARK_R - 1) as u32,
            WHITE.stroke_width(4),
        ))?;
        root.draw(&Circle::new(
            m.at,
            (MARK_R - 1) as u32,
            BLACK.stroke_width(2),
        ))?;
    }
    for m in marks.iter().filter(|m| m.kind == MarkKind::Optimum) {
        draw_optimum(root, m.at, MARK_R - 1)?;
    }
    for m in marks.iter().filter(|m| m.kind == MarkKind::Singular) {
        draw_s(root, m.at, MARK_R - 1)?;
    }
    Ok(())
}

/// The robot's footprint, a circle (pixel polylines, already clipped to
/// the plot) about the optimum.
pub(super) fn draw_footprint<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    lines: &[Vec<(i32, i32)>],
) -> Result<(), FigureError> {
    for p in lines {
        root.draw(&PathElement::new(p.clone(), WHITE.stroke_width(4)))?;
        root.draw(&PathElement::new(p.clone(), FOOTPRINT.stroke_width(2)))?;
    }
    Ok(())
}

/// Leader lines, then the label boxes and their text.
pub(super) fn draw_labels<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    labels: &[Label],
) -> Result<(), FigureError> {
    for l in labels {
        if let Some([a, b]) = l.leader {
            root.draw(&PathElement::new(vec![a, b], WHITE.stroke_width(3)))?;
            root.draw(&PathElement::new(vec![a, b], BLACK.stroke_width(1)))?;
        }
    }
    for l in labels {
        let [x0, y0, x1, y1] = l.rect;
        let centre = ((x0 + x1) / 2, (y0 + y1) / 2);
        match l.kind {
            LabelKind::Mark => {
                root.draw(&Rectangle::new(
                    [(x0, y0), (x1, y1)],
                    WHITE.mix(0.9).filled(),
                ))?;
                root.draw(&Rectangle::new(
                    [(x0, y0), (x1, y1)],
                    BLACK.mix(0.6).stroke_width(1),
                ))?;
                let style = text(NOTE_PX).pos(Pos::new(HPos::Center, VPos::Center));
                root.draw(&Text::new(l.text.clone(), centre, style))?;
            }
            LabelKind::Isoline => {
                root.draw(&Rectangle::new(
                    [(x0, y0), (x1, y1)],
                    WHITE.mix(0.8).filled(),
                ))?;
                let style = text(ISOLINE_PX).pos(Pos::new(HPos::Center, VPos::Center));
                root.draw(&Text::new(l.text.clone(), centre, style))?;
            }
        }
    }
    Ok(())
}
