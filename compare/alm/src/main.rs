//! The torque-limited motion at a few bases near S (the paper's arm,
//! |τ1| ≤ 1.8, |τ2| ≤ 3.5 N m), two ways:
//! - door's interior point (barrier stages with exchanged instants), as
//!   `door-opt optimize --tau-max 1.8,3.5` runs it;
//! - optimization_engine's augmented Lagrangian (PANOC inside) on the same
//!   cost and the same kind of instants (uniform, quadrature nodes, then
//!   exchanged with the dense maxima until the dense check passes).
//! Both are checked on 20001 instants. Prints a markdown table.

use std::time::Instant as Clock;

use door::base::{BaseSolver, Options};
use door::cost::Cost;
use door::dynamics::generated::GeneratedModel;
use door::dynamics::reach::Reachability;
use door::limits::torque::{peak, TorqueSamples, START_PER_PIECE};
use door::motion::quadrature::Rule;
use door::motion::{NodeMaps, RestEnds, SplineKind, SplineMap, Subspace};
use door::params::Source;
use optimization_engine::alm::*;
use optimization_engine::constraints::{NoConstraints, Rectangle};
use optimization_engine::core::panoc::PANOCCache;
use optimization_engine::SolverError;

const MAX: [f64; 2] = [1.8, 3.5];

fn main() {
    let src = Source::paper();
    let (m, t) = (&src.file.mechanism, &src.file.task);
    let d = GeneratedModel::for_mechanism(m);
    let mut o = Options::default();
    o.arm.torque_max = Some(MAX);
    let ours = BaseSolver::new(&d, m, t, o);
    let free = BaseSolver::new(&d, m, t, Options::default());
    let map = SplineMap::new(t);
    let sub = Subspace::new(&map, SplineKind::Quintic, RestEnds::NONE).unwrap();
    let rule = Rule::uniform(t.duration, map.segments(), o.quad.nodes_per_segment);
    let maps = NodeMaps::new(&map, &sub, &rule);
    let reach = Reachability::new(m, t);
    println!("| base | J interior point | J ALM | dense peak IP / ALM | evaluations IP / ALM | time IP / ALM [ms] |");
    println!("|---|---|---|---|---|---|");
    for base in [[-0.911, -0.911], [-0.91, -0.91], [-0.9, -0.9], [-0.92, -0.9], [-0.9, -0.92], [-0.89, -0.91]] {
        let c0 = Clock::now();
        let r = ours.solve_at(base, None);
        let t_ip = c0.elapsed().as_secs_f64() * 1e3;
        let (Some(j_ip), Some(rep)) = (r.cost, r.report.as_ref()) else {
            println!("| {base:?} | {} | | | | |", r.status.label());
            continue;
        };
        let p_ip = r.torque.and_then(|t| t.peak).unwrap_or(f64::NAN);
        // ALM from the free optimum.
        let f = free.solve_at(base, None);
        let y0 = sub.project(&map.scale(&f.report.unwrap().phi));
        let cost = Cost {
            kernel: &d,
            base,
            maps: &maps,
            window: reach.phi_window(&base),
            limit: None,
        };
        let c1 = Clock::now();
        let mut y = y0.clone();
        let mut ts = TorqueSamples::uniform(&map, &sub, START_PER_PIECE, MAX).with(&map, &sub, maps.times());
        let mut evals = 0usize;
        let mut p_alm = f64::NAN;
        for _round in 0..8 {
            let n1 = 2 * ts.len();
            let nx = y.len();
            let mut cache = AlmCache::new(PANOCCache::new(nx, 1e-6, 10), n1, 0);
            let count = std::cell::Cell::new(0usize);
            let fcost = |u: &[f64], c: &mut f64| -> Result<(), SolverError> {
                count.set(count.get() + 1);
                let mut g = vec![0.0; u.len()];
                *c = cost.value_grad(u, &mut g).ok_or(SolverError::Cost("off the window"))?;
                Ok(())
            };
            let fgrad = |u: &[f64], g: &mut [f64]| -> Result<(), SolverError> {
                count.set(count.get() + 1);
                cost.value_grad(u, g).ok_or(SolverError::Cost("off the window"))?;
                Ok(())
            };
            let f1 = |u: &[f64], res: &mut [f64]| -> Result<(), SolverError> {
                let (a, b) = ts.linearised(&cost, u).ok_or(SolverError::Cost("torque"))?;
                for (j, r) in res.iter_mut().enumerate() {
                    *r = a[j * nx..(j + 1) * nx].iter().zip(u).map(|(x, y)| x * y).sum::<f64>() + b[j];
                }
                Ok(())
            };
            let jf1t = |u: &[f64], dv: &[f64], res: &mut [f64]| -> Result<(), SolverError> {
                let (a, _) = ts.linearised(&cost, u).ok_or(SolverError::Cost("torque"))?;
                res.iter_mut().for_each(|v| *v = 0.0);
                for (j, dj) in dv.iter().enumerate() {
                    for (r, aj) in res.iter_mut().zip(&a[j * nx..(j + 1) * nx]) {
                        *r += dj * aj;
                    }
                }
                Ok(())
            };
            let lo = vec![-1.0; n1];
            let hi = vec![1.0; n1];
            let set_c = Rectangle::new(Some(&lo), Some(&hi));
            let factory = AlmFactory::new(fcost, fgrad, Some(f1), Some(jf1t), NO_MAPPING, NO_JACOBIAN_MAPPING, Some(set_c), 0);
            let (ylo, yhi) = (vec![-1e12; n1], vec![1e12; n1]);
            let set_y = Rectangle::new(Some(&ylo), Some(&yhi));
            let problem = AlmProblem::new(
                NoConstraints::new(),
                Some(Rectangle::new(Some(&lo), Some(&hi))),
                Some(set_y),
                |u: &[f64], xi: &[f64], c: &mut f64| factory.psi(u, xi, c),
                |u: &[f64], xi: &[f64], g: &mut [f64]| factory.d_psi(u, xi, g),
                Some(f1),
                NO_MAPPING,
                n1,
                0,
            );
            let mut alm = AlmOptimizer::new(&mut cache, problem)
                .with_delta_tolerance(1e-9)
                .with_epsilon_tolerance(1e-8)
                .with_max_outer_iterations(60)
                .with_max_inner_iterations(2000)
                .with_initial_penalty(10.0)
                .with_penalty_update_factor(5.0);
            let _ = alm.solve(&mut y);
            evals += count.get();
            let traj = map.trajectory(&map.unscale(&sub.phi_hat(&y)));
            let Some(pk) = peak(&d, &traj, base, t.duration, None, MAX) else { break };
            p_alm = pk.ratio;
            if pk.ratio <= 1.0 + 1e-9 {
                break;
            }
            ts = ts.with(&map, &sub, &[pk.t]);
        }
        let t_alm = c1.elapsed().as_secs_f64() * 1e3;
        let j_alm = cost.value(&y).unwrap_or(f64::NAN);
        println!(
            "| ({}, {}) | {j_ip:.6} | {j_alm:.6} | {p_ip:.9} / {p_alm:.9} | {} / {evals} | {t_ip:.1} / {t_alm:.1} |",
            base[0], base[1], rep.cost_evals
        );
    }
}
