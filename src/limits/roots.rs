//! The real roots of a polynomial in the open interval (0, 1), by
//! recursion on its derivative: between consecutive critical points the
//! polynomial is monotone, so each sign change there brackets exactly one
//! root, found by bisection to full precision.

/// The highest degree solved on the stack (the path bounds' quintics and
/// their derivatives); higher ones go through the same steps on the heap.
const STACK_DEGREE: usize = 7;

use crate::numerics::{bisect as halve, horner as eval, Halvings};

/// Room for the roots of a polynomial of degree ≤ [`STACK_DEGREE`].
#[derive(Clone, Copy)]
struct Roots {
    len: usize,
    at: [f64; STACK_DEGREE],
}

impl Roots {
    const EMPTY: Roots = Roots {
        len: 0,
        at: [0.0; STACK_DEGREE],
    };
    fn push(&mut self, s: f64) {
        self.at[self.len] = s;
        self.len += 1;
    }
    fn as_slice(&self) -> &[f64] {
        &self.at[..self.len]
    }
}

/// The roots of Σ a_k s^k in (0, 1), increasing.
pub fn roots_in_unit(a: &[f64]) -> Vec<f64> {
    match a.iter().rposition(|c| *c != 0.0) {
        Some(deg) if deg <= STACK_DEGREE => roots_small(&a[..=deg]).as_slice().to_vec(),
        _ => roots_heap(a),
    }
}

/// The same steps as [`roots_heap`] (the same arithmetic, in the same
/// order, so the same bits), without allocating: `a` has degree
/// exactly `a.len() − 1` ≤ [`STACK_DEGREE`].
fn roots_small(a: &[f64]) -> Roots {
    let deg = a.len() - 1;
    let mut out = Roots::EMPTY;
    match deg {
        0 => {}
        1 => out.push(-a[0] / a[1]),
        2 => {
            let (c, b, q) = (a[0], a[1], a[2]);
            let disc = b * b - 4.0 * q * c;
            if disc >= 0.0 {
                let r = -0.5 * (b + b.signum() * disc.sqrt());
                if r == 0.0 {
                    out.push(0.0);
                } else {
                    out.push(r / q);
                    out.push(c / r);
                }
            }
        }
        _ => {
            let mut d = [0.0; STACK_DEGREE];
            for k in 1..=deg {
                d[k - 1] = k as f64 * a[k];
            }
            // d has degree deg − 1 exactly: a[deg] ≠ 0.
            let inner = roots_small(&d[..deg]);
            let mut edges = [0.0; STACK_DEGREE + 2];
            edges[1..=inner.len].copy_from_slice(inner.as_slice());
            edges[inner.len + 1] = 1.0;
            for w in edges[..inner.len + 2].windows(2) {
                if let Some(r) = bisect(a, w[0], w[1]) {
                    out.push(r);
                }
            }
        }
    }
    finish(&mut out.at[..out.len], &mut out.len);
    out
}

/// The root of the monotone `a` between `lo` and `hi` where it changes
/// sign there (`lo` itself where a(lo) = 0), by bisection.
#[inline]
fn bisect(a: &[f64], lo: f64, hi: f64) -> Option<f64> {
    let (flo, fhi) = (eval(a, lo), eval(a, hi));
    if flo == 0.0 {
        return Some(lo);
    }
    if flo.signum() == fhi.signum() {
        return None;
    }
    // An exact zero is the root: the first one met is kept.
    let sign = flo.signum();
    let zero = std::cell::Cell::new(None);
    let (lo, hi) = halve(lo, hi, Halvings::Steps(200), &|m| {
        if zero.get().is_some() {
            return true;
        }
        let f = eval(a, m);
        if f == 0.0 {
            zero.set(Some(m));
        }
        f == 0.0 || f.signum() != sign
    });
    Some(zero.get().unwrap_or(0.5 * (lo + hi)))
}

/// Keeps the roots inside (0, 1), sorted, without near-duplicates (as
/// `retain`, `sort_by(total_cmp)` and `dedup_by` do): `len` is updated.
fn finish(r: &mut [f64], len: &mut usize) {
    let mut n = 0;
    for i in 0..r.len() {
        let s = r[i];
        if s > 0.0 && s < 1.0 {
            r[n] = s;
            n += 1;
        }
    }
    let r = &mut r[..n];
    // Insertion sort by total_cmp: equal keys are equal bits, so any
    // stable or unstable order gives the same sequence.
    for i in 1..r.len() {
        let mut j = i;
        while j > 0 && r[j - 1].total_cmp(&r[j]).is_gt() {
            r.swap(j - 1, j);
            j -= 1;
        }
    }
    let mut kept = 0;
    for i in 0..r.len() {
        if kept > 0 && (r[i] - r[kept - 1]).abs() < 1e-14 {
            continue;
        }
        r[kept] = r[i];
        kept += 1;
    }
    *len = kept;
}

/// The general case (any degree), on the heap: the original
/// implementation, public only so that a test can hold the stack one to
/// its bits.
#[doc(hidden)]
pub fn roots_heap(a: &[f64]) -> Vec<f64> {
    let Some(deg) = a.iter().rposition(|c| *c != 0.0) else {
        return Vec::new();
    };
    let inside = |s: f64| s > 0.0 && s < 1.0;
    let mut out = match deg {
        0 => Vec::new(),
        1 => vec![-a[0] / a[1]],
        2 => {
            let (c, b, q) = (a[0], a[1], a[2]);
            let disc = b * b - 4.0 * q * c;
            if disc < 0.0 {
                Vec::new()
            } else {
                let r = -0.5 * (b + b.signum() * disc.sqrt());
                if r == 0.0 {
                    vec![0.0]
                } else {
                    vec![r / q, c / r]
                }
            }
        }
        _ => {
            let d: Vec<f64> = (1..=deg).map(|k| k as f64 * a[k]).collect();
            let mut edges = vec![0.0];
            edges.extend(roots_heap(&d));
            edges.push(1.0);
            edges
                .windows(2)
                .filter_map(|w| bisect(&a[..=deg], w[0], w[1]))
                .collect()
        }
    };
    out.retain(|s| inside(*s));
    out.sort_by(f64::total_cmp);
    out.dedup_by(|x, y| (*x - *y).abs() < 1e-14);
    out
}
