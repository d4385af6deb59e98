//! The door motion φ(t): n quintic pieces (15) joined by (16), with the
//! boundary conditions (1), parameterised by the 3n−1 numbers Φ of (17).
//!
//! Internally every piece is written in its local unit variable
//! s = (t − t_i)/h, with scaled coefficients ĉ_k = c_k h^k, so that the
//! linear algebra is O(1)-conditioned for any n and T. Φ in the public API is
//! the paper's, in physical units (e_i in rad/s⁴, f_i in rad/s⁵).

use door_params::Task;
use nalgebra::DMatrix;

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

impl SplineKind {
    /// "quintic" or "cubic", as the CLI's `--spline` spells it.
    pub fn name(&self) -> &'static str {
        match self {
            SplineKind::Quintic => "quintic",
            SplineKind::Cubic => "cubic",
        }
    }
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

    /// A start that opens the door earlier (p < 1) or later (p > 1) than
    /// the single cubic: knots on φ_T (3σ² − 2σ³) at σ = (t/T)^p, every
    /// e_i = f_i = 0 (p = 1 is [`SplineMap::initial_phi`]).
    pub fn warped_phi(&self, p: f64) -> Vec<f64> {
        let mut phi = vec![0.0; self.n_params()];
        for (j, slot) in phi.iter_mut().take(self.n - 1).enumerate() {
            let s = ((j + 1) as f64 / self.n as f64).powf(p);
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

pub fn dot(a: &[f64], b: &[f64]) -> f64 {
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
