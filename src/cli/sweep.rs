//! `--vary` on `grid` and `optimize`: every scenario of a sweep over params
//! keys, solved by continuation, and with `--robust` the one base for all.

use std::path::Path;
use std::time::Instant;

use anyhow::{anyhow, Context};
use serde_json::{json, Value};

use door::base::{BaseResult, BaseSolver, PointStatus};
use door::dynamics::arm::ArmModel;
use door::dynamics::Base;
use door::figures::FigureSet;
use door::search::{GridSpec, GridSummary, Refined, Watch, LARGE_GRID};
use door::sweep::figures::{robust_map, sweep_figure};
use door::sweep::{
    load_scenarios, nominal_index, optimize_continued, refine_each, refine_robust_from,
    sweep_grid_watched, Robust, RobustKind, Scenario, ScenarioGrid, ScenarioJson, SweepJson, Vary,
};

use super::args::{Common, GridArgs, OptimizeArgs, SolveArgs, VaryArgs};
use super::common::{check_output_dir, num, parse_sets, runtime, usage, CmdResult, Failure, Setup};
use super::interrupt::{stopped, CtrlC};
use super::progress::{estimate_seconds, human, progress_bar, LONG_RUN_S};

/// The nominal run, and every scenario with its own run.
struct Sweep {
    nominal: Setup,
    varies: Vec<Vary>,
    scenarios: Vec<Scenario>,
    setups: Vec<Setup>,
    /// The scenario that is the nominal file, if the sweep holds it.
    nominal_at: Option<usize>,
    /// door.inertia follows door.mass (--vary-scale-inertia).
    scale_inertia: bool,
}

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

/// The door line of a sweep: its scenarios' doors, not the base file's.
fn door_line(sw: &Sweep) -> String {
    let lines: std::collections::BTreeSet<String> =
        sw.setups.iter().map(Setup::describe_door).collect();
    if lines.len() == 1 {
        let only = lines.into_iter().next().unwrap_or_default();
        return format!("{only} (every scenario)");
    }
    let n = sw.setups.len();
    let free = sw
        .setups
        .iter()
        .filter(|s| s.source.file.mechanism.door_is_free())
        .count();
    let starts = match sw.nominal.options.starts {
        Some(k) => format!("{k} start(s) per solve"),
        None => format!(
            "1 start per solve for a free door, {} with a closer or friction",
            door::base::AUTO_STARTS_WITH_CLOSER
        ),
    };
    format!(
        "door: per scenario ({free} of {n} free, {} with a closer or friction; each scenario's \
         values below); {}; {starts}",
        n - free,
        sw.nominal.describe_stop()
    )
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

/// Everything a sweep grid found.
struct Outcome<'a> {
    sw: &'a Sweep,
    grids: &'a [ScenarioGrid],
    refined: &'a [Option<Refined>],
    robust: Option<&'a Robust>,
    robust_refined: Option<&'a door::sweep::RobustRefined>,
    spec: GridSpec,
    n: usize,
    elapsed: f64,
}

