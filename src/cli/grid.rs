//! `door-opt grid`: the base-location grid search (Sec. IV-B), optionally
//! refined continuously from its best point.
//!
//! The grid is counted before anything is allocated, refused when it is
//! very large or slow unless `--yes`, and solved in chunks of rows whose
//! points are printed (JSON) or counted (text) as they come, so memory
//! stays bounded whatever the grid's size.

use std::io::Write;
use std::time::Instant;

use anyhow::anyhow;

use door::base::{merge_json as merge, BaseSolver, PointStatus};
use door::search::{
    grid_json, refine, solve_rows_watched, GridError, GridOptions, GridResult, GridSpec,
    GridSummary, RefineOptions, Watch, LARGE_GRID,
};

use super::args::{parse_number, parse_range, Common, GridArgs};
use super::common::{num, runtime, usage, CmdResult, Failure, Setup};
use super::interrupt::{stopped, CtrlC};
use super::outputs::check_output_dir;
use super::progress::{estimate_seconds, human, progress_bar, LONG_RUN_S};

pub fn run(c: &Common, a: &GridArgs) -> CmdResult {
    let x = parse_range(&a.x, "x").map_err(|e| usage(anyhow!(e)))?;
    let y = parse_range(&a.y, "y").map_err(|e| usage(anyhow!(e)))?;
    let step = parse_number(&a.step, "step").map_err(|e| usage(anyhow!(e)))?;
    let spec = GridSpec { x, y, step };
    let n = spec.count().map_err(usage)?;
    if !a.vary.vary.is_empty() {
        return super::sweep::grid(c, a, spec, n);
    }
    let needs_vary = [
        (a.robust.is_some(), "--robust"),
        (a.points, "--points"),
        (a.vary.vary_scale_inertia, "--vary-scale-inertia"),
    ];
    if let Some((_, flag)) = needs_vary.iter().find(|(on, _)| *on) {
        return Err(usage(anyhow!(
            "{flag} needs --vary KEY=VALUES (a sweep over a params key), e.g. --vary door.mass=15,32.1,45"
        )));
    }
    if let Some(dir) = &a.plot {
        check_output_dir(dir, "plot")?;
    }
    let mut setup = Setup::new(c)?;
    setup.apply(&a.solve)?;
    setup.warn_if_degrees();
    let fmax = setup.options.fmax;
    let file = &setup.source.file;
    door::with_evaluator!(&setup.evaluator, d => {
        let opt = BaseSolver::new(d, &file.mechanism, &file.task, setup.options.clone());
        if !a.yes {
            let est = estimate_seconds(&spec, 1, opt.reachability(), |_, b| {
                opt.solve_at(b, None);
            });
            if est > LONG_RUN_S || n > LARGE_GRID {
                let size = if n > LARGE_GRID {
                    format!(", more than the {LARGE_GRID} allowed without --yes,")
                } else {
                    String::new()
                };
                return Err(usage(anyhow!(
                    "this grid has {n} points{size} and would take about {} on this machine; \
                     use a coarser --step or a smaller region, or pass --yes to run it anyway",
                    human(est)
                )));
            }
        }
        let bar = progress_bar(n as u64);
        let tick = || bar.inc(1);
        let start = Instant::now();
        let mut summary = GridSummary::default();
        // The best point itself, to refine from (the summary keeps its place).
        let mut best = None;
        let (nx, ny) = spec.shape().map_err(usage)?;
        let stdout = std::io::stdout();
        let mut out = std::io::BufWriter::new(stdout.lock());
        let mut first = true;
        let mut kept = Vec::new();
        let mut rows_done = 0;
        if a.json {
            let _ = write!(out, "{{\"points\":[");
        }
        let ctrl_c = CtrlC::install();
        let watch = Watch { tick: Some(&tick), stop: Some(ctrl_c.flag()) };
        let solved = solve_rows_watched(&opt, &spec, 0..ny, &GridOptions::default(), watch, |j, row| {
            for (i, p) in row.iter().enumerate() {
                if summary.add(j * nx + i, p) {
                    best = Some(p.clone());
                }
                if a.plot.is_some() {
                    kept.push(p.clone());
                }
                if a.json {
                    let sep = if first { "" } else { "," };
                    first = false;
                    let _ = write!(out, "{sep}{}", p.point_json());
                }
            }
            rows_done += 1;
            // Each row reaches a pipe as it finishes.
            let _ = out.flush();
        });
        // A Ctrl-C from here on (the refinement, the figures) ends the run.
        drop(ctrl_c);
        let interrupted = match solved {
            Ok(()) => false,
            Err(GridError::Interrupted) => true,
            Err(e) => return Err(usage(e)),
        };
        if interrupted {
            bar.abandon();
        }
        bar.finish_and_clear();
        let plot = a.plot.as_ref().filter(|_| !interrupted);
        if let Some(dir) = plot {
            let g = GridResult { spec, points: std::mem::take(&mut kept), best: summary.best.map(|b| b.index) };
            plot_grid(&g, opt.reachability().singular_location(), &setup, dir)?;
        }
        let refined = match (a.refine && !interrupted, &best) {
            (true, Some(b)) => refine(&opt, b, &RefineOptions::default()).ok(),
            _ => None,
        };
        let elapsed = start.elapsed().as_secs_f64();
        if a.json {
            let mut v = setup.run_json();
            merge(&mut v, grid_json(&summary, refined.as_ref(), &spec, opt.min_fmax(), elapsed));
            if interrupted {
                v["interrupted"] = serde_json::json!(true);
                v["rows_finished"] = serde_json::json!(rows_done);
            }
            // The points came first; the rest of the object follows.
            let rest = v.to_string();
            let _ = write!(out, "],{}", &rest[1..]);
            let _ = writeln!(out);
        } else {
            let _ = writeln!(out, "{}", setup.describe());
            let _ = writeln!(out, "{}", setup.describe_door());
            let _ = writeln!(out, "{}", setup.describe_arm());
            if let Some(f) = fmax {
                let _ = writeln!(out, "{}", super::common::force_limit_text(f, opt.min_fmax()));
            }
            let listed: Vec<String> = PointStatus::LABELS
                .iter()
                .map(|l| format!("{} {l}", summary.count(l)))
                .collect();
            let points = match interrupted {
                true => format!("{} of {n} points, interrupted", summary.total()),
                false => format!("{n} points"),
            };
            let _ = writeln!(
                out,
                "grid x {}:{} y {}:{} step {}: {points} ({}) in {elapsed:.3} s",
                num(x.0), num(x.1), num(y.0), num(y.1), num(step), listed.join(", ")
            );
            if let Some((s, b)) = summary.least_torque {
                let what = if s < 1.0 {
                    format!("{:.1} % of the torque limits to spare", 100.0 * (1.0 - s))
                } else {
                    format!("needs {s:.4}x the torque limits")
                };
                let _ = writeln!(
                    out,
                    "least torque: s = {s:.4} at ({:.4}, {:.4}) m ({what}; s < 1 where the arm can open the door)",
                    b[0], b[1]
                );
            }
            match &summary.best {
                Some(b) => {
                    let _ = writeln!(
                        out,
                        "best grid point: ({:.4}, {:.4}) m, J = {:.6} N^2 m^2 s",
                        b.x, b.y, b.cost
                    );
                }
                None => {
                    let _ = writeln!(out, "best grid point: none ({})", no_best_reason(&summary));
                }
            }
            if let Some((c, b)) = summary.lowest_rest {
                let _ = writeln!(
                    out,
                    "lowest rest-enforced cost at a singular point: J = {c:.6} N^2 m^2 s at \
                     ({:.4}, {:.4}) m (never a candidate optimum)",
                    b[0], b[1]
                );
            }
            if let Some(r) = &refined {
                let what = if r.on_boundary { "refined point" } else { "refined optimum" };
                let _ = writeln!(
                    out,
                    "{what}: ({:.7}, {:.7}) m, J = {:.6} N^2 m^2 s ({} iterations, stop: {})",
                    r.x, r.y, r.cost, r.iterations, r.stop
                );
                if let Some(why) = &r.boundary {
                    let _ = writeln!(out, "  on the boundary: {why}");
                }
            } else if a.refine {
                let _ = writeln!(out, "refined optimum: none");
            }
        }
        let _ = out.flush();
        drop(out);
        if interrupted {
            return Err(stopped(format!(
                "{rows_done} of {ny} rows ({} of {n} points) finished in {elapsed:.1} s; {}",
                summary.total(),
                match a.json {
                    true => "the JSON holds them (\"interrupted\": true)",
                    false => "the report above is theirs",
                }
            )));
        }
        exit_status(&summary, &spec)
    })
}

