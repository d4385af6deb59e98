//! Issue 22's N-link arms: the generated `nlink{2,3,4}` against the
//! independently hand-written baseline (`door::nlink`: RNEA in link
//! frames, CRBA) and against finite differences (M from the kinetic
//! energy of finite-differenced centres of mass, h from the Lagrangian,
//! Jacobians from forward kinematics), at random arms and states; the
//! physics (M symmetric positive definite, the power balance
//! θ̇ᵀ(Ṁ − 2C)θ̇ = 0, dT/dt = θ̇ᵀτ); for N = 2, the paper's generated
//! evaluator; and the minimum-norm torque of the one-degree-of-freedom
//! arms (2 hinge, 3 rigid) against a least-squares reference over the
//! constraint forces, also where A_θ loses rank.

use nalgebra::{DMatrix, DVector, Vector2};

use door::nlink::{min_norm_torque, Arm};
use door::params::{Grasp, Link};

/// Generated against hand-written: |a − b| ≤ TOL·(1 + |b|).
const TOL: f64 = 1e-9;
/// Against central differences of step 1e-5.
const FD_TOL: f64 = 1e-6;
const H: f64 = 1e-5;
const SAMPLES: usize = 40;

/// xorshift64*: the same random arms on every run.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11) as f64 / (1u64 << 53) as f64
    }

    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.next()
    }

    fn vector(&mut self, n: usize, r: f64) -> DVector<f64> {
        DVector::from_fn(n, |_, _| self.uniform(-r, r))
    }

    fn arm(&mut self, n: usize) -> Vec<Link> {
        (0..n)
            .map(|_| {
                let length = self.uniform(0.1, 0.6);
                Link {
                    length,
                    mass: self.uniform(0.3, 10.0),
                    com: self.uniform(0.0, length),
                    inertia: self.uniform(1e-3, 0.5),
                }
            })
            .collect()
    }
}

/// The value of a generated module's runtime key.
fn key(links: &[Link], l3: f64, grasp_angle: f64, k: &str) -> f64 {
    if k == "door.l3" {
        return l3;
    }
    if k == "arm.grasp_angle" {
        return grasp_angle;
    }
    let (link, field) = k
        .strip_prefix("link")
        .and_then(|r| r.split_once('.'))
        .expect("a link key");
    let l = links[link.parse::<usize>().unwrap() - 1];
    match field {
        "length" => l.length,
        "mass" => l.mass,
        "com" => l.com,
        "inertia" => l.inertia,
        _ => panic!("{k}"),
    }
}

type Mat = Box<dyn Fn(&[Link], &DVector<f64>) -> DMatrix<f64>>;
type Vec2 = Box<dyn Fn(&[Link], &DVector<f64>, &DVector<f64>) -> DVector<f64>>;
type Vec3 = Box<dyn Fn(&[Link], &DVector<f64>, &DVector<f64>, &DVector<f64>) -> DVector<f64>>;
type Pose = Box<dyn Fn(&[Link], Vector2<f64>, &DVector<f64>) -> [f64; 3]>;
type Scalar = Box<dyn Fn(&[Link], &DVector<f64>, &DVector<f64>) -> f64>;
type MinNorm =
    Box<dyn Fn(&[Link], f64, &[DVector<f64>; 3], f64, f64) -> (DVector<f64>, DVector<f64>)>;

/// One generated module behind nalgebra types.
struct Generated {
    n: usize,
    hand: Pose,
    jacobian: Mat,
    jdot_qdot: Vec2,
    energy: Scalar,
    mass: Mat,
    bias: Vec2,
    closed: Vec3,
    rnea: Vec3,
    /// (τ, g) at (links, l3, [θ, θ̇, θ̈], φ, K_φ), one-dof arms only.
    min_norm: Option<MinNorm>,
}

