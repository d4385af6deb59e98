//! The three-link rigid arm's per-instant kernel (`door::dynamics::rigid_three`)
//! against independent references, at random arms, doors and states:
//! - θ against the generated inverse kinematics (`generated::nlink3`);
//! - the hand on the knob at `grasp_angle`, and θ̇, θ̈ against central
//!   differences of the pose along the motion;
//! - τ against the hand-written RNEA plus the least-norm torque over the
//!   constraint forces (`door::nlink`), and ∂τ/∂(φ, φ̇, φ̈) against
//!   central differences;
//! - the hand's force and moment balance the door's row.

use nalgebra::{DVector, Vector2};

use door::dynamics::rigid_three::RigidThree;
use door::nlink::{min_norm_torque, Arm as Baseline};
use door::params::{Arm, Grasp, Link, Mechanism};

use super::support::{door_row as k_phi, Rng};

const SAMPLES: usize = 60;

/// A random arm, door and base with the knob reachable at φ on the elbow
/// branch `elbow`, and a state there.
struct Case {
    arm: Arm,
    door: Mechanism,
    base: [f64; 2],
    state: [f64; 3],
    elbow: f64,
}

fn case(r: &mut Rng) -> Case {
    let links: Vec<Link> = (0..3)
        .map(|k| {
            let length = if k == 2 {
                r.uniform(0.05, 0.3)
            } else {
                r.uniform(0.3, 0.6)
            };
            Link {
                length,
                mass: r.uniform(0.5, 9.0),
                com: r.uniform(0.0, length),
                inertia: r.uniform(1e-3, 0.3),
            }
        })
        .collect();
    let angle = r.uniform(-2.5, 2.5);
    let arm = Arm {
        links,
        grasp: Grasp::Rigid { angle },
        link_form: true,
    };
    let mut door = door::params::Source::paper().file.mechanism;
    door.l3 = r.uniform(0.6, 0.9);
    door.closer_preload = r.uniform(0.0, 20.0);
    door.closer_stiffness = r.uniform(0.0, 10.0);
    door.closer_damping = r.uniform(0.0, 5.0);
    door.friction_viscous = r.uniform(0.0, 2.0);
    door.friction_coulomb = r.uniform(0.0, 3.0);
    door.friction_smoothing = r.uniform(0.05, 0.5);
    let elbow = if r.next() < 0.5 { 1.0 } else { -1.0 };
    let phi = r.uniform(0.05, 1.5);
    // Links 1–2 at θ1, θ2 (away from stretched and folded) reach the wrist.
    let (t1, t2) = (r.uniform(-3.0, 3.0), elbow * r.uniform(0.3, 2.6));
    let l = &arm.links;
    let knob = Vector2::new(-door.l3 * phi.cos(), -door.l3 * phi.sin());
    let a3 = phi + std::f64::consts::PI + angle;
    let wrist = knob - l[2].length * Vector2::new(a3.cos(), a3.sin());
    let reach = l[0].length * Vector2::new(t1.cos(), t1.sin())
        + l[1].length * Vector2::new((t1 + t2).cos(), (t1 + t2).sin());
    let base = wrist - reach;
    Case {
        arm,
        door,
        base: [base.x, base.y],
        state: [phi, r.uniform(-2.0, 2.0), r.uniform(-5.0, 5.0)],
        elbow,
    }
}

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol * (1.0 + b.abs())
}

fn angle_close(a: f64, b: f64, tol: f64) -> bool {
    let d = (a - b).rem_euclid(2.0 * std::f64::consts::PI);
    d.min(2.0 * std::f64::consts::PI - d) <= tol
}

#[test]
fn the_hand_holds_the_knob_rigidly_and_the_joint_rates_follow_the_door() {
    let mut r = Rng(0x3a11_77c3);
    for _ in 0..SAMPLES {
        let c = case(&mut r);
        let k = RigidThree::new(&c.arm, &c.door, c.elbow);
        let j = k.joints(&c.state, &c.base);
        let ik = generated::nlink3::inverse_kinematics(k.params(), &c.base, c.state[0], c.elbow);
        for (i, (a, b)) in j.theta.iter().zip(ik).enumerate() {
            assert!(angle_close(*a, b, 1e-10), "θ{} {a} vs {b}", i + 1);
        }
        let hand = generated::nlink3::hand(k.params(), &c.base, &j.theta);
        let phi = c.state[0];
        assert!((hand[0] + c.door.l3 * phi.cos()).abs() < 1e-9, "hand x");
        assert!((hand[1] + c.door.l3 * phi.sin()).abs() < 1e-9, "hand y");
        let Grasp::Rigid { angle } = c.arm.grasp else {
            unreachable!()
        };
        assert!(
            angle_close(hand[2], phi + std::f64::consts::PI + angle, 1e-9),
            "hand angle"
        );
        // θ̇ and θ̈ by fourth-order central differences of the pose along
        // φ(t) = φ + φ̇ t + ½ φ̈ t².
        let h = 1e-4;
        let pose = |t: f64| {
            let p = phi + c.state[1] * t + 0.5 * c.state[2] * t * t;
            k.pose(p, &c.base)
        };
        let f: Vec<[f64; 3]> = [-2.0, -1.0, 0.0, 1.0, 2.0]
            .iter()
            .map(|&m| pose(m * h))
            .collect();
        let tau = 2.0 * std::f64::consts::PI;
        for i in 0..3 {
            // θ3 is wrapped: unwrap the samples around the middle one.
            let m = f[2][i];
            let v: Vec<f64> = f
                .iter()
                .map(|x| {
                    m + (x[i] - m + std::f64::consts::PI).rem_euclid(tau) - std::f64::consts::PI
                })
                .collect();
            let fd_d = (-v[4] + 8.0 * v[3] - 8.0 * v[1] + v[0]) / (12.0 * h);
            let fd_dd = (-v[4] + 16.0 * v[3] - 30.0 * v[2] + 16.0 * v[1] - v[0]) / (12.0 * h * h);
            assert!(
                close(j.theta_d[i], fd_d, 1e-7),
                "θ̇{}: {} vs {fd_d}",
                i + 1,
                j.theta_d[i]
            );
            assert!(
                close(j.theta_dd[i], fd_dd, 1e-5),
                "θ̈{}: {} vs {fd_dd}",
                i + 1,
                j.theta_dd[i]
            );
        }
    }
}

