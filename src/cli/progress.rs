//! How long a grid or sweep will take, and its progress bar: shared by
//! `grid` and `sweep`, so that neither reaches into the other.

use std::io::IsTerminal;
use std::time::Instant;

use indicatif::{ProgressBar, ProgressStyle};

use door::base::BaseSolver;
use door::dynamics::arm::ArmModel;
use door::search::GridSpec;

/// Grids estimated to run longer than this need `--yes`.
pub const LONG_RUN_S: f64 = 600.0;

pub fn progress_bar(n: u64) -> ProgressBar {
    if !std::io::stderr().is_terminal() {
        return ProgressBar::hidden();
    }
    let bar = ProgressBar::new(n);
    if let Ok(style) = ProgressStyle::with_template("{bar:40} {pos}/{len} base points, eta {eta}") {
        bar.set_style(style);
    }
    bar
}

/// Seconds `solves` solves would take, from a few timed solves spread over
/// the grid (no point list is built); 0 for up to 2000 solves.
pub fn estimate_seconds<D: ArmModel<N>, const N: usize>(
    opt: &BaseSolver<'_, D, N>,
    spec: &GridSpec,
    solves: usize,
) -> f64 {
    if solves <= 2000 {
        return 0.0;
    }
    let Ok((nx, ny)) = spec.shape() else {
        return 0.0;
    };
    let (n, probes) = (nx * ny, 8);
    let start = Instant::now();
    for k in 0..probes {
        let flat = k * (n - 1) / (probes - 1);
        opt.solve_at(spec.point(flat % nx, flat / nx), None);
    }
    let per = start.elapsed().as_secs_f64() / probes as f64;
    per * solves as f64 / rayon::current_num_threads() as f64
}
