//! The node maps' blocked products over [`LANES`] nodes: a block's states
//! L_b y + c_b (vectorised over the lanes) and the gradient's pull-back
//! acc += L_bᵀ c (over the coordinates of y, node after node), each
//! compiled for the baseline, AVX2 and AVX-512 (chosen at run time by the
//! caller). Plain IEEE operations in the order of the per-node loops, no
//! FMA, so every variant gives their bits.

use crate::dynamics::{Lanes, LANES};

/// L_b y + c_b, each lane summed over y in order from −0 (as
/// `Iterator::sum`); `rows` lane-major, row r at [r·d, (r + 1)·d) with
/// d = `y.len()`.
#[inline(always)]
pub fn states(rows: &[Lanes], off: &[Lanes; 3], y: &[f64]) -> [Lanes; 3] {
    let d = y.len();
    let mut s = [[-0.0; LANES]; 3];
    for (r, sr) in s.iter_mut().enumerate() {
        for (row, &yk) in rows[r * d..(r + 1) * d].iter().zip(y) {
            for (v, &l) in sr.iter_mut().zip(&row.0) {
                *v += l * yk;
            }
        }
        for (v, &o) in sr.iter_mut().zip(&off[r].0) {
            *v += o;
        }
    }
    s.map(Lanes)
}

/// acc += Σ_i cs[i] row_i, the rows in order: `rows` holds, per chunk j
/// of [`LANES`] coordinates, [`LANES`] × 3 rows of [`LANES`] (node, then
/// φ/φ̇/φ̈), of which the first `cs.len()` count. Each chunk of the sum is
/// a chain of adds in node order, kept in a register; up to 4 chunks run
/// side by side, so that their chains overlap.
#[inline(always)]
pub fn pull_back(rows: &[f64], cs: &[f64], acc: &mut [f64]) {
    match acc.len() / LANES {
        1 => chunks::<1>(rows, cs, acc),
        2 => chunks::<2>(rows, cs, acc),
        3 => chunks::<3>(rows, cs, acc),
        4 => chunks::<4>(rows, cs, acc),
        _ => {
            let per_chunk = 3 * LANES * LANES;
            for (acc, rows) in acc
                .chunks_exact_mut(LANES)
                .zip(rows.chunks_exact(per_chunk))
            {
                chunks::<1>(rows, cs, acc);
            }
        }
    }
}

/// [`pull_back`] for `J` chunks.
#[inline(always)]
fn chunks<const J: usize>(rows: &[f64], cs: &[f64], acc: &mut [f64]) {
    let per_chunk = 3 * LANES * LANES;
    let mut a = [[0.0; LANES]; J];
    for (j, a) in a.iter_mut().enumerate() {
        a.copy_from_slice(&acc[j * LANES..(j + 1) * LANES]);
    }
    let rows: [&[f64]; J] = std::array::from_fn(|j| &rows[j * per_chunk..(j + 1) * per_chunk]);
    for (i, &c) in cs.iter().enumerate() {
        for (a, rows) in a.iter_mut().zip(&rows) {
            for (a, &v) in a.iter_mut().zip(&rows[i * LANES..(i + 1) * LANES]) {
                *a += c * v;
            }
        }
    }
    for (j, a) in a.iter().enumerate() {
        acc[j * LANES..(j + 1) * LANES].copy_from_slice(a);
    }
}

macro_rules! variants {
    ($feature:literal, $states:ident, $pull_back:ident) => {
        /// [`states`] with the extension.
        #[cfg(target_arch = "x86_64")]
        #[target_feature(enable = $feature)]
        pub fn $states(rows: &[Lanes], off: &[Lanes; 3], y: &[f64]) -> [Lanes; 3] {
            states(rows, off, y)
        }
        /// [`pull_back`] with the extension.
        #[cfg(target_arch = "x86_64")]
        #[target_feature(enable = $feature)]
        pub fn $pull_back(rows: &[f64], cs: &[f64], acc: &mut [f64]) {
            pull_back(rows, cs, acc)
        }
    };
}
variants!("avx2", states_avx2, pull_back_avx2);
variants!("avx512f", states_avx512, pull_back_avx512);
