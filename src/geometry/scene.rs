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
        let k = self.knob(phi);
        let r = [k[0] - base[0], k[1] - base[1]];
        let d = (r[0] * r[0] + r[1] * r[1]).sqrt().max(1e-300);
        let (l1, l2) = (self.l1, self.l2);
        let along = ((l1 * l1 - l2 * l2 + d * d) / (2.0 * d)).clamp(-l1, l1);
        let across = (l1 * l1 - along * along).max(0.0).sqrt();
        let (u, n) = ([r[0] / d, r[1] / d], [r[1] / d, -r[0] / d]);
        [
            base[0] + along * u[0] + elbow * across * n[0],
            base[1] + along * u[1] + elbow * across * n[1],
        ]
    }

    /// The robot's bodies at φ: the base disc, link 1, and link 2 up to
    /// `hand_length` short of the knob.
    pub fn bodies(&self, base: [f64; 2], phi: f64, elbow: f64) -> [(Body, Capsule); 3] {
        let g = &self.geometry;
        let e = self.elbow_point(base, phi, elbow);
        let k = self.knob(phi);
        // Link 2 from the elbow towards the knob, stopping hand_length short.
        let keep = ((self.l2 - g.hand_length) / self.l2).clamp(0.0, 1.0);
        let wrist = [e[0] + keep * (k[0] - e[0]), e[1] + keep * (k[1] - e[1])];
        [
            (
                Body::Base,
                Capsule {
                    axis: Segment::new(base, base),
                    radius: g.base_radius,
                },
            ),
            (
                Body::Link1,
                Capsule {
                    axis: Segment::new(base, e),
                    radius: g.link_radius,
                },
            ),
            (
                Body::Link2,
                Capsule {
                    axis: Segment::new(e, wrist),
                    radius: g.link_radius,
                },
            ),
        ]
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

    /// The bodies of a three-link arm whose joints 1–3 and hand are at
    /// `joints`: the base disc, links 1 and 2 whole, and link 3 up to
    /// `hand_length` short of the hand.
    pub fn bodies_of_three(&self, joints: [Point; 4]) -> [(Body, Capsule); 4] {
        let g = &self.geometry;
        let [base, elbow, wrist, hand] = joints;
        let length = (hand[0] - wrist[0]).hypot(hand[1] - wrist[1]).max(1e-300);
        let keep = ((length - g.hand_length) / length).clamp(0.0, 1.0);
        let tip = [
            wrist[0] + keep * (hand[0] - wrist[0]),
            wrist[1] + keep * (hand[1] - wrist[1]),
        ];
        let link = |a: Point, b: Point| Capsule {
            axis: Segment::new(a, b),
            radius: g.link_radius,
        };
        [
            (
                Body::Base,
                Capsule {
                    axis: Segment::new(base, base),
                    radius: g.base_radius,
                },
            ),
            (Body::Link1, link(base, elbow)),
            (Body::Link2, link(elbow, wrist)),
            (Body::Link3, link(wrist, tip)),
        ]
    }

    /// The nearest body–obstacle pair at φ.
    pub fn contact(&self, base: [f64; 2], phi: f64, elbow: f64) -> Contact {
        self.contact_of(&self.bodies(base, phi, elbow), phi)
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
