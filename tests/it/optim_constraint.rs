//! The ordering constraint 0 ≤ φ1 ≤ … ≤ φ_{n−1} ≤ φ_T when it is active:
//! a toy model whose torque wants the door far past φ_T pushes the knots
//! against the upper bound. The solution must keep the order, sit on the
//! bound, and satisfy KKT: zero gradient in the free directions, a
//! gradient that points out of the feasible set on the active knot.

use door::cost::Cost;
use door::dynamics::arm::{ArmModel, RateGrad, Sample, TorqueBaseGrad, TorqueGradLanes};
use door::dynamics::reach::Reachability;
use door::dynamics::{Base, DoorState, Lanes, LANES};
use door::motion::quadrature::Rule;
use door::motion::NodeMaps;
use door::motion::{RestEnds, SplineKind, SplineMap, Subspace};
use door::params::Task;
use door::solve::{solve, Coordinates, Setup, SolverOptions};

/// τ = [φ − target, ε φ̈]: J = ∫ (φ − target)² + ε² φ̈² dt.
struct Overshoot {
    target: f64,
    eps: f64,
}

impl ArmModel<2> for Overshoot {
    fn name(&self) -> String {
        "toy: overshoot".into()
    }
    fn elbow(&self) -> f64 {
        1.0
    }
    fn on_branch(&self, _elbow: f64) -> Self {
        Overshoot { ..*self }
    }
    fn hinge_inertia(&self) -> f64 {
        1.0
    }
    fn knob_distance(&self) -> f64 {
        0.5
    }
    fn link_lengths(&self) -> [f64; 2] {
        [0.5; 2]
    }
    fn reach(&self, task: &Task) -> Reachability {
        Reachability::from_lengths([0.5; 3], task)
    }
    fn sample(&self, s: &DoorState, _b: &Base) -> Sample<2> {
        Sample {
            theta: [0.0; 2],
            theta_d: [0.0; 2],
            theta_dd: [0.0; 2],
            tau: [s[0] - self.target, self.eps * s[2]],
            force: [0.0; 2],
            moment: None,
        }
    }
    fn torque_states(&self, s: &[DoorState; LANES], b: &Base) -> [[f64; 2]; LANES] {
        s.map(|s| self.sample(&s, b).tau)
    }
    fn torque_grad_lanes(&self, s: &[Lanes; 3], _b: &Base) -> TorqueGradLanes<2> {
        let one = Lanes::splat(1.0);
        let zero = Lanes::splat(0.0);
        let eps = Lanes::splat(self.eps);
        TorqueGradLanes {
            tau: [s[0] - Lanes::splat(self.target), eps * s[2]],
            d_tau: [[one, zero, zero], [zero, zero, eps]],
        }
    }
    fn torque_base_grad(&self, s: &DoorState, b: &Base) -> TorqueBaseGrad<2> {
        TorqueBaseGrad {
            tau: self.sample(s, b).tau,
            d_tau: [[1.0, 0.0, 0.0, 0.0, 0.0], [0.0, 0.0, self.eps, 0.0, 0.0]],
        }
    }
    fn rate_grad(&self, _s: &DoorState, _b: &Base) -> RateGrad<2> {
        RateGrad {
            rate: [0.0; 2],
            d_rate: [[0.0; 3]; 2],
        }
    }
    fn force_grad(&self, _s: &DoorState, _b: &Base) -> ([f64; 2], [[f64; 3]; 2]) {
        ([0.0; 2], [[0.0; 3]; 2])
    }
    fn pose(&self, _phi: f64, _b: &Base) -> [f64; 2] {
        [0.0; 2]
    }
    fn joint_points(&self, _phi: f64, b: &Base) -> [[f64; 2]; 2] {
        [*b; 2]
    }
}

#[test]
fn active_upper_bound_is_respected_and_kkt_holds() {
    let task = Task {
        duration: 2.0,
        final_angle: std::f64::consts::FRAC_PI_2,
        segments: 4,
    };
    let map = SplineMap::new(&task);
    let sub = Subspace::new(&map, SplineKind::Quintic, RestEnds::NONE).unwrap();
    let maps = NodeMaps::new(&map, &sub, &Rule::uniform(2.0, 4, 10));
    let setup = Setup {
        map: &map,
        sub: &sub,
        maps: &maps,
        force_limit: None,
        cold: None,
    };
    let toy = Overshoot {
        target: 3.0,
        eps: 0.1,
    };
    let window = (-100.0, 100.0);
    let opts = SolverOptions {
        max_iters: 2000,
        ..SolverOptions::default()
    };
    let rep = solve(&toy, [0.0, 0.0], window, &setup, &opts, None, None);
    let knots = &rep.phi[..3];
    let phi_t = task.final_angle;
    assert!(knots[0] >= 0.0 && knots.windows(2).all(|w| w[0] <= w[1]) && knots[2] <= phi_t);
    // Active: the last knot is on the bound (a softmax gap can only tend to 0).
    assert!(phi_t - knots[2] < 1e-3, "{knots:?} ({:?})", rep.stop);

    // KKT in y = [knots; ê, f̂]: free directions stationary, the active knot
    // wants to move up (∂J/∂φ3 < 0).
    let coords = Coordinates {
        n_knots: 3,
        final_angle: phi_t,
    };
    let mut y = vec![0.0; sub.dim()];
    let mut s = vec![0.0; 4];
    coords.to_y(&rep.coords, &mut y, &mut s);
    let cost = Cost {
        kernel: &toy,
        base: [0.0, 0.0],
        maps: &maps,
        window,
        force_limit: None,
    };
    let mut g = vec![0.0; y.len()];
    let j = cost.value_grad(&y, &mut g).unwrap();
    let scale = g.iter().map(|v| v.abs()).fold(0.0, f64::max);
    assert!(g[2] < -0.01 * j, "active knot: ∂J/∂φ3 = {} (J = {j})", g[2]);
    for (i, gi) in g.iter().enumerate().skip(3) {
        assert!(
            gi.abs() < 1e-3 * scale,
            "free coordinate {i}: {gi} vs {scale}"
        );
    }

    // And the constrained optimum beats the unconstrained-looking start.
    let y0 = sub.project(&map.scale(&map.initial_phi()));
    assert!(rep.cost.unwrap() < cost.value(&y0).unwrap());
}

#[test]
fn an_inactive_constraint_converges_normally() {
    // target inside (0, φ_T): the optimum is interior, the solve converges.
    let task = Task {
        duration: 2.0,
        final_angle: std::f64::consts::FRAC_PI_2,
        segments: 4,
    };
    let map = SplineMap::new(&task);
    let sub = Subspace::new(&map, SplineKind::Quintic, RestEnds::NONE).unwrap();
    let maps = NodeMaps::new(&map, &sub, &Rule::uniform(2.0, 4, 10));
    let setup = Setup {
        map: &map,
        sub: &sub,
        maps: &maps,
        force_limit: None,
        cold: None,
    };
    let toy = Overshoot {
        target: 0.8,
        eps: 0.1,
    };
    let rep = solve(
        &toy,
        [0.0, 0.0],
        (-100.0, 100.0),
        &setup,
        &SolverOptions::default(),
        None,
        None,
    );
    assert!(rep.stop.converged(), "{:?}", rep.stop);
    let k = &rep.phi[..3];
    assert!(k[0] > 0.0 && k[0] < k[1] && k[1] < k[2] && k[2] < task.final_angle);
}
