//! Cost over base locations (Fig. 2, Fig. 3 and the variants): a colour map
//! of log J with isolines, a colour bar, the non-ok cells marked by status,
//! S and the optimum marked and labelled, at equal aspect.

use super::data::{CellStatus, CostMap};
use super::isolines::isolines;
use super::render::{write_svg_png, Figure};
use super::style::{self, *};
use super::FigureError;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use plotters::style::FontTransform;
use std::path::{Path, PathBuf};

const SIZE: (u32, u32) = (860, 640);
const BAR_COLUMN_PX: u32 = 200;
const Y_LABEL_PX: i32 = 85;
const X_LABEL_PX: i32 = 62;
const MARGIN_PX: i32 = 14;
/// Isolines drawn, evenly spaced in the (log) colour coordinate.
const N_LEVELS: usize = 12;

/// Draws `map` into `dir/<stem>.svg` and `dir/<stem>.png`.
pub fn draw_cost_map(map: &CostMap, dir: &Path, stem: &str) -> Result<Vec<PathBuf>, FigureError> {
    let fig = MapFigure::new(map, stem)?;
    write_svg_png(&fig, dir, stem)
}

/// Cost to colour coordinate: log10 when every cost is positive.
#[derive(Clone, Copy)]
struct Scale {
    log: bool,
}

impl Scale {
    fn fwd(self, v: f64) -> f64 {
        if self.log {
            v.log10()
        } else {
            v
        }
    }
    fn inv(self, u: f64) -> f64 {
        if self.log {
            10f64.powf(u)
        } else {
            u
        }
    }
}

struct MapFigure<'a> {
    map: &'a CostMap,
    scale: Scale,
    /// Colour-coordinate range [lo, hi] of the ok cells.
    u_range: (f64, f64),
    x_edges: Vec<f64>,
    y_edges: Vec<f64>,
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
        let increasing = |v: &[f64]| v.windows(2).all(|w| w[1] > w[0]);
        if !increasing(&map.x) || !increasing(&map.y) {
            return Err(invalid(stem, "x and y must be strictly increasing"));
        }
        let cost_ok = map.cost.len() == ny && map.cost.iter().all(|r| r.len() == nx);
        let status_ok = map.status.len() == ny && map.status.iter().all(|r| r.len() == nx);
        if !(cost_ok && status_ok) {
            return Err(invalid(
                stem,
                format!("cost and status must be [{ny}][{nx}]"),
            ));
        }
        let costs: Vec<f64> = ok_costs(map).collect();
        if costs.is_empty() {
            return Err(invalid(stem, "no cell has status ok and a finite cost"));
        }
        let scale = Scale {
            log: costs.iter().all(|&c| c > 0.0),
        };
        let (lo, hi) = costs
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &c| {
                (a.min(scale.fwd(c)), b.max(scale.fwd(c)))
            });
        let u_range = if hi > lo {
            (lo, hi)
        } else {
            (lo - 0.5, hi + 0.5)
        };
        Ok(Self {
            map,
            scale,
            u_range,
            x_edges: edges(&map.x),
            y_edges: edges(&map.y),
        })
    }

    /// Colour coordinate of a cell, `None` unless ok with a finite cost.
    fn cell_u(&self, ix: usize, iy: usize) -> Option<f64> {
        let c = self.map.cost[iy][ix]?;
        (self.map.status[iy][ix] == CellStatus::Ok && c.is_finite()).then(|| self.scale.fwd(c))
    }

    fn colour(&self, u: f64) -> RGBColor {
        let (lo, hi) = self.u_range;
        viridis((u - lo) / (hi - lo))
    }

    /// Isolines in white over the dark part of viridis, dark grey over the light.
    fn line_colour(&self, u: f64) -> ShapeStyle {
        let (lo, hi) = self.u_range;
        if (u - lo) / (hi - lo) < 0.6 {
            WHITE.mix(0.8).stroke_width(1)
        } else {
            BLACK.mix(0.5).stroke_width(1)
        }
    }

    fn levels(&self) -> Vec<f64> {
        let (lo, hi) = self.u_range;
        (1..N_LEVELS)
            .map(|k| lo + (hi - lo) * k as f64 / N_LEVELS as f64)
            .collect()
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

fn ok_costs(map: &CostMap) -> impl Iterator<Item = f64> + '_ {
    map.cost
        .iter()
        .zip(&map.status)
        .flat_map(|(c, s)| c.iter().zip(s))
        .filter_map(|(c, s)| c.filter(|v| *s == CellStatus::Ok && v.is_finite()))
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

/// Fill of a non-ok cell, whether it is hatched, and its legend text.
fn status_look(s: CellStatus) -> (RGBColor, bool, &'static str) {
    match s {
        CellStatus::Ok => (WHITE, false, "ok"),
        CellStatus::Unreachable => (RGBColor(208, 208, 208), false, "unreachable"),
        CellStatus::Infeasible => (RGBColor(232, 232, 232), true, "infeasible"),
        CellStatus::Singular => (RGBColor(30, 30, 30), false, "singular"),
        CellStatus::Failed => (RGBColor(140, 140, 140), true, "solver failed"),
    }
}

impl Figure for MapFigure<'_> {
    fn size(&self) -> (u32, u32) {
        SIZE
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), FigureError> {
        root.fill(&WHITE)?;
        let body = root.titled(&self.map.title, text(TITLE_PX))?;
        let (w, _) = body.dim_in_pixel();
        let (map_area, bar_area) = body.split_horizontally(w - BAR_COLUMN_PX);
        let plot_box = self.draw_map(&map_area)?;
        self.draw_bar(&bar_area, plot_box)?;
        Ok(())
    }
}

