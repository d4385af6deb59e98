//! What a run ran with, as the JSON fields every `door-opt` output starts
//! from (and the Python package's `to_dict()`): params, evaluator, spline,
//! limits, door model.

use door_params::{Geometry, Mechanism, Source};
use serde_json::{json, Value};

use super::Options;

impl Options {
    /// `version`, `params`, `params_sha256`, `params_resolved`,
    /// `evaluator`, `spline`, `segments`, `fmax`, `door`, `door_stop`,
    /// `starts`, `arm`, `elbow` and `geometry`.
    pub fn run_json(&self, source: &Source, evaluator: &str) -> Value {
        json!({
            "version": env!("CARGO_PKG_VERSION"),
            "params": source.origin,
            "params_sha256": source.sha256,
            door_params::RESOLVED_KEY: self.resolved_table(source),
            "evaluator": evaluator,
            "spline": self.kind.name(),
            "segments": source.file.task.segments,
            "fmax": self.fmax,
            "door": door_json(&source.file.mechanism),
            "door_stop": self.door_stop,
            "starts": self.starts,
            "arm": arm_json(self),
            "elbow": self.elbow,
            "geometry": self.geometry.map(|g| geometry_json(&g)),
        })
    }

    /// The params table as the run used it: the file with --set and --vary
    /// over it, and the command line's arm limits and heading in place of
    /// the file's, so that `door-opt --params` on the JSON re-runs it.
    pub fn resolved_table(&self, source: &Source) -> Value {
        let mut file = source.file.clone();
        file.limits = self.arm.clone();
        serde_json::to_value(file.to_table()).unwrap_or(Value::Null)
    }
}

/// The solid shapes as JSON [m].
fn geometry_json(g: &Geometry) -> Value {
    json!({
        "base_radius": g.base_radius,
        "link_radius": g.link_radius,
        "hand_length": g.hand_length,
        "door_width": g.door_width,
        "door_thickness": g.door_thickness,
        "wall": g.wall,
    })
}

/// Adds the fields of `extra` (an object) to `v` (an object).
pub fn merge_json(v: &mut Value, extra: Value) {
    if let (Some(a), Value::Object(b)) = (v.as_object_mut(), extra) {
        a.extend(b);
    }
}

/// The arm's limits as JSON (null where unlimited).
fn arm_json(o: &Options) -> Value {
    let a = &o.arm;
    let fin = |v: f64| v.is_finite().then_some(v);
    json!({
        "torque_max": a.torque_max,
        "joint_min": a.joint_min.iter().map(|v| fin(*v)).collect::<Vec<_>>(),
        "joint_max": a.joint_max.iter().map(|v| fin(*v)).collect::<Vec<_>>(),
        "base_heading": (!o.heading_any).then_some(a.base_heading),
        "heading_any": o.heading_any,
        // Without joint ranges J does not depend on the heading.
        "heading_matters": a.has_joint_ranges(),
    })
}

/// The door model as JSON: free, or its closer and friction numbers.
fn door_json(m: &Mechanism) -> Value {
    json!({
        "model": m.door_model(),
        "free": m.door_is_free(),
        "closer": {"preload": m.closer_preload, "stiffness": m.closer_stiffness,
                   "damping": m.closer_damping},
        "friction": {"viscous": m.friction_viscous, "coulomb": m.friction_coulomb,
                     "smoothing": m.friction_smoothing},
        "hinge_inertia": m.hinge_inertia(),
    })
}
