//! `door-opt optimize`: the optimal door motion at one base location.

use anyhow::{anyhow, Context};
use serde_json::json;

use door::base::history::to_csv;
use door::base::{merge_json as merge, BaseSolver, PointStatus, SolvedMotion};

use super::args::{parse_point, Common, OptimizeArgs};
use super::common::{num, phi_text, runtime, usage, CmdResult, Setup};
use super::outputs::check_csv;

/// `writeln!` into a String, whose write cannot fail.
macro_rules! say {
    ($out:expr, $($t:tt)*) => {{
        use std::fmt::Write as _;
        let _ = writeln!($out, $($t)*);
    }};
}

/// Samples a CSV may have without --yes (about 15 MB).
pub const MAX_SAMPLES: usize = 100_001;

pub fn run(c: &Common, a: &OptimizeArgs) -> CmdResult {
    let base = parse_point(&a.base, "base").map_err(|e| usage(anyhow!(e)))?;
    if !a.vary.vary.is_empty() {
        return super::sweep::optimize(c, a, base);
    }
    if a.vary.vary_scale_inertia {
        return Err(usage(anyhow!(
            "--vary-scale-inertia needs --vary door.mass=…"
        )));
    }
    if a.samples < 2 {
        return Err(usage(anyhow!("--samples {}: need at least 2", a.samples)));
    }
    if a.samples > MAX_SAMPLES && !a.yes {
        return Err(usage(anyhow!(
            "--samples {}: more than {MAX_SAMPLES} would write a CSV of about {} MB; \
             pass --yes to write it anyway",
            a.samples,
            a.samples * 150 / 1_000_000
        )));
    }
    let csv_to_stdout = check_csv(a.csv.as_deref(), a.json)?;
    let mut setup = Setup::new(c)?;
    setup.apply(&a.solve)?;
    setup.warn_if_degrees();
    let fmax = setup.options.fmax;
    let file = &setup.source.file;
    door::with_evaluator!(&setup.evaluator, d => {
        let opt = BaseSolver::new(d, &file.mechanism, &file.task, setup.options.clone());
        let r = opt.solve_at(base, None);
        let motion = SolvedMotion::of(&opt, &r, a.samples);
        let csv = match (&a.csv, &motion) {
            (Some(path), Ok(m)) => {
                door::io::write_atomic(path, to_csv(&m.history).as_bytes())
                    .with_context(|| format!("writing {}", path.display()))
                    .map_err(runtime)?;
                Some(path.display().to_string())
            }
            _ => None,
        };
        let no_motion = motion.as_ref().err().cloned();
        let m = motion.ok();
        let report = r.report.as_ref();
        let rest_cost = r.rest_cost();
        let pk = m.as_ref().map(|m| m.peaks.clone());
        if a.json {
            let mut v = setup.run_json();
            merge(&mut v, r.optimize_json(opt.min_fmax(), pk.as_ref()));
            let fields = json!({
                "csv": csv,
                "csv_note": a.csv.as_ref().and(no_motion.as_ref()),
            });
            merge(&mut v, fields);
            println!("{v}");
        } else {
            let mut out = String::new();
            say!(out, "base ({}, {}) m", num(base[0]), num(base[1]));
            say!(out, "{}", setup.describe());
            say!(out, "{}", setup.describe_door());
            say!(out, "{}", setup.describe_arm());
            if let Some(f) = fmax {
                say!(out, "{}", super::common::force_limit_text(f, opt.min_fmax()));
            }
            for l in r.limits.iter().filter(|l| l.name != "torque") {
                say!(out, "{}", limit_text(l));
            }
            if let Some(iv) = &r.heading {
                if iv.any() {
                    say!(out, "base heading: any keeps theta1 in range");
                } else {
                    say!(out,
                        "base heading: theta1 stays in range for headings in [{:.4}, {:.4}] rad (+ 2 pi k); using {:.4} rad",
                        iv.lo,
                        iv.hi,
                        r.heading_used.unwrap_or(f64::NAN)
                    );
                }
            }
            if let Some(t) = &r.torque {
                say!(out, "torque: {}", torque_text(t));
            }
            say!(out, "status: {}", r.status);
            if let Some(c) = &r.clearance {
                let when = c.t.map_or(String::new(), |t| format!(" (t = {t:.4} s)"));
                say!(out, "clearance ({} elbow): {}{when}", r.elbow.name(), c.describe());
            }
            if let Some(cost) = r.cost {
                say!(out, "cost J = {cost:.6} N^2 m^2 s");
            }
            if let Some(rc) = rest_cost {
                say!(out,
                    "rest-enforced cost J = {rc:.6} N^2 m^2 s (phi'' = phi''' = 0 at the singular \
                     end(s): the only motion there without an impulse; never a candidate optimum)"
                );
            }
            if let Some(rep) = report {
                say!(out, "Phi = {}", phi_text(&rep.phi, file.task.segments, setup.spline_name()));
                say!(out,
                    "iterations: {} (cost and gradient evaluations {}); stop: {}",
                    rep.iterations, rep.cost_evals, rep.stop
                );
                if let Some(s) = &rep.starts {
                    say!(out, "starts: {}", starts_text(s));
                }
                if let Some(c) = &rep.check {
                    let graded = match c.regraded {
                        0 => String::new(),
                        k => format!(", after grading the quadrature {k}x where it peaks"),
                    };
                    say!(out,
                        "checked: the dense integral of this motion's tau^2 is {:.6} N^2 m^2 s, \
                         {:.1e} from J ({} nodes{graded})",
                        c.dense, c.gap, c.nodes
                    );
                }
            }
            if let Some(p) = pk {
                if let Some((f, t)) = p.force {
                    say!(out, "peak ||F|| = {f:.4} N at t = {t:.4} s");
                }
                for (k, j) in p.joints.iter().enumerate() {
                    if let Some((v, t)) = j {
                        say!(out, "peak |tau{}| = {v:.4} N m at t = {t:.4} s", k + 1);
                    }
                }
            }
            match (&a.csv, &csv, &no_motion) {
                (Some(_), Some(_), _) if csv_to_stdout => say!(out, "time histories written to stdout"),
                (Some(_), Some(path), _) => say!(out, "time histories written to {path}"),
                (Some(path), None, Some(why)) => {
                    say!(out, "no time histories written to {}: {why}", path.display())
                }
                _ => {}
            }
            if csv_to_stdout {
                eprint!("{out}");
            } else {
                print!("{out}");
            }
        }
        match &r.status {
            PointStatus::Ok => Ok(()),
            // A base out of reach is bad input, not a failed run.
            PointStatus::Unreachable { .. } => {
                Err(usage(anyhow!("--base {}: {}", a.base, r.status)))
            }
            s => Err(runtime(anyhow!("no optimum at this base: {s}"))),
        }
    })
}

