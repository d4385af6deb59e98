//! The problem's instant limits at one base (limits::InstantLimit: the
//! torques, the joint speeds, the hand's force where the grasp has no
//! closed-form force limit): each one's least ratio any motion allows
//! (always, so that every base reports how much of each it needs), and,
//! where the unlimited optimum exceeds one but some motion meets them all,
//! the optimum within every one of them.

use serde::Serialize;

use crate::cost::Cost;
use crate::dynamics::arm::ArmModel;
use crate::dynamics::Base;
use crate::limits::constraint::PathConstraint;
use crate::limits::instant::{
    local_maxima, peak, InstantBound, InstantSamples, LocalMax, MaximaFn, START_PER_PIECE,
    VERIFY_SLACK,
};
use crate::limits::torque_scale::{min_scale, Scale};
use crate::limits::{InstantLimit, PathBound};
use crate::motion::{NodeMaps, Rule};
use crate::numerics::last_holding;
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

/// One limit's exact local maxima of a motion y, owned.
type Maxima<'a> = Box<dyn Fn(&[f64]) -> Option<Vec<LocalMax>> + 'a>;

/// Samples per piece of the scan for local maxima (then refined).
const SCAN_PER_PIECE: usize = 64;

/// How much of one instant limit a base needs.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct LimitInfo {
    /// The limit's name ("torque", "joint_speed", "force").
    pub name: &'static str,
    /// Whether it has one value per joint (else one for the arm).
    pub per_joint: bool,
    /// The least uniform scale s of the limit that some motion meets:
    /// min over motions of max_t max_k |q_k|/m_k (below 1: 1 − s to spare).
    pub scale: f64,
    /// Where that least motion peaks: the value (joint 1, 2, …), t [s].
    pub scale_joint: u8,
    pub scale_t: f64,
    /// The reported motion's own max_t max_k |q_k|/m_k, where (values are
    /// numbered, not indexed).
    pub peak: Option<f64>,
    pub peak_joint: Option<u8>,
    pub peak_t: Option<f64>,
}

/// The torque limits' entry, as the JSON's `torque` has always had it.
pub type TorqueInfo = LimitInfo;

/// Why a motion is not usable.
pub enum Unusable {
    Failed(String),
    /// Its J and the dense integral of its motion differ.
    CostGap {
        reason: String,
        gap: CostGap,
    },
    /// No motion meets the instant limit `name` (or the limits together):
    /// the least scale s > 1.
    Limit {
        reason: String,
        name: &'static str,
        scale: f64,
    },
}

/// What an instant limit's ratio was found over, in a message: "|τ2| ≤ 3.5 N m".
fn bound_text(l: &InstantLimit, k: usize) -> String {
    let (sym, unit) = (l.quantity.symbol(), l.quantity.unit());
    match l.quantity.len(l.max.len()) {
        1 => format!("{sym} ≤ {} {unit}", l.max[0]),
        _ => format!("|{sym}{}| ≤ {} {unit}", k + 1, l.max[k]),
    }
}

