//! The real roots of a polynomial in the open interval (0, 1), by
//! recursion on its derivative: between consecutive critical points the
//! polynomial is monotone, so each sign change there brackets exactly one
//! root, found by bisection to full precision.

/// Σ a_k s^k at s.
fn eval(a: &[f64], s: f64) -> f64 {
    a.iter().rev().fold(0.0, |acc, c| acc * s + c)
}

/// The roots of Σ a_k s^k in (0, 1), increasing.
pub fn roots_in_unit(a: &[f64]) -> Vec<f64> {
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
            edges.extend(roots_in_unit(&d));
            edges.push(1.0);
            let mut roots = Vec::new();
            for w in edges.windows(2) {
                let (mut lo, mut hi) = (w[0], w[1]);
                let (flo, fhi) = (eval(&a[..=deg], lo), eval(&a[..=deg], hi));
                if flo == 0.0 {
                    roots.push(lo);
                    continue;
                }
                if flo.signum() == fhi.signum() {
                    continue;
                }
                for _ in 0..200 {
                    let mid = 0.5 * (lo + hi);
                    if mid <= lo || mid >= hi {
                        break;
                    }
                    let fm = eval(&a[..=deg], mid);
                    if fm == 0.0 {
                        lo = mid;
                        hi = mid;
                        break;
                    }
                    if fm.signum() == flo.signum() {
                        lo = mid;
                    } else {
                        hi = mid;
                    }
                }
                roots.push(0.5 * (lo + hi));
            }
            roots
        }
    };
    out.retain(|s| inside(*s));
    out.sort_by(f64::total_cmp);
    out.dedup_by(|x, y| (*x - *y).abs() < 1e-14);
    out
}
