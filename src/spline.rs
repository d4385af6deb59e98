//! The door motion φ(t): n quintic pieces (15) joined by (16), with the
//! boundary conditions (1), parameterised by the 3n−1 numbers Φ of (17).
//!
//! Internally every piece is written in its local unit variable
//! s = (t − t_i)/h, with scaled coefficients ĉ_k = c_k h^k, so that the
//! linear algebra is O(1)-conditioned for any n and T. Φ in the public API is
//! the paper's, in physical units (e_i in rad/s⁴, f_i in rad/s⁵).

use codegen::params::Task;
use nalgebra::{DMatrix, DVector};

/// The polynomial degree of each piece (quintic; the cubic variant just
/// keeps e = f = 0).
pub const DEGREE: usize = 5;
/// Coefficients of one piece, scaled: [â, b̂, ĉ, d̂, ê, f̂] with ĉ_k = c_k h^k.
pub type Piece = [f64; DEGREE + 1];

/// Which splines Φ may describe.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum SplineKind {
    /// The paper's quintic pieces: knots and all e_i, f_i free.
    Quintic,
    /// Remark 4: e_i = f_i = 0, only the n−1 knots free.
    Cubic,
}

/// At which ends the degenerate-path condition φ̈ = φ⃛ = 0 (Sec. VI-A) holds.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct RestEnds {
    pub start: bool,
    pub end: bool,
}

impl RestEnds {
    pub const NONE: RestEnds = RestEnds {
        start: false,
        end: false,
    };
    pub fn any(&self) -> bool {
        self.start || self.end
    }
}

/// Why a parameterisation cannot be built.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum SplineError {
    #[error("the {kind:?} spline with n = {n} cannot rest (φ̈ = φ⃛ = 0) at {ends:?}: too few free coefficients")]
    RestInfeasible {
        kind: SplineKind,
        n: usize,
        ends: RestEnds,
    },
}

/// The affine map Φ̂ → all piece coefficients, for one (n, T, φ_T).
///
/// Φ̂ is Φ with e_i, f_i scaled by h⁴, h⁵; the map is built once by solving
/// the (3n)×(3n) system of (1) and (16) for b̂, ĉ, d̂.
#[derive(Clone, Debug)]
pub struct SplineMap {
    n: usize,
    h: f64,
    duration: f64,
    final_angle: f64,
    /// Row-major (6n) × (3n−1): coefficient k of piece i is row 6i + k.
    lin: Vec<f64>,
    /// The coefficients at Φ̂ = 0 (the part due to φ_T).
    offset: Vec<f64>,
}

impl SplineMap {
    /// Builds the map; n ≥ 1, T > 0 (guaranteed by the params loader).
    pub fn new(task: &Task) -> Self {
        let n = task.segments.max(1);
        let np = 3 * n - 1;
        let nu = 3 * n; // unknowns b̂_i, ĉ_i, d̂_i at 3i, 3i+1, 3i+2
        let mut m = DMatrix::<f64>::zeros(nu, nu);
        // Right-hand side as a function of [Φ̂, 1]: column np is the constant.
        let mut r = DMatrix::<f64>::zeros(nu, np + 1);
        let knot = |j: usize| -> Option<usize> { (1..n).contains(&j).then(|| j - 1) };
        let e_col = |i: usize| n - 1 + 2 * i;
        let mut row = 0;
        for i in 0..n {
            let (b, c, d) = (3 * i, 3 * i + 1, 3 * i + 2);
            // Position at the right end equals the next knot (or φ_T).
            m[(row, b)] = 1.0;
            m[(row, c)] = 1.0;
            m[(row, d)] = 1.0;
            if let Some(k) = knot(i) {
                r[(row, k)] -= 1.0;
            }
            match knot(i + 1) {
                Some(k) => r[(row, k)] += 1.0,
                None => r[(row, np)] += task.final_angle,
            }
            r[(row, e_col(i))] -= 1.0;
            r[(row, e_col(i) + 1)] -= 1.0;
            row += 1;
            // Velocity: continuous, or zero at T.
            m[(row, b)] = 1.0;
            m[(row, c)] = 2.0;
            m[(row, d)] = 3.0;
            if i + 1 < n {
                m[(row, 3 * (i + 1))] = -1.0;
            }
            r[(row, e_col(i))] -= 4.0;
            r[(row, e_col(i) + 1)] -= 5.0;
            row += 1;
            // Acceleration continuous at interior knots.
            if i + 1 < n {
                m[(row, c)] = 2.0;
                m[(row, d)] = 6.0;
                m[(row, 3 * (i + 1) + 1)] = -2.0;
                r[(row, e_col(i))] -= 12.0;
                r[(row, e_col(i) + 1)] -= 20.0;
                row += 1;
            }
        }
        // φ̇(0) = 0.
        m[(row, 0)] = 1.0;
        debug_assert_eq!(row + 1, nu);
        // The clamped-spline system is nonsingular for every n ≥ 1.
        let x = m
            .lu()
            .solve(&r)
            .expect("spline continuity system is regular");

        let mut lin = vec![0.0; 6 * n * np];
        let mut offset = vec![0.0; 6 * n];
        for i in 0..n {
            let base = 6 * i;
            if let Some(k) = knot(i) {
                lin[base * np + k] = 1.0;
            }
            for (slot, u) in [(1, 3 * i), (2, 3 * i + 1), (3, 3 * i + 2)] {
                for col in 0..np {
                    lin[(base + slot) * np + col] = x[(u, col)];
                }
                offset[base + slot] = x[(u, np)];
            }
            lin[(base + 4) * np + e_col(i)] = 1.0;
            lin[(base + 5) * np + e_col(i) + 1] = 1.0;
        }
        SplineMap {
            n,
            h: task.duration / n as f64,
            duration: task.duration,
            final_angle: task.final_angle,
            lin,
            offset,
        }
    }

