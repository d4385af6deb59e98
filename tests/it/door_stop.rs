//! The door stop 0 ≤ φ ≤ φ_T (the real-doors issue): the divided bounds
//! against the motion they bound, its min–max and solves within it, and
//! that it changes nothing for the paper's free door.

use door::base::{BaseSolver, Options, PointStatus};
use door::dynamics::generated::GeneratedModel;
use door::limits::path::{quantity_maxima, PathMap};
use door::limits::piece::critical_points;
use door::limits::roots::roots_in_unit;
use door::limits::{check_door_stop, PathBound};
use door::motion::spline::Trajectory;
use door::motion::{RestEnds, SplineKind, SplineMap, Subspace};
use door::params::{Mechanism, Source, Task};
use proptest::prelude::*;

use crate::support::params;

fn task() -> Task {
    Task {
        duration: 2.0,
        final_angle: std::f64::consts::FRAC_PI_2,
        segments: 4,
    }
}

/// min and max of φ on a dense grid of y's motion.
fn dense_phi(map: &SplineMap, sub: &Subspace, y: &[f64]) -> (f64, f64) {
    let tr = map.trajectory(&map.unscale(&sub.phi_hat(y)));
    (0..=20_000)
        .map(|k| tr.eval(2.0 * k as f64 / 20_000.0)[0])
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    /// The roots in (0, 1) are every sign change of a dense sampling.
    #[test]
    fn roots_in_unit_finds_every_crossing(a in proptest::collection::vec(-3.0f64..3.0, 6)) {
        let r = roots_in_unit(&a);
        let p = |s: f64| a.iter().rev().fold(0.0, |acc, c| acc * s + c);
        for s in &r {
            prop_assert!(p(*s).abs() < 1e-9 * a.iter().map(|c| c.abs()).sum::<f64>());
        }
        let n = 20_000;
        let changes = (0..n)
            .filter(|&k| p(k as f64 / n as f64).signum() != p((k + 1) as f64 / n as f64).signum())
            .count();
        // Double roots need not change sign; a dense grid sees no more than r.
        prop_assert!(changes <= r.len(), "{changes} sign changes, roots {r:?}");
    }

    /// The divided stop bounds are ≥ 0 exactly where φ is within [0, φ_T],
    /// and q = w·(φ, φ̇, φ̈) + c on the map equals the trajectory's.
    #[test]
    fn path_maps_agree_with_the_trajectory(
        dy in proptest::collection::vec(-0.3f64..0.3, 11),
        w in proptest::collection::vec(-2.0f64..2.0, 3),
        c in -1.0f64..1.0,
        start_rest in any::<bool>(),
    ) {
        let map = SplineMap::new(&task());
        let rest = RestEnds { start: start_rest, end: false };
        let sub = Subspace::new(&map, SplineKind::Quintic, rest).unwrap();
        let y0 = sub.project(&map.scale(&map.initial_phi()));
        let y: Vec<f64> = y0.iter().zip(&dy).map(|(a, b)| a + b).collect();
        let tr = map.trajectory(&map.unscale(&sub.phi_hat(&y)));
        let q = PathMap::new(&map, &sub, [w[0], w[1], w[2]], c);
        let mut row = vec![0.0; sub.dim()];
        for k in 0..=40 {
            let t = 2.0 * k as f64 / 40.0;
            let (i, s) = map.locate(t);
            let e = tr.eval(t);
            let want = w[0] * e[0] + w[1] * e[1] + w[2] * e[2] + c;
            let got = q.affine_at(i, s, &mut row) + row.iter().zip(&y).map(|(a, b)| a * b).sum::<f64>();
            prop_assert!((got - want).abs() < 1e-9 * (1.0 + want.abs()), "{got} vs {want}");
        }
        // The exact per-piece maxima of |q| agree with dense sampling.
        let exact = q.max_abs(&y);
        let via = quantity_maxima(&tr, 2.0, [w[0], w[1], w[2]], c).iter().fold(0.0f64, |a, m| a.max(m.1));
        let dense = (0..=20_000).map(|k| {
            let e = tr.eval(2.0 * k as f64 / 20_000.0);
            (w[0] * e[0] + w[1] * e[1] + w[2] * e[2] + c).abs()
        }).fold(0.0, f64::max);
        prop_assert!(exact >= dense - 1e-9 && exact - dense < 1e-5 * (1.0 + dense), "{exact} vs {dense}");
        prop_assert!((via - exact).abs() < 1e-9 * (1.0 + exact), "{via} vs {exact}");
        // The stop: holds iff the dense φ is inside (away from a touch).
        let [frame, open] = PathBound::door_stop(&map, &sub);
        let (lo, hi) = dense_phi(&map, &sub, &y);
        let holds = frame.holds(&y, 0.0) && open.holds(&y, 0.0);
        if lo < -1e-9 || hi > task().final_angle + 1e-9 {
            prop_assert!(!holds, "the stop holds though φ spans [{lo}, {hi}]");
        }
        if holds {
            prop_assert!(lo >= -1e-12 && hi <= task().final_angle + 1e-12, "[{lo}, {hi}]");
        }
    }
}

