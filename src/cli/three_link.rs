//! `optimize` and `grid` for a three-link arm with a rigid grasp
//! (`door::three_link`): the params file decides, the flags are the
//! two-link commands' where they mean the same.

use anyhow::{anyhow, Context};
use serde_json::{json, Value};

use door::params::{Grasp, SolvedArm};
use door::three_link::grid::axis;
use door::three_link::{zoom, Grid3, Options3, Result3, RigidThree, Solver3, Status3};

use super::args::{parse_number, Common, GridArgs, OptimizeArgs, SolveArgs, SplineArg};
use super::common::{
    check_csv, num, parse_sets, parse_torque_max_n, phi_text, runtime, usage, CmdResult, Failure,
};

/// `--refine`'s finest grid step [m], as the two-link fine grid's.
pub const REFINE_STEP: f64 = 1e-3;

/// The file's arm when it is three links with a rigid grasp; None for any
/// other file (the two-link commands then load it, and report its errors).
pub fn load(c: &Common) -> Result<Option<SolvedArm>, Failure> {
    let Some(path) = c.params.as_deref() else {
        return Ok(None);
    };
    let sets = parse_sets(c)?;
    match SolvedArm::load_with(Some(path), &sets) {
        Ok(s) => Ok(Some(s).filter(|s| s.is_three_rigid())),
        // The file alone loads: the problem is what --set put over it.
        Err(e) if !sets.is_empty() => match SolvedArm::load_with(Some(path), &[]) {
            Ok(s) if s.is_three_rigid() => {
                let flags: Vec<String> = c.sets.iter().map(|t| format!("--set {t}")).collect();
                Err(usage(anyhow!("{}: {e}", flags.join(" "))))
            }
            _ => Ok(None),
        },
        Err(_) => Ok(None),
    }
}

/// The solver for the file and the command line's choices, or the flag
/// the three-link solve does not take.
fn solver(c: &Common, a: &SolveArgs, s: &SolvedArm) -> Result<Solver3, Failure> {
    let refuse = |flag: &str, why: &str| {
        Err(usage(anyhow!(
            "{flag} is not taken with a three-link arm ({}): {why}",
            s.source.origin
        )))
    };
    if a.fmax.is_some() {
        return refuse(
            "--fmax",
            "the Sec. VII force limit is built for the two-link arm; the three-link run reports \
             the peak knob force and the grasp's peak moment instead",
        );
    }
    if c.evaluator.is_some() {
        return refuse(
            "--evaluator",
            "the three-link solve runs the generated nlink3; door::nlink, its hand-written \
             reference, is checked against it in the tests",
        );
    }
    if c.spline == Some(SplineArg::Cubic) {
        return refuse(
            "--spline cubic",
            "the three-link solve uses the quintic spline",
        );
    }
    let file = &s.source.file;
    let links = &s.arm.links;
    let torque_max = match &a.tau_max {
        Some(t) => Some(parse_torque_max_n(t, 3)?),
        None => links
            .iter()
            .map(|l| l.torque_max)
            .collect::<Option<Vec<f64>>>(),
    };
    let heading = match a.heading.as_deref().map(str::trim) {
        None => file.limits.base_heading,
        Some("any") => {
            return refuse(
                "--heading any",
                "give the heading in rad (joint 1's range is checked at that heading)",
            )
        }
        Some(h) => parse_number(h, "heading").map_err(|e| usage(anyhow!(e)))?,
    };
    let defaults = Options3::for_file(s);
    let starts = match a.starts.as_deref() {
        Some(t) => {
            let n = t.trim().parse::<i64>().unwrap_or(0);
            if let Some(why) = door::base::choices::starts_problem(n) {
                return Err(usage(anyhow!("--starts {t:?}: {why}")));
            }
            n as usize
        }
        None => defaults.starts,
    };
    let opts = Options3 {
        starts,
        torque_max: torque_max.map(|t| [t[0], t[1], t[2]]),
        heading,
        door_stop: !a.no_door_stop,
        ..defaults
    };
    let elbow = file.mechanism.elbow;
    let kernel = RigidThree::new(&s.arm, &file.mechanism, elbow);
    Ok(Solver3::new(kernel, &s.arm, &file.task, opts))
}

