//! The guard on every solve: its J against an adaptive dense integral of
//! its own motion's τ1² + τ2² ([`kronrod`]). The optimiser minimises the
//! quadrature, so where the integrand has a feature that the nodes cannot
//! see (a torque spike near S), it finds it and hides cost in it. Where the
//! two differ by more than [`CHECK_REL`], the rule is graded where the
//! dense integral had to split its parts, and the motion solved again from
//! where it stopped; after [`MAX_ROUNDS`] such rounds a start that still
//! differs is a [`Verdict::CostGap`], never a reported J.

use crate::dynamics::arm::ArmModel;
use crate::dynamics::reach::Reach;
use crate::dynamics::{Base, DoorState, LANES};
use crate::motion::kronrod::{self, Integral, Target};
use crate::motion::{NodeMaps, RestEnds, Rule, Trajectory};
use crate::numerics::{bisect, Halvings};
use crate::solve::{CostCheck, Setup, SolveReport, SolverOptions};

use super::history::Instants;
use super::{BaseSolver, Feasibility};

/// The largest relative gap between J and the dense integral of its motion.
pub const CHECK_REL: f64 = 1e-6;
/// The dense integral's own target, relative.
pub const DENSE_REL: f64 = 1e-9;
/// At most this many leaves in the dense integral.
const MAX_LEAVES: usize = 400;
/// The target of the integral whose leaves a regraded rule takes.
const REGRADE_REL: f64 = 1e-8;
/// A regraded rule of more nodes than this is not tried.
const MAX_NODES: usize = 2000;
/// Rounds of grading and solving again before a start is given up.
pub const MAX_ROUNDS: usize = 4;
/// Uniform instants per part on which the force limit's switches are sought.
const KINK_SCAN: usize = 32;
/// GL nodes on each graded subinterval.
const GRADED_NODES: usize = 8;
/// The relative reach margin above which the kernel is trusted to ~1e−8
/// (its noise is about ε over the margin).
const TRUSTED_MARGIN: f64 = 1e-8;

/// ∫ over an end layer of width δ from f at the end (its one-sided limit,
/// None where there is none) and at δ, 2δ and 3δ from it: the quadratic
/// through the first three, with its difference from the cubic through all
/// four as the error estimate (without f(0): the quadratic through the
/// three, extrapolated, against the linear through two).
fn end_layer(f0: Option<f64>, [f1, f2, f3]: [f64; 3], delta: f64) -> (f64, f64) {
    match f0.filter(|v| v.is_finite()) {
        Some(f0) => {
            let quad = delta * (5.0 * f0 + 8.0 * f1 - f2) / 12.0;
            let cubic = delta * (9.0 * f0 + 19.0 * f1 - 5.0 * f2 + f3) / 24.0;
            (quad, (quad - cubic).abs())
        }
        None => {
            let quad = delta * (23.0 * f1 - 16.0 * f2 + 5.0 * f3) / 12.0;
            let lin = 0.5 * delta * (3.0 * f1 - f2);
            (quad, (quad - lin).abs())
        }
    }
}

/// A start's result as a candidate: usable, failed, or with a J that its
/// motion does not have.
#[derive(Clone, Debug, PartialEq)]
pub enum Verdict {
    Usable,
    Failed(String),
    /// The quadrature's J and the dense integral still differ.
    CostGap {
        quadrature: f64,
        dense: f64,
        reason: String,
    },
}

impl Verdict {
    pub fn is_usable(&self) -> bool {
        matches!(self, Verdict::Usable)
    }

    /// The reason, for every verdict but `Usable`.
    pub fn reason(&self) -> Option<&str> {
        match self {
            Verdict::Usable => None,
            Verdict::Failed(r) | Verdict::CostGap { reason: r, .. } => Some(r),
        }
    }
}

/// Σ τ_i², summed in joint order.
fn squares<const N: usize>(tau: &[f64; N]) -> f64 {
    let mut s = tau[0] * tau[0];
    for t in &tau[1..] {
        s += t * t;
    }
    s
}

/// The relative gap between J and a dense value.
fn gap(j: f64, dense: f64) -> f64 {
    let d = (j - dense).abs();
    if d == 0.0 {
        0.0
    } else {
        d / dense.abs().max(f64::MIN_POSITIVE)
    }
}

