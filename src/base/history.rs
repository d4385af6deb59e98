//! Time histories of a solved motion: φ, φ̇, φ̈, τ, F (and the grasp's
//! moment) on a uniform grid that includes t = 0 and t = T, and their
//! peaks; optionally with the Sec. VII force limit applied at every
//! instant. For any arm.

use serde::{Serialize, Serializer};

use crate::dynamics::arm::{ArmModel, Sample};
use crate::dynamics::force_limit::ForceLimit;
use crate::dynamics::{Base, DoorState, LANES};
use crate::limits::constraint::Quantity;
use crate::motion::Trajectory;
use crate::numerics::golden_max;

/// One instant. `None` where the dynamics have no finite value there.
#[derive(Clone, Copy, Debug, Serialize, PartialEq)]
pub struct Instant<const N: usize> {
    pub t: f64,
    /// [φ, φ̇, φ̈].
    pub phi: [f64; 3],
    #[serde(serialize_with = "as_slice")]
    pub tau: Option<[f64; N]>,
    pub force: Option<[f64; 2]>,
    /// The grasp's moment on the leaf (a rigid grasp) [N m].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub moment: Option<f64>,
    /// θ, θ̇ and θ̈ (θ1 in the world frame, wrapped to (−π, π]).
    #[serde(skip)]
    pub joints: Option<[[f64; N]; 3]>,
}

fn as_slice<S: Serializer, const N: usize>(v: &Option<[f64; N]>, s: S) -> Result<S::Ok, S::Error> {
    v.as_ref().map(|a| a.as_slice()).serialize(s)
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
/// one-sided limit (see [`crate::dynamics::one_sided`]).
pub fn sample_at<D: ArmModel<N>, const N: usize>(
    d: &D,
    traj: &Trajectory,
    base: Base,
    duration: f64,
    t: f64,
) -> Sample<N> {
    let e = traj.eval(t);
    let s = [e[0], e[1], e[2]];
    if t == 0.0 || t == duration {
        // At a stretched end the regular formulas are 0/0 (or rounding noise).
        let phi4 = fourth_derivative_at_end(traj, duration, t == duration);
        let at_rest = e[1].abs() + e[2].abs() + e[3].abs() <= 1e-9 * (1.0 + phi4.abs());
        if at_rest {
            if let Some(s) = d.end_sample(&s, phi4, &base) {
                return s;
            }
        }
    }
    d.sample(&s, &base)
}

/// The histories at `samples` uniform instants (at least 2), ends included.
pub fn history<D: ArmModel<N>, const N: usize>(
    d: &D,
    traj: &Trajectory,
    base: Base,
    duration: f64,
    samples: usize,
) -> Vec<Instant<N>> {
    history_with(d, traj, base, duration, samples, None)
}

/// [`history`] with the force-limited minimum-norm torque ‖F‖ ≤ `fmax`
/// (Sec. VII) at every instant; τ and F are `None` where no force within
/// the limit moves the door.
pub fn history_limited<D: ArmModel<N>, const N: usize>(
    d: &D,
    traj: &Trajectory,
    base: Base,
    duration: f64,
    samples: usize,
    fmax: f64,
) -> Vec<Instant<N>> {
    history_with(d, traj, base, duration, samples, Some(fmax))
}

fn history_with<D: ArmModel<N>, const N: usize>(
    d: &D,
    traj: &Trajectory,
    base: Base,
    duration: f64,
    samples: usize,
    fmax: Option<f64>,
) -> Vec<Instant<N>> {
    let at = Instants::new(d, traj, base, duration, fmax);
    let samples = samples.max(2);
    (0..samples)
        .map(|k| at.at(duration * k as f64 / (samples - 1) as f64))
        .collect()
}

/// The history at any instant (the free or force-limited sample).
pub struct Instants<'a, D: ArmModel<N>, const N: usize> {
    d: &'a D,
    traj: &'a Trajectory,
    base: Base,
    duration: f64,
    limit: Option<ForceLimit>,
}

fn finite<const K: usize>(v: [f64; K]) -> Option<[f64; K]> {
    v.iter().all(|x| x.is_finite()).then_some(v)
}

impl<'a, D: ArmModel<N>, const N: usize> Instants<'a, D, N> {
    /// `fmax`: the hand-force limit, applied where the arm chooses its
    /// torque under it ([`ArmModel::force_transform`]).
    pub fn new(
        d: &'a D,
        traj: &'a Trajectory,
        base: Base,
        duration: f64,
        fmax: Option<f64>,
    ) -> Self {
        let limit = fmax.filter(|_| d.force_transform()).map(|fmax| ForceLimit {
            fmax,
            l3: d.knob_distance(),
            hinge_inertia: d.hinge_inertia(),
        });
        Instants {
            d,
            traj,
            base,
            duration,
            limit,
        }
    }