#[test]
fn critical_points_of_a_quintic_are_its_derivatives_roots() {
    // p′ = 5(s − 0.2)(s − 0.5)(s − 0.9)(s − 1.5) integrated: roots 0.2, 0.5, 0.9 inside.
    let r = [0.2, 0.5, 0.9, 1.5];
    // Expand Π(s − r_i) = Σ e_k s^k.
    let mut e = vec![1.0];
    for ri in r {
        let mut next = vec![0.0; e.len() + 1];
        for (k, c) in e.iter().enumerate() {
            next[k + 1] += c;
            next[k] -= ri * c;
        }
        e = next;
    }
    let p: Vec<f64> = std::iter::once(0.3)
        .chain(e.iter().enumerate().map(|(k, c)| 5.0 * c / (k + 1) as f64))
        .collect();
    let cp = critical_points(&p);
    assert_eq!(cp.len(), 3, "{cp:?}");
    for (got, want) in cp.iter().zip([0.2, 0.5, 0.9]) {
        assert!((got - want).abs() < 1e-12, "{cp:?}");
    }
}

/// The paper's arm and door with a closer (EN 1154 size 2 and the hinge).
fn closer() -> Mechanism {
    params("door-closer.toml").mechanism
}

#[test]
fn the_least_force_motion_with_a_closer_spring_needs_the_stop() {
    // With a spring the min–max |K₃| motion would swing the door into its
    // frame (there the spring pushes it open); within the stop it needs
    // more force, and keeps 0 ≤ φ ≤ φ_T.
    let map = SplineMap::new(&task());
    let sub = Subspace::new(&map, SplineKind::Quintic, RestEnds::NONE).unwrap();
    let m = Mechanism {
        closer_stiffness: 20.0,
        friction_coulomb: 0.0,
        ..closer()
    };
    let f = PathBound::force(&map, &sub, &m, 1e3, m.l3, m.hinge_inertia());
    let y0 = sub.project(&map.scale(&map.initial_phi()));
    let free = f.map.min_max(&y0, &[]);
    let stop = PathBound::door_stop(&map, &sub);
    let (lo, _) = dense_phi(&map, &sub, &free.y);
    assert!(
        lo < -1e-3,
        "without the stop the least-force motion passes the frame: min φ = {lo}"
    );
    let held = f.map.min_max(&y0, &stop);
    let (lo, hi) = dense_phi(&map, &sub, &held.y);
    assert!(
        lo >= -1e-9 && hi <= task().final_angle + 1e-9,
        "[{lo}, {hi}]"
    );
    assert!(
        held.accel > free.accel * (1.0 + 1e-6),
        "{} vs {}",
        held.accel,
        free.accel
    );
    // No motion within the stop does better (a convex problem: nearby
    // motions within it are no lower).
    for k in 0..200 {
        let y: Vec<f64> = held
            .y
            .iter()
            .enumerate()
            .map(|(i, v)| v + 1e-4 * ((k * 31 + i * 17) as f64).sin())
            .collect();
        if stop.iter().all(|b| b.holds(&y, 0.0)) {
            assert!(f.map.max_abs(&y) >= held.accel * (1.0 - 1e-7), "{k}");
        }
    }
}