    /// n, the number of pieces.
    pub fn segments(&self) -> usize {
        self.n
    }
    /// h = T/n.
    pub fn step(&self) -> f64 {
        self.h
    }
    /// T.
    pub fn duration(&self) -> f64 {
        self.duration
    }
    /// φ_T.
    pub fn final_angle(&self) -> f64 {
        self.final_angle
    }
    /// 3n − 1, the length of Φ.
    pub fn n_params(&self) -> usize {
        3 * self.n - 1
    }

    /// Row `6i + k` of the map: (coefficients on Φ̂, constant).
    pub fn row(&self, piece: usize, k: usize) -> (&[f64], f64) {
        let np = self.n_params();
        let r = 6 * piece + k;
        (&self.lin[r * np..(r + 1) * np], self.offset[r])
    }

    /// Φ (physical units) → Φ̂ (scaled).
    pub fn scale(&self, phi: &[f64]) -> Vec<f64> {
        let mut out = phi.to_vec();
        let (h4, h5) = (self.h.powi(4), self.h.powi(5));
        for i in 0..self.n {
            out[self.n - 1 + 2 * i] *= h4;
            out[self.n + 2 * i] *= h5;
        }
        out
    }

    /// Φ̂ (scaled) → Φ (physical units).
    pub fn unscale(&self, phi_hat: &[f64]) -> Vec<f64> {
        let mut out = phi_hat.to_vec();
        let (h4, h5) = (self.h.powi(4), self.h.powi(5));
        for i in 0..self.n {
            out[self.n - 1 + 2 * i] /= h4;
            out[self.n + 2 * i] /= h5;
        }
        out
    }

    /// The pieces' scaled coefficients for a given Φ̂.
    pub fn pieces_scaled(&self, phi_hat: &[f64]) -> Vec<Piece> {
        (0..self.n)
            .map(|i| {
                std::array::from_fn(|k| {
                    let (row, c) = self.row(i, k);
                    c + dot(row, phi_hat)
                })
            })
            .collect()
    }

    /// The trajectory for a given Φ (physical units, the paper's (17)).
    pub fn trajectory(&self, phi: &[f64]) -> Trajectory {
        Trajectory {
            pieces: self.pieces_scaled(&self.scale(phi)),
            h: self.h,
        }
    }

    /// The initial Φ (Sec. V): the single cubic satisfying (1), so every
    /// e_i = f_i = 0 and the knots lie on φ_T (3σ² − 2σ³), σ = t/T.
    pub fn initial_phi(&self) -> Vec<f64> {
        let mut phi = vec![0.0; self.n_params()];
        for (j, slot) in phi.iter_mut().take(self.n - 1).enumerate() {
            let s = (j + 1) as f64 / self.n as f64;
            *slot = self.final_angle * s * s * (3.0 - 2.0 * s);
        }
        phi
    }

    /// Which piece holds t, and the local s ∈ [0, 1].
    pub fn locate(&self, t: f64) -> (usize, f64) {
        locate(self.n, self.h, t)
    }
}

