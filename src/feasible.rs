//! Sec. VII feasibility as a constraint on the motion alone. An instant
//! admits a force within ‖F‖ ≤ F_max iff |F0| = I_h|φ̈|/l3 ≤ F_max, so a
//! motion is feasible iff |φ̈(t)| ≤ A = F_max l3/I_h on all of [0, T],
//! whatever the base. φ̈ is a cubic on each piece, affine in y: this module
//! gives its exact per-piece maxima, their log barrier, and the min–max
//! motion (the smallest A, hence F_max, the spline family allows).

use nalgebra::{DMatrix, DVector};

use crate::spline::{dot, SplineMap, Subspace, Trajectory};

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
    // p'(s) = c + b s + q s², stable roots.
    let (q, b, c) = (3.0 * a[3], 2.0 * a[2], a[1]);
    if q.abs() <= 1e-14 * (b.abs() + c.abs()) {
        if b != 0.0 {
            consider(-c / b);
        }
    } else {
        let disc = b * b - 4.0 * q * c;
        if disc >= 0.0 {
            let r = -0.5 * (b + b.signum() * disc.sqrt());
            if r != 0.0 {
                consider(r / q);
                consider(c / r);
            } else {
                consider(0.0);
            }
        }
    }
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

/// The min–max motion of a subspace.
#[derive(Clone, Debug, PartialEq)]
pub struct MinMax {
    /// Its coordinates y.
    pub y: Vec<f64>,
    /// Its exact max |φ̈| [rad/s²]: no motion of the subspace does better
    /// than this by more than ~1e−9 relative.
    pub accel: f64,
}

