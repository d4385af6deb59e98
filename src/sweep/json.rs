//! A sweep's result as the object `door-opt grid --vary … --json` prints
//! (every front end writes the same object, from plain data: the Python
//! package builds it from shards solved apart).

use serde_json::{json, Value};

use crate::base::PointStatus;
use crate::dynamics::Base;
use crate::search::{GridSpec, GridSummary, Refined};

use super::{Robust, RobustRefined, Scenario, Vary};

/// One scenario's grid, as the JSON needs it.
pub struct ScenarioJson<'a> {
    pub scenario: &'a Scenario,
    /// Where its params came from, and its evaluator's name.
    pub origin: &'a str,
    pub evaluator: String,
    /// Its resolved params table ([`Options::resolved_table`](crate::base::Options::resolved_table)).
    pub resolved: Value,
    pub summary: &'a GridSummary,
    pub refined: Option<&'a Refined>,
    pub singular_location: Option<Base>,
    pub continued: bool,
    pub elapsed_s: f64,
    /// Every point's [`point_json`](crate::base::BaseResult::point_json),
    /// with `--points`.
    pub points: Option<&'a [Value]>,
}

/// What the whole sweep found.
pub struct SweepJson<'a> {
    /// The run's fields ([`Options::run_json`](crate::base::Options::run_json))
    /// for the nominal params.
    pub run: Value,
    pub varies: &'a [Vary],
    pub spec: GridSpec,
    /// Points per scenario.
    pub n: usize,
    pub scenarios: Vec<ScenarioJson<'a>>,
    pub robust: Option<&'a Robust>,
    /// The scenario that is the nominal file, if the sweep holds it.
    pub nominal_at: Option<usize>,
    pub robust_refined: Option<&'a RobustRefined>,
    /// Include the robust score of every point (`--points`).
    pub points: bool,
    pub elapsed_s: f64,
}

fn counts_json(s: &GridSummary) -> Value {
    Value::Object(
        PointStatus::LABELS
            .iter()
            .map(|l| ((*l).to_owned(), json!(s.count(l))))
            .collect(),
    )
}

impl SweepJson<'_> {
    /// The object: the run's fields, `vary`, `grid`, `scenarios`, `robust`
    /// and `elapsed_s`.
    pub fn to_json(&self) -> Value {
        let scenarios: Vec<Value> = self
            .scenarios
            .iter()
            .map(|s| {
                let mut v = json!({
                    "values": s.scenario.values_json(),
                    "params": s.origin,
                    door_params::RESOLVED_KEY: s.resolved,
                    "evaluator": s.evaluator,
                    "best": s.summary.best.map(|b| json!({"x": b.x, "y": b.y, "cost": b.cost})),
                    "refined": s.refined.map(|r| json!({"x": r.x, "y": r.y, "cost": r.cost,
                        "iterations": r.iterations, "stop": r.stop, "on_boundary": r.on_boundary,
                        "boundary": r.boundary})),
                    "counts": counts_json(s.summary),
                    "singular_location": s.singular_location,
                    "continued": s.continued,
                    "elapsed_s": s.elapsed_s,
                });
                if let Some(p) = s.points {
                    v["points"] = Value::Array(p.to_vec());
                }
                v
            })
            .collect();
        let spec = &self.spec;
        let mut v = self.run.clone();
        v["vary"] = json!(self.varies);
        v["grid"] = json!({"x": [spec.x.0, spec.x.1], "y": [spec.y.0, spec.y.1],
                           "step": spec.step, "points": self.n});
        v["scenarios"] = Value::Array(scenarios);
        v["robust"] = match self.robust {
            None => Value::Null,
            Some(r) => self.robust_json(r),
        };
        v["elapsed_s"] = json!(self.elapsed_s);
        v
    }

    fn robust_json(&self, r: &Robust) -> Value {
        let nominal = self.nominal_at.and_then(|k| {
            let nb = self.scenarios[k].summary.best?.index;
            let p = &r.points[nb];
            Some(json!({"scenario": k, "x": p.x, "y": p.y, "score": p.score, "works": p.works}))
        });
        let mut o = json!({
            "kind": r.kind,
            "works_everywhere": r.works_everywhere(),
            "base": r.best().map(|b| json!({"x": b.x, "y": b.y, "score": b.score,
                "costs": b.costs, "optima": r.optima,
                "ratios": b.costs.iter().zip(&r.optima).map(|(c, o)| match (c, o) {
                    (Some(c), Some(o)) => Some(c / o),
                    _ => None,
                }).collect::<Vec<_>>()})),
            "nominal": nominal,
            "refined": self.robust_refined,
        });
        if self.points {
            o["points"] = Value::Array(
                r.points
                    .iter()
                    .map(|p| json!({"x": p.x, "y": p.y, "score": p.score, "works": p.works}))
                    .collect(),
            );
        }
        o
    }
}
