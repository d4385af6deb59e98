//! Shared look: text sizes and measures, colours, the viridis map, tick
//! choice and number formatting.

use super::font::FAMILY;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

pub(crate) const TITLE_PX: f64 = 22.0;
pub(crate) const LABEL_PX: f64 = 19.0;
pub(crate) const TICK_PX: f64 = 16.0;
pub(crate) const NOTE_PX: f64 = 16.0;

/// Text of `px` pixels in the bundled family.
pub(crate) fn text(px: f64) -> TextStyle<'static> {
    (FAMILY, px).into_font().color(&BLACK)
}

/// Size in SVG units of `s` set at `px`, as plotters lays it out (with
/// the bundled font; a little wider than the SVG's 1/1.24-size text, so
/// boxes measured with it hold their text).
pub(crate) fn measure(s: &str, px: f64) -> (i32, i32) {
    if !super::font::ensure_registered() {
        return (s.chars().count() as i32 * px as i32 * 6 / 10, px as i32);
    }
    text(px).font.box_size(s).map_or(
        (s.chars().count() as i32 * px as i32 * 6 / 10, px as i32),
        |(w, h)| (w as i32, h as i32),
    )
}

/// Text anchored by its top-left corner, for boxes computed by hand.
pub(crate) fn text_top_left(px: f64) -> TextStyle<'static> {
    text(px).pos(Pos::new(HPos::Left, VPos::Top))
}

/// Line colours, distinguishable in print and for common colour blindness.
pub(crate) const PALETTE: [RGBColor; 6] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
];

/// Viridis (plotters' `ViridisRGB`, matplotlib's default map); `u` in [0, 1].
pub(crate) fn viridis(u: f64) -> RGBColor {
    use plotters::style::colors::colormaps::{ColorMap, ViridisRGB};
    ViridisRGB.get_color_normalized(u.clamp(0.0, 1.0), 0.0, 1.0)
}

/// About `n` round tick values (1, 2 or 5 times a power of ten) in [lo, hi].
pub(crate) fn nice_ticks(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    let step = nice_step((hi - lo) / n.max(1) as f64);
    if !(step.is_finite() && step > 0.0) {
        return vec![lo];
    }
    let first = (lo / step - 1e-9).ceil() as i64;
    let last = (hi / step + 1e-9).floor() as i64;
    (first..=last).map(|k| k as f64 * step).collect()
}

/// The 1-2-5 step nearest above `raw`.
pub(crate) fn nice_step(raw: f64) -> f64 {
    let mag = 10f64.powf(raw.log10().floor());
    let r = raw / mag;
    let m = if r <= 1.0 {
        1.0
    } else if r <= 2.0 {
        2.0
    } else if r <= 5.0 {
        5.0
    } else {
        10.0
    };
    m * mag
}

/// Decimals needed to print multiples of `step` exactly (at most 6).
pub(crate) fn decimals_for(step: f64) -> usize {
    if !(step.is_finite() && step > 0.0) {
        return 2;
    }
    (0..6)
        .find(|&d| {
            let s = step * 10f64.powi(d as i32);
            (s - s.round()).abs() < 1e-6 * s.max(1.0)
        })
        .unwrap_or(6)
}

/// Compact number: plain decimals for ordinary magnitudes, `1.5e4` otherwise.
pub(crate) fn fmt_num(v: f64) -> String {
    let a = v.abs();
    if v == 0.0 {
        "0".into()
    } else if !(1e-3..1e4).contains(&a) {
        let e = a.log10().floor() as i32;
        let m = v / 10f64.powi(e);
        if (m.round() - m).abs() < 1e-6 {
            format!("{}e{e}", m.round())
        } else {
            format!("{m:.1}e{e}")
        }
    } else {
        let s = format!("{v:.4}");
        let s = s.trim_end_matches('0').trim_end_matches('.');
        s.to_string()
    }
}

/// Margins [left, right, top, bottom] that give a plot box of data aspect
/// `aspect` (width / height) inside an area of `dim` pixels, after label
/// areas `y_label` (left) and `x_label` (bottom) and a base `margin`.
pub(crate) fn equal_aspect_margins(
    dim: (u32, u32),
    y_label: i32,
    x_label: i32,
    margin: i32,
    aspect: f64,
) -> [i32; 4] {
    let pw = dim.0 as i32 - y_label - 2 * margin;
    let ph = dim.1 as i32 - x_label - 2 * margin;
    let mut m = [margin; 4];
    if pw as f64 > ph as f64 * aspect {
        let extra = pw - (ph as f64 * aspect).round() as i32;
        m[0] += extra / 2;
        m[1] += extra - extra / 2;
    } else {
        let extra = ph - (pw as f64 / aspect).round() as i32;
        m[2] += extra / 2;
        m[3] += extra - extra / 2;
    }
    m
}

