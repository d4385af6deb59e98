//! Time histories (Fig. 4, 5, 8, 9): one stacked panel per (axis, unit),
//! a shared time axis, dashed reference lines, and legends: one for the
//! whole figure when series belong to cases (a case keeps its colour in
//! every panel), one per panel otherwise, where needed.

use super::data::{HLine, Series, TimeHistory};
use super::error::FigureError;
use super::render::{write_svg_png, Figure};
use super::scale::PngScale;
use super::style::*;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use std::path::{Path, PathBuf};

const WIDTH: u32 = 860;
const PANEL_PX: u32 = 250;
const MIN_HEIGHT: u32 = 600;
/// Height of the band under the title that holds the cases' legend.
const CASE_BAND: u32 = 36;
/// Drawing units per SVG unit. Plotters places everything at whole units,
/// and a slowly rising curve snapped to whole units shows stair steps in a
/// 2× PNG; drawn at 4× (every length below goes through `u`, every text
/// size through `tx`) and declared at its nominal size, it is smooth.
const K: i32 = 4;

/// A length of the nominal layout in drawing units.
fn u(v: i32) -> i32 {
    v * K
}

/// A text size of the nominal layout in drawing units.
fn tx(px: f64) -> TextStyle<'static> {
    text(px * K as f64)
}

/// Draws `history` into `dir/<stem>.svg` and `dir/<stem>.png`.
pub fn draw_time_history(
    history: &TimeHistory,
    dir: &Path,
    stem: &str,
) -> Result<Vec<PathBuf>, FigureError> {
    draw(history, dir, stem, PngScale::ONE)
}

/// [`draw_time_history`] with the PNG at `scale`.
pub(crate) fn draw(
    history: &TimeHistory,
    dir: &Path,
    stem: &str,
    scale: PngScale,
) -> Result<Vec<PathBuf>, FigureError> {
    let fig = HistoryFigure::new(history, stem)?;
    write_svg_png(&fig, dir, stem, scale)
}

/// Series and reference lines that share one y axis.
struct Panel<'a> {
    axis: &'a str,
    unit: &'a str,
    series: Vec<(usize, &'a Series)>,
    hlines: Vec<&'a HLine>,
}

struct HistoryFigure<'a> {
    h: &'a TimeHistory,
    panels: Vec<Panel<'a>>,
    t_range: (f64, f64),
    /// Cases in order of first appearance; empty when no series has one.
    cases: Vec<&'a str>,
}

impl<'a> HistoryFigure<'a> {
    fn new(h: &'a TimeHistory, stem: &str) -> Result<Self, FigureError> {
        let invalid = |reason: String| FigureError::InvalidData {
            stem: stem.to_string(),
            reason,
        };
        if h.series.is_empty() {
            return Err(invalid("no series".into()));
        }
        let mut panels: Vec<Panel> = Vec::new();
        for (k, s) in h.series.iter().enumerate() {
            let t = s.t.as_ref().unwrap_or(&h.t);
            if t.len() != s.values.len() || t.len() < 2 {
                return Err(invalid(format!(
                    "series {:?}: {} times for {} values (need ≥ 2, equal)",
                    s.name,
                    t.len(),
                    s.values.len()
                )));
            }
            match panels
                .iter_mut()
                .find(|p| p.axis == s.axis && p.unit == s.unit)
            {
                Some(p) => p.series.push((k, s)),
                None => panels.push(Panel {
                    axis: &s.axis,
                    unit: &s.unit,
                    series: vec![(k, s)],
                    hlines: Vec::new(),
                }),
            }
        }
        for l in &h.hlines {
            let i = panels.iter().position(|p| p.axis == l.axis).unwrap_or(0);
            panels[i].hlines.push(l);
        }
        let times = h.series.iter().flat_map(|s| s.t.as_ref().unwrap_or(&h.t));
        let (t0, t1) = min_max(times.copied());
        if t1 <= t0 {
            return Err(invalid("time span is empty or not finite".into()));
        }
        let mut cases: Vec<&str> = Vec::new();
        for c in h.series.iter().filter_map(|s| s.case.as_deref()) {
            if !cases.contains(&c) {
                cases.push(c);
            }
        }
        Ok(Self {
            h,
            panels,
            t_range: (t0, t1),
            cases,
        })
    }