    /// The instant t ∈ [0, T].
    pub fn at(&self, t: f64) -> Instant<N> {
        let e = self.traj.eval(t);
        let phi = [e[0], e[1], e[2]];
        let mut s = sample_at(self.d, self.traj, self.base, self.duration, t);
        if let Some(l) = &self.limit {
            let (lim, excess) = self.d.limited(&s, &phi, l);
            s = lim;
            if excess > 0.0 {
                s.tau = [f64::NAN; N];
                s.force = [f64::NAN; 2];
            }
        }
        let joints = [s.theta, s.theta_d, s.theta_dd];
        Instant {
            t,
            phi,
            tau: finite(s.tau),
            force: finite(s.force),
            moment: s.moment.filter(|m| m.is_finite()),
            joints: joints
                .iter()
                .all(|v| finite(*v).is_some())
                .then_some(joints),
        }
    }

    /// `at(t).tau` at each of `ts`, the interior instants of a motion
    /// without a force limit through the batched kernel (the same bits:
    /// the kernel's lanes give the scalar's τ); a scan of thousands of
    /// instants costs a third less.
    pub fn taus(&self, ts: &[f64]) -> Vec<Option<[f64; N]>> {
        if self.limit.is_some() {
            return ts.iter().map(|&t| self.at(t).tau).collect();
        }
        let mut out = vec![None; ts.len()];
        let mut lane = 0;
        let mut which = [0usize; LANES];
        let mut states = [[0.0; 3]; LANES];
        let flush = |out: &mut [Option<[f64; N]>],
                     n: usize,
                     which: &[usize; LANES],
                     states: &[DoorState; LANES]| {
            let k = self.d.torque_states(states, &self.base);
            for l in 0..n {
                out[which[l]] = finite(k[l]);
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

    /// The values of `q` at each of `ts`, instant by instant, into `out`;
    /// false where one is not finite (what a path constraint verifies).
    pub fn values(&self, q: Quantity, ts: &[f64], out: &mut [f64]) -> bool {
        let len = q.len(N);
        match q {
            // A lone instant (a golden-section search's) is one scalar
            // sample, not a batch of copies.
            Quantity::Torque if ts.len() == 1 => {
                let Some(tau) = self.at(ts[0]).tau else {
                    return false;
                };
                out[..len].copy_from_slice(&tau);
            }
            Quantity::Torque => {
                for (o, tau) in out.chunks_mut(len).zip(self.taus(ts)) {
                    let Some(tau) = tau else { return false };
                    o.copy_from_slice(&tau);
                }
            }
            Quantity::JointRate => {
                for (o, &t) in out.chunks_mut(len).zip(ts) {
                    let Some(j) = self.at(t).joints else {
                        return false;
                    };
                    o.copy_from_slice(&j[1]);
                }
            }
            Quantity::ForceNorm => {
                for (o, &t) in out.iter_mut().zip(ts) {
                    let Some(f) = self.at(t).force else {
                        return false;
                    };
                    *o = f[0].hypot(f[1]);
                }
            }
        }
        true
    }

    /// [`peaks`] of `h` (a history of this motion on a uniform grid),
    /// each refined to the true maximum in t by golden-section search over
    /// the two sample intervals around it, so that it does not depend on
    /// the number of samples.
    pub fn refined_peaks(&self, h: &[Instant<N>]) -> Peaks {
        let coarse = peaks(h);
        let dt = if h.len() > 1 { h[1].t - h[0].t } else { 0.0 };
        let refine = |peak: Option<(f64, f64)>, f: &dyn Fn(&Instant<N>) -> Option<f64>| {
            let (v0, t0) = peak?;
            let (lo, hi) = ((t0 - dt).max(0.0), (t0 + dt).min(self.duration));
            let g = |t: f64| f(&self.at(t)).unwrap_or(f64::NEG_INFINITY);
            let (t, v) = golden_max(&g, lo, hi, 1e-12);
            Some(if v > v0 { (v, t) } else { (v0, t0) })
        };
        let norm = |i: &Instant<N>| i.force.map(|f| f[0].hypot(f[1]));
        let joints: Vec<Option<(f64, f64)>> = (0..N)
            .map(|k| {
                refine(coarse.joints[k], &|i: &Instant<N>| {
                    i.tau.map(|t| t[k].abs())
                })
            })
            .collect();
        let moment = refine(coarse.moment, &|i: &Instant<N>| i.moment.map(f64::abs));
        Peaks {
            force: refine(coarse.force, &norm),
            torque: largest(&joints),
            joints,
            moment,
        }
    }
}

/// Peaks over a history: max ‖F‖, max |τ_i|, max |moment|, and where.
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct Peaks {
    /// max ‖F‖ [N] and its time.
    pub force: Option<(f64, f64)>,
    /// max over i and t of |τ_i| [N m] (the largest joint torque) and its time.
    pub torque: Option<(f64, f64)>,
    /// max over t of each |τ_i| [N m], and its time.
    pub joints: Vec<Option<(f64, f64)>>,
    /// max over t of the grasp's |moment| [N m] (a rigid grasp), and when.
    pub moment: Option<(f64, f64)>,
}

/// The largest of per-joint peaks (the first on a tie).
fn largest(joints: &[Option<(f64, f64)>]) -> Option<(f64, f64)> {
    joints
        .iter()
        .flatten()
        .fold(None, |best: Option<(f64, f64)>, &p| {
            Some(match best {
                Some(b) if p.0 <= b.0 => b,
                _ => p,
            })
        })
}

/// The peaks among the samples of a history.
pub fn peaks<const N: usize>(h: &[Instant<N>]) -> Peaks {
    let mut force: Option<(f64, f64)> = None;
    let mut moment: Option<(f64, f64)> = None;
    let mut joints: Vec<Option<(f64, f64)>> = vec![None; N];
    let more = |m: &mut Option<(f64, f64)>, v: f64, t: f64| {
        if m.is_none_or(|(b, _)| v > b) {
            *m = Some((v, t));
        }
    };
    for i in h {
        if let Some(f) = i.force {
            more(&mut force, f[0].hypot(f[1]), i.t);
        }
        if let Some(m) = i.moment {
            more(&mut moment, m.abs(), i.t);
        }
        if let Some(t) = i.tau {
            for (j, v) in joints.iter_mut().zip(t) {
                more(j, v.abs(), i.t);
            }
        }
    }
    Peaks {
        force,
        torque: largest(&joints),
        joints,
        moment,
    }
}

/// CSV text: t, φ, φ̇, φ̈, τ1 … τN, F1, F2 (and the grasp's moment where
/// the grasp has one), then the joints θ1 … θN, θ̇1 … θ̇N, θ̈1 … θ̈N (θ1
/// unwrapped along the history, so it has no 2π jumps); an empty field
/// where no finite value exists.
pub fn to_csv<const N: usize>(h: &[Instant<N>]) -> String {
    let with_moment = h.iter().any(|i| i.moment.is_some());
    let names = |stem: &str| -> String {
        (1..=N)
            .map(|k| format!("{stem}{k}"))
            .collect::<Vec<_>>()
            .join(",")
    };
    let joint_names = |suffix: &str| -> String {
        (1..=N)
            .map(|k| format!("theta{k}{suffix}"))
            .collect::<Vec<_>>()
            .join(",")
    };
    let mut out = format!(
        "t,phi,phi_d,phi_dd,{},F1,F2{},{},{},{}\n",
        names("tau"),
        if with_moment { ",moment" } else { "" },
        joint_names(""),
        joint_names("_d"),
        joint_names("_dd"),
    );
    let list = |v: Option<&[f64]>, n: usize| match v {
        Some(v) => v
            .iter()
            .map(|x| format!("{x:.12e}"))
            .collect::<Vec<_>>()
            .join(","),
        None => vec![""; n].join(","),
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
            let mut th = th;
            th[0] += turns * tau;
            [th, th_d, th_dd]
        });
        let joint = |k: usize| list(joints.as_ref().map(|j| j[k].as_slice()), N);
        let moment = match (with_moment, i.moment) {
            (false, _) => String::new(),
            (true, Some(m)) => format!(",{m:.12e}"),
            (true, None) => ",".to_owned(),
        };
        out.push_str(&format!(
            "{:.12e},{:.12e},{:.12e},{:.12e},{},{}{moment},{},{},{}\n",
            i.t,
            i.phi[0],
            i.phi[1],
            i.phi[2],
            list(i.tau.as_ref().map(|t| t.as_slice()), N),
            list(i.force.as_ref().map(|f| f.as_slice()), 2),
            joint(0),
            joint(1),
            joint(2)
        ));
    }
    out
}
