//! The quadrature nodes of one rule with the motion at each: per node, the
//! affine map y → (φ, φ̇, φ̈), built once per (rule, subspace) so that an
//! evaluation costs three short dot products per node besides the model.

use crate::dynamics::DoorState;

use super::quadrature::Rule;
use super::spline::{basis, dot, SplineMap, DEGREE};
use super::subspace::Subspace;

/// Per quadrature node, the affine map y → (φ, φ̇, φ̈): precomputed once so
/// an evaluation costs three short dot products per node besides the model.
#[derive(Clone, Debug)]
pub struct NodeMaps {
    dim: usize,
    t: Vec<f64>,
    w: Vec<f64>,
    /// Node-major, 3 rows of length `dim` per node.
    lin: Vec<f64>,
    off: Vec<[f64; 3]>,
}

impl NodeMaps {
    pub fn new(map: &SplineMap, sub: &Subspace, rule: &Rule) -> Self {
        let dim = sub.dim();
        let n = map.segments();
        // Per piece: coefficient k as an affine function of y (Q_i = L_i P).
        let mut q = vec![0.0; n * 6 * dim];
        let mut q0 = vec![0.0; n * 6];
        for i in 0..n {
            for k in 0..=DEGREE {
                let dst = &mut q[(i * 6 + k) * dim..(i * 6 + k + 1) * dim];
                q0[i * 6 + k] = sub.coefficient(map, i, k, dst);
            }
        }
        let h = map.step();
        let scale = [1.0, 1.0 / h, 1.0 / (h * h)];
        let nodes = rule.len();
        let mut lin = vec![0.0; nodes * 3 * dim];
        let mut off = vec![[0.0; 3]; nodes];
        for (node, &t) in rule.t.iter().enumerate() {
            let (i, s) = map.locate(t);
            let b = basis(s);
            for r in 0..3 {
                let dst = &mut lin[(node * 3 + r) * dim..(node * 3 + r + 1) * dim];
                let mut c = 0.0;
                for k in 0..=DEGREE {
                    let coef = b[r][k] * scale[r];
                    if coef != 0.0 {
                        let src = &q[(i * 6 + k) * dim..(i * 6 + k + 1) * dim];
                        for (d, s) in dst.iter_mut().zip(src) {
                            *d += coef * s;
                        }
                        c += coef * q0[i * 6 + k];
                    }
                }
                off[node][r] = c;
            }
        }
        NodeMaps {
            dim,
            t: rule.t.clone(),
            w: rule.w.clone(),
            lin,
            off,
        }
    }

    /// Length of y.
    pub fn dim(&self) -> usize {
        self.dim
    }
    /// Number of nodes.
    pub fn len(&self) -> usize {
        self.t.len()
    }
    pub fn is_empty(&self) -> bool {
        self.t.is_empty()
    }
    /// Node times.
    pub fn times(&self) -> &[f64] {
        &self.t
    }

    /// (φ, φ̇, φ̈) at node q.
    #[inline]
    pub fn state(&self, q: usize, y: &[f64]) -> DoorState {
        let d = self.dim;
        let base = q * 3 * d;
        let o = &self.off[q];
        [
            o[0] + dot(&self.lin[base..base + d], y),
            o[1] + dot(&self.lin[base + d..base + 2 * d], y),
            o[2] + dot(&self.lin[base + 2 * d..base + 3 * d], y),
        ]
    }

    /// Node weights.
    pub fn weights(&self) -> &[f64] {
        &self.w
    }

    /// Row r (0: φ, 1: φ̇, 2: φ̈) of node q's map, of length `dim`.
    #[inline]
    pub fn row(&self, q: usize, r: usize) -> &[f64] {
        let d = self.dim;
        let base = (q * 3 + r) * d;
        &self.lin[base..base + d]
    }
}
