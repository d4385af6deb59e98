//! `door-opt plot`: redraw the figures from DIR/figures.json alone.

use anyhow::Context;

use door::figures::{draw_all_at, FigureSet};

use super::args::PlotArgs;
use super::common::{runtime, usage, CmdResult};

pub fn run(a: &PlotArgs) -> CmdResult {
    let path = a.out.join("figures.json");
    let text = std::fs::read_to_string(&path)
        .with_context(|| {
            format!(
                "reading {} (run `door-opt reproduce --out {}` first)",
                path.display(),
                a.out.display()
            )
        })
        .map_err(usage)?;
    let set: FigureSet = serde_json::from_str(&text)
        .with_context(|| format!("{}: not a figure set", path.display()))
        .map_err(usage)?;
    let files = draw_all_at(&set, &a.out.join("figures"), a.scale)
        .context("drawing the figures")
        .map_err(runtime)?;
    println!(
        "redrew {} figure files in {}",
        files.len(),
        a.out.join("figures").display()
    );
    Ok(())
}
