//! The arm's torque limits |τ_i(t)| ≤ m_i on all of [0, T] (the real-arms
//! issue). τ is the minimum-norm torque (force-limited under Sec. VII), a
//! nonlinear function of the motion at each instant, so the limit is held
//! at chosen instants by a log barrier whose instants grow by exchange
//! (each run adds the local maxima of |τ_i|/m_i between them), and a
//! solution is verified on [`VERIFY_SAMPLES`] uniform instants plus a
//! local maximisation around each sampled peak.
//!
//! The torque scale of a motion is s = max_t max_i |τ_i(t)|/m_i; the
//! smallest s any motion allows ([`min_scale`]) says how much torque the
//! door needs from a base: below 1 the limits leave 1 − s to spare, above
//! 1 no motion opens the door within them.

// Negated comparisons are deliberate: NaN must fail them.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use serde::Serialize;

use crate::base::history::Instants;
use crate::cost::Cost;
use crate::dynamics::{Base, Dynamics, Kernel};
use crate::motion::quadrature::Rule;
use crate::motion::{NodeMaps, SplineMap, Subspace, Trajectory};
use crate::numerics::golden_max;

/// Uniform instants of the final check (t = 0 and T included).
pub const VERIFY_SAMPLES: usize = 20001;
/// Relative slack of the final check.
pub const VERIFY_SLACK: f64 = 1e-9;
/// Uniform barrier instants per piece at the start.
pub const START_PER_PIECE: usize = 16;

/// A local maximum of |τ_i(t)|/m_i: (t, joint index, ratio).
pub type LocalMax = (f64, usize, f64);
/// The local maxima of y's motion, largest first; None where the model has
/// no finite torque.
pub type MaximaFn<'a> = &'a dyn Fn(&[f64]) -> Option<Vec<LocalMax>>;

/// The largest torque ratio of a motion, and where.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct TorquePeak {
    /// max_t max_i |τ_i(t)|/m_i.
    pub ratio: f64,
    /// The joint (1 or 2) and the instant [s].
    pub joint: u8,
    pub t: f64,
}

/// |τ_i(t)|/m_i of a concrete motion at the uniform samples and at the
/// local maxima between them, refined by golden-section search: the local
/// maxima (t, joint index, ratio), largest first. None where τ is not
/// finite somewhere sampled.
pub fn local_maxima<D: Dynamics>(
    at: &Instants<'_, D>,
    duration: f64,
    samples: usize,
    max: [f64; 2],
) -> Option<Vec<LocalMax>> {
    let n = samples.max(3);
    let dt = duration / (n - 1) as f64;
    let ratio = |t: f64, k: usize| at.at(t).tau.map(|tau| tau[k].abs() / max[k]);
    let mut vals = vec![[0.0; 2]; n];
    for (j, v) in vals.iter_mut().enumerate() {
        let tau = at.at(j as f64 * dt).tau?;
        *v = [tau[0].abs() / max[0], tau[1].abs() / max[1]];
    }
    let mut out = Vec::new();
    #[allow(clippy::needless_range_loop)]
    for k in 0..2 {
        for j in 0..n {
            let v = vals[j][k];
            let left = j == 0 || vals[j - 1][k] <= v;
            let right = j + 1 == n || vals[j + 1][k] <= v;
            if !(left && right) {
                continue;
            }
            let t0 = j as f64 * dt;
            let (lo, hi) = ((t0 - dt).max(0.0), (t0 + dt).min(duration));
            let g = |t: f64| ratio(t, k).unwrap_or(f64::NEG_INFINITY);
            // 1e-8 s in t: the value is flat to second order there.
            let (t, r) = golden_max(&g, lo, hi, 1e-8);
            out.push(if r > v { (t, k, r) } else { (t0, k, v) });
        }
    }
    out.sort_by(|a, b| b.2.total_cmp(&a.2));
    Some(out)
}

/// The verified peak of a concrete motion: [`VERIFY_SAMPLES`] uniform
/// instants and a local maximisation around each sampled peak.
pub fn peak<D: Dynamics>(
    d: &D,
    traj: &Trajectory,
    base: Base,
    duration: f64,
    fmax: Option<f64>,
    max: [f64; 2],
) -> Option<TorquePeak> {
    let at = Instants::new(d, traj, base, duration, fmax);
    let m = local_maxima(&at, duration, VERIFY_SAMPLES, max)?;
    m.first().map(|&(t, k, ratio)| TorquePeak {
        ratio,
        joint: k as u8 + 1,
        t,
    })
}

/// The barrier's instants: the motion's state there as an affine map of
/// y, so τ and ∂τ/∂y come from one batched kernel pass.
#[derive(Clone, Debug)]
pub struct TorqueSamples {
    pub times: Vec<f64>,
    pub maps: NodeMaps,
    pub max: [f64; 2],
}

impl TorqueSamples {
    /// `per_piece` + 1 uniform instants on every piece.
    pub fn uniform(map: &SplineMap, sub: &Subspace, per_piece: usize, max: [f64; 2]) -> Self {
        let n = map.segments();
        let k = per_piece.max(1);
        let times: Vec<f64> = (0..=n * k)
            .map(|j| map.duration() * j as f64 / (n * k) as f64)
            .collect();
        Self::at(map, sub, times, max)
    }

    /// At the given instants.
    pub fn at(map: &SplineMap, sub: &Subspace, times: Vec<f64>, max: [f64; 2]) -> Self {
        let rule = Rule {
            w: vec![0.0; times.len()],
            t: times.clone(),
            parts: Vec::new(),
        };
        TorqueSamples {
            maps: NodeMaps::new(map, sub, &rule),
            times,
            max,
        }
    }

