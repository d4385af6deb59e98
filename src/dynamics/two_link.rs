//! The paper's arm as an [`ArmModel`]: two links with a hinge grasp, for
//! any two-link evaluator ([`Dynamics`]: the generated ones and the
//! hand-written baseline). Its pose is in closed form, its joint extremes
//! along the arc too (θ2 by the knob's distance, θ1 by a refined scan),
//! and the Sec. VII force limit is its per-instant transform.

use std::f64::consts::PI;

use door_params::Task;

use super::arm::{ArmModel, RateGrad, Sample, TorqueBaseGrad, TorqueGradLanes};
use super::force_limit::{lever, ForceLimit};
use super::one_sided::stretched_limit;
use super::reach::Reachability;
use super::{Base, DoorState, Dynamics, Lanes, LANES};
use crate::numerics::golden_max;

/// Relative stretch below which an end counts as singular for its
/// one-sided limit.
const STRETCH_TOL: f64 = 1e-9;
/// Samples of θ1 along the arc before refinement.
const SAMPLES: usize = 512;

/// The arm's lengths [l1, l2, l3] and elbow sign: all its pose needs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Planar2 {
    pub lengths: [f64; 3],
    pub elbow: f64,
}

impl Planar2 {
    /// θ = (θ1 world, θ2) with the hand on the knob at φ; the nearest
    /// pose where the knob is out of reach.
    pub fn pose(&self, base: &Base, phi: f64) -> [f64; 2] {
        let [l1, l2, l3] = self.lengths;
        let r = [-l3 * phi.cos() - base[0], -l3 * phi.sin() - base[1]];
        let d2 = r[0] * r[0] + r[1] * r[1];
        let c2 = ((d2 - l1 * l1 - l2 * l2) / (2.0 * l1 * l2)).clamp(-1.0, 1.0);
        let t2 = self.elbow * c2.acos();
        let t1 = r[1].atan2(r[0]) - (l2 * t2.sin()).atan2(l1 + l2 * c2);
        [t1, t2]
    }

    /// Joint 2 with the hand on the knob at φ (the elbow to the right of
    /// the line from the base to the knob for elbow +1); the nearest pose
    /// where the knob is out of reach.
    pub fn elbow_point(&self, base: &Base, phi: f64) -> [f64; 2] {
        let [l1, l2, l3] = self.lengths;
        let k = [-l3 * phi.cos(), -l3 * phi.sin()];
        let r = [k[0] - base[0], k[1] - base[1]];
        let d = (r[0] * r[0] + r[1] * r[1]).sqrt().max(1e-300);
        let along = ((l1 * l1 - l2 * l2 + d * d) / (2.0 * d)).clamp(-l1, l1);
        let across = (l1 * l1 - along * along).max(0.0).sqrt();
        let (u, n) = ([r[0] / d, r[1] / d], [r[1] / d, -r[0] / d]);
        let e = self.elbow;
        [
            base[0] + along * u[0] + e * across * n[0],
            base[1] + along * u[1] + e * across * n[1],
        ]
    }

    /// θ2's least and largest value along the arc, in closed form (a
    /// monotone function of d(φ) on either branch, so extreme where d is).
    pub fn theta2_range(&self, task: &Task, base: &Base) -> [f64; 2] {
        let mut phis = vec![0.0, task.final_angle];
        // d(φ)² is extreme where b_y cos φ = b_x sin φ.
        let star = base[1].atan2(base[0]);
        for k in -2..=2 {
            let p = star + k as f64 * PI;
            if p > 0.0 && p < task.final_angle {
                phis.push(p);
            }
        }
        let v: Vec<f64> = phis.iter().map(|&p| self.pose(base, p)[1]).collect();
        [
            v.iter().copied().fold(f64::INFINITY, f64::min),
            v.iter().copied().fold(f64::NEG_INFINITY, f64::max),
        ]
    }

