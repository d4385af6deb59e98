//! `door-opt grid`: the base-location grid search (Sec. IV-B), optionally
//! refined continuously from its best point.

use std::io::IsTerminal;
use std::time::Instant;

use anyhow::anyhow;
use indicatif::{ProgressBar, ProgressStyle};
use serde_json::json;

use door::base::BaseSolver;
use door::dynamics::{Dynamics, Kernel};
use door::search::{refine, solve_grid, GridOptions, GridSpec, RefineOptions};

use super::args::{parse_range, Common, GridArgs};
use super::common::{check_fmax, runtime, usage, CmdResult, Setup};

/// Grids estimated to run longer than this need `--yes`.
const LONG_RUN_S: f64 = 600.0;

pub fn run(c: &Common, a: &GridArgs) -> CmdResult {
    let x = parse_range(&a.x, "x").map_err(|e| usage(anyhow!(e)))?;
    let y = parse_range(&a.y, "y").map_err(|e| usage(anyhow!(e)))?;
    let fmax = check_fmax(a.fmax)?;
    let spec = GridSpec { x, y, step: a.step };
    let n = spec.count().map_err(usage)?;
    let mut setup = Setup::new(c)?;
    setup.options.fmax = fmax;
    let file = &setup.source.file;
    door::with_evaluator!(&setup.evaluator, d => {
        let opt = BaseSolver::new(d, &file.mechanism, &file.task, setup.options);
        let points = spec.points().map_err(usage)?;
        if !a.yes {
            let est = estimate_seconds(&opt, &points);
            if est > LONG_RUN_S {
                return Err(usage(anyhow!(
                    "this grid has {n} points and would take about {} on this machine; \
                     use a coarser --step or a smaller region, or pass --yes to run it anyway",
                    human(est)
                )));
            }
        }
        let bar = progress_bar(n as u64);
        let tick = || bar.inc(1);
        let start = Instant::now();
        let g = solve_grid(&opt, &spec, &GridOptions::default(), Some(&tick)).map_err(usage)?;
        bar.finish_and_clear();
        let refined = match (a.refine, g.best()) {
            (true, Some(b)) => refine(&opt, b, &RefineOptions::default()).ok(),
            _ => None,
        };
        let elapsed = start.elapsed().as_secs_f64();
        let best = g.best();
        if a.json {
            let pts: Vec<_> = g
                .points
                .iter()
                .map(|p| {
                    json!({"x": p.x, "y": p.y, "cost": p.cost, "status": p.status.label(),
                           "reason": p.status.reason()})
                })
                .collect();
            let v = json!({
                "best": best.map(|b| json!({"x": b.x, "y": b.y, "cost": b.cost})),
                "refined": refined.as_ref().map(|r| json!({
                    "x": r.x, "y": r.y, "cost": r.cost, "iterations": r.iterations,
                    "stop": r.stop, "grad_norm": r.grad_norm})),
                "points": pts,
                "params": setup.source.origin,
                "evaluator": d.name(),
                "fmax": fmax,
                "min_fmax": opt.min_fmax(),
                "elapsed_s": elapsed,
            });
            println!("{v}");
        } else {
            let count = |label: &str| g.points.iter().filter(|p| p.status.label() == label).count();
            println!("{}", setup.describe());
            if let Some(f) = fmax {
                println!(
                    "force limit: |F| <= F_max = {f} N (the smallest feasible F_max for these \
                     splines is {:.4} N)",
                    opt.min_fmax().unwrap_or(f64::NAN)
                );
            }
            println!(
                "grid x {}:{} y {}:{} step {}: {n} points ({} ok, {} unreachable, {} singular, {} infeasible, {} failed) in {elapsed:.3} s",
                x.0, x.1, y.0, y.1, a.step,
                count("ok"), count("unreachable"), count("singular"), count("infeasible"),
                count("failed")
            );
            match best {
                Some(b) => println!(
                    "best grid point: ({:.4}, {:.4}) m, J = {:.6} N^2 m^2 s",
                    b.x, b.y, b.cost.unwrap_or(f64::NAN)
                ),
                None => println!("best grid point: none (no point could be solved)"),
            }
            if let Some(r) = &refined {
                println!(
                    "refined optimum: ({:.7}, {:.7}) m, J = {:.6} N^2 m^2 s ({} iterations, stop: {:?})",
                    r.x, r.y, r.cost, r.iterations, r.stop
                );
            } else if a.refine {
                println!("refined optimum: none");
            }
        }
        if let Some(p) = g.points.iter().find(|p| p.status.label() == "infeasible") {
            if best.is_none() {
                return Err(runtime(anyhow!("infeasible at every usable base: {}", p.status)));
            }
        }
        if g.points.iter().all(|p| p.status.label() == "unreachable") {
            return Err(usage(anyhow!(
                "no base location in x {}:{} y {}:{} can reach the knob's whole path",
                x.0, x.1, y.0, y.1
            )));
        }
        if best.is_none() {
            return Err(runtime(anyhow!(
                "no grid point could be solved: every point is unreachable, singular or failed"
            )));
        }
        Ok(())
    })
}

fn progress_bar(n: u64) -> ProgressBar {
    if !std::io::stderr().is_terminal() {
        return ProgressBar::hidden();
    }
    let bar = ProgressBar::new(n);
    if let Ok(style) = ProgressStyle::with_template("{bar:40} {pos}/{len} base points, eta {eta}") {
        bar.set_style(style);
    }
    bar
}

/// Seconds the whole grid would take, from a few timed solves.
fn estimate_seconds<D: Dynamics>(opt: &BaseSolver<'_, D>, points: &[[f64; 2]]) -> f64 {
    if points.len() <= 2000 {
        return 0.0;
    }
    let probes = 8;
    let start = Instant::now();
    for k in 0..probes {
        opt.solve_at(points[k * (points.len() - 1) / (probes - 1)], None);
    }
    let per = start.elapsed().as_secs_f64() / probes as f64;
    per * points.len() as f64 / rayon::current_num_threads() as f64
}

fn human(s: f64) -> String {
    if s > 3600.0 {
        format!("{:.1} hours", s / 3600.0)
    } else {
        format!("{:.0} minutes", s / 60.0)
    }
}
