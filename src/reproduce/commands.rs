//! The `door-opt` commands the summary's rows name, spelled exactly as
//! they run (the tests run every one).

use crate::dynamics::Base;
use crate::search::GridSpec;

/// The light-door params file, as the commands name it (from the
/// repository's root).
pub const LIGHT: &str = "--params params/light-door.toml ";
/// The paper's model with its printed i1 = 0.130.
pub const PRINTED_I1: &str = "params/variants/paper-i1-0.130.toml";
/// The Sec. V base where the paper reports J.
pub const PAPER_BASE: Base = [-0.911, -0.911];

pub fn point(p: Base) -> String {
    format!("({:.4}, {:.4})", p[0], p[1])
}

/// `door-opt [prefix]grid` for exactly this grid (bounds as they are).
pub fn grid_command(prefix: &str, s: &GridSpec, suffix: &str) -> String {
    format!(
        "door-opt {prefix}grid --x={}:{} --y={}:{} --step {}{suffix}",
        s.x.0, s.x.1, s.y.0, s.y.1, s.step
    )
}

/// `door-opt [prefix]optimize --base=X,Y[suffix]`, the base exactly.
pub fn optimize_command(prefix: &str, b: Base, suffix: &str) -> String {
    format!("door-opt {prefix}optimize --base={},{}{suffix}", b[0], b[1])
}
