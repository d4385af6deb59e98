//! `door-opt plot`: redraw the figures from DIR/*.json.

use super::args::PlotArgs;
use super::common::CmdResult;

pub fn run(_a: &PlotArgs) -> CmdResult {
    Ok(())
}
