//! Limits on a quantity of the arm at each instant, |q_k(t)| ≤ m_k on all
//! of [0, T]: the torques (the real-arms issue), the joint speeds, the
//! hand's force where the grasp has no closed-form force limit. q is a
//! nonlinear function of the motion at each instant, so the limit is held
//! at chosen instants by a log barrier whose instants grow by exchange
//! (each run adds the local maxima of |q_k|/m_k between them), and a
//! solution is verified on [`VERIFY_SAMPLES`] uniform instants plus a
//! local maximisation around each sampled peak.
//!
//! The ratio of a motion is r = max_t max_k |q_k(t)|/m_k; the smallest r
//! any motion allows ([`super::torque_scale::min_scale`]) says how much of
//! the limits a base needs: below 1 they leave 1 − r to spare, above 1 no
//! motion meets them. For the torques it is the torque scale.

// Negated comparisons are deliberate: NaN must fail them.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use serde::Serialize;

use crate::motion::quadrature::Rule;
use crate::motion::{NodeMaps, SplineMap, Subspace};

use super::constraint::{
    Barrier, NodeFn, PathConstraint, Probe, Quantity, EXCHANGE_TOL, WALL_SLACK,
};
use crate::numerics::{first_holding, golden_max};

/// The most values a quantity has at one instant (joints of an arm).
pub const MAX_VALUES: usize = 8;
/// Uniform instants of the final check (t = 0 and T included).
pub const VERIFY_SAMPLES: usize = 20001;
/// Relative slack of the final check.
pub const VERIFY_SLACK: f64 = 1e-9;
/// Uniform barrier instants per piece at the start.
pub const START_PER_PIECE: usize = 16;

/// A local maximum of |q_k(t)|/m_k: (t, value index, ratio).
pub type LocalMax = (f64, usize, f64);
/// The local maxima of y's motion, largest first; None where the model has
/// no finite value.
pub type MaximaFn<'a> = &'a dyn Fn(&[f64]) -> Option<Vec<LocalMax>>;

/// The largest ratio of a motion, and where.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Peak {
    /// max_t max_k |q_k(t)|/m_k.
    pub ratio: f64,
    /// The value (joint 1, 2, …: numbered, not indexed) and the instant [s].
    pub joint: u8,
    pub t: f64,
}

/// A concrete motion's quantity at the instants `ts` [s]: its values, in
/// order, instant by instant, into `out`; false where one is not finite.
pub type ValuesAt<'a> = &'a dyn Fn(&[f64], &mut [f64]) -> bool;

