//! `door-opt optimize`: the optimal door motion at one base location.

use anyhow::{anyhow, Context};
use serde_json::json;

use door::base::history::{history, history_limited, peaks, to_csv};
use door::base::{BaseSolver, PointStatus};
use door::dynamics::Kernel;

use super::args::{parse_point, Common, OptimizeArgs};
use super::common::{check_fmax, runtime, usage, CmdResult, Setup};

pub fn run(c: &Common, a: &OptimizeArgs) -> CmdResult {
    let base = parse_point(&a.base, "base").map_err(|e| usage(anyhow!(e)))?;
    let fmax = check_fmax(a.fmax)?;
    if a.samples < 2 {
        return Err(usage(anyhow!("--samples {}: need at least 2", a.samples)));
    }
    let mut setup = Setup::new(c)?;
    setup.options.fmax = fmax;
    let file = &setup.source.file;
    door::with_evaluator!(&setup.evaluator, d => {
        let opt = BaseSolver::new(d, &file.mechanism, &file.task, setup.options);
        let r = opt.solve_at(base, None);
        let report = r.report.as_ref();
        // With a limit the histories show the limited τ and F the cost used.
        let hist = report.map(|rep| {
            let traj = opt.trajectory(&rep.phi);
            let t = file.task.duration;
            match fmax {
                Some(f) => history_limited(d, &traj, base, t, a.samples, f),
                None => history(d, &traj, base, t, a.samples),
            }
        });
        let pk = hist.as_deref().map(peaks);
        if let (Some(path), Some(h)) = (&a.csv, &hist) {
            door::io::write_atomic(path, to_csv(h).as_bytes())
                .with_context(|| format!("writing {}", path.display()))
                .map_err(runtime)?;
        }
        if a.json {
            let v = json!({
                "base": {"x": base[0], "y": base[1]},
                "params": setup.source.origin,
                "evaluator": d.name(),
                "status": r.status.label(),
                "reason": r.status.reason(),
                "fmax": fmax,
                "min_fmax": opt.min_fmax(),
                "cost": r.cost,
                "phi": report.map(|rep| &rep.phi),
                "iterations": report.map(|rep| rep.iterations),
                "cost_evals": report.map(|rep| rep.cost_evals),
                "grad_evals": report.map(|rep| rep.grad_evals),
                "stop": report.map(|rep| &rep.stop),
                "peak_force": pk.and_then(|p| p.force).map(|f| f.0),
                "peak_torque": pk.and_then(|p| p.torque).map(|f| f.0),
                "csv": a.csv.as_ref().map(|p| p.display().to_string()),
            });
            println!("{v}");
        } else {
            println!("base ({}, {}) m", base[0], base[1]);
            println!("{}", setup.describe());
            if let Some(f) = fmax {
                println!(
                    "force limit: |F| <= F_max = {f} N (the smallest feasible F_max for these \
                     splines is {:.4} N)",
                    opt.min_fmax().unwrap_or(f64::NAN)
                );
            }
            println!("status: {}", r.status);
            if let Some(cost) = r.cost {
                println!("cost J = {cost:.6} N^2 m^2 s");
            }
            if let Some(rep) = report {
                let phi: Vec<String> = rep.phi.iter().map(|v| format!("{v:.6}")).collect();
                println!("Phi = [{}]", phi.join(", "));
                println!(
                    "iterations: {} (cost evaluations {}, gradient evaluations {}); stop: {}",
                    rep.iterations,
                    rep.cost_evals,
                    rep.grad_evals,
                    serde_json::to_value(&rep.stop).map(|v| v.to_string()).unwrap_or_default()
                );
            }
            if let Some(p) = pk {
                if let Some((f, t)) = p.force {
                    println!("peak |F| = {f:.4} N at t = {t:.3} s");
                }
                if let Some((m, t)) = p.torque {
                    println!("peak |tau| = {m:.4} N m at t = {t:.3} s");
                }
            }
            if let Some(path) = &a.csv {
                println!("time histories written to {}", path.display());
            }
        }
        match &r.status {
            // A base out of reach is bad input, not a failed run.
            PointStatus::Unreachable { .. } => {
                return Err(usage(anyhow!("--base {}: {}", a.base, r.status)));
            }
            PointStatus::Singular { .. } => {}
            s if r.cost.is_none() => return Err(runtime(anyhow!("no solution at this base: {s}"))),
            _ => {}
        }
        Ok(())
    })
}
