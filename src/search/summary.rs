//! What a grid found without keeping its points: plain data that merges
//! shard by shard into exactly the summary of the whole grid.

use std::collections::BTreeMap;

use crate::base::{BaseResult, PointStatus};

use super::grid::GridResult;

/// The best `ok` point of a grid: its index (row by row, in the whole
/// grid), where, and its cost.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct GridBest {
    pub index: usize,
    pub x: f64,
    pub y: f64,
    pub cost: f64,
}

/// What a grid found without keeping its points: status counts and the
/// best `ok` point. Plain data (serde both ways), so that the summaries of
/// row shards solved apart [`merge`](GridSummary::merge), in row order,
/// into exactly the whole grid's.
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct GridSummary {
    /// Points per status label (labels with no point are absent).
    pub counts: BTreeMap<String, usize>,
    pub best: Option<GridBest>,
    /// With torque limits: the least torque scale s and where.
    pub least_torque: Option<(f64, [f64; 2])>,
    /// The lowest rest-enforced cost at a singular point, and where (never
    /// a candidate optimum; information only).
    pub lowest_rest: Option<(f64, [f64; 2])>,
}

/// `later` replaces `best` only when strictly lower, so that ties keep the
/// earlier point (in grid order) however the grid was split.
fn keep_lower<T: Copy>(best: &mut Option<(f64, T)>, later: Option<(f64, T)>) -> bool {
    match later {
        Some((c, at)) if best.is_none_or(|(b, _)| c < b) => {
            *best = Some((c, at));
            true
        }
        _ => false,
    }
}

impl GridSummary {
    /// Adds point `index` (row by row in the whole grid); true when it is
    /// the new best (a front end that refines keeps that point). Ties keep
    /// the earlier best.
    pub fn add(&mut self, index: usize, p: &BaseResult) -> bool {
        let torque = p.torque.map(|t| t.scale).filter(|s| s.is_finite());
        keep_lower(&mut self.least_torque, torque.map(|s| (s, p.base())));
        if let PointStatus::Singular {
            rest_cost: Some(c), ..
        } = &p.status
        {
            keep_lower(&mut self.lowest_rest, Some((*c, p.base())));
        }
        *self.counts.entry(p.status.label().to_owned()).or_default() += 1;
        let ok = p.cost.filter(|_| p.status.is_ok());
        self.merge_best(ok.map(|cost| GridBest {
            index,
            x: p.x,
            y: p.y,
            cost,
        }))
    }

    fn merge_best(&mut self, later: Option<GridBest>) -> bool {
        let mut best = self.best.map(|b| (b.cost, b));
        let better = keep_lower(&mut best, later.map(|b| (b.cost, b)));
        self.best = best.map(|(_, b)| b);
        better
    }

    /// The summary of this grid's points followed by `later`'s (the next
    /// rows): exactly what adding them one by one gives.
    pub fn merge(&mut self, later: &GridSummary) {
        for (label, n) in &later.counts {
            *self.counts.entry(label.clone()).or_default() += n;
        }
        self.merge_best(later.best);
        keep_lower(&mut self.least_torque, later.least_torque);
        keep_lower(&mut self.lowest_rest, later.lowest_rest);
    }

    /// The summary of a solved grid.
    pub fn of(grid: &GridResult) -> GridSummary {
        let mut s = GridSummary::default();
        for (k, p) in grid.points.iter().enumerate() {
            s.add(k, p);
        }
        s
    }

    /// Points with this status label.
    pub fn count(&self, label: &str) -> usize {
        self.counts.get(label).copied().unwrap_or(0)
    }

    /// All points.
    pub fn total(&self) -> usize {
        self.counts.values().sum()
    }
}
