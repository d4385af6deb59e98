//! `--set` over a params table (the Python package's `Model.with_set`)
//! gives what `--set` over the file's text gives, refusals included.

use std::path::Path;

use door::params::{parse_table_with, parse_with, Set, DOOR_CLOSER_TOML, PAPER_TOML};

#[test]
fn sets_over_a_table_are_sets_over_the_file() {
    let label = Path::new("params/door-closer.toml");
    let file = parse_with(DOOR_CLOSER_TOML, label, &[]).unwrap();
    for sets in [
        vec!["door.closer.preload=9"],
        vec!["door.mass=5", "arm.torque_max=1.8,3.5", "task.segments=5"],
        vec![
            "arm.joint_min=-3,0",
            "arm.joint_max=3,3",
            "task.base_heading=0.5",
        ],
    ] {
        let sets: Vec<Set> = sets.iter().map(|t| Set::parse(t).unwrap()).collect();
        let by_text = parse_with(DOOR_CLOSER_TOML, label, &sets).unwrap();
        let by_table = parse_table_with(file.to_table(), label, &sets).unwrap();
        assert_eq!(by_table, by_text, "{sets:?}");
        assert_ne!(by_table, file);
    }
    let label = Path::new("params/paper.toml");
    let paper = parse_with(PAPER_TOML, label, &[]).unwrap();
    for (bad, says) in [
        ("door.mass=-1", "`door.mass` = -1"),
        ("door.colour=1", "unknown key `door.colour`"),
        ("arm.l1.x=1", "unknown key `arm.l1.x`"),
    ] {
        let sets = [Set::parse(bad).unwrap()];
        let by_text = parse_with(PAPER_TOML, label, &sets)
            .unwrap_err()
            .to_string();
        let by_table = parse_table_with(paper.to_table(), label, &sets)
            .unwrap_err()
            .to_string();
        assert_eq!(by_table, by_text);
        assert!(by_table.contains(says), "{by_table}");
    }
}
