//! Bounds on a quantity of the motion that is affine in the door state,
//! q(t) = w_φ φ + w_φ̇ φ̇ + w_φ̈ φ̈ + c, held on all of [0, T]:
//! - the Sec. VII force limit: an instant admits a force within ‖F‖ ≤
//!   F_max iff |K₃| ≤ F_max l3, and K₃ = I φ̈ (+ the closer's preload,
//!   spring and damping) is such a quantity; for a free door the bound is
//!   |φ̈| ≤ A = F_max l3 / I;
//! - the door stop, 0 ≤ φ ≤ φ_T.
//!
//! On every piece q is a polynomial of degree ≤ 5 in the local s ∈ [0, 1],
//! affine in y, so its extrema are exact (the roots of q′), and a log
//! barrier at chosen instants is smooth with an exact Hessian.

// Negated comparisons are deliberate: NaN must fail them.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use crate::motion::spline::{dot, SplineMap, Trajectory};
use crate::motion::Subspace;

use super::piece::{piece_extrema, piece_max, PieceMax, TERMS};

/// q on every piece as a polynomial in s: coefficient k of piece i is
/// `off[6i + k] + lin[6i + k]·y`.
#[derive(Clone, Debug)]
pub struct PathMap {
    n: usize,
    dim: usize,
    /// The highest power present (3 for φ̈ alone, 4 with φ̇, 5 with φ).
    degree: usize,
    /// Row-major (6n) × dim.
    lin: Vec<f64>,
    off: Vec<f64>,
    /// q = w·(φ, φ̇, φ̈) + c.
    w: [f64; 3],
    c: f64,
}

/// The per-piece maxima of |φ̈| of a concrete motion, as (t, |φ̈|).
pub fn accel_maxima(traj: &Trajectory, duration: f64) -> Vec<(f64, f64)> {
    let c = traj.coefficients();
    let h = duration / c.len() as f64;
    c.iter()
        .enumerate()
        .map(|(i, p)| {
            let a = [
                2.0 * p[2],
                6.0 * p[3] * h,
                12.0 * p[4] * h * h,
                20.0 * p[5] * h * h * h,
            ];
            let m = piece_max(&a);
            (h * (i as f64 + m.s), m.value)
        })
        .collect()
}

/// The per-piece maxima of |q| = |w·(φ, φ̇, φ̈) + c| of a concrete motion,
/// as (t, |q|).
pub fn quantity_maxima(traj: &Trajectory, duration: f64, w: [f64; 3], c: f64) -> Vec<(f64, f64)> {
    let coef = traj.coefficients();
    let h = duration / coef.len() as f64;
    coef.iter()
        .enumerate()
        .map(|(i, p)| {
            // φ^(d) in the local s = τ/h: coefficient k is
            // (k+d)!/k! p_{k+d} h^k.
            let mut a = [0.0; TERMS];
            for (d, wd) in w.iter().enumerate() {
                for k in 0..TERMS - d {
                    let f: f64 = ((k + 1)..=(k + d)).map(|v| v as f64).product();
                    a[k] += wd * f * p[k + d] * h.powi(k as i32);
                }
            }
            a[0] += c;
            let m = piece_max(&a);
            (h * (i as f64 + m.s), m.value)
        })
        .collect()
}

impl PathMap {
    /// q = w·(φ, φ̇, φ̈) + c on the motions of `sub`.
    pub fn new(map: &SplineMap, sub: &Subspace, w: [f64; 3], c: f64) -> Self {
        let n = map.segments();
        let dim = sub.dim();
        let h = map.step();
        let h2 = h * h;
        let mut lin = vec![0.0; TERMS * n * dim];
        let mut off = vec![0.0; TERMS * n];
        let mut row = vec![0.0; dim];
        for i in 0..n {
            for k in 0..TERMS {
                let dst = &mut lin[(TERMS * i + k) * dim..(TERMS * i + k + 1) * dim];
                let mut constant = 0.0;
                // s^k in φ: ĉ_k; in φ̇: (k+1)ĉ_{k+1}/h; in φ̈: (k+2)(k+1)ĉ_{k+2}/h².
                let sources = [
                    (w[0], k, 1.0, 1.0),
                    (w[1], k + 1, (k + 1) as f64, h),
                    (w[2], k + 2, ((k + 2) * (k + 1)) as f64, h2),
                ];
                for (weight, power, f, scale) in sources {
                    if weight == 0.0 || power >= TERMS {
                        continue;
                    }
                    row.iter_mut().for_each(|v| *v = 0.0);
                    let cc = sub.coefficient(map, i, power, &mut row);
                    // φ̈ alone (weight 1) reproduces the old map's rounding.
                    for (d, r) in dst.iter_mut().zip(&row) {
                        *d += weight * (r * (f / scale));
                    }
                    constant += weight * (cc * f / scale);
                }
                off[TERMS * i + k] = constant + if k == 0 { c } else { 0.0 };
            }
        }
        let degree = if w[0] != 0.0 {
            5
        } else if w[1] != 0.0 {
            4
        } else {
            3
        };
        PathMap {
            n,
            dim,
            degree,
            lin,
            off,
            w,
            c,
        }
    }

