//! Adaptive Gauss–Kronrod (G7–K15) integration on a partition of [0, T]:
//! the dense integral that every solve's cost is checked against, since
//! the optimiser minimises the quadrature, not the integral, and hides cost
//! between its nodes wherever it can (docs/model.md).
//!
//! Global adaptivity as in QUADPACK's QAG: the leaf with the largest error
//! estimate |K15 − G7| is bisected until the estimates sum to the target.
//! The integrand is evaluated in batches (all nodes of the leaves being
//! split at once), so a caller can use the batched kernels.

use std::collections::BinaryHeap;

/// Kronrod abscissae on [0, 1] of the 15-point rule (x and −x), with the
/// 7-point Gauss abscissae at the odd positions (QUADPACK's qk15).
const XGK: [f64; 8] = [
    0.991_455_371_120_812_6,
    0.949_107_912_342_758_5,
    0.864_864_423_359_769_1,
    0.741_531_185_599_394_4,
    0.586_087_235_467_691_1,
    0.405_845_151_377_397_2,
    0.207_784_955_007_898_5,
    0.0,
];
/// Kronrod weights, matching [`XGK`].
const WGK: [f64; 8] = [
    0.022_935_322_010_529_22,
    0.063_092_092_629_978_55,
    0.104_790_010_322_250_2,
    0.140_653_259_715_525_9,
    0.169_004_726_639_267_9,
    0.190_350_578_064_785_4,
    0.204_432_940_075_298_9,
    0.209_482_141_084_727_8,
];
/// Gauss weights of the abscissae XGK[1], XGK[3], XGK[5], XGK[7].
const WG: [f64; 4] = [
    0.129_484_966_168_869_7,
    0.279_705_391_489_276_7,
    0.381_830_050_505_118_9,
    0.417_959_183_673_469_4,
];

/// Evaluations per interval.
pub const NODES: usize = 15;

/// The 15 Kronrod nodes of [a, b], in increasing order.
pub fn nodes(a: f64, b: f64) -> [f64; NODES] {
    let (c, r) = (0.5 * (a + b), 0.5 * (b - a));
    std::array::from_fn(|k| {
        if k < 7 {
            c - r * XGK[k]
        } else {
            c + r * XGK[14 - k]
        }
    })
}

/// K15 and G7 on [a, b] from the integrand at [`nodes`], and ∫|f|.
fn rules(a: f64, b: f64, f: &[f64]) -> (f64, f64, f64) {
    let r = 0.5 * (b - a);
    let (mut k, mut g, mut abs) = (0.0, 0.0, 0.0);
    for (i, &fi) in f.iter().enumerate() {
        let j = if i < 7 { i } else { 14 - i };
        k += WGK[j] * fi;
        abs += WGK[j] * fi.abs();
        if j % 2 == 1 {
            g += WG[j / 2] * fi;
        }
    }
    (r * k, r * g, r * abs)
}

/// One interval of the final partition.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Leaf {
    pub a: f64,
    pub b: f64,
    /// K15 on [a, b].
    pub value: f64,
    /// The error estimate, |K15 − G7| (floored at the rounding level).
    pub error: f64,
    /// Index of the initial part it came from.
    pub part: usize,
    /// Whether it is a piece of a split part (not a whole initial part).
    pub split: bool,
}

impl Eq for Leaf {}
impl PartialOrd for Leaf {
    fn partial_cmp(&self, other: &Self) -> Option<std::cmp::Ordering> {
        Some(self.cmp(other))
    }
}
impl Ord for Leaf {
    fn cmp(&self, other: &Self) -> std::cmp::Ordering {
        self.error.total_cmp(&other.error)
    }
}

/// The adaptive integral over a partition.
#[derive(Clone, Debug, PartialEq)]
pub struct Integral {
    /// Σ K15 over the leaves.
    pub value: f64,
    /// Σ error estimates.
    pub error: f64,
    /// The leaves, in increasing t.
    pub leaves: Vec<Leaf>,
    /// Integrand evaluations.
    pub evaluations: usize,
}

/// Limits of one adaptive integration.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Target {
    /// Stop when the error estimates sum to rel·|value| ...
    pub rel: f64,
    /// ... or when there are this many leaves ...
    pub max_leaves: usize,
    /// ... and never split a leaf narrower than this [s].
    pub min_width: f64,
}

/// ∫ f over the union of `parts` (each (a, b), a < b, disjoint), adaptively.
/// `f(t, out)` fills out[i] = f(t[i]) for a batch and returns false where
/// it has no finite value; then the integral is None.
pub fn integrate(
    parts: &[(f64, f64)],
    target: &Target,
    f: &mut dyn FnMut(&[f64], &mut [f64]) -> bool,
) -> Option<Integral> {
    let mut evaluations = 0;
    let mut eval = |ivs: &[(f64, f64, usize, bool)]| -> Option<Vec<Leaf>> {
        let t: Vec<f64> = ivs.iter().flat_map(|&(a, b, ..)| nodes(a, b)).collect();
        let mut v = vec![0.0; t.len()];
        evaluations += t.len();
        if !f(&t, &mut v) || !v.iter().all(|x| x.is_finite()) {
            return None;
        }
        Some(
            ivs.iter()
                .zip(v.chunks_exact(NODES))
                .map(|(&(a, b, part, split), fv)| {
                    let (k, g, abs) = rules(a, b, fv);
                    Leaf {
                        a,
                        b,
                        value: k,
                        error: (k - g).abs().max(50.0 * f64::EPSILON * abs),
                        part,
                        split,
                    }
                })
                .collect(),
        )
    };
    let initial: Vec<_> = parts
        .iter()
        .enumerate()
        .map(|(i, &(a, b))| (a, b, i, false))
        .collect();
    let mut heap: BinaryHeap<Leaf> = eval(&initial)?.into_iter().collect();
    // Leaves too narrow to split, out of the heap.
    let mut done: Vec<Leaf> = Vec::new();
    let (mut value, mut error) = heap
        .iter()
        .fold((0.0, 0.0), |(v, e), l| (v + l.value, e + l.error));
    while error > target.rel * value.abs() && heap.len() + done.len() < target.max_leaves {
        let Some(worst) = heap.pop() else { break };
        let mid = 0.5 * (worst.a + worst.b);
        if worst.b - worst.a < 2.0 * target.min_width || mid <= worst.a || mid >= worst.b {
            done.push(worst);
            continue;
        }
        let halves = [
            (worst.a, mid, worst.part, true),
            (mid, worst.b, worst.part, true),
        ];
        let new = eval(&halves)?;
        value += new[0].value + new[1].value - worst.value;
        error += new[0].error + new[1].error - worst.error;
        heap.extend(new);
    }
    let mut leaves: Vec<Leaf> = heap.into_vec();
    leaves.extend(done);
    leaves.sort_by(|p, q| p.a.total_cmp(&q.a));
    // Exact sums of the final leaves in t (the running ones drift).
    let (value, error) = leaves
        .iter()
        .fold((0.0, 0.0), |(v, e), l| (v + l.value, e + l.error));
    Some(Integral {
        value,
        error,
        leaves,
        evaluations,
    })
}
