//! Plain, serialisable data behind every figure, so `door-opt plot` can
//! redraw from JSON alone without recomputing anything.

use serde::{Deserialize, Serialize};

/// What happened at one grid cell of a cost map.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum CellStatus {
    /// The optimiser converged; the cell has a cost.
    Ok,
    /// Some point of the knob's arc is out of the arm's reach.
    Unreachable,
    /// The arm is stretched or folded at t = 0 or t = T.
    Singular,
    /// The optimiser did not return a usable cost.
    Failed,
    /// Declined without solving: the knob passes so near the arm's reach
    /// limit mid-motion that the motion would need more quadrature nodes
    /// than the cap allows.
    Unresolved,
    /// No motion satisfies the constraints (e.g. the joint-force limit).
    Infeasible,
    /// A joint leaves its range along the knob's arc.
    #[serde(rename = "out_of_range")]
    OutOfRange,
    /// The robot meets the door or the wall whatever the motion.
    Collides,
}

impl CellStatus {
    /// The cell of a point status label (`PointStatus::label`); a label it
    /// does not know counts as failed, which a map shows as a problem
    /// rather than a cost.
    pub fn from_label(label: &str) -> CellStatus {
        match label {
            "ok" => CellStatus::Ok,
            "unreachable" => CellStatus::Unreachable,
            "singular" => CellStatus::Singular,
            "infeasible" => CellStatus::Infeasible,
            "unresolved" => CellStatus::Unresolved,
            "out_of_range" => CellStatus::OutOfRange,
            "collides" => CellStatus::Collides,
            _ => CellStatus::Failed,
        }
    }
}

/// Optimal cost over a rectangular grid of base locations (Fig. 2, Fig. 3).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CostMap {
    pub title: String,
    /// Grid abscissae x_b [m], increasing.
    pub x: Vec<f64>,
    /// Grid ordinates y_b [m], increasing.
    pub y: Vec<f64>,
    /// `cost[iy][ix]` at (x[ix], y[iy]); `None` where the status is not ok.
    pub cost: Vec<Vec<Option<f64>>>,
    /// `status[iy][ix]`, same shape as `cost`.
    pub status: Vec<Vec<CellStatus>>,
    /// Best base location found, drawn and labelled "optimum".
    pub optimum: [f64; 2],
    /// The singular location S, drawn and labelled "S" when given.
    pub singular_location: Option<[f64; 2]>,
    /// Symbol of the cost in the colour-bar label, e.g. "J".
    pub cost_label: String,
    /// Unit of the cost, e.g. "N²·m²·s".
    pub unit: String,
    /// The door, drawn over the map when given (hinge at the origin).
    /// Figure files written before it existed load without it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub door: Option<Door>,
    /// A level drawn bold and named in the legend (e.g. s = 1, where the
    /// torque limits are just met).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub boundary: Option<Boundary>,
    /// The optimum's name on the map; "optimum" when absent.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub optimum_label: Option<String>,
    /// A second base marked beside the optimum (e.g. the optimum without
    /// the robot's body), and its name.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub other: Option<([f64; 2], String)>,
}

/// A bold level of a cost map.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Boundary {
    pub value: f64,
    pub label: String,
}

/// The door as drawn on a cost map: hinge at the origin, the door along
/// −x at φ = 0, the knob at (−l3 cos φ, −l3 sin φ) for φ ∈ [0, φ_T].
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Door {
    /// Hinge to knob, l3 [m].
    pub length: f64,
    /// Final door angle φ_T [rad].
    pub final_angle: f64,
    /// With geometry: the leaf's width [m], whose swept sector is drawn.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub width: Option<f64>,
    /// With geometry: the wall in the plane of the closed door.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub wall: bool,
    /// With geometry: the robot's footprint radius [m], drawn at the
    /// optimum.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub footprint: Option<f64>,
}

