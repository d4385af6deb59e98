//! One path constraint lo ≤ q(t) ≤ hi on a [`PathMap`], held on all of
//! [0, T]: its exact extremes, the instants of its barrier, and the dense
//! check of a solution. A side may be open (hi = ∞).
//!
//! The door stop 0 ≤ φ ≤ φ_T is two such bounds. φ sits on its bounds at
//! t = 0 and T by the boundary conditions (φ = φ̇ = 0 at 0, and at rest
//! φ̈ = φ⃛ = 0 too), so near the ends it is divided by the power of s (or
//! 1 − s) it vanishes with: on the first piece φ ≥ 0 ⇔ φ/s^m ≥ 0, a
//! polynomial that is positive at s = 0 for a door that opens, and the
//! barrier never meets a bound the motion touches by construction.

// Negated comparisons are deliberate: NaN must fail them.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use std::cell::RefCell;

use door_params::Mechanism;

use crate::motion::spline::{SplineMap, Trajectory};
use crate::motion::Subspace;

use super::constraint::{Barrier, PathConstraint, Probe, Row, EXCHANGE_TOL, WALL_SLACK};
use super::path::{PathMap, Samples};
use super::piece::{piece_enclosure, piece_extrema};

/// What a bound is, for messages.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BoundKind {
    /// |K₃| ≤ F_max l3 (less the dry friction), divided by I_h.
    Force,
    /// φ ≥ 0: the frame.
    Frame,
    /// φ ≤ φ_T: the task's end.
    Open,
}

/// lo ≤ q ≤ hi on the motions of one subspace.
#[derive(Clone, Debug)]
pub struct PathBound {
    pub map: PathMap,
    pub lo: f64,
    pub hi: f64,
    /// The barrier's unit: the half width, or φ_T for the door stop.
    pub scale: f64,
    pub kind: BoundKind,
}

/// p(s)/s^m for a p that vanishes m times at s = 0.
fn divide_at_start(p: &[f64; 6], m: usize) -> [f64; 6] {
    std::array::from_fn(|k| if k + m < 6 { p[k + m] } else { 0.0 })
}

/// p(s)/(1 − s)^m for a p that vanishes m times at s = 1: in u = 1 − s,
/// p = Σ d_j u^j with d_j = (−1)^j Σ_k C(k, j) c_k; drop d_0 … d_{m−1},
/// shift, and map back the same way.
fn divide_at_end(p: &[f64; 6], m: usize) -> [f64; 6] {
    let binom = crate::numerics::binomial;
    let flip = |c: &[f64; 6]| -> [f64; 6] {
        std::array::from_fn(|j| {
            let sign = if j % 2 == 0 { 1.0 } else { -1.0 };
            sign * (j..6).map(|k| binom(k, j) * c[k]).sum::<f64>()
        })
    };
    let d = flip(p);
    let q: [f64; 6] = std::array::from_fn(|j| if j + m < 6 { d[j + m] } else { 0.0 });
    flip(&q)
}

impl PathBound {
    /// The Sec. VII force limit as a bound on the motion. An instant admits
    /// a hand force within ‖F‖ ≤ F_max iff |K₃| ≤ F_max l3; with K₃ =
    /// I φ̈ + preload + stiffness φ + (damping + viscous) φ̇ + coulomb
    /// tanh(φ̇/ε) and |tanh| ≤ 1 this holds when
    /// |φ̈ + (stiffness φ + (damping + viscous) φ̇ + preload)/I| ≤
    /// (F_max l3 − coulomb)/I, affine in the motion. Exact for a door
    /// without dry friction; with it, conservative by at most coulomb/l3
    /// in force. Empty (hi ≤ 0) when F_max l3 ≤ coulomb: then no motion
    /// is within it.
    pub fn force(
        map: &SplineMap,
        sub: &Subspace,
        mech: &Mechanism,
        fmax: f64,
        l3: f64,
        inertia: f64,
    ) -> PathBound {
        let amax = (fmax * l3 - mech.friction_coulomb) / inertia;
        let w = [
            mech.closer_stiffness / inertia,
            (mech.closer_damping + mech.friction_viscous) / inertia,
            1.0,
        ];
        let c = mech.closer_preload / inertia;
        PathBound {
            map: PathMap::new(map, sub, w, c),
            lo: -amax,
            hi: amax,
            scale: 0.5 * (amax - -amax),
            kind: BoundKind::Force,
        }
    }

