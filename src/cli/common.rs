//! What every command shares: loading the model, choosing the evaluator,
//! exit codes.

use anyhow::anyhow;

use door::base::Options;
use door::dynamics::evaluator::{Evaluator, EvaluatorKind};
use door::motion::SplineKind;
use door::params::Source;

use super::args::{Common, EvaluatorArg, SplineArg};

/// An error and its exit code: 1 runtime failure, 2 bad usage or input.
#[derive(Debug)]
pub struct Failure {
    pub error: anyhow::Error,
    pub code: u8,
}

pub type CmdResult = Result<(), Failure>;

/// Bad usage or input: exit code 2.
pub fn usage(e: impl Into<anyhow::Error>) -> Failure {
    Failure {
        error: e.into(),
        code: 2,
    }
}

/// A runtime failure: exit code 1.
pub fn runtime(e: impl Into<anyhow::Error>) -> Failure {
    Failure {
        error: e.into(),
        code: 1,
    }
}

/// The model, evaluator and optimiser options a command runs with.
pub struct Setup {
    pub source: Source,
    pub evaluator: Evaluator,
    pub options: Options,
}

impl Setup {
    pub fn new(c: &Common) -> Result<Setup, Failure> {
        let source = Source::load(c.params.as_deref()).map_err(usage)?;
        let kind = match c.evaluator {
            EvaluatorArg::Generated => EvaluatorKind::Generated,
            EvaluatorArg::Handwritten => EvaluatorKind::Handwritten,
        };
        let evaluator = Evaluator::new(kind, &source.file.mechanism);
        let options = Options {
            kind: match c.spline {
                SplineArg::Quintic => SplineKind::Quintic,
                SplineArg::Cubic => SplineKind::Cubic,
            },
            ..Options::default()
        };
        Ok(Setup {
            source,
            evaluator,
            options,
        })
    }

    /// "model from <origin>, evaluator <name>".
    pub fn describe(&self) -> String {
        let name = door::with_evaluator!(&self.evaluator, d => door::dynamics::Kernel::name(d));
        format!("params: {}; evaluator: {name}", self.source.origin)
    }
}

/// A force limit from the command line: positive and finite.
pub fn check_fmax(fmax: Option<f64>) -> Result<Option<f64>, Failure> {
    match fmax {
        Some(f) if !(f.is_finite() && f > 0.0) => Err(usage(anyhow!(
            "--fmax {f}: the force limit must be a positive number of newtons"
        ))),
        other => Ok(other),
    }
}
