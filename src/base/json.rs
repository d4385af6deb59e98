//! One base's result as JSON: the grid point of `door-opt grid --json` and
//! the fields of `door-opt optimize --json` (shared by every front end, so
//! they cannot drift apart).

use serde_json::{json, Value};

use super::history::Peaks;
use super::{BaseResult, PointStatus};

impl BaseResult {
    /// The rest-enforced cost at a singular base, where there is one.
    pub fn rest_cost(&self) -> Option<f64> {
        match &self.status {
            PointStatus::Singular { rest_cost, .. } => *rest_cost,
            _ => None,
        }
    }

    /// `{"x", "y", "cost", "status", "reason", "rest_cost", …}`: the torque
    /// scale and peak, the heading interval and the starts where they exist.
    pub fn point_json(&self) -> Value {
        let mut v = json!({"x": self.x, "y": self.y, "cost": self.cost,
               "status": self.status.label(), "reason": self.status.reason(),
               "rest_cost": self.rest_cost()});
        if let Some(t) = &self.torque {
            v["torque_scale"] = json!(t.scale);
            v["torque_peak"] = json!(t.peak);
        }
        if let Some(h) = &self.heading {
            v["heading"] = json!([h.lo, h.hi]);
            v["heading_used"] = json!(self.heading_used);
        }
        if let Some(c) = &self.clearance {
            v["clearance"] = json!(c.value);
            v["elbow"] = json!(self.elbow);
        }
        if let PointStatus::Collides {
            body,
            obstacle,
            phi,
            depth,
            ..
        } = &self.status
        {
            v["collides"] = json!({"body": body, "obstacle": obstacle, "phi": phi, "depth": depth});
        }
        if let PointStatus::Unresolved { gap: Some(g), .. } = &self.status {
            v["quadrature_cost"] = json!(g.quadrature_cost);
            v["dense_cost"] = json!(g.dense_cost);
        }
        // Where the quadrature had to be graded beyond the base's own rule.
        if let Some(c) = self.report.as_ref().and_then(|r| r.check.as_ref()) {
            if c.regraded > 0 {
                v["regraded"] = json!(c.regraded);
            }
        }
        // Multi-start solves (a door with a closer) say how their starts ended.
        if let Some(s) = self.report.as_ref().and_then(|r| r.starts.as_ref()) {
            v["starts"] = json!(s);
        }
        v
    }

    /// The solve's fields of `door-opt optimize --json` (all but the run's
    /// description and the CSV's): status, costs, Φ, the solver's counts,
    /// the torque scale, the heading and the peaks of the solved motion.
    pub fn optimize_json(&self, min_fmax: Option<f64>, peaks: Option<&Peaks>) -> Value {
        let report = self.report.as_ref();
        let gap = match &self.status {
            PointStatus::Unresolved { gap, .. } => gap.as_ref(),
            _ => None,
        };
        json!({
            "base": {"x": self.x, "y": self.y},
            "status": self.status.label(),
            "reason": self.status.reason(),
            "quadrature_cost": gap.map(|g| g.quadrature_cost),
            "dense_cost": gap.map(|g| g.dense_cost),
            "min_fmax": min_fmax,
            "cost": self.cost,
            "rest_cost": self.rest_cost(),
            "phi": report.map(|rep| &rep.phi),
            "iterations": report.map(|rep| rep.iterations),
            "cost_evals": report.map(|rep| rep.cost_evals),
            "grad_evals": report.map(|rep| rep.grad_evals),
            "stop": report.map(|rep| &rep.stop),
            "starts_summary": report.and_then(|rep| rep.starts.as_ref()),
            "cost_check": report.and_then(|rep| rep.check.as_ref()),
            "elbow": self.elbow,
            "clearance": self.clearance,
            "collides": match &self.status {
                PointStatus::Collides { body, obstacle, phi, depth, .. } =>
                    json!({"body": body, "obstacle": obstacle, "phi": phi, "depth": depth}),
                _ => Value::Null,
            },
            "torque": self.torque,
            "heading": self.heading,
            "heading_used": self.heading_used,
            "peak_force_norm": peaks.and_then(|p| p.force).map(|f| f.0),
            "peak_force_norm_t": peaks.and_then(|p| p.force).map(|f| f.1),
            "peak_joint_torque": peaks.and_then(|p| p.torque).map(|f| f.0),
            "peak_joint_torque_t": peaks.and_then(|p| p.torque).map(|f| f.1),
            "peak_torque": peaks.map(|p| p.joints.iter().map(|j| j.map(|j| j.0)).collect::<Vec<_>>()),
            "peak_grasp_moment": peaks.and_then(|p| p.moment).map(|m| m.0),
            "limits": self.limits,
        })
    }
}
