//! The loops every stage shares, one copy each: golden-section search for
//! a maximum, bisection for the first point of a segment where a
//! condition holds, and the backtracking line search ([`line_search`]).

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

/// The largest λ ∈ [0, 1] (to 2⁻ⁿ) with `holds(λ)`, given that it holds
/// at 0 and, once it fails, for no larger λ: `steps` halvings.
pub fn last_holding(holds: &dyn Fn(f64) -> bool, steps: usize) -> f64 {
    let (mut lo, mut hi) = (0.0, 1.0);
    for _ in 0..steps {
        let mid = 0.5 * (lo + hi);
        if holds(mid) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    lo
}

/// The least λ ∈ [0, 1] (to 2⁻ⁿ) with `holds(λ)`, given that it holds
/// at 1 and, once it holds, for every larger λ (a convex set along a
/// segment, entered towards its feasible end): `steps` halvings.
pub fn first_holding(holds: &dyn Fn(f64) -> bool, steps: usize) -> f64 {
    let (mut lo, mut hi) = (0.0, 1.0);
    for _ in 0..steps {
        let mid = 0.5 * (lo + hi);
        if holds(mid) {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    hi
}
