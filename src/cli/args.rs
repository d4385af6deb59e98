//! Command-line arguments of `door-opt`.

use std::path::PathBuf;

use clap::{Args, Parser, Subcommand, ValueEnum};

#[derive(Parser, Debug)]
#[command(
    name = "door-opt",
    version,
    about = "Optimal base placement and door motion for a two-link arm pulling a door open",
    long_about = "Finds where a mobile robot with a planar two-link arm should park, and how it \
                  should move the door, so that the integral of the squared joint torques is \
                  smallest (Optimal Placement of a Two-Link Manipulator for Door Opening).\n\n\
                  The paper's model is built in; --params FILE runs another one.\n\n\
                  Exit codes: 0 success, 1 runtime failure, 2 bad usage or input."
)]
pub struct Cli {
    #[command(flatten)]
    pub common: Common,
    #[command(subcommand)]
    pub command: Command,
}

/// Options every command takes.
#[derive(Args, Debug, Clone)]
pub struct Common {
    /// Mechanism and task file (TOML); default: the paper's, built in.
    #[arg(long, global = true, value_name = "FILE")]
    pub params: Option<PathBuf>,
    /// Put KEY = VALUE over the params file, e.g. --set door.closer.preload=26
    /// (repeatable; checked like the file).
    #[arg(long = "set", global = true, value_name = "KEY=VALUE")]
    pub sets: Vec<String>,
    /// Door-angle spline: quintic (the paper's, the default) or cubic (Remark 4).
    #[arg(long, global = true, value_enum)]
    pub spline: Option<SplineArg>,
    /// Dynamics implementation [default: generated].
    #[arg(long, global = true, value_enum)]
    pub evaluator: Option<EvaluatorArg>,
}

#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum SplineArg {
    Quintic,
    Cubic,
}

#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum EvaluatorArg {
    Generated,
    Handwritten,
}

#[derive(Subcommand, Debug)]
pub enum Command {
    /// Optimise the door motion for one base location.
    Optimize(OptimizeArgs),
    /// Search a grid of base locations (Sec. IV-B), optionally refined.
    Grid(GridArgs),
    /// The singular location S, the VI-A check and the VI-B energy table.
    Singular(SingularArgs),
    /// Run every experiment of the paper and write DIR/summary.{json,md} and figures.
    Reproduce(ReproduceArgs),
    /// Redraw the figures from DIR/*.json without recomputing.
    Plot(PlotArgs),
}

#[derive(Args, Debug)]
pub struct OptimizeArgs {
    /// Base location X,Y in metres, e.g. --base -0.911,-0.911.
    #[arg(long, value_name = "X,Y", allow_hyphen_values = true)]
    pub base: String,
    #[command(flatten)]
    pub solve: SolveArgs,
    /// Print one JSON object instead of text.
    #[arg(long)]
    pub json: bool,
    /// Write time histories t, φ, φ̇, φ̈, τ1, τ2, F1, F2 to FILE (its
    /// folder must exist).
    #[arg(long, value_name = "FILE")]
    pub csv: Option<PathBuf>,
    /// Samples of the CSV's uniform time grid (t = 0 and t = T included),
    /// 2 to 100001 (more needs --yes).
    #[arg(long, default_value_t = 201)]
    pub samples: usize,
    /// Write even a very long CSV.
    #[arg(long)]
    pub yes: bool,
    #[command(flatten)]
    pub vary: VaryArgs,
}

/// Sweeps over params keys, for `optimize` and `grid`.
#[derive(Args, Debug, Clone, Default)]
pub struct VaryArgs {
    /// Solve for every value of a scalar params key: KEY=MIN:MAX:STEP or
    /// KEY=V1,V2,… (e.g. door.mass=15:45:10); repeated, the Cartesian product.
    #[arg(long = "vary", value_name = "KEY=VALUES", allow_hyphen_values = true)]
    pub vary: Vec<String>,
    /// With --vary door.mass: scale door.inertia with the mass (I = I₀ m/m₀,
    /// the same door in another material) instead of keeping it.
    #[arg(long)]
    pub vary_scale_inertia: bool,
}

/// Limits and solver choices `optimize` and `grid` share.
#[derive(Args, Debug, Clone)]
pub struct SolveArgs {
    /// Hand-force limit ‖F‖ ≤ F_max [N] (Sec. VII).
    #[arg(long, value_name = "NEWTONS", allow_hyphen_values = true)]
    pub fmax: Option<String>,
    /// Starts per motion solve, 1 to 64 [default: 1 for a free door, 8
    /// with a closer or friction]: each solved, the best usable end kept.
    #[arg(long, value_name = "N")]
    pub starts: Option<String>,
    /// Let the door pass its frame (φ < 0) and overshoot φ_T: no door stop.
    #[arg(long)]
    pub no_door_stop: bool,
    /// Joint torque limits |τ1| ≤ A, |τ2| ≤ B [N m] (over arm.torque_max).
    #[arg(long, value_name = "A,B", allow_hyphen_values = true)]
    pub tau_max: Option<String>,
    /// The base's heading [rad] (over task.base_heading), or `any`: any
    /// heading that fits the θ1 range (its interval's middle is used).
    #[arg(long, value_name = "RAD|any", allow_hyphen_values = true)]
    pub heading: Option<String>,
    /// Joint speed limits |θ̇_k| ≤ W_k [rad/s], one per joint (over
    /// arm.joint_speed_max).
    #[arg(long, value_name = "W1,W2,…", allow_hyphen_values = true)]
    pub joint_speed_max: Option<String>,
}

