//! Time histories of a solved motion: φ, φ̇, φ̈, τ and F on a uniform grid
//! that includes t = 0 and t = T, and their peaks; optionally with the
//! Sec. VII force limit applied at every instant.

use serde::Serialize;

use crate::dynamics::{Base, DoorState, Dynamics, Sample, LANES};
use crate::limits::force::lever;
use crate::limits::ForceLimit;
use crate::motion::Trajectory;
use crate::numerics::golden_max;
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
    /// θ, θ̇ and θ̈ (θ1 in the world frame, wrapped to (−π, π]).
    #[serde(skip)]
    pub joints: Option<[[f64; 2]; 3]>,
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
    let at = Instants::new(d, traj, base, duration, fmax);
    let samples = samples.max(2);
    (0..samples)
        .map(|k| at.at(duration * k as f64 / (samples - 1) as f64))
        .collect()
}

/// The history at any instant (the free or force-limited sample).
pub struct Instants<'a, D: Dynamics> {
    d: &'a D,
    traj: &'a Trajectory,
    base: Base,
    duration: f64,
    limit: Option<ForceLimit>,
}

impl<'a, D: Dynamics> Instants<'a, D> {
    pub fn new(
        d: &'a D,
        traj: &'a Trajectory,
        base: Base,
        duration: f64,
        fmax: Option<f64>,
    ) -> Self {
        let limit = fmax.map(|f| ForceLimit::new(f, d.lengths(), d.hinge_inertia()));
        Instants {
            d,
            traj,
            base,
            duration,
            limit,
        }
    }

    /// The instant t ∈ [0, T].
    pub fn at(&self, t: f64) -> Instant {
        let d = self.d;
        let e = self.traj.eval(t);
        let phi = [e[0], e[1], e[2]];
        let mut s = sample_at(d, self.traj, self.base, self.duration, t);
        if let Some(l) = &self.limit {
            let u = lever(&d.jacobian(&s.theta), phi[0]);
            let (lim, excess) = l.apply_value(phi[0], &s, u, d.door_load(&phi));
            s = lim;
            if excess > 0.0 {
                s.tau = [f64::NAN; 2];
                s.force = [f64::NAN; 2];
            }
        }
        let finite = |v: [f64; 2]| v.iter().all(|x| x.is_finite()).then_some(v);
        let joints = [s.theta, s.theta_d, s.theta_dd];
        Instant {
            t,
            phi,
            tau: finite(s.tau),
            force: finite(s.force),
            joints: joints
                .iter()
                .all(|v| finite(*v).is_some())
                .then_some(joints),
        }
    }

    /// `at(t).tau` at each of `ts`, the interior instants of a motion
    /// without a force limit through the batched kernel (the same bits:
    /// the generated `torque_force` gives the kernel's τ, and its lanes the
    /// scalar's); a scan of thousands of instants costs a third less.
    pub fn taus(&self, ts: &[f64]) -> Vec<Option<[f64; 2]>> {
        if self.limit.is_some() {
            return ts.iter().map(|&t| self.at(t).tau).collect();
        }
        let finite = |v: [f64; 2]| v.iter().all(|x| x.is_finite()).then_some(v);
        let mut out = vec![None; ts.len()];
        let mut lane = 0;
        let mut which = [0usize; LANES];
        let mut states = [[0.0; 3]; LANES];
        let flush = |out: &mut [Option<[f64; 2]>],
                     n: usize,
                     which: &[usize; LANES],
                     states: &[DoorState; LANES]| {
            let k = self.d.torque_force_states(states, &self.base);
            for l in 0..n {
                out[which[l]] = finite(k[l].tau);
            }
        };
        for (i, &t) in ts.iter().enumerate() {
            // The ends go through `at` (its rest rules there).
            if t == 0.0 || t == self.duration {
                out[i] = self.at(t).tau;
                continue;
            }
            let e = self.traj.eval(t);
            which[lane] = i;
            states[lane] = [e[0], e[1], e[2]];
            lane += 1;
            if lane == LANES {
                flush(&mut out, LANES, &which, &states);
                lane = 0;
            }
        }
        if lane > 0 {
            // The unused lanes repeat the last state.
            for l in lane..LANES {
                states[l] = states[lane - 1];
            }
            flush(&mut out, lane, &which, &states);
        }
        out
    }