impl Outcome<'_> {
    fn sweep_line(&self) -> String {
        let keys: Vec<String> = self
            .sw
            .varies
            .iter()
            .map(|v| {
                let vals: Vec<String> = v
                    .values
                    .iter()
                    .map(|x| door::sweep::vary::value_text(&v.key, *x))
                    .collect();
                format!("{} in {{{}}}", v.key, vals.join(", "))
            })
            .collect();
        format!(
            "sweep: {} = {} scenarios{}",
            keys.join(" x "),
            self.sw.scenarios.len(),
            if self.sw.scale_inertia {
                " (door.inertia scaled with door.mass)"
            } else {
                ""
            }
        )
    }

    fn text(&self) -> String {
        let mut t = String::new();
        let s = &self.sw.nominal;
        t += &format!(
            "{}\n{}\n{}\n{}\n",
            s.describe(),
            door_line(self.sw),
            s.describe_arm(),
            self.sweep_line()
        );
        let continued = self.grids.iter().filter(|g| g.continued).count();
        if continued > 0 {
            t += &format!(
                "continued: {continued} of {} scenarios start from their parent scenario's \
                 motions (a door with a closer or friction then runs the parent's, the left \
                 neighbour's, the cubic and 3 structured starts, plus --starts N if given)\n",
                self.grids.len()
            );
        }
        t += &format!(
            "grid x {}:{} y {}:{} step {}: {} points per scenario, {} solves in {:.3} s\n",
            num(self.spec.x.0),
            num(self.spec.x.1),
            num(self.spec.y.0),
            num(self.spec.y.1),
            num(self.spec.step),
            self.n,
            self.n * self.grids.len(),
            self.elapsed
        );
        for (k, (sc, g)) in self.sw.scenarios.iter().zip(self.grids).enumerate() {
            let best = match g.grid.best() {
                Some(b) => format!(
                    "best ({:.4}, {:.4}) m, J* = {:.6}",
                    b.x,
                    b.y,
                    b.cost.unwrap_or(f64::NAN)
                ),
                None => "best: none (no base works)".to_owned(),
            };
            let counts: Vec<String> = PointStatus::LABELS
                .iter()
                .filter(|l| g.grid.count(l) > 0)
                .map(|l| format!("{} {l}", g.grid.count(l)))
                .collect();
            t += &format!("  [{k}] {}: {best} ({})", sc.label(), counts.join(", "));
            if let Some(r) = &self.refined[k] {
                t += &format!("; refined ({:.6}, {:.6}) m, J = {:.6}", r.x, r.y, r.cost);
                if r.on_boundary {
                    t += " (on the boundary of the reachable set)";
                }
            }
            t += "\n";
        }
        if let Some(r) = self.robust {
            t += &self.robust_text(r);
        }
        t
    }

    fn robust_text(&self, r: &Robust) -> String {
        let mut t = String::new();
        let count = self.grids.len();
        t += &format!(
            "robust ({}: {}): {} of {} bases work in all {count} scenarios\n",
            r.kind.name(),
            r.kind.describe(),
            r.works_everywhere(),
            self.n
        );
        let Some(b) = r.best() else {
            let most = r.points.iter().map(|p| p.works).max().unwrap_or(0);
            t += &format!(
                "robust base: none (no base works in every scenario; the most any base works in is {most} of {count})\n"
            );
            return t;
        };
        t += &format!(
            "robust base: ({:.4}, {:.4}) m, score {:.6}\n",
            b.x,
            b.y,
            b.score.unwrap_or(f64::NAN)
        );
        for (k, sc) in self.sw.scenarios.iter().enumerate() {
            let (c, o) = (b.costs[k], r.optima[k]);
            if let (Some(c), Some(o)) = (c, o) {
                t += &format!(
                    "  [{k}] {}: J = {c:.6} against J* = {o:.6} (ratio {:.4})\n",
                    sc.label(),
                    c / o
                );
            }
        }
        if let Some(k) = self.sw.nominal_at {
            if let Some(nb) = self.grids[k].grid.best {
                let p = &r.points[nb];
                match p.score {
                    Some(s) => t += &format!(
                        "nominal optimum ({:.4}, {:.4}) m (scenario [{k}], the params file's own): score {s:.6}\n",
                        p.x, p.y
                    ),
                    None => t += &format!(
                        "nominal optimum ({:.4}, {:.4}) m (scenario [{k}]): not robust, works in {} of {count} scenarios\n",
                        p.x, p.y, p.works
                    ),
                }
            }
        }
        if let Some(rr) = self.robust_refined {
            t += &format!(
                "refined robust base: ({:.6}, {:.6}) m, score {:.6}{} ({} iterations, {} bases solved)\n",
                rr.x,
                rr.y,
                rr.score,
                match r.kind {
                    RobustKind::Regret => " against each scenario's refined J*",
                    _ => "",
                },
                rr.iterations,
                rr.evaluations
            );
        }
        t
    }

    fn json(&self, points: bool) -> Value {
        let summaries: Vec<GridSummary> = self
            .grids
            .iter()
            .map(|g| GridSummary::of(&g.grid))
            .collect();
        let point_lists: Vec<Option<Vec<Value>>> = self
            .grids
            .iter()
            .map(|g| points.then(|| g.grid.points.iter().map(BaseResult::point_json).collect()))
            .collect();
        SweepJson {
            run: self.sw.nominal.run_json(),
            varies: &self.sw.varies,
            spec: self.spec,
            n: self.n,
            scenarios: (0..self.grids.len())
                .map(|k| {
                    let (g, setup) = (&self.grids[k], &self.sw.setups[k]);
                    ScenarioJson {
                        scenario: &self.sw.scenarios[k],
                        origin: &setup.source.origin,
                        evaluator: setup.evaluator_name(),
                        resolved: setup.options.resolved_table(&setup.source),
                        summary: &summaries[k],
                        refined: self.refined[k].as_ref(),
                        singular_location: g.singular_location,
                        continued: g.continued,
                        elapsed_s: g.elapsed_s,
                        points: point_lists[k].as_deref(),
                    }
                })
                .collect(),
            robust: self.robust,
            nominal_at: self.sw.nominal_at,
            robust_refined: self.robust_refined,
            points,
            elapsed_s: self.elapsed,
        }
        .to_json()
    }

    fn plot(&self, dir: &Path) -> Result<(), Failure> {
        let mut set = FigureSet::default();
        let keys: Vec<&str> = self.sw.varies.iter().map(|v| v.key.as_str()).collect();
        if let Some(h) = sweep_figure(
            &format!("Best base and J* against {}", keys.join(" and ")),
            &self.sw.varies,
            &self.sw.scenarios,
            self.grids,
        ) {
            set.histories.push(("sweep".to_owned(), h));
        }
        if let Some(r) = self.robust {
            let s = self.grids.first().and_then(|g| g.singular_location);
            let title = format!(
                "Robust placement ({}) over {} scenarios",
                r.kind.name(),
                self.grids.len()
            );
            if let Some(m) = robust_map(
                &title,
                r,
                self.grids,
                s,
                Some(self.sw.nominal.figure_door()),
            ) {
                set.maps.push(("robust_map".to_owned(), m));
            }
        }
        if set.maps.is_empty() && set.histories.is_empty() {
            eprintln!("note: nothing to draw (the sweep figure needs one or two varied keys and a best base)");
            return Ok(());
        }
        let files = door::figures::draw_all(&set, dir)
            .context("drawing the sweep figures")
            .map_err(runtime)?;
        for f in files {
            eprintln!("wrote {}", f.display());
        }
        Ok(())
    }

    /// 0 when every scenario has a best base (with --robust: when there is
    /// a robust base); 1 otherwise.
    fn exit_status(&self) -> CmdResult {
        if let Some(r) = self.robust {
            return match r.best {
                Some(_) => Ok(()),
                None => Err(runtime(anyhow!(
                    "no base of the grid works in every scenario, so none is robust"
                ))),
            };
        }
        let missing: Vec<String> = self
            .sw
            .scenarios
            .iter()
            .zip(self.grids)
            .filter(|(_, g)| g.grid.best.is_none())
            .map(|(s, _)| s.label())
            .collect();
        match missing.is_empty() {
            true => Ok(()),
            false => Err(runtime(anyhow!(
                "no base works in {} of {} scenarios: {}",
                missing.len(),
                self.grids.len(),
                missing.join("; ")
            ))),
        }
    }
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
