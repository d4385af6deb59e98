//! Issue 22's arms: per node, the hot loop's torque and its partials for
//! the paper's two-link arm and the three-link rigid arm; the cost and
//! gradient of one motion for each; and the inverse dynamics Mθ̈ + h for
//! N = 2, 3, 4, generated (closed form and unrolled recursion) against the
//! hand-written recursive Newton–Euler (`door::nlink`). Figures in
//! BENCHMARKS.md. Run with `cargo bench --bench nlink`.

use std::hint::black_box;
use std::time::Duration;

use criterion::{criterion_group, criterion_main, Criterion};
use nalgebra::DVector;

use door::cost::Cost;
use door::dynamics::arm::ArmModel;
use door::dynamics::generated::GeneratedModel;
use door::dynamics::reach::{Reach, Reachability};
use door::dynamics::rigid_three::RigidThree;
use door::dynamics::{Base, DoorState};
use door::motion::{NodeMaps, RestEnds, SplineKind, SplineMap, Subspace};
use door::nlink::Arm as Baseline;
use door::params::{Link, Source};

/// A mid-motion door state on the optimal motions' scale.
const STATE: DoorState = [0.8, 1.1, -0.4];
/// The paper's fine-grid optimum, and the UR5e's on the paper's door.
const PAPER_BASE: Base = [-0.911, -0.911];
const UR5E_BASE: Base = [-0.422, -1.052];

fn nodes(c: &mut Criterion) {
    let paper = Source::paper().file.mechanism;
    let folded = GeneratedModel::for_mechanism(&paper);
    let generic = GeneratedModel::generic(&paper);
    let x = [STATE[0], STATE[1], STATE[2], PAPER_BASE[0], PAPER_BASE[1]];
    let ur5e = Source::ur5e_planar().file;
    let k = &RigidThree::new(&ur5e.arm, &ur5e.mechanism, ur5e.mechanism.elbow);
    let mut g = c.benchmark_group("nlink_node");
    g.bench_function("n2_folded", |b| {
        b.iter(|| folded.model().torque_grad_state(black_box(&x)))
    });
    // Every parameter at run time, as nlink3's.
    g.bench_function("n2_generic", |b| {
        b.iter(|| generic.model().torque_grad_state(black_box(&x)))
    });
    g.bench_function("n3_rigid", |b| {
        b.iter(|| k.torque_grad(black_box(&STATE), black_box(&UR5E_BASE)))
    });
    // A block of LANES states (what the cost calls), and the path the
    // generated kernel replaced: the joints' motion by dual numbers, then
    // the generated torque and its gradient by the chain rule.
    let lanes = [0, 1, 2].map(|j| door::dynamics::Lanes::splat(STATE[j]));
    g.bench_function("n3_rigid_lanes", |b| {
        b.iter(|| k.torque_grad_lanes(black_box(&lanes), black_box(&UR5E_BASE)))
    });
    g.bench_function("n3_rigid_chained", |b| {
        b.iter(|| k.torque_grad_chained(black_box(&STATE), black_box(&UR5E_BASE)))
    });
    g.bench_function("n3_rigid_joints", |b| {
        b.iter(|| k.joints(black_box(&STATE), black_box(&UR5E_BASE)))
    });
    let j = k.joints(&STATE, &UR5E_BASE);
    let p3 = k.params();
    g.bench_function("n3_rigid_min_norm_torque", |b| {
        b.iter(|| {
            generated::nlink3::min_norm_torque(
                p3,
                black_box(&j.theta),
                &j.theta_d,
                &j.theta_dd,
                0.8,
                3.0,
            )
        })
    });
    g.bench_function("n3_rigid_min_norm_torque_grad", |b| {
        b.iter(|| {
            generated::nlink3::min_norm_torque_grad(
                p3,
                black_box(&j.theta),
                &j.theta_d,
                &j.theta_dd,
                0.8,
                3.0,
            )
        })
    });
    g.finish();
}

/// The rule the solver uses at `base` on `reach`'s arm.
fn maps_at(map: &SplineMap, sub: &Subspace, reach: &Reachability, base: &Base) -> NodeMaps {
    let Reach::Usable {
        margins, interior, ..
    } = reach.check(base)
    else {
        panic!("a usable base")
    };
    let rule = door::motion::QuadOptions::default()
        .rule(map.duration(), map.segments(), margins, interior)
        .expect("a rule");
    NodeMaps::new(map, sub, &rule)
}

