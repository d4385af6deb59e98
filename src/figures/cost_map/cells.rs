//! The grid cells of a cost map: a viridis fill for ok cells, a fill of its
//! own (and a symbol where a status must not be missed) for every other
//! status, and a mark on the cells above the colour scale.

use super::super::colour_scale::ColourScale;
use super::super::data::{CellStatus, CostMap};
use super::super::error::FigureError;
use super::super::style::{text, viridis};
use super::geometry::Geometry;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

/// How a non-ok status is drawn and named in the legend.
#[derive(Clone, Copy, Debug)]
pub(super) struct Look {
    pub fill: RGBColor,
    /// A glyph in the cell centre, and its colour: failed and unresolved
    /// cells must read as such even under a crowd of isolines.
    pub symbol: Option<(&'static str, RGBColor)>,
    /// Diagonal hatching over the fill.
    pub hatch: bool,
    pub name: &'static str,
}

/// Statuses in legend order.
pub(super) const STATUSES: [CellStatus; 7] = [
    CellStatus::Unreachable,
    CellStatus::OutOfRange,
    CellStatus::Collides,
    CellStatus::Singular,
    CellStatus::Infeasible,
    CellStatus::Failed,
    CellStatus::Unresolved,
];

/// Colours outside viridis and the greys, so no status passes for a cost.
pub(super) fn look(s: CellStatus) -> Look {
    let plain = |fill, name| Look {
        fill,
        symbol: None,
        hatch: false,
        name,
    };
    match s {
        CellStatus::Ok => plain(WHITE, "ok"),
        CellStatus::Unreachable => plain(RGBColor(214, 214, 214), "unreachable"),
        CellStatus::Singular => plain(RGBColor(28, 28, 28), "singular"),
        CellStatus::Infeasible => Look {
            hatch: true,
            ..plain(WHITE, "infeasible")
        },
        CellStatus::Failed => Look {
            symbol: Some(("!", WHITE)),
            ..plain(RGBColor(190, 30, 60), "solver failed")
        },
        CellStatus::OutOfRange => Look {
            hatch: true,
            ..plain(RGBColor(190, 210, 235), "joint out of range")
        },
        CellStatus::Collides => Look {
            symbol: Some(("×", RGBColor(150, 30, 60))),
            ..plain(RGBColor(240, 190, 200), "collides")
        },
        CellStatus::Unresolved => Look {
            symbol: Some(("?", BLACK)),
            ..plain(RGBColor(250, 160, 40), "unresolved")
        },
    }
}

/// Mark of a cell above the colour scale: a dark upward triangle.
pub(super) const CLIP_MARK: RGBColor = RGBColor(25, 25, 25);

/// What one cell shows.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) enum Cell {
    /// Ok, with its colour coordinate.
    Cost(f64),
    /// Ok but above the top of the colour scale.
    Clipped,
    Status(CellStatus),
}

/// The cell at (ix, iy); an ok cell without a finite cost counts as failed.
pub(super) fn cell(map: &CostMap, scale: &ColourScale, ix: usize, iy: usize) -> Cell {
    match (map.status[iy][ix], map.cost[iy][ix]) {
        (CellStatus::Ok, Some(c)) if c.is_finite() => {
            if scale.is_clipped(c) {
                Cell::Clipped
            } else {
                Cell::Cost(scale.fwd(c))
            }
        }
        (CellStatus::Ok, _) => Cell::Status(CellStatus::Failed),
        (s, _) => Cell::Status(s),
    }
}

/// Cell (ix, iy) on the canvas [x0, y0, x1, y1], from the rounded cell edges.
pub(super) fn rect(g: &Geometry, xe: &[f64], ye: &[f64], ix: usize, iy: usize) -> [i32; 4] {
    let (x0, y1) = g.pt(xe[ix], ye[iy]);
    let (x1, y0) = g.pt(xe[ix + 1], ye[iy + 1]);
    [x0, y0, x1, y1]
}

/// Fills every cell, then the symbols and clip marks on top.
pub(super) fn draw_cells<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    map: &CostMap,
    scale: &ColourScale,
    g: &Geometry,
    (xe, ye): (&[f64], &[f64]),
) -> Result<(), FigureError> {
    let (nx, ny) = (map.x.len(), map.y.len());
    let mut marks = Vec::new();
    for iy in 0..ny {
        for ix in 0..nx {
            let r = rect(g, xe, ye, ix, iy);
            let c = cell(map, scale, ix, iy);
            let fill = match c {
                Cell::Cost(u) => viridis((u - scale.lo) / (scale.hi - scale.lo)),
                Cell::Clipped => viridis(1.0),
                Cell::Status(s) => look(s).fill,
            };
            // One unit of overlap under the cells drawn later (right and
            // above), so no seam of background shows at fractional scales.
            let (ex, ey) = (i32::from(ix + 1 < nx), i32::from(iy + 1 < ny));
            root.draw(&Rectangle::new(
                [(r[0], r[1] - ey), (r[2] + ex, r[3])],
                fill.filled(),
            ))?;
            if !matches!(c, Cell::Cost(_)) {
                marks.push((r, c));
            }
        }
    }
    for (r, c) in marks {
        match c {
            Cell::Clipped => draw_clip_mark(root, r)?,
            Cell::Status(s) => draw_status_mark(root, r, look(s))?,
            Cell::Cost(_) => {}
        }
    }
    Ok(())
}

/// The clip mark inside the box `r`.
pub(super) fn draw_clip_mark<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    r: [i32; 4],
) -> Result<(), FigureError> {
    let (cx, cy) = ((r[0] + r[2]) / 2, (r[1] + r[3]) / 2);
    let s = ((r[2] - r[0]).min(r[3] - r[1]) / 5).clamp(2, 5);
    root.draw(&Polygon::new(
        vec![
            (cx - s, cy + s * 3 / 4),
            (cx + s, cy + s * 3 / 4),
            (cx, cy - s),
        ],
        CLIP_MARK.filled(),
    ))?;
    Ok(())
}

/// Hatching and symbol of a status inside the box `r`.
pub(super) fn draw_status_mark<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    r: [i32; 4],
    l: Look,
) -> Result<(), FigureError> {
    let (w, h) = (r[2] - r[0], r[3] - r[1]);
    if l.hatch {
        let st = RGBColor(110, 110, 110).stroke_width(1);
        let (hx, hy) = (w / 2, h / 2);
        for line in [
            [(r[0], r[3]), (r[2], r[1])],
            [(r[0], r[1] + hy), (r[0] + hx, r[1])],
            [(r[0] + hx, r[3]), (r[2], r[1] + hy)],
        ] {
            root.draw(&PathElement::new(line.to_vec(), st))?;
        }
    }
    if let Some((glyph, colour)) = l.symbol {
        // SVG font size is 1/1.24 of plotters' size: about 0.8 of the cell.
        let px = (w.min(h) as f64 * 0.8 * 1.24).clamp(6.0, 22.0);
        let style = text(px)
            .color(&colour)
            .pos(Pos::new(HPos::Center, VPos::Center));
        root.draw(&Text::new(
            glyph,
            ((r[0] + r[2]) / 2, (r[1] + r[3]) / 2),
            style,
        ))?;
    }
    Ok(())
}
