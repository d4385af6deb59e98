//! The colour scale of a cost map: log10 of the cost when every cost is
//! positive, from the smallest ok cost to a top that a few outliers cannot stretch.

use super::style::nice_ticks;

/// Percentile of the ok cells' costs where the scale may end.
pub const CLIP_PERCENTILE: f64 = 95.0;
/// The scale ends at that percentile only when the cells above it would
/// take more than this share of the colour range: then a few outliers
/// (one cell at J = 2156 among cells of 14–300) would squeeze every other
/// cell into a few shades. A smooth map (Fig. 3) keeps its full range.
pub const CLIP_SHARE: f64 = 0.25;
/// Largest gap between neighbouring ticks (ends included), as a share of
/// the bar, for a tick set to count as readable.
const MAX_TICK_GAP: f64 = 0.3;

/// Cost ↔ colour coordinate u, and the range of u the colour bar shows.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ColourScale {
    /// u = log10(cost) when true, u = cost otherwise.
    pub log: bool,
    /// u of the smallest cost: the bottom of the bar.
    pub lo: f64,
    /// u of the top of the bar.
    pub hi: f64,
    /// Whether some costs lie above `hi` (drawn in the top colour and marked).
    pub clipped: bool,
}

impl ColourScale {
    /// The scale for the finite costs `costs` (non-finite ones are ignored);
    /// `None` when there is none.
    pub fn for_costs(costs: &[f64]) -> Option<Self> {
        let finite: Vec<f64> = costs.iter().copied().filter(|c| c.is_finite()).collect();
        if finite.is_empty() {
            return None;
        }
        let log = finite.iter().all(|&c| c > 0.0);
        let fwd = |c: f64| if log { c.log10() } else { c };
        let mut u: Vec<f64> = finite.into_iter().map(fwd).collect();
        u.sort_by(f64::total_cmp);
        let (lo, max) = (u[0], u[u.len() - 1]);
        if max <= lo {
            return Some(Self {
                log,
                lo: lo - 0.5,
                hi: max + 0.5,
                clipped: false,
            });
        }
        let p = percentile(&u, CLIP_PERCENTILE);
        let clipped = p > lo && max - p > CLIP_SHARE * (max - lo);
        Some(Self {
            log,
            lo,
            hi: if clipped { p } else { max },
            clipped,
        })
    }

    /// Colour coordinate of a cost.
    pub fn fwd(&self, cost: f64) -> f64 {
        if self.log {
            cost.log10()
        } else {
            cost
        }
    }

    /// Cost of a colour coordinate.
    pub fn inv(&self, u: f64) -> f64 {
        if self.log {
            10f64.powf(u)
        } else {
            u
        }
    }

    /// Position of `cost` on the bar, 0 at the bottom, 1 at the top,
    /// clamped (clipped costs are at 1).
    pub fn fraction(&self, cost: f64) -> f64 {
        ((self.fwd(cost) - self.lo) / (self.hi - self.lo)).clamp(0.0, 1.0)
    }

    /// Whether `cost` lies above the top of the bar.
    pub fn is_clipped(&self, cost: f64) -> bool {
        self.clipped && self.fwd(cost) > self.hi
    }

    /// The cost at the bottom and at the top of the bar.
    pub fn ends(&self) -> (f64, f64) {
        (self.inv(self.lo), self.inv(self.hi))
    }

    /// Round costs inside the bar, spaced so that no stretch of the bar
    /// is without a tick: 1-2-5-style decades on a log scale spanning a
    /// decade or more, round linear steps otherwise. The isolines of the
    /// map are drawn at the same values, so the bar is their key.
    pub fn ticks(&self) -> Vec<f64> {
        let (a, b) = self.ends();
        let span = self.hi - self.lo;
        let readable = |t: &[f64]| {
            let mut u: Vec<f64> = vec![self.lo];
            u.extend(t.iter().map(|&v| self.fwd(v)));
            u.push(self.hi);
            t.len() >= 3 && u.windows(2).all(|w| w[1] - w[0] <= MAX_TICK_GAP * span)
        };
        let mut candidates: Vec<Vec<f64>> = Vec::new();
        if self.log {
            const MANTISSAS: [&[f64]; 4] = [
                &[1.0],
                &[1.0, 2.0, 5.0],
                &[1.0, 2.0, 3.0, 5.0, 7.0],
                &[1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0],
            ];
            for ms in MANTISSAS {
                candidates.push(decade_ticks(a, b, ms));
            }
        }
        for n in [5, 8, 12] {
            candidates.push(
                nice_ticks(a, b, n)
                    .into_iter()
                    .filter(|v| *v > a && *v < b)
                    .collect(),
            );
        }
        // At most a dozen ticks: more would not fit their labels on the bar.
        candidates.retain(|t| t.len() <= 12);
        candidates
            .iter()
            .find(|t| readable(t))
            .or(candidates.last())
            .cloned()
            .unwrap_or_default()
    }
}

/// Nearest-rank percentile `p` (0–100) of the sorted values `sorted`.
pub fn percentile(sorted: &[f64], p: f64) -> f64 {
    let n = sorted.len();
    let rank = ((p / 100.0) * n as f64).ceil() as usize;
    sorted[rank.clamp(1, n) - 1]
}

/// m·10^e for every mantissa m in `ms`, strictly inside (a, b).
fn decade_ticks(a: f64, b: f64, ms: &[f64]) -> Vec<f64> {
    let (e0, e1) = (a.log10().floor() as i32, b.log10().ceil() as i32);
    (e0..=e1)
        .flat_map(|e| ms.iter().map(move |m| m * 10f64.powi(e)))
        .filter(|v| *v > a * (1.0 + 1e-9) && *v < b * (1.0 - 1e-9))
        .collect()
}