    /// The door stop 0 ≤ φ ≤ φ_T, as [frame, open]: φ ≥ 0 and φ_T − φ ≥ 0,
    /// divided on the first and the last piece by the zeros the boundary
    /// conditions put at the ends (two, four at a rest end).
    pub fn door_stop(map: &SplineMap, sub: &Subspace) -> [PathBound; 2] {
        let n = map.segments();
        let (m0, m1) = (
            2 + 2 * sub.rest().start as usize,
            2 + 2 * sub.rest().end as usize,
        );
        let mut frame = PathMap::new(map, sub, [1.0, 0.0, 0.0], 0.0);
        frame.transform_piece(0, |p| divide_at_start(p, m0));
        let mut open = PathMap::new(map, sub, [-1.0, 0.0, 0.0], map.final_angle());
        open.transform_piece(n - 1, |p| divide_at_end(p, m1));
        let scale = map.final_angle();
        let stop = |q: PathMap, kind| PathBound {
            map: q,
            lo: 0.0,
            hi: f64::INFINITY,
            scale,
            kind,
        };
        [stop(frame, BoundKind::Frame), stop(open, BoundKind::Open)]
    }

    /// Symmetric bounds ±A (the force limit).
    fn centered(&self) -> bool {
        self.lo == -self.hi
    }

    /// The barrier's unit.
    pub fn radius(&self) -> f64 {
        self.scale
    }

    /// `per_piece` + 1 uniform instants per piece.
    pub fn instants(&self, per_piece: usize) -> Vec<(usize, f64)> {
        let k = per_piece.max(1);
        (0..self.map.pieces())
            .flat_map(|i| (0..=k).map(move |j| (i, j as f64 / k as f64)))
            .collect()
    }

    /// The barrier's instants at the start of a solve.
    pub fn samples(&self, per_piece: usize) -> Samples {
        self.map.samples(per_piece, self.lo, self.hi, self.scale)
    }

    /// How far out the motion is, exactly over [0, T]: max |q| for bounds
    /// ±A; else the largest of lo − q and q − hi at the extremes, negative
    /// inside (full precision where q nears a bound at 0).
    pub fn measure(&self, y: &[f64]) -> f64 {
        if self.centered() {
            return self.map.max_abs(y);
        }
        // The exact extremes need each piece's critical points; a piece
        // whose enclosure (its Bernstein hull) stays strictly below what
        // the pieces' ends already reach cannot raise the max, so it is
        // left out: the same fold over the pieces that can, so the same
        // bits.
        let pieces: Vec<Vec<f64>> = (0..self.map.pieces())
            .map(|i| self.map.piece(i, y))
            .collect();
        let boxes: Vec<_> = pieces.iter().map(|a| piece_enclosure(a)).collect();
        let reached = boxes.iter().fold(f64::NEG_INFINITY, |m, ((lo, hi), _)| {
            m.max(self.lo - lo).max(hi - self.hi)
        });
        pieces
            .iter()
            .zip(&boxes)
            .fold(f64::NEG_INFINITY, |m, (a, (_, (lo, hi)))| {
                let could = (self.lo - lo).max(hi - self.hi);
                if could < reached {
                    return m;
                }
                let ((lo, _), (hi, _)) = piece_extrema(a);
                m.max(self.lo - lo).max(hi - self.hi)
            })
    }

    /// The largest [`PathBound::measure`] that is inside with `margin` (a
    /// fraction of the radius) to spare.
    pub fn wall(&self, margin: f64) -> f64 {
        if self.centered() {
            self.hi * (1.0 - margin)
        } else {
            -self.radius() * margin
        }
    }

    /// Strictly within the bound, by `margin` of its radius.
    pub fn holds(&self, y: &[f64], margin: f64) -> bool {
        self.measure(y) < self.wall(margin)
    }

    /// Where q is extreme: every piece's maximiser of |q| for bounds ±A,
    /// else every piece's minimiser (and maximiser, for a finite hi).
    pub fn extreme_points(&self, y: &[f64]) -> Vec<(usize, f64)> {
        if self.centered() {
            return self.map.argmax_points(y);
        }
        let mut pts = Vec::new();
        for i in 0..self.map.pieces() {
            let ((_, s_lo), (_, s_hi)) = self.map.extrema(i, y);
            if self.lo.is_finite() {
                pts.push((i, s_lo));
            }
            if self.hi.is_finite() {
                pts.push((i, s_hi));
            }
        }
        pts
    }
}

