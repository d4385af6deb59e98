//! The grid's run-time estimate: against the exact sum of an injected cost
//! field (deterministic), growing with the grid's size, and, through the
//! real binary, against a grid that is actually run.

use door::dynamics::reach::{Reach, Reachability};
use door::dynamics::Base;
use door::search::estimate::{estimate, reach_stratum, Probing};
use door::search::GridSpec;

use crate::support::{door_opt, door_opt_json, paper, stderr};

/// A synthetic solve time with the shape the real one has: an unreachable
/// base nearly free, a singular one cheap, a usable one dearer the nearer
/// its knob comes to the reach limits (a thin, expensive band), and three
/// times dearer on one side (as a closer's part of a sweep is).
fn seconds_at(reach: &Reachability, b: Base) -> f64 {
    let side = if b[0] > -0.5 { 3.0 } else { 1.0 };
    match reach.check(&b) {
        Reach::Unreachable { .. } => 1e-6,
        Reach::Singular { .. } => 1e-5,
        Reach::Usable { min_margin, .. } => side * 1e-4 * (1.0 + 0.3 / (min_margin + 3e-3)),
    }
}

/// The exact seconds of every point of `spec` on `threads` threads.
fn exact(reach: &Reachability, spec: &GridSpec, threads: usize) -> f64 {
    let (nx, ny) = spec.shape().unwrap();
    let mut sum = 0.0;
    for j in 0..ny {
        for i in 0..nx {
            sum += seconds_at(reach, spec.point(i, j));
        }
    }
    sum / threads as f64
}

fn square(step: f64) -> GridSpec {
    GridSpec {
        x: (-1.0, 0.0),
        y: (-1.0, 0.0),
        step,
    }
}

#[test]
fn the_estimate_is_near_the_exact_sum_and_grows_with_the_grid() {
    let p = paper();
    let reach = Reachability::new(&p.mechanism, &p.task);
    let threads = 2;
    // A budget of 0.5 model-seconds: some hundreds of probes, far fewer
    // than the census, so the allocation matters.
    let probing = Probing {
        budget_s: 0.5,
        ..Probing::default()
    };
    let steps = [
        0.02, 0.015, 0.01, 0.007, 0.005, 0.0035, 0.0025, 0.002, 0.0015, 0.001,
    ];
    let mut last = 0.0;
    for step in steps {
        let spec = square(step);
        let e = estimate(
            &spec,
            1,
            threads,
            probing,
            |b| reach_stratum(&reach, b),
            |_, b| seconds_at(&reach, b),
        )
        .unwrap();
        let want = exact(&reach, &spec, threads);
        let ratio = e.seconds / want;
        assert!(
            (0.8..1.25).contains(&ratio),
            "step {step}: estimated {:.3} s, exactly {want:.3} s ({} probes)",
            e.seconds,
            e.probes
        );
        assert!(e.probes < 1024 && e.probe_seconds < 1.0, "{e:?}");
        assert!(
            e.seconds > last,
            "step {step}: {:.3} s, not more than the coarser grid's {last:.3} s",
            e.seconds
        );
        last = e.seconds;
    }
}

#[test]
fn a_sweep_is_estimated_over_its_scenarios_and_a_small_grid_settles_at_once() {
    let p = paper();
    let reach = Reachability::new(&p.mechanism, &p.task);
    let spec = square(0.005);
    // Three scenarios, the last ten times dearer: probe k is scenario k % 3.
    let cost = |k: usize, b: Base| seconds_at(&reach, b) * [1.0, 1.0, 10.0][k % 3];
    let e = estimate(
        &spec,
        3,
        1,
        Probing::default(),
        |b| reach_stratum(&reach, b),
        cost,
    )
    .unwrap();
    let want = exact(&reach, &spec, 1) * 12.0;
    let ratio = e.seconds / want;
    assert!((0.7..1.4).contains(&ratio), "{e:?} against {want}");
    // Far below a 10-minute limit: a few probes decide it.
    let settled = Probing {
        settle_s: Some(60.0),
        ..Probing::default()
    };
    let e = estimate(
        &square(0.02),
        1,
        2,
        settled,
        |b| reach_stratum(&reach, b),
        |_, b| seconds_at(&reach, b),
    )
    .unwrap();
    assert!(e.probes <= 10 && e.seconds < 60.0, "{e:?}");
}

/// The seconds in "would take about N minutes|hours|seconds".
fn estimated_seconds(message: &str) -> f64 {
    let rest = message
        .split("would take about ")
        .nth(1)
        .unwrap_or_else(|| panic!("no estimate in {message}"));
    let mut words = rest.split_whitespace();
    let n: f64 = words.next().unwrap().parse().unwrap();
    match words.next().unwrap() {
        w if w.starts_with("hour") => n * 3600.0,
        w if w.starts_with("minute") => n * 60.0,
        _ => n,
    }
}

/// The paper's [−1, 0]² at 1 mm (10⁶ points, refused without --yes with
/// its estimate) against the same region at 2 cm, run: the estimate is the
/// run's time per point times the points, within a factor of 3 (the time
/// per point differs by up to 2x between grids of one region: a grid whose
/// points fall nearer the reach limits costs more). Eight probes on a
/// diagonal said 41 s where this says about 10 minutes.
#[test]
fn the_cli_estimate_agrees_with_a_run_of_the_same_region() {
    let small = door_opt_json(&["grid", "--x=-1:0", "--y=-1:0", "--step", "0.02", "--json"]);
    let per_point = small["elapsed_s"].as_f64().unwrap() / 2601.0;
    let o = door_opt(&["grid", "--x=-1:0", "--y=-1:0", "--step", "0.001"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    let est = estimated_seconds(&stderr(&o));
    let want = per_point * 1_002_001.0;
    assert!(
        est > want / 3.0 && est < want * 3.0,
        "estimated {est} s for 10^6 points; the 2601-point run takes {:.3} ms a point, \
         which makes {want:.0} s",
        per_point * 1e3
    );
}
