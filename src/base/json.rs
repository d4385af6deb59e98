//! One base's result as the CLI's grid JSON point (shared by every front
//! end, so they cannot drift apart).

use serde_json::{json, Value};

use super::{BaseResult, PointStatus};

impl BaseResult {
    /// `{"x", "y", "cost", "status", "reason", "rest_cost", …}`: the torque
    /// scale and peak, the heading interval and the starts where they exist.
    pub fn point_json(&self) -> Value {
        let rest_cost = match &self.status {
            PointStatus::Singular { rest_cost, .. } => *rest_cost,
            _ => None,
        };
        let mut v = json!({"x": self.x, "y": self.y, "cost": self.cost,
               "status": self.status.label(), "reason": self.status.reason(),
               "rest_cost": rest_cost});
        if let Some(t) = &self.torque {
            v["torque_scale"] = json!(t.scale);
            v["torque_peak"] = json!(t.peak);
        }
        if let Some(h) = &self.heading {
            v["heading"] = json!([h.lo, h.hi]);
            v["heading_used"] = json!(self.heading_used);
        }
        // Multi-start solves (a door with a closer) say how their starts ended.
        if let Some(s) = self.report.as_ref().and_then(|r| r.starts.as_ref()) {
            v["starts"] = json!(s);
        }
        v
    }
}
