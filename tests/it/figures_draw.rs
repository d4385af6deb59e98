//! `door::figures` on synthetic data shaped like the paper's: every file is
//! written and valid, a JSON round trip redraws byte for byte, bad data is
//! refused with the figure's name.

use door::figures::{
    draw_all, draw_cost_map, CellStatus, CostMap, FigureError, FigureSet, Frame, HLine, Mechanism,
    Series, TimeHistory,
};
use std::f64::consts::PI;
use std::path::{Path, PathBuf};

const L: [f64; 3] = [0.5, 0.5, 0.5];
/// The paper's singular location S for φ_T = π/2 and 0.5 m links.
pub(crate) const S: [f64; 2] = [-0.9114, -0.9114];

fn knob(phi: f64) -> [f64; 2] {
    [-L[2] * phi.cos(), -L[2] * phi.sin()]
}

/// Whether the whole knob arc stays within reach of a base at `b`.
pub(crate) fn reachable(b: [f64; 2]) -> bool {
    (0..=50).all(|k| {
        let p = knob(PI / 2.0 * k as f64 / 50.0);
        let r = (p[0] - b[0]).hypot(p[1] - b[1]);
        r <= L[0] + L[1] && r >= (L[0] - L[1]).abs()
    })
}

/// A bowl around S that grows steeply towards the hinge, so that the cost
/// spans orders of magnitude as the real one does.
pub(crate) fn synthetic_cost(b: [f64; 2]) -> f64 {
    let d2 = (b[0] - S[0]).powi(2) + (b[1] - S[1]).powi(2);
    let near_hinge = 1.0 / (b[0].hypot(b[1]) + 0.02).powi(3);
    6.58 * (1.0 + 400.0 * d2) + near_hinge
}

pub(crate) fn grid(lo: f64, step: f64, n: usize) -> Vec<f64> {
    (0..n).map(|i| lo + step * i as f64).collect()
}

/// A map over `x` × `y`; `mark(b)` may overrule the status of ok cells.
pub(crate) fn map(
    title: &str,
    x: Vec<f64>,
    y: Vec<f64>,
    mark: impl Fn([f64; 2]) -> Option<CellStatus>,
) -> CostMap {
    let mut cost = Vec::new();
    let mut status = Vec::new();
    let mut best = (f64::INFINITY, [0.0, 0.0]);
    for &yb in &y {
        let (mut crow, mut srow) = (Vec::new(), Vec::new());
        for &xb in &x {
            let b = [xb, yb];
            let s = if reachable(b) {
                mark(b).unwrap_or(CellStatus::Ok)
            } else {
                CellStatus::Unreachable
            };
            let c = (s == CellStatus::Ok).then(|| synthetic_cost(b));
            if let Some(c) = c.filter(|&c| c < best.0) {
                best = (c, b);
            }
            crow.push(c);
            srow.push(s);
        }
        cost.push(crow);
        status.push(srow);
    }
    CostMap {
        title: title.into(),
        x,
        y,
        cost,
        status,
        optimum: best.1,
        singular_location: Some(S),
        cost_label: "J".into(),
        unit: "N²·m²·s".into(),
        door: None,
        boundary: None,
        optimum_label: None,
        other: None,
    }
}