    /// [`peaks`] of `h` (a history of this motion on a uniform grid),
    /// each refined to the true maximum in t by golden-section search over
    /// the two sample intervals around it, so that it does not depend on
    /// the number of samples.
    pub fn refined_peaks(&self, h: &[Instant]) -> Peaks {
        let coarse = peaks(h);
        let dt = if h.len() > 1 { h[1].t - h[0].t } else { 0.0 };
        let refine = |peak: Option<(f64, f64)>, f: &dyn Fn(&Instant) -> Option<f64>| {
            let (v0, t0) = peak?;
            let (lo, hi) = ((t0 - dt).max(0.0), (t0 + dt).min(self.duration));
            let g = |t: f64| f(&self.at(t)).unwrap_or(f64::NEG_INFINITY);
            let (t, v) = golden_max(&g, lo, hi, 1e-12);
            Some(if v > v0 { (v, t) } else { (v0, t0) })
        };
        let norm = |i: &Instant| i.force.map(|f| f[0].hypot(f[1]));
        let joint = |k: usize| move |i: &Instant| i.tau.map(|t| t[k].abs());
        let joints = [
            refine(coarse.joints[0], &joint(0)),
            refine(coarse.joints[1], &joint(1)),
        ];
        let torque = match (joints[0], joints[1]) {
            (Some(a), Some(b)) => Some(if b.0 > a.0 { b } else { a }),
            (a, b) => a.or(b),
        };
        Peaks {
            force: refine(coarse.force, &norm),
            torque,
            joints,
        }
    }
}

/// Peaks over a history: max ‖F‖, max |τ_i|, and where.
#[derive(Clone, Copy, Debug, Serialize, PartialEq)]
pub struct Peaks {
    /// max ‖F‖ [N] and its time.
    pub force: Option<(f64, f64)>,
    /// max over i and t of |τ_i| [N m] (the largest joint torque) and its time.
    pub torque: Option<(f64, f64)>,
    /// max over t of |τ_1| and of |τ_2| [N m], and their times.
    pub joints: [Option<(f64, f64)>; 2],
}

/// The peaks among the samples of a history.
pub fn peaks(h: &[Instant]) -> Peaks {
    let mut force: Option<(f64, f64)> = None;
    let mut joints: [Option<(f64, f64)>; 2] = [None; 2];
    let more = |m: &mut Option<(f64, f64)>, v: f64, t: f64| {
        if m.is_none_or(|(b, _)| v > b) {
            *m = Some((v, t));
        }
    };
    for i in h {
        if let Some(f) = i.force {
            more(&mut force, f[0].hypot(f[1]), i.t);
        }
        if let Some(t) = i.tau {
            more(&mut joints[0], t[0].abs(), i.t);
            more(&mut joints[1], t[1].abs(), i.t);
        }
    }
    let torque = match (joints[0], joints[1]) {
        (Some(a), Some(b)) => Some(if b.0 > a.0 { b } else { a }),
        (a, b) => a.or(b),
    };
    Peaks {
        force,
        torque,
        joints,
    }
}

/// CSV text: t, φ, φ̇, φ̈, τ1, τ2, F1, F2, then the joints θ1, θ2, θ̇1, θ̇2,
/// θ̈1, θ̈2 (θ1 unwrapped along the history, so it has no 2π jumps); an
/// empty field where no finite value exists.
pub fn to_csv(h: &[Instant]) -> String {
    let mut out = String::from(
        "t,phi,phi_d,phi_dd,tau1,tau2,F1,F2,theta1,theta2,theta1_d,theta2_d,theta1_dd,theta2_dd\n",
    );
    let pair = |v: Option<[f64; 2]>| match v {
        Some([a, b]) => format!("{a:.12e},{b:.12e}"),
        None => ",".to_owned(),
    };
    let mut turns = 0.0;
    let mut last: Option<f64> = None;
    for i in h {
        let joints = i.joints.map(|[th, th_d, th_dd]| {
            let tau = std::f64::consts::TAU;
            if let Some(prev) = last {
                turns += ((prev - th[0]) / tau).round();
            }
            last = Some(th[0]);
            [[th[0] + turns * tau, th[1]], th_d, th_dd]
        });
        let joint = |k: usize| pair(joints.map(|j| j[k]));
        out.push_str(&format!(
            "{:.12e},{:.12e},{:.12e},{:.12e},{},{},{},{},{}\n",
            i.t,
            i.phi[0],
            i.phi[1],
            i.phi[2],
            pair(i.tau),
            pair(i.force),
            joint(0),
            joint(1),
            joint(2)
        ));
    }
    out
}