#[test]
fn the_stop_changes_nothing_for_the_free_door() {
    // The paper's optima are monotone: with and without the stop, the same
    // numbers to the last bit, at bases of every kind.
    let src = Source::paper();
    let (m, t) = (&src.file.mechanism, &src.file.task);
    let d = GeneratedModel::for_mechanism(m);
    let with = BaseSolver::new(&d, m, t, Options::default());
    let without = BaseSolver::new(
        &d,
        m,
        t,
        Options {
            door_stop: false,
            ..Options::default()
        },
    );
    for base in [
        [-0.911, -0.911],
        [-0.9, -0.9],
        [-0.5, -0.5],
        [-0.8, -0.3],
        [-1.0, -0.5],
    ] {
        let (a, b) = (with.solve_at(base, None), without.solve_at(base, None));
        assert_eq!(a.status, b.status, "{base:?}");
        assert_eq!(a.cost, b.cost, "{base:?}");
        if let Some(r) = &a.report {
            assert!(with.door_stop_check(&r.phi).is_ok(), "{base:?}");
        }
    }
}

#[test]
fn with_a_closer_every_solve_keeps_the_stop() {
    // Without the stop the closer's optimum swings the door into its frame
    // at bases near the stretched reach; with it, every ok motion keeps
    // 0 ≤ φ ≤ φ_T on 20001 instants, and costs no less.
    let m = closer();
    let t = params("door-closer.toml").task;
    let d = GeneratedModel::for_mechanism(&m);
    let one = |door_stop| Options {
        door_stop,
        starts: Some(1),
        ..Options::default()
    };
    let with = BaseSolver::new(&d, &m, &t, one(true));
    let without = BaseSolver::new(&d, &m, &t, one(false));
    let mut passed = 0;
    for base in [
        [-0.911, -0.911],
        [-0.45, -0.95],
        [-0.45, -0.05],
        [-0.8, -0.6],
    ] {
        let a = with.solve_at(base, None);
        assert_eq!(a.status, PointStatus::Ok, "{base:?}: {}", a.status);
        let r = a.report.as_ref().unwrap();
        with.door_stop_check(&r.phi).unwrap();
        let b = without.solve_at(base, None);
        if let Some(rb) = &b.report {
            if with.door_stop_check(&rb.phi).is_err() {
                passed += 1;
                if let (PointStatus::Ok, Some(cb)) = (&b.status, b.cost) {
                    assert!(a.cost.unwrap() >= cb * (1.0 - 1e-9), "{base:?}");
                }
            }
        }
    }
    assert!(
        passed >= 2,
        "the free optimum passed the frame at only {passed} bases"
    );
}

/// The door-stop check as it was before issue 23, kept here only as the
/// reference: φ within [−1e−9, φ_T + 1e−9] at 20001 uniform instants and
/// at every piece's interior critical point. True where it holds.
fn dense_stop_holds(tr: &Trajectory, duration: f64, final_angle: f64) -> bool {
    const TOL: f64 = 1e-9;
    let c = tr.coefficients();
    let h = duration / c.len() as f64;
    let eval = |p: &[f64; 6], tau: f64| p.iter().rev().fold(0.0, |acc, v| acc * tau + v);
    let ok = |phi: f64| phi >= -TOL && phi <= final_angle + TOL;
    let n = 20_001;
    let uniform = (0..n).all(|k| {
        let t = duration * k as f64 / (n - 1) as f64;
        let i = ((t / h) as usize).min(c.len() - 1);
        ok(eval(&c[i], t - h * i as f64))
    });
    uniform
        && c.iter().all(|p| {
            let local: Vec<f64> = (0..6).map(|k| p[k] * h.powi(k as i32)).collect();
            critical_points(&local)
                .into_iter()
                .all(|s| ok(eval(p, h * s)))
        })
}

