//! The smallest torque scale at one base: min over motions of
//! s(y) = max_t max_i |τ_i(t)|/m_i, the least uniform scale of the torque
//! limits some motion meets. A min–max of smooth functions, solved as
//! such: sequential linear programming on the instants' linearisation
//! (|τ_i(t_j) + ∂τ_i/∂y Δy|/m_i ≤ z), each LP with a proximal term
//! ρ/2 |Δy|² as its trust region (ρ shrinks after a step that gains what
//! the model predicted and grows after one that does not), within the
//! hard bounds (the door stop, the force limit) and the knots' order; the
//! instants grow by exchange with the motion's exact local maxima.

// Negated comparisons are deliberate: NaN must fail them.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use crate::motion::{SplineMap, Subspace};

use super::constraint::{PathConstraint, Probe};

use super::instant::{InstantSamples, MaximaFn};
use super::lp::{epigraph, HardRows};
use super::PathBound;

/// Linear programs at most, and the relative predicted gain below which
/// the iteration stops.
const MAX_STEPS: usize = 60;
const GAIN_TOL: f64 = 1e-7;
/// Uniform instants per piece of the hard bounds' rows.
pub(super) const HARD_PER_PIECE: usize = 16;

/// The least-torque motion at one base.
#[derive(Clone, Debug)]
pub struct Scale {
    /// Its coordinates y.
    pub y: Vec<f64>,
    /// Its exact max_t max_i |τ_i|/m_i.
    pub scale: f64,
    /// Where: the joint index (0 or 1) and the instant [s].
    pub joint: usize,
    pub t: f64,
    /// The instants it ended with.
    pub samples: InstantSamples,
    pub steps: usize,
}

/// The hard rows at y: each bound at its uniform instants and its
/// extremes (only those within `near` of the bound's scale from it: the
/// step is short), and the knots' order 0 < φ_1 < … < φ_{n−1} < φ_T.
fn hard_rows(hard: &[&PathBound], map: &SplineMap, sub: &Subspace, y: &[f64]) -> HardRows {
    let near = 0.5;
    let d = sub.dim();
    let mut rows = HardRows::default();
    let mut row = vec![0.0; d];
    for b in hard {
        for r in b.rows(y, near) {
            rows.push(&r.a, r.b, r.lo, r.hi);
        }
    }
    let nk = sub.n_knots();
    for k in 0..=nk {
        row.iter_mut().for_each(|v| *v = 0.0);
        let mut c = 0.0;
        if k < nk {
            row[k] = 1.0;
        } else {
            c = map.final_angle();
        }
        if k > 0 {
            row[k - 1] = -1.0;
        }
        rows.push(&row, c, 0.0, f64::INFINITY);
    }
    rows
}

/// Strictly within the hard bounds and the knots' order.
fn inside(hard: &[&PathBound], sub: &Subspace, map: &SplineMap, y: &[f64]) -> bool {
    let nk = sub.n_knots();
    let ordered = (0..=nk).all(|k| {
        let hi = if k < nk { y[k] } else { map.final_angle() };
        let lo = if k > 0 { y[k - 1] } else { 0.0 };
        hi > lo
    });
    ordered && hard.iter().all(|b| b.holds(y, 1e-9))
}

/// The least-torque motion from `y0` (strictly within `hard`). `maxima`
/// gives y's exact local maxima (t, joint, ratio), largest first.
#[allow(clippy::too_many_arguments)]
pub fn min_scale(
    cost: &dyn Probe,
    map: &SplineMap,
    sub: &Subspace,
    hard: &[&PathBound],
    start: InstantSamples,
    y0: &[f64],
    maxima: MaximaFn<'_>,
) -> Option<Scale> {
    let d = sub.dim();
    let mut ts = start;
    let mut y = y0.to_vec();
    let more: Vec<f64> = maxima(&y)?.iter().take(8).map(|m| m.0).collect();
    ts = ts.with(map, sub, &more);
    let mut s = ts.ratio(cost, &y)?;
    let mut rho = 1e-2;
    let mut steps = 0;
    let mut last_gain = 0.1 * s;
    for _ in 0..MAX_STEPS {
        steps += 1;
        let (a_all, b_all) = ts.linearised(cost, &y)?;
        // Only the rows near the peak: the step is short, the rest stay
        // below (and the full ratio decides whether the step is taken).
        let (mut a, mut b) = (Vec::new(), Vec::new());
        for (j, bj) in b_all.iter().enumerate() {
            let row = &a_all[j * d..(j + 1) * d];
            let v = crate::motion::spline::dot(row, &y) + bj;
            if v.abs() >= 0.5 * s {
                a.extend_from_slice(row);
                b.push(*bj);
            }
        }
        let rows = hard_rows(hard, map, sub, &y);
        let mut next = y.clone();
        let centre = y.clone();
        // Start the LP on the central path at about the gain expected.
        let m = (b.len() + rows.b.len()) as f64;
        let t0 = (2.0 * m / (0.1 * last_gain.max(1e-12 * s))).max(1.0);
        let want = (1e-2 * last_gain / s).clamp(GAIN_TOL, 1e-2);
        let z = epigraph(&a, &b, d, &rows, &mut next, t0, want, Some((rho, &centre)));
        let predicted = s - z;
        let tried = if inside(hard, sub, map, &next) {
            ts.ratio(cost, &next)
        } else {
            None
        };
        match tried {
            Some(s_new) if s - s_new >= 0.1 * predicted && s_new < s => {
                last_gain = s - s_new;
                y = next;
                s = s_new;
                rho = (rho * 0.3).max(1e-10);
            }
            _ => {
                rho *= 5.0;
                if predicted > GAIN_TOL * s && rho <= 1e8 {
                    continue;
                }
            }
        }
        // Exchange: the exact maxima of the current motion join.
        let m = maxima(&y)?;
        let exact = m.first().map_or(0.0, |v| v.2);
        let times: Vec<f64> = m.iter().take(8).map(|v| v.0).collect();
        let gap = exact - s;
        if gap > GAIN_TOL * exact {
            ts = ts.with(map, sub, &times);
            s = ts.ratio(cost, &y)?;
            continue;
        }
        if !(predicted > GAIN_TOL * s) || rho > 1e8 {
            break;
        }
    }
    let m = maxima(&y)?;
    let &(t, joint, scale) = m.first()?;
    Some(Scale {
        y,
        scale,
        joint,
        t,
        samples: ts,
        steps,
    })
}
