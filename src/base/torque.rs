//! The arm's torque limits at one base: the least torque scale any motion
//! allows (always, so that every base reports how much torque it needs),
//! and, where the unlimited optimum exceeds the limits but some motion
//! does not, the optimum within them.

use serde::Serialize;

use crate::cost::Cost;
use crate::dynamics::arm::ArmModel;
use crate::dynamics::Base;
use crate::limits::constraint::PathConstraint;
use crate::limits::constraint::Quantity;
use crate::limits::instant::{
    local_maxima, peak, InstantBound, InstantSamples, LocalMax, START_PER_PIECE, VERIFY_SLACK,
};
use crate::limits::torque_scale::{min_scale, Scale};
use crate::limits::PathBound;
use crate::motion::{NodeMaps, Rule};
use crate::solve::{solve, Bounds, Setup, SolveReport};

use super::check::Verdict;
use super::history::Instants;
use super::status::CostGap;
use super::{BaseSolver, Feasibility};

impl From<Verdict> for Option<Unusable> {
    fn from(v: Verdict) -> Self {
        match v {
            Verdict::Usable => None,
            Verdict::Failed(why) => Some(Unusable::Failed(why)),
            Verdict::CostGap {
                quadrature,
                dense,
                reason,
            } => Some(Unusable::CostGap {
                reason,
                gap: CostGap {
                    quadrature_cost: quadrature,
                    dense_cost: dense,
                },
            }),
        }
    }
}

/// Samples per piece of the scan for local maxima (then refined).
const SCAN_PER_PIECE: usize = 64;

/// How much of the torque limits a base needs.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct TorqueInfo {
    /// The least uniform scale s of the limits that some motion meets:
    /// min over motions of max_t max_i |τ_i|/m_i (below 1: 1 − s to spare).
    pub scale: f64,
    /// Where that least-torque motion peaks: joint (1 or 2), t [s].
    pub scale_joint: u8,
    pub scale_t: f64,
    /// The reported motion's own max_t max_i |τ_i|/m_i, where (joint 1 or
    /// 2: joints are numbered as τ1, τ2, not indexed).
    pub peak: Option<f64>,
    pub peak_joint: Option<u8>,
    pub peak_t: Option<f64>,
}

/// Why a motion is not usable.
pub enum Unusable {
    Failed(String),
    /// Its J and the dense integral of its motion differ.
    CostGap {
        reason: String,
        gap: CostGap,
    },
    /// No motion meets the torque limits; s > 1.
    Torque {
        reason: String,
        scale: f64,
    },
}