#[test]
fn tau_is_the_least_norm_torque_of_rnea_over_the_constraint_forces() {
    let mut r = Rng(0x77aa_1234);
    for _ in 0..SAMPLES {
        let c = case(&mut r);
        let k = RigidThree::new(&c.arm, &c.door, c.elbow);
        let s = k.sample(&c.state, &c.base);
        let j = s.joints;
        let dv = |v: [f64; 3]| DVector::from_row_slice(&v);
        let baseline = Baseline::new(c.arm.links.clone());
        let k_theta = baseline.inverse_dynamics(&dv(j.theta), &dv(j.theta_d), &dv(j.theta_dd));
        let a = baseline.constraint_jacobian(c.arm.grasp, c.door.l3, &dv(j.theta), c.state[0]);
        let want = min_norm_torque(&a, &k_theta, k_phi(&c.door, &c.state)).unwrap();
        for i in 0..3 {
            assert!(
                close(s.tau[i], want[i], 1e-9),
                "τ{}: {} vs {}",
                i + 1,
                s.tau[i],
                want[i]
            );
        }
        // The door's row: the hand's force at the knob and its moment
        // drive the door, (∂knob/∂φ)·F + M = K_φ.
        let phi = c.state[0];
        let dknob = [c.door.l3 * phi.sin(), -c.door.l3 * phi.cos()];
        let drive = dknob[0] * s.force[0] + dknob[1] * s.force[1] + s.moment;
        let kp = k_phi(&c.door, &c.state);
        assert!(close(drive, kp, 1e-8), "door row {drive} vs {kp}");
    }
}

#[test]
fn tau_partials_match_central_differences() {
    let mut r = Rng(0x1357_9bdf);
    for _ in 0..SAMPLES {
        let c = case(&mut r);
        let k = RigidThree::new(&c.arm, &c.door, c.elbow);
        let (tau, d) = k.torque_grad(&c.state, &c.base);
        let plain = k.sample(&c.state, &c.base).tau;
        for i in 0..3 {
            assert!(
                close(tau[i], plain[i], 1e-12),
                "τ{} of the two paths",
                i + 1
            );
        }
        for col in 0..3 {
            let h = 1e-6 * (1.0 + c.state[col].abs());
            let at = |dx: f64| {
                let mut s = c.state;
                s[col] += dx;
                k.sample(&s, &c.base).tau
            };
            let (p, m) = (at(h), at(-h));
            for i in 0..3 {
                let fd = (p[i] - m[i]) / (2.0 * h);
                let scale = 1.0 + tau.iter().map(|t| t.abs()).fold(0.0, f64::max);
                assert!(
                    (d[i][col] - fd).abs() <= 1e-5 * scale,
                    "∂τ{}/∂s{col}: {} vs {fd}",
                    i + 1,
                    d[i][col]
                );
            }
        }
    }
}

#[test]
fn the_generated_kernel_equals_the_chained_path_and_its_lanes_the_scalar() {
    use door::dynamics::{Lanes, LANES};
    let mut r = Rng(0x0dd_ba11);
    for _ in 0..SAMPLES {
        let c = case(&mut r);
        let k = RigidThree::new(&c.arm, &c.door, c.elbow);
        let (t, d) = k.torque_grad(&c.state, &c.base);
        let (tc, dc) = k.torque_grad_chained(&c.state, &c.base);
        let scale = 1.0 + tc.iter().map(|v| v.abs()).fold(0.0, f64::max);
        for i in 0..3 {
            assert!(
                (t[i] - tc[i]).abs() <= 1e-9 * scale,
                "τ{}: {} vs {}",
                i + 1,
                t[i],
                tc[i]
            );
            for col in 0..3 {
                let dscale = scale + dc[i].iter().map(|v| v.abs()).fold(0.0, f64::max);
                assert!(
                    (d[i][col] - dc[i][col]).abs() <= 1e-9 * dscale,
                    "∂τ{}/∂s{col}: {} vs {}",
                    i + 1,
                    d[i][col],
                    dc[i][col]
                );
            }
        }
        // Lanes of nearby states, each bit-identical to the scalar call.
        let states: Vec<[f64; 3]> = (0..LANES)
            .map(|l| {
                [
                    c.state[0] + 1e-3 * l as f64,
                    c.state[1],
                    c.state[2] - 0.1 * l as f64,
                ]
            })
            .collect();
        let lanes = [0, 1, 2].map(|j| Lanes(std::array::from_fn(|l| states[l][j])));
        let (tl, dl) = k.torque_grad_lanes(&lanes, &c.base);
        for (l, s) in states.iter().enumerate() {
            let (ts, ds) = k.torque_grad(s, &c.base);
            for i in 0..3 {
                assert_eq!(tl[i].0[l].to_bits(), ts[i].to_bits(), "lane {l} τ{}", i + 1);
                for col in 0..3 {
                    assert_eq!(dl[i][col].0[l].to_bits(), ds[i][col].to_bits(), "lane {l}");
                }
            }
        }
    }
}