macro_rules! generated {
    ($m:ident) => {{
        use generated::$m as g;
        const N: usize = g::N;
        fn p(links: &[Link]) -> g::Params {
            g::Params::from_fn(|k| key(links, 0.5, 0.0, k))
        }
        fn a(v: &DVector<f64>) -> [f64; N] {
            std::array::from_fn(|i| v[i])
        }
        Generated {
            n: N,
            hand: Box::new(|l, b, t| g::hand(&p(l), &[b.x, b.y], &a(t))),
            jacobian: Box::new(|l, t| {
                let j = g::jacobian(&p(l), &a(t));
                DMatrix::from_fn(3, N, |r, c| j[r][c])
            }),
            jdot_qdot: Box::new(|l, t, td| {
                DVector::from_row_slice(&g::jacobian_dot_theta_dot(&p(l), &a(t), &a(td)))
            }),
            energy: Box::new(|l, t, td| g::kinetic_energy(&p(l), &a(t), &a(td))),
            mass: Box::new(|l, t| {
                let m = g::mass_matrix(&p(l), &a(t));
                DMatrix::from_fn(N, N, |r, c| m[r][c])
            }),
            bias: Box::new(|l, t, td| DVector::from_row_slice(&g::bias(&p(l), &a(t), &a(td)))),
            closed: Box::new(|l, t, td, tdd| {
                DVector::from_row_slice(&g::inverse_dynamics(&p(l), &a(t), &a(td), &a(tdd)))
            }),
            rnea: Box::new(|l, t, td, tdd| {
                DVector::from_row_slice(&g::inverse_dynamics_rnea(&p(l), &a(t), &a(td), &a(tdd)))
            }),
            min_norm: None,
        }
    }};
    ($m:ident, min_norm) => {{
        use generated::$m as g;
        const N: usize = g::N;
        let mut out = generated!($m);
        out.min_norm = Some(Box::new(|l, l3, [t, td, tdd], phi, k_phi| {
            let p = g::Params::from_fn(|k| key(l, l3, 0.0, k));
            let a = |v: &DVector<f64>| -> [f64; N] { std::array::from_fn(|i| v[i]) };
            let tau = g::min_norm_torque(&p, &a(t), &a(td), &a(tdd), phi, k_phi);
            let gv = g::null_vector(&p, &a(t), phi);
            (DVector::from_row_slice(&tau), DVector::from_row_slice(&gv))
        }));
        out
    }};
}

fn all() -> Vec<Generated> {
    vec![
        generated!(nlink2, min_norm),
        generated!(nlink3, min_norm),
        generated!(nlink4),
    ]
}

fn close(what: &str, got: &DVector<f64>, want: &DVector<f64>, tol: f64) {
    assert_eq!(got.len(), want.len(), "{what}");
    for (g, w) in got.iter().zip(want.iter()) {
        assert!(
            (g - w).abs() <= tol * (1.0 + w.abs()),
            "{what}: {got} against {want}"
        );
    }
}

fn close_m(what: &str, got: &DMatrix<f64>, want: &DMatrix<f64>, tol: f64) {
    let g = DVector::from_column_slice(got.as_slice());
    let w = DVector::from_column_slice(want.as_slice());
    close(what, &g, &w, tol);
}

/// The kinetic energy from finite-differenced centre-of-mass velocities.
fn energy_fd(arm: &Arm, theta: &DVector<f64>, theta_d: &DVector<f64>) -> f64 {
    let plus = arm.centres(&(theta + theta_d * H));
    let minus = arm.centres(&(theta - theta_d * H));
    let mut w = 0.0;
    let mut t = 0.0;
    for (k, l) in arm.links.iter().enumerate() {
        w += theta_d[k];
        let v = (plus[k] - minus[k]) / (2.0 * H);
        t += 0.5 * l.mass * v.norm_squared() + 0.5 * l.inertia * w * w;
    }
    t
}