/// |q_k(t)|/m_k of a concrete motion (`values` at any instants) at the
/// uniform samples and at the local maxima between them, refined by
/// golden-section search: the local maxima (t, index, ratio), largest
/// first. None where q is not finite somewhere sampled.
pub fn local_maxima(
    values: ValuesAt<'_>,
    duration: f64,
    samples: usize,
    max: &[f64],
) -> Option<Vec<LocalMax>> {
    let (n, len) = (samples.max(3), max.len());
    assert!(len <= MAX_VALUES, "at most {MAX_VALUES} values per instant");
    let dt = duration / (n - 1) as f64;
    let ratio = |t: f64, k: usize| {
        let mut v = [0.0; MAX_VALUES];
        values(&[t], &mut v[..len]).then(|| v[k].abs() / max[k])
    };
    let times: Vec<f64> = (0..n).map(|j| j as f64 * dt).collect();
    let mut vals = vec![0.0; n * len];
    if !values(&times, &mut vals) {
        return None;
    }
    for (j, v) in vals.iter_mut().enumerate() {
        *v = v.abs() / max[j % len];
    }
    let at = |j: usize, k: usize| vals[j * len + k];
    let mut out = Vec::new();
    for k in 0..len {
        for j in 0..n {
            let v = at(j, k);
            let left = j == 0 || at(j - 1, k) <= v;
            let right = j + 1 == n || at(j + 1, k) <= v;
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

/// The verified peak of a concrete motion (`values` at any instants):
/// [`VERIFY_SAMPLES`] uniform instants and a local maximisation around
/// each sampled peak.
pub fn peak(values: ValuesAt<'_>, duration: f64, max: &[f64]) -> Option<Peak> {
    let m = local_maxima(values, duration, VERIFY_SAMPLES, max)?;
    m.first().map(|&(t, k, ratio)| Peak {
        ratio,
        joint: k as u8 + 1,
        t,
    })
}

/// The barrier's instants: the motion's state there as an affine map of
/// y, so q and ∂q/∂y come from one batched kernel pass.
#[derive(Clone, Debug)]
pub struct InstantSamples {
    pub times: Vec<f64>,
    pub maps: NodeMaps,
    /// The quantity and its limits m_k, one per value.
    pub quantity: Quantity,
    pub max: Vec<f64>,
}

impl InstantSamples {
    /// `per_piece` + 1 uniform instants on every piece.
    pub fn uniform(
        map: &SplineMap,
        sub: &Subspace,
        per_piece: usize,
        (quantity, max): (Quantity, &[f64]),
    ) -> Self {
        let n = map.segments();
        let k = per_piece.max(1);
        let times: Vec<f64> = (0..=n * k)
            .map(|j| map.duration() * j as f64 / (n * k) as f64)
            .collect();
        Self::at(map, sub, times, (quantity, max))
    }

    /// At the given instants.
    pub fn at(
        map: &SplineMap,
        sub: &Subspace,
        times: Vec<f64>,
        (quantity, max): (Quantity, &[f64]),
    ) -> Self {
        let rule = Rule {
            w: vec![0.0; times.len()],
            t: times.clone(),
            parts: Vec::new(),
        };
        InstantSamples {
            maps: NodeMaps::new(map, sub, &rule),
            times,
            quantity,
            max: max.to_vec(),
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
        Self::at(map, sub, times, (self.quantity, &self.max))
    }

    pub fn len(&self) -> usize {
        self.times.len()
    }
    pub fn is_empty(&self) -> bool {
        self.times.is_empty()
    }

    /// max_j max_k |q_k(t_j)|/m_k, None off the window.
    pub fn ratio(&self, probe: &dyn Probe, y: &[f64]) -> Option<f64> {
        let mut r = 0.0f64;
        self.each(probe, y, &mut |_, v, _| {
            for (vk, m) in v.iter().zip(&self.max) {
                r = r.max(vk.abs() / m);
            }
        })?;
        r.is_finite().then_some(r)
    }

    /// `f(instant, q, ∂q/∂s)` at every instant.
    fn each(&self, probe: &dyn Probe, y: &[f64], f: &mut NodeFn<'_>) -> Option<()> {
        probe.node_values(self.quantity, &self.maps, y, f)
    }

    /// The barrier B = −Σ_j Σ_i ln((z m_i − q_i)/(z m_i)) + ln((z m_i +
    /// q_i)/(z m_i)) at scale z, ∂B/∂y into `grad` (overwritten) and ∂B/∂z;
    /// None unless every instant is strictly inside.
    pub fn barrier(
        &self,
        probe: &dyn Probe,
        y: &[f64],
        z: f64,
        grad: &mut [f64],
    ) -> Option<(f64, f64)> {
        grad.iter_mut().for_each(|g| *g = 0.0);
        let (mut b, mut bz) = (0.0, 0.0);
        let mut inside = true;
        self.each(probe, y, &mut |q, v, dv| {
            // ∂B/∂s at this instant, summed over the values first: one
            // pass over the node's rows instead of one per value.
            let mut c = [0.0; 3];
            for ((vi, dvi), &m) in v.iter().zip(dv).zip(&self.max) {
                let zm = z * m;
                let (up, down) = (zm - vi, zm + vi);
                if !(up > 0.0 && down > 0.0) {
                    inside = false;
                    return;
                }
                b -= (up / zm).ln() + (down / zm).ln();
                // ∂/∂z of −ln(zm − q) − ln(zm + q) + 2 ln(zm).
                bz += -m / up - m / down + 2.0 / z;
                let w = 1.0 / up - 1.0 / down;
                for (cr, dvr) in c.iter_mut().zip(dvi) {
                    *cr += w * dvr;
                }
            }
            for (r, cr) in c.iter().enumerate() {
                for (gy, l) in grad.iter_mut().zip(self.maps.row(q, r)) {
                    *gy += cr * l;
                }
            }
        })?;
        (inside && b.is_finite()).then_some((b, bz))
    }

    /// The Gauss–Newton Hessian of the barrier in y at scale 1,
    /// Σ (1/(m − q)² + 1/(m + q)²) ∂q/∂y ∂q/∂yᵀ (row-major).
    pub fn hessian(&self, probe: &dyn Probe, y: &[f64]) -> Option<Vec<f64>> {
        let d = self.maps.dim();
        let mut h = vec![0.0; d * d];
        let mut a = vec![0.0; d];
        let mut inside = true;
        self.each(probe, y, &mut |q, v, dv| {
            for ((vi, dvi), &m) in v.iter().zip(dv).zip(&self.max) {
                let (up, down) = (m - vi, m + vi);
                if !(up > 0.0 && down > 0.0) {
                    inside = false;
                    return;
                }
                let w = 1.0 / (up * up) + 1.0 / (down * down);
                a.iter_mut().for_each(|v| *v = 0.0);
                for (r, dvr) in dvi.iter().enumerate() {
                    for (v, l) in a.iter_mut().zip(self.maps.row(q, r)) {
                        *v += dvr * l;
                    }
                }
                for (ar, hr) in a.iter().zip(h.chunks_exact_mut(d)) {
                    for (as_, hrs) in a.iter().zip(hr) {
                        *hrs += w * ar * as_;
                    }
                }
            }
        })?;
        inside.then_some(h)
    }

    /// Rows of the linearised min–max at y: |q_i(t_j) + ∂q_i/∂y (y′ − y)|
    /// /m_i ≤ z as |a·y′ + b| ≤ z (rows of length dim).
    pub fn linearised(&self, probe: &dyn Probe, y: &[f64]) -> Option<(Vec<f64>, Vec<f64>)> {
        let d = self.maps.dim();
        let (mut a, mut b) = (Vec::new(), Vec::new());
        self.each(probe, y, &mut |q, v, dv| {
            for ((vi, dvi), &m) in v.iter().zip(dv).zip(&self.max) {
                let mut row = vec![0.0; d];
                for (r, dvr) in dvi.iter().enumerate() {
                    for (v, l) in row.iter_mut().zip(self.maps.row(q, r)) {
                        *v += dvr * l / m;
                    }
                }
                let at = crate::motion::spline::dot(&row, y);
                b.push(vi / m - at);
                a.extend(row);
            }
        })?;
        Some((a, b))
    }
}

/// At most this many of the largest local maxima join the instants per
/// exchange.
const EXCHANGE: usize = 8;

/// An instant limit as a path constraint: the barrier's first instants,
/// and the motion's local maxima of |q_k|/m_k (exactly, between any
/// instants) for the exchange and the restoration.
pub struct InstantBound<'a> {
    pub samples: InstantSamples,
    /// (t, value index, ratio) of y's motion, largest first; None where
    /// the model has no finite value.
    pub maxima: MaximaFn<'a>,
    pub map: &'a SplineMap,
    pub sub: &'a Subspace,
}

impl PathConstraint for InstantBound<'_> {
    fn holds(&self, probe: &dyn Probe, y: &[f64]) -> bool {
        self.samples
            .ratio(probe, y)
            .is_some_and(|r| r < 1.0 - WALL_SLACK)
    }

    fn barrier<'s>(&'s self, _probe: &dyn Probe, y0: &[f64]) -> Box<dyn Barrier + 's> {
        let more: Vec<f64> = (self.maxima)(y0)
            .unwrap_or_default()
            .iter()
            .take(EXCHANGE)
            .map(|m| m.0)
            .collect();
        Box::new(InstantBarrier {
            bound: self,
            samples: self.samples.with(self.map, self.sub, &more),
        })
    }
}

