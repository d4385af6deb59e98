//! Cost over base locations (Fig. 2, Fig. 3 and the variants): cells in
//! viridis on a log scale that outliers cannot stretch, labelled isolines,
//! the door, the non-ok cells by status, S and the optimum labelled clear
//! of each other, a colour bar and a legend; at equal aspect.

mod axes;
mod bar;
mod cells;
mod contours;
mod door;
mod geometry;
mod layout;
mod marks;

pub use door::{door_outline, DoorOutline, Polyline};
pub use layout::{Label, LabelKind, MapLayout, Mark, MarkKind};

use super::colour_scale::ColourScale;
use super::data::{CellStatus, CostMap};
use super::error::FigureError;
use super::render::{write_svg_png, Figure};
use super::scale::PngScale;
use super::style::{text, TITLE_PX};
use geometry::{Geometry, SIZE};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use std::path::{Path, PathBuf};

/// Draws `map` into `dir/<stem>.svg` and `dir/<stem>.png`.
pub fn draw_cost_map(map: &CostMap, dir: &Path, stem: &str) -> Result<Vec<PathBuf>, FigureError> {
    draw(map, dir, stem, PngScale::ONE)
}

/// [`draw_cost_map`] with the PNG at `scale`.
pub(crate) fn draw(
    map: &CostMap,
    dir: &Path,
    stem: &str,
    scale: PngScale,
) -> Result<Vec<PathBuf>, FigureError> {
    let fig = MapFigure::new(map, stem)?;
    write_svg_png(&fig, dir, stem, scale)
}

/// What the map of `map` places where, in SVG units, as it is drawn.
pub fn cost_map_layout(map: &CostMap) -> Result<MapLayout, FigureError> {
    Ok(MapFigure::new(map, "layout")?.layout)
}

struct MapFigure<'a> {
    map: &'a CostMap,
    scale: ColourScale,
    geometry: Geometry,
    x_edges: Vec<f64>,
    y_edges: Vec<f64>,
    layout: MapLayout,
}

fn invalid(stem: &str, reason: impl Into<String>) -> FigureError {
    FigureError::InvalidData {
        stem: stem.to_string(),
        reason: reason.into(),
    }
}

impl<'a> MapFigure<'a> {
    fn new(map: &'a CostMap, stem: &str) -> Result<Self, FigureError> {
        let (nx, ny) = (map.x.len(), map.y.len());
        if nx < 2 || ny < 2 {
            return Err(invalid(stem, "x and y need at least two nodes each"));
        }
        let finite = map.x.iter().chain(&map.y).all(|v| v.is_finite());
        let increasing = |v: &[f64]| v.windows(2).all(|w| w[1] > w[0]);
        if !finite || !increasing(&map.x) || !increasing(&map.y) {
            return Err(invalid(
                stem,
                "x and y must be finite and strictly increasing",
            ));
        }
        let cost_ok = map.cost.len() == ny && map.cost.iter().all(|r| r.len() == nx);
        let status_ok = map.status.len() == ny && map.status.iter().all(|r| r.len() == nx);
        if !(cost_ok && status_ok) {
            return Err(invalid(
                stem,
                format!("cost and status must be [{ny}][{nx}]"),
            ));
        }
        if !map.optimum.iter().all(|v| v.is_finite()) {
            return Err(invalid(stem, "the optimum must be finite"));
        }
        let costs: Vec<f64> = map
            .cost
            .iter()
            .zip(&map.status)
            .flat_map(|(c, s)| c.iter().zip(s))
            .filter_map(|(c, s)| c.filter(|v| *s == CellStatus::Ok && v.is_finite()))
            .collect();
        let scale = ColourScale::for_costs(&costs)
            .ok_or_else(|| invalid(stem, "no cell has status ok and a finite cost"))?;
        let (x_edges, y_edges) = (edges(&map.x), edges(&map.y));
        let geometry = Geometry::new([x_edges[0], x_edges[nx], y_edges[0], y_edges[ny]]);
        let layout = MapLayout::new(map, &scale, &geometry);
        Ok(Self {
            map,
            scale,
            geometry,
            x_edges,
            y_edges,
            layout,
        })
    }

    fn bar_label(&self) -> String {
        let m = self.map;
        let unit = if m.unit.is_empty() {
            String::new()
        } else {
            format!(" [{}]", m.unit)
        };
        let scale = if self.scale.log { ", log scale" } else { "" };
        format!("{}{unit}{scale}", m.cost_label)
    }
}

/// Cell boundaries: midpoints between nodes, half a step beyond the ends.
fn edges(nodes: &[f64]) -> Vec<f64> {
    let n = nodes.len();
    let mut e = Vec::with_capacity(n + 1);
    e.push(nodes[0] - 0.5 * (nodes[1] - nodes[0]));
    e.extend(nodes.windows(2).map(|w| 0.5 * (w[0] + w[1])));
    e.push(nodes[n - 1] + 0.5 * (nodes[n - 1] - nodes[n - 2]));
    e
}

impl Figure for MapFigure<'_> {
    fn size(&self) -> (u32, u32) {
        SIZE
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), FigureError> {
        let g = &self.geometry;
        let l = &self.layout;
        root.fill(&WHITE)?;
        let title = text(TITLE_PX).pos(Pos::new(HPos::Center, VPos::Top));
        root.draw(&Text::new(
            self.map.title.clone(),
            (SIZE.0 as i32 / 2, 10),
            title,
        ))?;
        cells::draw_cells(
            root,
            self.map,
            &self.scale,
            g,
            (&self.x_edges, &self.y_edges),
        )?;
        contours::draw_isolines(root, &l.isolines)?;
        contours::draw_boundary(root, &l.boundary)?;
        door::draw_door(root, &l.door, |x, y| g.pt(x, y))?;
        if let Some(r) = self.map.door.and_then(|d| d.footprint) {
            let o = self.map.optimum;
            let circle: Vec<(f64, f64)> = (0..=180)
                .map(|k| {
                    let a = std::f64::consts::TAU * k as f64 / 180.0;
                    (o[0] + r * a.cos(), o[1] + r * a.sin())
                })
                .collect();
            let lines: Vec<Vec<(i32, i32)>> = door::clip(&circle, g.window)
                .iter()
                .map(|l| l.iter().map(|&(x, y)| g.pt(x, y)).collect())
                .collect();
            marks::draw_footprint(root, &lines)?;
        }
        axes::draw_axes(root, g)?;
        marks::draw_marks(root, &l.marks)?;
        marks::draw_labels(root, &l.labels)?;
        bar::draw_bar(
            root,
            &self.scale,
            &self.bar_label(),
            &l.legend,
            (g.plot[1], g.plot[3]),
        )?;
        Ok(())
    }
}
