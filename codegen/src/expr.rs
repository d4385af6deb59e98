//! The expression arena: a hash-consed DAG of f64 expressions, with the
//! construction-time simplifier (see [`crate::simplify`]) applied on insert.
//!
//! Invariant (as egg's `RecExpr`): `nodes` is in topological order, children
//! always before parents, because a node can only name ids that already
//! exist. For `x*y + sin(x)` built as
//! `let s = a.sin(x); let m = a.mul(x, y); a.add(m, s)` the arena is
//!
//! ```text
//! 0: Var(x)   1: Var(y)   2: Sin(0)   3: Mul(0, 1)   4: Add(2, 3)
//! ```
//!
//! and building `x*y` again returns `Id(3)`: the hash-consing is what makes
//! common-subexpression elimination mostly free. Every pass walks ids in
//! increasing order and never needs recursion.

use std::collections::HashMap;
use std::fmt::Write as _;

/// Index of a node in an [`Arena`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct Id(pub u32);

impl Id {
    pub fn index(self) -> usize {
        self.0 as usize
    }
}

/// One operation. The set is closed: every pass is a `match` over it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Node {
    /// A constant, stored as its bits so that nodes can be hashed.
    Const(u64),
    /// A named input; the name lives in [`Arena::var_name`].
    Var(u32),
    Add(Id, Id),
    Sub(Id, Id),
    Mul(Id, Id),
    Div(Id, Id),
    Neg(Id),
    /// Integer power, emitted as repeated multiplication.
    Powi(Id, i32),
    Sin(Id),
    Cos(Id),
    Sqrt(Id),
    /// atan2(y, x).
    Atan2(Id, Id),
    Acos(Id),
    /// tanh, for the smoothed dry friction of the door's hinge.
    Tanh(Id),
    Min(Id, Id),
    Max(Id, Id),
    /// f64::signum: +1 for +0 and positive, −1 for −0 and negative. Only
    /// derivatives of `Min`/`Max` use it, to stay branch-free.
    Sign(Id),
}

impl Node {
    /// Children, in operand order.
    pub fn children(&self) -> impl Iterator<Item = Id> {
        let (a, b) = match *self {
            Node::Const(_) | Node::Var(_) => (None, None),
            Node::Neg(a)
            | Node::Powi(a, _)
            | Node::Sin(a)
            | Node::Cos(a)
            | Node::Sqrt(a)
            | Node::Acos(a)
            | Node::Tanh(a)
            | Node::Sign(a) => (Some(a), None),
            Node::Add(a, b)
            | Node::Sub(a, b)
            | Node::Mul(a, b)
            | Node::Div(a, b)
            | Node::Atan2(a, b)
            | Node::Min(a, b)
            | Node::Max(a, b) => (Some(a), Some(b)),
        };
        a.into_iter().chain(b)
    }
}

/// The arena. Nodes are only ever added, so ids stay valid.
#[derive(Default)]
pub struct Arena {
    nodes: Vec<Node>,
    /// Hash-consing table. Only looked up, never iterated, so its order
    /// cannot reach any output.
    dedup: HashMap<Node, Id>,
    var_names: Vec<String>,
    var_ids: HashMap<String, u32>,
}

impl Arena {
    pub fn new() -> Self {
        Self::default()
    }

    pub fn len(&self) -> usize {
        self.nodes.len()
    }

    pub fn is_empty(&self) -> bool {
        self.nodes.is_empty()
    }

    pub fn node(&self, id: Id) -> Node {
        self.nodes[id.index()]
    }

    pub fn var_name(&self, var: u32) -> &str {
        &self.var_names[var as usize]
    }

    /// The constant value of `id`, if it is a constant.
    pub fn as_const(&self, id: Id) -> Option<f64> {
        match self.node(id) {
            Node::Const(bits) => Some(f64::from_bits(bits)),
            _ => None,
        }
    }

    /// Inserts `node` as is (no simplification), reusing an equal node.
    pub(crate) fn intern(&mut self, node: Node) -> Id {
        if let Some(&id) = self.dedup.get(&node) {
            return id;
        }
        for child in node.children() {
            assert!(child.index() < self.nodes.len(), "child after parent");
        }
        let id = Id(u32::try_from(self.nodes.len()).expect("arena overflow"));
        self.nodes.push(node);
        self.dedup.insert(node, id);
        id
    }

    /// The variable called `name`, created on first use.
    pub fn var(&mut self, name: &str) -> Id {
        let index = match self.var_ids.get(name) {
            Some(&i) => i,
            None => {
                let i = u32::try_from(self.var_names.len()).expect("too many variables");
                self.var_names.push(name.to_owned());
                self.var_ids.insert(name.to_owned(), i);
                i
            }
        };
        self.intern(Node::Var(index))
    }

    /// The variable index of `id`, if `id` is a variable.
    pub fn as_var(&self, id: Id) -> Option<u32> {
        match self.node(id) {
            Node::Var(v) => Some(v),
            _ => None,
        }
    }

    pub fn constant(&mut self, value: f64) -> Id {
        // One zero: −0 and +0 compare equal and fold the same way.
        let value = if value == 0.0 { 0.0 } else { value };
        self.intern(Node::Const(value.to_bits()))
    }

    /// Marks the nodes that `roots` depend on; `live[i]` is true for node i.
    pub fn cone(&self, roots: &[Id]) -> Vec<bool> {
        let mut live = vec![false; self.nodes.len()];
        for r in roots {
            live[r.index()] = true;
        }
        for i in (0..self.nodes.len()).rev() {
            if live[i] {
                for c in self.nodes[i].children() {
                    live[c.index()] = true;
                }
            }
        }
        live
    }

