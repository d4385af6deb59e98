//! Where a cost map sits on its canvas: the title band, the plot box at
//! equal aspect, the colour-bar column, data ↔ pixel and the axis step.

use super::super::labels::PxBox;
use super::super::style::{decimals_for, measure, TICK_PX};

/// Canvas size in SVG units.
pub(super) const SIZE: (u32, u32) = (860, 640);
/// Height of the band holding the title.
pub(super) const TITLE_BAND: i32 = 40;
/// Width of the column right of the map: colour bar, its labels, the legend.
pub(super) const BAR_COLUMN: i32 = 210;
/// Room left of the plot box for the y tick labels and the axis name.
const Y_LABELS: i32 = 80;
/// Room below the plot box for the x tick labels and the axis name.
const X_LABELS: i32 = 58;
const MARGIN: i32 = 12;
/// Gap between neighbouring x tick labels, at least.
const TICK_LABEL_GAP: i32 = 16;

/// The plot box and the data window it shows.
#[derive(Clone, Copy, Debug)]
pub(super) struct Geometry {
    /// Plot box on the canvas [x0, y0, x1, y1].
    pub plot: PxBox,
    /// Data window [x0, x1, y0, y1] (cell edges) [m].
    pub window: [f64; 4],
}

impl Geometry {
    /// The largest plot box of the window's aspect that fits left of the
    /// bar column, centred in the room it has.
    pub fn new(window: [f64; 4]) -> Self {
        let [x0, x1, y0, y1] = window;
        let aspect = (x1 - x0) / (y1 - y0);
        let room_w = SIZE.0 as i32 - BAR_COLUMN - Y_LABELS - 2 * MARGIN;
        let room_h = SIZE.1 as i32 - TITLE_BAND - X_LABELS - 2 * MARGIN;
        let (w, h) = if room_w as f64 > room_h as f64 * aspect {
            ((room_h as f64 * aspect).round() as i32, room_h)
        } else {
            (room_w, (room_w as f64 / aspect).round() as i32)
        };
        let left = MARGIN + Y_LABELS + (room_w - w) / 2;
        let top = TITLE_BAND + MARGIN + (room_h - h) / 2;
        Self {
            plot: [left, top, left + w, top + h],
            window,
        }
    }

    /// Canvas position of data point (x, y), unrounded.
    pub fn px(&self, x: f64, y: f64) -> (f64, f64) {
        let [x0, x1, y0, y1] = self.window;
        let [p0, q0, p1, q1] = self.plot;
        (
            p0 as f64 + (x - x0) / (x1 - x0) * (p1 - p0) as f64,
            q0 as f64 + (y1 - y) / (y1 - y0) * (q1 - q0) as f64,
        )
    }

    /// Canvas position of data point (x, y), to the nearest unit.
    pub fn pt(&self, x: f64, y: f64) -> (i32, i32) {
        let (a, b) = self.px(x, y);
        (a.round() as i32, b.round() as i32)
    }

    /// Pixels per metre (equal on both axes up to rounding).
    pub fn scale(&self) -> f64 {
        (self.plot[2] - self.plot[0]) as f64 / (self.window[1] - self.window[0])
    }

    /// Whether a data point lies inside the window.
    pub fn contains(&self, x: f64, y: f64) -> bool {
        let [x0, x1, y0, y1] = self.window;
        (x0..=x1).contains(&x) && (y0..=y1).contains(&y)
    }

    /// The finest round step (1, 2 or 5 × 10^k m) whose x tick labels
    /// stand apart; both axes use it, as they share one scale.
    pub fn tick_step(&self) -> f64 {
        let [x0, x1, ..] = self.window;
        let px_per_m = self.scale();
        let mut steps: Vec<f64> = (-4..=1)
            .flat_map(|e| [1.0, 2.0, 5.0].map(|m| m * 10f64.powi(e)))
            .collect();
        steps.sort_by(f64::total_cmp);
        steps
            .iter()
            .copied()
            .find(|&s| {
                let ticks = axis_ticks(x0, x1, s);
                let d = decimals_for(s);
                let widest = ticks
                    .iter()
                    .map(|v| label_width(&format!("{v:.d$}")))
                    .max()
                    .unwrap_or(0);
                ticks.len() <= 12 && (s * px_per_m) as i32 >= widest + TICK_LABEL_GAP
            })
            .unwrap_or(10.0)
    }
}

/// Multiples of `step` inside [lo, hi].
pub(super) fn axis_ticks(lo: f64, hi: f64, step: f64) -> Vec<f64> {
    let first = (lo / step - 1e-9).ceil() as i64;
    let last = (hi / step + 1e-9).floor() as i64;
    (first..=last)
        .map(|k| {
            let v = k as f64 * step;
            // No "-0.0" label.
            if v == 0.0 {
                0.0
            } else {
                v
            }
        })
        .collect()
}

fn label_width(s: &str) -> i32 {
    measure(s, TICK_PX).0
}
