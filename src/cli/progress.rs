//! How long a grid or sweep will take, and its progress bar: shared by
//! `grid` and `sweep`, so that neither reaches into the other.

use std::io::IsTerminal;
use std::time::Instant;

use indicatif::{ProgressBar, ProgressStyle};

use door::dynamics::reach::Reachability;
use door::dynamics::Base;
use door::search::estimate::{estimate, reach_stratum, Probing};
use door::search::GridSpec;

/// Grids estimated to run longer than this need `--yes`.
pub const LONG_RUN_S: f64 = 600.0;

/// A bar with the count and the time left, on stderr when it is a terminal.
pub fn progress_bar(n: u64) -> ProgressBar {
    if !std::io::stderr().is_terminal() {
        return ProgressBar::hidden();
    }
    let bar = ProgressBar::new(n);
    let template = "{bar:24} {human_pos}/{human_len} solves, {elapsed} in, ETA {eta}";
    if let Ok(style) = ProgressStyle::with_template(template) {
        bar.set_style(style);
    }
    bar
}

/// Seconds the grid `spec` would take with `per_point` solves at each
/// point (a sweep's scenarios), from timed probes `solve(k, base)` spread
/// over the grid's reach strata ([`door::search::estimate`]); 0 for up to
/// 2000 solves.
pub fn estimate_seconds(
    spec: &GridSpec,
    per_point: usize,
    reach: &Reachability,
    solve: impl Fn(usize, Base) + Sync,
) -> f64 {
    let solves = spec.count().unwrap_or(0).saturating_mul(per_point);
    if solves <= 2000 {
        return 0.0;
    }
    let timed = |k: usize, b: Base| {
        let start = Instant::now();
        solve(k, b);
        start.elapsed().as_secs_f64()
    };
    let threads = rayon::current_num_threads();
    let stratum = |b: Base| reach_stratum(reach, b);
    // The estimate only has to be sharp near the limit.
    let probing = Probing {
        settle_s: Some(LONG_RUN_S / 10.0),
        ..Probing::default()
    };
    let e = estimate(spec, per_point, threads, probing, stratum, timed);
    e.map_or(0.0, |e| e.seconds)
}

/// A duration for a message: seconds, minutes or hours.
pub fn human(s: f64) -> String {
    if s > 3600.0 {
        format!("{:.1} hours", s / 3600.0)
    } else if s >= 60.0 {
        format!("{:.0} minutes", s / 60.0)
    } else {
        format!("{s:.0} seconds")
    }
}