impl<D: ArmModel<N>, const N: usize> BaseSolver<'_, D, N> {
    /// The torque-limited outcome from the unlimited one (`rep`, with its
    /// `verdict`).
    pub(super) fn torque_limited(
        &self,
        base: Base,
        setup: &Setup<'_>,
        feas: &Feasibility,
        rep: SolveReport,
        verdict: Verdict,
        max: [f64; 2],
    ) -> (SolveReport, Option<Unusable>, Option<TorqueInfo>) {
        let duration = self.map.duration();
        let fmax = self.force.as_ref().map(|f| f.fmax);
        let sub = setup.sub;
        // Where the unlimited solve had to grade its rule, the limited one
        // keeps that rule.
        let graded = rep
            .rule
            .as_ref()
            .map(|p| NodeMaps::new(&self.map, sub, &Rule::from_parts(p.clone())));
        let setup = &Setup {
            maps: graded.as_ref().unwrap_or(setup.maps),
            ..*setup
        };
        let traj_of = |y: &[f64]| self.map.trajectory(&self.map.unscale(&sub.phi_hat(y)));
        let scan = (SCAN_PER_PIECE * self.map.segments()) + 1;
        let maxima = |y: &[f64]| -> Option<Vec<LocalMax>> {
            let traj = traj_of(y);
            let at = Instants::new(self.dynamics(), &traj, base, duration, fmax);
            let values = |ts: &[f64], out: &mut [f64]| at.values(Quantity::Torque, ts, out);
            local_maxima(&values, duration, scan, &max)
        };
        let window = self.reach.phi_window(&base);
        let cost = Cost {
            kernel: self.dynamics(),
            base,
            maps: setup.maps,
            window,
            force_limit: self.force.as_ref(),
        };
        let mut hard: Vec<&PathBound> = Vec::new();
        if let Some(f) = &feas.force {
            hard.push(&f.bound);
        }
        hard.extend(feas.stop.iter().flatten());
        // Uniform instants and the quadrature nodes, which are graded where
        // the arm nears its reach and the torque spikes.
        let limits = (Quantity::Torque, max.as_slice());
        let uniform = InstantSamples::uniform(&self.map, sub, START_PER_PIECE, limits).with(
            &self.map,
            sub,
            setup.maps.times(),
        );
        let y_rep = sub.project(&self.map.scale(&rep.phi));
        // The least torque scale, from the unlimited optimum (where it is
        // usable and within the hard bounds), else from the cold start.
        let cold = feas
            .force
            .as_ref()
            .and_then(|f| f.start.clone())
            .unwrap_or_else(|| feas.cubic.clone());
        // One start: a second (the cold one beside a usable optimum) cost
        // twice the time and found the same scale at every base tried.
        let y0 = if verdict.is_usable() && hard.iter().all(|b| b.holds(&y_rep, 1e-9)) {
            y_rep.clone()
        } else {
            cold
        };
        let best: Option<Scale> = min_scale(&cost, &self.map, sub, &hard, uniform, &y0, &maxima);
        let Some(least) = best else {
            let why = "the least-torque motion has no finite torque".to_owned();
            return (rep, Some(Unusable::Failed(why)), None);
        };
        let mut info = TorqueInfo {
            scale: least.scale,
            scale_joint: least.joint as u8 + 1,
            scale_t: least.t,
            peak: None,
            peak_joint: None,
            peak_t: None,
        };
        let verified = |r: &SolveReport| {
            let traj = self.map.trajectory(&r.phi);
            let at = Instants::new(self.dynamics(), &traj, base, duration, fmax);
            let values = |ts: &[f64], out: &mut [f64]| at.values(Quantity::Torque, ts, out);
            peak(&values, duration, &max)
        };
        // The unlimited optimum within the limits: nothing to do.
        if verdict.is_usable() {
            if let Some(p) = verified(&rep) {
                if p.ratio <= 1.0 + VERIFY_SLACK {
                    info.peak = Some(p.ratio);
                    info.peak_joint = Some(p.joint);
                    info.peak_t = Some(p.t);
                    return (rep, None, Some(info));
                }
            }
        }
        if least.scale.is_nan() || least.scale >= 1.0 {
            let j = info.scale_joint as usize - 1;
            let reason = format!(
                "no motion keeps |τ{}| ≤ {} N m: the least-torque motion needs {:.4}× the \
                 torque limits (joint {} peaks at {:.4} N m, t = {:.4} s)",
                j + 1,
                max[j],
                least.scale,
                j + 1,
                least.scale * max[j],
                least.t
            );
            return (
                rep,
                Some(Unusable::Torque {
                    reason,
                    scale: least.scale,
                }),
                Some(info),
            );
        }
        // A start strictly within: on the segment from the least-torque
        // motion towards the unlimited optimum, no more than halfway from
        // its scale to 1.
        let target = least.scale + 0.5 * (1.0 - least.scale);
        let ok = |y: &[f64]| {
            hard.iter().all(|b| b.holds(y, 1e-9))
                && maxima(y).is_some_and(|m| m.first().map_or(0.0, |v| v.2) <= target)
        };
        let at = |lam: f64| -> Vec<f64> {
            least
                .y
                .iter()
                .zip(&y_rep)
                .map(|(a, b)| a + lam * (b - a))
                .collect()
        };
        let (mut lo, mut hi) = (0.0, 1.0);
        if !ok(&at(1.0)) {
            for _ in 0..40 {
                let mid = 0.5 * (lo + hi);
                if ok(&at(mid)) {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
        } else {
            lo = 1.0;
        }
        let start = at(lo);
        let torque = InstantBound {
            samples: least.samples.clone(),
            maxima: &maxima,
            map: &self.map,
            sub,
        };
        let mut constraints: Vec<&dyn PathConstraint> =
            hard.iter().map(|b| *b as &dyn PathConstraint).collect();
        constraints.push(&torque);
        let bounds = Bounds {
            constraints,
            start: &start,
        };
        let mut limited = solve(
            self.dynamics(),
            base,
            window,
            setup,
            &self.opts.solver,
            None,
            Some(bounds),
        );
        limited.rule = rep.rule.clone();
        let mut why: Option<Unusable> = self.check_solved(base, &mut limited, setup.maps).into();
        match verified(&limited) {
            Some(p) => {
                info.peak = Some(p.ratio);
                info.peak_joint = Some(p.joint);
                info.peak_t = Some(p.t);
                if why.is_none() && p.ratio > 1.0 + VERIFY_SLACK {
                    why = Some(Unusable::Failed(format!(
                        "the dense check found |τ{}| at {:.9}× its limit at t = {:.6} s",
                        p.joint, p.ratio, p.t
                    )));
                }
            }
            None => {
                why = why.or(Some(Unusable::Failed(
                    "the limited motion has no finite torque somewhere".to_owned(),
                )))
            }
        }
        (limited, why, Some(info))
    }
}
