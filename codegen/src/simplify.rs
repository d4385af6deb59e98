//! The simplifying constructors of [`Arena`]: every node is built through
//! one of these, so constant folding and the local identities below apply
//! everywhere, with no separate rewrite pass.
//!
//! Only identities that hold for all finite operands are used, so the
//! simplified expression is the same real function. Two of them (`0·x = 0`,
//! `x/x = 1`) are not IEEE-exact when x is infinite or NaN; they are the
//! usual symbolic conventions and only ever meet finite values here.
//! Reassociation is limited to folding two constants (`c1·(c2·x)`), which
//! changes a result by at most a rounding of the constant.

use crate::expr::{Arena, Id, Node};

impl Arena {
    fn is(&self, id: Id, v: f64) -> bool {
        self.as_const(id) == Some(v)
    }

    /// Canonical operand order for commutative operations: constants first,
    /// then by id, so that `x*y` and `y*x` are one node.
    fn ordered(&self, a: Id, b: Id) -> (Id, Id) {
        let key = |id: Id| (self.as_const(id).is_none(), id);
        if key(a) <= key(b) {
            (a, b)
        } else {
            (b, a)
        }
    }

    fn neg_of(&self, id: Id) -> Option<Id> {
        match self.node(id) {
            Node::Neg(x) => Some(x),
            _ => None,
        }
    }

    pub fn add(&mut self, a: Id, b: Id) -> Id {
        if let (Some(x), Some(y)) = (self.as_const(a), self.as_const(b)) {
            return self.constant(x + y);
        }
        if self.is(a, 0.0) {
            return b;
        }
        if self.is(b, 0.0) {
            return a;
        }
        if let Some(y) = self.neg_of(b) {
            return self.sub(a, y);
        }
        if let Some(x) = self.neg_of(a) {
            return self.sub(b, x);
        }
        // x + (−c) reads better, and counts the same, as x − c.
        if let Some(c) = self.as_const(b).filter(|c| *c < 0.0) {
            let c = self.constant(-c);
            return self.sub(a, c);
        }
        if let Some(c) = self.as_const(a).filter(|c| *c < 0.0) {
            let c = self.constant(-c);
            return self.sub(b, c);
        }
        if a == b {
            let two = self.constant(2.0);
            return self.mul(two, a);
        }
        let (a, b) = self.ordered(a, b);
        self.intern(Node::Add(a, b))
    }

    pub fn sub(&mut self, a: Id, b: Id) -> Id {
        if let (Some(x), Some(y)) = (self.as_const(a), self.as_const(b)) {
            return self.constant(x - y);
        }
        if self.is(b, 0.0) {
            return a;
        }
        if self.is(a, 0.0) {
            return self.neg(b);
        }
        if a == b {
            return self.constant(0.0);
        }
        if let Some(y) = self.neg_of(b) {
            return self.add(a, y);
        }
        if let Some(x) = self.neg_of(a) {
            let s = self.add(x, b);
            return self.neg(s);
        }
        if let Some(c) = self.as_const(b).filter(|c| *c < 0.0) {
            let c = self.constant(-c);
            return self.add(a, c);
        }
        self.intern(Node::Sub(a, b))
    }

    pub fn mul(&mut self, a: Id, b: Id) -> Id {
        let (a, b) = self.ordered(a, b);
        if let (Some(x), Some(y)) = (self.as_const(a), self.as_const(b)) {
            return self.constant(x * y);
        }
        if let Some(c) = self.as_const(a) {
            if c == 0.0 {
                return a;
            }
            if c == 1.0 {
                return b;
            }
            if c == -1.0 {
                return self.neg(b);
            }
            if c < 0.0 {
                // Keep signs outside: (−c)·x = −(c·x) shares c·x.
                let pos = self.constant(-c);
                let m = self.mul(pos, b);
                return self.neg(m);
            }
            // c1·(c2·x) = (c1c2)·x.
            if let Node::Mul(inner_a, inner_b) = self.node(b) {
                if let Some(c2) = self.as_const(inner_a) {
                    let k = self.constant(c * c2);
                    return self.mul(k, inner_b);
                }
            }
        }
        match (self.neg_of(a), self.neg_of(b)) {
            (Some(x), Some(y)) => return self.mul(x, y),
            (Some(x), None) => {
                let m = self.mul(x, b);
                return self.neg(m);
            }
            (None, Some(y)) => {
                let m = self.mul(a, y);
                return self.neg(m);
            }
            (None, None) => {}
        }
        if a == b {
            return self.powi(a, 2);
        }
        if let Node::Powi(x, n) = self.node(b) {
            if x == a && n > 0 {
                return self.powi(x, n + 1);
            }
        }
        if let Node::Powi(x, n) = self.node(a) {
            if x == b && n > 0 {
                return self.powi(x, n + 1);
            }
        }
        self.intern(Node::Mul(a, b))
    }

