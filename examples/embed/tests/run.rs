//! The build-time evaluator runs, and agrees with `generated::generic` (the
//! checked-in runtime-parameter evaluator) at the same parameters.

use std::path::Path;
use std::process::Command;

fn numbers(line: &str) -> Vec<f64> {
    let inner = line
        .split('[')
        .nth(1)
        .and_then(|s| s.split(']').next())
        .unwrap_or("");
    inner
        .split(',')
        .map(|t| t.trim().parse().unwrap())
        .collect()
}

#[test]
fn embedded_evaluator_matches_generic() {
    for elbow in [1.0, -1.0] {
        matches_generic(elbow);
    }
}

fn matches_generic(elbow: f64) {
    let x = [0.7, 0.9, -0.6, -1.05, -0.85];
    let mass = 27.5;
    let mut args: Vec<String> = x.iter().map(|v| v.to_string()).collect();
    args.push(mass.to_string());
    args.push(elbow.to_string());
    let o = Command::new(env!("CARGO_BIN_EXE_embed"))
        .args(&args)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = String::from_utf8_lossy(&o.stdout);
    let line = |key: &str| {
        text.lines()
            .find(|l| l.starts_with(key))
            .unwrap_or_else(|| panic!("{key}: {text}"))
    };
    let (theta, tau, force) = (
        numbers(line("theta")),
        numbers(line("tau")),
        numbers(line("F")),
    );
    // The branch is the one asked for.
    assert!(theta[1] * elbow > 0.0, "elbow {elbow}: θ = {theta:?}");

    let file =
        door_params::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join("my_arm.toml")).unwrap();
    let m = door_params::Mechanism {
        door_mass: mass,
        elbow,
        ..file.mechanism
    };
    let values = m.values();
    let want = generated::Model::generic(&values).kernel(&x);
    for (got, want) in tau.iter().zip(want.tau).chain(force.iter().zip(want.force)) {
        // Printed with 9 decimals.
        assert!(
            (got - want).abs() <= 1e-9 * want.abs().max(1.0),
            "elbow {elbow}: {got} vs {want}"
        );
    }
}

#[test]
fn careless_arguments_are_refused() {
    let o = Command::new(env!("CARGO_BIN_EXE_embed"))
        .args(["0.1", "x"])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("usage"));
}

/// The three-link rigid-grasp arm generated at build time from
/// `three_link.toml` gives the torque of the checked-in `generated::nlink3`
/// at the same state, keeps the hand on the knob, and that torque is the
/// closed chain's: g·(K − (τ, 0)) = 0 for the null vector g.
#[test]
fn three_link_arm_matches_nlink3() {
    let o = Command::new(env!("CARGO_BIN_EXE_embed"))
        .arg("three-link")
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = String::from_utf8_lossy(&o.stdout);
    let line = |key: &str| {
        numbers(
            text.lines()
                .find(|l| l.starts_with(key))
                .unwrap_or_else(|| panic!("{key}: {text}")),
        )
    };
    let (theta, theta_d, theta_dd, tau) = (
        line("theta ="),
        line("theta_d ="),
        line("theta_dd ="),
        line("tau ="),
    );
    let gap = line("hand - knob");
    assert!(gap.iter().all(|v| v.abs() < 1e-12), "{gap:?}");

    let file =
        door_params::load_arm(&Path::new(env!("CARGO_MANIFEST_DIR")).join("three_link.toml"))
            .unwrap();
    let door_params::Grasp::Rigid { angle } = file.arm.grasp else {
        panic!("a rigid grasp")
    };
    let p = generated::nlink3::Params::from_fn(|k| match k {
        "door.l3" => file.l3,
        "arm.grasp_angle" => angle,
        k => {
            let (i, f) = k.strip_prefix("link").unwrap().split_once('.').unwrap();
            let l = file.arm.links[i.parse::<usize>().unwrap() - 1];
            match f {
                "length" => l.length,
                "mass" => l.mass,
                "com" => l.com,
                _ => l.inertia,
            }
        }
    });
    let a = |v: &[f64]| -> [f64; 3] { [v[0], v[1], v[2]] };
    let (phi, phi_dd) = (0.8, -0.4);
    let k_phi = file.hinge_inertia * phi_dd;
    let want =
        generated::nlink3::min_norm_torque(&p, &a(&theta), &a(&theta_d), &a(&theta_dd), phi, k_phi);
    for (g, w) in tau.iter().zip(want) {
        // The printed 9 decimals (θ is read back rounded too).
        assert!((g - w).abs() < 1e-6, "τ = {tau:?}, nlink3 {want:?}");
    }
    let g = generated::nlink3::null_vector(&p, &a(&theta), phi);
    let k = generated::nlink3::inverse_dynamics(&p, &a(&theta), &a(&theta_d), &a(&theta_dd));
    let residual: f64 = (0..3).map(|i| g[i] * (k[i] - want[i])).sum::<f64>() + g[3] * k_phi;
    assert!(residual.abs() < 1e-9, "g·(K − τ) = {residual}");
}
