//! At the singular location S itself (rest enforced at both ends) the time
//! histories are finite, and their values at t = 0 and t = T, one-sided
//! limits through (21), agree with the regular formulas just inside (0, T),
//! on either elbow branch (the limit's side follows the branch).

use door::base::history::{history, sample_at};
use door::base::{BaseSolver, Options};
use door::dynamics::generated::GeneratedModel;
use door::dynamics::handwritten::Handwritten;
use door::dynamics::reach::Reachability;
use door::dynamics::Dynamics;
use door::params::{Mechanism, Source, ELBOW_NEGATIVE};

fn check<D: Dynamics>(d: &D, m: &Mechanism) {
    let f = Source::paper().file;
    let s = Reachability::new(m, &f.task).singular_location().unwrap();
    let opt = BaseSolver::new(d, m, &f.task, Options::default());
    let r = opt.solve_at(s, None);
    assert_eq!(r.status.label(), "singular");
    let rep = r.report.expect("the rest-enforced solve at S");
    let traj = opt.trajectory(&rep.phi);
    let t_end = f.task.duration;

    let h = history(d, &traj, s, t_end, 401);
    for i in &h {
        let (tau, force) = (i.tau.expect("finite τ"), i.force.expect("finite F"));
        assert!(tau.iter().chain(&force).all(|v| v.is_finite()), "{i:?}");
    }
    for (end, inside) in [(0.0, [1e-2, 1e-3]), (t_end, [t_end - 1e-2, t_end - 1e-3])] {
        let lim = sample_at(d, &traj, s, t_end, end);
        let scale = lim.tau[0].hypot(lim.tau[1]);
        assert!(
            scale > 1e-6,
            "a bounded, non-zero torque at the end: {lim:?}"
        );
        let err = |t: f64| {
            let v = sample_at(d, &traj, s, t_end, t);
            (v.tau[0] - lim.tau[0]).hypot(v.tau[1] - lim.tau[1]) / scale
        };
        let (far, near) = (err(inside[0]), err(inside[1]));
        // Just inside, the arm bends to the side of its branch.
        let bent = sample_at(d, &traj, s, t_end, inside[1]).theta[1];
        assert!(bent * m.elbow > 0.0, "θ2 = {bent} on elbow {}", m.elbow);
        // The regular values approach the limit like O(t): ten times closer
        // for a ten times shorter time. (Much closer than 1e-3 s the float
        // rounding of S itself, θ2 ≈ 2e-8 at the end, takes over.)
        assert!(
            near < 3e-3,
            "limit at t = {end}: relative error {near} just inside"
        );
        assert!(
            (5.0..20.0).contains(&(far / near)),
            "O(t) convergence: {far} then {near}"
        );
    }
}

fn paper() -> Mechanism {
    Source::paper().file.mechanism
}

fn negative() -> Mechanism {
    Mechanism {
        elbow: ELBOW_NEGATIVE,
        ..paper()
    }
}

#[test]
fn generated_histories_at_s_are_finite_and_continuous() {
    check(&GeneratedModel::for_mechanism(&paper()), &paper());
}

#[test]
fn handwritten_histories_at_s_are_finite_and_continuous() {
    check(&Handwritten::new(paper()), &paper());
}

#[test]
fn generated_histories_at_s_on_the_negative_elbow_are_finite_and_continuous() {
    check(&GeneratedModel::for_mechanism(&negative()), &negative());
}

#[test]
fn handwritten_histories_at_s_on_the_negative_elbow_are_finite_and_continuous() {
    check(&Handwritten::new(negative()), &negative());
}
