//! The motion a solve found, sampled for a report: its time histories
//! (with θ) on a uniform grid and their true peaks.

use crate::dynamics::arm::ArmModel;

use super::history::{history, history_limited, sample_at, Instant, Instants, Peaks};
use super::{BaseResult, BaseSolver, PointStatus};

/// A solved motion's time histories and peaks.
pub struct SolvedMotion<const N: usize> {
    pub history: Vec<Instant<N>>,
    /// θ at each instant of `history` (None where not finite).
    pub theta: Vec<Option<[f64; N]>>,
    pub peaks: Peaks,
}

impl<const N: usize> SolvedMotion<N> {
    /// The motion of an `ok` solve, or of the rest-enforced solve at a
    /// singular base, at `samples` instants (with the solver's force limit,
    /// if any); else why there is none.
    pub fn of<D: ArmModel<N>>(
        opt: &BaseSolver<'_, D, N>,
        r: &BaseResult,
        samples: usize,
    ) -> Result<SolvedMotion<N>, String> {
        let solved = match &r.status {
            PointStatus::Ok => true,
            PointStatus::Singular { rest_cost, .. } => rest_cost.is_some(),
            _ => false,
        };
        let rep = match (&r.report, solved) {
            (Some(rep), true) => rep,
            _ => return Err(format!("there is no solved motion ({})", r.status.label())),
        };
        let opt = opt.branch(r.elbow);
        let d = opt.dynamics();
        let fmax = opt.options().fmax;
        let traj = opt.trajectory(&rep.phi);
        let t = opt.spline().duration();
        let history = match fmax {
            Some(f) => history_limited(d, &traj, r.base(), t, samples, f),
            None => history(d, &traj, r.base(), t, samples),
        };
        let peaks = Instants::new(d, &traj, r.base(), t, fmax).refined_peaks(&history);
        let mut theta: Vec<Option<[f64; N]>> = history
            .iter()
            .map(|i| {
                let th = sample_at(d, &traj, r.base(), t, i.t).theta;
                th.iter().all(|v| v.is_finite()).then_some(th)
            })
            .collect();
        unwrap_angles(&mut theta);
        Ok(SolvedMotion {
            history,
            theta,
            peaks,
        })
    }
}

/// Makes each joint's angle continuous along the samples: θ1 comes from an
/// atan2 and jumps by 2π where the arm points along −x; each sample is
/// moved by the multiple of 2π nearest the last finite one.
pub fn unwrap_angles<const N: usize>(theta: &mut [Option<[f64; N]>]) {
    let tau = std::f64::consts::TAU;
    let mut last: Option<[f64; N]> = None;
    for th in theta.iter_mut().flatten() {
        if let Some(prev) = last {
            for k in 0..N {
                th[k] -= tau * ((th[k] - prev[k]) / tau).round();
            }
        }
        last = Some(*th);
    }
}
