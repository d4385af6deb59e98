//! Polynomial normal form, the one simplification the local rules of
//! [`crate::simplify`] cannot do: expanding, collecting like terms and
//! applying sin² + cos² = 1.
//!
//! The derivation writes the arm with atoms s_i = sin θ_i, c_i = cos θ_i
//! (and sin φ, cos φ for the door). Kinetic energy, J̇θ̇ and det J are
//! polynomials in those atoms, the parameters and the joint rates; their
//! normal form is the textbook one (for example det J = l1 l2 s2, exact
//! even where θ2 is small, and M free of θ1). Any node that is not +, −,
//! ×, a positive power or a division by a constant is an opaque atom.
//! Coefficients stay small rationals (parameters are atoms too during
//! the derivation), so cancellation is exact.

use std::collections::{BTreeMap, BTreeSet, HashMap};

use crate::expr::{Arena, Id, Node};

/// Atoms and their exponents, sorted by atom id.
type Mono = Vec<(Id, u32)>;

/// Σ coefficient · monomial, in a canonical (sorted) order.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Poly {
    terms: BTreeMap<Mono, f64>,
}

impl Poly {
    fn constant(c: f64) -> Poly {
        let mut p = Poly::default();
        if c != 0.0 {
            p.terms.insert(Vec::new(), c);
        }
        p
    }

    fn atom(id: Id) -> Poly {
        Poly {
            terms: BTreeMap::from([(vec![(id, 1)], 1.0)]),
        }
    }

    fn add_term(&mut self, mono: Mono, c: f64) {
        let slot = self.terms.entry(mono).or_insert(0.0);
        *slot += c;
        if *slot == 0.0 {
            self.terms.retain(|_, v| *v != 0.0);
        }
    }

    fn add(&self, other: &Poly, sign: f64) -> Poly {
        let mut out = self.clone();
        for (m, c) in &other.terms {
            out.add_term(m.clone(), sign * c);
        }
        out
    }

    fn scale(&self, k: f64) -> Poly {
        let mut out = Poly::default();
        for (m, c) in &self.terms {
            out.add_term(m.clone(), k * c);
        }
        out
    }

    fn mul(&self, other: &Poly) -> Poly {
        let mut out = Poly::default();
        for (m1, c1) in &self.terms {
            for (m2, c2) in &other.terms {
                out.add_term(mono_mul(m1, m2), c1 * c2);
            }
        }
        out
    }

    /// Number of terms (tests and diagnostics).
    pub fn len(&self) -> usize {
        self.terms.len()
    }

    pub fn is_empty(&self) -> bool {
        self.terms.is_empty()
    }

    /// True when every term contains at least one of `atoms`.
    pub fn every_term_has_one_of(&self, atoms: &[Id]) -> bool {
        self.terms
            .keys()
            .all(|m| m.iter().any(|(a, _)| atoms.contains(a)))
    }

    /// Replaces s^k (k ≥ 2) by s^(k−2)(1 − c²) for each (s, c) pair until
    /// no term has s² or higher.
    fn reduce_pythagoras(&self, pairs: &[(Id, Id)]) -> Poly {
        let mut p = self.clone();
        loop {
            let hit = p.terms.iter().find_map(|(m, &coef)| {
                pairs.iter().find_map(|&(s, c)| {
                    m.iter()
                        .any(|&(a, e)| a == s && e >= 2)
                        .then(|| (m.clone(), coef, s, c))
                })
            });
            let Some((m, coef, s, c)) = hit else {
                return p;
            };
            p.terms.remove(&m);
            let lowered: Mono = m
                .iter()
                .filter_map(|&(a, e)| match (a == s, e) {
                    (true, 2) => None,
                    (true, e) => Some((a, e - 2)),
                    _ => Some((a, e)),
                })
                .collect();
            let with_c2 = mono_mul(&lowered, &[(c, 2)]);
            p.add_term(lowered, coef);
            p.add_term(with_c2, -coef);
        }
    }
}

fn mono_mul(a: &[(Id, u32)], b: &[(Id, u32)]) -> Mono {
    let mut map: BTreeMap<Id, u32> = a.iter().copied().collect();
    for &(id, e) in b {
        *map.entry(id).or_insert(0) += e;
    }
    map.into_iter().collect()
}

