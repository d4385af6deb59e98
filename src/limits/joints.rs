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

use crate::dynamics::Base;

/// Samples of θ1 along the arc before refinement.
const SAMPLES: usize = 512;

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

/// An angle in (−π, π].
pub fn wrap(a: f64) -> f64 {
    let tau = std::f64::consts::TAU;
    let r = a - tau * (a / tau).round();
    if r <= -std::f64::consts::PI {
        r + tau
    } else {
        r
    }
}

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
    /// θ1's and θ2's extremes along the arc (θ1 in the world frame).
    pub theta1: [f64; 2],
    pub theta2: [f64; 2],
    /// The headings that keep θ1 in range (None without a θ1 range).
    pub heading: Option<HeadingInterval>,
}

/// θ = (θ1 world, θ2) at φ on the elbow branch `m.elbow` (+1: θ2 ≥ 0,
/// −1: θ2 ≤ 0).
pub fn theta_at(m: &Mechanism, base: &Base, phi: f64) -> [f64; 2] {
    let (l1, l2, l3) = (m.l1, m.l2, m.l3);
    let r = [-l3 * phi.cos() - base[0], -l3 * phi.sin() - base[1]];
    let d2 = r[0] * r[0] + r[1] * r[1];
    let c2 = ((d2 - l1 * l1 - l2 * l2) / (2.0 * l1 * l2)).clamp(-1.0, 1.0);
    let t2 = m.elbow * c2.acos();
    let t1 = r[1].atan2(r[0]) - (l2 * t2.sin()).atan2(l1 + l2 * c2);
    [t1, t2]
}

/// θ2's least and largest value along the arc, in closed form (a
/// monotone function of d(φ) on either branch, so extreme where d is).
pub fn theta2_range(m: &Mechanism, task: &Task, base: &Base) -> [f64; 2] {
    let mut phis = vec![0.0, task.final_angle];
    // d(φ)² is extreme where b_y cos φ = b_x sin φ.
    let star = base[1].atan2(base[0]);
    for k in -2..=2 {
        let p = star + k as f64 * std::f64::consts::PI;
        if p > 0.0 && p < task.final_angle {
            phis.push(p);
        }
    }
    let v: Vec<f64> = phis.iter().map(|&p| theta_at(m, base, p)[1]).collect();
    [
        v.iter().copied().fold(f64::INFINITY, f64::min),
        v.iter().copied().fold(f64::NEG_INFINITY, f64::max),
    ]
}

/// θ1's (world, unwrapped from its value at φ = 0) least and largest
/// value along the arc.
pub fn theta1_range(m: &Mechanism, task: &Task, base: &Base) -> [f64; 2] {
    let phi_t = task.final_angle;
    let at = |p: f64| theta_at(m, base, p)[0];
    // Unwrapped samples.
    let mut prev = at(0.0);
    let mut vals = vec![prev];
    for k in 1..=SAMPLES {
        let mut v = at(phi_t * k as f64 / SAMPLES as f64);
        v -= std::f64::consts::TAU * ((v - prev) / std::f64::consts::TAU).round();
        vals.push(v);
        prev = v;
    }
    let unwrapped = |p: f64, near: f64| {
        let v = at(p);
        v - std::f64::consts::TAU * ((v - near) / std::f64::consts::TAU).round()
    };
    let dp = phi_t / SAMPLES as f64;
    let mut lo = f64::INFINITY;
    let mut hi = f64::NEG_INFINITY;
    for (k, &v) in vals.iter().enumerate() {
        lo = lo.min(v);
        hi = hi.max(v);
        let inner = k > 0 && k < SAMPLES;
        if inner && v >= vals[k - 1] && v >= vals[k + 1] {
            let p = k as f64 * dp;
            hi = hi.max(golden(&|q| unwrapped(q, v), p - dp, p + dp, true));
        }
        if inner && v <= vals[k - 1] && v <= vals[k + 1] {
            let p = k as f64 * dp;
            lo = lo.min(golden(&|q| unwrapped(q, v), p - dp, p + dp, false));
        }
    }
    [lo, hi]
}

/// The largest (or least) value of f on [a, b].
fn golden(f: &dyn Fn(f64) -> f64, a: f64, b: f64, max: bool) -> f64 {
    let g = |x: f64| if max { f(x) } else { -f(x) };
    let r = 0.5 * (5f64.sqrt() - 1.0);
    let (mut a, mut b) = (a, b);
    let (mut c, mut d) = (b - r * (b - a), a + r * (b - a));
    let (mut fc, mut fd) = (g(c), g(d));
    for _ in 0..60 {
        if fc > fd {
            b = d;
            d = c;
            fd = fc;
            c = b - r * (b - a);
            fc = g(c);
        } else {
            a = c;
            c = d;
            fc = fd;
            d = a + r * (b - a);
            fd = g(d);
        }
    }
    let best = fc.max(fd);
    if max {
        best
    } else {
        -best
    }
}

/// Checks the joint ranges of `limits` at a base that reaches the whole
/// arc. `heading`: the base's heading, or None for any heading that fits
/// (then only θ2 and θ1's sweep can rule the base out).
pub fn check(
    m: &Mechanism,
    task: &Task,
    base: &Base,
    limits: &ArmLimits,
    heading: Option<f64>,
) -> Result<JointCheck, OutOfRange> {
    let t2 = theta2_range(m, task, base);
    let t1 = theta1_range(m, task, base);
    let (lo, hi) = (limits.joint_min, limits.joint_max);
    if t2[0] < lo[1] || t2[1] > hi[1] {
        let (by, at, bound) = if lo[1] - t2[0] >= t2[1] - hi[1] {
            (
                lo[1] - t2[0],
                t2[0],
                format!("below its least {} rad", lo[1]),
            )
        } else {
            (
                t2[1] - hi[1],
                t2[1],
                format!("above its largest {} rad", hi[1]),
            )
        };
        return Err(OutOfRange {
            joint: 2,
            by,
            reason: format!(
                "θ2 reaches {at:.4} rad along the knob's arc, {bound} by {by:.4} rad \
                 (θ2 sweeps [{:.4}, {:.4}] rad here)",
                t2[0], t2[1]
            ),
        });
    }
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
        theta1: t1,
        theta2: t2,
        heading: heading_interval,
    })
}
