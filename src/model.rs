//! Which model and evaluator a run uses: the params file (the paper's,
//! built in, by default) and the generated or hand-written dynamics.

use std::path::{Path, PathBuf};

use codegen::params::{self, ParamsError, ParamsFile};

use crate::generated_model::GeneratedModel;
use crate::handwritten::Handwritten;

/// The paper's params file, built into the binary.
pub const PAPER_TOML: &str = include_str!("../params/paper.toml");
/// The light-door params file (Remark 5), built into the binary.
pub const LIGHT_DOOR_TOML: &str = include_str!("../params/light-door.toml");

/// Which implementation of the dynamics to run.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum EvaluatorKind {
    #[default]
    Generated,
    Handwritten,
}

/// A loaded params file and where it came from.
#[derive(Clone, Debug)]
pub struct ModelSource {
    pub file: ParamsFile,
    /// The path, or "built-in params/paper.toml".
    pub origin: String,
}

impl ModelSource {
    /// The paper's model, built in.
    pub fn paper() -> Self {
        Self::builtin(PAPER_TOML, "params/paper.toml")
    }

    /// The light-door model, built in.
    pub fn light_door() -> Self {
        Self::builtin(LIGHT_DOOR_TOML, "params/light-door.toml")
    }

    fn builtin(text: &str, name: &str) -> Self {
        let file = params::parse(text, Path::new(name)).expect("built-in params file is valid");
        ModelSource {
            file,
            origin: format!("built-in {name}"),
        }
    }

    /// Loads `path`, or the built-in paper model when `None`.
    pub fn load(path: Option<&PathBuf>) -> Result<Self, ParamsError> {
        match path {
            None => Ok(Self::paper()),
            Some(p) => Ok(ModelSource {
                file: params::load(p)?,
                origin: p.display().to_string(),
            }),
        }
    }
}

/// An evaluator chosen at runtime; the optimiser is generic, so each arm
/// of the match runs monomorphised code.
pub enum Evaluator {
    Generated(GeneratedModel),
    Handwritten(Handwritten),
}

impl Evaluator {
    pub fn new(kind: EvaluatorKind, src: &ModelSource) -> Self {
        let m = src.file.mechanism;
        match kind {
            EvaluatorKind::Generated => Evaluator::Generated(GeneratedModel::for_mechanism(&m)),
            EvaluatorKind::Handwritten => Evaluator::Handwritten(Handwritten::new(m)),
        }
    }
}

/// Runs `$body` with `$d` bound to the concrete evaluator.
#[macro_export]
macro_rules! with_evaluator {
    ($ev:expr, $d:ident => $body:expr) => {
        match $ev {
            $crate::model::Evaluator::Generated($d) => $body,
            $crate::model::Evaluator::Handwritten($d) => $body,
        }
    };
}
