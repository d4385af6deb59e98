//! Isolines of a cost map at the colour bar's tick values, in one look
//! (white over a dark edge, visible on every shade of viridis), each
//! labelled with its value where a label fits.

use super::super::colour_scale::ColourScale;
use super::super::data::CostMap;
use super::super::error::FigureError;
use super::super::isolines::isolines;
use super::cells::{cell, Cell};
use super::geometry::Geometry;
use plotters::coord::Shift;
use plotters::prelude::*;

/// Shortest isoline piece drawn, in SVG units.
const MIN_PIECE: f64 = 16.0;

/// One level's pieces on the canvas.
#[derive(Clone, Debug)]
pub(super) struct Isoline {
    /// The cost on the line.
    pub value: f64,
    pub pieces: Vec<Vec<(i32, i32)>>,
}

/// The isolines at the costs `values`, over the ok cells (clipped ones included).
pub(super) fn isolines_px(
    map: &CostMap,
    scale: &ColourScale,
    g: &Geometry,
    values: &[f64],
) -> Vec<Isoline> {
    let field: Vec<Vec<Option<f64>>> = (0..map.y.len())
        .map(|iy| {
            (0..map.x.len())
                .map(|ix| match cell(map, scale, ix, iy) {
                    Cell::Cost(u) => Some(u),
                    Cell::Clipped => map.cost[iy][ix].map(|c| scale.fwd(c)),
                    Cell::Status(_) => None,
                })
                .collect()
        })
        .collect();
    let levels: Vec<f64> = values.iter().map(|&v| scale.fwd(v)).collect();
    isolines(&map.x, &map.y, &field, &levels)
        .into_iter()
        .zip(values)
        .map(|((_, pieces), &value)| Isoline {
            value,
            pieces: pieces
                .into_iter()
                .map(|p| {
                    let mut px: Vec<(i32, i32)> = p.iter().map(|&(x, y)| g.pt(x, y)).collect();
                    px.dedup();
                    px
                })
                // Crumbs around a single cell say nothing but look like noise.
                .filter(|p| p.len() > 1 && length(p) >= MIN_PIECE)
                .collect(),
        })
        .collect()
}

/// Where a label of `width` could sit on `line`: for each piece long
/// enough to carry it, longest first, its length and points along it from
/// the middle outwards.
pub(super) fn label_spots(line: &Isoline, width: i32) -> Vec<(f64, Vec<(i32, i32)>)> {
    let mut pieces: Vec<(f64, Vec<(i32, i32)>)> = line
        .pieces
        .iter()
        .map(|p| (length(p), p))
        .filter(|(len, _)| *len >= 2.0 * width as f64)
        .map(|(len, p)| {
            let spots = [0.5, 0.35, 0.65, 0.2, 0.8, 0.1, 0.9]
                .iter()
                .map(|f| point_at(p, f * len))
                .collect();
            (len, spots)
        })
        .collect();
    pieces.sort_by(|a, b| b.0.total_cmp(&a.0));
    pieces
}

fn length(p: &[(i32, i32)]) -> f64 {
    p.windows(2).map(|w| seg_len(w[0], w[1])).sum()
}

fn seg_len(a: (i32, i32), b: (i32, i32)) -> f64 {
    ((b.0 - a.0) as f64).hypot((b.1 - a.1) as f64)
}

/// The point at arc length `s` along `p`.
fn point_at(p: &[(i32, i32)], s: f64) -> (i32, i32) {
    let mut left = s;
    for w in p.windows(2) {
        let l = seg_len(w[0], w[1]);
        if left <= l && l > 0.0 {
            let t = left / l;
            return (
                w[0].0 + ((w[1].0 - w[0].0) as f64 * t).round() as i32,
                w[0].1 + ((w[1].1 - w[0].1) as f64 * t).round() as i32,
            );
        }
        left -= l;
    }
    p[p.len() - 1]
}

/// The isoline look: a thin white line on a wider, half-transparent dark one.
pub(super) fn draw_line<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    points: &[(i32, i32)],
) -> Result<(), FigureError> {
    root.draw(&PathElement::new(
        points.to_vec(),
        BLACK.mix(0.45).stroke_width(3),
    ))?;
    root.draw(&PathElement::new(points.to_vec(), WHITE.stroke_width(1)))?;
    Ok(())
}

pub(super) fn draw_isolines<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    lines: &[Isoline],
) -> Result<(), FigureError> {
    for piece in lines.iter().flat_map(|l| &l.pieces) {
        draw_line(root, piece)?;
    }
    Ok(())
}

/// The bold level: a dark red line on a wider white one.
pub(super) const BOUNDARY: RGBColor = RGBColor(200, 20, 40);

pub(super) fn draw_boundary<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    lines: &[Isoline],
) -> Result<(), FigureError> {
    for piece in lines.iter().flat_map(|l| &l.pieces) {
        root.draw(&PathElement::new(piece.clone(), WHITE.stroke_width(6)))?;
        root.draw(&PathElement::new(piece.clone(), BOUNDARY.stroke_width(3)))?;
    }
    Ok(())
}