/// The door stop on a concrete motion: Err(why) if φ leaves
/// [−1e−9, φ_T + 1e−9] rad anywhere on [0, T]. Exact: on each piece φ is
/// a quintic in the local s ∈ [0, 1], so its extremes there lie at the
/// piece's two ends or at a critical point inside (every real root of φ′
/// in (0, 1), bracketed and bisected to full precision), and those are
/// the only instants checked. The first violation in time is reported.
pub fn check_door_stop(traj: &Trajectory, duration: f64, final_angle: f64) -> Result<(), String> {
    const TOL: f64 = 1e-9;
    let c = traj.coefficients();
    let h = duration / c.len() as f64;
    let eval = |p: &[f64; 6], tau: f64| crate::numerics::horner(p, tau);
    let bad = |t: f64, phi: f64| -> Option<String> {
        if !(phi >= -TOL) {
            return Some(format!(
                "the door passes its frame (φ = {phi:.3e} rad < 0) at t = {t:.6} s, \
                 which the door stop forbids"
            ));
        }
        if !(phi <= final_angle + TOL) {
            return Some(format!(
                "the door opens beyond φ_T = {final_angle} rad (φ = {phi:.9} rad) at t = {t:.6} s"
            ));
        }
        None
    };
    for (i, p) in c.iter().enumerate() {
        let t0 = h * i as f64;
        let t1 = if i + 1 == c.len() {
            duration
        } else {
            h * (i + 1) as f64
        };
        let local: Vec<f64> = (0..6).map(|k| p[k] * h.powi(k as i32)).collect();
        let mut crit = super::piece::critical_points(&local);
        crit.sort_by(f64::total_cmp);
        let inner = crit
            .into_iter()
            .map(|s| (h * (i as f64 + s), eval(p, h * s)));
        let mut points = std::iter::once((t0, p[0]))
            .chain(inner)
            .chain(std::iter::once((t1, eval(p, h))));
        if let Some(why) = points.find_map(|(t, phi)| bad(t, phi)) {
            return Err(why);
        }
    }
    Ok(())
}

/// Uniform barrier instants per piece at the start of a bounded solve.
const BARRIER_SAMPLES: usize = 8;

impl PathConstraint for PathBound {
    fn holds(&self, _probe: &dyn Probe, y: &[f64]) -> bool {
        PathBound::holds(self, y, WALL_SLACK)
    }

    fn barrier<'s>(&'s self, _probe: &dyn Probe, y0: &[f64]) -> Box<dyn Barrier + 's> {
        let mut samples = self.samples(BARRIER_SAMPLES);
        self.map.add_samples(&mut samples, &self.extreme_points(y0));
        Box::new(BoundBarrier {
            bound: self,
            samples,
            memo: RefCell::new(Vec::with_capacity(BoundBarrier::MEMO)),
        })
    }

    fn rows(&self, y: &[f64], near: f64) -> Vec<Row> {
        let mut pts = self.instants(super::torque_scale::HARD_PER_PIECE);
        pts.extend(self.extreme_points(y));
        let mut out = Vec::new();
        let mut row = vec![0.0; self.map.dim()];
        for (i, s) in pts {
            let c = self.map.affine_at(i, s, &mut row);
            let q = crate::motion::spline::dot(&row, y) + c;
            if (q - self.lo).min(self.hi - q) < near * self.radius() {
                out.push(Row {
                    a: row.clone(),
                    b: c,
                    lo: self.lo,
                    hi: self.hi,
                });
            }
        }
        out
    }
}

/// A path bound's barrier: its instants, which grow by its exact extremes.
struct BoundBarrier<'s> {
    bound: &'s PathBound,
    samples: Samples,
    /// The exact measure at the last few y (bit-equal y, the same value):
    /// after a run the stages ask for it at the run's end and the start
    /// up to five times, and each is every piece's critical points.
    memo: RefCell<Vec<(Vec<f64>, f64)>>,
}

impl BoundBarrier<'_> {
    const MEMO: usize = 4;

    fn measure(&self, y: &[f64]) -> f64 {
        if let Some((_, v)) = self.memo.borrow().iter().find(|(at, _)| at.as_slice() == y) {
            return *v;
        }
        let v = self.bound.measure(y);
        let mut memo = self.memo.borrow_mut();
        if memo.len() == Self::MEMO {
            memo.remove(0);
        }
        memo.push((y.to_vec(), v));
        v
    }
}

impl Barrier for BoundBarrier<'_> {
    fn value_grad(&self, _probe: &dyn Probe, y: &[f64], grad: &mut [f64]) -> Option<f64> {
        self.samples.barrier(y, grad)
    }

    fn hessian(&self, _probe: &dyn Probe, y: &[f64]) -> Option<Vec<f64>> {
        self.samples.hessian(y)
    }

    /// A bound the run kept within its instants (to rounding) only needs to
    /// stay strictly inside; it does along the segment to the start (both
    /// ends are). Otherwise its extremes go back to the sampled ones, or to
    /// the start's where the start itself is nearer the bound (the segment
    /// must end within every target).
    fn restore_target(&self, y: &[f64], start: &[f64]) -> Option<f64> {
        let b = self.bound;
        let balanced = self.samples.measure(y).min(b.wall(WALL_SLACK));
        Some(if self.measure(y) <= balanced + 1e-12 * b.radius() {
            b.wall(WALL_SLACK)
        } else {
            balanced.max(self.measure(start))
        })
    }

    fn within(&self, y: &[f64], target: f64) -> bool {
        self.measure(y) <= target
    }

    fn exchange(&mut self, y: &[f64]) -> bool {
        // The extremes at y join the samples; by how much (in q's units)
        // the exact measure exceeded the sampled one.
        let gap = self.measure(y) - self.samples.measure(y);
        let b = self.bound;
        b.map.add_samples(&mut self.samples, &b.extreme_points(y));
        gap > EXCHANGE_TOL * b.radius()
    }
}
