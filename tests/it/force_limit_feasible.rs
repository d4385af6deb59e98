//! The motion-only side of Sec. VII: exact maxima of |φ̈|, the min–max
//! motion of each spline family and its smallest F_max, feasible starts.

use door::limits::path::{accel_maxima, PathMap};
use door::motion::{RestEnds, SplineKind, SplineMap, Subspace};
use door::params::Task;

fn task() -> Task {
    Task {
        duration: 2.0,
        final_angle: std::f64::consts::FRAC_PI_2,
        segments: 4,
    }
}

/// max |φ̈| on a dense uniform grid of a motion y.
fn dense_max(map: &SplineMap, sub: &Subspace, y: &[f64]) -> f64 {
    let tr = map.trajectory(&map.unscale(&sub.phi_hat(y)));
    (0..=20_000)
        .map(|k| tr.eval(2.0 * k as f64 / 20_000.0)[2].abs())
        .fold(0.0, f64::max)
}

#[test]
fn min_max_is_exact_and_no_perturbation_beats_it() {
    for kind in [SplineKind::Quintic, SplineKind::Cubic] {
        let map = SplineMap::new(&task());
        let sub = Subspace::new(&map, kind, RestEnds::NONE).unwrap();
        let am = PathMap::accel(&map, &sub);
        let y0 = sub.project(&map.scale(&map.initial_phi()));
        // The single cubic: max |φ̈| = 6 φ_T / T² at the ends.
        let cubic = am.max_abs(&y0);
        assert!((cubic - 6.0 * task().final_angle / 4.0).abs() < 1e-12);
        let mm = am.min_max(&y0, &[]);
        eprintln!(
            "{kind:?}: min max |φ̈| = {:.12} rad/s², y = {:?}",
            mm.accel, mm.y
        );
        // Exact maxima agree with a dense sampling.
        let dm = dense_max(&map, &sub, &mm.y);
        assert!(
            mm.accel >= dm - 1e-12 && mm.accel - dm < 1e-6 * dm,
            "{} vs {dm}",
            mm.accel
        );
        let tr = map.trajectory(&map.unscale(&sub.phi_hat(&mm.y)));
        let via_traj = accel_maxima(&tr, 2.0)
            .iter()
            .fold(0.0f64, |a, m| a.max(m.1));
        assert!((via_traj - mm.accel).abs() < 1e-12 * mm.accel);
        // Bang–bang is the bound over all motions: 4 φ_T / T².
        assert!(mm.accel > 4.0 * task().final_angle / 4.0);
        // No nearby motion does better (convex problem: local = global).
        for k in 0..200 {
            let y: Vec<f64> =
                mm.y.iter()
                    .enumerate()
                    .map(|(i, v)| v + 1e-3 * ((k * 31 + i * 17) as f64).sin())
                    .collect();
            assert!(am.max_abs(&y) >= mm.accel * (1.0 - 1e-10));
        }
        // A feasible start between the min–max motion and the cubic.
        let amax = 0.5 * (mm.accel + cubic);
        let s = am.feasible_start(&mm, &y0, amax).unwrap();
        let m = am.max_abs(&s);
        assert!(m < amax && m <= mm.accel + 0.5 * (amax - mm.accel) + 1e-12);
        assert!(am.feasible_start(&mm, &y0, 0.999 * mm.accel).is_none());
    }
}

mod unit {
    use door::limits::piece::piece_max;

    #[test]
    fn piece_max_finds_interior_extrema() {
        // p = s(1 − s) − 0.1: max |p| at s = 1/2 (0.15) beats the ends (0.1).
        let m = piece_max(&[-0.1, 1.0, -1.0, 0.0]);
        assert!((m.value - 0.15).abs() < 1e-15 && (m.s - 0.5).abs() < 1e-15);
        // A cubic with both critical points inside; dense check.
        let a = [0.2, -3.0, 6.5, -3.8];
        let m = piece_max(&a);
        let dense = (0..=100_000)
            .map(|k| {
                let s = k as f64 / 100_000.0;
                (a[0] + s * (a[1] + s * (a[2] + s * a[3]))).abs()
            })
            .fold(0.0, f64::max);
        assert!(m.value >= dense - 1e-14 && m.value - dense < 1e-9);
    }
}
