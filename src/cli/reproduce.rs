//! `door-opt reproduce`: every experiment of the paper, written to DIR.

use anyhow::Context;

use door::io::write_atomic;
use door::reproduce::{reproduce, summary::to_markdown};

use super::args::{Common, ReproduceArgs};
use super::common::{runtime, CmdResult, Setup};

pub fn run(c: &Common, a: &ReproduceArgs) -> CmdResult {
    let setup = Setup::new(c)?;
    let kind = super::common::evaluator_kind(c);
    let r = reproduce(kind, setup.options);
    let dir = &a.out;
    let write = |name: &str, bytes: Vec<u8>| {
        let path = dir.join(name);
        write_atomic(&path, &bytes).with_context(|| format!("writing {}", path.display()))
    };
    let json = |v: &dyn erased::Json| v.to_json();
    write("summary.json", json(&r.summary)).map_err(runtime)?;
    write("summary.md", to_markdown(&r.summary).into_bytes()).map_err(runtime)?;
    write("figures.json", json(&r.figures)).map_err(runtime)?;
    write("results.json", json(&r)).map_err(runtime)?;
    let files = door::figures::draw_all_at(&r.figures, &dir.join("figures"), a.scale)
        .context("drawing the figures")
        .map_err(runtime)?;
    print!("{}", to_markdown(&r.summary));
    println!(
        "\nwrote {}/summary.{{json,md}}, figures.json, results.json and {} figure files in {}/figures",
        dir.display(),
        files.len(),
        dir.display()
    );
    Ok(())
}

/// JSON of anything serialisable; serde_json writes no NaN (it emits null).
mod erased {
    pub trait Json {
        fn to_json(&self) -> Vec<u8>;
    }
    impl<T: serde::Serialize> Json for T {
        fn to_json(&self) -> Vec<u8> {
            serde_json::to_vec_pretty(self)
                .unwrap_or_else(|e| format!("{{\"error\": \"{e}\"}}").into_bytes())
        }
    }
}
