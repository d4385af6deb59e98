//! The criterion suite of issue 6: generated against hand-written evaluators
//! per sample, per cost evaluation and per base solve, and the coarse grid.
//! Group names are fixed so results stay comparable over time; figures and
//! targets are in BENCHMARKS.md. Run with `cargo bench --bench door`.

use std::hint::black_box;
use std::path::Path;
use std::time::Duration;

use criterion::{criterion_group, criterion_main, Criterion};

use door::base::{BaseSolver, Options};
use door::cost::Cost;
use door::dynamics::generated::GeneratedModel;
use door::dynamics::handwritten::Handwritten;
use door::dynamics::reach::{Reach, Reachability};
use door::dynamics::{Base, DoorState, Dynamics, Kernel, Sample};
use door::motion::{NodeMaps, RestEnds, SplineMap, Subspace};
use door::params::ParamsFile;
use door::reproduce::COARSE;
use door::search::{solve_grid, GridOptions};
use door::solve::Coordinates;

/// The paper's fine-grid optimum (Sec. V).
const OPTIMUM: Base = [-0.911, -0.911];
/// A base away from S, where the paper's door has no graded end.
const AWAY: Base = [-0.7, -0.7];
/// A mid-motion door state on the optimal motion's scale.
const STATE: DoorState = [0.8, 1.1, -0.4];

fn paper() -> ParamsFile {
    door::params::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join("params/paper.toml"))
        .expect("params/paper.toml")
}

/// Central differences of the hand-written sample over all 5 inputs: the
/// alternative to dual numbers that the issue asks to compare.
fn handwritten_fd(h: &Handwritten, s: &DoorState, b: &Base) -> [[f64; 5]; 4] {
    let mut out = [[0.0; 5]; 4];
    let x = [s[0], s[1], s[2], b[0], b[1]];
    let at = |x: [f64; 5]| -> Sample { h.sample(&[x[0], x[1], x[2]], &[x[3], x[4]]) };
    for j in 0..5 {
        let e = 1e-6 * x[j].abs().max(1.0);
        let (mut p, mut m) = (x, x);
        p[j] += e;
        m[j] -= e;
        let (sp, sm) = (at(p), at(m));
        let vp = [sp.tau[0], sp.tau[1], sp.force[0], sp.force[1]];
        let vm = [sm.tau[0], sm.tau[1], sm.force[0], sm.force[1]];
        for i in 0..4 {
            out[i][j] = (vp[i] - vm[i]) / (2.0 * e);
        }
    }
    out
}

fn kernels(c: &mut Criterion) {
    let p = paper();
    let gen = GeneratedModel::for_mechanism(&p.mechanism);
    let generic = GeneratedModel::generic(&p.mechanism);
    let hand = Handwritten::new(p.mechanism);
    let x = [STATE[0], STATE[1], STATE[2], OPTIMUM[0], OPTIMUM[1]];

    let mut g = c.benchmark_group("kernel");
    g.bench_function("generated", |b| {
        b.iter(|| gen.model().kernel(black_box(&x)))
    });
    // Every parameter at run time (issue 14: within 15 % of `generated`).
    g.bench_function("generic", |b| {
        b.iter(|| generic.model().kernel(black_box(&x)))
    });
    g.bench_function("handwritten", |b| {
        b.iter(|| hand.sample(black_box(&STATE), black_box(&OPTIMUM)))
    });
    // τ and F only: θ is never formed, so no atan2 (the full kernel spends
    // about 40 % of its time in its two atan2 calls).
    g.bench_function("generated_torque_force", |b| {
        b.iter(|| gen.model().torque_force(black_box(&x)))
    });
    g.finish();

    let mut g = c.benchmark_group("kernel_grad");
    g.bench_function("generated", |b| {
        b.iter(|| gen.model().kernel_grad(black_box(&x)))
    });
    // Forward-mode dual numbers measured faster than central differences
    // (see BENCHMARKS.md), so they are the hand-written side.
    g.bench_function("handwritten", |b| {
        b.iter(|| hand.sample_grad(black_box(&STATE), black_box(&OPTIMUM)))
    });
    g.bench_function("handwritten_fd", |b| {
        b.iter(|| handwritten_fd(&hand, black_box(&STATE), black_box(&OPTIMUM)))
    });
    // What the optimiser's hot loop calls: τ and ∂τ/∂(φ, φ̇, φ̈) only.
    g.bench_function("generated_torque_state", |b| {
        b.iter(|| gen.model().torque_grad_state(black_box(&x)))
    });
    g.bench_function("generic_torque_state", |b| {
        b.iter(|| generic.model().torque_grad_state(black_box(&x)))
    });
    g.finish();
}

/// The quadrature nodes the optimiser uses at `base`, and the optimal y there.
struct AtOptimum {
    maps: NodeMaps,
    y: Vec<f64>,
    window: (f64, f64),
}

