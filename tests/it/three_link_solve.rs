//! The three-link rigid arm through the one solve path (`BaseSolver` on
//! `RigidThree`): the solved motion keeps the hand on the knob at the
//! grasp angle; its J is the independent reference's (hand-written RNEA
//! plus the least-norm torque over the constraint forces) integral of its
//! motion; work–energy over a rest-to-rest motion at random arms; J does
//! not depend on the base heading; and the CLI's outputs.

use nalgebra::DVector;

use door::base::{BaseSolver, Options, SolvedMotion, CHECK_REL};
use door::dynamics::rigid_three::RigidThree;
use door::motion::quadrature::gauss_legendre;
use door::motion::SplineMap;
use door::nlink::{min_norm_torque, Arm as Baseline};
use door::params::{Grasp, Link, ParamsFile, Source};

use super::support::{
    door_opt, door_opt_json, door_row as k_phi, params_path, scratch, stderr, Rng,
};

const UR5E: &str = "ur5e-planar.toml";
/// A usable base of the UR5e on the paper's door (`grid --step 0.1`).
const BASE: [f64; 2] = [-0.3, -0.9];

fn ur5e(file: &str) -> ParamsFile {
    Source::load(Some(&params_path(file))).unwrap().file
}

fn arm(f: &ParamsFile) -> RigidThree {
    RigidThree::new(&f.arm, &f.mechanism, f.mechanism.elbow)
}

/// ∫ f(t) dt over [0, T] by 40-point Gauss–Legendre on each of 64 pieces.
fn integrate(duration: f64, f: impl Fn(f64) -> f64) -> f64 {
    let (x, w) = gauss_legendre(40);
    let n = 64;
    let h = duration / n as f64;
    (0..n)
        .map(|i| {
            x.iter()
                .zip(&w)
                .map(|(x, w)| 0.5 * h * w * f(h * (i as f64 + 0.5 * (x + 1.0))))
                .sum::<f64>()
        })
        .sum()
}

#[test]
fn the_solved_motion_holds_the_knob_and_its_j_is_the_references_integral() {
    for file in [UR5E, "ur5e-planar-closer.toml"] {
        let f = ur5e(file);
        let k = arm(&f);
        let opts = Options {
            starts: Some(8),
            ..Options::for_file(&f)
        };
        let solver = BaseSolver::new(&k, &f.mechanism, &f.task, opts);
        let r = solver.solve_at(BASE, None);
        assert!(r.status.is_ok(), "{file}: {}", r.status);
        let phi = &r.report.as_ref().unwrap().phi;
        let Grasp::Rigid { angle } = f.arm.grasp else {
            unreachable!()
        };
        let door = &f.mechanism;
        let m = SolvedMotion::of(&solver, &r, 801).unwrap();
        for (i, th) in m.history.iter().zip(&m.theta) {
            let th = th.expect("finite joints");
            let hand = generated::nlink3::hand(k.params(), &BASE, &th);
            let phi = i.phi[0];
            assert!(
                (hand[0] + door.l3 * phi.cos()).abs() < 1e-9,
                "{file}: hand x"
            );
            assert!(
                (hand[1] + door.l3 * phi.sin()).abs() < 1e-9,
                "{file}: hand y"
            );
            let d =
                (hand[2] - (phi + std::f64::consts::PI + angle)).rem_euclid(std::f64::consts::TAU);
            assert!(
                d.min(std::f64::consts::TAU - d) < 1e-9,
                "{file}: grasp angle"
            );
        }
        // J of the reported motion by the reference torque.
        let traj = solver.spline().trajectory(phi);
        let baseline = Baseline::new(f.arm.links.clone());
        let j = integrate(f.task.duration, |t| {
            let e = traj.eval(t);
            let st = [e[0], e[1], e[2]];
            let q = k.joints(&st, &BASE);
            let dv = |v: [f64; 3]| DVector::from_row_slice(&v);
            let kt = baseline.inverse_dynamics(&dv(q.theta), &dv(q.theta_d), &dv(q.theta_dd));
            let a = baseline.constraint_jacobian(f.arm.grasp, door.l3, &dv(q.theta), st[0]);
            min_norm_torque(&a, &kt, k_phi(door, &st))
                .unwrap()
                .norm_squared()
        });
        // The reference's integral is the guard's dense integral of the
        // same motion (both converged far below 1e-9), and J, the
        // quadrature the solve minimised, is within the guard's CHECK_REL
        // of it, as for the two-link arm (cost_check.rs).
        let dense = r.report.as_ref().unwrap().check.as_ref().unwrap().dense;
        assert!(
            (j - dense).abs() <= 1e-9 * j,
            "{file}: the dense integral {dense} against the reference's {j}"
        );
        let cost = r.cost.unwrap();
        assert!(
            (j - cost).abs() <= CHECK_REL * j,
            "{file}: J {cost} against the reference's {j}"
        );
    }
}