    pub fn div(&mut self, a: Id, b: Id) -> Id {
        if let (Some(x), Some(y)) = (self.as_const(a), self.as_const(b)) {
            if y != 0.0 {
                return self.constant(x / y);
            }
        }
        if self.is(a, 0.0) && !self.is(b, 0.0) {
            return a;
        }
        if self.is(b, 1.0) {
            return a;
        }
        if self.is(b, -1.0) {
            return self.neg(a);
        }
        if a == b {
            return self.constant(1.0);
        }
        if let Some(x) = self.neg_of(a) {
            let d = self.div(x, b);
            return self.neg(d);
        }
        if let Some(y) = self.neg_of(b) {
            let d = self.div(a, y);
            return self.neg(d);
        }
        // Dividing by a power of two is exactly multiplying by its inverse.
        if let Some(c) = self.as_const(b) {
            let inv = 1.0 / c;
            if c.is_finite() && inv.is_finite() && inv * c == 1.0 && is_power_of_two(c) {
                let inv = self.constant(inv);
                return self.mul(inv, a);
            }
        }
        self.intern(Node::Div(a, b))
    }

    pub fn neg(&mut self, a: Id) -> Id {
        if let Some(x) = self.as_const(a) {
            return self.constant(-x);
        }
        match self.node(a) {
            Node::Neg(x) => x,
            Node::Sub(x, y) => self.sub(y, x),
            _ => self.intern(Node::Neg(a)),
        }
    }

    pub fn powi(&mut self, a: Id, n: i32) -> Id {
        if n == 0 {
            return self.constant(1.0);
        }
        if n == 1 {
            return a;
        }
        if let Some(x) = self.as_const(a) {
            return self.constant(x.powi(n));
        }
        match self.node(a) {
            Node::Powi(x, m) => self.powi(x, m * n),
            // (−x)^n = ±x^n.
            Node::Neg(x) => {
                let p = self.powi(x, n);
                if n % 2 == 0 {
                    p
                } else {
                    self.neg(p)
                }
            }
            _ => self.intern(Node::Powi(a, n)),
        }
    }

    pub fn sin(&mut self, a: Id) -> Id {
        if let Some(x) = self.as_const(a) {
            return self.constant(x.sin());
        }
        if let Some(x) = self.neg_of(a) {
            let s = self.sin(x);
            return self.neg(s);
        }
        self.intern(Node::Sin(a))
    }

    pub fn cos(&mut self, a: Id) -> Id {
        if let Some(x) = self.as_const(a) {
            return self.constant(x.cos());
        }
        if let Some(x) = self.neg_of(a) {
            return self.cos(x);
        }
        self.intern(Node::Cos(a))
    }

    pub fn sqrt(&mut self, a: Id) -> Id {
        if let Some(x) = self.as_const(a) {
            return self.constant(x.sqrt());
        }
        if let Node::Powi(x, 2) = self.node(a) {
            // Only for the square of a square root, where the sign is known.
            if let Node::Sqrt(_) = self.node(x) {
                return x;
            }
        }
        self.intern(Node::Sqrt(a))
    }

    pub fn atan2(&mut self, y: Id, x: Id) -> Id {
        if let (Some(yv), Some(xv)) = (self.as_const(y), self.as_const(x)) {
            return self.constant(yv.atan2(xv));
        }
        self.intern(Node::Atan2(y, x))
    }

    pub fn acos(&mut self, a: Id) -> Id {
        if let Some(x) = self.as_const(a) {
            return self.constant(x.acos());
        }
        self.intern(Node::Acos(a))
    }

    pub fn tanh(&mut self, a: Id) -> Id {
        if let Some(x) = self.as_const(a) {
            return self.constant(x.tanh());
        }
        self.intern(Node::Tanh(a))
    }

    pub fn min(&mut self, a: Id, b: Id) -> Id {
        if let (Some(x), Some(y)) = (self.as_const(a), self.as_const(b)) {
            return self.constant(x.min(y));
        }
        if a == b {
            return a;
        }
        let (a, b) = self.ordered(a, b);
        self.intern(Node::Min(a, b))
    }

    pub fn max(&mut self, a: Id, b: Id) -> Id {
        if let (Some(x), Some(y)) = (self.as_const(a), self.as_const(b)) {
            return self.constant(x.max(y));
        }
        if a == b {
            return a;
        }
        let (a, b) = self.ordered(a, b);
        self.intern(Node::Max(a, b))
    }

    pub fn sign(&mut self, a: Id) -> Id {
        if let Some(x) = self.as_const(a) {
            return self.constant(x.signum());
        }
        self.intern(Node::Sign(a))
    }

    /// min(max(x, lo), hi), branch-free.
    pub fn clamp(&mut self, x: Id, lo: f64, hi: f64) -> Id {
        let lo = self.constant(lo);
        let hi = self.constant(hi);
        let m = self.max(x, lo);
        self.min(m, hi)
    }

