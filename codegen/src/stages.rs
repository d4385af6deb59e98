//! Stages of a batched function: LLVM vectorises a lane loop only if every
//! call in it has a vector form, and libm's `tanh`, `atan2` and `acos` have
//! none (sin, cos and sqrt are LLVM intrinsics). So a batched function is
//! cut at those calls: stage s is one lane loop, and the opaque calls that
//! stage s needs run in their own loop before it, one libm call per lane,
//! with the same bits as the scalar function.
//!
//! An opaque call sits at 1 + the latest stage of its arguments; every
//! other step as late as its users allow (so that few values cross
//! stages, and none when the function has no opaque call).

use crate::expr::{Arena, Id, Node};

/// libm calls without a vector form.
pub fn is_opaque(node: Node) -> bool {
    matches!(node, Node::Tanh(_) | Node::Atan2(..) | Node::Acos(_))
}

/// The stage of every step (`steps` in topological order), and the number
/// of stages.
pub fn assign(a: &Arena, steps: &[Id], outputs: &[Id]) -> (Vec<usize>, usize) {
    let mut at = vec![None; a.len()];
    for (i, &id) in steps.iter().enumerate() {
        at[id.index()] = Some(i);
    }
    let pos = |id: Id| at[id.index()];
    // Earliest: opaque calls after their arguments' stage.
    let mut early = vec![0usize; steps.len()];
    for (i, &id) in steps.iter().enumerate() {
        let node = a.node(id);
        let args = node.children().filter_map(pos).map(|c| early[c]).max();
        early[i] = args.unwrap_or(0) + usize::from(is_opaque(node));
    }
    let last = early.iter().copied().max().unwrap_or(0);
    // Latest for other steps: before an opaque user's stage, at most
    // every other user's, and the last stage for outputs.
    let mut stage = vec![usize::MAX; steps.len()];
    for (i, &id) in steps.iter().enumerate().rev() {
        if is_opaque(a.node(id)) {
            stage[i] = early[i];
        } else if outputs.contains(&id) || stage[i] == usize::MAX {
            stage[i] = stage[i].min(last);
        }
        let bound = if is_opaque(a.node(id)) {
            stage[i] - 1
        } else {
            stage[i]
        };
        for c in a.node(id).children().filter_map(pos) {
            stage[c] = stage[c].min(bound);
        }
    }
    (stage, last + 1)
}
