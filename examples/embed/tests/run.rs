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
