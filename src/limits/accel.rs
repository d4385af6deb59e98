//! Sec. VII feasibility as a constraint on the motion alone. An instant
//! admits a force within ‖F‖ ≤ F_max iff |F0| = I_h|φ̈|/l3 ≤ F_max, so a
//! motion is feasible iff |φ̈(t)| ≤ A = F_max l3/I_h on all of [0, T],
//! whatever the base. φ̈ is a cubic on each piece, affine in y: this module
//! gives its exact per-piece maxima and a log barrier at chosen instants
//! ([`crate::limits::minmax`] finds the smallest A the family allows).

// Negated comparisons are deliberate: NaN must fail them.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use crate::motion::spline::{dot, SplineMap, Trajectory};
use crate::motion::Subspace;

/// φ̈ on every piece as a cubic in the local variable s ∈ [0, 1]:
/// coefficient k (rad/s²) of piece i is `off[4i + k] + lin[4i + k]·y`.
#[derive(Clone, Debug)]
pub struct AccelMap {
    n: usize,
    dim: usize,
    /// Row-major (4n) × dim.
    lin: Vec<f64>,
    off: Vec<f64>,
}

/// The largest |φ̈| on one piece.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PieceMax {
    /// max |φ̈| over the piece [rad/s²].
    pub value: f64,
    /// Where, in the local s ∈ [0, 1].
    pub s: f64,
    /// The sign of φ̈ there (±1).
    pub sign: f64,
}

