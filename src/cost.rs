//! The cost (2), J = ∫ τ1² + τ2² dt with the minimum-norm torque, its exact
//! gradient with respect to the subspace coordinates y (chain rule through
//! ∂τ/∂(φ, φ̇, φ̈) and the affine spline map), and its partials with respect
//! to the base location at fixed motion.

use crate::dynamics::{Base, DoorState, Dynamics, TorqueGrad, LANES};
use crate::quadrature::Rule;
use crate::spline::{basis, dot, SplineMap, Subspace, DEGREE};

/// Per quadrature node, the affine map y → (φ, φ̇, φ̈): precomputed once so
/// an evaluation costs three short dot products per node besides the model.
#[derive(Clone, Debug)]
pub struct NodeMaps {
    dim: usize,
    t: Vec<f64>,
    w: Vec<f64>,
    /// Node-major, 3 rows of length `dim` per node.
    lin: Vec<f64>,
    off: Vec<[f64; 3]>,
}

impl NodeMaps {
    pub fn new(map: &SplineMap, sub: &Subspace, rule: &Rule) -> Self {
        let dim = sub.dim();
        let n = map.segments();
        let np = map.n_params();
        // Per piece: coefficient k as an affine function of y (Q_i = L_i P).
        let mut q = vec![0.0; n * 6 * dim];
        let mut q0 = vec![0.0; n * 6];
        for i in 0..n {
            for k in 0..=DEGREE {
                let (lrow, lc) = map.row(i, k);
                let dst = &mut q[(i * 6 + k) * dim..(i * 6 + k + 1) * dim];
                let mut c = lc;
                for (r, &l) in lrow.iter().enumerate().take(np) {
                    if l != 0.0 {
                        let (prow, p0) = sub.row(r);
                        for (d, p) in dst.iter_mut().zip(prow) {
                            *d += l * p;
                        }
                        c += l * p0;
                    }
                }
                q0[i * 6 + k] = c;
            }
        }
        let h = map.step();
        let scale = [1.0, 1.0 / h, 1.0 / (h * h)];
        let nodes = rule.len();
        let mut lin = vec![0.0; nodes * 3 * dim];
        let mut off = vec![[0.0; 3]; nodes];
        for (node, &t) in rule.t.iter().enumerate() {
            let (i, s) = map.locate(t);
            let b = basis(s);
            for r in 0..3 {
                let dst = &mut lin[(node * 3 + r) * dim..(node * 3 + r + 1) * dim];
                let mut c = 0.0;
                for k in 0..=DEGREE {
                    let coef = b[r][k] * scale[r];
                    if coef != 0.0 {
                        let src = &q[(i * 6 + k) * dim..(i * 6 + k + 1) * dim];
                        for (d, s) in dst.iter_mut().zip(src) {
                            *d += coef * s;
                        }
                        c += coef * q0[i * 6 + k];
                    }
                }
                off[node][r] = c;
            }
        }
        NodeMaps {
            dim,
            t: rule.t.clone(),
            w: rule.w.clone(),
            lin,
            off,
        }
    }

    /// Length of y.
    pub fn dim(&self) -> usize {
        self.dim
    }
    /// Number of nodes.
    pub fn len(&self) -> usize {
        self.t.len()
    }
    pub fn is_empty(&self) -> bool {
        self.t.is_empty()
    }
    /// Node times.
    pub fn times(&self) -> &[f64] {
        &self.t
    }

    /// (φ, φ̇, φ̈) at node q.
    #[inline]
    pub fn state(&self, q: usize, y: &[f64]) -> DoorState {
        let d = self.dim;
        let base = q * 3 * d;
        let o = &self.off[q];
        [
            o[0] + dot(&self.lin[base..base + d], y),
            o[1] + dot(&self.lin[base + d..base + 2 * d], y),
            o[2] + dot(&self.lin[base + 2 * d..base + 3 * d], y),
        ]
    }
}

/// J at one base for one node set: generic over the model so the hot loop
/// is monomorphised.
pub struct Cost<'a, D: Dynamics> {
    pub dynamics: &'a D,
    pub base: Base,
    pub maps: &'a NodeMaps,
    /// The open φ-interval where the knob is reachable
    /// ([`crate::reach::Reachability::phi_window`]): a motion that leaves it
    /// has no cost (the model would return garbage, not NaN).
    pub window: (f64, f64),
}