/// The arm, one line.
fn describe_arm(s: &SolvedArm, o: &Options3) -> String {
    let angle = match s.arm.grasp {
        Grasp::Rigid { angle } => angle,
        Grasp::Hinge => f64::NAN,
    };
    let lengths: Vec<String> = s.arm.links.iter().map(|l| num(l.length)).collect();
    let torque = match o.torque_max {
        Some(t) => format!(
            "|tau_k| <= ({}) N m (checked, not a constraint)",
            t.map(num).join(", ")
        ),
        None => "no torque limits".to_owned(),
    };
    format!(
        "arm: 3 links ({}) m, rigid grasp at {} rad from the leaf, elbow {}; {torque}",
        lengths.join(", "),
        num(angle),
        if s.source.file.mechanism.elbow > 0.0 {
            "positive"
        } else {
            "negative"
        }
    )
}

/// One base in words.
fn text(r: &Result3, o: &Options3, segments: usize) -> Vec<String> {
    let mut out = vec![format!("status: {}", status_text(&r.status))];
    if let (Some((c, phi)), Status3::Ok) = (&r.clearance, &r.status) {
        out.push(format!(
            "clearance: {} and {} are {:.4} m apart at phi = {phi:.4} rad, the least over the \
             arc (checked at {} angles)",
            c.body.name(),
            c.obstacle.name(),
            c.clearance,
            door::three_link::at_base::RANGE_SAMPLES
        ));
    }
    if let Some(m) = &r.motion {
        out.push(format!("cost J = {:.6} N^2 m^2 s", m.cost));
        if let Some(d) = r.dense_cost {
            out.push(format!(
                "checked: the dense integral of this motion's tau^2 is {d:.6} N^2 m^2 s, {:.1e} \
                 from J ({} nodes)",
                (d - m.cost).abs() / d.abs().max(f64::MIN_POSITIVE),
                r.nodes
            ));
        }
        out.push(format!("Phi = {}", phi_text(&m.phi, segments, "quintic")));
        out.push(format!(
            "iterations: {}; stop: {}; best start: {}",
            m.iterations, m.stop, m.start
        ));
    }
    if let Some(p) = &r.peaks {
        out.push(format!(
            "peak |tau| = ({}) N m{}",
            p.tau.map(|v| format!("{v:.4}")).join(", "),
            match (o.torque_max, r.within_torque_limits) {
                (None, _) => String::new(),
                (Some(_), true) => ": within the torque limits".to_owned(),
                (Some(_), false) => ": OVER a torque limit (not a usable base)".to_owned(),
            }
        ));
        out.push(format!(
            "peak ||F|| = {:.4} N at the knob; peak |moment| of the grasp = {:.4} N m",
            p.force, p.moment
        ));
        let stop = if r.within_door_stop {
            "within the door stop"
        } else if o.door_stop {
            "LEAVES the door stop (not a usable base; the stop is checked, not a constraint, \
             for three links)"
        } else {
            "(--no-door-stop)"
        };
        out.push(format!(
            "phi(t) in [{:.6}, {:.6}] rad: {stop}",
            p.phi_range[0], p.phi_range[1]
        ));
    }
    out
}

fn status_text(s: &Status3) -> String {
    match s {
        Status3::Ok => "ok".into(),
        Status3::Unreachable { excess } => {
            format!("unreachable (links 1-2 are {excess:.4e} m short of the wrist somewhere)")
        }
        Status3::Singular => "singular (links 1-2 stretched or folded at an end of the motion; \
                              the three-link solve does not treat it)"
            .into(),
        Status3::JointRange { joint, phi, theta } => format!(
            "joint {joint} leaves its range at phi = {phi:.4} rad (theta{joint} = {theta:.4} rad)"
        ),
        Status3::Collides { contact, phi } => format!(
            "collides: {} and {} overlap by {:.4} m at phi = {phi:.4} rad, whatever the motion",
            contact.body.name(),
            contact.obstacle.name(),
            -contact.clearance
        ),
        Status3::Unresolved {
            quadrature_cost,
            dense_cost,
        } => format!(
            "unresolved: J = {quadrature_cost:.6} but its motion's dense integral is \
             {dense_cost:.6}"
        ),
        Status3::Failed { reason } => format!("failed: {reason}"),
    }
}

