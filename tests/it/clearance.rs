//! The robot's body (the robot-has-a-body issue): segment distances and
//! penetration depths against an independent computation, the scene's
//! poses against the inverse kinematics, the least clearance over the
//! swing against a brute-force sweep, and grids where the door would hit
//! the robot.

use door::base::{BaseSolver, Options, PointStatus};
use door::dynamics::generated::GeneratedModel;
use door::dynamics::reach::{Reach, Reachability};
use door::geometry::{Scene, Segment};
use door::limits::clearance::least;
use door::limits::joints::theta_at;
use door::numerics::golden_max;
use door::params::{Geometry, ParamsFile};
use door::search::{solve_grid, GridOptions, GridSpec};
use proptest::prelude::*;

use crate::support::params;

/// The robot of `params/door-closer-robot.toml`.
fn robot() -> Geometry {
    params("door-closer-robot.toml").geometry.expect("geometry")
}

/// min over s, u ∈ [0, 1] of |a(s) − b(u)|: 401 × 401 points, then
/// alternating exact projections (clamped) from the best pair, which
/// converge on this convex quadratic.
fn brute_distance(a: &Segment, b: &Segment) -> f64 {
    let at = |s: &Segment, t: f64| {
        [
            s.a[0] + t * (s.b[0] - s.a[0]),
            s.a[1] + t * (s.b[1] - s.a[1]),
        ]
    };
    let d = |s: f64, u: f64| {
        let (p, q) = (at(a, s), at(b, u));
        (p[0] - q[0]).hypot(p[1] - q[1])
    };
    // The parameter on `s` of the point nearest p.
    let project = |s: &Segment, p: [f64; 2]| {
        let v = [s.b[0] - s.a[0], s.b[1] - s.a[1]];
        let len2 = v[0] * v[0] + v[1] * v[1];
        if len2 == 0.0 {
            return 0.0;
        }
        (((p[0] - s.a[0]) * v[0] + (p[1] - s.a[1]) * v[1]) / len2).clamp(0.0, 1.0)
    };
    let n = 400;
    let mut best = (f64::INFINITY, 0.0, 0.0);
    for i in 0..=n {
        for j in 0..=n {
            let (s, u) = (i as f64 / n as f64, j as f64 / n as f64);
            let v = d(s, u);
            if v < best.0 {
                best = (v, s, u);
            }
        }
    }
    let (mut m, _, mut u) = best;
    let mut s;
    for _ in 0..100_000 {
        s = project(a, at(b, u));
        u = project(b, at(a, s));
        m = m.min(d(s, u));
    }
    m
}

/// The penetration depth of two crossing segments as the least support
/// value of their Minkowski difference over directions: min over unit w of
/// max over the end points of w·(a_i − b_j), by 3600 directions and a
/// golden-section refinement.
fn brute_depth(a: &Segment, b: &Segment) -> f64 {
    let h = |t: f64| {
        let w = [t.cos(), t.sin()];
        let mut m = f64::NEG_INFINITY;
        for p in [a.a, a.b] {
            for q in [b.a, b.b] {
                m = m.max(w[0] * (p[0] - q[0]) + w[1] * (p[1] - q[1]));
            }
        }
        m
    };
    let n = 3600;
    let tau = std::f64::consts::TAU;
    let k = (0..n)
        .min_by(|&i, &j| h(tau * i as f64 / n as f64).total_cmp(&h(tau * j as f64 / n as f64)))
        .unwrap();
    let (lo, hi) = (
        tau * (k as f64 - 1.0) / n as f64,
        tau * (k as f64 + 1.0) / n as f64,
    );
    -golden_max(&|t| -h(t), lo, hi, 1e-15).1
}