/// φ's extremes over [0, T]: every local best of a dense sampling,
/// refined by a golden-section search between its neighbours (only to
/// place motions at the check's tolerance edge, independently of it).
fn phi_range(tr: &Trajectory, duration: f64) -> (f64, f64) {
    let n = 20_000;
    let dt = duration / n as f64;
    let refine = |sign: f64| -> f64 {
        let f = |t: f64| sign * tr.eval(t.clamp(0.0, duration))[0];
        let v: Vec<f64> = (0..=n).map(|k| f(k as f64 * dt)).collect();
        let mut best = f64::NEG_INFINITY;
        for k in 0..=n {
            let left = if k == 0 { f64::NEG_INFINITY } else { v[k - 1] };
            let right = if k == n { f64::NEG_INFINITY } else { v[k + 1] };
            best = best.max(v[k]);
            if v[k] < left || v[k] < right {
                continue;
            }
            let (mut a, mut b) = ((k as f64 - 1.0) * dt, (k as f64 + 1.0) * dt);
            let g = 0.5 * (5f64.sqrt() - 1.0);
            for _ in 0..100 {
                let (c, d) = (b - g * (b - a), a + g * (b - a));
                if f(c) > f(d) {
                    b = d;
                } else {
                    a = c;
                }
            }
            best = best.max(f(0.5 * (a + b)));
        }
        best
    };
    (-refine(-1.0), refine(1.0))
}

/// The exact check's and the dense reference's verdicts at `phi`.
fn same_stop_verdict(map: &SplineMap, phi: &[f64]) -> (bool, bool) {
    let tr = map.trajectory(phi);
    let (t, fa) = (map.duration(), map.final_angle());
    let exact = check_door_stop(&tr, t, fa).is_ok();
    let dense = dense_stop_holds(&tr, t, fa);
    (exact, dense)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(3000))]

    /// The exact door-stop check (piece ends and critical points) gives the
    /// verdict of the dense uniform one on random motions of every size,
    /// from far inside the stop to far outside.
    #[test]
    fn the_exact_stop_check_agrees_with_dense_sampling(
        segments in 1usize..12,
        log_amp in -6.0f64..0.5,
        dir in proptest::collection::vec(-1.0f64..1.0, 35),
    ) {
        let map = SplineMap::new(&Task { segments, ..task() });
        let amp = 10f64.powf(log_amp);
        let phi: Vec<f64> = map
            .initial_phi()
            .iter()
            .zip(&dir)
            .map(|(p, d)| p + amp * d)
            .collect();
        let (exact, dense) = same_stop_verdict(&map, &phi);
        prop_assert_eq!(exact, dense, "amp {}", amp);
    }
}