/// Quintic rest-to-rest door motion and made-up torques and forces.
pub(crate) fn histories() -> Vec<(String, TimeHistory)> {
    let t: Vec<f64> = (0..=200).map(|k| 2.0 * k as f64 / 200.0).collect();
    let s = |f: &dyn Fn(f64) -> f64| t.iter().map(|&t| f(t / 2.0)).collect::<Vec<_>>();
    let phi_t = PI / 2.0;
    let series = |name: &str, axis: &str, unit: &str, values: Vec<f64>| Series {
        name: name.into(),
        axis: axis.into(),
        unit: unit.into(),
        values,
        t: None,
        case: None,
    };
    let door = TimeHistory {
        title: "Door angle at the optimum".into(),
        t: t.clone(),
        series: vec![
            series(
                "φ",
                "φ",
                "rad",
                s(&|u| phi_t * (10.0 * u.powi(3) - 15.0 * u.powi(4) + 6.0 * u.powi(5))),
            ),
            series(
                "dφ/dt",
                "dφ/dt",
                "rad/s",
                s(&|u| phi_t / 2.0 * 30.0 * (u * u - 2.0 * u.powi(3) + u.powi(4))),
            ),
            series(
                "d²φ/dt²",
                "d²φ/dt²",
                "rad/s²",
                s(&|u| phi_t / 4.0 * 60.0 * (u - 3.0 * u * u + 2.0 * u.powi(3))),
            ),
        ],
        hlines: vec![],
        x_label: None,
        markers: false,
        points_only: Vec::new(),
        dashed: Vec::new(),
    };
    let torque = TimeHistory {
        title: "Joint torques at the optimum".into(),
        t: t.clone(),
        series: vec![
            series(
                "τ1",
                "τ",
                "N·m",
                s(&|u| 4.0 * (2.0 * PI * u).cos() * (-(3.0 * u)).exp()),
            ),
            series("τ2", "τ", "N·m", s(&|u| -2.5 * (2.0 * PI * u).sin())),
        ],
        hlines: vec![],
        x_label: None,
        markers: false,
        points_only: Vec::new(),
        dashed: Vec::new(),
    };
    let mut limited = series(
        "‖F‖, F_max = 20 N",
        "‖F‖",
        "N",
        s(&|u| 20.0 * (PI * u).sin().powi(2).sqrt().min(0.98)),
    );
    // The limited run has its own, coarser sample times.
    let coarse: Vec<f64> = (0..=50).map(|k| 2.0 * k as f64 / 50.0).collect();
    limited.values = coarse
        .iter()
        .map(|&t| 19.6 * (PI * t / 2.0).sin().abs().min(1.0))
        .collect();
    limited.t = Some(coarse);
    let force = TimeHistory {
        title: "Joint force at the hand".into(),
        t: t.clone(),
        series: vec![
            series(
                "‖F‖ without limit",
                "‖F‖",
                "N",
                s(&|u| 60.0 * ((2.0 * u - 1.0).powi(8)) + 5.0),
            ),
            limited,
        ],
        hlines: vec![HLine {
            label: "F_max".into(),
            value: 20.0,
            axis: "‖F‖".into(),
        }],
        x_label: None,
        markers: false,
        points_only: Vec::new(),
        dashed: Vec::new(),
    };
    vec![
        ("fig4_door_angle".into(), door),
        ("fig5_torque".into(), torque),
        ("fig9_force".into(), force),
    ]
}

/// Inverse kinematics on the θ2 ≥ 0 branch.
fn ik(base: [f64; 2], p: [f64; 2]) -> [f64; 2] {
    let (dx, dy) = (p[0] - base[0], p[1] - base[1]);
    let r2 = dx * dx + dy * dy;
    let c2 = ((r2 - L[0] * L[0] - L[1] * L[1]) / (2.0 * L[0] * L[1])).clamp(-1.0, 1.0);
    let t2 = c2.acos();
    let t1 = dy.atan2(dx) - (L[1] * t2.sin()).atan2(L[0] + L[1] * t2.cos());
    [t1, t2]
}

fn mechanism(title: &str, base: [f64; 2], label: &str, n: usize) -> Mechanism {
    let frames = (0..n)
        .map(|k| {
            let u = k as f64 / (n - 1) as f64;
            let phi = PI / 2.0 * (10.0 * u.powi(3) - 15.0 * u.powi(4) + 6.0 * u.powi(5));
            Frame {
                t: 2.0 * u,
                theta: ik(base, knob(phi)),
                theta3: None,
                phi,
            }
        })
        .collect();
    Mechanism {
        title: title.into(),
        lengths: L,
        link3: None,
        base,
        base_label: label.into(),
        frames,
        body: None,
    }
}

pub(crate) fn figure_set() -> FigureSet {
    let coarse = map(
        "Optimal cost over base locations",
        grid(-1.0, 0.05, 21),
        grid(-1.0, 0.05, 21),
        |b| {
            (b[0].abs() < 0.3 && b[1].abs() < 0.3 && b[0] + b[1] > -0.26)
                .then_some(CellStatus::Failed)
        },
    );
    let fine = map(
        "Optimal cost near the singular location S",
        grid(-0.921, 0.001, 21),
        grid(-0.921, 0.001, 21),
        |_| None,
    );
    let limited = map(
        "Optimal cost with the joint-force limit F_max = 20 N",
        grid(-1.0, 0.05, 21),
        grid(-1.0, 0.05, 21),
        |b| (b[0] > -0.35 && b[1] > -0.6).then_some(CellStatus::Infeasible),
    );
    FigureSet {
        maps: vec![
            ("fig2_cost_coarse".into(), coarse),
            ("fig3_cost_fine".into(), fine),
            ("force_limit_map".into(), limited),
        ],
        histories: histories(),
        mechanisms: vec![(
            "fig6_mechanism_at_s".into(),
            mechanism("Mechanism at the singular location S", S, "S", 2),
        )],
        motions: vec![(
            "motion_strip".into(),
            mechanism("Arm motion at the optimum", [-0.911, -0.911], "optimum", 41),
        )],
    }
}