impl AccelMap {
    pub fn new(map: &SplineMap, sub: &Subspace) -> Self {
        let n = map.segments();
        let dim = sub.dim();
        let np = map.n_params();
        let h2 = map.step() * map.step();
        // φ̈ = (2ĉ2 + 6ĉ3 s + 12ĉ4 s² + 20ĉ5 s³)/h².
        let factor = [2.0, 6.0, 12.0, 20.0];
        let mut lin = vec![0.0; 4 * n * dim];
        let mut off = vec![0.0; 4 * n];
        for i in 0..n {
            for (k, f) in factor.iter().enumerate() {
                let (lrow, lc) = map.row(i, k + 2);
                let dst = &mut lin[(4 * i + k) * dim..(4 * i + k + 1) * dim];
                let mut c = lc;
                for (r, &l) in lrow.iter().enumerate().take(np) {
                    if l != 0.0 {
                        let (prow, p0) = sub.row(r);
                        for (d, p) in dst.iter_mut().zip(prow) {
                            *d += l * p;
                        }
                        c += l * p0;
                    }
                }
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

    fn row(&self, i: usize, k: usize) -> &[f64] {
        let r = 4 * i + k;
        &self.lin[r * self.dim..(r + 1) * self.dim]
    }

    /// The cubic of piece i at y.
    pub fn piece(&self, i: usize, y: &[f64]) -> [f64; 4] {
        std::array::from_fn(|k| self.off[4 * i + k] + dot(self.row(i, k), y))
    }

    /// φ̈ at (piece i, s) as (a, b) with φ̈ = a·y + b.
    fn affine_at(&self, i: usize, s: f64, a: &mut [f64]) -> f64 {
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

    /// B(y) = −Σ_i ln(1 − m_i/A) over the per-piece maxima m_i, and ∂B/∂y
    /// into `grad` (overwritten); None unless every m_i < A. m_i is
    /// continuous in y, and where its maximiser is unique its gradient is
    /// ±∂φ̈/∂y at that fixed instant (Danskin: φ⃛ = 0 there, or it is an end).
    pub fn barrier(&self, y: &[f64], amax: f64, grad: &mut [f64]) -> Option<f64> {
        grad.iter_mut().for_each(|g| *g = 0.0);
        let mut a = vec![0.0; self.dim];
        let mut b = 0.0;
        for (i, m) in self.maxima(y).iter().enumerate() {
            let gap = amax - m.value;
            if !(gap > 0.0) {
                return None;
            }
            b -= (gap / amax).ln();
            self.affine_at(i, m.s, &mut a);
            let c = m.sign / gap;
            for (g, v) in grad.iter_mut().zip(&a) {
                *g += c * v;
            }
        }
        Some(b)
    }

    /// Σ_i ∇m_i ∇m_iᵀ/(A − m_i)² (row-major dim × dim): the Gauss–Newton
    /// part of the barrier's Hessian, for the solver's preconditioner.
    pub fn barrier_gauss_newton(&self, y: &[f64], amax: f64) -> Option<Vec<f64>> {
        let d = self.dim;
        let mut h = vec![0.0; d * d];
        let mut a = vec![0.0; d];
        for (i, m) in self.maxima(y).iter().enumerate() {
            let gap = amax - m.value;
            if !(gap > 0.0) {
                return None;
            }
            self.affine_at(i, m.s, &mut a);
            let w = 1.0 / (gap * gap);
            for r in 0..d {
                for c in 0..d {
                    h[r * d + c] += w * a[r] * a[c];
                }
            }
        }
        Some(h)
    }

    /// The motion with the smallest max |φ̈|, a convex problem: an LP over
    /// sampled instants (z ≥ ±φ̈(t_j)) solved by a log-barrier Newton
    /// method, with the exact per-piece maximisers added to the samples
    /// until the sampled and the exact maxima agree. `y0` is any start.
    pub fn min_max(&self, y0: &[f64]) -> MinMax {
        let mut pts: Vec<(usize, f64)> = (0..self.n)
            .flat_map(|i| (0..=16).map(move |k| (i, k as f64 / 16.0)))
            .collect();
        let mut y = y0.to_vec();
        for _round in 0..40 {
            let z = self.lp(&pts, &mut y);
            let ms = self.maxima(&y);
            let exact = ms.iter().fold(0.0f64, |a, m| a.max(m.value));
            if exact - z <= 1e-10 * exact.max(1e-300) {
                break;
            }
            pts.extend(ms.iter().enumerate().map(|(i, m)| (i, m.s)));
        }
        let accel = self.max_abs(&y);
        MinMax { y, accel }
    }

    /// min z s.t. |φ̈(t_j)| ≤ z over `pts`, from y (updated); returns z.
    fn lp(&self, pts: &[(usize, f64)], y: &mut [f64]) -> f64 {
        let d = self.dim;
        let m = pts.len();
        let mut a = vec![0.0; m * d];
        let mut b = vec![0.0; m];
        for (j, &(i, s)) in pts.iter().enumerate() {
            b[j] = self.affine_at(i, s, &mut a[j * d..(j + 1) * d]);
        }
        let vals = |y: &[f64]| -> Vec<f64> {
            (0..m)
                .map(|j| dot(&a[j * d..(j + 1) * d], y) + b[j])
                .collect()
        };
        let worst = vals(y).iter().fold(0.0f64, |acc, v| acc.max(v.abs()));
        let mut z = 1.1 * worst + 1e-3;
        // φ(y, z) = t z − Σ ln(z − p_j) − Σ ln(z + p_j).
        let barrier = |y: &[f64], z: f64, t: f64| -> Option<f64> {
            let mut f = t * z;
            for p in vals(y) {
                let (lo, hi) = (z - p, z + p);
                if !(lo > 0.0 && hi > 0.0) {
                    return None;
                }
                f -= lo.ln() + hi.ln();
            }
            Some(f)
        };
        let mut t = 1.0;
        let nv = d + 1;
        loop {
            for _newton in 0..100 {
                let p = vals(y);
                let mut g = DVector::<f64>::zeros(nv);
                let mut h = DMatrix::<f64>::zeros(nv, nv);
                g[d] = t;
                for j in 0..m {
                    let aj = &a[j * d..(j + 1) * d];
                    for (sgn, gap) in [(1.0, z - p[j]), (-1.0, z + p[j])] {
                        // Constraint c = z − sgn p: ∇c = (−sgn a, 1).
                        let w = 1.0 / gap;
                        for r in 0..d {
                            g[r] += w * sgn * aj[r];
                        }
                        g[d] -= w;
                        let w2 = w * w;
                        for r in 0..nv {
                            let gr = if r < d { -sgn * aj[r] } else { 1.0 };
                            for c in 0..nv {
                                let gc = if c < d { -sgn * aj[c] } else { 1.0 };
                                h[(r, c)] += w2 * gr * gc;
                            }
                        }
                    }
                }
                let ridge = 1e-14 * h.trace() / nv as f64;
                for r in 0..nv {
                    h[(r, r)] += ridge;
                }
                let Some(ch) = h.cholesky() else { break };
                let step = -ch.solve(&g);
                let decrement = -g.dot(&step);
                if !(decrement > 1e-18) {
                    break;
                }
                let f0 = barrier(y, z, t).unwrap_or(f64::INFINITY);
                let mut alpha = 1.0;
                let mut moved = false;
                for _ in 0..60 {
                    let yt: Vec<f64> = (0..d).map(|r| y[r] + alpha * step[r]).collect();
                    let zt = z + alpha * step[d];
                    if let Some(f) = barrier(&yt, zt, t) {
                        if f <= f0 - 0.25 * alpha * decrement {
                            y.copy_from_slice(&yt);
                            z = zt;
                            moved = true;
                            break;
                        }
                    }
                    alpha *= 0.5;
                }
                if !moved || decrement < 1e-12 {
                    break;
                }
            }
            // Duality gap of the central point: 2m/t.
            if 2.0 * m as f64 / t < 1e-11 * z.max(1e-12) {
                break;
            }
            t *= 10.0;
        }
        z
    }

    /// A strictly feasible start for |φ̈| ≤ `amax`, as close to `preferred`
    /// as the convex feasible set allows along the segment from the
    /// min–max motion `mm`: its max |φ̈| is at most halfway from mm's to A.
    /// None when even the min–max motion is not below `amax`.
    pub fn feasible_start(&self, mm: &MinMax, preferred: &[f64], amax: f64) -> Option<Vec<f64>> {
        if !(mm.accel < amax) {
            return None;
        }
        let target = mm.accel + 0.5 * (amax - mm.accel);
        let at = |lam: f64| -> Vec<f64> {
            mm.y.iter()
                .zip(preferred)
                .map(|(a, b)| a + lam * (b - a))
                .collect()
        };
        if self.max_abs(&at(1.0)) <= target {
            return Some(at(1.0));
        }
        // max |φ̈| is convex along the segment and below target at 0.
        let (mut lo, mut hi) = (0.0, 1.0);
        for _ in 0..60 {
            let mid = 0.5 * (lo + hi);
            if self.max_abs(&at(mid)) <= target {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        Some(at(lo))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn piece_max_finds_interior_extrema() {
        // p = s(1 − s) − 0.1: max |p| at s = 1/2 (0.15) beats the ends (0.1).
        let m = piece_max(&[-0.1, 1.0, -1.0, 0.0]);
        assert!((m.value - 0.15).abs() < 1e-15 && (m.s - 0.5).abs() < 1e-15);
        // A cubic with both critical points inside; dense check.
        let a = [0.2, -3.0, 6.5, -3.8];
        let m = piece_max(&a);
        let dense = (0..=100_000)
            .map(|k| {
                let s = k as f64 / 100_000.0;
                (a[0] + s * (a[1] + s * (a[2] + s * a[3]))).abs()
            })
            .fold(0.0, f64::max);
        assert!(m.value >= dense - 1e-14 && m.value - dense < 1e-9);
    }
}
