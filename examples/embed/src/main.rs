//! An evaluator generated at build time (see build.rs) from `my_arm.toml`,
//! embedded with `include!` and called directly: τ and F for one state.
//!
//! Usage: `embed [PHI PHI_D PHI_DD X_B Y_B [DOOR_MASS [ELBOW]]]`, or
//! `embed three-link [PHI PHI_D PHI_DD THETA1 THETA2]` for the three-link
//! rigid-grasp arm of `three_link.toml` (issue 22); without
//! arguments it uses a mid-motion state, the file's door mass and the
//! elbow branch +1 (θ2 ≥ 0; −1 for θ2 ≤ 0, a runtime field of every
//! generated `Params`).

// The file holds every evaluator and output struct; this example uses one.
#[allow(dead_code)]
mod my_arm {
    include!(concat!(env!("OUT_DIR"), "/my_arm.rs"));
}

/// The three-link rigid-grasp arm of `three_link.toml` (issue 22).
#[allow(dead_code)]
mod three_link {
    include!(concat!(env!("OUT_DIR"), "/three_link.rs"));
}

/// x with M x = b for a 3×3 M, by Cramer's rule (M is not singular here).
fn solve3(m: [[f64; 3]; 3], b: [f64; 3]) -> [f64; 3] {
    let det = |m: [[f64; 3]; 3]| {
        m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
            - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
            + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])
    };
    let d = det(m);
    std::array::from_fn(|c| {
        let mut mc = m;
        for r in 0..3 {
            mc[r][c] = b[r];
        }
        det(mc) / d
    })
}

/// `embed three-link [PHI PHI_D PHI_DD THETA1 THETA2]`: the three-link arm
/// holding the knob rigidly at one door state. θ1 and θ2 are chosen, θ3
/// follows from the grasp angle and the base from the knob; θ̇ and θ̈ solve
/// the pose constraints J θ̇ = (ṗ_knob, φ̇), J θ̈ = (p̈_knob − J̇θ̇, φ̈); τ is the
/// minimum-norm torque over the constraint forces.
fn three_link_demo(args: &[f64]) {
    use three_link as g;
    let [phi, phi_d, phi_dd, t1, t2] = match args {
        [] => [0.8, 1.1, -0.4, 0.2, 1.6],
        &[a, b, c, d, e] => [a, b, c, d, e],
        _ => {
            eprintln!("usage: embed three-link [PHI PHI_D PHI_DD THETA1 THETA2]");
            std::process::exit(2);
        }
    };
    let p = g::PARAMS;
    let l3 = p.door_l3;
    let t3 = phi + std::f64::consts::PI + p.arm_grasp_angle - t1 - t2;
    let theta = [t1, t2, t3];
    let (s, c) = phi.sin_cos();
    let knob = [-l3 * c, -l3 * s];
    let offset = g::hand(&p, &[0.0, 0.0], &theta);
    let base = [knob[0] - offset[0], knob[1] - offset[1]];
    let j = g::jacobian(&p, &theta);
    let theta_d = solve3(j, [l3 * s * phi_d, -l3 * c * phi_d, phi_d]);
    let jd = g::jacobian_dot_theta_dot(&p, &theta, &theta_d);
    let knob_dd = [
        l3 * (s * phi_dd + c * phi_d * phi_d),
        l3 * (-c * phi_dd + s * phi_d * phi_d),
    ];
    let theta_dd = solve3(j, [knob_dd[0] - jd[0], knob_dd[1] - jd[1], phi_dd]);
    let k_phi = g::HINGE_INERTIA * phi_dd;
    let tau = g::min_norm_torque(&p, &theta, &theta_d, &theta_dd, phi, k_phi);
    let hand = g::hand(&p, &base, &theta);
    println!(
        "three-link rigid grasp: phi = {phi}, phi_d = {phi_d}, phi_dd = {phi_dd}, base = \
         ({:.9}, {:.9}) m",
        base[0], base[1]
    );
    println!(
        "theta = [{:.9}, {:.9}, {:.9}] rad",
        theta[0], theta[1], theta[2]
    );
    println!(
        "theta_d = [{:.9}, {:.9}, {:.9}] rad/s",
        theta_d[0], theta_d[1], theta_d[2]
    );
    println!(
        "theta_dd = [{:.9}, {:.9}, {:.9}] rad/s^2",
        theta_dd[0], theta_dd[1], theta_dd[2]
    );
    println!(
        "hand - knob = [{:.3e}, {:.3e}] m",
        hand[0] - knob[0],
        hand[1] - knob[1]
    );
    println!("tau = [{:.9}, {:.9}, {:.9}] N m", tau[0], tau[1], tau[2]);
}

fn main() {
    let words: Vec<String> = std::env::args().skip(1).collect();
    if words.first().map(String::as_str) == Some("three-link") {
        let nums: Vec<f64> = words[1..]
            .iter()
            .map(|a| a.parse().unwrap_or(f64::NAN))
            .collect();
        if nums.iter().any(|v| !v.is_finite()) {
            eprintln!("usage: embed three-link [PHI PHI_D PHI_DD THETA1 THETA2]");
            std::process::exit(2);
        }
        return three_link_demo(&nums);
    }
    let args: Vec<f64> = std::env::args()
        .skip(1)
        .map(|a| a.parse().unwrap_or(f64::NAN))
        .collect();
    let elbow = args.get(6).copied().unwrap_or(1.0);
    if !(args.is_empty() || (5..=7).contains(&args.len()))
        || args.iter().any(|v| !v.is_finite())
        || elbow.abs() != 1.0
    {
        eprintln!(
            "usage: embed [PHI PHI_D PHI_DD X_B Y_B [DOOR_MASS [ELBOW]]] (finite numbers, \
             ELBOW 1 or -1)"
        );
        std::process::exit(2);
    }
    let x: [f64; 5] = if args.is_empty() {
        [0.8, 1.1, -0.4, -1.0, -0.9]
    } else {
        [args[0], args[1], args[2], args[3], args[4]]
    };
    let mass = args.get(5).copied().unwrap_or(20.0);
    let p = my_arm::Params {
        door_mass: mass,
        arm_elbow: elbow,
    };
    let k = my_arm::kernel(&p, &x);
    println!(
        "state [phi, phi_d, phi_dd] = [{}, {}, {}], base = ({}, {}) m, door mass {mass} kg, \
         elbow {elbow:+}",
        x[0], x[1], x[2], x[3], x[4]
    );
    println!("theta = [{:.9}, {:.9}] rad", k.theta[0], k.theta[1]);
    println!("tau = [{:.9}, {:.9}] N m", k.tau[0], k.tau[1]);
    println!("F = [{:.9}, {:.9}] N", k.force[0], k.force[1]);
}
