//! The cost (2), J = ∫ τ1² + τ2² dt, its exact gradient with respect to
//! the subspace coordinates y (chain rule through ∂τ/∂(φ, φ̇, φ̈) and the
//! affine node maps), its Gauss–Newton matrix, and its partials with
//! respect to the base at fixed motion.
//!
//! τ at a node is the kernel's minimum-norm torque, or, under the Sec. VII
//! force limit, its per-node transform ([`ForceLimit::apply`]) on the
//! kernel's line of consistent torques. Both run [`LANES`] nodes per
//! batched kernel call.

use crate::dynamics::arm::{ArmModel, TorqueGradLanes};
use crate::dynamics::force_limit::ForceLimit;
use crate::dynamics::{Base, DoorState, Lanes, LANES};
use crate::limits::constraint::{NodeFn, Probe, Quantity};
use crate::motion::NodeMaps;

/// J at one base for one node set: generic over the arm so the hot loop
/// is monomorphised.
pub struct Cost<'a, K: ArmModel<N>, const N: usize> {
    pub kernel: &'a K,
    pub base: Base,
    pub maps: &'a NodeMaps,
    /// The open φ-interval where the knob is reachable
    /// ([`crate::dynamics::reach::Reachability::phi_window`]): a motion
    /// that leaves it has no cost (the model would return garbage, not NaN).
    pub window: (f64, f64),
    /// The per-node force limit, if any (an arm with the transform,
    /// [`ArmModel::force_transform`]).
    pub force_limit: Option<&'a ForceLimit>,
}

/// What the motion solve minimises, whatever the arm: J(y), with its
/// gradient and Gauss–Newton matrix in the subspace coordinates y, and the
/// model at the nodes for the constraints that ask ([`Probe`]).
pub trait MotionCost: Probe {
    /// J(y), or None where the motion has no cost.
    fn value(&self, y: &[f64]) -> Option<f64>;
    /// J(y) and ∂J/∂y into `grad`, or None as for [`MotionCost::value`].
    fn value_grad(&self, y: &[f64], grad: &mut [f64]) -> Option<f64>;
    /// 2 Σ w (∂τ/∂y)ᵀ(∂τ/∂y), row-major dim × dim.
    fn gauss_newton(&self, y: &[f64]) -> Option<Vec<f64>>;
}

impl<K: ArmModel<N>, const N: usize> MotionCost for Cost<'_, K, N> {
    fn value(&self, y: &[f64]) -> Option<f64> {
        Cost::value(self, y)
    }
    fn value_grad(&self, y: &[f64], grad: &mut [f64]) -> Option<f64> {
        Cost::value_grad(self, y, grad)
    }
    fn gauss_newton(&self, y: &[f64]) -> Option<Vec<f64>> {
        Cost::gauss_newton(self, y)
    }
}

impl<K: ArmModel<N>, const N: usize> Probe for Cost<'_, K, N> {
    fn joints(&self) -> usize {
        N
    }

    fn node_values(
        &self,
        q: Quantity,
        maps: &NodeMaps,
        y: &[f64],
        f: &mut NodeFn<'_>,
    ) -> Option<()> {
        let at = Cost { maps, ..*self };
        match q {
            Quantity::Torque => at.torque_grads(y, |k, tau, d| f(k, tau, d)),
            Quantity::JointRate => at.each_state(y, |k, s| {
                let r = self.kernel.rate_grad(s, &self.base);
                f(k, &r.rate, &r.d_rate);
            }),
            Quantity::ForceNorm => at.each_state(y, |k, s| {
                let (v, d) = self.kernel.force_norm_grad(s, &self.base);
                f(k, &[v], &[d]);
            }),
        }
    }
}

