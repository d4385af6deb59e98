//! Whether a solve is usable: converged, and its motion verified against
//! every limit on dense instants; the `infeasible` status where a limit
//! rules out every motion.

use crate::dynamics::arm::ArmModel;
use crate::dynamics::handwritten::door_load;
use crate::dynamics::Base;
use crate::limits::check_door_stop;
use crate::limits::path::{accel_maxima, quantity_maxima};
use crate::motion::SplineKind;
use crate::solve::{SolveReport, StopReason};
use crate::text::num;

use super::history::sample_at;
use super::{BaseSolver, PointStatus};

/// Uniform samples of the dense check of ‖F(t)‖ ≤ F_max (plus the exact
/// maximisers of |K₃|), and its relative slack.
pub const VERIFY_SAMPLES: usize = 2001;
pub const VERIFY_SLACK: f64 = 1e-9;

/// A line gradient tolerance below which a line-search failure is just
/// the rounding floor of a converged solve.
const ROUNDING_FLOOR_GRAD: f64 = 1e-6;

impl<D: ArmModel<N>, const N: usize> BaseSolver<'_, D, N> {
    /// The exact check of the door stop: 0 ≤ φ ≤ φ_T (to 1e−9 rad) at
    /// every piece's ends and interior extremes, so on all of [0, T].
    pub fn door_stop_check(&self, phi: &[f64]) -> Result<(), String> {
        let traj = self.map.trajectory(phi);
        check_door_stop(&traj, self.map.duration(), self.map.final_angle())
    }
    /// The dense check of a force-limited solution: ‖F(t)‖ ≤ F_max (within
    /// [`VERIFY_SLACK`]) at [`VERIFY_SAMPLES`] uniform instants and at every
    /// piece's maximiser of |K₃| (of |φ̈| for a free door). Ok(peak ‖F‖),
    /// or why not.
    pub fn verify_force_limit(&self, base: Base, phi: &[f64]) -> Option<Result<f64, String>> {
        let l = self.force.as_ref()?;
        let duration = self.map.duration();
        let traj = self.map.trajectory(phi);
        let n = VERIFY_SAMPLES.max(2);
        let peaks = match self.bounds.force.as_ref().map(|f| f.bound.map.weights()) {
            Some((w, c)) if w != [0.0, 0.0, 1.0] || c != 0.0 => {
                quantity_maxima(&traj, duration, w, c)
            }
            _ => accel_maxima(&traj, duration),
        };
        let times = (0..n)
            .map(|k| duration * k as f64 / (n - 1) as f64)
            .chain(peaks.into_iter().map(|m| m.0));
        let mut peak = 0.0f64;
        for t in times {
            let e = traj.eval(t);
            let s = [e[0], e[1], e[2]];
            let free = sample_at(self.dynamics(), &traj, base, duration, t);
            let (lim, _) = self.dynamics().limited(&free, &s, l);
            let k3 = door_load(&self.door, s[0], s[1], s[2]);
            let f = lim.force[0].hypot(lim.force[1]);
            if !f.is_finite() {
                return Some(Err(format!(
                    "the limited force is not finite at t = {t:.6} s"
                )));
            }
            if f > l.fmax * (1.0 + VERIFY_SLACK) {
                return Some(Err(format!(
                    "the dense check found ‖F‖ = {f:.9} N > F_max = {} N at t = {t:.6} s \
                     (|K₃|/l3 = {:.9} N)",
                    num(l.fmax),
                    k3.abs() / l.l3
                )));
            }
            peak = peak.max(f);
        }
        Some(Ok(peak))
    }
    /// None for a usable solution (converged, and verified against every
    /// limit on dense instants), else why not.
    pub(super) fn verdict(&self, base: Base, rep: &SolveReport) -> Option<String> {
        classify(rep)
            .or_else(|| match self.verify_force_limit(base, &rep.phi) {
                Some(Err(why)) => Some(why),
                _ => None,
            })
            .or_else(|| {
                self.opts
                    .door_stop
                    .then(|| self.door_stop_check(&rep.phi).err())
                    .flatten()
            })
    }
    /// The `infeasible` status, where the limit rules out every motion.
    pub(super) fn infeasible(&self) -> Option<PointStatus> {
        let l = self.force.as_ref()?;
        let fb = self.bounds.force.as_ref()?;
        if fb.start.is_some() {
            return None;
        }
        let min_fmax = self.force_for(l, fb.min_max.accel);
        let kind = match self.opts.kind {
            SplineKind::Quintic => "quintic",
            SplineKind::Cubic => "cubic",
        };
        let needs = if self.coulomb == 0.0 && fb.bound.map.weights() == ([0.0, 0.0, 1.0], 0.0) {
            format!(
                "moving the door needs |F| ≥ I_h|φ̈|/l3, the smallest peak |φ̈| these splines \
                 allow is {:.6} rad/s²",
                fb.min_max.accel
            )
        } else {
            format!(
                "moving the door needs |F| ≥ |K₃|/l3 with the closer and friction, the smallest \
                 peak |K₃| these splines allow is {:.6} N m",
                fb.min_max.accel * l.hinge_inertia + self.coulomb
            )
        };
        let reason = format!(
            "no {kind}-spline motion with n = {} keeps ‖F‖ ≤ F_max = {} N: {needs}, \
             so the smallest F_max that would do is {} N",
            self.map.segments(),
            num(l.fmax),
            round_up(min_fmax)
        );
        Some(PointStatus::Infeasible {
            reason,
            min_fmax: Some(min_fmax),
            torque_scale: None,
        })
    }
}

/// A force in N for a message, rounded up at 1e−4 N so that it does.
pub(super) fn round_up(f: f64) -> String {
    format!("{:.4}", (f * 1e4).ceil() / 1e4)
}

/// None for a usable solve, else why not.
pub(super) fn classify(rep: &SolveReport) -> Option<String> {
    if rep.cost.is_none() {
        return Some(format!("no finite cost: {}", rep.stop));
    }
    match &rep.stop {
        s if s.converged() => None,
        StopReason::LineSearchFailure(_)
            if rep.grad_norm.is_some_and(|g| g < ROUNDING_FLOOR_GRAD) =>
        {
            None
        }
        StopReason::MaxIterations => Some(format!(
            "iteration limit ({}) reached, gradient norm {:.2e}",
            rep.iterations,
            rep.grad_norm.unwrap_or(f64::NAN)
        )),
        other => Some(other.to_string()),
    }
}
