//! The loops every stage shares, one copy each: golden-section search for
//! a maximum, bisection (of a segment, or of a bracket to a width),
//! Horner's rule, binomial coefficients, and the backtracking line search
//! ([`line_search`]).

pub mod line_search;

/// An angle in (−π, π].
pub fn wrap(a: f64) -> f64 {
    let tau = std::f64::consts::TAU;
    let r = a - tau * (a / tau).round();
    if r <= -std::f64::consts::PI {
        r + tau
    } else {
        r
    }
}

/// The maximiser of `f` on [lo, hi] (unimodal there) and its value, to a
/// bracket of `tol`·(1 + |hi|); the ends count too (a peak at t = 0 or T
/// is not interior).
pub fn golden_max(f: &dyn Fn(f64) -> f64, lo: f64, hi: f64, tol: f64) -> (f64, f64) {
    let r = 0.5 * (5f64.sqrt() - 1.0);
    let (mut a, mut b) = (lo, hi);
    let (mut c, mut d) = (b - r * (b - a), a + r * (b - a));
    let (mut fc, mut fd) = (f(c), f(d));
    for _ in 0..80 {
        if fc > fd {
            b = d;
            d = c;
            fd = fc;
            c = b - r * (b - a);
            fc = f(c);
        } else {
            a = c;
            c = d;
            fc = fd;
            d = a + r * (b - a);
            fd = f(d);
        }
        if b - a < tol * (1.0 + hi.abs()) {
            break;
        }
    }
    [(c, fc), (d, fd), (lo, f(lo)), (hi, f(hi))]
        .into_iter()
        .fold(
            (c, f64::NEG_INFINITY),
            |best, p| if p.1 > best.1 { p } else { best },
        )
}

/// When a bisection stops.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Halvings {
    /// After this many halvings.
    Steps(usize),
    /// Once the bracket is no wider than this.
    Width(f64),
}

/// The one bisection of the crate: the bracket (lo, hi) around where
/// `is_high` switches from false (at `lo`) to true (at `hi`), halved until
/// `stop` or until its midpoint is no longer strictly inside (the floating
/// point bracket cannot shrink further; every later halving would leave
/// it as it is).
pub fn bisect(lo: f64, hi: f64, stop: Halvings, is_high: &dyn Fn(f64) -> bool) -> (f64, f64) {
    let (mut lo, mut hi) = (lo, hi);
    let mut steps = 0;
    loop {
        match stop {
            Halvings::Steps(n) if steps >= n => break,
            Halvings::Width(w) if hi - lo <= w || (hi - lo).is_nan() => break,
            _ => {}
        }
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            break;
        }
        if is_high(mid) {
            hi = mid;
        } else {
            lo = mid;
        }
        steps += 1;
    }
    (lo, hi)
}

/// The largest λ ∈ [0, 1] (to 2⁻ⁿ) with `holds(λ)`, given that it holds
/// at 0 and, once it fails, for no larger λ: `steps` halvings.
pub fn last_holding(holds: &dyn Fn(f64) -> bool, steps: usize) -> f64 {
    bisect(0.0, 1.0, Halvings::Steps(steps), &|l| !holds(l)).0
}

/// The least λ ∈ [0, 1] (to 2⁻ⁿ) with `holds(λ)`, given that it holds
/// at 1 and, once it holds, for every larger λ (a convex set along a
/// segment, entered towards its feasible end): `steps` halvings.
pub fn first_holding(holds: &dyn Fn(f64) -> bool, steps: usize) -> f64 {
    bisect(0.0, 1.0, Halvings::Steps(steps), holds).1
}

/// The polynomial Σ a_k s^k at s, by Horner's rule.
pub fn horner(a: &[f64], s: f64) -> f64 {
    a.iter().rev().fold(0.0, |acc, c| acc * s + c)
}

/// The binomial coefficient C(n, k) as a float (exact for the small n of
/// the splines).
pub const fn binomial(n: usize, k: usize) -> f64 {
    let mut acc = 1.0;
    let mut i = 0;
    while i < k {
        acc = acc * (n - i) as f64 / (i + 1) as f64;
        i += 1;
    }
    acc
}
