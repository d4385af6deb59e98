//! The elbow branch as a choice (the robot-has-a-body issue): a physics
//! check of the mirrored branch, "best" keeping the better one, and the
//! real doors with the robot's body clear of the door and its swing.

use door::base::{BaseSolver, Options};
use door::dynamics::generated::GeneratedModel;
use door::geometry::Scene;
use door::params::Elbow;

use crate::support::{paper, params, reproduction};

/// J at `base` on `elbow`, the paper's free door.
fn cost(base: [f64; 2], elbow: Elbow) -> f64 {
    let f = paper();
    let d = GeneratedModel::for_mechanism(&f.mechanism);
    let opts = Options {
        elbow,
        ..Options::default()
    };
    let r = BaseSolver::new(&d, &f.mechanism, &f.task, opts).solve_at(base, None);
    assert!(r.status.is_ok(), "{base:?} {elbow:?}: {}", r.status);
    assert_eq!(r.elbow, elbow);
    r.cost.unwrap()
}

#[test]
fn a_free_door_mirrored_about_the_diagonal_on_the_other_elbow_costs_the_same() {
    // With φ_T = π/2 the reflection y ↔ x maps the knob's arc onto itself
    // run backwards (φ → π/2 − φ), and turns the elbow over; a free door's
    // dynamics are time-reversible, so the motion φ'(t) = π/2 − φ(T − t)
    // at the mirrored base on the other elbow has the same ∫τ².
    for base in [[-0.7, -0.6], [-0.3, -0.8], [-0.8, -0.45], [-0.55, -0.9]] {
        let mirrored = [base[1], base[0]];
        let (a, b) = (cost(base, Elbow::Positive), cost(mirrored, Elbow::Negative));
        assert!((a - b).abs() <= 1e-7 * a, "{base:?}: {a} vs {b}");
        // And the branches differ off the diagonal, so this is no identity.
        let c = cost(base, Elbow::Negative);
        assert!((a - c).abs() > 1e-3 * a, "{base:?}: both elbows give {a}");
    }
}

#[test]
fn best_keeps_the_cheaper_elbow() {
    for base in [[-0.3, -0.8], [-0.6, -0.2]] {
        let (p, n) = (cost(base, Elbow::Positive), cost(base, Elbow::Negative));
        let f = paper();
        let d = GeneratedModel::for_mechanism(&f.mechanism);
        let opts = Options {
            elbow: Elbow::Best,
            ..Options::default()
        };
        let r = BaseSolver::new(&d, &f.mechanism, &f.task, opts).solve_at(base, None);
        let want = if n < p {
            Elbow::Negative
        } else {
            Elbow::Positive
        };
        assert_eq!(r.elbow, want, "{base:?}: {p} / {n}");
        assert_eq!(r.cost.unwrap(), p.min(n));
    }
}

#[test]
fn the_real_doors_with_the_body_park_clear_of_the_door_and_its_swing() {
    let r = reproduction();
    let file = params("door-closer-robot.toml");
    let g = file.geometry.unwrap();
    let scene = Scene::new(&file.mechanism, &g);
    let phi_t = file.task.final_angle;
    assert_eq!(r.real_doors_body.len(), 4);
    for d in &r.real_doors_body {
        let b = d.at_best.as_ref().expect("a best base");
        let base = b.base();
        // Outside the sector the leaf sweeps, by the footprint and the
        // leaf's half thickness.
        let sector = (0..=4000)
            .map(|k| {
                let phi = phi_t * k as f64 / 4000.0;
                let edge = [-g.door_width * phi.cos(), -g.door_width * phi.sin()];
                door::geometry::Segment::new([0.0, 0.0], edge).distance_to(base)
            })
            .fold(f64::INFINITY, f64::min);
        assert!(
            sector >= g.base_radius + 0.5 * g.door_thickness,
            "size {}: {base:?} is {sector} m from the swept sector",
            d.size
        );
        // Clear over the swing by a dense sweep on its own branch.
        let e = if b.elbow == Elbow::Negative {
            -1.0
        } else {
            1.0
        };
        let least = (0..=4000)
            .map(|k| scene.contact(base, phi_t * k as f64 / 4000.0, e).clearance)
            .fold(f64::INFINITY, f64::min);
        assert!(least >= 0.0, "size {}: {base:?} {least}", d.size);
    }
}