/// "12 ran, 11 usable; J from … to … N^2 m^2 s; kept the end from the … start".
pub fn starts_text(s: &door::solve::StartSpread) -> String {
    let range = match (s.best, s.worst) {
        (Some(b), Some(w)) => format!("; J from {b:.6} to {w:.6} N^2 m^2 s"),
        _ => String::new(),
    };
    format!(
        "{} ran, {} usable{range}; kept the end from the {} start",
        s.count, s.usable, s.winner
    )
}

/// One instant limit other than the torques: how much of it the base
/// needs, and what the reported motion uses.
pub fn limit_text(l: &door::base::LimitInfo) -> String {
    let peak = l.peak.map_or(String::new(), |p| {
        format!("; the reported motion peaks at {p:.4}x")
    });
    let at = match l.per_joint {
        true => format!("joint {} at", l.scale_joint),
        false => "at".to_owned(),
    };
    format!(
        "{}: the least motion needs {:.4}x the limit ({at} t = {:.4} s){peak}",
        l.name, l.scale, l.scale_t
    )
}

/// "the least-torque motion needs 0.83× the limits (17 % to spare); this motion peaks at 0.97×".
pub fn torque_text(t: &door::base::TorqueInfo) -> String {
    let need = if t.scale < 1.0 {
        format!(
            "the least-torque motion needs {:.4}x the torque limits ({:.1} % of the limit to spare, joint {} at t = {:.4} s)",
            t.scale,
            100.0 * (1.0 - t.scale),
            t.scale_joint,
            t.scale_t
        )
    } else {
        format!(
            "needs {:.4}x the torque limits (joint {} at t = {:.4} s)",
            t.scale, t.scale_joint, t.scale_t
        )
    };
    match (t.peak, t.peak_joint, t.peak_t) {
        (Some(p), Some(j), Some(at)) => {
            format!("{need}; the reported motion peaks at {p:.4}x (joint {j} at t = {at:.4} s)")
        }
        _ => need,
    }
}