impl MapFigure<'_> {
    /// Draws cells, isolines and marks; returns the plot box's top and
    /// bottom in pixels of `area`, to align the colour bar with it.
    fn draw_map<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
    ) -> Result<(i32, i32), FigureError> {
        let m = self.map;
        let (x0, x1) = (self.x_edges[0], *self.x_edges.last().unwrap());
        let (y0, y1) = (self.y_edges[0], *self.y_edges.last().unwrap());
        let aspect = (x1 - x0) / (y1 - y0);
        let [ml, mr, mt, mb] = equal_aspect_margins(
            area.dim_in_pixel(),
            Y_LABEL_PX,
            X_LABEL_PX,
            MARGIN_PX,
            aspect,
        );
        let (xt, yt) = (Ticked::nice(x0, x1, 5), Ticked::nice(y0, y1, 5));
        let (xd, yd) = (xt.decimals(), yt.decimals());
        let mut chart = ChartBuilder::on(area)
            .margin_left(ml)
            .margin_right(mr)
            .margin_top(mt)
            .margin_bottom(mb)
            .x_label_area_size(X_LABEL_PX)
            .y_label_area_size(Y_LABEL_PX)
            .build_cartesian_2d(xt, yt)?;
        chart
            .configure_mesh()
            .disable_mesh()
            .x_desc("x_b [m]")
            .y_desc("y_b [m]")
            .axis_desc_style(text(LABEL_PX))
            .label_style(text(TICK_PX))
            .x_label_formatter(&|v| format!("{v:.xd$}"))
            .y_label_formatter(&|v| format!("{v:.yd$}"))
            .draw()?;

        self.draw_cells(&mut chart)?;
        let field: Vec<Vec<Option<f64>>> = (0..m.y.len())
            .map(|iy| (0..m.x.len()).map(|ix| self.cell_u(ix, iy)).collect())
            .collect();
        for (level, pieces) in isolines(&m.x, &m.y, &field, &self.levels()) {
            for piece in pieces {
                chart.draw_series(std::iter::once(PathElement::new(
                    piece,
                    self.line_colour(level),
                )))?;
            }
        }
        // Frame on top of the cells.
        chart.draw_series(std::iter::once(Rectangle::new(
            [(x0, y0), (x1, y1)],
            BLACK.stroke_width(1),
        )))?;
        self.draw_marks(&chart)?;

        let (_, py) = chart.plotting_area().get_pixel_range();
        let top = py.start - area.get_base_pixel().1;
        let bottom = py.end - area.get_base_pixel().1;
        Ok((top, bottom))
    }

    fn draw_cells<DB: DrawingBackend, X, Y>(
        &self,
        chart: &mut ChartContext<'_, DB, Cartesian2d<X, Y>>,
    ) -> Result<(), FigureError>
    where
        X: Ranged<ValueType = f64>,
        Y: Ranged<ValueType = f64>,
    {
        let m = self.map;
        let mut rects = Vec::new();
        let mut hatches = Vec::new();
        for iy in 0..m.y.len() {
            for ix in 0..m.x.len() {
                let (ax, bx) = (self.x_edges[ix], self.x_edges[ix + 1]);
                let (ay, by) = (self.y_edges[iy], self.y_edges[iy + 1]);
                let fill = match self.cell_u(ix, iy) {
                    Some(u) => self.colour(u),
                    None => {
                        // A cell claimed ok without a finite cost counts as failed.
                        let s = match m.status[iy][ix] {
                            CellStatus::Ok => CellStatus::Failed,
                            s => s,
                        };
                        let (c, hatch, _) = status_look(s);
                        if hatch {
                            let (hx, hy) = (0.5 * (bx - ax), 0.5 * (by - ay));
                            hatches.push(vec![(ax, ay), (bx, by)]);
                            hatches.push(vec![(ax + hx, ay), (bx, by - hy)]);
                            hatches.push(vec![(ax, ay + hy), (bx - hx, by)]);
                        }
                        c
                    }
                };
                rects.push(Rectangle::new([(ax, ay), (bx, by)], fill.filled()));
            }
        }
        chart.draw_series(rects)?;
        let hatch = RGBColor(90, 90, 90).stroke_width(1);
        chart.draw_series(hatches.into_iter().map(|p| PathElement::new(p, hatch)))?;
        Ok(())
    }

    fn draw_marks<DB: DrawingBackend, X, Y>(
        &self,
        chart: &ChartContext<'_, DB, Cartesian2d<X, Y>>,
    ) -> Result<(), FigureError>
    where
        X: Ranged<ValueType = f64>,
        Y: Ranged<ValueType = f64>,
    {
        let m = self.map;
        let d = decimals_for(m.x[1] - m.x[0]).max(decimals_for(m.y[1] - m.y[0]));
        let area = chart.plotting_area();
        let origin = area.get_base_pixel();
        // Marks and labels are laid out in pixels of the plotting area.
        let px = |p: [f64; 2]| {
            let (x, y) = chart.backend_coord(&(p[0], p[1]));
            (x - origin.0, y - origin.1)
        };
        let mut marks = Vec::new();
        if let Some(s) = m.singular_location {
            marks.push((
                px(s),
                format!("S ({:.*}, {:.*})", d + 1, s[0], d + 1, s[1]),
                true,
            ));
        }
        let o = m.optimum;
        marks.push((
            px(o),
            format!("optimum ({:.*}, {:.*})", d, o[0], d, o[1]),
            false,
        ));

        let canvas = area.strip_coord_spec();
        let style = text_top_left(NOTE_PX);
        let mut sizes = Vec::new();
        for (_, label, _) in &marks {
            let (w, h) = canvas.estimate_text_size(label, &style)?;
            sizes.push((w + 8, h + 6));
        }
        let (w, h) = canvas.dim_in_pixel();
        let points: Vec<_> = marks.iter().map(|m| m.0).collect();
        let spots = style::place_labels(&points, &sizes, [2, 2, w as i32 - 2, h as i32 - 2], 10);

        for ((p, _, is_s), _) in marks.iter().zip(&sizes) {
            if *is_s {
                let r = 8;
                for (c, wd) in [(WHITE, 5), (RGBColor(220, 20, 60), 2)] {
                    let st = c.stroke_width(wd);
                    canvas.draw(&PathElement::new(
                        vec![(p.0 - r, p.1 - r), (p.0 + r, p.1 + r)],
                        st,
                    ))?;
                    canvas.draw(&PathElement::new(
                        vec![(p.0 - r, p.1 + r), (p.0 + r, p.1 - r)],
                        st,
                    ))?;
                }
            } else {
                canvas.draw(&Circle::new(*p, 7, WHITE.filled()))?;
                canvas.draw(&Circle::new(*p, 7, BLACK.stroke_width(2)))?;
                canvas.draw(&Circle::new(*p, 2, BLACK.filled()))?;
            }
        }
        for (((_, label, _), (bw, bh)), (lx, ly)) in marks.iter().zip(&sizes).zip(&spots) {
            let (bw, bh) = (*bw as i32, *bh as i32);
            canvas.draw(&Rectangle::new(
                [(*lx, *ly), (lx + bw, ly + bh)],
                WHITE.mix(0.85).filled(),
            ))?;
            canvas.draw(&Rectangle::new(
                [(*lx, *ly), (lx + bw, ly + bh)],
                BLACK.mix(0.6).stroke_width(1),
            ))?;
            canvas.draw(&Text::new(label.clone(), (lx + 4, ly + 3), style.clone()))?;
        }
        Ok(())
    }

    /// Colour bar (aligned with the plot box) and the status legend below.
    fn draw_bar<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        (top, bottom): (i32, i32),
    ) -> Result<(), FigureError> {
        let (lo, hi) = self.u_range;
        let statuses: Vec<CellStatus> = [
            CellStatus::Unreachable,
            CellStatus::Infeasible,
            CellStatus::Singular,
            CellStatus::Failed,
        ]
        .into_iter()
        .filter(|s| self.has_status(*s))
        .collect();
        let legend_h = if statuses.is_empty() {
            0
        } else {
            28 * statuses.len() as i32 + 16
        };
        let bar_bottom = (bottom - legend_h).max(top + 120);
        let (bar_x0, bar_x1) = (10, 36);
        // Colour bar drawn in pixels: u = lo at the bottom, hi at the top.
        let y_of =
            |u: f64| bar_bottom - ((u - lo) / (hi - lo) * (bar_bottom - top) as f64).round() as i32;
        let n = 256;
        for k in 0..n {
            let (a, b) = (k as f64 / n as f64, (k + 1) as f64 / n as f64);
            let (ua, ub) = (lo + (hi - lo) * a, lo + (hi - lo) * b);
            area.draw(&Rectangle::new(
                [(bar_x0, y_of(ub)), (bar_x1, y_of(ua))],
                self.colour(0.5 * (ua + ub)).filled(),
            ))?;
        }
        for u in self.levels() {
            let y = y_of(u);
            area.draw(&PathElement::new(
                vec![(bar_x0, y), (bar_x1, y)],
                self.line_colour(u),
            ))?;
        }
        area.draw(&Rectangle::new(
            [(bar_x0, top), (bar_x1, bar_bottom)],
            BLACK.stroke_width(1),
        ))?;
        let tick_style = text(TICK_PX).pos(Pos::new(HPos::Left, VPos::Center));
        let mut label_w = 0;
        for u in self.bar_ticks() {
            let y = y_of(u);
            area.draw(&PathElement::new(
                vec![(bar_x1, y), (bar_x1 + 6, y)],
                BLACK.stroke_width(1),
            ))?;
            let label = fmt_num(self.scale.inv(u));
            label_w = label_w.max(area.estimate_text_size(&label, &tick_style)?.0 as i32);
            area.draw(&Text::new(label, (bar_x1 + 10, y), tick_style.clone()))?;
        }

        // The label runs along the bar, right of the tick labels.
        let style = text(LABEL_PX)
            .transform(FontTransform::Rotate90)
            .pos(Pos::new(HPos::Center, VPos::Center));
        let x = bar_x1 + 10 + label_w + 24;
        area.draw(&Text::new(
            self.bar_label(),
            (x, (top + bar_bottom) / 2),
            style,
        ))?;

        let mut y = bar_bottom + 22;
        for s in statuses {
            let (c, hatch, name) = status_look(s);
            area.draw(&Rectangle::new(
                [(bar_x0, y), (bar_x0 + 20, y + 20)],
                c.filled(),
            ))?;
            if hatch {
                let st = RGBColor(90, 90, 90).stroke_width(1);
                area.draw(&PathElement::new(
                    vec![(bar_x0, y + 20), (bar_x0 + 20, y)],
                    st,
                ))?;
                area.draw(&PathElement::new(
                    vec![(bar_x0, y + 10), (bar_x0 + 10, y)],
                    st,
                ))?;
                area.draw(&PathElement::new(
                    vec![(bar_x0 + 10, y + 20), (bar_x0 + 20, y + 10)],
                    st,
                ))?;
            }
            area.draw(&Rectangle::new(
                [(bar_x0, y), (bar_x0 + 20, y + 20)],
                BLACK.stroke_width(1),
            ))?;
            area.draw(&Text::new(
                name,
                (bar_x0 + 28, y + 1),
                text_top_left(TICK_PX),
            ))?;
            y += 28;
        }
        Ok(())
    }

    fn has_status(&self, s: CellStatus) -> bool {
        self.map.status.iter().flatten().any(|&t| t == s)
    }

    /// Round cost values inside the range, as colour coordinates.
    fn bar_ticks(&self) -> Vec<f64> {
        let (lo, hi) = self.u_range;
        let (a, b) = (self.scale.inv(lo), self.scale.inv(hi));
        let values: Vec<f64> = if self.scale.log && hi - lo >= 1.0 {
            let mantissas: &[f64] = match hi - lo {
                d if d <= 2.5 => &[1.0, 2.0, 5.0],
                d if d <= 6.0 => &[1.0],
                _ => &[],
            };
            let (e0, e1) = (lo.floor() as i32, hi.ceil() as i32);
            let every = if mantissas.is_empty() { 2 } else { 1 };
            let ms: &[f64] = if mantissas.is_empty() {
                &[1.0]
            } else {
                mantissas
            };
            (e0..=e1)
                .filter(|e| e.rem_euclid(every) == 0)
                .flat_map(|e| ms.iter().map(move |m| m * 10f64.powi(e)))
                .filter(|v| *v >= a * (1.0 - 1e-9) && *v <= b * (1.0 + 1e-9))
                .collect()
        } else {
            nice_ticks(a, b, 5)
        };
        values.into_iter().map(|v| self.scale.fwd(v)).collect()
    }
}