fn at_optimum<D: Dynamics>(d: &D, p: &ParamsFile) -> AtOptimum {
    let opts = Options::default();
    let map = SplineMap::new(&p.task);
    let free = Subspace::new(&map, opts.kind, RestEnds::NONE).expect("free subspace");
    let reach = Reachability::new(&p.mechanism, &p.task);
    let Reach::Usable {
        margins, interior, ..
    } = reach.check(&OPTIMUM)
    else {
        panic!("the optimum is usable")
    };
    let rule = opts
        .quad
        .rule(map.duration(), map.segments(), margins, interior)
        .expect("a rule within the cap");
    let maps = NodeMaps::new(&map, &free, &rule);
    let opt = BaseSolver::new(d, &p.mechanism, &p.task, opts);
    let rep = opt.solve_at(OPTIMUM, None).report.expect("a solve");
    let coords = Coordinates {
        n_knots: free.n_knots(),
        final_angle: map.final_angle(),
    };
    let mut y = vec![0.0; free.dim()];
    let mut s = vec![0.0; coords.n_knots + 1];
    coords.to_y(&rep.coords, &mut y, &mut s);
    AtOptimum {
        maps,
        y,
        window: reach.phi_window(&OPTIMUM),
    }
}

fn cost_grad_one<D: Dynamics>(c: &mut Criterion, name: &str, d: &D, p: &ParamsFile) {
    let at = at_optimum(d, p);
    let cost = Cost {
        kernel: d,
        base: OPTIMUM,
        maps: &at.maps,
        window: at.window,
        force_limit: None,
    };
    let mut grad = vec![0.0; at.y.len()];
    let mut g = c.benchmark_group("cost_grad");
    g.bench_function(name, |b| {
        b.iter(|| cost.value_grad(black_box(&at.y), &mut grad))
    });
    g.finish();
}

fn cost_grad(c: &mut Criterion) {
    let p = paper();
    let gen = GeneratedModel::for_mechanism(&p.mechanism);
    let hand = Handwritten::new(p.mechanism);
    let nodes = at_optimum(&gen, &p).maps.len();
    eprintln!("cost_grad: {nodes} quadrature nodes at {OPTIMUM:?}");
    cost_grad_one(c, "generated", &gen, &p);
    cost_grad_one(c, "generic", &GeneratedModel::generic(&p.mechanism), &p);
    cost_grad_one(c, "handwritten", &hand, &p);
}

fn solve_one<D: Dynamics>(c: &mut Criterion, name: &str, d: &D, p: &ParamsFile) {
    let opt = BaseSolver::new(d, &p.mechanism, &p.task, Options::default());
    let mut g = c.benchmark_group("solve");
    g.bench_function(name, |b| b.iter(|| opt.solve_at(black_box(OPTIMUM), None)));
    g.finish();
}

fn solves(c: &mut Criterion) {
    let p = paper();
    let gen = GeneratedModel::for_mechanism(&p.mechanism);
    let hand = Handwritten::new(p.mechanism);
    let r =
        BaseSolver::new(&gen, &p.mechanism, &p.task, Options::default()).solve_at(OPTIMUM, None);
    if let Some(rep) = &r.report {
        eprintln!(
            "solve: {} iterations, {} model passes, J = {:?}, {:?}",
            rep.iterations, rep.evaluations, rep.cost, rep.stop
        );
    }
    solve_one(c, "generated", &gen, &p);
    solve_one(c, "generic", &GeneratedModel::generic(&p.mechanism), &p);
    solve_one(c, "handwritten", &hand, &p);
}

/// The guard on every solve (its J against the dense integral of its
/// motion) against the solve it guards, which includes it: at a base away
/// from S and at the Sec. V optimum, for the paper's door and a closer.
fn guard(c: &mut Criterion) {
    let paper = paper();
    let closer =
        door::params::load(Path::new("params/door-closer.toml")).expect("door-closer.toml");
    let mut g = c.benchmark_group("guard");
    for (name, p, base) in [
        ("free_away", &paper, AWAY),
        ("free_near_s", &paper, OPTIMUM),
        ("closer_away", &closer, AWAY),
    ] {
        let d = GeneratedModel::for_mechanism(&p.mechanism);
        let opt = BaseSolver::new(&d, &p.mechanism, &p.task, Options::default());
        let r = opt.solve_at(base, None);
        let rep = r.report.clone().expect("a solve");
        let check = rep.check.clone().expect("a checked solve");
        eprintln!(
            "guard {name}: {} nodes, regraded {}, gap {:.1e}",
            check.nodes, check.regraded, check.gap
        );
        g.bench_function(format!("solve_{name}"), |b| {
            b.iter(|| opt.solve_at(black_box(base), None))
        });
        g.bench_function(format!("dense_{name}"), |b| {
            b.iter(|| opt.dense_of(black_box(base), &rep))
        });
    }
    g.finish();
}

fn grid(c: &mut Criterion) {
    let p = paper();
    let gen = GeneratedModel::for_mechanism(&p.mechanism);
    let opt = BaseSolver::new(&gen, &p.mechanism, &p.task, Options::default());
    let mut g = c.benchmark_group("grid");
    g.sample_size(10);
    g.measurement_time(Duration::from_secs(5));
    g.bench_function("coarse", |b| {
        b.iter(|| solve_grid(&opt, &COARSE, &GridOptions::default(), None))
    });
    g.finish();
}

fn config() -> Criterion {
    Criterion::default()
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(2))
        .sample_size(30)
}

criterion_group! {
    name = benches;
    config = config();
    targets = kernels, cost_grad, solves, guard, grid
}
criterion_main!(benches);
