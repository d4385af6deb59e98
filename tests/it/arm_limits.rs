//! The arm's limits (the real-arms issue): torque limits against the free
//! solve and against their own least scale, joint ranges and the base
//! heading in closed form against a brute-force sweep, and J's invariance
//! under the heading.

use door::base::{BaseSolver, Options, PointStatus};
use door::dynamics::generated::GeneratedModel;
use door::dynamics::Mechanics;
use door::limits::joints::{check, theta_at, wrap};
use door::params::{ArmLimits, Source};
use proptest::prelude::*;

/// `f` on the paper's solver with these torque limits.
fn with_torque<R>(
    torque: Option<[f64; 2]>,
    f: impl FnOnce(&BaseSolver<'_, GeneratedModel, 2>) -> R,
) -> R {
    let src = Source::paper();
    let (m, t) = (&src.file.mechanism, &src.file.task);
    let d = GeneratedModel::for_mechanism(m);
    let mut o = Options::default();
    o.arm.torque_max = torque.map(|t| t.to_vec());
    let opt = BaseSolver::new(&d, m, t, o);
    f(&opt)
}

const BASES: [[f64; 2]; 4] = [[-0.911, -0.911], [-0.9, -0.9], [-0.7, -0.7], [-0.5, -0.8]];

#[test]
fn loose_torque_limits_give_the_free_cost() {
    let free: Vec<Option<f64>> = with_torque(None, |o| {
        BASES.iter().map(|b| o.solve_at(*b, None).cost).collect()
    });
    with_torque(Some([1e3, 1e3]), |o| {
        for (b, f) in BASES.iter().zip(&free) {
            let r = o.solve_at(*b, None);
            let (c, f) = (r.cost.unwrap(), f.unwrap());
            assert!((c - f).abs() <= 1e-9 * f, "{b:?}: {c} vs {f}");
            let t = r.torque.unwrap();
            assert!(t.scale < 0.01 && t.peak.unwrap() < 0.01, "{t:?}");
            assert!(t.scale <= t.peak.unwrap() * (1.0 + 1e-9), "{t:?}");
        }
    });
}

#[test]
fn limited_cost_is_never_below_the_free_one_and_the_limits_hold() {
    // Limits between the least scale and the free optimum's peak at each
    // base: the limited solve is feasible, active and costs more.
    let src = Source::paper();
    let (m, t) = (&src.file.mechanism, &src.file.task);
    let d = GeneratedModel::for_mechanism(m);
    let free = BaseSolver::new(&d, m, t, Options::default());
    for b in [[-0.911, -0.911], [-0.9, -0.9], [-0.85, -0.88]] {
        let f = free.solve_at(b, None);
        let jf = f.cost.unwrap();
        // The free optimum's peaks, from a loose-limit solve.
        let mut o = Options::default();
        o.arm.torque_max = Some(vec![1.0, 1.0]);
        let probe = BaseSolver::new(&d, m, t, o).solve_at(b, None);
        let tp = probe.torque.unwrap();
        assert!(tp.scale < 1e9);
        let peaks = door::base::history::history(
            &d,
            &free.trajectory(&f.report.as_ref().unwrap().phi),
            b,
            t.duration,
            4001,
        )
        .iter()
        .fold([0.0f64; 2], |a, i| {
            let tau = i.tau.unwrap();
            [a[0].max(tau[0].abs()), a[1].max(tau[1].abs())]
        });
        // 95 % of the free peaks, but no less than the least scale allows.
        let lim = [peaks[0] * 0.95, peaks[1] * 0.95];
        let mut o = Options::default();
        o.arm.torque_max = Some(lim.to_vec());
        let r = BaseSolver::new(&d, m, t, o).solve_at(b, None);
        let info = r.torque.unwrap();
        if info.scale >= 1.0 {
            assert!(
                matches!(r.status, PointStatus::Infeasible { .. }),
                "{b:?}: {}",
                r.status
            );
            continue;
        }
        assert_eq!(r.status, PointStatus::Ok, "{b:?}: {}", r.status);
        let jl = r.cost.unwrap();
        assert!(jl >= jf * (1.0 - 1e-9), "{b:?}: limited {jl} < free {jf}");
        let p = info.peak.unwrap();
        assert!(p <= 1.0 + 1e-9 && p > 0.99, "{b:?}: peak {p}");
        // Independently: every joint within its limit on 20001 instants.
        let h = door::base::history::history(
            &d,
            &free.trajectory(&r.report.as_ref().unwrap().phi),
            b,
            t.duration,
            20001,
        );
        for i in &h {
            let tau = i.tau.unwrap();
            assert!(tau[0].abs() <= lim[0] * (1.0 + 1e-9) && tau[1].abs() <= lim[1] * (1.0 + 1e-9));
        }
    }
}

#[test]
fn an_infeasible_base_reports_its_scale_and_that_scale_is_feasible() {
    let lim = [1.8, 3.5];
    for b in [[-0.7, -0.7], [-0.85, -0.85], [-0.5, -0.8]] {
        let scale = with_torque(Some(lim), |o| {
            let r = o.solve_at(b, None);
            let PointStatus::Infeasible {
                reason,
                torque_scale: Some(s),
                ..
            } = &r.status
            else {
                panic!("{b:?}: {}", r.status);
            };
            assert!(*s > 1.0 && reason.contains("torque limits"), "{reason}");
            assert_eq!(r.torque.unwrap().scale, *s);
            *s
        });
        // The limits scaled by s × 1.001 admit a motion.
        let scaled = [lim[0] * scale * 1.001, lim[1] * scale * 1.001];
        with_torque(Some(scaled), |o| {
            let r = o.solve_at(b, None);
            assert_eq!(
                r.status,
                PointStatus::Ok,
                "{b:?} at s = {scale}: {}",
                r.status
            );
            let p = r.torque.unwrap().peak.unwrap();
            assert!(p <= 1.0 + 1e-9, "{b:?}: {p}");
        });
    }
}

/// θ1's extremes along the arc by brute force (4001 unwrapped samples),
/// and whether heading h keeps θ1 − h in [lo, hi] for some turn.
fn brute(m: &door::params::Mechanism, b: [f64; 2], phi_t: f64) -> (f64, f64) {
    let mut prev = theta_at(m, &b, 0.0)[0];
    let (mut mn, mut mx) = (prev, prev);
    for k in 1..=4000 {
        let mut v = theta_at(m, &b, phi_t * k as f64 / 4000.0)[0];
        v -= std::f64::consts::TAU * ((v - prev) / std::f64::consts::TAU).round();
        mn = mn.min(v);
        mx = mx.max(v);
        prev = v;
    }
    (mn, mx)
}

fn fits(ext: (f64, f64), h: f64, lo: f64, hi: f64) -> bool {
    (-3..=3).any(|k| {
        let s = h + std::f64::consts::TAU * k as f64;
        ext.0 - s >= lo && ext.1 - s <= hi
    })
}

/// The closed-form heading interval against [`brute`], at `m`'s branch.
fn heading_interval_matches_brute_force(
    m: &door::params::Mechanism,
    b: [f64; 2],
    lo: f64,
    width: f64,
) -> Result<(), TestCaseError> {
    let t = &Source::paper().file.task;
    let limits = ArmLimits {
        joint_min: vec![lo, -10.0],
        joint_max: vec![lo + width, 10.0],
        ..ArmLimits::default()
    };
    let reach = door::dynamics::reach::Reachability::new(m, t);
    prop_assume!(matches!(
        reach.check(&b),
        door::dynamics::reach::Reach::Usable { .. }
    ));
    let ext = brute(m, b, t.final_angle);
    let grid: Vec<f64> = (0..20000)
        .map(|k| -std::f64::consts::PI + std::f64::consts::TAU * k as f64 / 20000.0)
        .collect();
    let any_fits = grid.iter().any(|h| fits(ext, *h, lo, lo + width));
    match check(m, t, &b, &limits, None) {
        Ok(c) => {
            let iv = c.heading.unwrap();
            prop_assert!(any_fits);
            // The closed form and the sweep agree on every heading of the
            // grid, but within the sweep's resolution of θ1's extremes
            // (4001 samples) of the interval's ends.
            for h in &grid {
                let edge = wrap(h - iv.lo).abs().min(wrap(h - iv.hi).abs());
                if edge > 1e-4 {
                    prop_assert_eq!(
                        iv.miss(*h) == 0.0,
                        fits(ext, *h, lo, lo + width),
                        "h = {}",
                        h
                    );
                }
            }
            // The middle is a valid heading.
            prop_assert!(check(m, t, &b, &limits, Some(iv.middle())).is_ok());
        }
        Err(o) => {
            prop_assert_eq!(o.joint, 1);
            // No heading fits, but perhaps within the sweep's resolution.
            prop_assert!(!any_fits || o.by < 1e-4, "headings fit, but: {}", o.reason);
        }
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(40))]

    #[test]
    fn the_heading_interval_matches_a_brute_force_sweep(
        bx in -1.0f64..-0.3, by in -1.0f64..-0.3,
        lo in -2.0f64..0.0, width in 0.8f64..3.0,
    ) {
        heading_interval_matches_brute_force(&Source::paper().file.mechanism, [bx, by], lo, width)?;
    }

    #[test]
    fn the_heading_interval_matches_a_brute_force_sweep_on_the_negative_elbow(
        bx in -1.0f64..-0.3, by in -1.0f64..-0.3,
        lo in -2.0f64..0.0, width in 0.8f64..3.0,
    ) {
        let m = door::params::Mechanism {
            elbow: door::params::ELBOW_NEGATIVE,
            ..Source::paper().file.mechanism
        };
        heading_interval_matches_brute_force(&m, [bx, by], lo, width)?;
    }
}

