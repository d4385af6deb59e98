//! Exact symbolic differentiation and substitution, both forward passes
//! over the arena in id order (children before parents, so no recursion).
//!
//! Differentiation is directional: each variable is given the expression
//! of its own derivative (its *seed*), and the chain rule does the rest.
//! That one mechanism gives
//! - ∂/∂x: seed x ↦ 1;
//! - time derivatives: seed q ↦ q̇, q̇ ↦ q̈, …, and for an atom such as
//!   s = sin θ, s ↦ cos θ · θ̇ (see [`crate::derive`]).

use std::collections::BTreeMap;

use crate::expr::{Arena, Id, Node};

/// Derivative expression of each variable, by variable index.
pub type Seeds = BTreeMap<u32, Id>;

impl Arena {
    /// The directional derivative of every root: Σ_v ∂root/∂v · seeds[v].
    /// Variables without a seed are constants.
    pub fn derivative(&mut self, roots: &[Id], seeds: &Seeds) -> Vec<Id> {
        let live = self.cone(roots);
        let zero = self.constant(0.0);
        // d[i] for live nodes below the first root that could matter.
        let mut d: BTreeMap<Id, Id> = BTreeMap::new();
        for (i, &is_live) in live.iter().enumerate() {
            if !is_live {
                continue;
            }
            let id = Id(i as u32);
            let dd = |d: &BTreeMap<Id, Id>, c: Id| d.get(&c).copied().unwrap_or(zero);
            let out = match self.node(id) {
                Node::Const(_) => zero,
                Node::Var(v) => seeds.get(&v).copied().unwrap_or(zero),
                Node::Add(a, b) => {
                    let (da, db) = (dd(&d, a), dd(&d, b));
                    self.add(da, db)
                }
                Node::Sub(a, b) => {
                    let (da, db) = (dd(&d, a), dd(&d, b));
                    self.sub(da, db)
                }
                Node::Mul(a, b) => {
                    let (da, db) = (dd(&d, a), dd(&d, b));
                    let l = self.mul(da, b);
                    let r = self.mul(a, db);
                    self.add(l, r)
                }
                Node::Div(a, b) => {
                    // (a/b)' = (a' − (a/b)·b') / b reuses the quotient node.
                    let (da, db) = (dd(&d, a), dd(&d, b));
                    let q = self.mul(id, db);
                    let n = self.sub(da, q);
                    self.div(n, b)
                }
                Node::Neg(a) => {
                    let da = dd(&d, a);
                    self.neg(da)
                }
                Node::Powi(a, n) => {
                    let da = dd(&d, a);
                    let k = self.constant(f64::from(n));
                    let p = self.powi(a, n - 1);
                    let kp = self.mul(k, p);
                    self.mul(kp, da)
                }
                Node::Sin(a) => {
                    let da = dd(&d, a);
                    let c = self.cos(a);
                    self.mul(c, da)
                }
                Node::Cos(a) => {
                    let da = dd(&d, a);
                    let s = self.sin(a);
                    let m = self.mul(s, da);
                    self.neg(m)
                }
                Node::Sqrt(a) => {
                    // (√a)' = a' / (2√a).
                    let da = dd(&d, a);
                    let two = self.constant(2.0);
                    let den = self.mul(two, id);
                    self.div(da, den)
                }
                Node::Atan2(y, x) => {
                    let (dy, dx) = (dd(&d, y), dd(&d, x));
                    let xdy = self.mul(x, dy);
                    let ydx = self.mul(y, dx);
                    let num = self.sub(xdy, ydx);
                    let x2 = self.powi(x, 2);
                    let y2 = self.powi(y, 2);
                    let den = self.add(x2, y2);
                    self.div(num, den)
                }
                Node::Acos(a) => {
                    let da = dd(&d, a);
                    let one = self.constant(1.0);
                    let a2 = self.powi(a, 2);
                    let r = self.sub(one, a2);
                    let s = self.sqrt(r);
                    let q = self.div(da, s);
                    self.neg(q)
                }
                Node::Tanh(a) => {
                    // d tanh a = (1 − tanh² a) da.
                    let da = dd(&d, a);
                    let one = self.constant(1.0);
                    let t2 = self.powi(id, 2);
                    let r = self.sub(one, t2);
                    self.mul(r, da)
                }
                Node::Min(a, b) | Node::Max(a, b) => {
                    let (da, db) = (dd(&d, a), dd(&d, b));
                    self.select_derivative(self.node(id), a, b, da, db)
                }
                Node::Sign(_) => zero,
            };
            d.insert(id, out);
        }
        roots.iter().map(|r| d[r]).collect()
    }

