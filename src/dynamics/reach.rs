//! Which base locations can open the door: the knob's whole arc must stay
//! within the arm's annulus |l1 − l2| ≤ d ≤ l1 + l2, checked analytically
//! along the arc; and where the arm is stretched or folded (singular).
//!
//! With b = ρ(cos α, sin α) the squared knob distance is
//! d²(φ) = l3² + ρ² + 2 l3 ρ cos(φ − α), so its extremes on an arc are at
//! the ends or where φ = α (farthest) or φ = α + π (nearest).

use std::f64::consts::PI;

use door_params::{Mechanism, Task};

use super::Base;

/// Where along the motion the arm reaches its limit.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Where {
    Start,
    End,
    Interior,
}

/// Which limit.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Limit {
    /// d = l1 + l2, θ2 = 0.
    Stretched,
    /// d = |l1 − l2|, θ2 = π.
    Folded,
}

/// The verdict on one base location.
#[derive(Clone, Debug, PartialEq)]
pub enum Reach {
    /// Some of the arc is out of reach.
    Unreachable {
        /// max d − (l1 + l2) or |l1 − l2| − min d, the larger, > 0 [m].
        excess: f64,
        limit: Limit,
    },
    /// Reachable, but the arm is at a limit (within the tolerance) there.
    Singular { at: Vec<(Where, Limit)> },
    /// Reachable and strictly inside: relative margins at t = 0 and t = T,
    /// the smallest along the whole arc, and the smallest at an interior
    /// extreme of the distance (∞ when both extremes are at the ends), each
    /// over l1 + l2.
    Usable {
        margins: [f64; 2],
        min_margin: f64,
        interior: f64,
    },
}

/// Reachability for one mechanism and task: a two-link arm reaching a
/// point that rides a circle of radius l3 about the hinge, at φ + δ.
/// The paper's arm reaches the knob itself (δ = 0); a rigid grasp fixes
/// the wrist on another circle (see [`super::rigid_three`]), which is the
/// knob's circle of another radius, turned by δ: every base is read in
/// that turned frame.
#[derive(Clone, Copy, Debug)]
pub struct Reachability {
    l3: f64,
    r_min: f64,
    r_max: f64,
    final_angle: f64,
    /// cos δ and sin δ of the turn.
    turn: (f64, f64),
    /// Relative margin below which a base counts as singular.
    pub singular_tol: f64,
}

/// Default relative singular tolerance: far below any grid step, far above
/// the rounding of grid coordinates (~1e−16).
pub const SINGULAR_TOL: f64 = 1e-9;

impl Reachability {
    pub fn new(m: &Mechanism, task: &Task) -> Self {
        Self::from_lengths([m.l1, m.l2, m.l3], task)
    }

    /// Links of `[l1, l2]` reaching the knob at distance l3 from the hinge.
    pub fn from_lengths([l1, l2, l3]: [f64; 3], task: &Task) -> Self {
        Reachability {
            l3,
            r_min: (l1 - l2).abs(),
            r_max: l1 + l2,
            final_angle: task.final_angle,
            turn: (1.0, 0.0),
            singular_tol: SINGULAR_TOL,
        }
    }

    /// The same with the reached point at φ + δ instead of φ.
    pub fn turned(self, delta: f64) -> Self {
        Reachability {
            turn: (delta.cos(), delta.sin()),
            ..self
        }
    }

    /// A base in the frame where the reached point is at φ: R(−δ) b.
    fn frame(&self, b: &Base) -> Base {
        if self.turn == (1.0, 0.0) {
            return *b;
        }
        let (c, s) = self.turn;
        [c * b[0] + s * b[1], -s * b[0] + c * b[1]]
    }

    /// l1 + l2.
    pub fn reach_max(&self) -> f64 {
        self.r_max
    }

    /// Whether the folded reach |l1 − l2| is zero (equal links).
    pub fn folds_to_zero(&self) -> bool {
        self.r_min == 0.0
    }

    /// The knob position at door angle φ (5).
    pub fn knob(&self, phi: f64) -> [f64; 2] {
        [-self.l3 * phi.cos(), -self.l3 * phi.sin()]
    }

    /// Distance from the base to the knob at φ.
    pub fn distance(&self, b: &Base, phi: f64) -> f64 {
        self.distance_in(&self.frame(b), phi)
    }

    /// [`Reachability::distance`] of a base already in the turned frame.
    fn distance_in(&self, b: &Base, phi: f64) -> f64 {
        let p = self.knob(phi);
        (p[0] - b[0]).hypot(p[1] - b[1])
    }

    /// Nearest and farthest knob distance over φ ∈ [0, φ_T], with the φ of each.
    pub fn extremes(&self, b: &Base) -> ((f64, f64), (f64, f64)) {
        let b = &self.frame(b);
        let rho = b[0].hypot(b[1]);
        let mut cands = vec![0.0, self.final_angle];
        if rho > 0.0 {
            let alpha = b[1].atan2(b[0]);
            for c in [alpha, alpha + PI] {
                let c = c.rem_euclid(2.0 * PI);
                if c > 0.0 && c < self.final_angle {
                    cands.push(c);
                }
            }
        }
        let mut near = (f64::INFINITY, 0.0);
        let mut far = (f64::NEG_INFINITY, 0.0);
        for phi in cands {
            let d = self.distance_in(b, phi);
            if d < near.0 {
                near = (d, phi);
            }
            if d > far.0 {
                far = (d, phi);
            }
        }
        (near, far)
    }

