//! The quadrature nodes of one rule with the motion at each: per node, the
//! affine map y → (φ, φ̇, φ̈), built once per (rule, subspace), so that a
//! block of [`LANES`] nodes' states and the gradient's pull-back are small
//! dense products (`blocked`) besides the model.

use crate::dynamics::wide::{wide, Wide};
use crate::dynamics::{DoorState, Lanes, LANES};

use super::blocked;

use super::quadrature::Rule;
use super::spline::{basis, SplineMap, DEGREE};
use super::subspace::Subspace;

/// Per quadrature node, the affine map y → (φ, φ̇, φ̈) = L y + c,
/// precomputed once, in two layouts of L, each in the order its product
/// sums in so that both give the bits of plain per-node loops: lane-major
/// for the states (a block's nodes side by side) and chunk-major for the
/// pull-back ([`LANES`] coordinates of y side by side, node after node).
/// Block b holds nodes b·LANES.. with lane l = node b·LANES + l; a short
/// last block repeats its last node with weight 0.
#[derive(Clone, Debug)]
pub struct NodeMaps {
    dim: usize,
    t: Vec<f64>,
    w: Vec<f64>,
    /// Per block, `w` padded with zeros.
    w_lanes: Vec<Lanes>,
    /// Entry (b·3 + r)·dim + k: L[node, r, k] of block b's nodes.
    lin_lanes: Vec<Lanes>,
    /// Entry (((b·J + j)·LANES + l)·3 + r)·LANES + i, with J chunks of y:
    /// L[node b·LANES + l, r, j·LANES + i], 0 beyond `dim`.
    lin_chunks: Vec<f64>,
    /// Per block and row, c.
    off: Vec<[Lanes; 3]>,
    /// The rule's subintervals (a, b, GL nodes).
    parts: Vec<(f64, f64, usize)>,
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
        let blocks = nodes.div_ceil(LANES);
        let node = |b: usize, l: usize| (b * LANES + l).min(nodes - 1);
        let real = |b: usize, l: usize| b * LANES + l < nodes;
        let mut lin_lanes = Vec::with_capacity(blocks * 3 * dim);
        for b in 0..blocks {
            for rk in 0..3 * dim {
                lin_lanes.push(Lanes(std::array::from_fn(|l| {
                    lin[node(b, l) * 3 * dim + rk]
                })));
            }
        }
        let chunks = dim.div_ceil(LANES);
        let mut lin_chunks = Vec::with_capacity(blocks * chunks * 3 * LANES * LANES);
        for b in 0..blocks {
            for j in 0..chunks {
                for l in 0..LANES {
                    let rows = &lin[node(b, l) * 3 * dim..][..3 * dim];
                    for row in rows.chunks_exact(dim) {
                        let part = &row[j * LANES..row.len().min((j + 1) * LANES)];
                        lin_chunks.extend_from_slice(part);
                        lin_chunks.extend(std::iter::repeat_n(0.0, LANES - part.len()));
                    }
                }
            }
        }
        let w_lanes = (0..blocks)
            .map(|b| {
                Lanes(std::array::from_fn(|l| {
                    if real(b, l) {
                        rule.w[node(b, l)]
                    } else {
                        0.0
                    }
                }))
            })
            .collect();
        let off = (0..blocks)
            .map(|b| [0, 1, 2].map(|r| Lanes(std::array::from_fn(|l| off[node(b, l)][r]))))
            .collect();
        NodeMaps {
            dim,
            t: rule.t.clone(),
            w: rule.w.clone(),
            w_lanes,
            lin_lanes,
            lin_chunks,
            off,
            parts: rule.parts.clone(),
        }
    }

    /// The rule's subintervals (a, b, GL nodes), in increasing t.
    pub fn parts(&self) -> &[(f64, f64, usize)] {
        &self.parts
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

    /// (φ, φ̇, φ̈) at node q: lane q of its block's states, to the bit.
    #[inline]
    pub fn state(&self, q: usize, y: &[f64]) -> DoorState {
        let o = &self.off[q / LANES];
        [0, 1, 2].map(|r| {
            let lin: f64 = self.row(q, r).zip(y).map(|(l, y)| l * y).sum();
            o[r].0[q % LANES] + lin
        })
    }

    /// Node weights.
    pub fn weights(&self) -> &[f64] {
        &self.w
    }

    /// Row r (0: φ, 1: φ̇, 2: φ̈) of node q's map: `dim` values.
    #[inline]
    pub fn row(&self, q: usize, r: usize) -> impl Iterator<Item = f64> + '_ {
        let (b, l, chunks) = (q / LANES, q % LANES, self.chunks());
        let chunk = move |j: usize| {
            let at = (((b * chunks + j) * LANES + l) * 3 + r) * LANES;
            &self.lin_chunks[at..at + LANES]
        };
        (0..chunks).flat_map(chunk).copied().take(self.dim)
    }

    /// Chunks of [`LANES`] coordinates in y.
    fn chunks(&self) -> usize {
        self.dim.div_ceil(LANES)
    }

    /// The length of the pull-back's accumulator: `dim` rounded up to a
    /// multiple of [`LANES`].
    pub fn stride(&self) -> usize {
        self.chunks() * LANES
    }

    /// Number of blocks of [`LANES`] nodes.
    pub fn blocks(&self) -> usize {
        self.off.len()
    }

    /// Real nodes in block b (the rest repeat its last node).
    pub fn block_len(&self, b: usize) -> usize {
        LANES.min(self.t.len() - b * LANES)
    }

    /// Block b's weights (0 on repeated nodes).
    pub fn block_weights(&self, b: usize) -> Lanes {
        self.w_lanes[b]
    }

    /// Block b's rows of L, row r at [r·dim, (r + 1)·dim).
    #[inline]
    fn block(&self, b: usize) -> &[Lanes] {
        &self.lin_lanes[b * 3 * self.dim..(b + 1) * 3 * self.dim]
    }

    /// (φ, φ̇, φ̈) of block b's nodes: L_b y + c_b, summed over y in order
    /// as [`NodeMaps::state`] does.
    #[inline]
    pub fn block_states(&self, b: usize, y: &[f64]) -> [Lanes; 3] {
        let (rows, off) = (self.block(b), &self.off[b]);
        let y = &y[..self.dim];
        match wide() {
            // SAFETY: `wide` checked that the CPU has the extension.
            #[cfg(target_arch = "x86_64")]
            Wide::Avx512 => unsafe { blocked::states_avx512(rows, off, y) },
            // SAFETY: as above.
            #[cfg(target_arch = "x86_64")]
            Wide::Avx2 => unsafe { blocked::states_avx2(rows, off, y) },
            _ => blocked::states(rows, off, y),
        }
    }

    /// The pull-back acc += Σ_q Σ_r c[r]_q L[q, r] over block b's real
    /// nodes q in order (`acc` of length [`NodeMaps::stride`]), the order
    /// of a plain loop over the nodes.
    #[inline]
    pub fn pull_back(&self, b: usize, c: &[Lanes; 3], acc: &mut [f64]) {
        let per_block = self.chunks() * LANES * 3 * LANES;
        let rows = &self.lin_chunks[b * per_block..(b + 1) * per_block];
        // Coefficients in the rows' order: node, then row.
        let mut cs = [0.0; 3 * LANES];
        for (l, node) in cs.chunks_exact_mut(3).enumerate() {
            for (v, c) in node.iter_mut().zip(c) {
                *v = c.0[l];
            }
        }
        let (cs, acc) = (&cs[..3 * self.block_len(b)], &mut acc[..self.stride()]);
        match wide() {
            // SAFETY: `wide` checked that the CPU has the extension.
            #[cfg(target_arch = "x86_64")]
            Wide::Avx512 => unsafe { blocked::pull_back_avx512(rows, cs, acc) },
            // SAFETY: as above.
            #[cfg(target_arch = "x86_64")]
            Wide::Avx2 => unsafe { blocked::pull_back_avx2(rows, cs, acc) },
            _ => blocked::pull_back(rows, cs, acc),
        }
    }
}
