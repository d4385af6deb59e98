//! The smallest ratio of instant limits at one base: min over motions of
//! s(y) = max_t max_k |q_k(t)|/m_k over one or several limits, the least
//! uniform scale of them some motion meets (for the torques alone: the
//! torque scale). A min–max of smooth functions, solved as
//! such: sequential linear programming on the instants' linearisation
//! (|q_k(t_j) + ∂q_k/∂y Δy|/m_k ≤ z), each LP with a proximal term
//! ρ/2 |Δy|² as its trust region (ρ shrinks after a step that gains what
//! the model predicted and grows after one that does not), within the
//! hard bounds (the door stop, the force limit) and the knots' order; the
//! instants grow by exchange with the motion's exact local maxima.

// Negated comparisons are deliberate: NaN must fail them.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use crate::motion::{SplineMap, Subspace};

use super::constraint::{PathConstraint, Probe};

use super::instant::{InstantSamples, LocalMax, MaximaFn};
use super::lp::{epigraph, HardRows};
use super::PathBound;

/// Linear programs at most, and the relative predicted gain below which
/// the iteration stops.
const MAX_STEPS: usize = 60;
const GAIN_TOL: f64 = 1e-7;
/// Uniform instants per piece of the hard bounds' rows.
pub(super) const HARD_PER_PIECE: usize = 16;

/// The least-ratio motion at one base.
#[derive(Clone, Debug)]
pub struct Scale {
    /// Its coordinates y.
    pub y: Vec<f64>,
    /// Its exact max_t max_k |q_k|/m_k over the limits.
    pub scale: f64,
    /// Where: the limit's index among those given, the value's index (a
    /// joint) and the instant [s].
    pub limit: usize,
    pub joint: usize,
    pub t: f64,
    /// The instants it ended with, one set per limit.
    pub samples: Vec<InstantSamples>,
    pub steps: usize,
}

/// The largest ratio of `samples` at y, None off the window.
fn ratio(samples: &[InstantSamples], cost: &dyn Probe, y: &[f64]) -> Option<f64> {
    let mut r = samples.first()?.ratio(cost, y)?;
    for s in &samples[1..] {
        r = r.max(s.ratio(cost, y)?);
    }
    Some(r)
}

/// The largest of the limits' exact local maxima of y: (limit, t, index,
/// ratio), and every limit's maxima; None where one has no finite value.
type Exact = ((usize, f64, usize, f64), Vec<Vec<LocalMax>>);

fn exact(maxima: &[MaximaFn<'_>], y: &[f64]) -> Option<Exact> {
    let mut all = Vec::with_capacity(maxima.len());
    let mut top = (0, 0.0, 0, 0.0);
    for (k, m) in maxima.iter().enumerate() {
        let m = m(y)?;
        if let Some(&(t, j, r)) = m.first() {
            if k == 0 || r > top.3 {
                top = (k, t, j, r);
            }
        }
        all.push(m);
    }
    Some((top, all))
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

/// The least-ratio motion from `y0` (strictly within `hard`) over the
/// limits whose first instants are `start` (one set per limit), each with
/// `maxima`, its motion's exact local maxima (t, index, ratio), largest
/// first.
#[allow(clippy::too_many_arguments)]
pub fn min_scale(
    cost: &dyn Probe,
    map: &SplineMap,
    sub: &Subspace,
    hard: &[&PathBound],
    start: Vec<InstantSamples>,
    y0: &[f64],
    maxima: &[MaximaFn<'_>],
) -> Option<Scale> {
    let d = sub.dim();
    let mut ts = start;
    let mut y = y0.to_vec();
    let (_, first) = exact(maxima, &y)?;
    for (t, m) in ts.iter_mut().zip(&first) {
        let more: Vec<f64> = m.iter().take(8).map(|m| m.0).collect();
        *t = t.with(map, sub, &more);
    }
    let mut s = ratio(&ts, cost, &y)?;
    let mut rho = 1e-2;
    let mut steps = 0;
    let mut last_gain = 0.1 * s;
    for _ in 0..MAX_STEPS {
        steps += 1;
        let (mut a_all, mut b_all) = ts[0].linearised(cost, &y)?;
        for t in &ts[1..] {
            let (a, b) = t.linearised(cost, &y)?;
            a_all.extend(a);
            b_all.extend(b);
        }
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
            ratio(&ts, cost, &next)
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
        let ((_, _, _, top), all) = exact(maxima, &y)?;
        let gap = top - s;
        if gap > GAIN_TOL * top {
            for (t, m) in ts.iter_mut().zip(&all) {
                let times: Vec<f64> = m.iter().take(8).map(|v| v.0).collect();
                *t = t.with(map, sub, &times);
            }
            s = ratio(&ts, cost, &y)?;
            continue;
        }
        if !(predicted > GAIN_TOL * s) || rho > 1e8 {
            break;
        }
    }
    let ((limit, t, joint, scale), all) = exact(maxima, &y)?;
    all[limit].first()?;
    Some(Scale {
        y,
        scale,
        limit,
        joint,
        t,
        samples: ts,
        steps,
    })
}