#[test]
fn generated_equals_hand_written_equals_finite_differences() {
    let mut rng = Rng(0x9e37_79b9_7f4a_7c15);
    for g in all() {
        let n = g.n;
        for sample in 0..SAMPLES {
            let links = rng.arm(n);
            let arm = Arm::new(links.clone());
            let th = rng.vector(n, std::f64::consts::PI);
            let thd = rng.vector(n, 2.0);
            let thdd = rng.vector(n, 5.0);
            let base = Vector2::new(rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0));
            let at = format!("N = {n}, sample {sample}");

            // Forward kinematics and Jacobians.
            let hand = DVector::from_row_slice(&(g.hand)(&links, base, &th));
            close(
                &format!("{at}: hand"),
                &hand,
                &DVector::from_row_slice(&arm.hand_pose(base, &th)),
                TOL,
            );
            let j = (g.jacobian)(&links, &th);
            close_m(&format!("{at}: J"), &j, &arm.hand_jacobian(&th), TOL);
            let mut j_fd = DMatrix::zeros(3, n);
            for c in 0..n {
                let mut e = DVector::zeros(n);
                e[c] = H;
                let p = arm.hand_pose(base, &(&th + &e));
                let m = arm.hand_pose(base, &(&th - &e));
                for r in 0..3 {
                    j_fd[(r, c)] = (p[r] - m[r]) / (2.0 * H);
                }
            }
            close_m(&format!("{at}: J by FD"), &j, &j_fd, FD_TOL);
            let jd_fd = (arm.hand_jacobian(&(&th + &thd * H))
                - arm.hand_jacobian(&(&th - &thd * H)))
                / (2.0 * H)
                * &thd;
            close(
                &format!("{at}: J̇θ̇ by FD"),
                &(g.jdot_qdot)(&links, &th, &thd),
                &jd_fd.rows(0, 2).into_owned(),
                FD_TOL,
            );

            // M: generated = CRBA = the kinetic energy by FD (polarised).
            let m = (g.mass)(&links, &th);
            close_m(&format!("{at}: M"), &m, &arm.mass_matrix(&th), TOL);
            let unit = |i: usize| DVector::from_fn(n, |k, _| f64::from(u8::from(k == i)));
            let m_fd = DMatrix::from_fn(n, n, |r, c| {
                if r == c {
                    2.0 * energy_fd(&arm, &th, &unit(r))
                } else {
                    energy_fd(&arm, &th, &(unit(r) + unit(c)))
                        - energy_fd(&arm, &th, &unit(r))
                        - energy_fd(&arm, &th, &unit(c))
                }
            });
            close_m(&format!("{at}: M by FD"), &m, &m_fd, FD_TOL);
            let t = (g.energy)(&links, &th, &thd);
            let t_ref = 0.5 * thd.dot(&(&m * &thd));
            assert!((t - t_ref).abs() <= TOL * (1.0 + t_ref), "{at}: T");

            // h: generated = RNEA at θ̈ = 0 = the Lagrangian Ṁθ̇ − ∂T/∂θ by FD.
            let h = (g.bias)(&links, &th, &thd);
            close(&format!("{at}: h"), &h, &arm.bias(&th, &thd), TOL);
            let m_dot = (arm.mass_matrix(&(&th + &thd * H)) - arm.mass_matrix(&(&th - &thd * H)))
                / (2.0 * H);
            let dt_dtheta = DVector::from_fn(n, |i, _| {
                let e = unit(i) * H;
                (arm.kinetic_energy(&(&th + &e), &thd) - arm.kinetic_energy(&(&th - &e), &thd))
                    / (2.0 * H)
            });
            close(
                &format!("{at}: h by Lagrange (FD)"),
                &h,
                &(&m_dot * &thd - dt_dtheta),
                FD_TOL,
            );

            // τ: closed form = unrolled recursion = the hand-written RNEA.
            let tau = arm.inverse_dynamics(&th, &thd, &thdd);
            close(
                &format!("{at}: Mθ̈ + h"),
                &(g.closed)(&links, &th, &thd, &thdd),
                &tau,
                TOL,
            );
            close(
                &format!("{at}: RNEA"),
                &(g.rnea)(&links, &th, &thd, &thdd),
                &tau,
                TOL,
            );
            close(
                &format!("{at}: Mθ̈ + h (hand)"),
                &(&m * &thdd + &h),
                &tau,
                TOL,
            );
        }
    }
}

