//! `door-opt reproduce` writes the summary and every figure (valid SVG and
//! PNG), leaves no temporary file, and `door-opt plot` redraws the same
//! figures from the JSON alone.

use serde_json::Value;
use std::collections::BTreeMap;
use std::path::Path;

use crate::support::run_ok as run;

/// The paper's figures and ours that reproduce must always draw.
const REQUIRED: [&str; 8] = [
    "fig2_cost_coarse",
    "fig3_cost_fine",
    "fig4_door_angle",
    "fig5_torque",
    "fig6_mechanism_at_s",
    "fig9_force",
    "light_door_map",
    "motion_at_optimum",
];

fn check_png(path: &Path) {
    let bytes = std::fs::read(path).unwrap();
    assert!(
        bytes.starts_with(b"\x89PNG\r\n\x1a\n"),
        "{}: PNG signature",
        path.display()
    );
    let w = u32::from_be_bytes(bytes[16..20].try_into().unwrap());
    let h = u32::from_be_bytes(bytes[20..24].try_into().unwrap());
    assert!(w >= 400 && h >= 300, "{}: {w}×{h}", path.display());
}

fn check_svg(path: &Path) {
    let text = std::fs::read_to_string(path).unwrap();
    let body = text.trim();
    assert!(
        body.starts_with("<svg") || body.starts_with("<?xml"),
        "{}",
        path.display()
    );
    assert!(body.ends_with("</svg>"), "{}: complete", path.display());
    assert!(
        !text.contains("NaN"),
        "{}: no NaN coordinates",
        path.display()
    );
}

fn files(dir: &Path) -> BTreeMap<String, Vec<u8>> {
    std::fs::read_dir(dir)
        .unwrap()
        .map(|e| {
            let p = e.unwrap().path();
            (
                p.file_name().unwrap().to_string_lossy().into_owned(),
                std::fs::read(&p).unwrap(),
            )
        })
        .collect()
}

#[test]
fn reproduce_writes_everything_and_plot_redraws_it() {
    let out = std::env::temp_dir().join(format!("door-opt-reproduce-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&out);
    let printed = run(&["reproduce", "--out", out.to_str().unwrap()]);
    assert!(
        printed.contains("| section |"),
        "the summary table is printed"
    );

    let summary: Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let rows = summary["rows"].as_array().unwrap();
    for sec in [
        "Sec. V",
        "Sec. VII",
        "Remark 4",
        "Remark 5",
        "Sec. VI-A",
        "Sec. VI-B",
    ] {
        assert!(
            rows.iter()
                .any(|r| r["section"].as_str().unwrap().starts_with(sec)),
            "a row for {sec}"
        );
    }
    for r in rows {
        assert!(
            r["command"].as_str().unwrap().starts_with("door-opt"),
            "{r}"
        );
        assert!(!r["ours"].as_str().unwrap().is_empty());
    }
    assert!(std::fs::read_to_string(out.join("summary.md"))
        .unwrap()
        .contains("| section |"));

    let figs: Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("figures.json")).unwrap()).unwrap();
    let mut stems: Vec<String> = Vec::new();
    for kind in ["maps", "histories", "mechanisms", "motions"] {
        for entry in figs[kind].as_array().unwrap() {
            stems.push(entry[0].as_str().unwrap().to_owned());
        }
    }
    for want in REQUIRED {
        assert!(stems.iter().any(|s| s == want), "figure {want} is drawn");
    }
    let dir = out.join("figures");
    for stem in &stems {
        check_png(&dir.join(format!("{stem}.png")));
        check_svg(&dir.join(format!("{stem}.svg")));
    }
    let drawn = files(&dir);
    for name in drawn.keys() {
        assert!(
            !name.ends_with(".tmp") && !name.starts_with('.'),
            "no temporary file left: {name}"
        );
    }

    // The PNGs are the SVGs at the default scale, 2.
    for stem in &stems {
        let svg = svg_size(&dir.join(format!("{stem}.svg")));
        assert_eq!(
            png_size(&dir.join(format!("{stem}.png"))),
            (2 * svg.0, 2 * svg.1),
            "{stem}"
        );
    }

    // plot: from figures.json alone, the same files byte for byte.
    std::fs::remove_dir_all(&dir).unwrap();
    std::fs::remove_file(out.join("results.json")).unwrap();
    run(&["plot", "--out", out.to_str().unwrap()]);
    assert_eq!(files(&dir), drawn);

    // plot --scale redraws the PNGs at that scale and the SVGs as they were.
    run(&["plot", "--out", out.to_str().unwrap(), "--scale", "1.5"]);
    let redrawn = files(&dir);
    for stem in &stems {
        let (svg, png) = (format!("{stem}.svg"), format!("{stem}.png"));
        assert_eq!(
            redrawn[&svg], drawn[&svg],
            "{svg} does not depend on the scale"
        );
        let (w, h) = svg_size(&dir.join(&svg));
        let want = (
            (w as f64 * 1.5).round() as u32,
            (h as f64 * 1.5).round() as u32,
        );
        assert_eq!(png_size(&dir.join(&png)), want, "{png}");
    }
    let _ = std::fs::remove_dir_all(&out);
}

/// The width and height an SVG declares.
fn svg_size(path: &Path) -> (u32, u32) {
    let text = std::fs::read_to_string(path).unwrap();
    let attr = |name: &str| -> u32 {
        text.split(&format!(" {name}=\""))
            .nth(1)
            .unwrap()
            .split('"')
            .next()
            .unwrap()
            .parse()
            .unwrap()
    };
    (attr("width"), attr("height"))
}

/// The width and height in a PNG's header.
fn png_size(path: &Path) -> (u32, u32) {
    let bytes = std::fs::read(path).unwrap();
    let be = |i: usize| u32::from_be_bytes(bytes[i..i + 4].try_into().unwrap());
    (be(16), be(20))
}

#[test]
fn scale_must_be_a_finite_factor_in_range() {
    let dir = crate::support::scratch("bad-scale");
    let out = dir.to_str().unwrap();
    for (bad, why) in [
        ("0", "out of range"),
        ("-1", "out of range"),
        ("0.1", "out of range"),
        ("100", "out of range"),
        ("nan", "not a finite number"),
        ("inf", "not a finite number"),
        ("abc", "not a number"),
        ("", "not a number"),
    ] {
        for cmd in ["plot", "reproduce"] {
            let o = crate::support::door_opt(&[cmd, "--out", out, "--scale", bad]);
            let err = crate::support::stderr(&o);
            assert_eq!(o.status.code(), Some(2), "{cmd} --scale {bad:?}: {err}");
            assert!(
                err.contains("--scale") && err.contains(why),
                "{cmd} --scale {bad:?}: {err}"
            );
            assert!(!err.contains("panicked"), "{err}");
        }
    }
    // Nothing was computed or written for a refused scale.
    assert!(std::fs::read_dir(&dir).unwrap().next().is_none());
}
