//! Quadrature rules on [0, T]: Gauss–Legendre on each spline piece, which
//! never evaluates t = 0 or T, with geometric grading towards an end whose
//! arm configuration is close to stretched or folded.
//!
//! Why grading: near a singular base the optimal torque has a boundary
//! layer at that end whose width shrinks with the arm's margin from the
//! stretched/folded distance; a uniform rule would need thousands of nodes.

/// Gauss–Legendre nodes and weights on [−1, 1], by Newton's method on P_m.
pub fn gauss_legendre(m: usize) -> (Vec<f64>, Vec<f64>) {
    let mut x = vec![0.0; m];
    let mut w = vec![0.0; m];
    for i in 0..m.div_ceil(2) {
        // Tricomi's initial guess, then Newton to full precision.
        let mut z = (std::f64::consts::PI * (i as f64 + 0.75) / (m as f64 + 0.5)).cos();
        for _ in 0..100 {
            let (p, d) = legendre(m, z);
            let dz = p / d;
            z -= dz;
            if dz.abs() < 1e-16 {
                break;
            }
        }
        let dp = legendre(m, z).1;
        let wi = 2.0 / ((1.0 - z * z) * dp * dp);
        x[i] = -z;
        x[m - 1 - i] = z;
        w[i] = wi;
        w[m - 1 - i] = wi;
    }
    (x, w)
}

/// P_m(z) and P_m'(z).
fn legendre(m: usize, z: f64) -> (f64, f64) {
    let (mut p0, mut p1) = (1.0, z);
    if m == 0 {
        return (1.0, 0.0);
    }
    for k in 2..=m {
        let kf = k as f64;
        let p2 = ((2.0 * kf - 1.0) * z * p1 - (kf - 1.0) * p0) / kf;
        p0 = p1;
        p1 = p2;
    }
    let d = m as f64 * (z * p1 - p0) / (z * z - 1.0);
    (p1, d)
}

/// Geometric grading of one end's piece: subintervals of widths
/// h·q^K, h·q^(K−1)(1−q), …, h(1−q) from that end, each with its own GL rule.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Grading {
    /// K, the number of geometric levels.
    pub levels: usize,
    /// q ∈ (0, 1), the ratio between neighbouring subintervals.
    pub ratio: f64,
    /// GL nodes on each subinterval.
    pub nodes: usize,
}

/// How rules are chosen for a base (see [`QuadOptions::rule`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct QuadOptions {
    /// GL nodes per piece where nothing is near-singular.
    pub nodes_per_segment: usize,
    /// GL nodes per ungraded piece when some end is graded: the motion
    /// that suits a near-singular base has more structure mid-way too.
    pub near_nodes_per_segment: usize,
    /// GL nodes per graded subinterval.
    pub graded_nodes: usize,
    /// Grading ratio q.
    pub ratio: f64,
    /// An end is graded when its relative margin (distance from the
    /// stretched or folded reach, over l1 + l2) is below this.
    pub grade_below: f64,
    /// The innermost graded subinterval is about `inner_factor`·√margin·h
    /// wide: the layer's time scale grows like √margin (its width in φ is
    /// ∝ margin and φ − φ_end ∝ t² at rest).
    pub inner_factor: f64,
    /// Where the knob passes close to the reach limits mid-motion (a base
    /// next to the arc), the torque has a spike whose time and place depend
    /// on the motion, so no grading can be placed in advance: every piece
    /// gets ⌈interior_factor / margin⌉ nodes instead ...
    pub interior_factor: f64,
    /// ... up to this many; beyond it the base is reported as unresolved.
    pub max_nodes_per_segment: usize,
}

impl Default for QuadOptions {
    fn default() -> Self {
        // Chosen from convergence studies at the optimal motions of the
        // whole Sec. V coarse grid and of bases down to 1e−8 from S (see
        // tests/optim_quadrature.rs): ≤ 2e−9 relative everywhere.
        QuadOptions {
            nodes_per_segment: 16,
            near_nodes_per_segment: 12,
            graded_nodes: 12,
            ratio: 0.3,
            grade_below: 0.05,
            inner_factor: 0.03,
            interior_factor: 3.0,
            max_nodes_per_segment: 160,
        }
    }
}

impl QuadOptions {
    /// The grading for one end with relative margin `margin`, if any.
    pub fn grading(&self, margin: f64) -> Option<Grading> {
        if margin >= self.grade_below {
            return None;
        }
        let inner = (self.inner_factor * margin.max(1e-16).sqrt()).min(0.5);
        let levels = (inner.ln() / self.ratio.ln()).ceil().max(1.0) as usize;
        Some(Grading {
            levels,
            ratio: self.ratio,
            nodes: self.graded_nodes,
        })
    }

    /// Nodes per piece demanded by an interior margin, None past the cap.
    pub fn interior_nodes(&self, interior: f64) -> Option<usize> {
        let m = (self.interior_factor / interior.max(1e-300)).ceil();
        (m <= self.max_nodes_per_segment as f64).then_some(m as usize)
    }