impl Arena {
    /// The polynomial normal form of `root`.
    pub fn to_poly(&self, root: Id, pairs: &[(Id, Id)]) -> Poly {
        let live = self.cone(&[root]);
        // A memo over the cone keeps shared subexpressions from being
        // expanded more than once; it is looked up, never iterated.
        let mut memo: HashMap<Id, Poly> = HashMap::new();
        for (i, &is_live) in live.iter().enumerate() {
            if !is_live {
                continue;
            }
            let id = Id(i as u32);
            let p = match self.node(id) {
                Node::Const(bits) => Poly::constant(f64::from_bits(bits)),
                Node::Add(a, b) => memo[&a].add(&memo[&b], 1.0),
                Node::Sub(a, b) => memo[&a].add(&memo[&b], -1.0),
                Node::Neg(a) => memo[&a].scale(-1.0),
                Node::Mul(a, b) => memo[&a].mul(&memo[&b]),
                Node::Powi(a, n) if n > 0 => {
                    let base = &memo[&a];
                    let mut acc = base.clone();
                    for _ in 1..n {
                        acc = acc.mul(base);
                    }
                    acc
                }
                Node::Div(a, b) => match self.as_const(b) {
                    Some(c) => memo[&a].scale(1.0 / c),
                    None => Poly::atom(id),
                },
                _ => Poly::atom(id),
            };
            let p = p.reduce_pythagoras(pairs);
            memo.insert(id, p);
        }
        memo.remove(&root).expect("root is live")
    }

    /// Builds `p` back as an expression. Terms are grouped by their
    /// non-parameter part, so each group's coefficient is one parameter
    /// polynomial, which folds to a single constant when the parameters do.
    pub fn from_poly(&mut self, p: &Poly, params: &BTreeSet<Id>) -> Id {
        let mut groups: BTreeMap<Mono, Vec<(Mono, f64)>> = BTreeMap::new();
        for (m, &c) in &p.terms {
            let (par, state): (Mono, Mono) = m.iter().partition(|(a, _)| params.contains(a));
            groups.entry(state).or_default().push((par, c));
        }
        let mut total = self.constant(0.0);
        for (state, coefs) in groups {
            let mut k = self.constant(0.0);
            for (par, c) in coefs {
                let c = self.constant(c);
                let m = self.monomial(&par);
                let t = self.mul(c, m);
                k = self.add(k, t);
            }
            let s = self.monomial(&state);
            let t = self.mul(k, s);
            total = self.add(total, t);
        }
        total
    }

    fn monomial(&mut self, m: &[(Id, u32)]) -> Id {
        let mut acc = self.constant(1.0);
        for &(a, e) in m {
            let p = self.powi(a, e as i32);
            acc = self.mul(acc, p);
        }
        acc
    }

    /// `from_poly(to_poly(root))`.
    pub fn normalize(&mut self, root: Id, pairs: &[(Id, Id)], params: &BTreeSet<Id>) -> Id {
        let p = self.to_poly(root, pairs);
        self.from_poly(&p, params)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pythagoras_and_collection() {
        let mut a = Arena::new();
        let e = a.parse("(+ (* l (powi s 2)) (* (* l c) c))").unwrap();
        let s = a.var("s");
        let c = a.var("c");
        let l = a.var("l");
        let n = a.normalize(e, &[(s, c)], &BTreeSet::from([l]));
        assert_eq!(a.display(n), "l");
    }

    #[test]
    fn angle_sum_cancels() {
        // c1 (c1 c2 − s1 s2) + s1 (s1 c2 + c1 s2) = c2.
        let mut a = Arena::new();
        let e = a
            .parse("(+ (* c1 (- (* c1 c2) (* s1 s2))) (* s1 (+ (* s1 c2) (* c1 s2))))")
            .unwrap();
        let (s1, c1) = (a.var("s1"), a.var("c1"));
        let (s2, c2) = (a.var("s2"), a.var("c2"));
        let n = a.normalize(e, &[(s1, c1), (s2, c2)], &BTreeSet::new());
        assert_eq!(a.display(n), "c2");
    }
}
