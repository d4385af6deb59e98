//! Time histories (Fig. 4, 5, 8, 9): one stacked panel per (axis, unit),
//! a shared time axis, dashed reference lines and a legend where needed.

use super::data::{HLine, Series, TimeHistory};
use super::render::{write_svg_png, Figure};
use super::style::*;
use super::FigureError;
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::{Path, PathBuf};

const WIDTH: u32 = 860;
const PANEL_PX: u32 = 250;
const MIN_HEIGHT: u32 = 600;

/// Draws `history` into `dir/<stem>.svg` and `dir/<stem>.png`.
pub fn draw_time_history(
    history: &TimeHistory,
    dir: &Path,
    stem: &str,
) -> Result<Vec<PathBuf>, FigureError> {
    let fig = HistoryFigure::new(history, stem)?;
    write_svg_png(&fig, dir, stem)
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
        Ok(Self {
            h,
            panels,
            t_range: (t0, t1),
        })
    }

    fn times(&self, s: &'a Series) -> &'a [f64] {
        s.t.as_deref().unwrap_or(&self.h.t)
    }
}

fn min_max(v: impl Iterator<Item = f64>) -> (f64, f64) {
    v.filter(|x| x.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
            (a.min(x), b.max(x))
        })
}

impl Figure for HistoryFigure<'_> {
    fn size(&self) -> (u32, u32) {
        let h = (PANEL_PX * self.panels.len() as u32 + 100).max(MIN_HEIGHT);
        (WIDTH, h)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), FigureError> {
        root.fill(&WHITE)?;
        let body = root.titled(&self.h.title, text(TITLE_PX))?;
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
        let (t0, t1) = self.t_range;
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
        let pad = 0.06 * (y1 - y0);
        let (y0, y1) = (y0 - pad, y1 + pad);
        let (tt, yt) = (Ticked::nice(t0, t1, 8), Ticked::nice(y0, y1, 5));
        let (td, yd) = (tt.decimals(), yt.decimals());

        let mut chart = ChartBuilder::on(area)
            .margin_left(14)
            .margin_right(24)
            .margin_top(8)
            .margin_bottom(if last { 4 } else { 10 })
            .x_label_area_size(if last { 56 } else { 30 })
            .y_label_area_size(96)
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
            .bold_line_style(BLACK.mix(0.12))
            .y_desc(format!("{}{unit}", p.axis))
            .axis_desc_style(text(LABEL_PX))
            .label_style(text(TICK_PX))
            .x_label_formatter(&t_fmt)
            .y_label_formatter(&y_fmt);
        if last {
            mesh.x_desc("t [s]");
        }
        mesh.draw()?;

        for &(k, s) in &p.series {
            let c = PALETTE[k % PALETTE.len()];
            let pts: Vec<(f64, f64)> = self
                .times(s)
                .iter()
                .copied()
                .zip(s.values.iter().copied())
                .filter(|(t, v)| t.is_finite() && v.is_finite())
                .collect();
            chart
                .draw_series(LineSeries::new(pts, c.stroke_width(2)))?
                .label(&s.name)
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 24, y)], c.stroke_width(3))
                });
        }
        for l in &p.hlines {
            let st = BLACK.mix(0.8).stroke_width(2);
            chart
                .draw_series(DashedLineSeries::new(
                    vec![(t0, l.value), (t1, l.value)],
                    10,
                    6,
                    st,
                ))?
                .label(&l.label)
                .legend(move |(x, y)| {
                    // A dashed legend sample: two short strokes.
                    EmptyElement::at((x, y))
                        + PathElement::new(vec![(0, 0), (9, 0)], st)
                        + PathElement::new(vec![(15, 0), (24, 0)], st)
                });
        }
        if p.series.len() + p.hlines.len() > 1 {
            let corner = self.legend_corner(p, (y0, y1), &chart)?;
            chart
                .configure_series_labels()
                .position(corner)
                .margin(10)
                .legend_area_size(32)
                .background_style(WHITE.mix(0.85))
                .border_style(BLACK.mix(0.5))
                .label_font(text(TICK_PX))
                .draw()?;
        }
        Ok(())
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
            w = w.max(area.estimate_text_size(name, &text(TICK_PX))?.0);
        }
        let n = (p.series.len() + p.hlines.len()) as u32;
        let size = (w + 50, n * 24 + 12);
        Ok(emptiest_corner(&pts, size, area.dim_in_pixel()))
    }
}