#[test]
fn physics_laws_hold_for_any_n() {
    let mut rng = Rng(0x2545_f491_4f6c_dd1d);
    for g in all() {
        let n = g.n;
        for sample in 0..SAMPLES {
            let links = rng.arm(n);
            let th = rng.vector(n, std::f64::consts::PI);
            let thd = rng.vector(n, 2.0);
            let thdd = rng.vector(n, 5.0);
            let at = format!("N = {n}, sample {sample}");
            let m = (g.mass)(&links, &th);
            // Symmetric (exactly: one expression) and positive definite.
            assert_eq!(m, m.transpose(), "{at}");
            assert!(m.clone().cholesky().is_some(), "{at}: M not SPD: {m}");
            // θ̇ᵀ(Ṁ − 2C)θ̇ = 0 with Cθ̇ = h: the power of h is ½θ̇ᵀṀθ̇.
            let m_dot = ((g.mass)(&links, &(&th + &thd * H)) - (g.mass)(&links, &(&th - &thd * H)))
                / (2.0 * H);
            let h = (g.bias)(&links, &th, &thd);
            let lhs = thd.dot(&(&m_dot * &thd)) - 2.0 * thd.dot(&h);
            let scale = 1.0 + thd.dot(&(&m_dot * &thd)).abs();
            assert!(lhs.abs() <= FD_TOL * scale, "{at}: θ̇ᵀ(Ṁ − 2C)θ̇ = {lhs}");
            // Work–energy: dT/dt = θ̇ᵀτ along θ(t) = θ + tθ̇ + ½t²θ̈.
            let t_at = |s: f64| {
                let q = &th + &thd * s + &thdd * (0.5 * s * s);
                let qd = &thd + &thdd * s;
                (g.energy)(&links, &q, &qd)
            };
            let power = (t_at(H) - t_at(-H)) / (2.0 * H);
            let tau = (g.closed)(&links, &th, &thd, &thdd);
            let want = thd.dot(&tau);
            assert!(
                (power - want).abs() <= FD_TOL * (1.0 + want.abs()),
                "{at}: dT/dt = {power}, θ̇ᵀτ = {want}"
            );
        }
    }
}

/// The paper's arm as links.
fn paper_links() -> Vec<Link> {
    let m = door::params::Source::paper().file.mechanism;
    let link = |length, mass, com, inertia| Link {
        length,
        mass,
        com,
        inertia,
    };
    vec![link(m.l1, m.m1, m.c1, m.i1), link(m.l2, m.m2, m.c2, m.i2)]
}

#[test]
fn two_links_match_the_paper_evaluator() {
    use generated::paper as pg;
    let links = paper_links();
    let p2 = generated::nlink2::Params::from_fn(|k| key(&links, 0.5, 0.0, k));
    let pp = pg::Params::from_fn(|_| 1.0); // arm.elbow = +1, the paper's branch
    let mut rng = Rng(7);
    for _ in 0..SAMPLES {
        let th = [rng.uniform(-3.0, 3.0), rng.uniform(-3.0, 3.0)];
        let thd = [rng.uniform(-2.0, 2.0), rng.uniform(-2.0, 2.0)];
        let m2 = generated::nlink2::mass_matrix(&p2, &th);
        let mp = pg::mass_matrix(&pp, &th);
        let h2 = generated::nlink2::bias(&p2, &th, &thd);
        let hp = pg::bias(&pp, &th, &thd);
        for i in 0..2 {
            assert!((h2[i] - hp[i]).abs() <= TOL * (1.0 + hp[i].abs()), "h");
            for j in 0..2 {
                assert!(
                    (m2[i][j] - mp[i][j]).abs() <= TOL * (1.0 + mp[i][j].abs()),
                    "M"
                );
            }
        }
    }
    // The minimum-norm torque of the hinge grasp is docs/model.md's τ = k·g:
    // the paper's kernel at door states from a reachable base.
    for s in 0..SAMPLES {
        let phi = 0.1 + 1.3 * s as f64 / SAMPLES as f64;
        let (phi_d, phi_dd) = (rng.uniform(-1.0, 1.0), rng.uniform(-3.0, 3.0));
        let x = [phi, phi_d, phi_dd, -0.6, -0.5];
        let k = pg::kernel(&pp, &x);
        let k_phi = pg::door_load(&pp, &[phi, phi_d, phi_dd]);
        let tau =
            generated::nlink2::min_norm_torque(&p2, &k.theta, &k.theta_d, &k.theta_dd, phi, k_phi);
        for i in 0..2 {
            assert!(
                (tau[i] - k.tau[i]).abs() <= TOL * (1.0 + k.tau[i].abs()),
                "φ = {phi}: τ = {tau:?}, the kernel's {:?}",
                k.tau
            );
        }
    }
}