impl<K: ArmModel<N>, const N: usize> Cost<'_, K, N> {
    #[inline]
    fn admissible(&self, s: &DoorState) -> bool {
        s[0] > self.window.0 && s[0] < self.window.1
    }

    /// Calls `f(node, state)` at every node in order, None as soon as one
    /// leaves the reachable window.
    fn each_state(&self, y: &[f64], mut f: impl FnMut(usize, &DoorState)) -> Option<()> {
        for q in 0..self.maps.len() {
            let s = self.maps.state(q, y);
            if !self.admissible(&s) {
                return None;
            }
            f(q, &s);
        }
        Some(())
    }

    /// Calls `f(b, τ and ∂τ/∂state at block b's nodes)` for every block
    /// of [`NodeMaps`] in order, one model call per block; None as soon as
    /// a node leaves the reachable window. Under a force limit, a node
    /// where no force within it drives the door gets the continuous
    /// extension of the limit (the force along the door clamped to 0): the
    /// solver keeps the motion feasible by its barrier and restores strict
    /// feasibility at the end, so this only keeps the cost continuous for
    /// the line search between.
    #[inline(always)]
    fn for_each_block(
        &self,
        y: &[f64],
        mut f: impl FnMut(usize, &TorqueGradLanes<N>),
    ) -> Option<()> {
        let (lo, hi) = (Lanes::splat(self.window.0), Lanes::splat(self.window.1));
        for b in 0..self.maps.blocks() {
            let s = self.maps.block_states(b, y);
            // Repeated nodes equal the block's last, so all lanes count.
            let inside = s[0].0.iter().zip(&lo.0).zip(&hi.0);
            if !inside.fold(true, |ok, ((p, lo), hi)| ok & (p > lo) & (p < hi)) {
                return None;
            }
            match self.force_limit {
                None => f(b, &self.kernel.torque_grad_lanes(&s, &self.base)),
                Some(limit) => f(b, &self.kernel.limited_grad_lanes(&s, &self.base, limit)),
            }
        }
        Some(())
    }

    /// τ and ∂τ/∂(φ, φ̇, φ̈) at every node in order (force-limited under a
    /// limit), None as soon as a node leaves the reachable window.
    pub fn torque_grads(
        &self,
        y: &[f64],
        mut f: impl FnMut(usize, &[f64; N], &[[f64; 3]; N]),
    ) -> Option<()> {
        self.for_each_block(y, |b, g| {
            for l in 0..self.maps.block_len(b) {
                let tau = g.tau.map(|v| v.0[l]);
                let d_tau = g.d_tau.map(|row| row.map(|v| v.0[l]));
                f(b * LANES + l, &tau, &d_tau);
            }
        })
    }

    /// J(y), or None where the motion leaves the reachable window or the
    /// model gives a non-finite torque.
    pub fn value(&self, y: &[f64]) -> Option<f64> {
        let mut j = 0.0;
        self.for_each_block(y, |b, g| self.add_block_cost(b, g, &mut j))?;
        j.is_finite().then_some(j)
    }

    /// Adds w Σ τ_i² of block b's nodes to `j`, node by node.
    #[inline]
    fn add_block_cost(&self, b: usize, g: &TorqueGradLanes<N>, j: &mut f64) {
        let (w, t) = (self.maps.block_weights(b), &g.tau);
        for l in 0..self.maps.block_len(b) {
            let mut sq = t[0].0[l] * t[0].0[l];
            for ti in &t[1..N] {
                sq += ti.0[l] * ti.0[l];
            }
            *j += w.0[l] * sq;
        }
    }

    /// J(y) and ∂J/∂y into `grad` (overwritten), or None as for [`Cost::value`].
    ///
    /// Per block, c = 2w τᵀ∂τ/∂(φ, φ̇, φ̈) lane-wise, then the pull-back
    /// ∂J/∂y += Lᵀc node by node.
    // Indexed, not zip().skip(1): that iterator kept the sum over joints a
    // loop and cost 16 % of the gradient (criterion cost_grad/generated).
    #[allow(clippy::needless_range_loop)]
    pub fn value_grad(&self, y: &[f64], grad: &mut [f64]) -> Option<f64> {
        let mut acc = vec![0.0; self.maps.stride()];
        let mut j = 0.0;
        self.for_each_block(y, |b, g| {
            self.add_block_cost(b, g, &mut j);
            let (w, t) = (self.maps.block_weights(b), &g.tau);
            let w2 = Lanes::splat(2.0) * w;
            let c: [Lanes; 3] = std::array::from_fn(|r| {
                let mut dot = t[0] * g.d_tau[0][r];
                for i in 1..N {
                    dot = dot + t[i] * g.d_tau[i][r];
                }
                w2 * dot
            });
            self.maps.pull_back(b, &c, &mut acc);
        })?;
        grad.copy_from_slice(&acc[..grad.len()]);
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
            let t = match self.force_limit {
                None => self.kernel.torque_base_grad(&s, &self.base),
                Some(limit) => self.kernel.limited_base_grad(&s, &self.base, limit)?,
            };
            let (tau, d_tau) = (t.tau, t.d_tau);
            let mut sq = tau[0] * tau[0];
            for ti in &tau[1..] {
                sq += ti * ti;
            }
            j += wq * sq;
            for (c, gc) in g.iter_mut().enumerate() {
                let mut dot = tau[0] * d_tau[0][3 + c];
                for i in 1..N {
                    dot += tau[i] * d_tau[i][3 + c];
                }
                *gc += 2.0 * wq * dot;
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
        let mut jt = vec![0.0; N * d];
        self.torque_grads(y, |q, _, d_tau| {
            jt.iter_mut().for_each(|v| *v = 0.0);
            for r in 0..3 {
                for (c, l) in self.maps.row(q, r).enumerate() {
                    for (i, row) in d_tau.iter().enumerate() {
                        jt[i * d + c] += row[r] * l;
                    }
                }
            }
            let w2 = 2.0 * w[q];
            for a in 0..d {
                let ja: [f64; N] = std::array::from_fn(|i| jt[i * d + a]);
                for (b, hb) in h[a * d..(a + 1) * d].iter_mut().enumerate() {
                    let mut s = ja[0] * jt[b];
                    for i in 1..N {
                        s += ja[i] * jt[i * d + b];
                    }
                    *hb += w2 * s;
                }
            }
        })?;
        h.iter().all(|v| v.is_finite()).then_some(h)
    }
}