#[test]
fn theta2_out_of_range_names_the_joint_and_by_how_much() {
    let src = Source::paper();
    let (m, t) = (&src.file.mechanism, &src.file.task);
    let limits = ArmLimits {
        joint_min: vec![-10.0, 0.5],
        joint_max: vec![10.0, 3.0],
        ..ArmLimits::default()
    };
    // Near S the arm is nearly stretched at both ends: θ2 → 0 < 0.5.
    let b = [-0.9, -0.9];
    let o = check(m, t, &b, &limits, Some(0.0)).unwrap_err();
    assert_eq!(o.joint, 2);
    let t2 = door::limits::joints::theta2_range(m, t, &b);
    assert!((o.by - (0.5 - t2[0])).abs() < 1e-12, "{o:?} {t2:?}");
    // Brute force agrees with the closed-form θ2 range.
    let dense = (0..=20000).map(|k| theta_at(m, &b, t.final_angle * k as f64 / 20000.0)[1]);
    let (mn, mx) = dense.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, c), v| {
        (a.min(v), c.max(v))
    });
    assert!(
        (mn - t2[0]).abs() < 1e-9 && (mx - t2[1]).abs() < 1e-9,
        "{t2:?} vs {mn}, {mx}"
    );
    // Through the solver: the status, and no solve.
    let d = GeneratedModel::for_mechanism(m);
    let opts = Options {
        arm: limits,
        ..Options::default()
    };
    let r = BaseSolver::new(&d, m, t, opts).solve_at(b, None);
    let PointStatus::OutOfRange { joint, by, reason } = &r.status else {
        panic!("{}", r.status)
    };
    assert_eq!(*joint, 2);
    assert!(*by > 0.0 && reason.contains("θ2"), "{reason}");
    assert!(r.report.is_none() && r.cost.is_none());
}

