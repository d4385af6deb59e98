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

    // plot: from figures.json alone, the same files byte for byte.
    std::fs::remove_dir_all(&dir).unwrap();
    std::fs::remove_file(out.join("results.json")).unwrap();
    run(&["plot", "--out", out.to_str().unwrap()]);
    assert_eq!(files(&dir), drawn);
    let _ = std::fs::remove_dir_all(&out);
}