#[test]
fn min_norm_torque_is_the_least_over_the_constraint_forces() {
    let mut rng = Rng(0xdead_beef);
    for g in all() {
        let Some(min_norm) = &g.min_norm else {
            continue;
        };
        let n = g.n;
        let grasp = if n == 2 {
            Grasp::Hinge
        } else {
            Grasp::Rigid { angle: 0.0 }
        };
        for sample in 0..SAMPLES {
            let links = rng.arm(n);
            let arm = Arm::new(links.clone());
            let l3 = rng.uniform(0.3, 1.0);
            let mut th = rng.vector(n, std::f64::consts::PI);
            // Every fourth sample where A_θ loses rank: the arm stretched
            // (θ2 = 0; for N = 3 rigid also θ3 = 0 at the next one).
            match sample % 4 {
                1 => th[1] = 0.0,
                3 if n == 3 => th[2] = 0.0,
                _ => {}
            }
            let thd = rng.vector(n, 2.0);
            let thdd = rng.vector(n, 5.0);
            let phi = rng.uniform(0.0, 1.5);
            let k_phi = rng.uniform(-20.0, 20.0);
            let at = format!("N = {n}, sample {sample}");
            let (tau, gv) = min_norm(
                &links,
                l3,
                &[th.clone(), thd.clone(), thdd.clone()],
                phi,
                k_phi,
            );
            let a = arm.constraint_jacobian(grasp, l3, &th, phi);
            // g spans A's null space.
            let ag = &a * &gv;
            assert!(ag.norm() <= TOL * (1.0 + gv.norm()), "{at}: Ag = {ag}");
            let k_theta = arm.inverse_dynamics(&th, &thd, &thdd);
            let want = min_norm_torque(&a, &k_theta, k_phi).expect("the door row solves");
            close(&format!("{at}: τ"), &tau, &want, TOL);
            // τ is in the family: (K_θ − τ, K_φ) = Aᵀλ for some λ.
            let mut rhs = DVector::zeros(n + 1);
            rhs.rows_mut(0, n).copy_from(&(&k_theta - &tau));
            rhs[n] = k_phi;
            // λ by the normal equations (A has full row rank here).
            let lambda = (&a * a.transpose())
                .cholesky()
                .expect("A has full row rank")
                .solve(&(&a * &rhs));
            let resid = a.transpose() * &lambda - &rhs;
            assert!(
                resid.norm() <= 1e-8 * (1.0 + rhs.norm()),
                "{at}: residual {resid}"
            );
        }
    }
}

