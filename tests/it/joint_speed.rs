//! The joint speed limits |θ̇_k(t)| ≤ W_k, on both arms: they hold on the
//! CSV's θ̇ columns, and the solve ends at a KKT point: an active limit
//! (within 1e-6 of it) has a positive multiplier (relaxing it lowers J),
//! an inactive one a zero multiplier (relaxing it leaves J alone).

use crate::support::{door_opt, params_path, scratch, stderr, stdout};

/// (params file, base, limits, the index of a joint the limits leave
/// inactive) of the two cases.
const CASES: [(&str, &str, [f64; 3], usize, usize); 2] = [
    ("paper.toml", "--base=-0.911,-0.911", [3.0, 2.0, 0.0], 2, 0),
    (
        "ur5e-planar.toml",
        "--base=-0.422,-1.052",
        [3.0, 2.5, 3.2],
        3,
        0,
    ),
];

/// J, and each joint's largest |θ̇| on 20001 samples of the CSV.
fn solve(file: &str, base: &str, limits: &[f64], tag: &str) -> (f64, Vec<f64>) {
    let dir = scratch(&format!("joint-speed-{tag}"));
    let csv = dir.join("m.csv");
    let p = params_path(file);
    let w: Vec<String> = limits.iter().map(|v| v.to_string()).collect();
    let o = door_opt(&[
        "--params",
        p.to_str().unwrap(),
        "optimize",
        base,
        "--joint-speed-max",
        &w.join(","),
        "--json",
        "--csv",
        csv.to_str().unwrap(),
        "--samples",
        "20001",
    ]);
    assert!(o.status.success(), "{file} {w:?}: {}", stderr(&o));
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    assert_eq!(v["status"], "ok", "{v}");
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut lines = text.lines();
    let head: Vec<&str> = lines.next().unwrap().split(',').collect();
    let cols: Vec<usize> = (1..=limits.len())
        .map(|k| {
            head.iter()
                .position(|h| *h == format!("theta{k}_d"))
                .expect("a rate column")
        })
        .collect();
    let mut peak = vec![0.0f64; limits.len()];
    for line in lines {
        let f: Vec<&str> = line.split(',').collect();
        for (p, &c) in peak.iter_mut().zip(&cols) {
            *p = p.max(f[c].parse::<f64>().unwrap().abs());
        }
    }
    (v["cost"].as_f64().unwrap(), peak)
}

#[test]
fn joint_speed_limits_hold_and_the_solve_ends_at_a_kkt_point() {
    for (file, base, w, n, inactive) in CASES {
        let w = &w[..n];
        let (j, peak) = solve(file, base, w, "limited");
        let mut active = 0;
        for (k, (p, wk)) in peak.iter().zip(w).enumerate() {
            assert!(
                *p <= wk * (1.0 + 1e-9),
                "{file}: |θ̇{}| = {p} over its limit {wk}",
                k + 1
            );
            if *p >= wk * (1.0 - 1e-6) {
                active += 1;
                // A positive multiplier: a looser limit lowers J.
                let mut looser = w.to_vec();
                looser[k] *= 1.1;
                let (jl, _) = solve(file, base, &looser, "looser");
                assert!(
                    jl < j * (1.0 - 1e-6),
                    "{file}: joint {} active, J {j} -> {jl}",
                    k + 1
                );
            }
        }
        assert!(
            active >= 1,
            "{file}: no limit is active: {peak:?} against {w:?}"
        );
        // A zero multiplier: the inactive joint's limit, loosened, does
        // not move J.
        assert!(
            peak[inactive] < w[inactive] * (1.0 - 1e-3),
            "{file}: {peak:?}"
        );
        let mut looser = w.to_vec();
        looser[inactive] *= 1.5;
        let (jl, _) = solve(file, base, &looser, "inactive");
        assert!(
            (jl - j).abs() <= 1e-6 * j,
            "{file}: the inactive limit moved J {j} -> {jl}"
        );
    }
}

#[test]
fn joint_speed_limits_are_checked_and_reach_the_params_and_the_json() {
    let o = door_opt(&[
        "optimize",
        "--base=-0.911,-0.911",
        "--joint-speed-max",
        "1,2,3",
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("3 value(s) for an arm of 2 joints"),
        "{}",
        stderr(&o)
    );
    let o = door_opt(&[
        "optimize",
        "--base=-0.911,-0.911",
        "--joint-speed-max",
        "3,-2",
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("arm.joint_speed_max"), "{}", stderr(&o));
    // The params key gives the same solve as the option, and the JSON
    // records and reports it.
    let by_set = door_opt(&[
        "--set",
        "arm.joint_speed_max=3,2",
        "optimize",
        "--base=-0.911,-0.911",
        "--json",
    ]);
    let by_flag = door_opt(&[
        "optimize",
        "--base=-0.911,-0.911",
        "--joint-speed-max",
        "3,2",
        "--json",
    ]);
    let a: serde_json::Value = serde_json::from_slice(&by_set.stdout).unwrap();
    let b: serde_json::Value = serde_json::from_slice(&by_flag.stdout).unwrap();
    assert_eq!(a["cost"], b["cost"]);
    assert_eq!(b["limits"][0]["name"], "joint_speed", "{b}");
    assert!((b["limits"][0]["peak"].as_f64().unwrap() - 1.0).abs() < 1e-6);
    assert_eq!(
        b["params_resolved"]["arm"]["joint_speed_max"],
        serde_json::json!([3.0, 2.0])
    );
}