/// `c` blended towards white by `f` in [0, 1], as an opaque colour.
pub(crate) fn lighten(c: RGBColor, f: f64) -> RGBColor {
    let mix = |v: u8| (v as f64 + (255.0 - v as f64) * f).round() as u8;
    RGBColor(mix(c.0), mix(c.1), mix(c.2))
}

/// A linear f64 axis with the tick values we chose. Plotters'
/// `WithKeyPoints` has no label formatter for f64, so mesh drawing refuses it.
#[derive(Clone, Debug)]
pub(crate) struct Ticked {
    lo: f64,
    hi: f64,
    ticks: Vec<f64>,
}

impl Ticked {
    pub(crate) fn new(lo: f64, hi: f64, ticks: Vec<f64>) -> Self {
        Self { lo, hi, ticks }
    }

    /// Linear axis on [lo, hi] with about `n` round ticks.
    pub(crate) fn nice(lo: f64, hi: f64, n: usize) -> Self {
        Self::new(lo, hi, nice_ticks(lo, hi, n))
    }

    /// Decimals that print every tick exactly.
    pub(crate) fn decimals(&self) -> usize {
        decimals_for(self.ticks.get(1).map_or(1.0, |b| b - self.ticks[0]))
    }
}

impl plotters::coord::ranged1d::Ranged for Ticked {
    type FormatOption = plotters::coord::ranged1d::DefaultFormatting;
    type ValueType = f64;

    fn map(&self, v: &f64, limit: (i32, i32)) -> i32 {
        let r = (v - self.lo) / (self.hi - self.lo);
        limit.0 + (r * (limit.1 - limit.0) as f64).round() as i32
    }

    fn key_points<H: plotters::coord::ranged1d::KeyPointHint>(&self, hint: H) -> Vec<f64> {
        if hint.weight().allow_light_points() || hint.max_num_points() == 0 {
            Vec::new()
        } else {
            self.ticks.clone()
        }
    }

    fn range(&self) -> std::ops::Range<f64> {
        self.lo..self.hi
    }
}

/// Legend corner covering the fewest of `pts` (plot fractions, y up), for
/// a legend of `size` pixels in a plot box of `plot` pixels.
pub(crate) fn emptiest_corner(
    pts: &[(f64, f64)],
    size: (u32, u32),
    plot: (u32, u32),
) -> SeriesLabelPosition {
    use SeriesLabelPosition::*;
    // Legend margin of 10 px on each side.
    let bw = (size.0 + 20) as f64 / plot.0.max(1) as f64;
    let bh = (size.1 + 20) as f64 / plot.1.max(1) as f64;
    let boxes = [
        (UpperRight, 1.0 - bw, 1.0 - bh),
        (UpperLeft, 0.0, 1.0 - bh),
        (LowerRight, 1.0 - bw, 0.0),
        (LowerLeft, 0.0, 0.0),
        (UpperMiddle, 0.5 - bw / 2.0, 1.0 - bh),
        (LowerMiddle, 0.5 - bw / 2.0, 0.0),
        // Where curves run along both the top and the bottom.
        (MiddleRight, 1.0 - bw, 0.5 - bh / 2.0),
        (MiddleLeft, 0.0, 0.5 - bh / 2.0),
        (MiddleMiddle, 0.5 - bw / 2.0, 0.5 - bh / 2.0),
    ];
    let inside = |x0: f64, y0: f64| {
        pts.iter()
            .filter(|(x, y)| *x >= x0 && *x <= x0 + bw && *y >= y0 && *y <= y0 + bh)
            .count()
    };
    boxes
        .into_iter()
        .min_by_key(|&(_, x0, y0)| inside(x0, y0))
        .map_or(UpperRight, |b| b.0)
}

/// Points every ~1/200 of the plot along a polyline given in plot fractions.
pub(crate) fn densify(line: &[(f64, f64)]) -> Vec<(f64, f64)> {
    let mut out = Vec::new();
    for w in line.windows(2) {
        let (a, b) = (w[0], w[1]);
        let n = (((b.0 - a.0).hypot(b.1 - a.1) * 200.0).ceil() as usize).clamp(1, 400);
        out.extend((0..n).map(|k| {
            let s = k as f64 / n as f64;
            (a.0 + (b.0 - a.0) * s, a.1 + (b.1 - a.1) * s)
        }));
    }
    out.extend(line.last());
    out
}
