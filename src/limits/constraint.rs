//! One interface for every limit on the motion (Drake's "a constraint is a
//! function plus its bounds"): a [`PathConstraint`] is held strictly on
//! all of [0, T] by the interior-point stages of `solve`, as a log barrier
//! at instants that grow by exchange ([`Barrier`]); the solver loops over
//! them and never asks which kind each one is. The door stop, the force
//! limit and the torque limits are each one implementation; a constraint
//! that needs the model (τ at an instant) asks it through [`Probe`].
//! Limits of the base alone are [`super::base_check::BaseCheck`]s.

use crate::motion::NodeMaps;

/// A motion counts as within a constraint only WALL_SLACK of its unit
/// inside, so that an instant added at an extreme is strictly inside the
/// barrier's domain.
pub const WALL_SLACK: f64 = 1e-12;
/// An exchange that finds an exact extreme beyond the sampled one by more
/// than this (of the constraint's unit) asks for another run.
pub const EXCHANGE_TOL: f64 = 1e-8;

/// A quantity of the arm at each instant of the motion, as the solve's
/// constraints ask for it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Quantity {
    /// τ, one per joint [N m] (force-limited under a hinge's force limit).
    Torque,
    /// θ̇, one per joint [rad/s].
    JointRate,
    /// ‖F‖, the hand's force on the door [N]: one value.
    ForceNorm,
}

impl Quantity {
    /// Its symbol in messages: τ, θ̇, ‖F‖.
    pub fn symbol(self) -> &'static str {
        match self {
            Quantity::Torque => "τ",
            Quantity::JointRate => "θ̇",
            Quantity::ForceNorm => "‖F‖",
        }
    }

    /// Its unit.
    pub fn unit(self) -> &'static str {
        match self {
            Quantity::Torque => "N m",
            Quantity::JointRate => "rad/s",
            Quantity::ForceNorm => "N",
        }
    }

    /// How many values it has for an arm of `joints` joints.
    pub fn len(self, joints: usize) -> usize {
        match self {
            Quantity::Torque | Quantity::JointRate => joints,
            Quantity::ForceNorm => 1,
        }
    }
}

/// A limit on the motion that a params key gives, beside the torque
/// limits: |q_k(t)| ≤ m_k for one of the arm's per-instant quantities,
/// with one value m_k per joint (`arm.KEY = [...]`, `--KEY-WITH-DASHES`,
/// the Python keyword `KEY`). Each is defined in a file of its own and
/// registered in [`MOTION_LIMITS`]; the solve path, the verdict and the
/// outputs treat every one alike.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MotionLimit {
    /// The params key, "arm.…".
    pub key: &'static str,
    /// Its name in outputs.
    pub name: &'static str,
    pub quantity: Quantity,
}

impl MotionLimit {
    /// The key without its section: the Python keyword.
    pub fn keyword(&self) -> &'static str {
        self.key.strip_prefix("arm.").unwrap_or(self.key)
    }
    /// The command line's option, without the dashes.
    pub fn option(&self) -> String {
        self.keyword().replace('_', "-")
    }
}

/// Called at each node with its index, the quantity's values and their
/// partials ∂/∂(φ, φ̇, φ̈).
pub type NodeFn<'a> = dyn FnMut(usize, &[f64], &[[f64; 3]]) + 'a;

/// What a constraint may ask of the model at the solve's base: a
/// [`Quantity`] and its partials ∂/∂(φ, φ̇, φ̈) at the nodes of any node
/// maps (instants with the motion as an affine map of y).
pub trait Probe {
    /// The arm's joint count.
    fn joints(&self) -> usize;
    /// Calls `f(node, values, partials)` at every node of `maps` in order;
    /// None as soon as one leaves the reachable window.
    fn node_values(
        &self,
        q: Quantity,
        maps: &NodeMaps,
        y: &[f64],
        f: &mut NodeFn<'_>,
    ) -> Option<()>;
}

/// A hard row lo < a·y + b < hi of a linearisation (a side may be
/// infinite), for the least-torque min–max.
#[derive(Clone, Debug, PartialEq)]
pub struct Row {
    pub a: Vec<f64>,
    pub b: f64,
    pub lo: f64,
    pub hi: f64,
}

/// A limit on the motion, held on all of [0, T].
pub trait PathConstraint {
    /// Whether the motion y is strictly within, with the barrier's slack
    /// (a start of the stages must be).
    fn holds(&self, probe: &dyn Probe, y: &[f64]) -> bool;
    /// Its barrier for one solve from the strictly feasible `y0`.
    fn barrier<'s>(&'s self, probe: &dyn Probe, y0: &[f64]) -> Box<dyn Barrier + 's>;
    /// Its rows near y (within `near` of its unit of a bound), linearised,
    /// where it is affine in y; none where it is not.
    fn rows(&self, _y: &[f64], _near: f64) -> Vec<Row> {
        Vec::new()
    }
}

/// One constraint's log barrier in a solve: its instants and how they
/// grow. After every run the stages (1) move the motion towards the
/// strictly feasible start until each barrier is within its
/// [`Barrier::restore_target`], (2) [`Barrier::settle`] each, (3)
/// [`Barrier::exchange`] each.
pub trait Barrier {
    /// B at y and ∂B/∂y into `grad` (overwritten); None unless every
    /// instant is strictly inside.
    fn value_grad(&self, probe: &dyn Probe, y: &[f64], grad: &mut [f64]) -> Option<f64>;
    /// The Gauss–Newton Hessian of B in y (row-major), None outside.
    fn hessian(&self, probe: &dyn Probe, y: &[f64]) -> Option<Vec<f64>>;
    /// Where a run's end y must be brought back to before its exchange
    /// (a measure of how far out the motion is, see [`Barrier::within`]),
    /// given the start; None: anywhere inside its instants will do.
    fn restore_target(&self, _y: &[f64], _start: &[f64]) -> Option<f64> {
        None
    }
    /// Whether y is within `target` of [`Barrier::restore_target`].
    fn within(&self, _y: &[f64], _target: f64) -> bool {
        true
    }
    /// Instants that must join before the exchange and may need the
    /// motion moved towards the start (a constraint whose new instants
    /// may sit nearer its limit than the ones the run balanced): the moved
    /// y, if it moved, and whether its exact extreme was beyond the
    /// sampled ones.
    fn settle(
        &mut self,
        _probe: &dyn Probe,
        _y: &[f64],
        _start: &[f64],
    ) -> (Option<Vec<f64>>, bool) {
        (None, false)
    }
    /// Adds instants at y's exact extremes; whether they were beyond the
    /// sampled ones by more than the exchange's tolerance.
    fn exchange(&mut self, _y: &[f64]) -> bool {
        false
    }
}
