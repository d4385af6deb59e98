//! The robot and the room at one door angle, top view (docs/model.md,
//! "The robot's body"): the base a disc about joint 1, link 1 a capsule from joint
//! 1 to the elbow, link 2 a capsule from the elbow to `hand_length` short
//! of the knob (the hand is exempt), the door leaf a capsule from the
//! hinge to its free edge, and the wall the line y = 0 outside the doorway
//! (x ≤ −width and x ≥ 0). The clearance is the least signed distance,
//! less the radii, between a body and an obstacle.

use door_params::{Geometry, Mechanism};
use serde::Serialize;

use super::segment::{Point, Segment};
use crate::dynamics::two_link::Planar2;

/// How far the wall's rays reach [m]: beyond any base a grid can hold.
const WALL_REACH: f64 = 1e3;

/// A part of the robot.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Body {
    Base,
    Link1,
    /// Link 2 without its hand (with it, of a three-link arm).
    Link2,
    /// Link 3 of a three-link arm, without its hand.
    Link3,
}

/// A part of the room.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Obstacle {
    /// The door leaf, hinge to free edge.
    Leaf,
    /// The wall beyond the hinge, x ≥ 0.
    WallHingeSide,
    /// The wall beyond the leaf's free edge, x ≤ −width.
    WallFarSide,
}

impl Body {
    pub fn name(&self) -> &'static str {
        match self {
            Body::Base => "the base",
            Body::Link1 => "link 1",
            Body::Link2 => "link 2",
            Body::Link3 => "link 3",
        }
    }
}

impl Obstacle {
    pub fn name(&self) -> &'static str {
        match self {
            Obstacle::Leaf => "the door leaf",
            Obstacle::WallHingeSide => "the wall on the hinge side",
            Obstacle::WallFarSide => "the wall beyond the door's free edge",
        }
    }
}

/// The nearest pair at one instant: clearance [m], negative where they
/// overlap (by the penetration depth).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Contact {
    pub clearance: f64,
    pub body: Body,
    pub obstacle: Obstacle,
}

/// A capsule: a segment and its radius.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Capsule {
    pub axis: Segment,
    pub radius: f64,
}

impl Capsule {
    /// Signed distance to `o`, less both radii.
    pub fn clearance(&self, o: &Capsule) -> f64 {
        self.axis.signed_distance(&o.axis) - self.radius - o.radius
    }
}

/// The shapes of one robot and room.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Scene {
    pub l1: f64,
    pub l2: f64,
    pub l3: f64,
    pub geometry: Geometry,
}

impl Scene {
    pub fn new(m: &Mechanism, geometry: &Geometry) -> Self {
        Scene {
            l1: m.l1,
            l2: m.l2,
            l3: m.l3,
            geometry: *geometry,
        }
    }

    /// The knob at φ (5).
    pub fn knob(&self, phi: f64) -> Point {
        [-self.l3 * phi.cos(), -self.l3 * phi.sin()]
    }

    /// Joint 2 with the hand on the knob at φ, on the branch of sign
    /// `elbow` of θ2 (+1: θ2 ≥ 0, the elbow to the right of the line from
    /// the base to the knob); the nearest pose where the knob is out of
    /// reach.
    pub fn elbow_point(&self, base: [f64; 2], phi: f64, elbow: f64) -> Point {
        Planar2 {
            lengths: [self.l1, self.l2, self.l3],
            elbow,
        }
        .elbow_point(&base, phi)
    }

    /// The room at φ: the leaf, and the wall where it is on (a fixed
    /// array and its length: this runs at every candidate of a clearance).
    pub fn obstacles(&self, phi: f64) -> ([(Obstacle, Capsule); 3], usize) {
        let g = &self.geometry;
        let w = g.door_width;
        let (s, c) = phi.sin_cos();
        let ray = |a: Point, b: Point| Capsule {
            axis: Segment::new(a, b),
            radius: 0.0,
        };
        let all = [
            (
                Obstacle::Leaf,
                Capsule {
                    axis: Segment::new([0.0, 0.0], [-w * c, -w * s]),
                    radius: 0.5 * g.door_thickness,
                },
            ),
            (Obstacle::WallHingeSide, ray([0.0, 0.0], [WALL_REACH, 0.0])),
            (Obstacle::WallFarSide, ray([-w, 0.0], [-WALL_REACH, 0.0])),
        ];
        (all, if g.wall { 3 } else { 1 })
    }

    /// The bodies of an arm of up to three links whose joints are at
    /// `joints` (joint 1 the base) with the hand at `hand`: the base disc,
    /// every link whole but the last, and the last, of length `last`, up
    /// to `hand_length` short of the hand. The array and how many count.
    pub fn bodies_of_chain(
        &self,
        joints: &[Point],
        hand: Point,
        last: f64,
    ) -> ([(Body, Capsule); 4], usize) {
        const LINKS: [Body; 3] = [Body::Link1, Body::Link2, Body::Link3];
        assert!(
            (1..=LINKS.len()).contains(&joints.len()),
            "one to three links"
        );
        let g = &self.geometry;
        let base = joints[0];
        let wrist = joints[joints.len() - 1];
        // The last link from its joint towards the hand, stopping hand_length short.
        let keep = ((last - g.hand_length) / last).clamp(0.0, 1.0);
        let tip = [
            wrist[0] + keep * (hand[0] - wrist[0]),
            wrist[1] + keep * (hand[1] - wrist[1]),
        ];
        let link = |a: Point, b: Point| Capsule {
            axis: Segment::new(a, b),
            radius: g.link_radius,
        };
        let disc = Capsule {
            axis: Segment::new(base, base),
            radius: g.base_radius,
        };
        let mut out = [(Body::Base, disc); 4];
        for k in 0..joints.len() {
            let to = if k + 1 < joints.len() {
                joints[k + 1]
            } else {
                tip
            };
            out[k + 1] = (LINKS[k], link(joints[k], to));
        }
        (out, joints.len() + 1)
    }

    /// The nearest body–obstacle pair at φ of the two-link arm: the base disc, link 1, and link 2 up to
    /// `hand_length` short of the knob.
    pub fn contact(&self, base: [f64; 2], phi: f64, elbow: f64) -> Contact {
        let e = self.elbow_point(base, phi, elbow);
        let (bodies, n) = self.bodies_of_chain(&[base, e], self.knob(phi), self.l2);
        self.contact_of(&bodies[..n], phi)
    }

    /// The nearest pair of `bodies` and the room at φ.
    pub fn contact_of(&self, bodies: &[(Body, Capsule)], phi: f64) -> Contact {
        let mut best = Contact {
            clearance: f64::INFINITY,
            body: Body::Base,
            obstacle: Obstacle::Leaf,
        };
        let (room, n) = self.obstacles(phi);
        for (obstacle, o) in &room[..n] {
            for (body, b) in bodies {
                let c = b.clearance(o);
                if c < best.clearance {
                    best = Contact {
                        clearance: c,
                        body: *body,
                        obstacle: *obstacle,
                    };
                }
            }
        }
        best
    }
}
