//! `--vary` on `grid` and `optimize`: every scenario of a sweep over params
//! keys, solved by continuation, and with `--robust` the one base for all.

use std::time::Instant;

use anyhow::anyhow;
use serde_json::{json, Value};

use door::base::{BaseResult, BaseSolver};
use door::dynamics::arm::ArmModel;
use door::dynamics::Base;
use door::search::{GridSpec, Watch, LARGE_GRID};
use door::sweep::{
    load_scenarios, nominal_index, optimize_continued, refine_each, refine_robust_from,
    sweep_grid_watched, Robust, RobustKind, Vary,
};

use super::args::{Common, GridArgs, OptimizeArgs, SolveArgs, VaryArgs};
use super::common::{num, parse_sets, runtime, usage, CmdResult, Failure, Setup};
use super::interrupt::{stopped, CtrlC};
use super::outputs::check_output_dir;
use super::progress::{estimate_seconds, human, progress_bar, LONG_RUN_S};
use super::sweep_report::{door_line, Outcome, Sweep};

fn load(c: &Common, v: &VaryArgs, solve: &SolveArgs) -> Result<Sweep, Failure> {
    let varies = v
        .vary
        .iter()
        .map(|t| Vary::parse(t))
        .collect::<Result<Vec<_>, _>>()
        .map_err(|e| usage(anyhow!(e)))?;
    let mut nominal = Setup::new(c)?;
    nominal.apply(solve)?;
    nominal.warn_if_degrees();
    let sets = parse_sets(c)?;
    if let Some(v) = varies.iter().find(|v| sets.iter().any(|s| s.key == v.key)) {
        return Err(usage(anyhow!(
            "--vary {0} and --set {0}: the sweep sets {0} in every scenario; drop the --set",
            v.key
        )));
    }
    let (file, loaded) = load_scenarios(c.params.as_deref(), &sets, &varies, v.vary_scale_inertia)
        .map_err(|e| usage(anyhow!(e)))?;
    let nominal_at = nominal_index(&file, &loaded);
    let mut scenarios = Vec::with_capacity(loaded.len());
    let mut setups = Vec::with_capacity(loaded.len());
    for (s, src) in loaded {
        setups.push(nominal.for_source(src, solve)?);
        scenarios.push(s);
    }
    Ok(Sweep {
        nominal,
        varies,
        scenarios,
        setups,
        nominal_at,
        scale_inertia: v.vary_scale_inertia,
    })
}

fn solvers<'a, D: ArmModel<N>, const N: usize>(
    models: &[&'a D],
    setups: &[Setup],
) -> Vec<BaseSolver<'a, D, N>> {
    models
        .iter()
        .zip(setups)
        .map(|(d, s)| {
            let f = &s.source.file;
            BaseSolver::new(*d, &f.mechanism, &f.task, s.options.clone())
        })
        .collect()
}

/// `grid --vary …`.
pub fn grid(c: &Common, a: &GridArgs, spec: GridSpec, n: usize) -> CmdResult {
    let robust = a
        .robust
        .as_deref()
        .map(RobustKind::parse)
        .transpose()
        .map_err(|e| usage(anyhow!(e)))?;
    if let Some(dir) = &a.plot {
        check_output_dir(dir, "plot")?;
    }
    let sw = load(c, &a.vary, &a.solve)?;
    let count = sw.scenarios.len();
    if robust.is_some() && count < 2 {
        return Err(usage(anyhow!(
            "--robust needs at least 2 scenarios (the --vary options give {count}): over one \
             door the robust base is that door's own best; drop --robust, or vary more values"
        )));
    }
    let total = n.saturating_mul(count);
    door::with_evaluators!(sw.setups.iter().map(|s| &s.evaluator), models => {
        let solvers = solvers(&models, &sw.setups);
        if !a.yes {
            // The probes go round the scenarios: a closer's cost many times a free door's.
            let est = estimate_seconds(&spec, count, solvers[0].reachability(), |k, b| {
                solvers[k % count].solve_at(b, None);
            });
            if total > LARGE_GRID || est > LONG_RUN_S {
                return Err(usage(anyhow!(
                    "this sweep solves {n} points in each of {count} scenarios ({total} solves) and \
                     would take about {} on this machine; use a coarser --step, fewer \
                     --vary values, or pass --yes to run it anyway",
                    human(est)
                )));
            }
        }
        let bar = progress_bar(total as u64);
        let tick = || bar.inc(1);
        let start = Instant::now();
        let ctrl_c = CtrlC::install();
        let watch = Watch { tick: Some(&tick), stop: Some(ctrl_c.flag()) };
        let (grids, interrupted) =
            sweep_grid_watched(&solvers, &sw.scenarios, &spec, watch).map_err(usage)?;
        // A Ctrl-C from here on (the refinements, the figures) ends the run.
        drop(ctrl_c);
        if interrupted {
            bar.abandon();
        }
        bar.finish_and_clear();
        // Once interrupted: the scenarios that finished, as they are.
        let refine = a.refine && !interrupted;
        let bests: Vec<Option<&BaseResult>> =
            grids.iter().map(|g| g.grid.best().filter(|_| refine)).collect();
        let refined = refine_each(&solvers, &bests);
        let rob = robust.filter(|_| !interrupted).map(|k| Robust::new(k, &grids));
        let rob_refined = match (&rob, a.refine) {
            (Some(r), true) => r.best.and_then(|k| {
                let at: Vec<&BaseResult> = grids.iter().map(|g| &g.grid.points[k]).collect();
                refine_robust_from(&solvers, r, &refined, &at, spec.step)
            }),
            _ => None,
        };
        let elapsed = start.elapsed().as_secs_f64();
        let out = Outcome { sw: &sw, grids: &grids, refined: &refined, robust: rob.as_ref(),
                            robust_refined: rob_refined.as_ref(), spec, n, elapsed };
        if let Some(dir) = a.plot.as_ref().filter(|_| !interrupted) {
            out.plot(dir)?;
        }
        if a.json {
            let mut v = out.json(a.points);
            if interrupted {
                v["interrupted"] = json!(true);
                v["scenarios_finished"] = json!(grids.len());
            }
            println!("{v}");
        } else {
            print!("{}", out.text());
        }
        if interrupted {
            return Err(stopped(format!(
                "{} of {count} scenarios finished in {elapsed:.1} s{}; {}",
                grids.len(),
                match a.robust.is_some() {
                    true => " (no robust base: that needs every scenario)",
                    false => "",
                },
                match a.json {
                    true => "the JSON holds them (\"interrupted\": true)",
                    false => "the report above is theirs",
                }
            )));
        }
        out.exit_status()
    })
}