    /// S-expression text of `id`, e.g. `(+ x (* 2 y))`; shared nodes are
    /// printed in full each time (tests and debugging only).
    pub fn display(&self, id: Id) -> String {
        let mut out = String::new();
        self.write_sexpr(id, &mut out);
        out
    }

    fn write_sexpr(&self, id: Id, out: &mut String) {
        let (op, args): (&str, Vec<Id>) = match self.node(id) {
            Node::Const(bits) => {
                let _ = write!(out, "{}", f64::from_bits(bits));
                return;
            }
            Node::Var(v) => {
                out.push_str(self.var_name(v));
                return;
            }
            Node::Powi(a, n) => {
                out.push_str("(powi ");
                self.write_sexpr(a, out);
                let _ = write!(out, " {n})");
                return;
            }
            Node::Add(a, b) => ("+", vec![a, b]),
            Node::Sub(a, b) => ("-", vec![a, b]),
            Node::Mul(a, b) => ("*", vec![a, b]),
            Node::Div(a, b) => ("/", vec![a, b]),
            Node::Neg(a) => ("neg", vec![a]),
            Node::Sin(a) => ("sin", vec![a]),
            Node::Cos(a) => ("cos", vec![a]),
            Node::Sqrt(a) => ("sqrt", vec![a]),
            Node::Atan2(a, b) => ("atan2", vec![a, b]),
            Node::Acos(a) => ("acos", vec![a]),
            Node::Tanh(a) => ("tanh", vec![a]),
            Node::Min(a, b) => ("min", vec![a, b]),
            Node::Max(a, b) => ("max", vec![a, b]),
            Node::Sign(a) => ("sign", vec![a]),
        };
        out.push('(');
        out.push_str(op);
        for a in args {
            out.push(' ');
            self.write_sexpr(a, out);
        }
        out.push(')');
    }

    /// Parses the s-expression syntax of [`Arena::display`], building
    /// through the simplifying constructors. Tests use it for tables.
    pub fn parse(&mut self, text: &str) -> Result<Id, String> {
        let tokens: Vec<String> = text
            .replace('(', " ( ")
            .replace(')', " ) ")
            .split_whitespace()
            .map(str::to_owned)
            .collect();
        let mut pos = 0;
        let id = self.parse_at(&tokens, &mut pos)?;
        if pos != tokens.len() {
            return Err(format!("trailing input after {text:?}"));
        }
        Ok(id)
    }

    fn parse_at(&mut self, t: &[String], pos: &mut usize) -> Result<Id, String> {
        let tok = t.get(*pos).ok_or("unexpected end")?.clone();
        *pos += 1;
        if tok != "(" {
            return Ok(match tok.parse::<f64>() {
                Ok(v) => self.constant(v),
                Err(_) => self.var(&tok),
            });
        }
        let op = t.get(*pos).ok_or("unexpected end")?.clone();
        *pos += 1;
        if op == "powi" {
            let a = self.parse_at(t, pos)?;
            let n: i32 = t
                .get(*pos)
                .and_then(|s| s.parse().ok())
                .ok_or("powi needs an integer exponent")?;
            *pos += 1;
            self.expect_close(t, pos)?;
            return Ok(self.powi(a, n));
        }
        let mut args = Vec::new();
        while t.get(*pos).map(String::as_str) != Some(")") {
            args.push(self.parse_at(t, pos)?);
        }
        self.expect_close(t, pos)?;
        let id = match (op.as_str(), args.as_slice()) {
            ("+", &[a, b]) => self.add(a, b),
            ("-", &[a, b]) => self.sub(a, b),
            ("*", &[a, b]) => self.mul(a, b),
            ("/", &[a, b]) => self.div(a, b),
            ("neg", &[a]) => self.neg(a),
            ("sin", &[a]) => self.sin(a),
            ("cos", &[a]) => self.cos(a),
            ("sqrt", &[a]) => self.sqrt(a),
            ("atan2", &[a, b]) => self.atan2(a, b),
            ("acos", &[a]) => self.acos(a),
            ("tanh", &[a]) => self.tanh(a),
            ("min", &[a, b]) => self.min(a, b),
            ("max", &[a, b]) => self.max(a, b),
            ("sign", &[a]) => self.sign(a),
            _ => return Err(format!("bad form ({op} …) with {} operands", args.len())),
        };
        Ok(id)
    }

    fn expect_close(&self, t: &[String], pos: &mut usize) -> Result<(), String> {
        if t.get(*pos).map(String::as_str) == Some(")") {
            *pos += 1;
            Ok(())
        } else {
            Err("expected )".into())
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hash_consing_shares_equal_nodes() {
        let mut a = Arena::new();
        let x = a.var("x");
        let y = a.var("y");
        let m1 = a.mul(x, y);
        let m2 = a.mul(y, x);
        assert_eq!(m1, m2, "commutative operands are ordered, then shared");
        let s = a.sin(x);
        let e = a.add(m1, s);
        assert_eq!(a.display(e), "(+ (* x y) (sin x))");
        // Children before parents.
        for i in 0..a.len() {
            for c in a.node(Id(i as u32)).children() {
                assert!(c.0 < i as u32);
            }
        }
    }

    #[test]
    fn parse_round_trips() {
        let mut a = Arena::new();
        let e = a.parse("(+ (sin x) (powi y 3))").unwrap();
        assert_eq!(a.display(e), "(+ (sin x) (powi y 3))");
        assert!(a.parse("(+ x)").is_err());
        assert!(a.parse("(+ x y").is_err());
    }
}