impl<D: ArmModel<N>, const N: usize> BaseSolver<'_, D, N> {
    /// The outcome within every instant limit from the unlimited one
    /// (`rep`, with its `verdict`).
    pub(super) fn instant_limited(
        &self,
        base: Base,
        setup: &Setup<'_>,
        feas: &Feasibility,
        rep: SolveReport,
        verdict: Verdict,
    ) -> (SolveReport, Option<Unusable>, Vec<LimitInfo>) {
        let limits = &self.limits;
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
        let maxima_of = |l: &InstantLimit, y: &[f64]| -> Option<Vec<LocalMax>> {
            let traj = traj_of(y);
            let at = Instants::new(self.dynamics(), &traj, base, duration, fmax);
            let values = |ts: &[f64], out: &mut [f64]| at.values(l.quantity, ts, out);
            local_maxima(&values, duration, scan, &l.max)
        };
        let closures: Vec<Maxima<'_>> = limits
            .iter()
            .map(|l| Box::new(move |y: &[f64]| maxima_of(l, y)) as Maxima<'_>)
            .collect();
        let maxima: Vec<MaximaFn<'_>> = closures.iter().map(|c| &**c as MaximaFn<'_>).collect();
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
        let uniform = |l: &InstantLimit| {
            InstantSamples::uniform(&self.map, sub, START_PER_PIECE, (l.quantity, &l.max)).with(
                &self.map,
                sub,
                setup.maps.times(),
            )
        };
        let y_rep = sub.project(&self.map.scale(&rep.phi));
        // Each least ratio, from the unlimited optimum (where it is usable
        // and within the hard bounds), else from the cold start.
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
        let mut least: Vec<Scale> = Vec::with_capacity(limits.len());
        let mut infos: Vec<LimitInfo> = Vec::with_capacity(limits.len());
        for (l, m) in limits.iter().zip(&maxima) {
            let Some(s) = min_scale(&cost, &self.map, sub, &hard, vec![uniform(l)], &y0, &[*m])
            else {
                let why = format!(
                    "the least-{} motion has no finite {} somewhere",
                    l.name,
                    l.quantity.symbol()
                );
                return (rep, Some(Unusable::Failed(why)), infos);
            };
            infos.push(LimitInfo {
                name: l.name,
                per_joint: l.quantity.len(N) == N,
                scale: s.scale,
                scale_joint: s.joint as u8 + 1,
                scale_t: s.t,
                peak: None,
                peak_joint: None,
                peak_t: None,
            });
            least.push(s);
        }
        let verified = |r: &SolveReport, l: &InstantLimit| {
            let traj = self.map.trajectory(&r.phi);
            let at = Instants::new(self.dynamics(), &traj, base, duration, fmax);
            let values = |ts: &[f64], out: &mut [f64]| at.values(l.quantity, ts, out);
            peak(&values, duration, &l.max)
        };
        let peaks = |r: &SolveReport| -> Vec<_> { limits.iter().map(|l| verified(r, l)).collect() };
        // The unlimited optimum within the limits: nothing to do.
        if verdict.is_usable() {
            let p = peaks(&rep);
            if p.iter()
                .all(|p| p.is_some_and(|p| p.ratio <= 1.0 + VERIFY_SLACK))
            {
                for (info, p) in infos.iter_mut().zip(p.into_iter().flatten()) {
                    (info.peak, info.peak_joint, info.peak_t) =
                        (Some(p.ratio), Some(p.joint), Some(p.t));
                }
                return (rep, None, infos);
            }
        }
        if let Some(k) = least
            .iter()
            .position(|s| s.scale.is_nan() || s.scale >= 1.0)
        {
            let (l, s) = (&limits[k], &least[k]);
            let j = s.joint;
            let which = match l.max.len() {
                1 => l.quantity.symbol().to_owned(),
                _ => format!("joint {}", j + 1),
            };
            let reason = format!(
                "no motion keeps {}: the least-{} motion needs {:.4}× the {} limits ({which} \
                 peaks at {:.4} {}, t = {:.4} s)",
                bound_text(l, j),
                l.name,
                s.scale,
                l.name,
                s.scale * l.max[j],
                l.quantity.unit(),
                s.t
            );
            let why = Unusable::Limit {
                reason,
                name: l.name,
                scale: s.scale,
            };
            return (rep, Some(why), infos);
        }
        // The start: the least motion of the one limit, or of all of them
        // at once.
        let joint = match least.len() {
            1 => least.pop(),
            _ => {
                let starts = least.iter().map(|s| s.samples[0].clone()).collect();
                min_scale(&cost, &self.map, sub, &hard, starts, &y0, &maxima)
            }
        };
        let scale = joint.as_ref().map_or(f64::NAN, |s| s.scale);
        let Some(joint) = joint.filter(|s| s.scale < 1.0) else {
            let reason = format!(
                "no motion meets the {} limits together (each alone admits one): the least \
                 motion needs {scale:.4}× them",
                limits.iter().map(|l| l.name).collect::<Vec<_>>().join(", ")
            );
            let why = Unusable::Limit {
                reason,
                name: limits[0].name,
                scale,
            };
            return (rep, Some(why), infos);
        };
        // A start strictly within: on the segment from the least motion
        // towards the unlimited optimum, no more than halfway from its
        // ratio to 1.
        let target = joint.scale + 0.5 * (1.0 - joint.scale);
        let ok = |y: &[f64]| {
            hard.iter().all(|b| b.holds(y, 1e-9))
                && maxima
                    .iter()
                    .all(|m| m(y).is_some_and(|m| m.first().map_or(0.0, |v| v.2) <= target))
        };
        let at = |lam: f64| -> Vec<f64> {
            joint
                .y
                .iter()
                .zip(&y_rep)
                .map(|(a, b)| a + lam * (b - a))
                .collect()
        };
        let lo = if ok(&at(1.0)) {
            1.0
        } else {
            last_holding(&|lam| ok(&at(lam)), 40)
        };
        let start = at(lo);
        let bounds_of: Vec<InstantBound<'_>> = joint
            .samples
            .iter()
            .zip(&maxima)
            .map(|(samples, m)| InstantBound {
                samples: samples.clone(),
                maxima: *m,
                map: &self.map,
                sub,
            })
            .collect();
        let mut constraints: Vec<&dyn PathConstraint> =
            hard.iter().map(|b| *b as &dyn PathConstraint).collect();
        constraints.extend(bounds_of.iter().map(|b| b as &dyn PathConstraint));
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
        for ((info, l), p) in infos.iter_mut().zip(limits).zip(peaks(&limited)) {
            match p {
                Some(p) => {
                    (info.peak, info.peak_joint, info.peak_t) =
                        (Some(p.ratio), Some(p.joint), Some(p.t));
                    if why.is_none() && p.ratio > 1.0 + VERIFY_SLACK {
                        why = Some(Unusable::Failed(format!(
                            "the dense check found {}{} at {:.9}× its limit at t = {:.6} s",
                            l.quantity.symbol(),
                            if l.max.len() > 1 {
                                p.joint.to_string()
                            } else {
                                String::new()
                            },
                            p.ratio,
                            p.t
                        )));
                    }
                }
                None => {
                    why = why.or(Some(Unusable::Failed(format!(
                        "the limited motion has no finite {} somewhere",
                        l.quantity.symbol()
                    ))))
                }
            }
        }
        (limited, why, infos)
    }
}
