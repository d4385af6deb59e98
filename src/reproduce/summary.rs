//! The summary of a reproduction: one row per result in the paper, with
//! the paper's value, ours, and the exact command that gives ours.

use serde::{Deserialize, Serialize};

/// One result.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct Row {
    /// Where in the paper: "Sec. V", "Remark 4", ...
    pub section: String,
    pub quantity: String,
    /// The paper's value, as printed there; None where it gives none or
    /// withholds it.
    pub paper: Option<String>,
    pub ours: String,
    /// The `door-opt` command that prints ours.
    pub command: String,
    /// Relative difference from the paper's number, where both are numbers.
    pub rel_diff: Option<f64>,
    /// The numbers behind `ours` at full precision, for the golden test.
    #[serde(default)]
    pub values: Vec<f64>,
    /// How to get `values[k]` from the CLI, for k < `checks.len()` (later
    /// values, if any, are derived from these and other rows).
    #[serde(default)]
    pub checks: Vec<Check>,
}

/// Where a number comes from: a `door-opt` command and the JSON pointer of
/// the number in that command's `--json` output.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct Check {
    pub command: String,
    pub pointer: String,
}

impl Row {
    pub fn new(
        section: &str,
        quantity: &str,
        paper: Option<&str>,
        ours: String,
        command: String,
    ) -> Row {
        Row {
            section: section.to_owned(),
            quantity: quantity.to_owned(),
            paper: paper.map(str::to_owned),
            ours,
            command,
            rel_diff: None,
            values: Vec::new(),
            checks: Vec::new(),
        }
    }

    /// The next values come from `command`'s JSON at these pointers.
    pub fn checked(mut self, command: &str, pointers: &[&str]) -> Row {
        self.checks.extend(pointers.iter().map(|p| Check {
            command: command.to_owned(),
            pointer: (*p).to_owned(),
        }));
        self
    }

    /// Attaches the full-precision numbers behind `ours`.
    pub fn values(mut self, v: impl Into<Vec<f64>>) -> Row {
        self.values = v.into();
        self
    }

    /// Records |ours − paper| / |paper| for a scalar pair.
    pub fn compared(mut self, ours: f64, paper: f64) -> Row {
        self.rel_diff = Some((ours - paper).abs() / paper.abs());
        self
    }
}

/// The whole summary.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct Summary {
    /// door-opt's version: the paper's models are built in, so it and
    /// `params` name everything the run used.
    pub version: String,
    pub params: String,
    pub evaluator: String,
    pub rows: Vec<Row>,
    pub elapsed_s: f64,
}

/// The summary as Markdown: a line on the run, then [`table`].
pub fn to_markdown(s: &Summary) -> String {
    format!(
        "# door-opt reproduce\n\nparams: {}; evaluator: {}; {:.2} s\n\n{}",
        s.params,
        s.evaluator,
        s.elapsed_s,
        table(s)
    )
}

/// The results table, exactly as README.md shows it between its
/// `<!-- results-table -->` markers.
pub fn table(s: &Summary) -> String {
    let mut out =
        "| section | quantity | paper | ours | command |\n|---|---|---|---|---|\n".to_owned();
    for r in &s.rows {
        let diff = r
            .rel_diff
            .map(|d| format!(" ({:.2} % off)", 100.0 * d))
            .unwrap_or_default();
        out += &format!(
            "| {} | {} | {} | {}{diff} | `{}` |\n",
            r.section,
            r.quantity,
            r.paper.as_deref().unwrap_or("—"),
            r.ours,
            r.command
        );
    }
    out
}