/// `min_norm_torque_grad` against central differences of
/// `min_norm_torque`, for both one-dof arms.
macro_rules! min_norm_grad_matches_fd {
    ($test:ident, $m:ident) => {
        #[test]
        fn $test() {
            use generated::$m as g;
            const N: usize = g::N;
            let mut rng = Rng(0x5eed + N as u64);
            for sample in 0..SAMPLES {
                let links = rng.arm(N);
                let l3 = rng.uniform(0.3, 1.0);
                let p = g::Params::from_fn(|k| key(&links, l3, 0.3, k));
                // x = (θ, θ̇, θ̈, φ, K_φ).
                let mut x: Vec<f64> = (0..3 * N)
                    .map(|i| rng.uniform(-2.0, 2.0) * if i < N { 1.5 } else { 1.0 })
                    .collect();
                x.push(rng.uniform(0.0, 1.5));
                x.push(rng.uniform(-20.0, 20.0));
                let tau = |x: &[f64]| {
                    let a = |o: usize| -> [f64; N] { std::array::from_fn(|i| x[o + i]) };
                    g::min_norm_torque(&p, &a(0), &a(N), &a(2 * N), x[3 * N], x[3 * N + 1])
                };
                let a = |o: usize| -> [f64; N] { std::array::from_fn(|i| x[o + i]) };
                let grad =
                    g::min_norm_torque_grad(&p, &a(0), &a(N), &a(2 * N), x[3 * N], x[3 * N + 1]);
                for j in 0..3 * N + 2 {
                    let (mut hi, mut lo) = (x.clone(), x.clone());
                    hi[j] += H;
                    lo[j] -= H;
                    let (th, tl) = (tau(&hi), tau(&lo));
                    for i in 0..N {
                        let fd = (th[i] - tl[i]) / (2.0 * H);
                        let scale = 1.0 + fd.abs() + tau(&x)[i].abs();
                        assert!(
                            (grad[i][j] - fd).abs() <= FD_TOL * scale,
                            "N = {N}, sample {sample}: ∂τ{i}/∂x{j} = {} against {fd}",
                            grad[i][j]
                        );
                    }
                }
            }
        }
    };
}

min_norm_grad_matches_fd!(min_norm_grad_two_links_hinge, nlink2);
min_norm_grad_matches_fd!(min_norm_grad_three_links_rigid, nlink3);

/// The one-dof arms' inverse kinematics: the hand on the knob (1e−12 m),
/// a rigid grasp's last link at φ + π + grasp_angle (1e−12 rad, mod 2π),
/// θ2 on the branch asked for, from bases where the wrist is in reach.
macro_rules! inverse_kinematics_holds_the_knob {
    ($test:ident, $m:ident) => {
        #[test]
        fn $test() {
            use generated::$m as g;
            const N: usize = g::N;
            let mut rng = Rng(0x1c + N as u64);
            let mut checked = 0;
            while checked < SAMPLES {
                let links = rng.arm(N);
                let (l3, grasp_angle) = (rng.uniform(0.3, 1.0), rng.uniform(-2.0, 2.0));
                let p = g::Params::from_fn(|k| key(&links, l3, grasp_angle, k));
                let phi = rng.uniform(0.0, 1.5);
                // A base from a random pose that holds the knob: reachable.
                let th: [f64; N] = std::array::from_fn(|_| rng.uniform(-3.0, 3.0));
                let mut th = th;
                let first_two = th[0] + th[1];
                if let Some(last) = th.get_mut(2) {
                    *last = phi + std::f64::consts::PI + grasp_angle - first_two;
                }
                let (s, c) = phi.sin_cos();
                let knob = [-l3 * c, -l3 * s];
                let reach = g::hand(&p, &[0.0, 0.0], &th);
                let base = [knob[0] - reach[0], knob[1] - reach[1]];
                let elbow = th[1].signum();
                let got = g::inverse_kinematics(&p, &base, phi, elbow);
                let hand = g::hand(&p, &base, &got);
                assert!(
                    (hand[0] - knob[0]).hypot(hand[1] - knob[1]) < 1e-12,
                    "N = {N}: {hand:?} against the knob {knob:?}"
                );
                assert!(
                    got[1] * elbow >= 0.0,
                    "N = {N}: branch {elbow}, θ = {got:?}"
                );
                if N == 3 {
                    let tau = std::f64::consts::TAU;
                    let want = phi + std::f64::consts::PI + grasp_angle;
                    let off = (hand[2] - want).rem_euclid(tau);
                    assert!(off.min(tau - off) < 1e-12, "N = {N}: angle off by {off}");
                }
                // The pose found is the one the base came from (same branch).
                for (a, b) in got.iter().zip(th) {
                    let off = (a - b).rem_euclid(std::f64::consts::TAU);
                    assert!(
                        off.min(std::f64::consts::TAU - off) < 1e-9,
                        "{got:?} {th:?}"
                    );
                }
                checked += 1;
            }
        }
    };
}

inverse_kinematics_holds_the_knob!(inverse_kinematics_two_links_hinge, nlink2);
inverse_kinematics_holds_the_knob!(inverse_kinematics_three_links_rigid, nlink3);