/// max over s ∈ [0, 1] of |a0 + a1 s + a2 s² + a3 s³|: the ends, or a root
/// of the derivative (a quadratic) inside.
pub fn piece_max(a: &[f64; 4]) -> PieceMax {
    let p = |s: f64| a[0] + s * (a[1] + s * (a[2] + s * a[3]));
    let mut best = PieceMax {
        value: -1.0,
        s: 0.0,
        sign: 1.0,
    };
    let mut consider = |s: f64| {
        if (0.0..=1.0).contains(&s) {
            let v = p(s);
            if v.abs() > best.value {
                best = PieceMax {
                    value: v.abs(),
                    s,
                    sign: if v < 0.0 { -1.0 } else { 1.0 },
                };
            }
        }
    };
    consider(0.0);
    consider(1.0);
    critical_points(a).into_iter().for_each(consider);
    best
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

/// The roots of p′ in (0, 1) for a cubic p.
pub fn critical_points(a: &[f64; 4]) -> Vec<f64> {
    let (q, b, c) = (3.0 * a[3], 2.0 * a[2], a[1]);
    let mut out = Vec::new();
    if q.abs() <= 1e-14 * (b.abs() + c.abs()) {
        if b != 0.0 {
            out.push(-c / b);
        }
    } else {
        let disc = b * b - 4.0 * q * c;
        if disc >= 0.0 {
            let r = -0.5 * (b + b.signum() * disc.sqrt());
            if r != 0.0 {
                out.push(r / q);
                out.push(c / r);
            }
        }
    }
    out.retain(|s| *s > 0.0 && *s < 1.0);
    out
}

impl AccelMap {
    pub fn new(map: &SplineMap, sub: &Subspace) -> Self {
        let n = map.segments();
        let dim = sub.dim();
        let h2 = map.step() * map.step();
        // φ̈ = (2ĉ2 + 6ĉ3 s + 12ĉ4 s² + 20ĉ5 s³)/h².
        let factor = [2.0, 6.0, 12.0, 20.0];
        let mut lin = vec![0.0; 4 * n * dim];
        let mut off = vec![0.0; 4 * n];
        for i in 0..n {
            for (k, f) in factor.iter().enumerate() {
                let dst = &mut lin[(4 * i + k) * dim..(4 * i + k + 1) * dim];
                let c = sub.coefficient(map, i, k + 2, dst);
                dst.iter_mut().for_each(|d| *d *= f / h2);
                off[4 * i + k] = c * f / h2;
            }
        }
        AccelMap { n, dim, lin, off }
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
        let r = 4 * i + k;
        &self.lin[r * self.dim..(r + 1) * self.dim]
    }

    /// The cubic of piece i at y.
    pub fn piece(&self, i: usize, y: &[f64]) -> [f64; 4] {
        std::array::from_fn(|k| self.off[4 * i + k] + dot(self.row(i, k), y))
    }

    /// φ̈ at (piece i, s) as (a, b) with φ̈ = a·y + b.
    pub fn affine_at(&self, i: usize, s: f64, a: &mut [f64]) -> f64 {
        a.iter_mut().for_each(|v| *v = 0.0);
        let mut b = 0.0;
        let mut sk = 1.0;
        for k in 0..4 {
            for (v, l) in a.iter_mut().zip(self.row(i, k)) {
                *v += sk * l;
            }
            b += sk * self.off[4 * i + k];
            sk *= s;
        }
        b
    }

    /// The maximum of |φ̈| on every piece.
    pub fn maxima(&self, y: &[f64]) -> Vec<PieceMax> {
        (0..self.n).map(|i| piece_max(&self.piece(i, y))).collect()
    }

    /// max |φ̈| over [0, T].
    pub fn max_abs(&self, y: &[f64]) -> f64 {
        self.maxima(y).iter().fold(0.0f64, |a, m| a.max(m.value))
    }
}

/// |φ̈| < A at a set of fixed instants, as a log barrier: each φ̈(t_j) is
/// affine in y, so the barrier is smooth and its Hessian is exactly
/// Σ_j a_j a_jᵀ (1/(A − p_j)² + 1/(A + p_j)²). The instants grow by
/// exchange: the exact maximisers of a solution are added to them.
#[derive(Clone, Debug, Default)]
pub struct Samples {
    dim: usize,
    pts: Vec<(usize, f64)>,
    /// Row-major, one row of length `dim` per instant.
    a: Vec<f64>,
    b: Vec<f64>,
}

impl AccelMap {
    /// `per_piece` + 1 uniform instants on every piece, ends included.
    pub fn samples(&self, per_piece: usize) -> Samples {
        let mut s = Samples {
            dim: self.dim,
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

    /// The exact maximiser of |φ̈| on every piece, as instants.
    pub fn argmax_points(&self, y: &[f64]) -> Vec<(usize, f64)> {
        self.maxima(y)
            .iter()
            .enumerate()
            .map(|(i, m)| (i, m.s))
            .collect()
    }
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

    /// max |φ̈| over the instants.
    pub fn max_abs(&self, y: &[f64]) -> f64 {
        (0..self.len()).fold(0.0f64, |m, j| m.max(self.value(j, y).abs()))
    }

    /// B = −Σ_j ln(1 − (p_j/A)²) and ∂B/∂y into `grad` (overwritten);
    /// None unless every |p_j| < A.
    pub fn barrier(&self, y: &[f64], amax: f64, grad: &mut [f64]) -> Option<f64> {
        grad.iter_mut().for_each(|g| *g = 0.0);
        let mut b = 0.0;
        for j in 0..self.len() {
            let p = self.value(j, y);
            let (lo, hi) = (amax - p, amax + p);
            if !(lo > 0.0 && hi > 0.0) {
                return None;
            }
            b -= (lo / amax).ln() + (hi / amax).ln();
            let c = 1.0 / lo - 1.0 / hi;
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
    pub fn hessian(&self, y: &[f64], amax: f64) -> Option<Vec<f64>> {
        let d = self.dim;
        let mut h = vec![0.0; d * d];
        for j in 0..self.len() {
            let p = self.value(j, y);
            let (lo, hi) = (amax - p, amax + p);
            if !(lo > 0.0 && hi > 0.0) {
                return None;
            }
            let w = 1.0 / (lo * lo) + 1.0 / (hi * hi);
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