    /// φ̈ itself.
    pub fn accel(map: &SplineMap, sub: &Subspace) -> Self {
        PathMap::new(map, sub, [0.0, 0.0, 1.0], 0.0)
    }

    /// (w, c) of q = w·(φ, φ̇, φ̈) + c.
    pub fn weights(&self) -> ([f64; 3], f64) {
        (self.w, self.c)
    }

    /// Length of y.
    pub fn dim(&self) -> usize {
        self.dim
    }

    /// Number of pieces.
    pub fn pieces(&self) -> usize {
        self.n
    }

    fn row(&self, i: usize, k: usize) -> &[f64] {
        let r = TERMS * i + k;
        &self.lin[r * self.dim..(r + 1) * self.dim]
    }

    /// The polynomial of piece i at y, s⁰ up to its degree.
    pub fn piece(&self, i: usize, y: &[f64]) -> Vec<f64> {
        (0..=self.degree)
            .map(|k| self.off[TERMS * i + k] + dot(self.row(i, k), y))
            .collect()
    }

    /// q at (piece i, s) as (a, b) with q = a·y + b.
    pub fn affine_at(&self, i: usize, s: f64, a: &mut [f64]) -> f64 {
        a.iter_mut().for_each(|v| *v = 0.0);
        let mut b = 0.0;
        let mut sk = 1.0;
        for k in 0..=self.degree {
            for (v, l) in a.iter_mut().zip(self.row(i, k)) {
                *v += sk * l;
            }
            b += sk * self.off[TERMS * i + k];
            sk *= s;
        }
        b
    }

    /// The maximum of |q| on every piece.
    pub fn maxima(&self, y: &[f64]) -> Vec<PieceMax> {
        (0..self.n).map(|i| piece_max(&self.piece(i, y))).collect()
    }

    /// max |q| over [0, T].
    pub fn max_abs(&self, y: &[f64]) -> f64 {
        self.maxima(y).iter().fold(0.0f64, |a, m| a.max(m.value))
    }

    /// The maximum of |q − mid| on every piece.
    pub fn maxima_about(&self, y: &[f64], mid: f64) -> Vec<PieceMax> {
        (0..self.n)
            .map(|i| {
                let mut a = self.piece(i, y);
                a[0] -= mid;
                piece_max(&a)
            })
            .collect()
    }

    /// The least and the largest q on piece i (its ends included), as
    /// ((min, s), (max, s)).
    pub fn extrema(&self, i: usize, y: &[f64]) -> ((f64, f64), (f64, f64)) {
        piece_extrema(&self.piece(i, y))
    }

    /// Replaces the polynomial of piece i by `f` of it (linear in the
    /// coefficients s⁰ … s⁵), in every column and the offset alike.
    pub fn transform_piece(&mut self, i: usize, f: impl Fn(&[f64; TERMS]) -> [f64; TERMS]) {
        let column = |get: &dyn Fn(usize) -> f64| -> [f64; TERMS] { f(&std::array::from_fn(get)) };
        let off = column(&|k| self.off[TERMS * i + k]);
        let cols: Vec<[f64; TERMS]> = (0..self.dim)
            .map(|c| column(&|k| self.lin[(TERMS * i + k) * self.dim + c]))
            .collect();
        for k in 0..TERMS {
            self.off[TERMS * i + k] = off[k];
            for (c, col) in cols.iter().enumerate() {
                self.lin[(TERMS * i + k) * self.dim + c] = col[k];
            }
        }
        self.degree = 5;
    }

    /// The exact maximiser of |q| on every piece, as instants.
    pub fn argmax_points(&self, y: &[f64]) -> Vec<(usize, f64)> {
        self.maxima(y)
            .iter()
            .enumerate()
            .map(|(i, m)| (i, m.s))
            .collect()
    }