    fn times(&self, s: &'a Series) -> &'a [f64] {
        s.t.as_deref().unwrap_or(&self.h.t)
    }

    /// A case's colour, else the series' place in its panel.
    fn colour(&self, s: &Series, in_panel: usize) -> RGBColor {
        let k = s
            .case
            .as_deref()
            .and_then(|c| self.cases.iter().position(|&d| d == c))
            .unwrap_or(in_panel);
        PALETTE[k % PALETTE.len()]
    }

    /// Legend entries a panel needs of its own: every entry when there are
    /// no cases, else only series without a case.
    fn panel_entries(&self, p: &Panel<'a>) -> usize {
        if self.cases.is_empty() {
            p.series.len() + p.hlines.len()
        } else {
            p.series.iter().filter(|(_, s)| s.case.is_none()).count()
        }
    }
}

/// One entry of the cases' legend.
struct LegendEntry {
    name: String,
    /// A case's colour; None for a reference line (black).
    colour: Option<RGBColor>,
    dashed: bool,
}

/// A legend entry's line sample, and the gap between entries.
const LEGEND_SAMPLE: i32 = 28 * K;
const LEGEND_GAP: i32 = 28 * K;

impl LegendEntry {
    fn width(&self) -> i32 {
        LEGEND_SAMPLE + u(8) + measure(&self.name, TICK_PX * K as f64).0
    }
}

/// The radius of the `k`-th ring of a panel (from 1), each larger than the
/// last so that equal values of several cases all show.
fn ring_radius(k: usize) -> i32 {
    u(1 + 3 * k as i32)
}

/// Style of the dashed reference lines.
fn hline_style() -> ShapeStyle {
    BLACK.mix(0.8).stroke_width(u(2) as u32)
}

fn min_max(v: impl Iterator<Item = f64>) -> (f64, f64) {
    v.filter(|x| x.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
            (a.min(x), b.max(x))
        })
}

impl Figure for HistoryFigure<'_> {
    fn size(&self) -> (u32, u32) {
        let band = CASE_BAND * self.case_rows().len() as u32;
        let h = (PANEL_PX * self.panels.len() as u32 + 100).max(MIN_HEIGHT) + band;
        (WIDTH, h)
    }

    fn oversample(&self) -> u32 {
        K as u32
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), FigureError> {
        root.fill(&WHITE)?;
        // A little air above the title, which plotters sets at the very top.
        let mut body = root
            .margin(u(8), 0, 0, 0)
            .titled(&self.h.title, tx(TITLE_PX))?;
        let rows = self.case_rows();
        if !rows.is_empty() {
            let (band, rest) = body.split_vertically(u(CASE_BAND as i32 * rows.len() as i32));
            self.draw_case_legend(&band, &rows)?;
            body = rest;
        }
        let n = self.panels.len();
        let areas = body.split_evenly((n, 1));
        for (i, (panel, area)) in self.panels.iter().zip(&areas).enumerate() {
            self.draw_panel(panel, area, i + 1 == n)?;
        }
        Ok(())
    }
}

