//! Time histories of a solved motion: φ, φ̇, φ̈, τ and F on a uniform grid
//! that includes t = 0 and t = T, and their peaks; optionally with the
//! Sec. VII force limit applied at every instant.

use serde::Serialize;

use crate::dynamics::{Base, Dynamics, Sample};
use crate::limits::force::lever;
use crate::limits::ForceLimit;
use crate::motion::Trajectory;
use crate::singular::one_sided::stretched_limit;

/// Relative stretch below which an end counts as singular for its limit.
const STRETCH_TOL: f64 = 1e-9;

/// One instant. `None` where the dynamics have no finite value there.
#[derive(Clone, Copy, Debug, Serialize, PartialEq)]
pub struct Instant {
    pub t: f64,
    /// [φ, φ̇, φ̈].
    pub phi: [f64; 3],
    pub tau: Option<[f64; 2]>,
    pub force: Option<[f64; 2]>,
}

/// φ⁽⁴⁾ at t = 0 (`end` false) or t = T (`end` true).
pub fn fourth_derivative_at_end(traj: &Trajectory, duration: f64, end: bool) -> f64 {
    let c = traj.coefficients();
    let h = duration / c.len() as f64;
    match (end, c.first(), c.last()) {
        (false, Some(p), _) => 24.0 * p[4],
        (true, _, Some(p)) => 24.0 * p[4] + 120.0 * p[5] * h,
        _ => f64::NAN,
    }
}

/// The sample at t, or at an end where the arm is stretched at rest, its
/// one-sided limit (see [`crate::singular::one_sided`]).
pub fn sample_at<D: Dynamics>(
    d: &D,
    traj: &Trajectory,
    base: Base,
    duration: f64,
    t: f64,
) -> Sample {
    let e = traj.eval(t);
    if t == 0.0 || t == duration {
        // At a stretched end the regular formulas are 0/0 (or rounding noise).
        let phi4 = fourth_derivative_at_end(traj, duration, t == duration);
        let at_rest = e[1].abs() + e[2].abs() + e[3].abs() <= 1e-9 * (1.0 + phi4.abs());
        if at_rest {
            if let Some(s) = stretched_limit(d, &base, e[0], phi4, STRETCH_TOL) {
                return s;
            }
        }
    }
    d.sample(&[e[0], e[1], e[2]], &base)
}

/// The histories at `samples` uniform instants (at least 2), ends included.
pub fn history<D: Dynamics>(
    d: &D,
    traj: &Trajectory,
    base: Base,
    duration: f64,
    samples: usize,
) -> Vec<Instant> {
    history_with(d, traj, base, duration, samples, None)
}

/// [`history`] with the force-limited minimum-norm torque ‖F‖ ≤ `fmax`
/// (Sec. VII) at every instant; τ and F are `None` where no force within
/// the limit moves the door.
pub fn history_limited<D: Dynamics>(
    d: &D,
    traj: &Trajectory,
    base: Base,
    duration: f64,
    samples: usize,
    fmax: f64,
) -> Vec<Instant> {
    history_with(d, traj, base, duration, samples, Some(fmax))
}

fn history_with<D: Dynamics>(
    d: &D,
    traj: &Trajectory,
    base: Base,
    duration: f64,
    samples: usize,
    fmax: Option<f64>,
) -> Vec<Instant> {
    let limit = fmax.map(|f| ForceLimit::new(f, d.lengths(), d.hinge_inertia()));
    let samples = samples.max(2);
    (0..samples)
        .map(|k| {
            let t = duration * k as f64 / (samples - 1) as f64;
            let e = traj.eval(t);
            let phi = [e[0], e[1], e[2]];
            let mut s = sample_at(d, traj, base, duration, t);
            if let Some(l) = &limit {
                let u = lever(&d.jacobian(&s.theta), phi[0]);
                let (lim, excess) = l.apply_value(phi[0], &s, u, d.door_load(&phi));
                s = lim;
                if excess > 0.0 {
                    s.tau = [f64::NAN; 2];
                    s.force = [f64::NAN; 2];
                }
            }
            let finite = |v: [f64; 2]| v.iter().all(|x| x.is_finite()).then_some(v);
            Instant {
                t,
                phi,
                tau: finite(s.tau),
                force: finite(s.force),
            }
        })
        .collect()
}

/// Peaks over a history: max ‖F‖, max |τ_i|, and where.
#[derive(Clone, Copy, Debug, Serialize, PartialEq)]
pub struct Peaks {
    /// max ‖F‖ [N] and its time.
    pub force: Option<(f64, f64)>,
    /// max over i and t of |τ_i| [N m] and its time.
    pub torque: Option<(f64, f64)>,
}

pub fn peaks(h: &[Instant]) -> Peaks {
    let mut force: Option<(f64, f64)> = None;
    let mut torque: Option<(f64, f64)> = None;
    for i in h {
        if let Some(f) = i.force {
            let n = f[0].hypot(f[1]);
            if force.is_none_or(|(m, _)| n > m) {
                force = Some((n, i.t));
            }
        }
        if let Some(t) = i.tau {
            let n = t[0].abs().max(t[1].abs());
            if torque.is_none_or(|(m, _)| n > m) {
                torque = Some((n, i.t));
            }
        }
    }
    Peaks { force, torque }
}

/// CSV text: t, φ, φ̇, φ̈, τ1, τ2, F1, F2; an empty field where no finite
/// value exists.
pub fn to_csv(h: &[Instant]) -> String {
    let mut out = String::from("t,phi,phi_d,phi_dd,tau1,tau2,F1,F2\n");
    let pair = |v: Option<[f64; 2]>| match v {
        Some([a, b]) => format!("{a:.12e},{b:.12e}"),
        None => ",".to_owned(),
    };
    for i in h {
        out.push_str(&format!(
            "{:.12e},{:.12e},{:.12e},{:.12e},{},{}\n",
            i.t,
            i.phi[0],
            i.phi[1],
            i.phi[2],
            pair(i.tau),
            pair(i.force)
        ));
    }
    out
}