#[test]
fn the_exact_stop_check_agrees_at_its_tolerance_edge() {
    // Motions on the segment from the single cubic (within the stop) to one
    // outside, placed where φ leaves the stop by 1e−9 ± 1e−12 rad: both
    // checks pass the first and fail the second.
    let map = SplineMap::new(&Task {
        segments: 6,
        ..task()
    });
    let (t, fa) = (map.duration(), map.final_angle());
    let p0 = map.initial_phi();
    let mut tested = 0;
    for k in 0..40 {
        let dir: Vec<f64> = (0..p0.len())
            .map(|i| ((k * 37 + i * 11) as f64 * 0.7).sin())
            .collect();
        let at = |lam: f64| -> Vec<f64> { p0.iter().zip(&dir).map(|(p, d)| p + lam * d).collect() };
        // The excess over the stop, exact enough near the edge.
        let excess = |lam: f64| {
            let (lo, hi) = phi_range(&map.trajectory(&at(lam)), t);
            (-lo).max(hi - fa)
        };
        if excess(1.0) < 1e-6 {
            continue;
        }
        let (mut lo, mut hi) = (0.0, 1.0);
        for _ in 0..80 {
            let mid = 0.5 * (lo + hi);
            if check_door_stop(&map.trajectory(&at(mid)), t, fa).is_ok() {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        // The edge found by the exact check is where the excess is 1e−9.
        let e = excess(hi);
        assert!((e - 1e-9).abs() < 1e-11, "{k}: excess {e:e} at the edge");
        // Step off the edge by about 1e−12 rad of excess either way.
        let slope = (excess(hi * 1.001) - excess(hi)) / (hi * 0.001);
        for (d, holds) in [(-1e-12, true), (1e-12, false)] {
            let (exact, dense) = same_stop_verdict(&map, &at(hi + d / slope));
            assert_eq!((exact, dense), (holds, holds), "{k}: {d:e}");
        }
        tested += 1;
    }
    assert!(tested >= 20, "only {tested} directions left the stop");
}

#[test]
fn the_exact_stop_check_agrees_on_solved_motions() {
    // Solves with and without the stop, the free door and the closer, at
    // bases across the map: the exact check's verdict is the dense one's on
    // every solved motion, and both verdicts occur.
    let closer_file = params("door-closer.toml");
    let paper = Source::paper();
    let mut counts = [0usize; 2];
    for (m, t) in [
        (&paper.file.mechanism, &paper.file.task),
        (&closer_file.mechanism, &closer_file.task),
    ] {
        let d = GeneratedModel::for_mechanism(m);
        for door_stop in [true, false] {
            let s = BaseSolver::new(
                &d,
                m,
                t,
                Options {
                    door_stop,
                    starts: Some(1),
                    ..Options::default()
                },
            );
            let map = s.spline();
            for i in 0..6 {
                for j in 0..6 {
                    let base = [-0.95 + 0.18 * i as f64, -0.95 + 0.18 * j as f64];
                    let r = s.solve_at(base, None);
                    let Some(rep) = &r.report else { continue };
                    let (exact, dense) = same_stop_verdict(map, &rep.phi);
                    assert_eq!(exact, dense, "{base:?}, stop {door_stop}");
                    assert_eq!(exact, s.door_stop_check(&rep.phi).is_ok());
                    counts[exact as usize] += 1;
                }
            }
        }
    }
    assert!(counts[0] >= 5 && counts[1] >= 50, "{counts:?}");
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(3000))]

    /// The allocation-free roots are the original heap implementation's to
    /// the bit, on polynomials of every degree up to 7, with roots placed
    /// inside (0, 1) (clustered, double and at the ends) or not.
    #[test]
    fn stack_roots_equal_the_heap_ones_bit_for_bit(
        roots in proptest::collection::vec(-0.5f64..1.5, 0..8),
        snap in proptest::collection::vec(0usize..4, 8),
        lead in -5.0f64..5.0,
        noise in proptest::collection::vec(-1e-9f64..1e-9, 8),
    ) {
        // Π (s − r_i), with some roots snapped to 0, 1 or their neighbour.
        let mut r = roots.clone();
        for i in 0..r.len() {
            match snap[i] {
                1 => r[i] = 0.0,
                2 if i > 0 => r[i] = r[i - 1],
                3 if i > 0 => r[i] = r[i - 1] + 1e-9,
                _ => {}
            }
        }
        let mut e = vec![lead];
        for ri in &r {
            let mut next = vec![0.0; e.len() + 1];
            for (k, c) in e.iter().enumerate() {
                next[k + 1] += c;
                next[k] -= ri * c;
            }
            e = next;
        }
        for (c, n) in e.iter_mut().zip(&noise) {
            *c += n;
        }
        let got = roots_in_unit(&e);
        let want = door::limits::roots::roots_heap(&e);
        let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        prop_assert_eq!(bits(&got), bits(&want), "{:?}", e);
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]

    /// The stop bounds' measure, which skips the pieces whose Bernstein
    /// hull cannot reach the max, is the fold over every piece's exact
    /// extremes to the bit, from motions far inside to far outside.
    #[test]
    fn the_stop_measure_equals_the_fold_over_every_piece(
        dy in proptest::collection::vec(-1.0f64..1.0, 11),
        log_amp in -8.0f64..0.0,
        start_rest in any::<bool>(),
        end_rest in any::<bool>(),
    ) {
        let map = SplineMap::new(&task());
        let rest = RestEnds { start: start_rest, end: end_rest };
        let sub = Subspace::new(&map, SplineKind::Quintic, rest).unwrap();
        let y0 = sub.project(&map.scale(&map.initial_phi()));
        let amp = 10f64.powf(log_amp);
        let y: Vec<f64> = y0.iter().zip(&dy).map(|(a, b)| a + amp * b).collect();
        for b in PathBound::door_stop(&map, &sub) {
            let want = (0..b.map.pieces()).fold(f64::NEG_INFINITY, |m, i| {
                let ((lo, _), (hi, _)) = b.map.extrema(i, &y);
                m.max(b.lo - lo).max(hi - b.hi)
            });
            prop_assert_eq!(b.measure(&y).to_bits(), want.to_bits(), "{:?}", b.kind);
        }
    }
}