    /// θ1's (world, unwrapped from its value at φ = 0) least and largest
    /// value along the arc: a scan, refined at its interior extremes.
    pub fn theta1_range(&self, task: &Task, base: &Base) -> [f64; 2] {
        let phi_t = task.final_angle;
        let tau = std::f64::consts::TAU;
        let at = |p: f64| self.pose(base, p)[0];
        let mut prev = at(0.0);
        let mut vals = vec![prev];
        for k in 1..=SAMPLES {
            let mut v = at(phi_t * k as f64 / SAMPLES as f64);
            v -= tau * ((v - prev) / tau).round();
            vals.push(v);
            prev = v;
        }
        let unwrapped = |p: f64, near: f64| {
            let v = at(p);
            v - tau * ((v - near) / tau).round()
        };
        let dp = phi_t / SAMPLES as f64;
        let mut lo = f64::INFINITY;
        let mut hi = f64::NEG_INFINITY;
        for (k, &v) in vals.iter().enumerate() {
            lo = lo.min(v);
            hi = hi.max(v);
            let inner = k > 0 && k < SAMPLES;
            let p = k as f64 * dp;
            if inner && v >= vals[k - 1] && v >= vals[k + 1] {
                hi = hi.max(golden_max(&|q| unwrapped(q, v), p - dp, p + dp, 0.0).1);
            }
            if inner && v <= vals[k - 1] && v <= vals[k + 1] {
                lo = lo.min(-golden_max(&|q| -unwrapped(q, v), p - dp, p + dp, 0.0).1);
            }
        }
        [lo, hi]
    }
}

fn planar<D: Dynamics>(d: &D) -> Planar2 {
    Planar2 {
        lengths: d.lengths(),
        elbow: d.elbow(),
    }
}

fn sample_of(k: &super::Sample) -> Sample<2> {
    Sample {
        theta: k.theta,
        theta_d: k.theta_d,
        theta_dd: k.theta_dd,
        tau: k.tau,
        force: k.force,
        moment: None,
    }
}

impl<D: Dynamics> ArmModel<2> for D {
    fn name(&self) -> String {
        super::Kernel::name(self)
    }
    fn elbow(&self) -> f64 {
        super::Mechanics::elbow(self)
    }
    fn on_branch(&self, elbow: f64) -> Self {
        super::OnBranch::on_branch(self, elbow)
    }
    fn hinge_inertia(&self) -> f64 {
        super::Kernel::hinge_inertia(self)
    }
    fn knob_distance(&self) -> f64 {
        self.lengths()[2]
    }
    fn link_lengths(&self) -> [f64; 2] {
        let l = self.lengths();
        [l[0], l[1]]
    }
    fn reach(&self, task: &Task) -> Reachability {
        Reachability::from_lengths(self.lengths(), task)
    }

    fn sample(&self, s: &DoorState, base: &Base) -> Sample<2> {
        sample_of(&super::Kernel::sample(self, s, base))
    }
    fn torque_states(&self, s: &[DoorState; LANES], base: &Base) -> [[f64; 2]; LANES] {
        self.torque_force_states(s, base).map(|k| k.tau)
    }
    #[inline(always)]
    fn torque_grad_lanes(&self, s: &[Lanes; 3], base: &Base) -> TorqueGradLanes<2> {
        let g = super::Kernel::torque_grad_lanes(self, s, base);
        TorqueGradLanes {
            tau: g.tau,
            d_tau: g.d_tau,
        }
    }
    fn torque_base_grad(&self, s: &DoorState, base: &Base) -> TorqueBaseGrad<2> {
        let g = self.sample_grad(s, base);
        TorqueBaseGrad {
            tau: g.value.tau,
            d_tau: g.d_tau,
        }
    }
    fn rate_grad(&self, s: &DoorState, base: &Base) -> RateGrad<2> {
        let [l1, l2, l3] = self.lengths();
        let th = planar(self).pose(base, s[0]);
        let (s1, c1) = th[0].sin_cos();
        let (s12, c12) = (th[0] + th[1]).sin_cos();
        let j = [
            [-l1 * s1 - l2 * s12, -l2 * s12],
            [l1 * c1 + l2 * c12, l2 * c12],
        ];
        let det = j[0][0] * j[1][1] - j[0][1] * j[1][0];
        let solve = |r: [f64; 2]| {
            [
                (j[1][1] * r[0] - j[0][1] * r[1]) / det,
                (j[0][0] * r[1] - j[1][0] * r[0]) / det,
            ]
        };
        // The knob −l3 (cos φ, sin φ): p' = l3 (sin φ, −cos φ), p'' = −p.
        let (sp, cp) = s[0].sin_cos();
        let v = solve([l3 * sp, -l3 * cp]);
        // dv/dφ = J⁻¹(p'' − J'v), J'v = −(l1 e1 v1² + l2 e12 (v1 + v2)²).
        let (w1, w12) = (v[0] * v[0], (v[0] + v[1]) * (v[0] + v[1]));
        let jv = [
            -(l1 * c1 * w1 + l2 * c12 * w12),
            -(l1 * s1 * w1 + l2 * s12 * w12),
        ];
        let dv = solve([l3 * cp - jv[0], l3 * sp - jv[1]]);
        RateGrad {
            rate: [v[0] * s[1], v[1] * s[1]],
            d_rate: [[dv[0] * s[1], v[0], 0.0], [dv[1] * s[1], v[1], 0.0]],
        }
    }