    /// d min(a, b) = w_a a' + w_b b' with w_a = ½ − ½ sgn(a − b) and
    /// w_b = 1 − w_a (max: the other way round). Exact wherever a ≠ b,
    /// branch-free, and the weights do not depend on the direction, so
    /// all partials share them.
    fn select_derivative(&mut self, node: Node, a: Id, b: Id, da: Id, db: Id) -> Id {
        if da == db {
            return da;
        }
        let half = self.constant(0.5);
        let diff = self.sub(a, b);
        let sgn = self.sign(diff);
        let hs = self.mul(half, sgn);
        let (wa, wb) = match node {
            Node::Min(..) => (self.sub(half, hs), self.add(half, hs)),
            _ => (self.add(half, hs), self.sub(half, hs)),
        };
        let l = self.mul(wa, da);
        let r = self.mul(wb, db);
        self.add(l, r)
    }

    /// ∂root/∂var for each root.
    pub fn diff(&mut self, roots: &[Id], var: Id) -> Vec<Id> {
        let v = self.as_var(var).expect("diff: not a variable");
        let one = self.constant(1.0);
        self.derivative(roots, &Seeds::from([(v, one)]))
    }

    /// Replaces variables by expressions (variables not in `map` stay).
    pub fn substitute(&mut self, roots: &[Id], map: &BTreeMap<u32, Id>) -> Vec<Id> {
        let live = self.cone(roots);
        let mut new: BTreeMap<Id, Id> = BTreeMap::new();
        for (i, &is_live) in live.iter().enumerate() {
            if !is_live {
                continue;
            }
            let id = Id(i as u32);
            let node = self.node(id);
            let out = match node {
                Node::Var(v) => map.get(&v).copied().unwrap_or(id),
                _ => self.rebuild(node, |c| new[&c]),
            };
            new.insert(id, out);
        }
        roots.iter().map(|r| new[r]).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn d(text: &str, var: &str) -> String {
        let mut a = Arena::new();
        let e = a.parse(text).unwrap();
        let v = a.var(var);
        let r = a.diff(&[e], v)[0];
        a.display(r)
    }

    #[test]
    fn derivative_table() {
        let cases: &[(&str, &str, &str)] = &[
            ("(* x y)", "x", "y"),
            ("(* 3 (powi x 2))", "x", "(* 6 x)"),
            ("(sin x)", "x", "(cos x)"),
            ("(cos (* 2 x))", "x", "(neg (* 2 (sin (* 2 x))))"),
            ("(/ 1 x)", "x", "(neg (/ (/ 1 x) x))"),
            ("(sqrt x)", "x", "(/ 1 (* 2 (sqrt x)))"),
            ("(atan2 y x)", "x", "(neg (/ y (+ (powi x 2) (powi y 2))))"),
            ("(min x 1)", "x", "(+ 0.5 (* 0.5 (sign (- 1 x))))"),
            ("(+ x y)", "z", "0"),
        ];
        for (e, v, want) in cases {
            assert_eq!(d(e, v), *want, "d/d{v} {e}");
        }
    }

    #[test]
    fn time_derivative_by_seeds() {
        let mut a = Arena::new();
        let q = a.var("q");
        let qd = a.var("qd");
        let s = a.var("s"); // s = sin q
        let c = a.var("c"); // c = cos q
        let e = a.mul(s, qd);
        let cqd = a.mul(c, qd);
        let seeds = Seeds::from([(a.as_var(q).unwrap(), qd), (a.as_var(s).unwrap(), cqd)]);
        let r = a.derivative(&[e], &seeds)[0];
        // qd has no seed, so it is constant in this direction.
        assert_eq!(a.display(r), "(* qd (* qd c))");
    }

    #[test]
    fn substitution_folds() {
        let mut a = Arena::new();
        let e = a.parse("(+ (* l x) (sin l))").unwrap();
        let l = a.var("l");
        let zero = a.constant(0.0);
        let map = BTreeMap::from([(a.as_var(l).unwrap(), zero)]);
        let r = a.substitute(&[e], &map)[0];
        assert_eq!(a.display(r), "0");
    }
}
