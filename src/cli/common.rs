//! What every command shares: loading the model, choosing the evaluator,
//! exit codes.

use anyhow::anyhow;

use door::base::{choices, Options};
use door::dynamics::evaluator::{Evaluator, EvaluatorKind};
use door::motion::SplineKind;
use door::params::Source;

use super::args::{parse_number, Common, EvaluatorArg, SolveArgs, SplineArg};

/// An error and its exit code: 1 runtime failure, 2 bad usage or input.
#[derive(Debug)]
pub struct Failure {
    pub error: anyhow::Error,
    pub code: u8,
}

pub type CmdResult = Result<(), Failure>;

/// Bad usage or input: exit code 2.
pub fn usage(e: impl Into<anyhow::Error>) -> Failure {
    Failure {
        error: e.into(),
        code: 2,
    }
}

/// A runtime failure: exit code 1.
pub fn runtime(e: impl Into<anyhow::Error>) -> Failure {
    Failure {
        error: e.into(),
        code: 1,
    }
}

/// The `--set` options, checked; a key given twice is refused (the last
/// would win silently).
pub fn parse_sets(c: &Common) -> Result<Vec<door::params::Set>, Failure> {
    let sets = c
        .sets
        .iter()
        .map(|t| door::params::Set::parse(t))
        .collect::<Result<Vec<_>, _>>()
        .map_err(|e| usage(anyhow!(e)))?;
    for (i, s) in sets.iter().enumerate() {
        if let Some(first) = sets[..i].iter().find(|f| f.key == s.key) {
            return Err(usage(anyhow!(
                "--set {}: the key is set twice ({first} and {s}); give it once",
                s.key
            )));
        }
    }
    Ok(sets)
}

/// The model, evaluator and optimiser options a command runs with.
pub struct Setup {
    pub source: Source,
    pub evaluator: Evaluator,
    pub options: Options,
}

impl Setup {
    pub fn new(c: &Common) -> Result<Setup, Failure> {
        let sets = parse_sets(c)?;
        let source = Source::load_with(c.params.as_deref(), &sets).map_err(|e| {
            // The file alone loads: the problem is what --set put over it.
            if !sets.is_empty() && Source::load(c.params.as_deref()).is_ok() {
                usage(anyhow!(
                    "{}: {e}",
                    c.sets
                        .iter()
                        .map(|t| format!("--set {t}"))
                        .collect::<Vec<_>>()
                        .join(" ")
                ))
            } else {
                usage(e)
            }
        })?;
        let kind = evaluator_kind(c);
        let evaluator = Evaluator::new(kind, &source.file).map_err(|why| {
            usage(anyhow!(
                "--evaluator handwritten: {why} ({})",
                source.origin
            ))
        })?;
        if source.file.arm.n() != 2 && c.spline == Some(SplineArg::Cubic) {
            return Err(usage(anyhow!(
                "--spline cubic: the cubic splines are Remark 4's, for the paper's arm; {} has                  {} links (quintic splines)",
                source.origin,
                source.file.arm.n()
            )));
        }
        let options = Options {
            kind: match c.spline {
                None | Some(SplineArg::Quintic) => SplineKind::Quintic,
                Some(SplineArg::Cubic) => SplineKind::Cubic,
            },
            ..Options::for_file(&source.file)
        };
        Ok(Setup {
            source,
            evaluator,
            options,
        })
    }

    /// The same run for another model (a sweep's scenario): its evaluator,
    /// its arm limits, and the command line's choices over them again.
    pub fn for_source(&self, source: Source, a: &SolveArgs) -> Result<Setup, Failure> {
        let kind = match self.evaluator {
            Evaluator::Handwritten(_) => EvaluatorKind::Handwritten,
            _ => EvaluatorKind::Generated,
        };
        let mut s = Setup {
            evaluator: Evaluator::new(kind, &source.file).map_err(|why| usage(anyhow!(why)))?,
            options: Options {
                arm: source.file.limits.clone(),
                geometry: source.file.geometry,
                elbow: source.file.elbow,
                ..self.options.clone()
            },
            source,
        };
        s.apply(a)?;
        Ok(s)
    }

