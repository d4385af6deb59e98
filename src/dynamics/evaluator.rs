//! Which implementation of the dynamics a run uses, chosen at run time:
//! the generated or the hand-written two-link evaluator, or the generated
//! three-link rigid arm. Every command runs the one solve path on
//! whichever it is ([`with_evaluator!`]).

use door_params::{Grasp, ParamsFile};

use super::generated::GeneratedModel;
use super::handwritten::Handwritten;
use super::rigid_three::RigidThree;

/// Which implementation of the dynamics to run.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum EvaluatorKind {
    #[default]
    Generated,
    Handwritten,
}

/// An evaluator chosen at run time; the optimiser is generic, so each arm
/// of the match runs monomorphised code.
#[derive(Clone, Debug)]
pub enum Evaluator {
    Generated(GeneratedModel),
    Handwritten(Handwritten),
    /// Three links with a rigid grasp (the generated `nlink3`).
    RigidThree(RigidThree),
}

impl Evaluator {
    /// The evaluator of `kind` for the file's arm; Err says why there is
    /// none (the hand-written evaluator is the paper's two-link arm's).
    pub fn new(kind: EvaluatorKind, file: &ParamsFile) -> Result<Self, String> {
        let m = &file.mechanism;
        match (file.arm.n(), file.arm.grasp, kind) {
            (3, Grasp::Rigid { .. }, EvaluatorKind::Generated) => Ok(Evaluator::RigidThree(
                RigidThree::new(&file.arm, m, m.elbow),
            )),
            (3, Grasp::Rigid { .. }, EvaluatorKind::Handwritten) => Err(
                "the hand-written evaluator is the paper's two-link arm's; a three-link arm \
                 runs the generated nlink3, which the tests check against door::nlink, its \
                 hand-written reference"
                    .to_owned(),
            ),
            (_, _, EvaluatorKind::Generated) => {
                Ok(Evaluator::Generated(GeneratedModel::for_mechanism(m)))
            }
            (_, _, EvaluatorKind::Handwritten) => Ok(Evaluator::Handwritten(Handwritten::new(*m))),
        }
    }

    /// The two-link evaluator of `kind` for the mechanism `m`.
    pub fn two_link(kind: EvaluatorKind, m: &door_params::Mechanism) -> Self {
        match kind {
            EvaluatorKind::Generated => Evaluator::Generated(GeneratedModel::for_mechanism(m)),
            EvaluatorKind::Handwritten => Evaluator::Handwritten(Handwritten::new(*m)),
        }
    }

    /// Which implementation this is, for reports.
    pub fn name(&self) -> String {
        crate::with_evaluator!(self, d => super::arm::ArmModel::name(d))
    }

    /// The arm's joint count.
    pub fn joints(&self) -> usize {
        match self {
            Evaluator::RigidThree(_) => 3,
            _ => 2,
        }
    }
}

/// Runs `$body` with `$d` bound to the concrete evaluator (an
/// [`super::arm::ArmModel`] of its arm's joint count).
#[macro_export]
macro_rules! with_evaluator {
    ($ev:expr, $d:ident => $body:expr) => {
        match $ev {
            $crate::dynamics::evaluator::Evaluator::Generated($d) => $body,
            $crate::dynamics::evaluator::Evaluator::Handwritten($d) => $body,
            $crate::dynamics::evaluator::Evaluator::RigidThree($d) => $body,
        }
    };
}

/// Runs `$body` with `$d` bound to a two-link evaluator (a
/// [`super::Dynamics`], for the paper's Sec. VI analysis), or `$other`
/// for any other arm.
#[macro_export]
macro_rules! with_two_link {
    ($ev:expr, $d:ident => $body:expr, _ => $other:expr) => {
        match $ev {
            $crate::dynamics::evaluator::Evaluator::Generated($d) => $body,
            $crate::dynamics::evaluator::Evaluator::Handwritten($d) => $body,
            $crate::dynamics::evaluator::Evaluator::RigidThree(_) => $other,
        }
    };
}

/// Runs `$body` with `$models: Vec<&D>`, the concrete evaluators of `$evs`
/// (anything iterating over `&Evaluator`, all of one kind, as a sweep's
/// scenarios are: each picks its own generated module, or all run the
/// hand-written one, or all are the same three-link arm).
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
            Some(Ev::RigidThree(_)) => {
                let $models: Vec<_> = evs
                    .iter()
                    .filter_map(|e| match e {
                        Ev::RigidThree(r) => Some(r),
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
