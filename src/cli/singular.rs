//! `door-opt singular`: S, the VI-A check and the VI-B energy table.

use door::singular::{singular_report, to_text};

use anyhow::anyhow;

use super::args::{Common, SingularArgs};
use super::common::{usage, CmdResult, Setup};

pub fn run(c: &Common, a: &SingularArgs) -> CmdResult {
    let setup = Setup::new(c)?;
    let f = &setup.source.file;
    let r = door::with_two_link!(&setup.evaluator, d => singular_report(d, &f.mechanism, &f.task), _ => {
        return Err(usage(anyhow!(
            "{}: Sec. VI (the singular location S, the VI-A check, the VI-B energies) is the \
             paper's analysis of its two-link arm and does not apply to this {}-link arm \
             with a rigid grasp. Its chain is singular where links 1-2 stretch or fold; \
             `door-opt grid` reports such bases as `singular`, with the rest-enforced cost \
             where their singular ends allow one (docs/nlink.md)",
            setup.source.origin,
            f.arm.n()
        )))
    });
    if a.json {
        // The report, with what `--params` needs to re-run it.
        let mut v = serde_json::to_value(&r).unwrap_or(serde_json::Value::Null);
        door::base::merge_json(
            &mut v,
            serde_json::json!({
                "version": env!("CARGO_PKG_VERSION"),
                "params": setup.source.origin,
                "params_sha256": setup.source.sha256,
                door::params::RESOLVED_KEY: setup.options.resolved_table(&setup.source),
                "evaluator": setup.evaluator_name(),
            }),
        );
        println!("{v}");
    } else {
        println!("{}", setup.describe());
        print!("{}", to_text(&r));
    }
    Ok(())
}