    /// Applies the shared limits and solver choices, checked.
    pub fn apply(&mut self, a: &SolveArgs) -> CmdResult {
        self.options.fmax = check_fmax(a.fmax.as_deref())?;
        self.options.door_stop = !a.no_door_stop;
        if let Some(why) = self.options.conflict() {
            return Err(usage(anyhow!("--no-door-stop: {why}")));
        }
        let n = self.source.file.arm.n();
        if let Some(t) = &a.tau_max {
            self.options.arm.torque_max = Some(parse_torque_max_n(t, n)?);
        }
        for (option, text) in a.motion_limits() {
            let m = door::limits::motion_limit(option).expect("a registered motion limit");
            let values = parse_joint_list(text, n, m.key, option)?;
            self.options.arm.motion.insert(m.key.to_owned(), values);
        }
        match a.heading.as_deref().map(str::trim) {
            None => {}
            Some("any") => self.options.heading_any = true,
            Some(h) => {
                let v = parse_number(h, "heading")
                    .map_err(|e| usage(anyhow!("{e}; need an angle in rad or `any`")))?;
                if let Some(p) = choices::heading_problem(v) {
                    return Err(usage(anyhow!("--heading {h:?}: {p}")));
                }
                self.options.arm.base_heading = v;
            }
        }
        self.options.starts = match a.starts.as_deref() {
            None => None,
            Some(t) => {
                let n = t.trim().parse::<i64>().unwrap_or(0);
                if let Some(why) = choices::starts_problem(n) {
                    return Err(usage(anyhow!("--starts {t:?}: {why}")));
                }
                Some(n as usize)
            }
        };
        Ok(())
    }

    /// The door model and how it is held, one line.
    pub fn describe_door(&self) -> String {
        let m = &self.source.file.mechanism;
        let stop = self.describe_stop();
        let starts = match self.options.starts {
            Some(n) => format!("{n} start(s) per solve"),
            None if m.door_is_free() => "1 start per solve".to_owned(),
            None => format!("{} starts per solve", door::base::AUTO_STARTS_WITH_CLOSER),
        };
        format!("door: {}; {stop}; {starts}", m.door_model())
    }

    /// The door, the wall and the footprint as a map draws them.
    pub fn figure_door(&self) -> door::figures::Door {
        let f = &self.source.file;
        let g = self.options.geometry;
        door::figures::Door {
            length: f.mechanism.l3,
            final_angle: f.task.final_angle,
            width: g.map(|g| g.door_width),
            wall: g.is_some_and(|g| g.wall),
            footprint: g.map(|g| g.base_radius),
        }
    }