/// The rule's parts refined where `dense` split them: whole parts keep
/// their nodes, split ones get [`GRADED_NODES`] on each leaf.
fn regrade(parts: &[(f64, f64, usize)], dense: &Integral) -> Vec<(f64, f64, usize)> {
    dense
        .leaves
        .iter()
        .map(|l| {
            let k = if l.split {
                GRADED_NODES
            } else {
                parts[l.part].2
            };
            (l.a, l.b, k)
        })
        .collect()
}

impl<D: ArmModel<N>, const N: usize> BaseSolver<'_, D, N> {
    /// ∫ τ1² + τ2² dt of the motion Φ at `base` by adaptive Gauss–Kronrod
    /// on `parts` to `rel`, with τ as the cost has it (force-limited under a limit);
    /// None where the motion has no finite torque somewhere. At an end
    /// where the arm is singular and the motion rests (`rest`), the kernel
    /// is rounding noise within a layer (θ2 ≈ 0: ~ε over the margin), so
    /// that layer is integrated from the one-sided limit at the end and
    /// three instants beyond it ([`end_layer`]).
    pub fn dense_cost(
        &self,
        base: Base,
        phi: &[f64],
        parts: &[(f64, f64)],
        rest: RestEnds,
        rel: f64,
    ) -> Option<Integral> {
        let traj = self.map.trajectory(phi);
        let window = self.reach.phi_window(&base);
        let d = self.dynamics();
        let mut f = |t: &[f64], out: &mut [f64]| -> bool {
            for (tc, oc) in t.chunks(LANES).zip(out.chunks_mut(LANES)) {
                let s: [DoorState; LANES] = std::array::from_fn(|l| {
                    let e = traj.eval(tc[l.min(tc.len() - 1)]);
                    [e[0], e[1], e[2]]
                });
                if !s.iter().all(|s| s[0] > window.0 && s[0] < window.1) {
                    return false;
                }
                let taus = match &self.force {
                    None => d.torque_states(&s, &base),
                    Some(limit) => d.limited_states(&s, &base, limit),
                };
                for (o, tau) in oc.iter_mut().zip(&taus) {
                    *o = squares(tau);
                }
            }
            true
        };
        let duration = self.map.duration();
        let margin = |t: f64| {
            self.reach
                .margin(self.reach.distance(&base, traj.eval(t)[0]))
        };
        // The layer: up to where the margin reaches TRUSTED_MARGIN (it grows
        // from 0 there), at most a quarter piece.
        let width = |from: f64, towards: f64| {
            let hi = 0.25 * self.map.step();
            if margin(from + towards * hi) < TRUSTED_MARGIN {
                return hi;
            }
            let trusted = |d: f64| {
                let m = margin(from + towards * d);
                m >= TRUSTED_MARGIN || m.is_nan()
            };
            bisect(0.0, hi, Halvings::Steps(60), &trusted).1
        };
        let layers = [
            rest.start.then(|| (0.0, width(0.0, 1.0))),
            rest.end.then(|| (duration, width(duration, -1.0))),
        ];
        // Spans cut at the force limit's kinks, each with its input part.
        let mut spans: Vec<(f64, f64, usize)> = Vec::with_capacity(parts.len());
        for (i, &(a, b)) in parts.iter().enumerate() {
            let mut from = a;
            for k in self.force_kinks(&traj, base, a, b) {
                spans.push((from, k, i));
                from = k;
            }
            spans.push((from, b, i));
        }
        let mut extra = (0.0, 0.0);
        if layers.iter().any(Option::is_some) {
            let at = Instants::new(
                d,
                &traj,
                base,
                duration,
                self.force.as_ref().map(|l| l.fmax),
            );
            let sq = |t: f64| at.at(t).tau.map(|v| squares(&v));
            for (end, delta) in layers.into_iter().flatten() {
                let dir = if end == 0.0 { 1.0 } else { -1.0 };
                let mut three = [0.0; 3];
                let ts = [1.0, 2.0, 3.0].map(|k| end + dir * k * delta);
                if !f(&ts, &mut three) {
                    return None;
                }
                let (v, e) = end_layer(sq(end), three, delta);
                extra = (extra.0 + v, extra.1 + e);
                let cut = end + dir * delta;
                spans.retain_mut(|p| {
                    if dir > 0.0 {
                        p.0 = p.0.max(cut);
                    } else {
                        p.1 = p.1.min(cut);
                    }
                    p.0 < p.1
                });
            }
        }
        let target = Target {
            rel,
            max_leaves: MAX_LEAVES,
            min_width: 1e-13 * duration,
        };
        let plain: Vec<(f64, f64)> = spans.iter().map(|s| (s.0, s.1)).collect();
        let mut dense = kronrod::integrate(&plain, &target, &mut f)?;
        // Leaves name their input part, and are split unless they are all of it.
        for l in &mut dense.leaves {
            let (a, b, i) = spans[l.part];
            l.split |= (a, b) != parts[i];
            l.part = i;
        }
        if !(extra.0.is_finite() && extra.1.is_finite()) {
            return None;
        }
        dense.value += extra.0;
        dense.error += extra.1;
        Some(dense)
    }

    /// The dense integral (the value and its error estimate) of a solved
    /// motion at `base`, on the rule its J is over: what every solve is
    /// checked against. None where the base is not usable or the motion
    /// has no finite torque.
    pub fn dense_of(&self, base: Base, report: &SolveReport) -> Option<(f64, f64)> {
        let me = self.branch(door_params::Elbow::of_sign(report.elbow));
        if !std::ptr::eq(me, self) {
            return me.dense_of(base, report);
        }
        let Reach::Usable {
            margins, interior, ..
        } = self.reach.check(&base)
        else {
            return None;
        };
        let q = &self.opts.quad;
        let parts: Vec<(f64, f64)> = match &report.rule {
            Some(p) => p.iter().map(|p| (p.0, p.1)).collect(),
            None if q.is_regular(margins, interior) => {
                self.regular.parts().iter().map(|p| (p.0, p.1)).collect()
            }
            None => {
                let rule = q.rule(self.map.duration(), self.map.segments(), margins, interior)?;
                rule.parts.iter().map(|p| (p.0, p.1)).collect()
            }
        };
        let rest = RestEnds::NONE;
        let dense = self.dense_cost(base, &report.phi, &parts, rest, DENSE_REL)?;
        Some((dense.value, dense.error))
    }

    /// The instants in (a, b) where the force limit switches on or off (τ
    /// has a kink there, which Gauss–Kronrod's error estimate does not
    /// see): sign changes of |σ*| − half on a scan, bisected.
    fn force_kinks(&self, traj: &Trajectory, base: Base, a: f64, b: f64) -> Vec<f64> {
        let Some(limit) = &self.force else {
            return Vec::new();
        };
        let g = |t: f64| {
            let e = traj.eval(t);
            self.dynamics()
                .force_switch(&[e[0], e[1], e[2]], &base, limit)
        };
        let at = |k: usize| a + (b - a) * k as f64 / KINK_SCAN as f64;
        let mut kinks = Vec::new();
        let mut prev = g(at(0));
        for k in 1..=KINK_SCAN {
            let next = g(at(k));
            if prev.is_finite() && next.is_finite() && (prev > 0.0) != (next > 0.0) {
                let width = Halvings::Width(1e-12 * self.map.duration());
                let crossed = |t: f64| (g(t) > 0.0) != (prev > 0.0);
                let (lo, hi) = bisect(at(k - 1), at(k), width, &crossed);
                let root = 0.5 * (lo + hi);
                if root > a && root < b {
                    kinks.push(root);
                }
            }
            prev = next;
        }
        kinks
    }

    /// The checks of [`BaseSolver::verdict`], then J against the dense
    /// integral of its motion on `parts` (the rule behind J, of `nodes`
    /// nodes, after `round` regradings).
    fn check_once(
        &self,
        base: Base,
        rep: &SolveReport,
        parts: &[(f64, f64, usize)],
        rest: RestEnds,
        round: usize,
        nodes: usize,
    ) -> Outcome {
        if let Some(why) = self.verdict(base, rep) {
            return Outcome::Failed(why);
        }
        let Some(j) = rep.cost else {
            return Outcome::Failed("no finite cost".into());
        };
        let spans: Vec<(f64, f64)> = parts.iter().map(|p| (p.0, p.1)).collect();
        let Some(dense) = self.dense_cost(base, &rep.phi, &spans, rest, DENSE_REL) else {
            return Outcome::Failed(
                "the dense check of the cost found no finite torque somewhere".into(),
            );
        };
        let g = gap(j, dense.value);
        // The dense value must be trusted well below the gap it checks.
        let trusted = dense.error <= 0.1 * CHECK_REL * dense.value.abs();
        if g <= CHECK_REL && trusted {
            return Outcome::Passed(CostCheck {
                dense: dense.value,
                dense_error: dense.error,
                gap: g,
                regraded: round,
                nodes,
            });
        }
        let why = if trusted {
            format!(
                "{g:.2e} apart relative, after {round} rounds of grading the quadrature where \
                 the integrand peaks"
            )
        } else {
            // Where J agrees, grading the rule cannot help an integral that
            // did not converge (rounding noise where the arm is nearly
            // singular for long).
            format!(
                "and the dense integral itself did not converge (its error estimate is {:.1e} \
                 relative, above {:.0e})",
                dense.error / dense.value.abs(),
                0.1 * CHECK_REL
            )
        };
        let reason = format!(
            "the cost could not be checked: the quadrature gives J = {j:.6} N^2 m^2 s \
             ({nodes} nodes) and the dense integral of the same motion {:.6} ± {:.1e}, {why}",
            dense.value, dense.error
        );
        Outcome::Gap {
            verdict: Verdict::CostGap {
                quadrature: j,
                dense: dense.value,
                reason,
            },
            regrade: g > CHECK_REL,
        }
    }

    /// A solve that cannot be solved again (the torque-limited one), checked.
    pub(super) fn check_solved(
        &self,
        base: Base,
        rep: &mut SolveReport,
        maps: &NodeMaps,
    ) -> Verdict {
        let parts = rep.rule.clone().unwrap_or_else(|| maps.parts().to_vec());
        let nodes: usize = parts.iter().map(|p| p.2).sum();
        match self.check_once(base, rep, &parts, RestEnds::NONE, 0, nodes) {
            Outcome::Passed(c) => {
                rep.check = Some(c);
                Verdict::Usable
            }
            Outcome::Failed(why) => Verdict::Failed(why),
            Outcome::Gap { verdict, .. } => verdict,
        }
    }

    /// One start's solve from `cold` (or `warm`), guarded: the checks of
    /// [`BaseSolver::verdict`], then J against the dense integral of its
    /// motion, the rule graded and the motion solved again from where it
    /// stopped while they differ.
    pub(super) fn solve_checked(
        &self,
        base: Base,
        setup: &Setup<'_>,
        feas: &Feasibility,
        cold: &[f64],
        warm: Option<&[f64]>,
        solver: &SolverOptions,
    ) -> (SolveReport, Verdict) {
        let mut rep = self.solve_from(base, setup, feas, cold, warm, solver);
        let mut parts = setup.maps.parts().to_vec();
        let mut nodes = setup.maps.len();
        let rest = setup.sub.rest();
        for round in 0.. {
            match self.check_once(base, &rep, &parts, rest, round, nodes) {
                Outcome::Passed(c) => {
                    rep.check = Some(c);
                    return (rep, Verdict::Usable);
                }
                Outcome::Failed(why) => return (rep, Verdict::Failed(why)),
                // At a singular end the rule must keep its nodes out of the
                // noisy layer, so a rest-enforced solve is checked, not regraded.
                Outcome::Gap { verdict, regrade }
                    if !regrade || rest.any() || round == MAX_ROUNDS =>
                {
                    return (rep, verdict)
                }
                Outcome::Gap { verdict, .. } => {
                    // The leaves of a looser integral: the rule must match the
                    // integral well below CHECK_REL, not to DENSE_REL.
                    let spans: Vec<(f64, f64)> = parts.iter().map(|p| (p.0, p.1)).collect();
                    let Some(dense) = self.dense_cost(base, &rep.phi, &spans, rest, REGRADE_REL)
                    else {
                        return (rep, verdict);
                    };
                    let next = regrade(&parts, &dense);
                    if next.iter().map(|p| p.2).sum::<usize>() > MAX_NODES {
                        return (rep, verdict);
                    }
                    parts = next;
                }
            }
            let maps = NodeMaps::new(&self.map, setup.sub, &Rule::from_parts(parts.clone()));
            let regraded = Setup {
                maps: &maps,
                ..*setup
            };
            let x = rep.coords.clone();
            let before = rep;
            rep = self.solve_from(base, &regraded, feas, cold, Some(&x), solver);
            // The counts are of all the rounds.
            rep.iterations += before.iterations;
            rep.cost_evals += before.cost_evals;
            rep.grad_evals += before.grad_evals;
            rep.evaluations += before.evaluations;
            rep.rule = Some(parts.clone());
            nodes = maps.len();
        }
        unreachable!("the rounds end by returning")
    }
}

/// One check's outcome.
enum Outcome {
    Passed(CostCheck),
    Failed(String),
    /// J and the dense integral differ; `regrade`: grading the rule may help.
    Gap {
        verdict: Verdict,
        regrade: bool,
    },
}
