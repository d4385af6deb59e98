//! Sweep throughput (issue 14): the paper's coarse grid (441 bases) for 12
//! door scenarios solved by continuation. `sweep/coarse12` is the issue's
//! mass × closer-preload sweep (8 of its 12 scenarios have a closer, whose
//! solves run several starts); `sweep/coarse12_free` varies mass × centre
//! of mass of a free door, to separate the sweep machinery from the
//! closer's multi-start cost. Run with `cargo bench --bench sweep` (about
//! 5 minutes: ten samples of a multi-second run).

use std::time::Duration;

use criterion::{criterion_group, criterion_main, Criterion, SamplingMode};

use door::base::Options;
use door::dynamics::generated::GeneratedModel;
use door::reproduce::COARSE;
use door::sweep::{load_scenarios, scenario_solvers, sweep_grid, Scenario, Vary};

fn sweep_one(c: &mut Criterion, name: &str, varies: &[&str]) {
    let varies: Vec<Vary> = varies.iter().map(|v| Vary::parse(v).unwrap()).collect();
    let (_, loaded) = load_scenarios(None, &[], &varies, false).unwrap();
    let models: Vec<GeneratedModel> = loaded
        .iter()
        .map(|(_, s)| GeneratedModel::for_mechanism(&s.file.mechanism))
        .collect();
    let solvers = scenario_solvers(&models, &loaded, Options::default());
    let scenarios: Vec<Scenario> = loaded.iter().map(|(s, _)| s.clone()).collect();
    let mut g = c.benchmark_group("sweep");
    g.sampling_mode(SamplingMode::Flat);
    g.sample_size(10);
    g.warm_up_time(Duration::from_millis(1));
    g.measurement_time(Duration::from_secs(1));
    g.bench_function(name, |b| {
        b.iter(|| sweep_grid(&solvers, &scenarios, &COARSE, None).unwrap())
    });
    g.finish();
}

fn sweeps(c: &mut Criterion) {
    sweep_one(
        c,
        "coarse12_free",
        &["door.mass=5,15,32.1,45", "door.com=0.2,0.25,0.3"],
    );
    sweep_one(
        c,
        "coarse12",
        &["door.mass=5,15,32.1,45", "door.closer.preload=0,5,10"],
    );
}

criterion_group!(benches, sweeps);
criterion_main!(benches);