/// One grid rule for the exit code: 0 when the grid has a best point; 2
/// when no point can reach the knob (the region is bad input); 1 otherwise.
fn exit_status(summary: &GridSummary, spec: &GridSpec) -> CmdResult {
    if summary.best.is_some() {
        return Ok(());
    }
    if summary.count("unreachable") == summary.total() {
        return Err(usage(anyhow!(
            "no base location of the grid x {}:{} y {}:{} at step {} can reach the knob's whole \
             path",
            num(spec.x.0),
            num(spec.x.1),
            num(spec.y.0),
            num(spec.y.1),
            num(spec.step)
        )));
    }
    if summary.count("infeasible") > 0 {
        let least = match summary.least_torque {
            Some((s, b)) if s >= 1.0 => format!(
                "; the least torque any base needs is {s:.4}x the torque limits, at ({}, {})",
                num(b[0]),
                num(b[1])
            ),
            _ => String::new(),
        };
        return Err(runtime(anyhow!(
            "infeasible at every usable base: no motion of these splines meets the limits{least}"
        )));
    }
    Err(runtime(anyhow!(
        "no grid point could be solved: every point is unreachable, singular, unresolved or failed"
    )))
}

/// Why a grid has no best point, from its counts: "none of the 121 solved
/// bases is feasible" where every reachable base was solved against the
/// limits, else the statuses there are.
fn no_best_reason(summary: &GridSummary) -> String {
    let (total, infeasible) = (summary.total(), summary.count("infeasible"));
    let others: Vec<String> = PointStatus::LABELS
        .iter()
        .filter(|l| **l != "infeasible" && summary.count(l) > 0)
        .map(|l| format!("{} {l}", summary.count(l)))
        .collect();
    if infeasible > 0 {
        let rest = match others.is_empty() {
            true => String::new(),
            false => format!("; the other bases: {}", others.join(", ")),
        };
        format!(
            "none of the {infeasible} solved bases is feasible: no motion meets the limits{rest}"
        )
    } else if summary.count("unreachable") == total {
        "no base of the grid can reach the knob's whole path".to_owned()
    } else {
        format!("no base is ok: {}", others.join(", "))
    }
}

/// `grid --plot DIR`: every map of the run (J; s with torque limits; the
/// clearance with a body), as `reproduce` draws its own.
fn plot_grid(
    g: &GridResult,
    s: Option<door::dynamics::Base>,
    setup: &Setup,
    dir: &std::path::Path,
) -> Result<(), Failure> {
    let what = setup.source.origin.clone();
    let maps = door::reproduce::figure_data::grid_maps(g, s, setup.figure_door(), &what);
    if maps.is_empty() {
        eprintln!("note: nothing to draw (no base of the grid is ok)");
        return Ok(());
    }
    let set = door::figures::FigureSet {
        maps,
        ..Default::default()
    };
    let files = door::figures::draw_all(&set, dir)
        .map_err(|e| runtime(anyhow!("drawing the grid's maps: {e}")))?;
    for f in files {
        eprintln!("wrote {}", f.display());
    }
    Ok(())
}
