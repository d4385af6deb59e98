//! A grid's summary as the fields of `door-opt grid --json` (every front
//! end writes the same object; the points are [`BaseResult::point_json`]).
//!
//! [`BaseResult::point_json`]: crate::base::BaseResult::point_json

use serde_json::{json, Map, Value};

use super::{GridSpec, GridSummary, Refined};
use crate::base::PointStatus;

/// `best`, `refined`, `lowest_rest_cost`, `least_torque`, `counts` (every
/// status, 0 where none), `min_fmax`, `grid` and `elapsed_s`.
pub fn grid_json(
    summary: &GridSummary,
    refined: Option<&Refined>,
    spec: &GridSpec,
    min_fmax: Option<f64>,
    elapsed_s: f64,
) -> Value {
    let counts: Map<String, Value> = PointStatus::LABELS
        .iter()
        .map(|l| ((*l).to_owned(), json!(summary.count(l))))
        .collect();
    json!({
        "best": summary.best.as_ref().map(|b| json!({"x": b.x, "y": b.y, "cost": b.cost})),
        "refined": refined.map(|r| json!({
            "x": r.x, "y": r.y, "cost": r.cost, "iterations": r.iterations,
            "stop": r.stop, "grad_norm": r.grad_norm, "on_boundary": r.on_boundary,
            "boundary": r.boundary})),
        "lowest_rest_cost": summary.lowest_rest.map(|(c, b)| json!({"x": b[0], "y": b[1], "rest_cost": c})),
        "least_torque": summary.least_torque.map(|(s, b)| json!({"x": b[0], "y": b[1], "scale": s})),
        "counts": counts,
        "min_fmax": min_fmax,
        "grid": {"x": [spec.x.0, spec.x.1], "y": [spec.y.0, spec.y.1], "step": spec.step,
                 "points": summary.total()},
        "elapsed_s": elapsed_s,
    })
}