/// Over a rest-to-rest motion the joints' work ∫ τ·θ̇ dt is what the door's
/// closer and friction take, ∫ (preload + k φ + c φ̇ + dry) φ̇ dt: the
/// kinetic energies vanish at both ends and the constraint forces do no
/// work. At random three-link arms, doors and bases on the single cubic.
#[test]
fn work_energy_holds_over_a_rest_to_rest_motion() {
    let mut r = Rng(0x51_7e_a5);
    let paper = door::params::Source::paper().file;
    let map = SplineMap::new(&paper.task);
    let traj = map.trajectory(&map.initial_phi());
    let mut checked = 0;
    for _ in 0..40 {
        let links: Vec<Link> = (0..3)
            .map(|k| {
                let length = if k == 2 {
                    r.uniform(0.1, 0.3)
                } else {
                    r.uniform(0.35, 0.6)
                };
                Link {
                    length,
                    mass: r.uniform(0.5, 8.0),
                    com: r.uniform(0.0, length),
                    inertia: r.uniform(1e-3, 0.3),
                }
            })
            .collect();
        let arm = door::params::Arm {
            links,
            grasp: Grasp::Rigid {
                angle: r.uniform(-2.5, 2.5),
            },
            link_form: true,
        };
        let mut door = paper.mechanism;
        door.closer_preload = r.uniform(0.0, 20.0);
        door.closer_stiffness = r.uniform(0.0, 5.0);
        door.closer_damping = r.uniform(0.0, 2.0);
        door.friction_coulomb = r.uniform(0.0, 1.0);
        let base = [r.uniform(-1.2, 0.2), r.uniform(-1.2, -0.1)];
        let k = RigidThree::new(&arm, &door, 1.0);
        // Only bases that hold the knob along the whole motion, away from
        // the reach limits.
        let reach = door::dynamics::reach::Reachability::new(&k.virtual_arm().0, &paper.task);
        let d = k.virtual_arm().1;
        let vb = [
            d.cos() * base[0] + d.sin() * base[1],
            -d.sin() * base[0] + d.cos() * base[1],
        ];
        match reach.check(&vb) {
            door::dynamics::reach::Reach::Usable { min_margin, .. } if min_margin > 0.05 => {}
            _ => continue,
        }
        let power = |t: f64| {
            let e = traj.eval(t);
            let s = k.sample(&[e[0], e[1], e[2]], &base);
            (0..3).map(|i| s.tau[i] * s.joints.theta_d[i]).sum::<f64>()
        };
        let door_power = |t: f64| {
            let e = traj.eval(t);
            let s = [e[0], e[1], 0.0];
            k_phi(&door, &s) * e[1]
        };
        let w = integrate(paper.task.duration, power);
        let want = integrate(paper.task.duration, door_power);
        let scale = integrate(paper.task.duration, |t| power(t).abs());
        assert!(
            (w - want).abs() <= 1e-9 * scale,
            "work {w} against the door's {want} (|power| {scale})"
        );
        checked += 1;
    }
    assert!(checked >= 10, "only {checked} random bases were usable");
}

#[test]
fn j_does_not_depend_on_the_base_heading() {
    let p = params_path(UR5E);
    let at = |h: &str| {
        door_opt_json(&[
            "optimize",
            "--params",
            p.to_str().unwrap(),
            "--base=-0.3,-0.9",
            "--heading",
            h,
            "--json",
        ])
    };
    let (a, b) = (at("0"), at("1.2"));
    assert_eq!(a["status"], "ok");
    assert_eq!(a["cost"], b["cost"], "J moved with the heading");
    assert_eq!(b["arm"]["base_heading"], 1.2);
}

