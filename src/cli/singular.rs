//! `door-opt singular`: S, the VI-A check and the VI-B energy table.

use door::singular::{singular_report, to_text};

use super::args::{Common, SingularArgs};
use super::common::{CmdResult, Setup};

pub fn run(c: &Common, a: &SingularArgs) -> CmdResult {
    let setup = Setup::new(c)?;
    let f = &setup.source.file;
    let r = door::with_evaluator!(&setup.evaluator, d => singular_report(d, &f.mechanism, &f.task));
    if a.json {
        println!(
            "{}",
            serde_json::to_string(&r).unwrap_or_else(|_| "null".into())
        );
    } else {
        println!("{}", setup.describe());
        print!("{}", to_text(&r));
    }
    Ok(())
}