    /// `per_piece` + 1 uniform instants on every piece, bounded to
    /// [lo, hi] (either may be infinite), the barrier in units of `scale`.
    pub fn samples(&self, per_piece: usize, lo: f64, hi: f64, scale: f64) -> Samples {
        let mut s = Samples {
            dim: self.dim,
            lo,
            hi,
            scale,
            ..Samples::default()
        };
        let k = per_piece.max(1);
        for i in 0..self.n {
            let pts: Vec<(usize, f64)> = (0..=k).map(|j| (i, j as f64 / k as f64)).collect();
            self.add_samples(&mut s, &pts);
        }
        s
    }

    /// Adds instants (piece, s) not already there.
    pub fn add_samples(&self, s: &mut Samples, pts: &[(usize, f64)]) {
        let mut row = vec![0.0; self.dim];
        for &(i, t) in pts {
            if s.pts.iter().any(|&(j, u)| j == i && (u - t).abs() < 1e-12) {
                continue;
            }
            let b = self.affine_at(i, t, &mut row);
            s.pts.push((i, t));
            s.a.extend_from_slice(&row);
            s.b.push(b);
        }
    }
}

/// lo < q < hi at a set of fixed instants, as a log barrier
/// B = −Σ_j ln((hi − q_j)/r) + ln((q_j − lo)/r) (a side only where its
/// bound is finite; r the bound's scale): each q(t_j) is affine in y, so B
/// is smooth and its Hessian is exactly Σ_j a_j a_jᵀ (1/(q_j − lo)² +
/// 1/(hi − q_j)²). The instants grow by exchange: the exact extremes of a
/// solution are added to them.
#[derive(Clone, Debug, Default)]
pub struct Samples {
    dim: usize,
    lo: f64,
    hi: f64,
    scale: f64,
    pts: Vec<(usize, f64)>,
    /// Row-major, one row of length `dim` per instant.
    a: Vec<f64>,
    b: Vec<f64>,
}

impl Samples {
    pub fn len(&self) -> usize {
        self.b.len()
    }
    pub fn is_empty(&self) -> bool {
        self.b.is_empty()
    }

    fn value(&self, j: usize, y: &[f64]) -> f64 {
        dot(&self.a[j * self.dim..(j + 1) * self.dim], y) + self.b[j]
    }

    /// How far out the instants are, in the measure of
    /// [`crate::limits::PathBound::measure`]: max |q| for bounds ±A, else
    /// max over j of max(lo − q_j, q_j − hi) (negative inside), which keeps
    /// full precision near a bound at 0.
    pub fn measure(&self, y: &[f64]) -> f64 {
        if self.lo == -self.hi {
            return (0..self.len()).fold(0.0f64, |m, j| m.max(self.value(j, y).abs()));
        }
        (0..self.len()).fold(f64::NEG_INFINITY, |m, j| {
            let q = self.value(j, y);
            m.max(self.lo - q).max(q - self.hi)
        })
    }

    /// B and ∂B/∂y into `grad` (overwritten); None unless every instant is
    /// strictly inside the bounds.
    pub fn barrier(&self, y: &[f64], grad: &mut [f64]) -> Option<f64> {
        grad.iter_mut().for_each(|g| *g = 0.0);
        let r = self.scale;
        let side = |gap: f64| if gap.is_finite() { (gap / r).ln() } else { 0.0 };
        let mut b = 0.0;
        for j in 0..self.len() {
            let q = self.value(j, y);
            let (up, down) = (self.hi - q, q - self.lo);
            if !(up > 0.0 && down > 0.0) {
                return None;
            }
            // 1/∞ = 0: an infinite side adds nothing below either.
            b -= side(up) + side(down);
            let c = 1.0 / up - 1.0 / down;
            for (g, a) in grad
                .iter_mut()
                .zip(&self.a[j * self.dim..(j + 1) * self.dim])
            {
                *g += c * a;
            }
        }
        Some(b)
    }

    /// ∇²B (row-major dim × dim), None outside the domain.
    pub fn hessian(&self, y: &[f64]) -> Option<Vec<f64>> {
        let d = self.dim;
        let mut h = vec![0.0; d * d];
        for j in 0..self.len() {
            let q = self.value(j, y);
            let (up, down) = (self.hi - q, q - self.lo);
            if !(up > 0.0 && down > 0.0) {
                return None;
            }
            let w = 1.0 / (up * up) + 1.0 / (down * down);
            let a = &self.a[j * d..(j + 1) * d];
            for r in 0..d {
                for c in 0..d {
                    h[r * d + c] += w * a[r] * a[c];
                }
            }
        }
        Some(h)
    }
}