#[test]
fn optimize_writes_every_joints_motion_and_refuses_what_it_cannot_do() {
    let p = params_path(UR5E);
    let p = p.to_str().unwrap();
    let dir = scratch("three-link-csv");
    let csv = dir.join("m.csv");
    let v = door_opt_json(&[
        "optimize",
        "--params",
        p,
        "--base=-0.3,-0.9",
        "--json",
        "--csv",
        csv.to_str().unwrap(),
        "--samples",
        "11",
    ]);
    assert_eq!(v["csv"], csv.to_str().unwrap());
    assert_eq!(v["peak_torque"].as_array().unwrap().len(), 3, "{v}");
    assert!(v["peak_grasp_moment"].as_f64().unwrap() > 0.0, "{v}");
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut lines = text.lines();
    assert_eq!(
        lines.next().unwrap(),
        "t,phi,phi_d,phi_dd,tau1,tau2,tau3,F1,F2,moment,theta1,theta2,theta3,theta1_d,\
         theta2_d,theta3_d,theta1_dd,theta2_dd,theta3_dd"
    );
    assert_eq!(lines.count(), 11);
    for (args, says) in [
        (
            vec!["--tau-max", "1,2"],
            "need three positive numbers A,B,C",
        ),
        (
            vec!["--evaluator", "handwritten"],
            "the hand-written evaluator is the paper's two-link arm's",
        ),
        (vec!["--spline", "cubic"], "--spline cubic"),
        (
            vec!["--set", "arm.link.3.length=-1"],
            "--set arm.link.3.length=-1: ",
        ),
    ] {
        let mut all = vec!["optimize", "--params", p, "--base=-0.3,-0.9"];
        all.extend(args);
        let o = door_opt(&all);
        assert_eq!(o.status.code(), Some(2), "{all:?}");
        assert!(stderr(&o).contains(says), "{all:?}: {}", stderr(&o));
    }
    let o = door_opt(&["singular", "--params", p]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("does not apply to this 3-link arm"),
        "{}",
        stderr(&o)
    );
    // A torque limit below what any motion needs makes the base
    // infeasible, with the least torque scale, and exit 1.
    let o = door_opt(&[
        "optimize",
        "--params",
        p,
        "--base=-0.3,-0.9",
        "--json",
        "--tau-max",
        "0.1,0.1,0.1",
    ]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["status"], "infeasible", "{v}");
    assert!(v["torque"]["scale"].as_f64().unwrap() > 1.0, "{v}");
    assert_eq!(v["cost"], serde_json::Value::Null);
}

/// The shapes of params/door-closer-robot.toml, over a three-link file.
const BODY: [&str; 12] = [
    "--set",
    "robot.base_radius=0.25",
    "--set",
    "arm.link_radius=0.04",
    "--set",
    "arm.hand_length=0.10",
    "--set",
    "door.width=0.5",
    "--set",
    "door.thickness=0.04",
    "--set",
    "room.wall=true",
];

#[test]
fn with_a_body_a_base_in_the_swing_collides_and_the_optimum_is_clear() {
    let p = params_path("ur5e-planar-closer.toml");
    let p = p.to_str().unwrap();
    let run = |base: &str| {
        let mut args = vec!["optimize", "--params", p, base, "--json"];
        args.extend(BODY);
        door_opt_json(&args)
    };
    // In the door's swing, 0.36 m from the hinge: the leaf sweeps the base.
    let o = {
        let mut args = vec!["optimize", "--params", p, "--base=-0.2,-0.3", "--json"];
        args.extend(BODY);
        door_opt(&args)
    };
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["status"], "collides", "{v}");
    assert!(v["collides"]["depth"].as_f64().unwrap() > 0.0, "{v}");
    assert_eq!(v["cost"], serde_json::Value::Null);
    // The optimum of `reproduce`'s section (found without the body) is
    // clear of the leaf and the wall all along the arc.
    let v = run("--base=-0.089,-0.893");
    assert_eq!(v["status"], "ok", "{v}");
    let c = v["clearance"]["value"].as_f64().unwrap();
    assert!(c > 0.0, "{v}");
    // A link capsule's clearance from the leaf is at most its distance
    // from the hinge, less the radii: a sanity bound on the number.
    assert!(c < 0.9, "{c}");
}