fn point() -> impl Strategy<Value = [f64; 2]> {
    [-1.0f64..1.0, -1.0f64..1.0]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(96))]

    #[test]
    fn signed_distances_match_the_independent_computation(
        a0 in point(), a1 in point(), b0 in point(), b1 in point()
    ) {
        let (a, b) = (Segment::new(a0, a1), Segment::new(b0, b1));
        let got = a.signed_distance(&b);
        let dist = brute_distance(&a, &b);
        if got >= 0.0 {
            prop_assert!((got - dist).abs() <= 1e-9, "{got} vs {dist}");
        } else {
            prop_assert!(dist <= 1e-9, "crossing, yet {dist} apart");
            let depth = brute_depth(&a, &b);
            prop_assert!((-got - depth).abs() <= 1e-9, "depth {} vs {depth}", -got);
        }
        prop_assert!((got - b.signed_distance(&a)).abs() <= 1e-12);
    }

    #[test]
    fn the_scene_s_arm_is_the_inverse_kinematics(
        x in -1.0f64..0.0, y in -1.0f64..0.0, phi in 0.0f64..std::f64::consts::FRAC_PI_2
    ) {
        let file = params("door-closer-robot.toml");
        let m = file.mechanism;
        let scene = Scene::new(&m, &robot());
        let base = [x, y];
        let k = scene.knob(phi);
        let d = (k[0] - x).hypot(k[1] - y);
        prop_assume!(d < m.l1 + m.l2 - 1e-6 && d > (m.l1 - m.l2).abs() + 1e-6);
        let th = theta_at(&m, &base, phi);
        let e = scene.elbow_point(base, phi, 1.0);
        prop_assert!((e[0] - x - m.l1 * th[0].cos()).abs() < 1e-12);
        prop_assert!((e[1] - y - m.l1 * th[0].sin()).abs() < 1e-12);
        // The mirrored elbow also holds the knob, on the other side.
        for sign in [1.0, -1.0] {
            let e = scene.elbow_point(base, phi, sign);
            prop_assert!(((e[0] - x).hypot(e[1] - y) - m.l1).abs() < 1e-12);
            prop_assert!(((e[0] - k[0]).hypot(e[1] - k[1]) - m.l2).abs() < 1e-12);
        }
    }

    #[test]
    fn the_least_clearance_over_the_swing_matches_a_brute_force_sweep(
        x in -1.2f64..0.2, y in -1.2f64..0.1, elbow in prop::sample::select(vec![1.0, -1.0])
    ) {
        let file = params("door-closer-robot.toml");
        let scene = Scene::new(&file.mechanism, &robot());
        let base = [x, y];
        let phi_t = file.task.final_angle;
        // Only where the arm reaches the whole arc is the pose defined.
        let reach = Reachability::new(&file.mechanism, &file.task);
        prop_assume!(!matches!(reach.check(&base), Reach::Unreachable { .. }));
        let got = least(&scene, base, elbow, phi_t);
        let f = |p: f64| scene.contact(base, p, elbow).clearance;
        let n = 20000;
        let (mut best, mut at) = (f64::INFINITY, 0.0);
        for k in 0..=n {
            let p = phi_t * k as f64 / n as f64;
            if f(p) < best {
                (best, at) = (f(p), p);
            }
        }
        let step = phi_t / n as f64;
        let refined = -golden_max(&|p| -f(p), (at - step).max(0.0), (at + step).min(phi_t), 1e-15).1;
        let brute = best.min(refined);
        // The sweep is 20 times denser than the candidates, and refined.
        prop_assert!(got.value <= brute + 1e-9, "{} above the sweep's {brute}", got.value);
        prop_assert!(got.value >= brute - 1e-9, "{} below the sweep's {brute}", got.value);
        prop_assert!((f(got.phi) - got.value).abs() <= 1e-12);
    }
}

fn coarse() -> GridSpec {
    GridSpec {
        x: (-1.0, 0.0),
        y: (-1.0, 0.0),
        step: 0.1,
    }
}

/// The coarse grid of `file` with `geometry`, the best base and its J.
fn best_base(
    file: &ParamsFile,
    geometry: Option<Geometry>,
) -> ([f64; 2], f64, Vec<door::base::BaseResult>) {
    let d = GeneratedModel::for_mechanism(&file.mechanism);
    let opts = Options {
        geometry,
        ..Options::default()
    };
    let opt = BaseSolver::new(&d, &file.mechanism, &file.task, opts);
    let g = solve_grid(&opt, &coarse(), &GridOptions::default(), None).expect("a grid");
    let b = g.best().expect("a best base");
    ([b.x, b.y], b.cost.unwrap(), g.points)
}

#[test]
fn where_the_door_would_hit_the_robot_the_grid_picks_a_clear_base_at_a_higher_cost() {
    let file = params("door-closer.toml");
    let (free, j_free, _) = best_base(&file, None);
    let g = robot();
    let scene = Scene::new(&file.mechanism, &g);
    let phi_t = file.task.final_angle;
    // Without geometry the best base is inside the swing.
    let c = least(&scene, free, 1.0, phi_t);
    assert!(c.value < 0.0, "{free:?}: {}", c.describe());
    let (clear, j_clear, points) = best_base(&file, Some(g));
    assert_ne!(clear, free);
    assert!(j_clear > j_free, "{j_clear} vs {j_free}");
    // Every base reported ok is clear by the brute-force sweep, and every
    // base inside the swept sector (within the base radius and the leaf's
    // half thickness of it) collides.
    let width = g.door_width;
    let reach = g.base_radius + 0.5 * g.door_thickness;
    for p in &points {
        let b = [p.x, p.y];
        let f = |phi: f64| scene.contact(b, phi, 1.0).clearance;
        let sweep = (0..=4000)
            .map(|k| f(phi_t * k as f64 / 4000.0))
            .fold(f64::INFINITY, f64::min);
        if p.status.is_ok() {
            assert!(sweep >= -1e-9, "{b:?} is ok but {sweep} m clear");
        }
        let (r, ang) = (p.x.hypot(p.y), (-p.y).atan2(-p.x));
        let in_sector = r < width + reach && (0.0..=phi_t).contains(&ang);
        if in_sector && !matches!(p.status, PointStatus::Unreachable { .. }) {
            assert!(
                matches!(p.status, PointStatus::Collides { .. }),
                "{b:?} is inside the swept sector: {}",
                p.status
            );
        }
    }
}
