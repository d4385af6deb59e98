//! The cost (2), J = ∫ τ1² + τ2² dt, its exact gradient with respect to
//! the subspace coordinates y (chain rule through ∂τ/∂(φ, φ̇, φ̈) and the
//! affine node maps), its Gauss–Newton matrix, and its partials with
//! respect to the base at fixed motion.
//!
//! τ at a node is the kernel's minimum-norm torque, or, under the Sec. VII
//! force limit, its per-node transform ([`ForceLimit::apply`]) on the
//! kernel's line of consistent torques. Both run [`LANES`] nodes per
//! batched kernel call.

use crate::dynamics::{Base, DoorState, Kernel, TorqueGrad, LANES};
use crate::limits::ForceLimit;
use crate::motion::NodeMaps;

/// J at one base for one node set: generic over the model so the hot loop
/// is monomorphised.
pub struct Cost<'a, K: Kernel> {
    pub kernel: &'a K,
    pub base: Base,
    pub maps: &'a NodeMaps,
    /// The open φ-interval where the knob is reachable
    /// ([`crate::dynamics::reach::Reachability::phi_window`]): a motion
    /// that leaves it has no cost (the model would return garbage, not NaN).
    pub window: (f64, f64),
    /// The per-node force limit, if any.
    pub limit: Option<&'a ForceLimit>,
}

impl<K: Kernel> Cost<'_, K> {
    #[inline]
    fn admissible(&self, s: &DoorState) -> bool {
        s[0] > self.window.0 && s[0] < self.window.1
    }

    /// Calls `f(q, τ and ∂τ/∂state at node q)` for every node in order,
    /// [`LANES`] nodes per model call (a short last batch is padded with
    /// its own last state); None as soon as a node leaves the reachable
    /// window. Under a force limit, a node where no force within it drives
    /// the door gets the continuous extension of the limit (the force
    /// along the door clamped to 0): the solver keeps the motion feasible
    /// by its barrier and restores strict feasibility at the end, so this
    /// only keeps the cost continuous for the line search between.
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
            match self.limit {
                None => {
                    let grads = self.kernel.torque_grad_states(&states, &self.base);
                    for (l, g) in grads.iter().take(count).enumerate() {
                        f(start + l, g);
                    }
                }
                Some(limit) => {
                    let terms = self.kernel.limit_terms_states(&states, &self.base);
                    for (l, t) in terms.iter().take(count).enumerate() {
                        let lim = limit.apply(t);
                        f(
                            start + l,
                            &TorqueGrad {
                                tau: lim.tau,
                                d_tau: lim.d_tau,
                            },
                        );
                    }
                }
            }
            start += count;
        }
        Some(())
    }

    /// τ and ∂τ/∂(φ, φ̇, φ̈) at every node in order (force-limited under a
    /// limit), None as soon as a node leaves the reachable window.
    pub fn torque_grads(&self, y: &[f64], f: impl FnMut(usize, &TorqueGrad)) -> Option<()> {
        self.for_each_torque_grad(y, f)
    }

    /// J(y), or None where the motion leaves the reachable window or the
    /// model gives a non-finite torque.
    pub fn value(&self, y: &[f64]) -> Option<f64> {
        let w = self.maps.weights();
        let mut j = 0.0;
        self.for_each_torque_grad(y, |q, sg| {
            j += w[q] * (sg.tau[0] * sg.tau[0] + sg.tau[1] * sg.tau[1]);
        })?;
        j.is_finite().then_some(j)
    }

    /// J(y) and ∂J/∂y into `grad` (overwritten), or None as for [`Cost::value`].
    pub fn value_grad(&self, y: &[f64], grad: &mut [f64]) -> Option<f64> {
        let w = self.maps.weights();
        grad.iter_mut().for_each(|g| *g = 0.0);
        let mut j = 0.0;
        self.for_each_torque_grad(y, |q, sg| {
            let tau = sg.tau;
            j += w[q] * (tau[0] * tau[0] + tau[1] * tau[1]);
            for r in 0..3 {
                let c = 2.0 * w[q] * (tau[0] * sg.d_tau[0][r] + tau[1] * sg.d_tau[1][r]);
                for (g, l) in grad.iter_mut().zip(self.maps.row(q, r)) {
                    *g += c * l;
                }
            }
        })?;
        (j.is_finite() && grad.iter().all(|g| g.is_finite())).then_some(j)
    }

    /// J(y) and [∂J/∂x_b, ∂J/∂y_b] at fixed y: by the envelope theorem this
    /// is the gradient of the optimal cost when y is optimal (the force
    /// limit's constraint does not depend on the base, so this holds with
    /// it too).
    pub fn base_partials(&self, y: &[f64]) -> Option<(f64, [f64; 2])> {
        let w = self.maps.weights();
        let mut j = 0.0;
        let mut g = [0.0; 2];
        for (q, wq) in w.iter().enumerate() {
            let s = self.maps.state(q, y);
            if !self.admissible(&s) {
                return None;
            }
            let (tau, d_tau) = match self.limit {
                None => {
                    let sg = self.kernel.sample_grad(&s, &self.base);
                    (sg.value.tau, sg.d_tau)
                }
                Some(limit) => {
                    let lim = limit.apply(&self.kernel.limit_terms(&s, &self.base));
                    if lim.excess > 0.0 {
                        return None;
                    }
                    (lim.tau, lim.d_tau)
                }
            };
            j += wq * (tau[0] * tau[0] + tau[1] * tau[1]);
            for (c, gc) in g.iter_mut().enumerate() {
                *gc += 2.0 * wq * (tau[0] * d_tau[0][3 + c] + tau[1] * d_tau[1][3 + c]);
            }
        }
        (j.is_finite() && g.iter().all(|x| x.is_finite())).then_some((j, g))
    }

    /// The Gauss–Newton matrix 2 Σ w (∂τ/∂y)ᵀ(∂τ/∂y) (row-major dim×dim),
    /// the Hessian of J up to terms in τ·∂²τ: the solver's preconditioner.
    pub fn gauss_newton(&self, y: &[f64]) -> Option<Vec<f64>> {
        let d = self.maps.dim();
        let w = self.maps.weights();
        let mut h = vec![0.0; d * d];
        let mut jt = vec![0.0; 2 * d];
        self.for_each_torque_grad(y, |q, sg| {
            jt.iter_mut().for_each(|v| *v = 0.0);
            for r in 0..3 {
                let row = self.maps.row(q, r);
                for c in 0..d {
                    jt[c] += sg.d_tau[0][r] * row[c];
                    jt[d + c] += sg.d_tau[1][r] * row[c];
                }
            }
            let w2 = 2.0 * w[q];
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