impl<'a> HistoryFigure<'a> {
    fn draw_panel<DB: DrawingBackend>(
        &self,
        p: &Panel<'a>,
        area: &DrawingArea<DB, Shift>,
        last: bool,
    ) -> Result<(), FigureError> {
        // Marked samples sit at the first and last t: air on both sides, so
        // that no marker is cut at the panel's edge.
        let (t0, t1) = match self.h.markers {
            true => {
                let air = 0.03 * (self.t_range.1 - self.t_range.0);
                (self.t_range.0 - air, self.t_range.1 + air)
            }
            false => self.t_range,
        };
        let rings = self.is_rings(p);
        let ys = p
            .series
            .iter()
            .flat_map(|(_, s)| s.values.iter().copied())
            .chain(p.hlines.iter().map(|l| l.value));
        let (mut y0, mut y1) = min_max(ys);
        if y1 <= y0 {
            let c = if y0.is_finite() { y0 } else { 0.0 };
            (y0, y1) = (c - 1.0, c + 1.0);
        }
        // Rings grow with each series (see `ring_radius`): room for the
        // largest above and below, of a panel about 190 units tall.
        let ring_room = match rings {
            true => (ring_radius(p.series.len()) + 2) as f64 / (190.0 * K as f64),
            false => 0.0,
        };
        let pad = (0.06 + ring_room) * (y1 - y0);
        let (y0, y1) = (y0 - pad, y1 + pad);
        let (tt, yt) = (Ticked::nice(t0, t1, 8), Ticked::nice(y0, y1, 7));
        let (td, yd) = (tt.decimals(), yt.decimals());

        let mut chart = ChartBuilder::on(area)
            .margin_left(u(14))
            .margin_right(u(24))
            .margin_top(u(8))
            .margin_bottom(u(if last { 4 } else { 10 }))
            .x_label_area_size(u(if last { 56 } else { 30 }))
            .y_label_area_size(u(96))
            .build_cartesian_2d(tt, yt)?;
        let unit = if p.unit.is_empty() {
            String::new()
        } else {
            format!(" [{}]", p.unit)
        };
        let t_fmt = |v: &f64| format!("{v:.td$}");
        let y_fmt = |v: &f64| format!("{v:.yd$}");
        let mut mesh = chart.configure_mesh();
        mesh.light_line_style(TRANSPARENT)
            .bold_line_style(BLACK.mix(0.12).stroke_width(u(1) as u32))
            .axis_style(BLACK.stroke_width(u(1) as u32))
            .set_all_tick_mark_size(u(5))
            .y_desc(format!("{}{unit}", p.axis))
            .axis_desc_style(tx(LABEL_PX))
            .label_style(tx(TICK_PX))
            .x_label_formatter(&t_fmt)
            .y_label_formatter(&y_fmt);
        if last {
            mesh.x_desc(self.h.x_label.as_deref().unwrap_or("t [s]"));
        }
        mesh.draw()?;

        let mut ringed = 0;
        for (i, &(_, s)) in p.series.iter().enumerate() {
            let c = self.colour(s, i);
            let pts: Vec<(f64, f64)> = self
                .times(s)
                .iter()
                .copied()
                .zip(s.values.iter().copied())
                .filter(|(t, v)| t.is_finite() && v.is_finite())
                .collect();
            let drawn = if self.is_dashed(s) {
                // Named just past its end, in the air beyond the last
                // sample (its legend name up to the comma: "S").
                if let (Some(&end), Some(name)) = (pts.last(), s.case.as_deref()) {
                    let short = name.split(',').next().unwrap_or(name).to_owned();
                    let style = tx(TICK_PX)
                        .color(&c)
                        .pos(Pos::new(HPos::Left, VPos::Center));
                    chart
                        .plotting_area()
                        .draw(&(EmptyElement::at(end) + Text::new(short, (u(5), 0), style)))?;
                }
                let line = c.stroke_width(u(2) as u32);
                chart.draw_series(DashedLineSeries::new(pts, u(10) as u32, u(6) as u32, line))?
            } else if rings {
                let r = ring_radius(ringed + 1);
                ringed += 1;
                let ring = c.stroke_width(u(2) as u32);
                chart.draw_series(pts.iter().map(|&p| Circle::new(p, r, ring)))?
            } else {
                if self.h.markers {
                    chart.draw_series(pts.iter().map(|&p| Circle::new(p, u(4), c.filled())))?;
                }
                chart.draw_series(LineSeries::new(pts, c.stroke_width(u(2) as u32)))?
            };
            // A series of a case is named in the figure's legend instead.
            if self.cases.is_empty() || s.case.is_none() {
                drawn.label(&s.name).legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + u(24), y)], c.stroke_width(u(3) as u32))
                });
            }
        }
        for l in &p.hlines {
            let st = hline_style();
            let drawn = chart.draw_series(DashedLineSeries::new(
                vec![(t0, l.value), (t1, l.value)],
                u(10) as u32,
                u(6) as u32,
                st,
            ))?;
            if self.cases.is_empty() {
                drawn.label(&l.label).legend(move |(x, y)| {
                    // A dashed legend sample: two short strokes.
                    EmptyElement::at((x, y))
                        + PathElement::new(vec![(0, 0), (u(9), 0)], st)
                        + PathElement::new(vec![(u(15), 0), (u(24), 0)], st)
                });
            }
        }
        if self.panel_entries(p) > 1 {
            let corner = self.legend_corner(p, (y0, y1), &chart)?;
            chart
                .configure_series_labels()
                .position(corner)
                .margin(u(10) as u32)
                .legend_area_size(u(32) as u32)
                .background_style(WHITE.mix(0.85))
                .border_style(BLACK.mix(0.5).stroke_width(u(1) as u32))
                .label_font(tx(TICK_PX))
                .draw()?;
        }
        Ok(())
    }

    /// The cases' legend: every case (a line sample in its colour, dashed
    /// for a reference), then the reference lines, in rows that fit the
    /// figure's width (a long key's names did not fit in one: "door.").
    fn case_rows(&self) -> Vec<Vec<LegendEntry>> {
        if self.cases.is_empty() {
            return Vec::new();
        }
        let mut entries: Vec<LegendEntry> = self
            .cases
            .iter()
            .enumerate()
            .map(|(k, c)| LegendEntry {
                name: c.to_string(),
                colour: Some(PALETTE[k % PALETTE.len()]),
                dashed: self.h.dashed.iter().any(|d| d == c),
            })
            .collect();
        for l in &self.h.hlines {
            if !entries
                .iter()
                .any(|e| e.colour.is_none() && e.name == l.label)
            {
                entries.push(LegendEntry {
                    name: l.label.clone(),
                    colour: None,
                    dashed: true,
                });
            }
        }
        let room = u(WIDTH as i32) - 2 * u(8);
        let mut rows: Vec<Vec<LegendEntry>> = Vec::new();
        let mut used = 0;
        for e in entries {
            let w = e.width();
            match rows.last_mut() {
                Some(row) if used + LEGEND_GAP + w <= room => {
                    used += LEGEND_GAP + w;
                    row.push(e);
                }
                _ => {
                    used = w;
                    rows.push(vec![e]);
                }
            }
        }
        rows
    }

    /// The cases' legend under the title, each row centred.
    fn draw_case_legend<DB: DrawingBackend>(
        &self,
        band: &DrawingArea<DB, Shift>,
        rows: &[Vec<LegendEntry>],
    ) -> Result<(), FigureError> {
        let style = tx(TICK_PX).pos(Pos::new(HPos::Left, VPos::Center));
        let (w, _) = band.dim_in_pixel();
        for (r, row) in rows.iter().enumerate() {
            let total: i32 = row.iter().map(LegendEntry::width).sum::<i32>()
                + LEGEND_GAP * (row.len() as i32 - 1);
            let y = u(CASE_BAND as i32) * r as i32 + u(CASE_BAND as i32) / 2;
            let mut x = ((w as i32 - total) / 2).max(u(8));
            for e in row {
                let stroke = match e.colour {
                    Some(c) => c.stroke_width(u(3) as u32),
                    None => hline_style(),
                };
                let strokes = match e.dashed {
                    true => vec![(0, u(11)), (u(17), LEGEND_SAMPLE)],
                    false => vec![(0, LEGEND_SAMPLE)],
                };
                for (a, b) in strokes {
                    band.draw(&PathElement::new(vec![(x + a, y), (x + b, y)], stroke))?;
                }
                band.draw(&Text::new(
                    e.name.clone(),
                    (x + LEGEND_SAMPLE + u(8), y),
                    style.clone(),
                ))?;
                x += e.width() + LEGEND_GAP;
            }
        }
        Ok(())
    }

    /// Whether the panel's series are drawn as rings (a sweep's best base).
    fn is_rings(&self, p: &Panel<'a>) -> bool {
        self.h.points_only.iter().any(|a| a == p.axis)
    }

    /// Whether `s` is a reference case, drawn dashed.
    fn is_dashed(&self, s: &Series) -> bool {
        s.case
            .as_deref()
            .is_some_and(|c| self.h.dashed.iter().any(|d| d == c))
    }

    /// The legend corner that hides the fewest stretches of curve.
    fn legend_corner<DB: DrawingBackend, X: Ranged, Y: Ranged>(
        &self,
        p: &Panel<'a>,
        (y0, y1): (f64, f64),
        chart: &ChartContext<'_, DB, Cartesian2d<X, Y>>,
    ) -> Result<SeriesLabelPosition, FigureError> {
        let (t0, t1) = self.t_range;
        let mut pts = Vec::new();
        for (_, s) in &p.series {
            let line: Vec<(f64, f64)> = self
                .times(s)
                .iter()
                .zip(&s.values)
                .map(|(t, v)| ((t - t0) / (t1 - t0), (v - y0) / (y1 - y0)))
                .collect();
            pts.extend(densify(&line));
        }
        for l in &p.hlines {
            let w = (l.value - y0) / (y1 - y0);
            pts.extend(densify(&[(0.0, w), (1.0, w)]));
        }
        let area = chart.plotting_area();
        let names = p.series.iter().map(|(_, s)| s.name.as_str());
        let mut w = 0;
        for name in names.chain(p.hlines.iter().map(|l| l.label.as_str())) {
            w = w.max(area.estimate_text_size(name, &tx(TICK_PX))?.0);
        }
        let n = (p.series.len() + p.hlines.len()) as i32;
        let size = (w + u(50) as u32, u(n * 24 + 12) as u32);
        Ok(emptiest_corner(&pts, size, area.dim_in_pixel()))
    }
}
