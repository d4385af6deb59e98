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
    /// Door-angle spline: quintic (the paper's) or cubic (Remark 4).
    #[arg(long, global = true, value_enum, default_value_t = SplineArg::Quintic)]
    pub spline: SplineArg,
    /// Dynamics implementation.
    #[arg(long, global = true, value_enum, default_value_t = EvaluatorArg::Generated)]
    pub evaluator: EvaluatorArg,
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
    /// Hand-force limit ‖F‖ ≤ F_max [N] (Sec. VII).
    #[arg(long, value_name = "NEWTONS", allow_hyphen_values = true)]
    pub fmax: Option<f64>,
    /// Print one JSON object instead of text.
    #[arg(long)]
    pub json: bool,
    /// Write time histories t, φ, φ̇, φ̈, τ1, τ2, F1, F2 to FILE.
    #[arg(long, value_name = "FILE")]
    pub csv: Option<PathBuf>,
    /// Samples of the CSV's uniform time grid (t = 0 and t = T included).
    #[arg(long, default_value_t = 201)]
    pub samples: usize,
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
    pub step: f64,
    /// Refine the best grid point continuously (to 1e-6 m).
    #[arg(long)]
    pub refine: bool,
    /// Hand-force limit ‖F‖ ≤ F_max [N] (Sec. VII).
    #[arg(long, value_name = "NEWTONS", allow_hyphen_values = true)]
    pub fmax: Option<f64>,
    /// Print exactly one JSON object on stdout.
    #[arg(long)]
    pub json: bool,
    /// Run even a grid estimated to take very long.
    #[arg(long)]
    pub yes: bool,
}

#[derive(Args, Debug)]
pub struct SingularArgs {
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
    let (a, b) = s
        .split_once(':')
        .ok_or_else(|| format!("--{what} {s:?}: expected MIN:MAX, e.g. -1:0"))?;
    let num = |t: &str| finite(t, s, what);
    let (lo, hi) = (num(a)?, num(b)?);
    if lo > hi {
        return Err(format!("--{what} {s:?}: MIN {lo} is greater than MAX {hi}"));
    }
    Ok((lo, hi))
}

/// Parses "X,Y".
pub fn parse_point(s: &str, what: &str) -> Result<[f64; 2], String> {
    let (a, b) = s
        .split_once(',')
        .ok_or_else(|| format!("--{what} {s:?}: expected X,Y, e.g. -0.9,-0.9"))?;
    let num = |t: &str| finite(t, s, what);
    Ok([num(a)?, num(b)?])
}

/// One finite number of an option's value `s`, or an error naming it.
fn finite(t: &str, s: &str, what: &str) -> Result<f64, String> {
    t.trim()
        .parse::<f64>()
        .ok()
        .filter(|v| v.is_finite())
        .ok_or_else(|| format!("--{what} {s:?}: {t:?} is not a finite number"))
}
