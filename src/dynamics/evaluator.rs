//! Which implementation of the dynamics a run uses: the generated or the
//! hand-written one, chosen at run time.

use door_params::Mechanism;

use super::generated::GeneratedModel;
use super::handwritten::Handwritten;

/// Which implementation of the dynamics to run.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum EvaluatorKind {
    #[default]
    Generated,
    Handwritten,
}

/// An evaluator chosen at run time; the optimiser is generic, so each arm
/// of the match runs monomorphised code.
pub enum Evaluator {
    Generated(GeneratedModel),
    Handwritten(Handwritten),
}

impl Evaluator {
    pub fn new(kind: EvaluatorKind, m: &Mechanism) -> Self {
        match kind {
            EvaluatorKind::Generated => Evaluator::Generated(GeneratedModel::for_mechanism(m)),
            EvaluatorKind::Handwritten => Evaluator::Handwritten(Handwritten::new(*m)),
        }
    }
}

/// Runs `$body` with `$d` bound to the concrete evaluator.
#[macro_export]
macro_rules! with_evaluator {
    ($ev:expr, $d:ident => $body:expr) => {
        match $ev {
            $crate::dynamics::evaluator::Evaluator::Generated($d) => $body,
            $crate::dynamics::evaluator::Evaluator::Handwritten($d) => $body,
        }
    };
}

/// Runs `$body` with `$models: Vec<&D>`, the concrete evaluators of `$evs`
/// (anything iterating over `&Evaluator`, all of one kind, as a sweep's
/// scenarios are: each picks its own generated module, or all run the
/// hand-written one).
#[macro_export]
macro_rules! with_evaluators {
    ($evs:expr, $models:ident => $body:expr) => {{
        use $crate::dynamics::evaluator::Evaluator as Ev;
        let evs: Vec<&Ev> = $evs.into_iter().collect();
        match evs.first() {
            Some(Ev::Handwritten(_)) => {
                let $models: Vec<_> = evs
                    .iter()
                    .filter_map(|e| match e {
                        Ev::Handwritten(h) => Some(h),
                        _ => None,
                    })
                    .collect();
                assert_eq!($models.len(), evs.len(), "evaluators of one kind");
                $body
            }
            _ => {
                let $models: Vec<_> = evs
                    .iter()
                    .filter_map(|e| match e {
                        Ev::Generated(g) => Some(g),
                        _ => None,
                    })
                    .collect();
                assert_eq!($models.len(), evs.len(), "evaluators of one kind");
                $body
            }
        }
    }};
}
