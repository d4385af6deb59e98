//! An evaluator generated at build time (see build.rs) from `my_arm.toml`,
//! embedded with `include!` and called directly: τ and F for one state.
//!
//! Usage: `embed [PHI PHI_D PHI_DD X_B Y_B [DOOR_MASS [ELBOW]]]`; without
//! arguments it uses a mid-motion state, the file's door mass and the
//! elbow branch +1 (θ2 ≥ 0; −1 for θ2 ≤ 0, a runtime field of every
//! generated `Params`).

// The file holds every evaluator and output struct; this example uses one.
#[allow(dead_code)]
mod my_arm {
    include!(concat!(env!("OUT_DIR"), "/my_arm.rs"));
}

fn main() {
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
