//! Limits of the base alone. Where the arm's pose is a function of φ (two
//! links with a hinge grasp) and φ visits exactly [0, φ_T], the reach, the
//! joint ranges and the clearance hold for every motion or for none, so
//! they are checked before any solve, each a [`BaseCheck`] run in the
//! order registered: what they learn goes into [`BaseFacts`] for the solve
//! and the report, and the first that fails rules the base out with its
//! [`Rejection`].

use door_params::{ArmLimits, Mechanism, Task};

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

/// A limit of the base alone, checked before any solve.
pub trait BaseCheck: Send + Sync {
    /// Checks `base` with the arm on the elbow branch of sign `elbow`,
    /// adding what it learns to `facts`.
    fn check(&self, base: Base, elbow: f64, facts: &mut BaseFacts) -> Result<(), Rejection>;
}

/// The knob's whole arc within the arm's annulus.
pub struct ReachCheck(pub Reachability);

impl BaseCheck for ReachCheck {
    fn check(&self, base: Base, _elbow: f64, facts: &mut BaseFacts) -> Result<(), Rejection> {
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
    pub mech: Mechanism,
    pub task: Task,
    pub arm: ArmLimits,
    /// Any heading that fits, its interval's middle reported.
    pub heading_any: bool,
}

impl BaseCheck for JointRanges {
    fn check(&self, base: Base, elbow: f64, facts: &mut BaseFacts) -> Result<(), Rejection> {
        let arm = &self.arm;
        let fixed = (!self.heading_any).then_some(arm.base_heading);
        let mech = Mechanism { elbow, ..self.mech };
        let c =
            joints::check(&mech, &self.task, &base, arm, fixed).map_err(Rejection::OutOfRange)?;
        facts.heading = c.heading;
        facts.heading_used = c.heading.map(|iv| {
            if self.heading_any {
                iv.middle()
            } else {
                arm.base_heading
            }
        });
        Ok(())
    }
}

/// The robot clear of the door leaf and the wall over the whole swing.
pub struct ClearanceCheck {
    pub scene: Scene,
    pub final_angle: f64,
}

impl BaseCheck for ClearanceCheck {
    fn check(&self, base: Base, elbow: f64, facts: &mut BaseFacts) -> Result<(), Rejection> {
        let c = clearance::least(&self.scene, base, elbow, self.final_angle);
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
