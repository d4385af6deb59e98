//! The solver's coordinates: the ordering 0 ≤ φ1 ≤ … ≤ φ_{n−1} ≤ φ_T is
//! built in, as the n knot gaps are φ_T·softmax(v) with v_0 = 0, so every
//! point the solver can visit satisfies it (an active constraint is a gap
//! driven towards 0).

/// The change of coordinates x = [v_1..v_{n−1}; w] ↔ y = [knots; w].
#[derive(Clone, Copy, Debug)]
pub struct Coordinates {
    pub n_knots: usize,
    pub final_angle: f64,
}

impl Coordinates {
    /// y from x, and the softmax weights s_0..s_{n−1} (scratch of length n).
    pub fn to_y(&self, x: &[f64], y: &mut [f64], s: &mut [f64]) {
        let nk = self.n_knots;
        let vmax = x[..nk].iter().fold(0.0f64, |a, &b| a.max(b));
        s[0] = (-vmax).exp();
        for k in 0..nk {
            s[k + 1] = (x[k] - vmax).exp();
        }
        let sum: f64 = s.iter().sum();
        s.iter_mut().for_each(|v| *v /= sum);
        let mut acc = 0.0;
        for j in 0..nk {
            acc += s[j];
            y[j] = self.final_angle * acc;
        }
        y[nk..].copy_from_slice(&x[nk..]);
    }

    /// ∂J/∂x from ∂J/∂y, given the softmax weights and the knots in y.
    pub fn pull_back(&self, y: &[f64], s: &[f64], gy: &[f64], gx: &mut [f64]) {
        let nk = self.n_knots;
        // ∂knot_j/∂v_l = [l < j]·g_l − s_l·knot_j, with knot_j = y[j−1].
        for l in 1..=nk {
            let gl = self.final_angle * s[l];
            let mut acc = 0.0;
            for j in 1..=nk {
                let mut dk = -s[l] * y[j - 1];
                if l < j {
                    dk += gl;
                }
                acc += gy[j - 1] * dk;
            }
            gx[l - 1] = acc;
        }
        gx[nk..].copy_from_slice(&gy[nk..]);
    }

    /// dy/dx (row-major dim×dim) at x, given y and the softmax weights.
    pub fn jacobian(&self, y: &[f64], s: &[f64]) -> Vec<f64> {
        let nk = self.n_knots;
        let d = y.len();
        let mut k = vec![0.0; d * d];
        for j in 1..=nk {
            for l in 1..=nk {
                let mut v = -s[l] * y[j - 1];
                if l < j {
                    v += self.final_angle * s[l];
                }
                k[(j - 1) * d + (l - 1)] = v;
            }
        }
        for a in nk..d {
            k[a * d + a] = 1.0;
        }
        k
    }

    /// x from y (knots strictly ordered inside (0, φ_T), else clamped).
    pub fn to_x(&self, y: &[f64]) -> Vec<f64> {
        let nk = self.n_knots;
        let floor = 1e-12 * self.final_angle;
        let mut prev = 0.0;
        let mut gaps = Vec::with_capacity(nk + 1);
        for &k in &y[..nk] {
            gaps.push((k - prev).max(floor));
            prev = k;
        }
        gaps.push((self.final_angle - prev).max(floor));
        let mut x: Vec<f64> = gaps[1..].iter().map(|g| (g / gaps[0]).ln()).collect();
        x.extend_from_slice(&y[nk..]);
        x
    }
}
