//! One piece of a path quantity: a polynomial of degree ≤ 5 in the local
//! s ∈ [0, 1], its critical points, its extremes, and a cheap enclosure
//! by its Bernstein coefficients.

// Negated comparisons are deliberate: NaN must fail them.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use crate::numerics::horner as eval;

use super::roots::roots_in_unit;

/// Coefficients per piece: s⁰ … s⁵.
pub const TERMS: usize = 6;

/// The extreme of q (or of |q|) on one piece.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PieceMax {
    /// The extreme value (of |q| for [`PathMap::maxima`]).
    pub value: f64,
    /// Where, in the local s ∈ [0, 1].
    pub s: f64,
    /// The sign of q there (±1).
    pub sign: f64,
}

/// The critical points of the polynomial `a` in (0, 1). A cubic's come
/// from the quadratic formula (as the free door's φ̈ always did), higher
/// degrees' from [`roots_in_unit`].
pub fn critical_points(a: &[f64]) -> Vec<f64> {
    let deg = a.iter().rposition(|c| *c != 0.0).unwrap_or(0);
    if deg <= 3 {
        let a3 = [
            a[0],
            a.get(1).copied().unwrap_or(0.0),
            a.get(2).copied().unwrap_or(0.0),
            a.get(3).copied().unwrap_or(0.0),
        ];
        return cubic_critical_points(&a3);
    }
    let d: Vec<f64> = (1..=deg).map(|k| k as f64 * a[k]).collect();
    roots_in_unit(&d)
}

/// The roots of p′ in (0, 1) for a cubic p.
fn cubic_critical_points(a: &[f64; 4]) -> Vec<f64> {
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

/// max over s ∈ [0, 1] of |q(s)|: the ends, or a critical point inside.
pub fn piece_max(a: &[f64]) -> PieceMax {
    let mut best = PieceMax {
        value: -1.0,
        s: 0.0,
        sign: 1.0,
    };
    let mut consider = |s: f64| {
        if (0.0..=1.0).contains(&s) {
            let v = eval(a, s);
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

/// ((min, where), (max, where)) of the polynomial `a` on s ∈ [0, 1]: at
/// its ends or at a critical point inside.
pub fn piece_extrema(a: &[f64]) -> ((f64, f64), (f64, f64)) {
    let mut lo = (f64::INFINITY, 0.0);
    let mut hi = (f64::NEG_INFINITY, 0.0);
    let mut at = critical_points(a);
    at.extend([0.0, 1.0]);
    for s in at {
        let v = eval(a, s);
        if v < lo.0 {
            lo = (v, s);
        }
        if v > hi.0 {
            hi = (v, s);
        }
    }
    (lo, hi)
}

/// Cheap enclosures of the polynomial `a` on s ∈ [0, 1] without its
/// critical points: its values at the two ends (evaluated as
/// [`piece_extrema`] does, so they are among the values it compares) and
/// the range of its Bernstein coefficients (which holds the polynomial),
/// widened by far more than the rounding of either:
/// ((end min, end max), (hull min, hull max)).
pub fn piece_enclosure(a: &[f64]) -> ((f64, f64), (f64, f64)) {
    let (e0, e1) = (eval(a, 0.0), eval(a, 1.0));
    let ends = (e0.min(e1), e0.max(e1));
    let d = a.len().saturating_sub(1);
    if d >= TERMS {
        return (ends, (f64::NEG_INFINITY, f64::INFINITY));
    }
    let (mut bmin, mut bmax) = (f64::INFINITY, f64::NEG_INFINITY);
    let mut size = 0.0;
    for (j, row) in BERNSTEIN[d].iter().enumerate().take(d + 1) {
        let b: f64 = row.iter().zip(a).take(j + 1).map(|(m, ak)| m * ak).sum();
        if b.is_nan() {
            return (ends, (f64::NEG_INFINITY, f64::INFINITY));
        }
        bmin = bmin.min(b);
        bmax = bmax.max(b);
    }
    for ak in a {
        size += ak.abs();
    }
    let slack = 1e-12 * size;
    let hull = if slack.is_finite() && bmin.is_finite() && bmax.is_finite() {
        (bmin - slack, bmax + slack)
    } else {
        (f64::NEG_INFINITY, f64::INFINITY)
    };
    (ends, hull)
}

/// The power-to-Bernstein conversion for each degree d < 6: row j of
/// table d holds C(j, k) / C(d, k) for k ≤ j.
const BERNSTEIN: [[[f64; TERMS]; TERMS]; TERMS] = bernstein_table();

const fn bernstein_table() -> [[[f64; TERMS]; TERMS]; TERMS] {
    use crate::numerics::binomial as binom;
    let mut t = [[[0.0; TERMS]; TERMS]; TERMS];
    let mut d = 0;
    while d < TERMS {
        let mut j = 0;
        while j <= d {
            let mut k = 0;
            while k <= j {
                t[d][j][k] = binom(j, k) / binom(d, k);
                k += 1;
            }
            j += 1;
        }
        d += 1;
    }
    t
}
