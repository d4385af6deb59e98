//! Joint ranges. The knob's path is fixed and φ only sweeps [0, φ_T], so
//! along the arc θ1(φ) and θ2(φ) (inverse kinematics on the mechanism's
//! elbow branch) are fixed functions of φ: the ranges are a property of
//! the base and the branch alone, whatever the motion.
//!
//! - θ2 depends only on the knob's distance d(φ) from the base (and the
//!   branch, which gives its sign), and
//!   d(φ)² = l3² + |b|² + 2 l3 (b_x cos φ + b_y sin φ) is extreme at the ends
//!   or where tan φ = b_y/b_x: θ2's range is in closed form.
//! - θ1 in the base frame is the world θ1 minus the base's heading h, so
//!   θ1 stays in [lo, hi] iff h ∈ [max θ1 − hi, min θ1 − lo] (+ 2πk): the
//!   heading interval, in closed form from θ1's extremes along the arc
//!   (found by sampling and golden-section refinement).

use door_params::{ArmLimits, Mechanism, Task};
use serde::Serialize;

use crate::dynamics::two_link::Planar2;
use crate::dynamics::Base;

/// The headings that keep θ1 in range: [lo, hi] (any when hi − lo ≥ 2π).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct HeadingInterval {
    pub lo: f64,
    pub hi: f64,
}

impl HeadingInterval {
    /// Every heading fits.
    pub fn any(&self) -> bool {
        self.hi - self.lo >= std::f64::consts::TAU
    }

    /// How far `h` is outside (0 inside), over all its 2π turns.
    pub fn miss(&self, h: f64) -> f64 {
        if self.any() {
            return 0.0;
        }
        let tau = std::f64::consts::TAU;
        // The turn of the interval nearest h.
        let k = ((h - 0.5 * (self.lo + self.hi)) / tau).round();
        let (lo, hi) = (self.lo + k * tau, self.hi + k * tau);
        (lo - h).max(h - hi).max(0.0)
    }

    /// The middle, in (−π, π].
    pub fn middle(&self) -> f64 {
        wrap(0.5 * (self.lo + self.hi))
    }
}

pub use crate::numerics::wrap;

/// Why a base is out of range.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct OutOfRange {
    /// 1 or 2.
    pub joint: u8,
    /// By how much the range is missed [rad].
    pub by: f64,
    pub reason: String,
}

/// The joint-range verdict at a base that reaches the whole arc.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct JointCheck {
    /// Each joint's extremes along the arc (θ1 in the world frame).
    pub extremes: Vec<[f64; 2]>,
    /// The headings that keep θ1 in range (None without a θ1 range).
    pub heading: Option<HeadingInterval>,
}

/// θ = (θ1 world, θ2) of the two-link arm `m` at φ on its elbow branch
/// (+1: θ2 ≥ 0, −1: θ2 ≤ 0).
pub fn theta_at(m: &Mechanism, base: &Base, phi: f64) -> [f64; 2] {
    planar(m).pose(base, phi)
}

/// θ2's least and largest value along the arc of the two-link arm `m`.
pub fn theta2_range(m: &Mechanism, task: &Task, base: &Base) -> [f64; 2] {
    planar(m).theta2_range(task, base)
}

/// θ1's (world, unwrapped) least and largest value along the arc of the
/// two-link arm `m`.
pub fn theta1_range(m: &Mechanism, task: &Task, base: &Base) -> [f64; 2] {
    planar(m).theta1_range(task, base)
}

fn planar(m: &Mechanism) -> Planar2 {
    Planar2 {
        lengths: [m.l1, m.l2, m.l3],
        elbow: m.elbow,
    }
}

/// Checks the joint ranges of `limits` for the two-link arm `m` at a base
/// that reaches the whole arc (see [`check_extremes`]).
pub fn check(
    m: &Mechanism,
    task: &Task,
    base: &Base,
    limits: &ArmLimits,
    heading: Option<f64>,
) -> Result<JointCheck, OutOfRange> {
    let p = planar(m);
    let ext = [p.theta1_range(task, base), p.theta2_range(task, base)];
    check_extremes(&ext, &limits.joint_min, &limits.joint_max, heading)
}

/// Checks joint ranges [`lo`, `hi`] (one per joint, ±∞ where open) from
/// each joint's extremes along the arc, joints 2 … N first, then θ1
/// through the base heading: `heading` is the base's, or None for any
/// heading that fits (then only θ1's sweep can rule the base out).
pub fn check_extremes(
    ext: &[[f64; 2]],
    lo: &[f64],
    hi: &[f64],
    heading: Option<f64>,
) -> Result<JointCheck, OutOfRange> {
    for k in 1..ext.len() {
        let t = ext[k];
        if t[0] < lo[k] || t[1] > hi[k] {
            let (by, at, bound) = if lo[k] - t[0] >= t[1] - hi[k] {
                (lo[k] - t[0], t[0], format!("below its least {} rad", lo[k]))
            } else {
                (
                    t[1] - hi[k],
                    t[1],
                    format!("above its largest {} rad", hi[k]),
                )
            };
            let j = k + 1;
            return Err(OutOfRange {
                joint: j as u8,
                by,
                reason: format!(
                    "θ{j} reaches {at:.4} rad along the knob's arc, {bound} by {by:.4} rad \
                     (θ{j} sweeps [{:.4}, {:.4}] rad here)",
                    t[0], t[1]
                ),
            });
        }
    }
    let t1 = ext[0];
    let heading_interval = (lo[0].is_finite() || hi[0].is_finite()).then(|| HeadingInterval {
        lo: t1[1] - hi[0],
        hi: t1[0] - lo[0],
    });
    if let Some(iv) = heading_interval {
        let sweep = t1[1] - t1[0];
        if iv.hi < iv.lo {
            let by = iv.lo - iv.hi;
            return Err(OutOfRange {
                joint: 1,
                by,
                reason: format!(
                    "θ1 sweeps {sweep:.4} rad along the knob's arc, more than its range of \
                     {:.4} rad by {by:.4} rad: no base heading fits",
                    hi[0] - lo[0]
                ),
            });
        }
        if let Some(h) = heading {
            let by = iv.miss(h);
            if by > 0.0 {
                return Err(OutOfRange {
                    joint: 1,
                    by,
                    reason: format!(
                        "θ1 needs a base heading in [{:.4}, {:.4}] rad (+ 2πk); the heading \
                         {h} rad misses it by {by:.4} rad",
                        iv.lo, iv.hi
                    ),
                });
            }
        }
    }
    Ok(JointCheck {
        extremes: ext.to_vec(),
        heading: heading_interval,
    })
}