/// `optimize --vary …`: the motion at one base in every scenario, each
/// continued from its parent scenario's.
pub fn optimize(c: &Common, a: &OptimizeArgs, base: Base) -> CmdResult {
    if a.csv.is_some() {
        return Err(usage(anyhow!(
            "--csv writes one motion; with --vary there is one per scenario: drop --csv, or run \
             optimize with --set for the scenario you want"
        )));
    }
    let sw = load(c, &a.vary, &a.solve)?;
    door::with_evaluators!(sw.setups.iter().map(|s| &s.evaluator), models => {
        let solvers = solvers(&models, &sw.setups);
        let start = Instant::now();
        let results = optimize_continued(&solvers, &sw.scenarios, base);
        let elapsed = start.elapsed().as_secs_f64();
        if a.json {
            let mut v = sw.nominal.run_json();
            v["base"] = json!({"x": base[0], "y": base[1]});
            v["vary"] = json!(sw.varies);
            v["scenarios"] = Value::Array(
                sw.scenarios
                    .iter()
                    .zip(&results)
                    .zip(&sw.setups)
                    .map(|((sc, r), s)| {
                        let mut p = r.point_json();
                        p["values"] = sc.values_json();
                        p["evaluator"] = json!(s.evaluator_name());
                        p[door::params::RESOLVED_KEY] = s.options.resolved_table(&s.source);
                        p["phi"] = json!(r.report.as_ref().map(|rep| &rep.phi));
                        p
                    })
                    .collect(),
            );
            v["elapsed_s"] = json!(elapsed);
            println!("{v}");
        } else {
            let s = &sw.nominal;
            println!("base ({}, {}) m", num(base[0]), num(base[1]));
            println!("{}\n{}\n{}", s.describe(), door_line(&sw), s.describe_arm());
            let keys: Vec<String> = sw.varies.iter().map(|v| v.key.clone()).collect();
            println!("sweep over {}: {} scenarios in {elapsed:.3} s", keys.join(", "), results.len());
            for (k, (sc, r)) in sw.scenarios.iter().zip(&results).enumerate() {
                let what = match r.cost.filter(|_| r.status.is_ok()) {
                    Some(j) => format!("J = {j:.6} N^2 m^2 s"),
                    None => format!("{}: {}", r.status.label(), r.status.reason().unwrap_or_default()),
                };
                println!("  [{k}] {}: {what}", sc.label());
            }
        }
        let bad = results.iter().filter(|r| !r.status.is_ok()).count();
        match bad {
            0 => Ok(()),
            _ if results.iter().all(|r| r.status.label() == "unreachable") => Err(usage(anyhow!(
                "--base {}: out of reach in every scenario",
                a.base
            ))),
            _ => Err(runtime(anyhow!(
                "no optimum at this base in {bad} of {} scenarios",
                results.len()
            ))),
        }
    })
}
