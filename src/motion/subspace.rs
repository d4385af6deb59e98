//! The affine subspaces of Φ the optimiser moves in: all of it, or the
//! motions at rest (φ̈ = φ⃛ = 0, Sec. VI-A) at a singular end.

use nalgebra::{DMatrix, DVector};

use super::spline::{basis, dot, SplineKind, SplineMap};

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

    /// Coefficient k of piece i as an affine function of y, row (L_i P)_k:
    /// adds its y-coefficients to `dst` (length `dim`, usually zeroed) and
    /// returns its constant.
    pub fn coefficient(&self, map: &SplineMap, piece: usize, k: usize, dst: &mut [f64]) -> f64 {
        let (lrow, lc) = map.row(piece, k);
        let mut c = lc;
        for (r, &l) in lrow.iter().enumerate().take(map.n_params()) {
            if l != 0.0 {
                let (prow, p0) = self.row(r);
                for (d, p) in dst.iter_mut().zip(prow) {
                    *d += l * p;
                }
                c += l * p0;
            }
        }
        c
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