pub(crate) fn out_dir(name: &str) -> PathBuf {
    let d = Path::new(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&d);
    d
}

/// Every `<tag>` closed in order; self-closing and `<?…>`/`<!…>` skipped.
pub(crate) fn balanced(svg: &str) -> bool {
    let mut stack: Vec<&str> = Vec::new();
    let mut rest = svg;
    while let Some(i) = rest.find('<') {
        let Some(j) = rest[i..].find('>') else {
            return false;
        };
        let tag = &rest[i + 1..i + j];
        rest = &rest[i + j + 1..];
        if tag.starts_with('?') || tag.starts_with('!') || tag.ends_with('/') {
            continue;
        }
        let name = tag
            .trim_start_matches('/')
            .split_whitespace()
            .next()
            .unwrap_or("");
        if tag.starts_with('/') {
            if stack.pop() != Some(name) {
                return false;
            }
        } else {
            stack.push(name);
        }
    }
    stack.is_empty()
}

pub(crate) fn png_size(path: &Path) -> (u32, u32) {
    let bytes = std::fs::read(path).unwrap();
    assert_eq!(
        &bytes[..8],
        b"\x89PNG\r\n\x1a\n",
        "{} is no PNG",
        path.display()
    );
    let decoder = png::Decoder::new(std::io::Cursor::new(bytes));
    let mut reader = decoder.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).unwrap();
    // Not blank: a figure has both white paper and dark ink.
    let px = &buf[..info.buffer_size()];
    assert!(
        px.chunks(3).any(|p| p == [255, 255, 255]),
        "{}: no white",
        path.display()
    );
    assert!(
        px.chunks(3).any(|p| p.iter().all(|&c| c < 60)),
        "{}: no ink",
        path.display()
    );
    (info.width, info.height)
}

#[test]
fn draw_all_writes_every_file_valid() {
    let set = figure_set();
    let dir = out_dir("figures_draw");
    let written = draw_all(&set, &dir).unwrap();

    let mut expected = Vec::new();
    let stems = set
        .maps
        .iter()
        .map(|m| &m.0)
        .chain(set.histories.iter().map(|h| &h.0));
    for stem in stems
        .chain(set.mechanisms.iter().map(|m| &m.0))
        .chain(set.motions.iter().map(|m| &m.0))
    {
        expected.push(dir.join(format!("{stem}.svg")));
        expected.push(dir.join(format!("{stem}.png")));
    }
    expected.push(dir.join("motion_strip_anim.svg"));
    let mut got = written.clone();
    got.sort();
    expected.sort();
    assert_eq!(got, expected);

    for path in &written {
        let len = std::fs::metadata(path).unwrap().len();
        assert!(len > 1000, "{} has only {len} bytes", path.display());
        if path.extension().unwrap() == "png" {
            let (w, h) = png_size(path);
            assert!(
                (800..=1000).contains(&w) && (500..=1000).contains(&h),
                "{}: {w}×{h}",
                path.display()
            );
        } else {
            let svg = std::fs::read_to_string(path).unwrap();
            assert!(svg.trim_start().starts_with("<svg"), "{}", path.display());
            assert!(balanced(&svg), "{} has unbalanced tags", path.display());
        }
    }
    let text = |stem: &str| std::fs::read_to_string(dir.join(format!("{stem}.svg"))).unwrap();
    for stem in ["fig2_cost_coarse", "fig3_cost_fine", "force_limit_map"] {
        let svg = text(stem);
        for label in ["x_b [m]", "y_b [m]", "log scale", "optimum (", "S ("] {
            assert!(svg.contains(label), "{stem}.svg lacks {label:?}");
        }
    }
    assert!(text("fig2_cost_coarse").contains("unreachable"));
    assert!(text("fig2_cost_coarse").contains("solver failed"));
    assert!(text("force_limit_map").contains("infeasible"));
    for stem in ["fig4_door_angle", "fig5_torque", "fig9_force"] {
        assert!(
            text(stem).contains("t [s]"),
            "{stem}.svg lacks the time axis"
        );
    }
    assert!(text("fig5_torque").contains("τ [N·m]"));
    assert!(text("fig9_force").contains("F_max"));
    assert!(text("fig6_mechanism_at_s").contains("x [m]"));
    // Every frame is a key of the animation.
    let anim = text("motion_strip_anim");
    let key_times = anim
        .split("keyTimes=\"")
        .nth(1)
        .unwrap()
        .split('"')
        .next()
        .unwrap();
    assert_eq!(key_times.split(';').count(), set.motions[0].1.frames.len());
    assert!(anim.contains("repeatCount=\"indefinite\""));
}