fn locate(n: usize, h: f64, t: f64) -> (usize, f64) {
    let i = ((t / h).floor().max(0.0) as usize).min(n - 1);
    (i, t / h - i as f64)
}

/// Basis rows: d^r/ds^r of s^k for r = 0..3, k = 0..5.
pub fn basis(s: f64) -> [Piece; 4] {
    let mut p = [1.0; DEGREE + 1];
    for k in 1..=DEGREE {
        p[k] = p[k - 1] * s;
    }
    let mut out = [[0.0; DEGREE + 1]; 4];
    for k in 0..=DEGREE {
        let kf = k as f64;
        out[0][k] = p[k];
        if k >= 1 {
            out[1][k] = kf * p[k - 1];
        }
        if k >= 2 {
            out[2][k] = kf * (kf - 1.0) * p[k - 2];
        }
        if k >= 3 {
            out[3][k] = kf * (kf - 1.0) * (kf - 2.0) * p[k - 3];
        }
    }
    out
}

pub(crate) fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// A concrete motion φ(t), for time histories and checks.
#[derive(Clone, Debug, PartialEq)]
pub struct Trajectory {
    pieces: Vec<Piece>,
    h: f64,
}

impl Trajectory {
    /// [φ, φ̇, φ̈, φ⃛] at t ∈ [0, T] (clamped to the nearest piece outside).
    pub fn eval(&self, t: f64) -> [f64; 4] {
        let (i, s) = locate(self.pieces.len(), self.h, t);
        let b = basis(s);
        let p = &self.pieces[i];
        let mut out = [0.0; 4];
        let mut scale = 1.0;
        for (o, row) in out.iter_mut().zip(&b) {
            *o = dot(row, p) / scale;
            scale *= self.h;
        }
        out
    }

    /// The physical coefficients [φ_i, b_i, c_i, d_i, e_i, f_i] of (15).
    pub fn coefficients(&self) -> Vec<Piece> {
        self.pieces
            .iter()
            .map(|p| std::array::from_fn(|k| p[k] / self.h.powi(k as i32)))
            .collect()
    }
}

/// The affine subspace Φ̂ = P y + p0 the optimiser moves in, for one
/// spline kind and set of rest ends. y = [knots φ_1..φ_{n−1}; w], where w
/// are coordinates of the free (ê, f̂) directions left by the rest
/// conditions. Keeping the knots as the leading coordinates lets the
/// solver reparameterise them for the ordering constraint.
#[derive(Clone, Debug)]
pub struct Subspace {
    kind: SplineKind,
    rest: RestEnds,
    n_knots: usize,
    dim: usize,
    /// Row-major (3n−1) × dim.
    p: Vec<f64>,
    p0: Vec<f64>,
}

