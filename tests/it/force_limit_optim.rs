//! Sec. VII through the optimiser: the limit holds between quadrature
//! nodes, never lowers the cost, vanishes when loose, and an impossible
//! limit is `infeasible` with the smallest F_max that would do.

use door::base::history::{history_limited, peaks};
use door::base::PointStatus;
use door::base::{BaseSolver, Options};
use door::dynamics::evaluator::{Evaluator, EvaluatorKind};
use door::motion::SplineKind;
use door::params::Source;

fn with_opt(
    kind: SplineKind,
    fmax: Option<f64>,
    mut body: impl FnMut(&dyn Fn(&[f64; 2]) -> Solved),
) {
    let src = Source::paper();
    let ev = Evaluator::new(EvaluatorKind::Generated, &src.file).unwrap();
    door::with_two_link!(&ev, d => {
        let opt = BaseSolver::new(d, &src.file.mechanism, &src.file.task,
            Options { kind, fmax, ..Options::default() });
        let solve = |b: &[f64; 2]| {
            let r = opt.solve_at(*b, None);
            let dense = match (fmax, &r.report) {
                (Some(f), Some(rep)) if r.status.is_ok() => {
                    let traj = opt.trajectory(&rep.phi);
                    Some(history_limited(d, &traj, *b, src.file.task.duration, 20_001, f))
                }
                _ => None,
            };
            Solved { status: r.status, cost: r.cost, dense, min_fmax: opt.min_fmax(),
                     inertia: door::dynamics::Kernel::hinge_inertia(d) }
        };
        body(&solve)
    }, _ => unreachable!("the paper's arm"));
}

struct Solved {
    status: PointStatus,
    cost: Option<f64>,
    dense: Option<Vec<door::base::history::Instant<2>>>,
    min_fmax: Option<f64>,
    inertia: f64,
}

/// Near the optimum, mid-grid, and two bases where the limit binds hard.
const BASES: [[f64; 2]; 4] = [[-0.91, -0.909], [-0.9, -0.9], [-0.8, -0.6], [-0.5, -0.9]];

#[test]
fn the_force_stays_within_the_limit_on_a_dense_grid() {
    with_opt(SplineKind::Quintic, Some(20.0), |solve| {
        for b in BASES {
            let s = solve(&b);
            assert!(s.status.is_ok(), "{b:?}: {}", s.status);
            let h = s.dense.unwrap();
            for i in &h {
                let f = i.force.expect("finite force everywhere");
                let n = f[0].hypot(f[1]);
                assert!(n <= 20.0 * (1.0 + 1e-9), "{b:?} t = {}: ‖F‖ = {n}", i.t);
            }
            // The limit is active: the free optimum there exceeds it.
            let peak = peaks(&h).force.unwrap().0;
            assert!(peak > 20.0 * (1.0 - 1e-6), "{b:?}: peak {peak}");
        }
    });
}

#[test]
fn the_limit_never_lowers_the_cost_and_a_loose_one_changes_nothing() {
    let mut free = Vec::new();
    with_opt(SplineKind::Quintic, None, |solve| {
        free = BASES.iter().map(|b| solve(b).cost.unwrap()).collect();
    });
    with_opt(SplineKind::Quintic, Some(20.0), |solve| {
        for (b, jf) in BASES.iter().zip(&free) {
            let jl = solve(b).cost.unwrap();
            assert!(jl >= jf * (1.0 - 1e-9), "{b:?}: limited {jl} < free {jf}");
        }
    });
    with_opt(SplineKind::Quintic, Some(1e6), |solve| {
        for (b, jf) in BASES.iter().zip(&free) {
            let jl = solve(b).cost.unwrap();
            assert!((jl - jf).abs() <= 1e-9 * jf, "{b:?}: {jl} vs {jf}");
        }
    });
}

#[test]
fn an_impossible_limit_is_infeasible_with_the_smallest_limit_that_would_do() {
    let mut quintic = 0.0;
    for (kind, fmax) in [(SplineKind::Quintic, 10.0), (SplineKind::Cubic, 15.0)] {
        let mut min = 0.0;
        with_opt(kind, Some(fmax), |solve| {
            for b in BASES {
                let s = solve(&b);
                let PointStatus::Infeasible {
                    reason,
                    min_fmax: Some(min_fmax),
                    torque_scale: None,
                } = &s.status
                else {
                    panic!("{kind:?} {b:?}: {}", s.status);
                };
                assert!(s.cost.is_none() && reason.contains("smallest F_max"));
                assert_eq!(Some(*min_fmax), s.min_fmax);
                // No motion beats bang–bang: I_h (4 φ_T/T²)/l3.
                let bang = s.inertia * 4.0 * std::f64::consts::FRAC_PI_2 / 4.0 / 0.5;
                assert!(*min_fmax > bang && *min_fmax > fmax, "{min_fmax} vs {bang}");
                min = *min_fmax;
            }
        });
        // Just above it the optimiser has a feasible motion again.
        with_opt(kind, Some(min * 1.01), |solve| {
            let s = solve(&BASES[1]);
            assert!(s.status.is_ok(), "{kind:?} at {}: {}", min * 1.01, s.status);
        });
        match kind {
            SplineKind::Quintic => quintic = min,
            // The cubic splines are a subfamily: they cannot do better.
            SplineKind::Cubic => assert!(min >= quintic * (1.0 - 1e-9), "{min} vs {quintic}"),
        }
    }
}