    /// The angles in (0, φ_T) where the reached point is nearest to or
    /// farthest from the base (the arm most folded or stretched there).
    pub fn turns(&self, b: &Base) -> Vec<f64> {
        let b = self.frame(b);
        let alpha = b[1].atan2(b[0]);
        [alpha, alpha + PI]
            .into_iter()
            .map(|c| c.rem_euclid(2.0 * PI))
            .filter(|c| *c > 0.0 && *c < self.final_angle)
            .collect()
    }

    /// Relative margin of a distance: how far inside the annulus, over l1 + l2.
    pub fn margin(&self, d: f64) -> f64 {
        (self.r_max - d).min(d - self.r_min) / self.r_max
    }

    /// The verdict for a base.
    pub fn check(&self, b: &Base) -> Reach {
        let ((dn, phin), (df, phif)) = self.extremes(b);
        let tol = self.singular_tol * self.r_max;
        let over = df - self.r_max;
        let under = self.r_min - dn;
        if over > tol || under > tol {
            return if over >= under {
                Reach::Unreachable {
                    excess: over,
                    limit: Limit::Stretched,
                }
            } else {
                Reach::Unreachable {
                    excess: under,
                    limit: Limit::Folded,
                }
            };
        }
        let m0 = self.margin(self.distance(b, 0.0));
        let m1 = self.margin(self.distance(b, self.final_angle));
        let min_margin = self.margin(dn).min(self.margin(df));
        let interior = [(dn, phin), (df, phif)]
            .iter()
            .filter(|(_, phi)| *phi > 0.0 && *phi < self.final_angle)
            .map(|(d, _)| self.margin(*d))
            .fold(f64::INFINITY, f64::min);
        if min_margin > self.singular_tol {
            return Reach::Usable {
                margins: [m0, m1],
                min_margin,
                interior,
            };
        }
        let mut at = Vec::new();
        let classify = |d: f64| {
            if (self.r_max - d) <= (d - self.r_min) {
                Limit::Stretched
            } else {
                Limit::Folded
            }
        };
        if m0 <= self.singular_tol {
            at.push((Where::Start, classify(self.distance(b, 0.0))));
        }
        if m1 <= self.singular_tol {
            at.push((Where::End, classify(self.distance(b, self.final_angle))));
        }
        for (d, phi) in [(dn, phin), (df, phif)] {
            let interior = phi > 0.0 && phi < self.final_angle;
            if interior && self.margin(d) <= self.singular_tol {
                at.push((Where::Interior, classify(d)));
            }
        }
        Reach::Singular { at }
    }

    /// The largest open φ-interval around [0, φ_T] on which the knob stays
    /// strictly reachable; a motion may overshoot the arc only inside it.
    /// Assumes the base is usable.
    pub fn phi_window(&self, b: &Base) -> (f64, f64) {
        let b = &self.frame(b);
        let rho = b[0].hypot(b[1]);
        if rho == 0.0 {
            return (-PI, self.final_angle + PI);
        }
        let alpha = b[1].atan2(b[0]);
        let a = self.l3 * self.l3 + rho * rho;
        let bb = 2.0 * self.l3 * rho;
        // cos(φ − α) must stay in (c_lo, c_hi).
        let mut crossings = Vec::new();
        for r in [self.r_min, self.r_max] {
            let c = (r * r - a) / bb;
            if c.abs() <= 1.0 {
                let ac = c.acos();
                crossings.push(alpha + ac);
                crossings.push(alpha - ac);
            }
        }
        let mut lo = -PI;
        let mut hi = self.final_angle + PI;
        for x in crossings {
            for k in -3..=3 {
                let y = x + 2.0 * PI * k as f64;
                if y < 0.0 && y > lo {
                    lo = y;
                }
                if y > self.final_angle && y < hi {
                    hi = y;
                }
            }
        }
        (lo, hi)
    }

    /// The singular location S: at distance l1 + l2 from the knob's start
    /// and end positions, the circle intersection farther from the hinge
    /// (away from the door). None when the two circles do not meet.
    pub fn singular_location(&self) -> Option<Base> {
        let p0 = self.knob(0.0);
        let p1 = self.knob(self.final_angle);
        let mid = [0.5 * (p0[0] + p1[0]), 0.5 * (p0[1] + p1[1])];
        let (dx, dy) = (p1[0] - p0[0], p1[1] - p0[1]);
        let chord = dx.hypot(dy);
        let half = 0.5 * chord;
        if chord == 0.0 || half > self.r_max {
            return None;
        }
        let off = (self.r_max * self.r_max - half * half).sqrt();
        let nrm = [-dy / chord, dx / chord];
        let cand = [
            [mid[0] + off * nrm[0], mid[1] + off * nrm[1]],
            [mid[0] - off * nrm[0], mid[1] - off * nrm[1]],
        ];
        let r = |p: &Base| p[0].hypot(p[1]);
        let s = if r(&cand[0]) >= r(&cand[1]) {
            cand[0]
        } else {
            cand[1]
        };
        // Back from the turned frame: R(δ) s.
        let (c, sn) = self.turn;
        Some(if self.turn == (1.0, 0.0) {
            s
        } else {
            [c * s[0] - sn * s[1], sn * s[0] + c * s[1]]
        })
    }
}