impl Subspace {
    /// Builds the subspace; fails where the rest conditions leave no
    /// consistent (ê, f̂) (e.g. the cubic variant with any rest end).
    pub fn new(map: &SplineMap, kind: SplineKind, rest: RestEnds) -> Result<Self, SplineError> {
        let n = map.segments();
        let np = map.n_params();
        let nk = n - 1;
        let nef = match kind {
            SplineKind::Quintic => 2 * n,
            SplineKind::Cubic => 0,
        };
        // Rest rows: φ̈ ∝ 2ĉ + 6d̂ s + 12ê s² + 20f̂ s³, φ⃛ ∝ 6d̂ + 24ê s + 60f̂ s².
        let mut cons: Vec<(Vec<f64>, f64)> = Vec::new();
        let mut add = |piece: usize, s: f64| {
            let b = basis(s);
            for r in [2usize, 3] {
                let mut row = vec![0.0; np];
                let mut c = 0.0;
                for (k, &bk) in b[r].iter().enumerate() {
                    let (lr, lc) = map.row(piece, k);
                    for (x, l) in row.iter_mut().zip(lr) {
                        *x += bk * l;
                    }
                    c += bk * lc;
                }
                cons.push((row, c));
            }
        };
        if rest.start {
            add(0, 0.0);
        }
        if rest.end {
            add(n - 1, 1.0);
        }
        let nr = cons.len();
        let infeasible = SplineError::RestInfeasible {
            kind,
            n,
            ends: rest,
        };
        if nr > nef {
            return Err(infeasible);
        }
        // Without rest the map is the coordinate embedding.
        let (dim, p, p0) = if nr == 0 {
            let dim = nk + nef;
            let mut p = vec![0.0; np * dim];
            for j in 0..dim {
                p[j * dim + j] = 1.0;
            }
            (dim, p, vec![0.0; np])
        } else {
            // C_ef ef = −(c0 + C_k knots): particular solution by pseudo-inverse,
            // free directions from the null space (right singular vectors).
            let cef = DMatrix::from_fn(nr, nef, |i, j| cons[i].0[nk + j]);
            let ck = DMatrix::from_fn(nr, nk, |i, j| cons[i].0[j]);
            let c0 = DVector::from_fn(nr, |i, _| cons[i].1);
            // Pad to a square matrix so nalgebra's SVD returns the full V.
            let mut sq = DMatrix::<f64>::zeros(nef, nef);
            sq.view_mut((0, 0), (nr, nef)).copy_from(&cef);
            let svd = sq.svd(true, true);
            let smax = svd.singular_values.max();
            let tol = 1e-10 * smax.max(1e-300);
            let v_t = svd.v_t.clone().expect("V requested");
            let mut null = Vec::new();
            let mut rank = 0;
            for (idx, &sv) in svd.singular_values.iter().enumerate() {
                if sv > tol {
                    rank += 1;
                } else {
                    null.push(idx);
                }
            }
            if rank < nr {
                return Err(infeasible);
            }
            let pinv = svd
                .pseudo_inverse(tol)
                .expect("SVD with U and V")
                .columns(0, nr)
                .into_owned();
            let part_k = -(&pinv * &ck); // nef × nk
            let part_0 = -(&pinv * &c0); // nef
            let m = null.len();
            let dim = nk + m;
            let mut p = vec![0.0; np * dim];
            let mut p0 = vec![0.0; np];
            for j in 0..nk {
                p[j * dim + j] = 1.0;
            }
            for a in 0..nef {
                let r = nk + a;
                for j in 0..nk {
                    p[r * dim + j] = part_k[(a, j)];
                }
                for (c, &idx) in null.iter().enumerate() {
                    p[r * dim + nk + c] = v_t[(idx, a)];
                }
                p0[r] = part_0[a];
            }
            (dim, p, p0)
        };
        Ok(Subspace {
            kind,
            rest,
            n_knots: nk,
            dim,
            p,
            p0,
        })
    }

    pub fn kind(&self) -> SplineKind {
        self.kind
    }
    pub fn rest(&self) -> RestEnds {
        self.rest
    }
    /// Length of y.
    pub fn dim(&self) -> usize {
        self.dim
    }
    /// n − 1: the first `n_knots` entries of y are the knots.
    pub fn n_knots(&self) -> usize {
        self.n_knots
    }

    /// Φ̂ = P y + p0.
    pub fn phi_hat(&self, y: &[f64]) -> Vec<f64> {
        (0..self.p0.len())
            .map(|r| self.p0[r] + dot(&self.p[r * self.dim..(r + 1) * self.dim], y))
            .collect()
    }

    /// Row r of P and p0[r].
    pub fn row(&self, r: usize) -> (&[f64], f64) {
        (&self.p[r * self.dim..(r + 1) * self.dim], self.p0[r])
    }

    /// The point of the subspace nearest (in ê, f̂) to Φ̂ with the given
    /// knots: y = [knots; Nᵀ(ef − ef_p)]. Used to start from the cubic.
    pub fn project(&self, phi_hat: &[f64]) -> Vec<f64> {
        let nk = self.n_knots;
        let mut y = vec![0.0; self.dim];
        y[..nk].copy_from_slice(&phi_hat[..nk]);
        // ef_p for these knots (w = 0); the null-space columns are orthonormal.
        let at_zero = self.phi_hat(&y);
        for (c, yc) in y.iter_mut().enumerate().skip(nk) {
            *yc = (nk..phi_hat.len())
                .map(|r| self.p[r * self.dim + c] * (phi_hat[r] - at_zero[r]))
                .sum();
        }
        y
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn task(n: usize) -> Task {
        Task {
            duration: 2.0,
            final_angle: std::f64::consts::FRAC_PI_2,
            segments: n,
        }
    }

    #[test]
    fn initial_phi_is_the_single_cubic() {
        for n in [1, 2, 4, 7] {
            let map = SplineMap::new(&task(n));
            let tr = map.trajectory(&map.initial_phi());
            for k in 0..=40 {
                let t = 2.0 * k as f64 / 40.0;
                let s = t / 2.0;
                let want = std::f64::consts::FRAC_PI_2 * s * s * (3.0 - 2.0 * s);
                assert!((tr.eval(t)[0] - want).abs() < 1e-12, "n={n} t={t}");
            }
        }
    }
}