    /// Whether the door stop holds, in words.
    pub fn describe_stop(&self) -> &'static str {
        if self.options.door_stop {
            "door stop 0 <= phi <= phi_T"
        } else {
            "no door stop"
        }
    }

    /// The arm's limits, one line.
    pub fn describe_arm(&self) -> String {
        let a = &self.options.arm;
        let torque = match &a.torque_max {
            Some(t) => t
                .iter()
                .enumerate()
                .map(|(k, v)| format!("|tau{}| <= {} N m", k + 1, num(*v)))
                .collect::<Vec<_>>()
                .join(", "),
            None => "no torque limits".to_owned(),
        };
        let range = |k: usize| {
            if a.joint_min[k].is_finite() || a.joint_max[k].is_finite() {
                format!(
                    "theta{} in [{}, {}] rad",
                    k + 1,
                    num(a.joint_min[k]),
                    num(a.joint_max[k])
                )
            } else {
                format!("theta{} unlimited", k + 1)
            }
        };
        let ranges = (0..a.joints()).map(range).collect::<Vec<_>>().join(", ");
        let motion: String = a
            .motion
            .iter()
            .map(|(key, v)| {
                let v: Vec<String> = v.iter().map(|x| num(*x)).collect();
                format!("; {key} = [{}]", v.join(", "))
            })
            .collect();
        let heading = if !a.has_joint_ranges() {
            if self.options.heading_any || a.base_heading != 0.0 {
                "; base heading: no effect without joint ranges (J does not depend on the \
                 heading; it only places theta1's range)"
                    .to_owned()
            } else {
                String::new()
            }
        } else if self.options.heading_any {
            "; base heading: any that fits".to_owned()
        } else {
            format!("; base heading {} rad", num(a.base_heading))
        };
        let f = &self.source.file;
        let links = match f.arm.n() {
            2 => String::new(),
            n => {
                let l: Vec<String> = f.arm.links.iter().map(|l| num(l.length)).collect();
                let grasp = match f.arm.grasp {
                    door::params::Grasp::Rigid { angle } => {
                        format!("rigid grasp at {} rad", num(angle))
                    }
                    door::params::Grasp::Hinge => "hinge grasp".to_owned(),
                };
                format!("{n} links [{}] m, {grasp}; ", l.join(", "))
            }
        };
        let mut line = format!("arm: {links}{torque}; {ranges}{motion}{heading}");
        let o = &self.options;
        match &o.geometry {
            Some(g) => line.push_str(&format!(
                "\nbody: base disc r = {} m, links r = {} m (the last {} m of link {}, the hand, \
                 exempt), door leaf {} m wide and {} m thick, {}; elbow {}",
                g.base_radius,
                g.link_radius,
                g.hand_length,
                self.source.file.arm.n(),
                g.door_width,
                g.door_thickness,
                if g.wall { "wall on" } else { "no wall" },
                o.elbow.name()
            )),
            None if o.elbow != door::params::Elbow::Positive => {
                line.push_str(&format!("\nelbow {}; no geometry", o.elbow.name()))
            }
            None => {}
        }
        line
    }

    /// On stderr, where the heading looks like degrees (beyond ±2π).
    pub fn warn_if_degrees(&self) {
        let h = self.options.arm.base_heading;
        if !self.options.heading_any && h.abs() > std::f64::consts::TAU {
            eprintln!(
                "warning: base heading {} rad is more than a turn: the heading is in radians \
                 (if {} is in degrees, it is {} rad)",
                num(h),
                num(h),
                num((h.to_radians() * 1e4).round() / 1e4)
            );
        }
    }

    /// The evaluator's name.
    pub fn evaluator_name(&self) -> String {
        self.evaluator.name()
    }

    /// "quintic" or "cubic".
    pub fn spline_name(&self) -> &'static str {
        self.options.kind.name()
    }

    /// What the run ran with, one line: params file, evaluator, spline.
    pub fn describe(&self) -> String {
        format!(
            "params: {}; evaluator: {}; spline: {} (n = {})",
            self.source.origin,
            self.evaluator_name(),
            self.spline_name(),
            self.source.file.task.segments
        )
    }

    /// The same as JSON fields, with the limits.
    pub fn run_json(&self) -> serde_json::Value {
        self.options.run_json(&self.source, &self.evaluator_name())
    }
}

/// `--OPTION v1,…,vn` for the per-joint list `key` of an arm of `n`
/// joints: n numbers, each in the key's range.
pub fn parse_joint_list(t: &str, n: usize, key: &str, option: &str) -> Result<Vec<f64>, Failure> {
    let range = door::params::range_of(key).expect("a params key with a range");
    let bad = |why: String| {
        usage(anyhow!(
            "--{option} {t:?}: {why}; need {n} numbers in {}, one per joint ({key})",
            range.text()
        ))
    };
    let parts: Vec<&str> = t.split(',').collect();
    if parts.len() != n {
        return Err(bad(format!(
            "{} value(s) for an arm of {n} joints",
            parts.len()
        )));
    }
    let out = parts
        .iter()
        .map(|p| parse_number(p, option).map_err(|e| bad(e.to_string())))
        .collect::<Result<Vec<f64>, Failure>>()?;
    match out
        .iter()
        .enumerate()
        .find_map(|(k, v)| range.problem(*v).map(|w| (k, w)))
    {
        None => Ok(out),
        Some((k, why)) => Err(bad(format!("joint {} = {} {why}", k + 1, num(out[k])))),
    }
}

