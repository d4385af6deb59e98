//! Remarks 4 and 5 and Fig. 6 as physics: invariants, not copied numbers.

use std::process::Command;

use door::base::{BaseSolver, Options};
use door::dynamics::generated::GeneratedModel;
use door::dynamics::reach::Reachability;
use door::motion::SplineKind;
use door::params::Source;
use door::reproduce::COARSE;
use door::search::{solve_grid, GridOptions};

#[test]
fn cubic_splines_never_beat_quintic_and_fall_behind_near_s() {
    // Cubic C2 splines are the quintic family with e_i = f_i = 0, so their
    // optimum can only be higher; near S the torque spike at the ends makes
    // the gap grow (Remark 4).
    let f = Source::paper().file;
    let d = GeneratedModel::for_mechanism(&f.mechanism);
    let q = BaseSolver::new(&d, &f.mechanism, &f.task, Options::default());
    let c = BaseSolver::new(
        &d,
        &f.mechanism,
        &f.task,
        Options {
            kind: SplineKind::Cubic,
            ..Options::default()
        },
    );
    let s = Reachability::new(&f.mechanism, &f.task)
        .singular_location()
        .unwrap();
    let mut ratios = Vec::new();
    for dist in [0.05, 0.01, 0.002, 5e-4] {
        let b = [s[0] + dist / 2f64.sqrt(), s[1] + dist / 2f64.sqrt()];
        let (jq, jc) = (
            q.solve_at(b, None).cost.unwrap(),
            c.solve_at(b, None).cost.unwrap(),
        );
        assert!(
            jc >= jq * (1.0 - 1e-9),
            "d = {dist}: cubic {jc} below quintic {jq}"
        );
        ratios.push(jc / jq);
    }
    for w in ratios.windows(2) {
        assert!(w[1] > w[0], "cubic/quintic grows towards S: {ratios:?}");
    }
    for b in [[-0.7, -0.6], [-0.85, -0.3], [-0.3, -0.9]] {
        let (jq, jc) = (
            q.solve_at(b, None).cost.unwrap(),
            c.solve_at(b, None).cost.unwrap(),
        );
        assert!(
            jc >= jq * (1.0 - 1e-9),
            "{b:?}: cubic {jc} below quintic {jq}"
        );
    }
}

#[test]
fn a_light_door_moves_the_optimum_away_from_s() {
    // Remark 5: the advantage of the stretched arm needs a door heavier than
    // the arm; with a light one the best base is farther from S.
    let dist_to_s = |src: Source| {
        let f = src.file;
        let d = GeneratedModel::for_mechanism(&f.mechanism);
        let opt = BaseSolver::new(&d, &f.mechanism, &f.task, Options::default());
        let g = solve_grid(&opt, &COARSE, &GridOptions::default(), None).unwrap();
        let b = g.best().unwrap();
        assert_eq!(b.status.label(), "ok", "a singular point never wins");
        for p in &g.points {
            if p.status.label() == "singular" {
                assert!(p.cost.is_none());
            }
        }
        let s = Reachability::new(&f.mechanism, &f.task)
            .singular_location()
            .unwrap();
        (b.x - s[0]).hypot(b.y - s[1])
    };
    let heavy = dist_to_s(Source::paper());
    let light = dist_to_s(Source::light_door());
    assert!(
        light > heavy + 0.05,
        "light-door optimum {light} m from S, heavy {heavy} m"
    );
}

#[test]
fn singular_location_of_any_arm_is_stretched_at_both_ends() {
    let dir = std::env::temp_dir().join(format!("door-opt-remarks-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("uneven.toml");
    let text = door::params::PAPER_TOML
        .replacen("l1 = 0.5 ", "l1 = 0.6 ", 1)
        .replacen("l2 = 0.5 ", "l2 = 0.35", 1)
        .replacen("c2 = 0.25", "c2 = 0.15", 1)
        .replacen("l3 = 0.5 ", "l3 = 0.8 ", 1)
        .replacen("final_angle = 1.5707963267948966", "final_angle = 1.2", 1);
    std::fs::write(&file, text).unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_door-opt"))
        .args(["--params", file.to_str().unwrap(), "singular", "--json"])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let s = [
        v["location"][0].as_f64().unwrap(),
        v["location"][1].as_f64().unwrap(),
    ];
    let (l3, phi_t, reach) = (0.8f64, 1.2f64, 0.95);
    for phi in [0.0, phi_t] {
        let knob = [-l3 * phi.cos(), -l3 * phi.sin()];
        let d = (knob[0] - s[0]).hypot(knob[1] - s[1]);
        assert!((d - reach).abs() < 1e-12, "stretched at φ = {phi}: {d}");
    }
    // The intersection away from the door (farther from the hinge).
    assert!(s[0].hypot(s[1]) > l3);
    // The VI-A check holds for this arm too.
    assert!(v["vi_a"]["along_fourth"].as_f64().unwrap().abs() > 1e-6);
    assert!(v["vi_a"]["along_acceleration"].as_f64().unwrap().abs() < 1e-12);
    let _ = std::fs::remove_dir_all(&dir);
}
