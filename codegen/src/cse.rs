//! Common-subexpression elimination down to straight-line code, and the
//! operation counts before and after it.
//!
//! Hash-consing already merged equal subexpressions, so CSE is choosing
//! the live nodes of a function's outputs and listing them in arena order
//! (a valid evaluation order: children come first). "Before" counts the
//! operations of the same outputs written out as trees, each shared node
//! paid for at every use.

use crate::expr::{Arena, Id, Node};

/// One function as straight-line code: every live operation, in order.
pub struct Program {
    /// Live non-leaf nodes, each to become one `let`.
    pub steps: Vec<Id>,
    pub outputs: Vec<Id>,
}

/// Operation counts. Subtraction counts as an add and integer powers as
/// their multiplications; negation, min, max and signum are not counted.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct OpCounts {
    pub adds: f64,
    pub muls: f64,
    pub divs: f64,
    /// sin, cos, sqrt, atan2, acos.
    pub transcendental: f64,
}

impl OpCounts {
    fn of(node: Node) -> OpCounts {
        let mut c = OpCounts::default();
        match node {
            Node::Add(..) | Node::Sub(..) => c.adds = 1.0,
            Node::Mul(..) => c.muls = 1.0,
            Node::Div(..) => c.divs = 1.0,
            Node::Powi(_, n) => {
                c.muls = f64::from(n.unsigned_abs().saturating_sub(1));
                if n < 0 {
                    c.divs = 1.0;
                }
            }
            Node::Sin(_)
            | Node::Cos(_)
            | Node::Sqrt(_)
            | Node::Atan2(..)
            | Node::Acos(_)
            | Node::Tanh(_) => c.transcendental = 1.0,
            Node::Const(_)
            | Node::Var(_)
            | Node::Neg(_)
            | Node::Min(..)
            | Node::Max(..)
            | Node::Sign(_) => {}
        }
        c
    }

    fn plus(self, o: OpCounts) -> OpCounts {
        OpCounts {
            adds: self.adds + o.adds,
            muls: self.muls + o.muls,
            divs: self.divs + o.divs,
            transcendental: self.transcendental + o.transcendental,
        }
    }
}

impl Program {
    pub fn new(a: &Arena, outputs: &[Id]) -> Program {
        let live = a.cone(outputs);
        let steps = (0..a.len())
            .filter(|&i| live[i])
            .map(|i| Id(i as u32))
            .filter(|&id| !matches!(a.node(id), Node::Const(_) | Node::Var(_)))
            .collect();
        Program {
            steps,
            outputs: outputs.to_vec(),
        }
    }

    /// Counts of the emitted straight-line code.
    pub fn counts_after(&self, a: &Arena) -> OpCounts {
        self.steps.iter().fold(OpCounts::default(), |acc, &id| {
            acc.plus(OpCounts::of(a.node(id)))
        })
    }

    /// Counts of the outputs expanded as trees (f64, as they can exceed
    /// any integer type).
    pub fn counts_before(&self, a: &Arena) -> OpCounts {
        let live = a.cone(&self.outputs);
        let mut tree = vec![OpCounts::default(); a.len()];
        for i in 0..a.len() {
            if !live[i] {
                continue;
            }
            let node = a.node(Id(i as u32));
            tree[i] = node
                .children()
                .fold(OpCounts::of(node), |acc, c| acc.plus(tree[c.index()]));
        }
        self.outputs
            .iter()
            .fold(OpCounts::default(), |acc, o| acc.plus(tree[o.index()]))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sharing_is_counted_once_after_and_at_every_use_before() {
        let mut a = Arena::new();
        // s = sin(x·y) used twice: (s + s·s).
        let e = a
            .parse("(+ (sin (* x y)) (* (sin (* x y)) (sin (* x y))))")
            .unwrap();
        let p = Program::new(&a, &[e]);
        let after = p.counts_after(&a);
        let before = p.counts_before(&a);
        // After: x·y, sin, s² (one mul), +.
        assert_eq!(
            (after.adds, after.muls, after.transcendental),
            (1.0, 2.0, 1.0)
        );
        // Before: the tree (+ s (powi s 2)) repeats s, i.e. x·y and sin, twice.
        assert_eq!(
            (before.adds, before.muls, before.transcendental),
            (1.0, 3.0, 2.0)
        );
    }
}
