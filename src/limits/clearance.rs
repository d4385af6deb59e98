//! The clearance between the robot and the room over a motion (the
//! robot-has-a-body issue). For a two-link arm the pose is a function of φ
//! and the elbow branch alone, and with the door stop φ visits exactly
//! [0, φ_T], so the least clearance over any motion is a property of the
//! base: c(base, branch) = min over φ ∈ [0, φ_T] of the scene's clearance,
//! by dense candidates and a refinement between them (see [`least`]). A
//! base with c < 0 collides whatever the motion.

use std::f64::consts::PI;

use serde::Serialize;

use crate::dynamics::Base;
use crate::geometry::{Body, Contact, Obstacle, Scene};
use crate::numerics::golden_max;

/// Candidates in φ before refinement.
const CANDIDATES: usize = 1024;
/// The refinement's bracket, relative.
const TOL: f64 = 1e-12;

/// The least clearance over the door's swing, and where.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Clearance {
    /// [m]; negative: the penetration depth of the deepest overlap.
    pub value: f64,
    pub body: Body,
    pub obstacle: Obstacle,
    /// The door angle where it is least [rad].
    pub phi: f64,
    /// When a solved motion first reaches that angle [s] (None before a
    /// solve).
    pub t: Option<f64>,
}

impl Clearance {
    /// "link 1 and the door leaf, 3.2 cm apart at φ = 0.12 rad", or "…
    /// overlap by 2.0 cm …".
    pub fn describe(&self) -> String {
        let (b, o) = (self.body.name(), self.obstacle.name());
        let cm = 100.0 * self.value.abs();
        if self.value < 0.0 {
            format!(
                "{b} and {o} overlap by {cm:.2} cm at φ = {:.4} rad",
                self.phi
            )
        } else {
            format!(
                "{b} and {o} are {cm:.2} cm apart at φ = {:.4} rad",
                self.phi
            )
        }
    }
}

/// The least clearance of the two-link arm on branch `elbow` (±1, the
/// sign of θ2) over φ ∈ [0, `final_angle`]: [`least_of`] with the angles
/// where the knob is nearest or farthest from the base.
pub fn least(scene: &Scene, base: Base, elbow: f64, final_angle: f64) -> Clearance {
    let alpha = base[1].atan2(base[0]);
    let turns: Vec<f64> = [alpha, alpha + PI]
        .into_iter()
        .map(|c| c.rem_euclid(2.0 * PI))
        .filter(|c| *c > 0.0 && *c < final_angle)
        .collect();
    least_of(&|phi| scene.contact(base, phi, elbow), &turns, final_angle)
}

/// The least clearance of `contact` over φ ∈ [0, `final_angle`]: dense
/// candidates, then a golden-section refinement at each local minimum
/// among them. Away from where the arm is nearly stretched or folded,
/// every pair's distance is smooth in φ between the switches of which end
/// points are nearest, so a dip that falls between two candidates (a link
/// that turns past perpendicular to the leaf and back) is shallow, ∝ the
/// spacing squared (within 1e−9 m of a sweep 20 times denser in the
/// tests). Where the reached point is nearest or farthest from the base
/// (`turns`), the arm is most nearly folded or stretched and the elbow
/// swings fastest in φ: a sharp dip there falls between any candidates,
/// so each is one.
pub fn least_of(contact: &dyn Fn(f64) -> Contact, turns: &[f64], final_angle: f64) -> Clearance {
    let at = contact;
    let mut phis: Vec<f64> = (0..=CANDIDATES)
        .map(|k| final_angle * k as f64 / CANDIDATES as f64)
        .collect();
    phis.extend_from_slice(turns);
    phis.sort_by(f64::total_cmp);
    let values: Vec<f64> = phis.iter().map(|&p| at(p).clearance).collect();
    let mut best = (values[0], phis[0]);
    for k in 0..values.len() {
        let left = k == 0 || values[k - 1] >= values[k];
        let right = k + 1 == values.len() || values[k + 1] >= values[k];
        if !(left && right) {
            continue;
        }
        // Inside a plateau (a pair whose distance does not change with φ,
        // the base disc and the wall) there is no dip to find.
        let flat = |j: usize| j < values.len() && values[j] == values[k];
        if k > 0 && flat(k - 1) && flat(k + 1) {
            continue;
        }
        let (lo, hi) = (phis[k.saturating_sub(1)], phis[(k + 1).min(phis.len() - 1)]);
        let (phi, neg) = golden_max(&|p| -at(p).clearance, lo, hi, TOL);
        let v = (-neg).min(values[k]);
        if v < best.0 {
            best = (v, if -neg <= values[k] { phi } else { phis[k] });
        }
    }
    let c = at(best.1);
    Clearance {
        value: c.clearance,
        body: c.body,
        obstacle: c.obstacle,
        phi: best.1,
        t: None,
    }
}