/// One curve of a time history.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Series {
    /// Legend entry, e.g. "τ1" or "‖F‖ without limit".
    pub name: String,
    /// Quantity on the y axis, e.g. "τ". Series with equal `axis` and
    /// `unit` share a panel; different ones are stacked in panels.
    pub axis: String,
    pub unit: String,
    pub values: Vec<f64>,
    /// Own sample times, when they differ from the history's `t`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub t: Option<Vec<f64>>,
    /// The case the series belongs to, e.g. "without limit". When series
    /// carry cases, a case keeps one colour in every panel and the figure
    /// has one legend of the cases instead of one per panel.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub case: Option<String>,
}

/// A dashed horizontal reference line, e.g. Fₘₐₓ.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct HLine {
    pub label: String,
    pub value: f64,
    /// Panel it belongs to (a series' `axis`); the first panel if none matches.
    pub axis: String,
}

/// Quantities against time t [s] (Fig. 4, 5, 8, 9).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TimeHistory {
    pub title: String,
    /// Sample times [s] shared by every series without its own `t`.
    pub t: Vec<f64>,
    pub series: Vec<Series>,
    #[serde(default)]
    pub hlines: Vec<HLine>,
    /// The horizontal axis' name, when it is not "t [s]" (e.g. a sweep).
    #[serde(default)]
    pub x_label: Option<String>,
    /// Mark every sample (few samples, e.g. a sweep).
    #[serde(default)]
    pub markers: bool,
    /// Axes whose values lie on a grid (a sweep's best base): their samples
    /// are drawn as rings, not joined, which would read as a smooth drift,
    /// each case's ring larger than the last, so that equal values of
    /// several cases all show.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub points_only: Vec<String>,
    /// Cases that are a reference, not a result (a sweep's S): drawn as a
    /// dashed line through their samples and named at its end, not marked.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub dashed: Vec<String>,
}

/// The mechanism's pose at one instant.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Frame {
    /// Time [s].
    pub t: f64,
    /// Joint angles [θ1, θ2] [rad], θ1 from +x, θ2 relative to link 1.
    pub theta: [f64; 2],
    /// θ3 relative to link 2, for a three-link arm ([`Mechanism::link3`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub theta3: Option<f64>,
    /// Door angle φ [rad]; the knob is at (−l3 cos φ, −l3 sin φ).
    pub phi: f64,
}

/// Arm and door drawn to scale (Fig. 6 and the motion strip).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Mechanism {
    pub title: String,
    /// Link lengths [l1, l2, l3] [m]; l3 is hinge to knob.
    pub lengths: [f64; 3],
    /// A third link's length [m] (a three-link arm: link 2 ends at the
    /// wrist, link 3 at the hand).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub link3: Option<f64>,
    /// Robot base (Joint 1) [m]; the door hinge (Joint 4) is the origin.
    pub base: [f64; 2],
    /// Label of the base, e.g. "S" or "optimum".
    pub base_label: String,
    /// Poses in time order; the end-pose figure uses the first and last.
    pub frames: Vec<Frame>,
    /// The robot's and the room's solid shapes, drawn to scale when given.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub body: Option<BodyShapes>,
}

/// The solid shapes of a pose figure [m] (params `Geometry`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct BodyShapes {
    pub base_radius: f64,
    pub link_radius: f64,
    pub hand_length: f64,
    pub door_width: f64,
    pub door_thickness: f64,
    pub wall: bool,
}

/// Everything `draw_all` draws, each entry under its file stem.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct FigureSet {
    pub maps: Vec<(String, CostMap)>,
    pub histories: Vec<(String, TimeHistory)>,
    /// Drawn as the end poses at t = 0 and t = T (Fig. 6).
    pub mechanisms: Vec<(String, Mechanism)>,
    /// Drawn as a strip of frames, plus `<stem>_anim.svg`, an animated SVG.
    #[serde(default)]
    pub motions: Vec<(String, Mechanism)>,
}