    /// The rule for a base whose relative margins at t = 0 and t = T are
    /// `margins` and whose smallest interior margin is `interior`
    /// (see [`crate::dynamics::reach::Reach::Usable`]); None where the interior
    /// margin would need more than `max_nodes_per_segment`.
    pub fn rule(
        &self,
        duration: f64,
        segments: usize,
        margins: [f64; 2],
        interior: f64,
    ) -> Option<Rule> {
        let (g0, g1) = (self.grading(margins[0]), self.grading(margins[1]));
        let m = if g0.is_some() || g1.is_some() {
            self.near_nodes_per_segment
        } else {
            self.nodes_per_segment
        };
        // Ungraded ends count like interior extremes: a base fairly close
        // to a limit still bends the integrand more than a uniform rule of
        // `nodes_per_segment` resolves to 1e−9.
        let mut worst = interior;
        for (g, m_end) in [(g0, margins[0]), (g1, margins[1])] {
            if g.is_none() {
                worst = worst.min(m_end);
            }
        }
        let m = m.max(self.interior_nodes(worst)?);
        Some(Rule::graded(duration, segments, m, g0, g1))
    }

    /// Whether a base gets the shared regular rule.
    pub fn is_regular(&self, margins: [f64; 2], interior: f64) -> bool {
        self.grading(margins[0]).is_none()
            && self.grading(margins[1]).is_none()
            && self
                .interior_nodes(interior)
                .is_some_and(|m| m <= self.nodes_per_segment)
    }
}

/// Nodes t_q ∈ (0, T) and weights w_q: a GL rule on each of `parts`.
#[derive(Clone, Debug, PartialEq)]
pub struct Rule {
    pub t: Vec<f64>,
    pub w: Vec<f64>,
    /// The subintervals (a, b, GL nodes), in increasing t; none crosses a
    /// spline piece's boundary.
    pub parts: Vec<(f64, f64, usize)>,
}

impl Rule {
    /// m GL nodes on each of n pieces.
    pub fn uniform(duration: f64, segments: usize, m: usize) -> Rule {
        Rule::graded(duration, segments, m, None, None)
    }

    /// m GL nodes per piece, except the first and/or last piece, split
    /// geometrically towards t = 0 and/or T.
    pub fn graded(
        duration: f64,
        segments: usize,
        m: usize,
        start: Option<Grading>,
        end: Option<Grading>,
    ) -> Rule {
        let n = segments.max(1);
        let h = duration / n as f64;
        // Subintervals as (a, b, nodes); none crosses a piece boundary.
        let mut parts: Vec<(f64, f64, usize)> = Vec::new();
        for i in 0..n {
            let (a, b) = (i as f64 * h, (i + 1) as f64 * h);
            let g0 = if i == 0 { start } else { None };
            let g1 = if i == n - 1 { end } else { None };
            match (g0, g1) {
                (None, None) => parts.push((a, b, m)),
                _ => {
                    // With both ends graded in one piece, each grades its half.
                    let mid = if g0.is_some() && g1.is_some() {
                        0.5 * (a + b)
                    } else if g0.is_some() {
                        b
                    } else {
                        a
                    };
                    if let Some(g) = g0 {
                        push_graded(&mut parts, a, mid, g, false);
                    }
                    if let Some(g) = g1 {
                        push_graded(&mut parts, mid, b, g, true);
                    }
                }
            }
        }
        Rule::from_parts(parts)
    }

    /// A GL rule of `k` nodes on each subinterval (a, b, k).
    pub fn from_parts(parts: Vec<(f64, f64, usize)>) -> Rule {
        let mut t = Vec::new();
        let mut w = Vec::new();
        let mut cache: Vec<(usize, Vec<f64>, Vec<f64>)> = Vec::new();
        for &(a, b, k) in &parts {
            if !cache.iter().any(|c| c.0 == k) {
                let (x, wx) = gauss_legendre(k);
                cache.push((k, x, wx));
            }
            let (_, x, wx) = cache.iter().find(|c| c.0 == k).expect("cached");
            let (c, r) = (0.5 * (a + b), 0.5 * (b - a));
            for (xi, wi) in x.iter().zip(wx) {
                t.push(c + r * xi);
                w.push(r * wi);
            }
        }
        Rule { t, w, parts }
    }

    pub fn len(&self) -> usize {
        self.t.len()
    }
    pub fn is_empty(&self) -> bool {
        self.t.is_empty()
    }
}

/// Splits [a, b] geometrically towards a (or b when `towards_b`).
fn push_graded(parts: &mut Vec<(f64, f64, usize)>, a: f64, b: f64, g: Grading, towards_b: bool) {
    let len = b - a;
    // Breakpoints at fractions q^K, q^(K−1), …, q, 1 from the graded end.
    let mut fr: Vec<f64> = (0..=g.levels)
        .rev()
        .map(|k| g.ratio.powi(k as i32))
        .collect();
    fr.insert(0, 0.0);
    for win in fr.windows(2) {
        let (u, v) = (win[0], win[1]);
        if towards_b {
            parts.push((b - v * len, b - u * len, g.nodes));
        } else {
            parts.push((a + u * len, a + v * len, g.nodes));
        }
    }
    if towards_b {
        // Keep the list sorted in t.
        let k = g.levels + 1;
        let start = parts.len() - k;
        parts[start..].reverse();
    }
}