    /// With the instants `more` (those not already there) added.
    pub fn with(&self, map: &SplineMap, sub: &Subspace, more: &[f64]) -> Self {
        let mut times = self.times.clone();
        for &t in more {
            if !times.iter().any(|u| (u - t).abs() < 1e-12 * map.duration()) {
                times.push(t);
            }
        }
        Self::at(map, sub, times, self.max)
    }

    pub fn len(&self) -> usize {
        self.times.len()
    }
    pub fn is_empty(&self) -> bool {
        self.times.is_empty()
    }

    /// The cost's model at these instants (the same base, window and force
    /// limit as `cost`).
    fn at_instants<'a, K: Kernel>(&'a self, cost: &Cost<'a, K>) -> Cost<'a, K> {
        Cost {
            kernel: cost.kernel,
            base: cost.base,
            maps: &self.maps,
            window: cost.window,
            limit: cost.limit,
        }
    }

    /// max_j max_i |τ_i(t_j)|/m_i, None off the window.
    pub fn ratio<K: Kernel>(&self, cost: &Cost<'_, K>, y: &[f64]) -> Option<f64> {
        let c = self.at_instants(cost);
        let mut r = 0.0f64;
        c.torque_grads(y, |_, g| {
            r = r
                .max(g.tau[0].abs() / self.max[0])
                .max(g.tau[1].abs() / self.max[1]);
        })?;
        r.is_finite().then_some(r)
    }

    /// The barrier B = −Σ_j Σ_i ln((z m_i − τ_i)/(z m_i)) + ln((z m_i +
    /// τ_i)/(z m_i)) at scale z, ∂B/∂y into `grad` (overwritten) and ∂B/∂z;
    /// None unless every instant is strictly inside.
    pub fn barrier<K: Kernel>(
        &self,
        cost: &Cost<'_, K>,
        y: &[f64],
        z: f64,
        grad: &mut [f64],
    ) -> Option<(f64, f64)> {
        let c = self.at_instants(cost);
        grad.iter_mut().for_each(|g| *g = 0.0);
        let (mut b, mut bz) = (0.0, 0.0);
        let mut inside = true;
        c.torque_grads(y, |q, g| {
            for i in 0..2 {
                let zm = z * self.max[i];
                let (up, down) = (zm - g.tau[i], zm + g.tau[i]);
                if !(up > 0.0 && down > 0.0) {
                    inside = false;
                    return;
                }
                b -= (up / zm).ln() + (down / zm).ln();
                // ∂/∂z of −ln(zm − τ) − ln(zm + τ) + 2 ln(zm).
                bz += -self.max[i] / up - self.max[i] / down + 2.0 / z;
                let w = 1.0 / up - 1.0 / down;
                for r in 0..3 {
                    let f = w * g.d_tau[i][r];
                    for (gy, l) in grad.iter_mut().zip(self.maps.row(q, r)) {
                        *gy += f * l;
                    }
                }
            }
        })?;
        (inside && b.is_finite()).then_some((b, bz))
    }

    /// The Gauss–Newton Hessian of the barrier in y at scale 1,
    /// Σ (1/(m − τ)² + 1/(m + τ)²) ∂τ/∂y ∂τ/∂yᵀ (row-major).
    pub fn hessian<K: Kernel>(&self, cost: &Cost<'_, K>, y: &[f64]) -> Option<Vec<f64>> {
        let c = self.at_instants(cost);
        let d = self.maps.dim();
        let mut h = vec![0.0; d * d];
        let mut a = vec![0.0; d];
        let mut inside = true;
        c.torque_grads(y, |q, g| {
            for i in 0..2 {
                let m = self.max[i];
                let (up, down) = (m - g.tau[i], m + g.tau[i]);
                if !(up > 0.0 && down > 0.0) {
                    inside = false;
                    return;
                }
                let w = 1.0 / (up * up) + 1.0 / (down * down);
                a.iter_mut().for_each(|v| *v = 0.0);
                for r in 0..3 {
                    for (v, l) in a.iter_mut().zip(self.maps.row(q, r)) {
                        *v += g.d_tau[i][r] * l;
                    }
                }
                for r in 0..d {
                    for s in 0..d {
                        h[r * d + s] += w * a[r] * a[s];
                    }
                }
            }
        })?;
        inside.then_some(h)
    }

    /// Rows of the linearised min–max at y: |τ_i(t_j) + ∂τ_i/∂y (y′ − y)|
    /// /m_i ≤ z as |a·y′ + b| ≤ z (rows of length dim).
    pub fn linearised<K: Kernel>(
        &self,
        cost: &Cost<'_, K>,
        y: &[f64],
    ) -> Option<(Vec<f64>, Vec<f64>)> {
        let c = self.at_instants(cost);
        let d = self.maps.dim();
        let (mut a, mut b) = (Vec::new(), Vec::new());
        c.torque_grads(y, |q, g| {
            for i in 0..2 {
                let mut row = vec![0.0; d];
                for r in 0..3 {
                    for (v, l) in row.iter_mut().zip(self.maps.row(q, r)) {
                        *v += g.d_tau[i][r] * l / self.max[i];
                    }
                }
                let at = crate::motion::spline::dot(&row, y);
                b.push(g.tau[i] / self.max[i] - at);
                a.extend(row);
            }
        })?;
        Some((a, b))
    }
}