fn cost_grads(c: &mut Criterion) {
    let p = Source::paper().file;
    let map = SplineMap::new(&p.task);
    let sub = Subspace::new(&map, SplineKind::Quintic, RestEnds::NONE).unwrap();
    let y = sub.project(&map.scale(&map.initial_phi()));
    let mut grad = vec![0.0; y.len()];
    let mut g = c.benchmark_group("nlink_cost_grad");
    let reach = Reachability::new(&p.mechanism, &p.task);
    let maps2 = maps_at(&map, &sub, &reach, &PAPER_BASE);
    let generic = GeneratedModel::generic(&p.mechanism);
    let cost2 = Cost {
        kernel: &generic,
        base: PAPER_BASE,
        maps: &maps2,
        window: reach.phi_window(&PAPER_BASE),
        force_limit: None,
    };
    eprintln!("nlink_cost_grad/n2_generic: {} nodes", maps2.len());
    g.bench_function("n2_generic", |b| {
        b.iter(|| cost2.value_grad(black_box(&y), &mut grad))
    });
    let ur5e = Source::ur5e_planar().file;
    let arm = RigidThree::new(&ur5e.arm, &ur5e.mechanism, ur5e.mechanism.elbow);
    let reach3 = arm.reach(&ur5e.task);
    let maps3 = maps_at(&map, &sub, &reach3, &UR5E_BASE);
    let cost3 = Cost {
        kernel: &arm,
        base: UR5E_BASE,
        maps: &maps3,
        window: reach3.phi_window(&UR5E_BASE),
        force_limit: None,
    };
    eprintln!("nlink_cost_grad/n3_rigid: {} nodes", maps3.len());
    g.bench_function("n3_rigid", |b| {
        b.iter(|| cost3.value_grad(black_box(&y), &mut grad))
    });
    g.finish();
}

fn links(n: usize) -> Vec<Link> {
    (0..n)
        .map(|k| Link {
            length: 0.4 - 0.05 * k as f64,
            mass: 6.0 - k as f64,
            com: 0.15,
            inertia: 0.1 / (k + 1) as f64,
        })
        .collect()
}

macro_rules! dynamics {
    ($g:expr, $n:literal, $module:ident) => {{
        let arm = links($n);
        let p = generated::$module::Params::from_fn(|key| {
            let (link, field) = key.split_once('.').unwrap();
            match link.strip_prefix("link") {
                Some(k) => {
                    let l = arm[k.parse::<usize>().unwrap() - 1];
                    match field {
                        "length" => l.length,
                        "mass" => l.mass,
                        "com" => l.com,
                        _ => l.inertia,
                    }
                }
                None => 0.5,
            }
        });
        let th: [f64; $n] = std::array::from_fn(|k| 0.3 + 0.2 * k as f64);
        let thd: [f64; $n] = std::array::from_fn(|k| 0.5 - 0.1 * k as f64);
        let thdd: [f64; $n] = std::array::from_fn(|k| -0.2 + 0.3 * k as f64);
        $g.bench_function(concat!("n", $n, "_closed"), |b| {
            b.iter(|| generated::$module::inverse_dynamics(&p, black_box(&th), &thd, &thdd))
        });
        $g.bench_function(concat!("n", $n, "_rnea"), |b| {
            b.iter(|| generated::$module::inverse_dynamics_rnea(&p, black_box(&th), &thd, &thdd))
        });
        let base = Baseline::new(arm.clone());
        let (a, b_, c_) = (
            DVector::from_row_slice(&th),
            DVector::from_row_slice(&thd),
            DVector::from_row_slice(&thdd),
        );
        $g.bench_function(concat!("n", $n, "_handwritten"), |b| {
            b.iter(|| base.inverse_dynamics(black_box(&a), &b_, &c_))
        });
    }};
}

fn inverse_dynamics(c: &mut Criterion) {
    let mut g = c.benchmark_group("nlink_dynamics");
    dynamics!(g, 2, nlink2);
    dynamics!(g, 3, nlink3);
    dynamics!(g, 4, nlink4);
    g.finish();
}

fn config() -> Criterion {
    Criterion::default()
        .warm_up_time(Duration::from_millis(300))
        .measurement_time(Duration::from_secs(1))
        .sample_size(20)
}

criterion_group! {
    name = benches;
    config = config();
    targets = nodes, cost_grads, inverse_dynamics
}
criterion_main!(benches);