    fn force_grad(&self, s: &DoorState, base: &Base) -> ([f64; 2], [[f64; 3]; 2]) {
        let g = self.sample_grad(s, base);
        let row = |i: usize| [g.d_force[i][0], g.d_force[i][1], g.d_force[i][2]];
        (g.value.force, [row(0), row(1)])
    }

    fn force_transform(&self) -> bool {
        true
    }
    #[inline]
    fn limited_grad_lanes(
        &self,
        s: &[Lanes; 3],
        base: &Base,
        limit: &ForceLimit,
    ) -> TorqueGradLanes<2> {
        let states = std::array::from_fn(|l| s.map(|c| c.0[l]));
        let terms = self.limit_terms_states(&states, base);
        let lim = terms.map(|t| limit.apply(&t));
        let lanes = |v: &dyn Fn(usize) -> f64| Lanes(std::array::from_fn(v));
        TorqueGradLanes {
            tau: [0, 1].map(|i| lanes(&|l| lim[l].tau[i])),
            d_tau: [0, 1].map(|i| [0, 1, 2].map(|r| lanes(&|l| lim[l].d_tau[i][r]))),
        }
    }
    fn limited_states(
        &self,
        s: &[DoorState; LANES],
        base: &Base,
        limit: &ForceLimit,
    ) -> [[f64; 2]; LANES] {
        self.limit_terms_states(s, base)
            .map(|t| limit.apply(&t).tau)
    }
    fn limited_base_grad(
        &self,
        s: &DoorState,
        base: &Base,
        limit: &ForceLimit,
    ) -> Option<TorqueBaseGrad<2>> {
        let lim = limit.apply(&self.limit_terms(s, base));
        (lim.excess <= 0.0).then_some(TorqueBaseGrad {
            tau: lim.tau,
            d_tau: lim.d_tau,
        })
    }
    fn limited(&self, free: &Sample<2>, s: &DoorState, limit: &ForceLimit) -> (Sample<2>, f64) {
        let k = super::Sample {
            theta: free.theta,
            theta_d: free.theta_d,
            theta_dd: free.theta_dd,
            tau: free.tau,
            force: free.force,
        };
        let u = lever(&self.jacobian(&k.theta), s[0]);
        let (lim, excess) = limit.apply_value(s[0], &k, u, self.door_load(s));
        (sample_of(&lim), excess)
    }
    fn force_switch(&self, s: &DoorState, base: &Base, limit: &ForceLimit) -> f64 {
        let lt = self.limit_terms(s, base);
        let f0 = lt.door.abs() / limit.l3;
        lt.along.abs() - (limit.fmax * limit.fmax - f0 * f0).max(0.0).sqrt()
    }

    fn end_sample(&self, s: &DoorState, phi4: f64, base: &Base) -> Option<Sample<2>> {
        stretched_limit(self, base, s[0], phi4, STRETCH_TOL).map(|k| sample_of(&k))
    }

    fn pose(&self, phi: f64, base: &Base) -> [f64; 2] {
        planar(self).pose(base, phi)
    }
    fn joint_points(&self, phi: f64, base: &Base) -> [[f64; 2]; 2] {
        [*base, planar(self).elbow_point(base, phi)]
    }
    fn joint_extremes(&self, task: &Task, base: &Base) -> [[f64; 2]; 2] {
        let p = planar(self);
        [p.theta1_range(task, base), p.theta2_range(task, base)]
    }
}