#[test]
fn cost_does_not_depend_on_the_heading() {
    // The dynamics are invariant under a rotation of the arm's first joint:
    // M and h depend on θ2 alone.
    let src = Source::paper();
    let (m, t) = (&src.file.mechanism, &src.file.task);
    let d = GeneratedModel::for_mechanism(m);
    for th in [[0.3, 1.1], [-2.0, 0.4], [1.4, 2.5]] {
        let m0 = d.mass_matrix(&th);
        for shift in [0.7, -1.9, 3.0] {
            let m1 = d.mass_matrix(&[th[0] + shift, th[1]]);
            for i in 0..2 {
                for j in 0..2 {
                    assert!((m0[i][j] - m1[i][j]).abs() < 1e-14, "{th:?} {shift}");
                }
            }
        }
    }
    // And J with two headings in the interval, and with any, is the same.
    let limits = ArmLimits {
        joint_min: vec![-1.0, 0.0],
        joint_max: vec![1.0, 3.0],
        ..ArmLimits::default()
    };
    let b = [-0.9, -0.9];
    let iv = check(m, t, &b, &limits, None).unwrap().heading.unwrap();
    let mut costs = Vec::new();
    for (h, any) in [(iv.lo + 0.1, false), (iv.hi - 0.1, false), (0.0, true)] {
        let opts = Options {
            arm: ArmLimits {
                base_heading: h,
                ..limits.clone()
            },
            heading_any: any,
            ..Options::default()
        };
        let r = BaseSolver::new(&d, m, t, opts).solve_at(b, None);
        assert_eq!(r.status, PointStatus::Ok, "{h}: {}", r.status);
        if any {
            assert!((r.heading_used.unwrap() - iv.middle()).abs() < 1e-15);
        }
        costs.push(r.cost.unwrap());
    }
    assert!(costs.iter().all(|c| *c == costs[0]), "{costs:?}");
}