#[test]
fn json_round_trip_redraws_identically() {
    let set = figure_set();
    let json = serde_json::to_string_pretty(&set).unwrap();
    let back: FigureSet = serde_json::from_str(&json).unwrap();
    // Exact: serde_json's `float_roundtrip` feature parses floats correctly rounded.
    assert_eq!(back, set);
    // Statuses are plain strings in the JSON, as `plot` reads them.
    assert!(json.contains("\"unreachable\""));

    let (a, b) = (out_dir("figures_json_a"), out_dir("figures_json_b"));
    let first = draw_all(&set, &a).unwrap();
    let second = draw_all(&back, &b).unwrap();
    assert_eq!(first.len(), second.len());
    for (p, q) in first.iter().zip(&second) {
        assert_eq!(p.file_name(), q.file_name());
        let same = std::fs::read(p).unwrap() == std::fs::read(q).unwrap();
        assert!(same, "{} differs after the JSON round trip", p.display());
    }
}

#[test]
fn bad_data_is_refused_with_the_stem() {
    let mut m = figure_set().maps.remove(0).1;
    m.cost.pop();
    let err = draw_cost_map(&m, &out_dir("figures_bad"), "broken_map").unwrap_err();
    assert!(matches!(err, FigureError::InvalidData { .. }));
    assert!(err.to_string().contains("broken_map"), "{err}");

    let ok = figure_set().maps.remove(0).1;
    let err = draw_cost_map(&ok, &out_dir("figures_bad2"), "../escape").unwrap_err();
    assert!(matches!(err, FigureError::InvalidData { .. }));
}

// Moved from the unit tests of src/figures/isolines.rs.
mod unit {
    use door::figures::isolines::isolines;

    /// A cone v = r around the centre of a 9×9 grid: the level-2 isoline
    /// is the circle of radius 2, and a hole on the right removes its
    /// right-hand part only.
    #[test]
    fn circle_with_hole() {
        let g: Vec<f64> = (0..9).map(|i| i as f64 - 4.0).collect();
        let cone = |hole: bool| -> Vec<Vec<Option<f64>>> {
            g.iter()
                .map(|&y| {
                    g.iter()
                        .map(|&x| (!(hole && x >= 3.0)).then(|| (x * x + y * y).sqrt()))
                        .collect()
                })
                .collect()
        };
        let full = isolines(&g, &g, &cone(false), &[2.0]);
        let pts: Vec<_> = full[0].1.iter().flatten().collect();
        assert!(pts.len() >= 8);
        for &&(x, y) in &pts {
            let r = (x * x + y * y).sqrt();
            assert!((r - 2.0).abs() < 0.25, "point ({x}, {y}) has r = {r}");
        }
        // A hole at x >= 3 is outside the circle: nothing changes.
        let holed = isolines(&g, &g, &cone(true), &[2.0]);
        let n_holed: usize = holed[0].1.iter().map(Vec::len).sum();
        let n_full: usize = full[0].1.iter().map(Vec::len).sum();
        assert_eq!(n_full, n_holed);
        // Level 3.5 reaches x = 3.5, next to the hole: that part is dropped.
        let near = isolines(&g, &g, &cone(true), &[3.5]);
        assert!(near[0].1.iter().flatten().all(|&(x, _)| x <= 3.0 + 1e-9));
        assert!(!near[0].1.is_empty());
    }
}

