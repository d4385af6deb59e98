//! Limits of the base alone. Where the arm's pose is a function of φ (two
//! links with a hinge grasp) and φ visits exactly [0, φ_T], the reach, the
//! joint ranges and the clearance hold for every motion or for none, so
//! they are checked before any solve, each a [`BaseCheck`] run in the
//! order registered: what they learn goes into [`BaseFacts`] for the solve
//! and the report, and the first that fails rules the base out with its
//! [`Rejection`].

use door_params::Task;

use crate::dynamics::arm::ArmModel;
use crate::dynamics::reach::{Limit, Reach, Reachability};
use crate::dynamics::Base;
use crate::geometry::Scene;

use super::clearance::{self, Clearance};
use super::joints::{self, HeadingInterval, OutOfRange};

/// What the checks learned about one base on one elbow branch.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct BaseFacts {
    /// The reach verdict (never `Unreachable`: that is a rejection).
    pub reach: Option<Reach>,
    /// With a θ1 range: the headings that keep it, and the one used.
    pub heading: Option<HeadingInterval>,
    pub heading_used: Option<f64>,
    /// With geometry: the least clearance over the swing.
    pub clearance: Option<Clearance>,
}

/// Why a base is ruled out before any solve.
#[derive(Clone, Debug, PartialEq)]
pub enum Rejection {
    Unreachable {
        reason: String,
    },
    OutOfRange(OutOfRange),
    /// The robot meets the door or the wall whatever the motion.
    Collides {
        reason: String,
        clearance: Clearance,
    },
}

/// What the checks of a base need of the arm: its pose along the arc,
/// object-safe, so that the checks are written once for every arm.
pub trait ArmPose: Sync {
    /// Joint count N.
    fn joints(&self) -> usize;
    /// The elbow branch (the sign of θ2).
    fn elbow(&self) -> f64;
    /// Joints 1…N at φ (joint 1 is the base) into `out[..N]`.
    fn chain(&self, phi: f64, base: &Base, out: &mut [[f64; 2]]);
    /// The last link's length [m].
    fn last_link(&self) -> f64;
    /// Each joint's least and largest angle along the arc (θ1 world).
    fn extremes(&self, task: &Task, base: &Base) -> Vec<[f64; 2]>;
    /// The angles in (0, φ_T) where the reached point is nearest or
    /// farthest from the base: where the arm is most nearly folded or
    /// stretched.
    fn turns(&self, task: &Task, base: &Base) -> Vec<f64>;
}

/// [`ArmPose`] of any [`ArmModel`].
pub struct PoseOf<'a, D, const N: usize>(pub &'a D);

impl<D: ArmModel<N>, const N: usize> ArmPose for PoseOf<'_, D, N> {
    fn joints(&self) -> usize {
        N
    }
    fn elbow(&self) -> f64 {
        self.0.elbow()
    }
    fn chain(&self, phi: f64, base: &Base, out: &mut [[f64; 2]]) {
        out[..N].copy_from_slice(&self.0.joint_points(phi, base));
    }
    fn last_link(&self) -> f64 {
        self.0.link_lengths()[N - 1]
    }
    fn extremes(&self, task: &Task, base: &Base) -> Vec<[f64; 2]> {
        self.0.joint_extremes(task, base).to_vec()
    }
    fn turns(&self, task: &Task, base: &Base) -> Vec<f64> {
        self.0.reach(task).turns(base)
    }
}

/// A limit of the base alone, checked before any solve.
pub trait BaseCheck: Send + Sync {
    /// Checks `base` with `arm` (on its elbow branch), adding what it
    /// learns to `facts`.
    fn check(&self, base: Base, arm: &dyn ArmPose, facts: &mut BaseFacts) -> Result<(), Rejection>;
}

/// The knob's whole arc within the arm's annulus.
pub struct ReachCheck(pub Reachability);

impl BaseCheck for ReachCheck {
    fn check(
        &self,
        base: Base,
        _arm: &dyn ArmPose,
        facts: &mut BaseFacts,
    ) -> Result<(), Rejection> {
        if !(base[0].is_finite() && base[1].is_finite()) {
            let reason = "the base coordinates are not finite".to_owned();
            return Err(Rejection::Unreachable { reason });
        }
        match self.0.check(&base) {
            Reach::Unreachable { excess, limit } => {
                let what = match limit {
                    Limit::Stretched => "farther than l1 + l2",
                    Limit::Folded => "nearer than |l1 − l2|",
                };
                let reason =
                    format!("part of the knob's arc is {what} from the base (by {excess:.3e} m)");
                Err(Rejection::Unreachable { reason })
            }
            r => {
                facts.reach = Some(r);
                Ok(())
            }
        }
    }
}

/// The joint ranges along the arc, and the base headings that keep θ1 in
/// range (any, or the given one).
pub struct JointRanges {
    pub task: Task,
    /// Each joint's least and largest angle [rad] (±∞ where open).
    pub joint_min: Vec<f64>,
    pub joint_max: Vec<f64>,
    /// The base's heading [rad], or None for any heading that fits (its
    /// interval's middle reported).
    pub heading: Option<f64>,
}

impl BaseCheck for JointRanges {
    fn check(&self, base: Base, arm: &dyn ArmPose, facts: &mut BaseFacts) -> Result<(), Rejection> {
        let ext = arm.extremes(&self.task, &base);
        let c = joints::check_extremes(&ext, &self.joint_min, &self.joint_max, self.heading)
            .map_err(Rejection::OutOfRange)?;
        facts.heading = c.heading;
        facts.heading_used = c
            .heading
            .map(|iv| self.heading.unwrap_or_else(|| iv.middle()));
        Ok(())
    }
}

/// The robot clear of the door leaf and the wall over the whole swing.
pub struct ClearanceCheck {
    pub scene: Scene,
    pub task: Task,
}

impl BaseCheck for ClearanceCheck {
    fn check(&self, base: Base, arm: &dyn ArmPose, facts: &mut BaseFacts) -> Result<(), Rejection> {
        let n = arm.joints();
        let last = arm.last_link();
        let contact = |phi: f64| {
            let mut joints = [[0.0; 2]; 3];
            arm.chain(phi, &base, &mut joints);
            let (bodies, k) = self
                .scene
                .bodies_of_chain(&joints[..n], self.scene.knob(phi), last);
            self.scene.contact_of(&bodies[..k], phi)
        };
        let turns = arm.turns(&self.task, &base);
        let c = clearance::least_of(&contact, &turns, self.task.final_angle);
        facts.clearance = Some(c);
        if c.value < 0.0 {
            let reason = format!("the robot collides whatever the motion: {}", c.describe());
            return Err(Rejection::Collides {
                reason,
                clearance: c,
            });
        }
        Ok(())
    }
}
