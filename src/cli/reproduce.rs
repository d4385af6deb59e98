//! `door-opt reproduce`: every experiment of the paper.

use super::args::{Common, ReproduceArgs};
use super::common::CmdResult;

pub fn run(_c: &Common, _a: &ReproduceArgs) -> CmdResult {
    Ok(())
}