/// An instant limit's barrier: the instants, which grow by the motion's
/// largest local maxima.
struct InstantBarrier<'s> {
    bound: &'s InstantBound<'s>,
    samples: InstantSamples,
}

impl Barrier for InstantBarrier<'_> {
    fn value_grad(&self, probe: &dyn Probe, y: &[f64], grad: &mut [f64]) -> Option<f64> {
        self.samples.barrier(probe, y, 1.0, grad).map(|(b, _)| b)
    }

    fn hessian(&self, probe: &dyn Probe, y: &[f64]) -> Option<Vec<f64>> {
        self.samples.hessian(probe, y)
    }

    /// The largest local maxima join the instants. They may lie nearer the
    /// limit than the instants the run balanced, but then the motion moves
    /// towards the start until they are no more than halfway from those to
    /// the limit: the barrier stays moderate there, and the motion keeps
    /// what the run gained (the maxima move as the motion does, so a
    /// stricter target would undo every run).
    fn settle(&mut self, probe: &dyn Probe, y: &[f64], start: &[f64]) -> (Option<Vec<f64>>, bool) {
        let b = self.bound;
        let Some(maxima) = (b.maxima)(y) else {
            return (None, false);
        };
        let exact = maxima.first().map_or(0.0, |m| m.2);
        let sampled = self.samples.ratio(probe, y).unwrap_or(f64::INFINITY);
        let far = exact - sampled > EXCHANGE_TOL;
        let times: Vec<f64> = maxima.iter().take(EXCHANGE).map(|m| m.0).collect();
        self.samples = self.samples.with(b.map, b.sub, &times);
        let target = (sampled + 0.5 * (1.0 - sampled)).min(1.0 - WALL_SLACK);
        let ok = |y: &[f64]| self.samples.ratio(probe, y).is_some_and(|r| r <= target);
        if ok(y) {
            return (None, far);
        }
        let at = |lam: f64| -> Vec<f64> {
            y.iter()
                .zip(start)
                .map(|(a, b)| a + lam * (b - a))
                .collect()
        };
        (Some(at(first_holding(&|l| ok(&at(l)), 50))), far)
    }
}