    /// Rebuilds `node` with new children through the simplifying
    /// constructors (used by substitution and derivatives).
    pub fn rebuild(&mut self, node: Node, map: impl Fn(Id) -> Id) -> Id {
        match node {
            Node::Const(_) | Node::Var(_) => self.intern(node),
            Node::Add(a, b) => self.add(map(a), map(b)),
            Node::Sub(a, b) => self.sub(map(a), map(b)),
            Node::Mul(a, b) => self.mul(map(a), map(b)),
            Node::Div(a, b) => self.div(map(a), map(b)),
            Node::Neg(a) => self.neg(map(a)),
            Node::Powi(a, n) => self.powi(map(a), n),
            Node::Sin(a) => self.sin(map(a)),
            Node::Cos(a) => self.cos(map(a)),
            Node::Sqrt(a) => self.sqrt(map(a)),
            Node::Atan2(a, b) => self.atan2(map(a), map(b)),
            Node::Acos(a) => self.acos(map(a)),
            Node::Tanh(a) => self.tanh(map(a)),
            Node::Min(a, b) => self.min(map(a), map(b)),
            Node::Max(a, b) => self.max(map(a), map(b)),
            Node::Sign(a) => self.sign(map(a)),
        }
    }

    /// Σ of `terms` (0 when empty), in order.
    pub fn sum(&mut self, terms: impl IntoIterator<Item = Id>) -> Id {
        let mut acc = self.constant(0.0);
        for t in terms {
            acc = self.add(acc, t);
        }
        acc
    }
}

fn is_power_of_two(c: f64) -> bool {
    let bits = c.abs().to_bits();
    // Normal numbers with a zero mantissa.
    bits & ((1u64 << 52) - 1) == 0 && (bits >> 52) != 0 && (bits >> 52) != 0x7ff
}

#[cfg(test)]
mod tests {
    use crate::expr::Arena;

    /// `"input" => "expected"`, both in the s-expression syntax; the input
    /// is built through the simplifying constructors.
    const CASES: &[(&str, &str)] = &[
        ("(+ x 0)", "x"),
        ("(+ 0 x)", "x"),
        ("(* x 1)", "x"),
        ("(* 1 x)", "x"),
        ("(* x 0)", "0"),
        ("(* x -1)", "(neg x)"),
        ("(+ 2 3)", "5"),
        ("(* 2 3)", "6"),
        ("(/ 6 3)", "2"),
        ("(- x x)", "0"),
        ("(- 0 x)", "(neg x)"),
        ("(neg (neg x))", "x"),
        ("(+ x (neg y))", "(- x y)"),
        ("(+ (neg x) y)", "(- y x)"),
        ("(- x (neg y))", "(+ x y)"),
        ("(neg (- x y))", "(- y x)"),
        ("(* (neg x) (neg y))", "(* x y)"),
        ("(* (neg x) y)", "(neg (* x y))"),
        ("(- (* y x) (* x y))", "0"),
        ("(* x 2)", "(* 2 x)"),
        ("(* 2 (* 3 x))", "(* 6 x)"),
        ("(* -2 x)", "(neg (* 2 x))"),
        ("(+ x -2)", "(- x 2)"),
        ("(- x -2)", "(+ 2 x)"),
        ("(* x x)", "(powi x 2)"),
        ("(* x (powi x 2))", "(powi x 3)"),
        ("(powi (powi x 2) 3)", "(powi x 6)"),
        ("(powi (neg x) 2)", "(powi x 2)"),
        ("(powi (neg x) 3)", "(neg (powi x 3))"),
        ("(powi x 0)", "1"),
        ("(powi x 1)", "x"),
        ("(/ x 1)", "x"),
        ("(/ x x)", "1"),
        ("(/ 0 x)", "0"),
        ("(/ x 2)", "(* 0.5 x)"),
        ("(/ x 3)", "(/ x 3)"),
        ("(/ (neg x) y)", "(neg (/ x y))"),
        ("(+ x x)", "(* 2 x)"),
        ("(sin 0)", "0"),
        ("(cos 0)", "1"),
        ("(sin (neg x))", "(neg (sin x))"),
        ("(cos (neg x))", "(cos x)"),
        ("(sqrt 4)", "2"),
        ("(sqrt (powi (sqrt x) 2))", "(sqrt x)"),
        ("(atan2 0 1)", "0"),
        ("(min x x)", "x"),
        ("(max 1 2)", "2"),
        ("(- (min y x) (min x y))", "0"),
        ("(sign -3)", "-1"),
        ("(+ (* x y) (* y x))", "(* 2 (* x y))"),
    ];

    #[test]
    fn simplifier_table() {
        for (input, expected) in CASES {
            let mut a = Arena::new();
            let id = a.parse(input).unwrap();
            assert_eq!(a.display(id), *expected, "{input}");
        }
    }
}
