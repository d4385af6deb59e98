//! One base for every scenario: the robust score of each grid base and the
//! base that minimises it. The motion may differ per scenario (the robot
//! adapts once it feels the door); the base may not.

use serde::Serialize;

use crate::dynamics::Base;
use crate::search::GridResult;

/// How the scenarios' costs at one base make its score.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum RobustKind {
    /// max_s J(b, s).
    Worst,
    /// max_s J(b, s) / J*(s), J*(s) the scenario's own best on the grid.
    Regret,
    /// The mean of J(b, s) over s.
    Mean,
}

impl RobustKind {
    pub fn parse(s: &str) -> Result<RobustKind, String> {
        match s.trim() {
            "worst" => Ok(RobustKind::Worst),
            "regret" => Ok(RobustKind::Regret),
            "mean" => Ok(RobustKind::Mean),
            other => Err(format!(
                "--robust {other:?}: expected worst, regret or mean"
            )),
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            RobustKind::Worst => "worst",
            RobustKind::Regret => "regret",
            RobustKind::Mean => "mean",
        }
    }

    /// What the score is, for labels.
    pub fn describe(self) -> &'static str {
        match self {
            RobustKind::Worst => "worst-case J over the scenarios",
            RobustKind::Regret => "worst-case J / J* over the scenarios",
            RobustKind::Mean => "mean J over the scenarios",
        }
    }

    /// The score of `costs` (one per scenario, all usable) against the
    /// scenarios' own optima.
    pub fn score(self, costs: &[f64], optima: &[f64]) -> f64 {
        match self {
            RobustKind::Worst => costs.iter().copied().fold(f64::NEG_INFINITY, f64::max),
            RobustKind::Regret => costs
                .iter()
                .zip(optima)
                .map(|(c, o)| c / o)
                .fold(f64::NEG_INFINITY, f64::max),
            RobustKind::Mean => costs.iter().sum::<f64>() / costs.len() as f64,
        }
    }
}

/// One grid base across the scenarios.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RobustPoint {
    pub x: f64,
    pub y: f64,
    /// The score where the base works in every scenario, else None.
    pub score: Option<f64>,
    /// In how many scenarios the base is `ok`.
    pub works: usize,
    /// J(b, s) per scenario, None where the base does not work.
    pub costs: Vec<Option<f64>>,
}

/// The robust score over the grid.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Robust {
    pub kind: RobustKind,
    /// J*(s): each scenario's best on the grid (None: no base works).
    pub optima: Vec<Option<f64>>,
    /// Row by row, as the grids' points.
    pub points: Vec<RobustPoint>,
    /// The index of the lowest score; ties go to the earlier point.
    pub best: Option<usize>,
}

impl Robust {
    /// Scores every base of `grids` (one per scenario, the same grid).
    pub fn new<G: AsRef<GridResult>>(kind: RobustKind, grids: &[G]) -> Robust {
        let grids: Vec<&GridResult> = grids.iter().map(AsRef::as_ref).collect();
        let optima: Vec<Option<f64>> = grids
            .iter()
            .map(|g| g.best().and_then(|b| b.cost))
            .collect();
        let bases: Vec<Base> = grids
            .first()
            .map_or(Vec::new(), |g| g.points.iter().map(|p| p.base()).collect());
        let costs: Vec<Vec<Option<f64>>> = grids
            .iter()
            .map(|g| {
                g.points
                    .iter()
                    .map(|p| p.cost.filter(|_| p.status.is_ok()))
                    .collect()
            })
            .collect();
        Robust::from_costs(kind, &bases, &costs, optima)
    }

    /// Scores every base from plain data (a sweep merged from shards):
    /// `bases` row by row, `costs[s][k]` scenario s's J at base k (None
    /// where it is not `ok` there), `optima[s]` its best on the grid.
    pub fn from_costs(
        kind: RobustKind,
        bases: &[Base],
        costs: &[Vec<Option<f64>>],
        optima: Vec<Option<f64>>,
    ) -> Robust {
        // No score anywhere when some scenario has no optimum.
        let all_optima: Option<Vec<f64>> = optima.iter().copied().collect();
        let points: Vec<RobustPoint> = bases
            .iter()
            .enumerate()
            .map(|(k, b)| {
                let costs: Vec<Option<f64>> = costs.iter().map(|c| c[k]).collect();
                let works = costs.iter().flatten().count();
                let all: Option<Vec<f64>> = costs.iter().copied().collect();
                let score = match (all, &all_optima) {
                    (Some(c), Some(o)) => Some(kind.score(&c, o)),
                    _ => None,
                };
                RobustPoint {
                    x: b[0],
                    y: b[1],
                    score,
                    works,
                    costs,
                }
            })
            .collect();
        let best = points
            .iter()
            .enumerate()
            .filter_map(|(k, p)| p.score.map(|s| (k, s)))
            .fold(None, |b: Option<(usize, f64)>, (k, s)| match b {
                Some((_, bs)) if bs <= s => b,
                _ => Some((k, s)),
            })
            .map(|(k, _)| k);
        Robust {
            kind,
            optima,
            points,
            best,
        }
    }

    pub fn best(&self) -> Option<&RobustPoint> {
        self.best.map(|k| &self.points[k])
    }

    /// Bases that work in every scenario.
    pub fn works_everywhere(&self) -> usize {
        self.points.iter().filter(|p| p.score.is_some()).count()
    }

    /// The score of grid point `k` (e.g. a scenario's own optimum), if it
    /// works in every scenario.
    pub fn score_at(&self, k: usize) -> Option<f64> {
        self.points.get(k).and_then(|p| p.score)
    }
}
