//! Several local minima (the real-doors issue): with a closer the motion
//! problem at one base has ends that differ by tens of per cent; the
//! multi-start solve must keep the best one, including against random
//! starts it never tried.

use door::base::{BaseSolver, Options, PointStatus, AUTO_STARTS_WITH_CLOSER};
use door::dynamics::generated::GeneratedModel;

use crate::support::{door_opt, params, stdout};

/// Bases of the closer's coarse grid where the starts disagree most.
const BASES: [[f64; 2]; 3] = [[-0.45, -0.4], [-0.5, -0.25], [-0.5, -0.15]];

/// A deterministic pseudo-random number in [0, 1).
fn rand(k: u64) -> f64 {
    let mut z = k.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
}

#[test]
fn the_multi_start_solve_keeps_the_best_local_minimum() {
    let file = params("door-closer.toml");
    let (m, t) = (&file.mechanism, &file.task);
    let d = GeneratedModel::for_mechanism(m);
    let opt = BaseSolver::new(&d, m, t, Options::default());
    let mut spread_seen = 1.0f64;
    for base in BASES {
        let r = opt.solve_at(base, None);
        assert_eq!(r.status, PointStatus::Ok, "{base:?}: {}", r.status);
        let best = r.cost.unwrap();
        let starts = r.report.as_ref().unwrap().starts.clone().unwrap();
        assert_eq!(starts.count, AUTO_STARTS_WITH_CLOSER);
        // Each candidate alone, solved in full: the kept end is the best of
        // them, to 1e-9 both ways (a pick that dropped or abandoned the best
        // candidate, or kept a worse one, fails).
        let mut ends = Vec::new();
        for k in 0..AUTO_STARTS_WITH_CLOSER {
            let e = opt.solve_at_from(base, &opt.start_candidate(k));
            if let (PointStatus::Ok, Some(c)) = (&e.status, e.cost) {
                ends.push(c);
            }
        }
        let lo = ends.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = ends.iter().copied().fold(0.0, f64::max);
        assert!(
            (best - lo).abs() <= 1e-9 * lo,
            "{base:?}: kept {best}, the best start alone gave {lo}"
        );
        // The kept motion is a minimum: solved again from itself, J does
        // not fall.
        let again = opt.solve_at_from(base, &r.report.as_ref().unwrap().coords);
        let ja = again.cost.unwrap();
        assert!(
            ja >= best * (1.0 - 1e-7),
            "{base:?}: kept {best}, re-solved from it {ja}"
        );
        spread_seen = spread_seen.max(hi / lo);
        // Other random monotone starts than the candidates' (another seed,
        // wider e and f).
        for k in 0..16u64 {
            let mut knots: Vec<f64> = (0..3)
                .map(|j| rand(7 + 100 * k + j) * t.final_angle)
                .collect();
            knots.sort_by(f64::total_cmp);
            let mut phi = vec![0.0; 11];
            phi[..3].copy_from_slice(&knots);
            for (j, v) in phi.iter_mut().enumerate().skip(3) {
                *v = 8.0 * (rand(7 + 100 * k + 10 + j as u64) - 0.5);
            }
            let e = opt.solve_at_from(base, &opt.coordinates_of(&phi));
            if let (PointStatus::Ok, Some(c)) = (&e.status, e.cost) {
                assert!(
                    best <= c * (1.0 + 1e-6),
                    "{base:?}: the multi-start kept J = {best}, a random start found {c}"
                );
            }
        }
    }
    // The test has teeth: single starts end in minima far apart.
    assert!(
        spread_seen > 1.2,
        "the starts' ends differ by only {spread_seen}×"
    );
}

/// A free door's one cubic start can run out of iterations (the door's
/// centre of mass at 0.2 m, 5 kg, a base 5 cm from the hinge line): the
/// retry then runs a closer's starts, so the base is no hole in a map,
/// and ends in the minimum that `--starts 8` finds.
#[test]
fn a_free_door_that_runs_out_is_retried_from_several_starts() {
    let args = |extra: &[&str]| -> Vec<String> {
        let mut a: Vec<String> = ["--set", "door.com=0.2", "--set", "door.mass=5", "optimize"]
            .map(String::from)
            .to_vec();
        a.extend(extra.iter().map(|s| s.to_string()));
        a.extend(["--base=-0.05,-0.5", "--json"].map(String::from));
        a
    };
    let solve = |extra: &[&str]| -> serde_json::Value {
        let a = args(extra);
        let refs: Vec<&str> = a.iter().map(String::as_str).collect();
        serde_json::from_str(&stdout(&door_opt(&refs))).expect("JSON")
    };
    // Teeth: the single start alone (the count fixed, so no retry from
    // more) runs out.
    let one = solve(&["--starts", "1"]);
    assert_eq!(one["status"], "failed", "{one}");
    assert!(one["reason"].as_str().unwrap().contains("iteration limit"));
    let auto = solve(&[]);
    let eight = solve(&["--starts", "8"]);
    assert_eq!(auto["status"], "ok", "{}", auto["reason"]);
    let (a, e) = (
        auto["cost"].as_f64().unwrap(),
        eight["cost"].as_f64().unwrap(),
    );
    // The same minimum, no higher (the retry's larger budget may take it
    // further down).
    assert!(
        a <= e * (1.0 + 1e-9) && a >= e * (1.0 - 1e-6),
        "retried {a}, eight starts {e}"
    );
}