/// One base as JSON.
fn json_of(r: &Result3) -> Value {
    let mut v = serde_json::to_value(&r.status).expect("plain data");
    let m = r.motion.as_ref();
    let fields = json!({
        "x": r.base[0],
        "y": r.base[1],
        "cost": r.usable_cost(),
        "quadrature_cost": m.map(|m| m.cost),
        "dense_cost": r.dense_cost,
        "nodes": r.nodes,
        "phi": m.map(|m| m.phi.clone()),
        "iterations": m.map(|m| m.iterations),
        "stop": m.map(|m| m.stop.to_string()),
        "start": m.map(|m| m.start.clone()),
        "peaks": r.peaks,
        "within_torque_limits": r.within_torque_limits,
        "within_door_stop": r.within_door_stop,
        "clearance": r.clearance.map(|(c, phi)| json!({
            "clearance": c.clearance, "body": c.body, "obstacle": c.obstacle, "phi": phi,
        })),
    });
    door::base::merge_json(&mut v, fields);
    v
}

fn arm_json(s: &SolvedArm, solver: &Solver3) -> Value {
    let angle = match s.arm.grasp {
        Grasp::Rigid { angle } => Some(angle),
        Grasp::Hinge => None,
    };
    let o = solver.options();
    json!({
        "params": s.source.origin,
        "params_sha256": s.source.sha256,
        "links": s.arm.links.iter().map(|l| json!({
            "length": l.length, "mass": l.mass, "com": l.com, "inertia": l.inertia,
            "torque_max": l.torque_max,
        })).collect::<Vec<_>>(),
        "grasp": "rigid",
        "grasp_angle": angle,
        "elbow": s.source.file.mechanism.elbow,
        "door": s.source.file.mechanism.door_model(),
        "torque_max": o.torque_max,
        "heading": o.heading,
        "starts": o.starts,
        "evaluator": "generated::nlink3",
    })
}

/// The solved motion at `samples` instants: today's columns, τ3 and the
/// grasp's moment beside them, then every joint's θ, θ̇, θ̈.
fn csv(solver: &Solver3, r: &Result3, samples: usize) -> Option<String> {
    let m = r.motion.as_ref()?;
    let mut out = String::from(
        "t,phi,phi_d,phi_dd,tau1,tau2,tau3,F1,F2,moment,theta1,theta2,theta3,theta1_d,\
         theta2_d,theta3_d,theta1_dd,theta2_dd,theta3_dd\n",
    );
    for (t, s, k) in solver.samples(&r.base, &m.phi, samples) {
        let j = &k.joints;
        let row: Vec<f64> = [t, s[0], s[1], s[2]]
            .into_iter()
            .chain(k.tau)
            .chain(k.force)
            .chain([k.moment])
            .chain(j.theta)
            .chain(j.theta_d)
            .chain(j.theta_dd)
            .collect();
        let cells: Vec<String> = row.iter().map(|v| format!("{v:.12e}")).collect();
        out.push_str(&cells.join(","));
        out.push('\n');
    }
    Some(out)
}

pub fn optimize(c: &Common, a: &OptimizeArgs, base: [f64; 2], s: &SolvedArm) -> CmdResult {
    if !a.vary.vary.is_empty() || a.vary.vary_scale_inertia {
        return Err(usage(anyhow!(
            "--vary is not taken with a three-link arm yet: run `optimize` once per value \
             with --set"
        )));
    }
    let csv_to_stdout = check_csv(a.csv.as_deref(), a.json)?;
    let solver = solver(c, &a.solve, s)?;
    let r = solver.solve_at(base, None);
    let written = match (&a.csv, csv(&solver, &r, a.samples)) {
        (Some(path), Some(text)) => {
            door::io::write_atomic(path, text.as_bytes())
                .with_context(|| format!("writing {}", path.display()))
                .map_err(runtime)?;
            Some(path.display().to_string())
        }
        _ => None,
    };
    if a.json {
        let mut v = json!({ "arm": arm_json(s, &solver), "csv": written });
        door::base::merge_json(&mut v, json_of(&r));
        println!("{v}");
    } else {
        let mut lines = vec![
            format!("base ({}, {}) m", num(base[0]), num(base[1])),
            format!("params: {}", s.source.origin),
            format!("door: {}", s.source.file.mechanism.door_model()),
            describe_arm(s, solver.options()),
        ];
        lines.extend(text(&r, solver.options(), s.source.file.task.segments));
        match (&a.csv, written) {
            (_, Some(_)) if csv_to_stdout => lines.push("wrote the CSV to stdout".into()),
            (_, Some(p)) => lines.push(format!("wrote {p}")),
            (Some(p), None) => lines.push(format!(
                "no CSV written to {}: no solved motion",
                p.display()
            )),
            _ => {}
        }
        for line in lines {
            if csv_to_stdout {
                eprintln!("{line}");
            } else {
                println!("{line}");
            }
        }
    }
    Ok(())
}