#[test]
fn a_motion_with_a_body_draws_its_solid_shapes() {
    use door::figures::{draw_motion, BodyShapes};
    let bare = mechanism("motion", [-0.1, -0.9], "base", 8);
    let body = Mechanism {
        body: Some(BodyShapes {
            base_radius: 0.25,
            link_radius: 0.04,
            hand_length: 0.1,
            door_width: 0.5,
            door_thickness: 0.04,
            wall: true,
        }),
        ..bare.clone()
    };
    let svg = |m: &Mechanism, name: &str| {
        let dir = out_dir(name);
        draw_motion(m, &dir, "m").unwrap();
        std::fs::read_to_string(dir.join("m.svg")).unwrap()
    };
    let (a, b) = (svg(&bare, "motion_bare"), svg(&body, "motion_body"));
    // The footprint (filled, one per panel) and the leaf's colour appear
    // only with the body.
    let count = |s: &str, c: &str| s.matches(&format!("fill=\"#{c}\"")).count();
    assert_eq!(count(&a, "143CAA"), 0);
    assert_eq!(count(&b, "143CAA"), 8, "one footprint per panel");
    assert!(count(&b, "7D4E24") >= 8, "the leaf in every panel");
    assert!(b.len() > a.len());
}

/// The width of `text` set at `size` in the bundled font (DejaVu Sans),
/// from its glyphs' advances.
fn text_width(text: &str, size: f64) -> f64 {
    let font =
        std::fs::read(Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/fonts/DejaVuSans.ttf"))
            .unwrap();
    let face = ttf_parser::Face::parse(&font, 0).unwrap();
    let advance: f64 = text
        .chars()
        .filter_map(|c| face.glyph_index(c))
        .filter_map(|g| face.glyph_hor_advance(g))
        .map(f64::from)
        .sum();
    advance * size / f64::from(face.units_per_em())
}

/// A sweep's legend of many long case names wraps into rows inside the
/// figure (it ran off the right edge: "door."), the reference S is named,
/// and no marker sits on the panel's edge.
#[test]
fn a_long_case_legend_wraps_inside_the_figure() {
    let keys = [0.0, 0.3, 1.0, 2.0, 5.0];
    let mass = vec![15.0, 32.1];
    let mut series = Vec::new();
    let case = |v: f64| format!("door.friction_coulomb = {v} N·m");
    for (k, &v) in keys.iter().enumerate() {
        for (axis, values) in [
            ("J*", vec![7.0 + k as f64, 10.0 + k as f64]),
            ("x_b", vec![-0.9, -0.9]),
        ] {
            series.push(Series {
                name: axis.into(),
                axis: axis.into(),
                unit: "m".into(),
                values,
                t: Some(mass.clone()),
                case: Some(case(v)),
            });
        }
    }
    let s = "S, the singular location";
    series.push(Series {
        name: "S".into(),
        axis: "x_b".into(),
        unit: "m".into(),
        values: vec![-0.9114, -0.9114],
        t: Some(mass.clone()),
        case: Some(s.into()),
    });
    let h = TimeHistory {
        title: "Best base and J* against door.mass and door.friction_coulomb".into(),
        t: mass,
        series,
        hlines: vec![],
        x_label: Some("door.mass [kg]".into()),
        markers: true,
        points_only: vec!["x_b".into()],
        dashed: vec![s.into()],
    };
    let dir = crate::support::scratch("legend-wraps");
    door::figures::draw_time_history(&h, &dir, "sweep").unwrap();
    let svg = std::fs::read_to_string(dir.join("sweep.svg")).unwrap();
    let width: f64 = svg
        .split("viewBox=\"0 0 ")
        .nth(1)
        .and_then(|r| r.split(' ').next())
        .and_then(|w| w.parse().ok())
        .unwrap();
    // Each legend name: where its text starts, and its size.
    let texts: Vec<(f64, f64, String)> = svg
        .split("<text ")
        .skip(1)
        .filter_map(|t| {
            let attr = |name: &str| -> Option<f64> {
                t.split(&format!("{name}=\""))
                    .nth(1)?
                    .split('"')
                    .next()?
                    .parse()
                    .ok()
            };
            let body = t
                .split_once('>')?
                .1
                .split("</text>")
                .next()?
                .trim()
                .to_owned();
            Some((attr("x")?, attr("font-size")?, body))
        })
        .collect();
    let names: Vec<String> = keys
        .iter()
        .map(|&v| case(v))
        .chain([s.to_owned()])
        .collect();
    for name in &names {
        let (x, size, _) = texts
            .iter()
            .find(|(_, _, b)| b == name)
            .unwrap_or_else(|| panic!("no legend entry {name:?}"));
        let end = x + text_width(name, *size);
        assert!(end <= width, "{name:?} runs to {end:.0} of {width}");
    }
    // S is named at its line too, not only in the legend.
    assert!(
        texts.iter().any(|(_, _, b)| b == "S"),
        "S is not named on its line"
    );
    let _ = std::fs::remove_dir_all(&dir);
}