/// `--tau-max` for an arm of `n` joints: n positive numbers.
pub fn parse_torque_max_n(t: &str, n: usize) -> Result<Vec<f64>, Failure> {
    let example = ["1.8", "3.5", "1.2", "0.8"][..n.min(4)].join(",");
    let names = ["A", "B", "C", "D"][..n.min(4)].join(",");
    let count = ["no", "one", "two", "three", "four"]
        .get(n)
        .map_or(n.to_string(), |w| w.to_string());
    let bad = |why: String| {
        usage(anyhow!(
            "--tau-max {t:?}: {why}; need {count} positive numbers {names} in {}, one per joint \
             (e.g. --tau-max {example}; leave the option out for no limit)",
            choices::torque_max_range()
        ))
    };
    let parts: Vec<&str> = t.split(',').collect();
    if parts.len() != n {
        return Err(bad(format!("{} value(s)", parts.len())));
    }
    let out = parts
        .iter()
        .map(|p| parse_number(p, "tau-max").map_err(|e| bad(e.to_string())))
        .collect::<Result<Vec<f64>, Failure>>()?;
    match choices::torque_max_problem(&out) {
        None => Ok(out),
        Some(why) => Err(bad(why)),
    }
}

/// The force limit, one line: with the hinge's closed form, the smallest
/// F_max the spline family allows (`min_fmax`); else it is a constraint
/// on the minimum-norm wrench, whose least F_max depends on the base.
pub fn force_limit_text(fmax: f64, min_fmax: Option<f64>) -> String {
    match min_fmax {
        Some(m) => format!(
            "force limit: |F| <= F_max = {} N (the smallest feasible F_max for these splines \
             is {m:.4} N)",
            num(fmax)
        ),
        None => format!(
            "force limit: |F| <= F_max = {} N on the minimum-norm wrench, held along the \
             motion (the least F_max a motion allows depends on the base: see `force` below)",
            num(fmax)
        ),
    }
}

/// The evaluator the options ask for (generated by default).
pub fn evaluator_kind(c: &Common) -> EvaluatorKind {
    match c.evaluator {
        None | Some(EvaluatorArg::Generated) => EvaluatorKind::Generated,
        Some(EvaluatorArg::Handwritten) => EvaluatorKind::Handwritten,
    }
}

/// Refuses the global options a command would not honour.
pub fn refuse_options(
    c: &Common,
    command: &str,
    params: bool,
    spline: bool,
    evaluator: bool,
) -> CmdResult {
    let why =
        |flag: &str, what: &str| Err(usage(anyhow!("`{command}` does not take --{flag}: {what}")));
    if params && !c.sets.is_empty() {
        return why(
            "set",
            "it runs the paper's experiments on the paper's model; use `grid` and `optimize` \
             with --set for another model",
        );
    }
    if params && c.params.is_some() {
        return why(
            "params",
            "it runs the paper's experiments on the paper's model (and the light door of \
             Remark 5); use `grid` and `optimize` with --params for another model",
        );
    }
    if spline && c.spline.is_some() {
        return why(
            "spline",
            "it runs both spline orders (quintic, and cubic for Remark 4)",
        );
    }
    if evaluator && c.evaluator.is_some() {
        return why("evaluator", "it only redraws figures from DIR/figures.json");
    }
    Ok(())
}

/// A force limit from the command line (`door::base::choices`).
pub fn check_fmax(fmax: Option<&str>) -> Result<Option<f64>, Failure> {
    let Some(text) = fmax else {
        return Ok(None);
    };
    let f = parse_number(text, "fmax").map_err(|e| {
        usage(anyhow!(
            "{e}; {}",
            choices::fmax_problem(f64::NAN).unwrap_or_default()
        ))
    })?;
    match choices::fmax_problem(f) {
        None => Ok(Some(f)),
        Some(why) => Err(usage(anyhow!("--fmax {}: {why}", num(f)))),
    }
}

pub use door::text::num;

/// Φ as text: for cubic splines only the knots (e_i = f_i = 0).
pub fn phi_text(phi: &[f64], segments: usize, spline: &str) -> String {
    let show = |v: &[f64]| {
        v.iter()
            .map(|x| format!("{x:.6}"))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let knots = segments.saturating_sub(1).min(phi.len());
    if spline == "cubic" {
        format!(
            "[{}] (knots phi_1..phi_{knots}; e_i = f_i = 0 for cubic splines)",
            show(&phi[..knots])
        )
    } else {
        format!("[{}]", show(phi))
    }
}