pub fn grid(c: &Common, a: &GridArgs, s: &SolvedArm) -> CmdResult {
    let refused = [
        (!a.vary.vary.is_empty(), "--vary"),
        (a.robust.is_some(), "--robust"),
        (a.plot.is_some(), "--plot"),
        (a.points && !a.json, "--points without --json"),
    ];
    if let Some((_, flag)) = refused.iter().find(|(on, _)| *on) {
        return Err(usage(anyhow!(
            "{flag} is not taken with a three-link arm yet (docs/nlink.md)"
        )));
    }
    let x = super::args::parse_range(&a.x, "x").map_err(|e| usage(anyhow!(e)))?;
    let y = super::args::parse_range(&a.y, "y").map_err(|e| usage(anyhow!(e)))?;
    let step = parse_number(&a.step, "step").map_err(|e| usage(anyhow!(e)))?;
    let spec = door::search::GridSpec { x, y, step };
    let n = spec.count().map_err(usage)?;
    if n > 20_000 && !a.yes {
        return Err(usage(anyhow!(
            "--step {}: {n} bases of the three-link arm take minutes; pass --yes to run it",
            num(step)
        )));
    }
    let solver = solver(c, &a.solve, s)?;
    let (xs, ys) = (axis(x.0, x.1, step), axis(y.0, y.1, step));
    let g = Grid3::solve(&solver, &xs, &ys);
    let best = g.best().cloned();
    let refined = match (&best, a.refine) {
        (Some(b), true) => Some(zoom(&solver, b, step, REFINE_STEP).0),
        _ => None,
    };
    let count = |f: &dyn Fn(&Result3) -> bool| g.points.iter().filter(|p| f(p)).count();
    let usable = count(&|p| p.usable_cost().is_some());
    if a.json {
        let mut v = json!({
            "arm": arm_json(s, &solver),
            "grid": {"x": x, "y": y, "step": step, "points": g.points.len(), "usable": usable},
            "best": best.as_ref().map(json_of),
            "refined": refined.as_ref().map(json_of),
        });
        if a.points {
            v["points"] = g.points.iter().map(json_of).collect();
        }
        println!("{v}");
        return Ok(());
    }
    println!("params: {}", s.source.origin);
    println!("door: {}", s.source.file.mechanism.door_model());
    println!("{}", describe_arm(s, solver.options()));
    println!(
        "grid: {} x {} bases, step {} m: {usable} usable, {} unreachable, {} singular, {} out \
         of a joint range or colliding, {} unresolved, {} over a torque limit, {} leave the door stop",
        xs.len(),
        ys.len(),
        num(step),
        count(&|p| matches!(p.status, Status3::Unreachable { .. })),
        count(&|p| p.status == Status3::Singular),
        count(&|p| matches!(p.status, Status3::JointRange { .. }))
            + count(&|p| matches!(p.status, Status3::Collides { .. })),
        count(&|p| matches!(p.status, Status3::Unresolved { .. })),
        count(&|p| p.status == Status3::Ok && !p.within_torque_limits),
        count(&|p| p.status == Status3::Ok && !p.within_door_stop),
    );
    let segments = s.source.file.task.segments;
    for (label, r) in [("best grid point", &best), ("refined", &refined)] {
        if let Some(r) = r {
            println!("{label}: ({:.6}, {:.6}) m", r.base[0], r.base[1]);
            for line in text(r, solver.options(), segments) {
                println!("  {line}");
            }
        }
    }
    if best.is_none() {
        println!("no usable base on this grid");
    }
    Ok(())
}