impl SolveArgs {
    /// The motion limits given (`door::limits::MOTION_LIMITS`): each
    /// option's name without the dashes and its text.
    pub fn motion_limits(&self) -> Vec<(&'static str, &str)> {
        let given = [("joint-speed-max", &self.joint_speed_max)];
        given
            .into_iter()
            .filter_map(|(name, v)| v.as_deref().map(|v| (name, v)))
            .collect()
    }
}

#[derive(Args, Debug)]
pub struct GridArgs {
    /// x range MIN:MAX [m], e.g. --x -1:0 or --x=-1:0.
    #[arg(long, value_name = "MIN:MAX", allow_hyphen_values = true)]
    pub x: String,
    /// y range MIN:MAX [m].
    #[arg(long, value_name = "MIN:MAX", allow_hyphen_values = true)]
    pub y: String,
    /// Grid step Δ [m].
    #[arg(long, value_name = "D", allow_hyphen_values = true)]
    pub step: String,
    /// Refine the best grid point continuously (to 1e-6 m).
    #[arg(long)]
    pub refine: bool,
    #[command(flatten)]
    pub solve: SolveArgs,
    /// Print exactly one JSON object on stdout.
    #[arg(long)]
    pub json: bool,
    /// Run even a grid with over a million points or estimated to take
    /// over ten minutes.
    #[arg(long)]
    pub yes: bool,
    #[command(flatten)]
    pub vary: VaryArgs,
    /// With --vary: one base for every scenario, minimising the worst J
    /// (worst), the worst J/J* against each scenario's own best (regret) or
    /// the mean J (mean).
    #[arg(long, value_name = "worst|regret|mean")]
    pub robust: Option<String>,
    /// With --vary --json: every scenario's points too.
    #[arg(long)]
    pub points: bool,
    /// Draw the maps of the grid (J; s with --tau-max; the clearance with a
    /// body) into DIR; with --vary, the sweep figure and the robust map.
    #[arg(long, value_name = "DIR")]
    pub plot: Option<PathBuf>,
}

#[derive(Args, Debug)]
pub struct SingularArgs {
    /// Print one JSON object instead of text.
    #[arg(long)]
    pub json: bool,
}

#[derive(Args, Debug)]
pub struct ReproduceArgs {
    /// Output folder.
    #[arg(long, default_value = "out")]
    pub out: PathBuf,
    /// PNG pixels per SVG unit, from 0.5 to 8 (2 gives 1720×1280 maps).
    #[arg(
        long,
        value_name = "FACTOR",
        allow_hyphen_values = true,
        default_value_t = door::figures::PngScale::DEFAULT
    )]
    pub scale: door::figures::PngScale,
}

#[derive(Args, Debug)]
pub struct PlotArgs {
    /// Folder written by `reproduce`.
    #[arg(long, default_value = "out")]
    pub out: PathBuf,
    /// PNG pixels per SVG unit, from 0.5 to 8 (2 gives 1720×1280 maps).
    #[arg(
        long,
        value_name = "FACTOR",
        allow_hyphen_values = true,
        default_value_t = door::figures::PngScale::DEFAULT
    )]
    pub scale: door::figures::PngScale,
}

/// Parses "MIN:MAX".
pub fn parse_range(s: &str, what: &str) -> Result<(f64, f64), String> {
    let parts: Vec<&str> = s.split(':').collect();
    if parts.len() != 2 {
        return Err(format!(
            "--{what} {s:?}: expected MIN:MAX, two numbers and one colon (e.g. -1:0), got {} part(s)",
            parts.len()
        ));
    }
    let num = |t: &str| finite(t, s, what);
    let (lo, hi) = (num(parts[0])?, num(parts[1])?);
    if lo > hi {
        return Err(format!(
            "--{what} {s:?}: MIN {} is greater than MAX {}",
            door::text::num(lo),
            door::text::num(hi)
        ));
    }
    Ok((lo, hi))
}

/// Parses "X,Y".
pub fn parse_point(s: &str, what: &str) -> Result<[f64; 2], String> {
    let parts: Vec<&str> = s.split(',').collect();
    if parts.len() != 2 {
        return Err(format!(
            "--{what} {s:?}: expected X,Y, two numbers (e.g. -0.9,-0.9), got {} number(s)",
            parts.len()
        ));
    }
    let num = |t: &str| finite(t, s, what);
    Ok([num(parts[0])?, num(parts[1])?])
}

/// Parses one number given alone as an option's value.
pub fn parse_number(s: &str, what: &str) -> Result<f64, String> {
    finite(s, s, what)
}

/// One finite number of an option's value `s`, or an error naming it.
fn finite(t: &str, s: &str, what: &str) -> Result<f64, String> {
    match t.trim().parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(v),
        Ok(v) if v.is_nan() => Err(format!("--{what} {s:?}: {t:?} is not a number")),
        Ok(_) => Err(format!(
            "--{what} {s:?}: {t:?} is not a finite number (beyond ±1.8e308)"
        )),
        Err(_) => Err(format!("--{what} {s:?}: {t:?} is not a finite number")),
    }
}
