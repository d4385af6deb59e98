//! Messages that tell the user how to fix the command line: a negative
//! pair split by the shell, a typo in a `--set` key, and links that count
//! from 1 in every message as in `--set arm.link.K`.

use crate::support::{door_opt, params_path, stderr};

/// `args` is refused with exit 2 before any solve, and stderr says each of `want`.
fn refused_saying(args: &[&str], want: &[&str]) {
    let o = door_opt(args);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
    assert!(o.stdout.is_empty(), "{args:?}: printed before refusing");
    for w in want {
        assert!(err.contains(w), "{args:?}: wants {w:?} in {err}");
    }
}

#[test]
fn a_negative_pair_split_in_two_says_how_to_write_it() {
    refused_saying(
        &["optimize", "--base", "-0.9", "-0.9"],
        &["--base=-0.9,-0.9"],
    );
    refused_saying(
        &["optimize", "--base", "-0.9,", "-0.9"],
        &["--base=-0.9,-0.9"],
    );
    refused_saying(
        &["grid", "--x", "-1", "0", "--y=-1:0", "--step", "0.1"],
        &["--x=-1:0"],
    );
    refused_saying(
        &["grid", "--x=-1:0", "--y", "-1", "-0.5", "--step", "0.1"],
        &["--y=-1:-0.5"],
    );
    refused_saying(
        &["optimize", "--base=-0.9,-0.9", "--tau-max", "1.8", "3.5"],
        &["--tau-max=1.8,3.5"],
    );
    // Any other stray argument keeps clap's own message.
    refused_saying(
        &["optimize", "--base=-0.9,-0.9", "extra"],
        &["unexpected argument 'extra'"],
    );
}

#[test]
fn a_mistyped_set_key_gets_a_suggestion() {
    refused_saying(
        &["--set", "door.mas=3", "optimize", "--base=-0.9,-0.9"],
        &["unknown key `door.mas`", "did you mean `door.mass`?"],
    );
    refused_saying(
        &[
            "--set",
            "door.closer.prelod=3",
            "optimize",
            "--base=-0.9,-0.9",
        ],
        &["did you mean `door.closer.preload`?"],
    );
    refused_saying(
        &["--set", "task.duraton=3", "optimize", "--base=-0.9,-0.9"],
        &["did you mean `task.duration`?"],
    );
    // Nothing near: no suggestion.
    let o = door_opt(&["--set", "door.zzzzzzz=3", "optimize", "--base=-0.9,-0.9"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(!stderr(&o).contains("did you mean"), "{}", stderr(&o));
}

#[test]
fn links_count_from_1_in_every_message() {
    let ur5e = params_path("ur5e-planar.toml");
    let p = ur5e.to_str().unwrap();
    let opt = ["optimize", "--base=-0.422,-1.052"];
    let with = |set: &'static str| -> Vec<&str> {
        let mut a = vec!["--params", p, "--set", set];
        a.extend(opt);
        a
    };
    // The first link's mass is arm.link.1.mass, in --set and in the message.
    refused_saying(&with("arm.link.1.mass=-3"), &["`arm.link.1.mass` = -3"]);
    refused_saying(
        &with("arm.link.0.mass=3"),
        &["arm.link.0.mass", "links count from 1", "arm.link.1"],
    );
    refused_saying(
        &with("arm.link.4.mass=3"),
        &["arm.link.4.mass", "3 links", "arm.link.3"],
    );
    refused_saying(
        &with("arm.link.2.mas=3"),
        &["`arm.link.2.mas`", "did you mean `arm.link.2.mass`?"],
    );
    // A file with the paper's two-link form has no [[arm.link]] tables.
    refused_saying(
        &["--set", "arm.link.1.mass=3", "optimize", "--base=-0.9,-0.9"],
        &["arm.link.1.mass", "did you mean `arm.m1`?"],
    );
}

/// Whether `s` holds a run of more than 17 digits (a number printed in full).
fn has_long_number(s: &str) -> bool {
    let mut run = 0;
    s.chars().any(|c| {
        run = if c.is_ascii_digit() { run + 1 } else { 0 };
        run > 17
    })
}

#[test]
fn an_absurd_but_valid_value_prints_in_e_notation_never_in_full() {
    // docs/params.md: "never 300 digits". A force limit of 1e-300 N is
    // valid (positive, finite) and infeasible everywhere; its reasons
    // quote it, at an ordinary base and at S (the rest-enforced motion).
    let s = "--base=-0.9114378277661477,-0.9114378277661476";
    for args in [
        &["optimize", "--base=-0.9,-0.9", "--fmax", "1e-300"][..],
        &["optimize", "--base=-0.9,-0.9", "--fmax", "1e-300", "--json"][..],
        &["optimize", s, "--fmax", "1e-300", "--json"][..],
        &[
            "grid", "--x=-1:0", "--y=-1:0", "--step", "0.25", "--fmax", "1e-300", "--json",
        ][..],
    ] {
        let o = door_opt(args);
        let all = format!("{}{}", crate::support::stdout(&o), stderr(&o));
        assert!(all.contains("1e-300"), "{args:?}: {all}");
        assert!(!has_long_number(&all), "{args:?}: {all}");
    }
}
