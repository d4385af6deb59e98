//! J = ∫ τ1² + τ2² + τ3² dt of the three-link rigid arm over one node set,
//! its gradient in the subspace coordinates y (the chain rule through
//! ∂τ/∂(φ, φ̇, φ̈) and the nodes' affine maps), and its Gauss–Newton
//! matrix: [`crate::cost::Cost`] with three torques.

use crate::cost::MotionCost;
use crate::dynamics::{Base, Lanes, LANES};
use crate::limits::constraint::Probe;
use crate::motion::NodeMaps;

use super::kernel::RigidThree;

/// J at one base for one node set.
pub struct Cost3<'a> {
    pub kernel: &'a RigidThree,
    pub base: Base,
    pub maps: &'a NodeMaps,
    /// The open φ-interval where the knob is reachable: a motion that
    /// leaves it has no cost.
    pub window: (f64, f64),
}

impl Cost3<'_> {
    /// Calls `f(b, τ, ∂τ/∂state)` for every block of [`LANES`] nodes in
    /// order, one batched kernel call each; None as soon as a node leaves
    /// the window (a short last block repeats its last node).
    fn each_block(
        &self,
        y: &[f64],
        mut f: impl FnMut(usize, &[Lanes; 3], &[[Lanes; 3]; 3]),
    ) -> Option<()> {
        for b in 0..self.maps.blocks() {
            let s = self.maps.block_states(b, y);
            let inside = s[0]
                .0
                .iter()
                .all(|p| *p > self.window.0 && *p < self.window.1);
            if !inside {
                return None;
            }
            let (tau, d_tau) = self.kernel.torque_grad_lanes(&s, &self.base);
            f(b, &tau, &d_tau);
        }
        Some(())
    }

    /// Calls `f(q, τ, ∂τ/∂state)` at every node in order.
    fn each_node(
        &self,
        y: &[f64],
        mut f: impl FnMut(usize, &[f64; 3], &[[f64; 3]; 3]),
    ) -> Option<()> {
        self.each_block(y, |b, t, d| {
            for l in 0..self.maps.block_len(b) {
                let tau = t.map(|v| v.0[l]);
                let d_tau = d.map(|row| row.map(|v| v.0[l]));
                f(b * LANES + l, &tau, &d_tau);
            }
        })
    }

    /// J(y), or None off the window or where τ is not finite.
    pub fn value(&self, y: &[f64]) -> Option<f64> {
        let w = self.maps.weights();
        let mut j = 0.0;
        self.each_node(y, |q, t, _| j += w[q] * norm2(t))?;
        j.is_finite().then_some(j)
    }

    /// J(y) and ∂J/∂y into `grad`, or None as for [`Cost3::value`].
    pub fn value_grad(&self, y: &[f64], grad: &mut [f64]) -> Option<f64> {
        let mut acc = vec![0.0; self.maps.stride()];
        let mut j = 0.0;
        self.each_block(y, |b, t, d| {
            let w = self.maps.block_weights(b);
            for l in 0..self.maps.block_len(b) {
                j += w.0[l]
                    * (t[0].0[l] * t[0].0[l] + t[1].0[l] * t[1].0[l] + t[2].0[l] * t[2].0[l]);
            }
            let w2 = Lanes::splat(2.0) * w;
            let c = [0, 1, 2].map(|r| w2 * (t[0] * d[0][r] + t[1] * d[1][r] + t[2] * d[2][r]));
            self.maps.pull_back(b, &c, &mut acc);
        })?;
        grad.copy_from_slice(&acc[..grad.len()]);
        (j.is_finite() && grad.iter().all(|g| g.is_finite())).then_some(j)
    }

    /// The Gauss–Newton matrix 2 Σ w (∂τ/∂y)ᵀ(∂τ/∂y), row-major dim × dim.
    pub fn gauss_newton(&self, y: &[f64]) -> Option<Vec<f64>> {
        let d = self.maps.dim();
        let w = self.maps.weights();
        let mut h = vec![0.0; d * d];
        let mut jt = vec![0.0; 3 * d];
        self.each_node(y, |q, _, dt| {
            jt.iter_mut().for_each(|v| *v = 0.0);
            for r in 0..3 {
                for (c, l) in self.maps.row(q, r).enumerate() {
                    for (i, row) in dt.iter().enumerate() {
                        jt[i * d + c] += row[r] * l;
                    }
                }
            }
            let w2 = 2.0 * w[q];
            for a in 0..d {
                for b in 0..d {
                    let s: f64 = (0..3).map(|i| jt[i * d + a] * jt[i * d + b]).sum();
                    h[a * d + b] += w2 * s;
                }
            }
        })?;
        h.iter().all(|v| v.is_finite()).then_some(h)
    }
}

fn norm2(t: &[f64; 3]) -> f64 {
    t[0] * t[0] + t[1] * t[1] + t[2] * t[2]
}

impl MotionCost for Cost3<'_> {
    fn value(&self, y: &[f64]) -> Option<f64> {
        Cost3::value(self, y)
    }
    fn value_grad(&self, y: &[f64], grad: &mut [f64]) -> Option<f64> {
        Cost3::value_grad(self, y, grad)
    }
    fn gauss_newton(&self, y: &[f64]) -> Option<Vec<f64>> {
        Cost3::gauss_newton(self, y)
    }
}

/// No three-link constraint asks the model here (the door stop needs none).
impl Probe for Cost3<'_> {
    fn joints(&self) -> usize {
        3
    }
    fn node_values(
        &self,
        _q: crate::limits::constraint::Quantity,
        _maps: &NodeMaps,
        _y: &[f64],
        _f: &mut crate::limits::constraint::NodeFn<'_>,
    ) -> Option<()> {
        None
    }
}
