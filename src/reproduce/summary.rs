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
        }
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
    pub params: String,
    pub evaluator: String,
    pub rows: Vec<Row>,
    pub elapsed_s: f64,
}

/// The summary as a Markdown table.
pub fn to_markdown(s: &Summary) -> String {
    let mut out = format!(
        "# door-opt reproduce\n\nparams: {}; evaluator: {}; {:.2} s\n\n",
        s.params, s.evaluator, s.elapsed_s
    );
    out +=
        "| section | quantity | paper | ours | rel. diff | command |\n|---|---|---|---|---|---|\n";
    for r in &s.rows {
        let diff = r
            .rel_diff
            .map(|d| format!("{:.2} %", 100.0 * d))
            .unwrap_or_default();
        out += &format!(
            "| {} | {} | {} | {} | {} | `{}` |\n",
            r.section,
            r.quantity,
            r.paper.as_deref().unwrap_or("—"),
            r.ours,
            diff,
            r.command
        );
    }
    out
}