impl<D: Dynamics> Cost<'_, D> {
    #[inline]
    fn admissible(&self, s: &DoorState) -> bool {
        s[0] > self.window.0 && s[0] < self.window.1
    }

    /// Calls `f(q, τ and ∂τ/∂state at node q)` for every node in order,
    /// evaluating [`LANES`] nodes per model call (a short last batch is
    /// padded with its own last state); None as soon as a node leaves the
    /// reachable window.
    #[inline]
    fn for_each_torque_grad(&self, y: &[f64], mut f: impl FnMut(usize, &TorqueGrad)) -> Option<()> {
        let n = self.maps.len();
        let mut start = 0;
        while start < n {
            let count = LANES.min(n - start);
            let mut states = [[0.0; 3]; LANES];
            for (l, slot) in states.iter_mut().enumerate() {
                let s = self.maps.state(start + l.min(count - 1), y);
                if !self.admissible(&s) {
                    return None;
                }
                *slot = s;
            }
            let grads = self.dynamics.torque_grad_states(&states, &self.base);
            for (l, g) in grads.iter().take(count).enumerate() {
                f(start + l, g);
            }
            start += count;
        }
        Some(())
    }

    /// J(y), or None where the motion leaves the reachable window or the
    /// model gives a non-finite torque.
    pub fn value(&self, y: &[f64]) -> Option<f64> {
        let mut j = 0.0;
        for q in 0..self.maps.len() {
            let s = self.maps.state(q, y);
            if !self.admissible(&s) {
                return None;
            }
            let tau = self.dynamics.sample(&s, &self.base).tau;
            j += self.maps.w[q] * (tau[0] * tau[0] + tau[1] * tau[1]);
        }
        j.is_finite().then_some(j)
    }

    /// J(y) and ∂J/∂y into `grad` (overwritten), or None as for [`Cost::value`].
    pub fn value_grad(&self, y: &[f64], grad: &mut [f64]) -> Option<f64> {
        let d = self.maps.dim;
        grad.iter_mut().for_each(|g| *g = 0.0);
        let mut j = 0.0;
        self.for_each_torque_grad(y, |q, sg| {
            let tau = sg.tau;
            let w = self.maps.w[q];
            j += w * (tau[0] * tau[0] + tau[1] * tau[1]);
            let base = q * 3 * d;
            for r in 0..3 {
                let c = 2.0 * w * (tau[0] * sg.d_tau[0][r] + tau[1] * sg.d_tau[1][r]);
                let row = &self.maps.lin[base + r * d..base + (r + 1) * d];
                for (g, l) in grad.iter_mut().zip(row) {
                    *g += c * l;
                }
            }
        })?;
        (j.is_finite() && grad.iter().all(|g| g.is_finite())).then_some(j)
    }

    /// J(y) and [∂J/∂x_b, ∂J/∂y_b] at fixed y: by the envelope theorem this
    /// is the gradient of the optimal cost when y is optimal.
    pub fn base_partials(&self, y: &[f64]) -> Option<(f64, [f64; 2])> {
        let mut j = 0.0;
        let mut g = [0.0; 2];
        for q in 0..self.maps.len() {
            let s = self.maps.state(q, y);
            if !self.admissible(&s) {
                return None;
            }
            let sg = self.dynamics.sample_grad(&s, &self.base);
            let tau = sg.value.tau;
            let w = self.maps.w[q];
            j += w * (tau[0] * tau[0] + tau[1] * tau[1]);
            for (c, gc) in g.iter_mut().enumerate() {
                *gc += 2.0 * w * (tau[0] * sg.d_tau[0][3 + c] + tau[1] * sg.d_tau[1][3 + c]);
            }
        }
        (j.is_finite() && g.iter().all(|x| x.is_finite())).then_some((j, g))
    }
}

impl<D: Dynamics> Cost<'_, D> {
    /// The Gauss–Newton matrix 2 Σ w (∂τ/∂y)ᵀ(∂τ/∂y) (row-major dim×dim),
    /// the Hessian of J up to terms in τ·∂²τ: the solver's preconditioner.
    pub fn gauss_newton(&self, y: &[f64]) -> Option<Vec<f64>> {
        let d = self.maps.dim;
        let mut h = vec![0.0; d * d];
        let mut jt = vec![0.0; 2 * d];
        self.for_each_torque_grad(y, |q, sg| {
            let base = q * 3 * d;
            jt.iter_mut().for_each(|v| *v = 0.0);
            for r in 0..3 {
                let row = &self.maps.lin[base + r * d..base + (r + 1) * d];
                for c in 0..d {
                    jt[c] += sg.d_tau[0][r] * row[c];
                    jt[d + c] += sg.d_tau[1][r] * row[c];
                }
            }
            let w2 = 2.0 * self.maps.w[q];
            for a in 0..d {
                let (ja, jb) = (jt[a], jt[d + a]);
                for b in 0..d {
                    h[a * d + b] += w2 * (ja * jt[b] + jb * jt[d + b]);
                }
            }
        })?;
        h.iter().all(|v| v.is_finite()).then_some(h)
    }
}
