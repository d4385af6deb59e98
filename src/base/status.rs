//! Per-base-location outcome: `ok | unreachable | out_of_range | collides |
//! singular | infeasible | unresolved | failed`, each with a reason. Costs travel as
//! `Option<f64>` beside the status, never as NaN or infinity.

use std::fmt;

use crate::geometry::{Body, Obstacle};

/// What happened at one base location.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
#[serde(rename_all = "snake_case", tag = "status")]
pub enum PointStatus {
    /// Solved; the cost is the optimum over the motion.
    Ok,
    /// Part of the knob's arc is out of the arm's reach.
    Unreachable { reason: String },
    /// The arm is stretched or folded at some instant. Never a candidate
    /// for the best point: a naive evaluation misses the impulse there.
    /// `rest_cost` is the optimum with rest (φ̈ = φ⃛ = 0) enforced at the
    /// singular end(s), where that is possible — information only.
    Singular {
        reason: String,
        rest_cost: Option<f64>,
    },
    /// A joint leaves its range along the knob's arc (whatever the
    /// motion): `joint` 1 or 2, missed by `by` [rad].
    OutOfRange { reason: String, joint: u8, by: f64 },
    /// The robot meets the door leaf or the wall whatever the motion (with
    /// geometry): the pair, the door angle where they overlap most and by
    /// how much [m].
    Collides {
        reason: String,
        body: Body,
        obstacle: Obstacle,
        phi: f64,
        depth: f64,
    },
    /// No motion of the spline family meets the limits. Under ‖F‖ ≤ F_max
    /// (Sec. VII) the door alone needs more: `min_fmax` [N] is the smallest
    /// limit that would do (the same at every reachable base). Under the
    /// torque limits `torque_scale` is the smallest uniform scale s of
    /// them that some motion meets (s > 1).
    Infeasible {
        reason: String,
        #[serde(skip_serializing_if = "Option::is_none")]
        min_fmax: Option<f64>,
        #[serde(skip_serializing_if = "Option::is_none")]
        torque_scale: Option<f64>,
    },
    /// No J can be given, though the base is usable: either not attempted
    /// (`gap` None: resolving the motion would need more quadrature nodes
    /// than the cap, the knob passing very near the arm's reach limit
    /// mid-motion), or solved but the quadrature's J and the dense integral
    /// of the same motion still differ after grading (`gap` has both).
    /// Never a candidate for the best point.
    Unresolved {
        reason: String,
        #[serde(flatten, skip_serializing_if = "Option::is_none")]
        gap: Option<CostGap>,
    },
    /// The solver did not converge (iteration limit, line-search failure...),
    /// or the result failed its checks.
    Failed { reason: String },
}

/// A J that its motion does not have: the quadrature's value and the
/// dense integral of the same motion's τ² [N²m²s].
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct CostGap {
    pub quadrature_cost: f64,
    pub dense_cost: f64,
}

impl PointStatus {
    /// Every label, in the order reports list them.
    pub const LABELS: [&'static str; 8] = [
        "ok",
        "unreachable",
        "out_of_range",
        "collides",
        "singular",
        "infeasible",
        "unresolved",
        "failed",
    ];

    /// "ok", "unreachable", "out_of_range", "collides", "singular",
    /// "infeasible", "unresolved" or "failed".
    pub fn label(&self) -> &'static str {
        match self {
            PointStatus::Ok => "ok",
            PointStatus::Unreachable { .. } => "unreachable",
            PointStatus::OutOfRange { .. } => "out_of_range",
            PointStatus::Collides { .. } => "collides",
            PointStatus::Singular { .. } => "singular",
            PointStatus::Infeasible { .. } => "infeasible",
            PointStatus::Unresolved { .. } => "unresolved",
            PointStatus::Failed { .. } => "failed",
        }
    }

    /// The reason, for every status but `ok`.
    pub fn reason(&self) -> Option<&str> {
        match self {
            PointStatus::Ok => None,
            PointStatus::Unreachable { reason }
            | PointStatus::OutOfRange { reason, .. }
            | PointStatus::Collides { reason, .. }
            | PointStatus::Singular { reason, .. }
            | PointStatus::Infeasible { reason, .. }
            | PointStatus::Unresolved { reason, .. }
            | PointStatus::Failed { reason } => Some(reason),
        }
    }

    /// Adds `extra` to the reason (nothing for `ok`).
    pub fn append_reason(&mut self, extra: &str) {
        match self {
            PointStatus::Ok => {}
            PointStatus::Unreachable { reason }
            | PointStatus::OutOfRange { reason, .. }
            | PointStatus::Collides { reason, .. }
            | PointStatus::Singular { reason, .. }
            | PointStatus::Infeasible { reason, .. }
            | PointStatus::Unresolved { reason, .. }
            | PointStatus::Failed { reason } => reason.push_str(extra),
        }
    }

    pub fn is_ok(&self) -> bool {
        matches!(self, PointStatus::Ok)
    }
}

impl fmt::Display for PointStatus {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.reason() {
            None => f.write_str(self.label()),
            Some(r) => write!(f, "{}: {r}", self.label()),
        }
    }
}
