//! `door-opt singular`: S, the VI-A check and the VI-B energy table.

use super::args::{Common, SingularArgs};
use super::common::CmdResult;

pub fn run(_c: &Common, _a: &SingularArgs) -> CmdResult {
    Ok(())
}
