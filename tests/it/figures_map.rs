//! The cost maps' parts on their own: the clipped colour scale and its
//! marked cells, ticks that leave no stretch of the bar unlabelled, labels
//! that never overlap, the door's outline, the statuses' legend, and the
//! cases' colours of the time histories.

use crate::figures_draw::{balanced, grid, map, out_dir};
use door::figures::colour_scale::{percentile, ColourScale, CLIP_PERCENTILE};
use door::figures::labels::{around, overlaps, Placer, PxBox};
use door::figures::{
    cost_map_layout, door_outline, draw_cost_map, draw_time_history, CellStatus, CostMap, Door,
    LabelKind, MarkKind, Series, TimeHistory,
};
use proptest::prelude::*;
use std::f64::consts::PI;

const PAPER_DOOR: Door = Door {
    length: 0.5,
    final_angle: PI / 2.0,
    width: None,
    wall: false,
    footprint: None,
};

fn coarse(mark: impl Fn([f64; 2]) -> Option<CellStatus>) -> CostMap {
    let mut m = map("coarse", grid(-1.0, 0.05, 21), grid(-1.0, 0.05, 21), mark);
    m.door = Some(PAPER_DOOR);
    m
}

fn svg_of(m: &CostMap, name: &str) -> String {
    let dir = out_dir(name);
    draw_cost_map(m, &dir, name).unwrap();
    std::fs::read_to_string(dir.join(format!("{name}.svg"))).unwrap()
}

#[test]
fn outliers_are_clipped_and_their_cells_marked() {
    // 99 cells of 14–300 and one of 2156, as in the force-limited map.
    let mut costs: Vec<f64> = (0..99).map(|k| 14.0 * 1.03f64.powi(k)).collect();
    costs.push(2156.0);
    let s = ColourScale::for_costs(&costs).unwrap();
    assert!(s.log && s.clipped);
    let mut u: Vec<f64> = costs.iter().map(|c| c.log10()).collect();
    u.sort_by(f64::total_cmp);
    assert_eq!(s.hi, percentile(&u, CLIP_PERCENTILE));
    assert_eq!(s.lo, 14f64.log10());
    assert!(s.is_clipped(2156.0) && !s.is_clipped(14.0));
    assert_eq!(s.fraction(2156.0), 1.0);
    assert_eq!(s.fraction(14.0), 0.0);

    // The synthetic coarse map grows steeply towards the hinge: the layout
    // marks exactly the ok cells above the top of the scale.
    let m = coarse(|_| None);
    let layout = cost_map_layout(&m).unwrap();
    let ok: Vec<f64> = m.cost.iter().flatten().flatten().copied().collect();
    let scale = ColourScale::for_costs(&ok).unwrap();
    assert!(
        scale.clipped,
        "the synthetic map has outliers near the hinge"
    );
    let mut above = Vec::new();
    for (iy, row) in m.cost.iter().enumerate() {
        for (ix, c) in row.iter().enumerate() {
            // Compared in the colour coordinate: the cell at the percentile
            // itself is the top of the scale, not above it.
            if c.is_some_and(|c| c.log10() > scale.hi) {
                above.push((ix, iy));
            }
        }
    }
    assert!(!above.is_empty());
    assert_eq!(layout.clipped, above);
    let svg = svg_of(&m, "clipped_map");
    assert!(
        svg.contains("(clipped)"),
        "legend entry of the clipped cells"
    );
    assert!(svg.contains('≥'), "the bar's top reads ≥ value");
}

#[test]
fn a_smooth_map_keeps_its_full_range() {
    // Evenly spread costs: the top 5 % take far less than a quarter of the range.
    let costs: Vec<f64> = (0..400).map(|k| 6.5 + 0.025 * k as f64).collect();
    let s = ColourScale::for_costs(&costs).unwrap();
    assert!(!s.clipped);
    assert!((s.inv(s.hi) - costs[399]).abs() < 1e-9);
    // Equal costs still give a drawable range.
    let flat = ColourScale::for_costs(&[3.0; 10]).unwrap();
    assert!(flat.hi > flat.lo && !flat.clipped);
    assert!(ColourScale::for_costs(&[f64::NAN]).is_none());
}

#[test]
fn bar_ticks_leave_no_stretch_unlabelled_and_the_min_is_printed() {
    for (lo, hi) in [(6.55, 16.8), (10.1, 158.0), (0.3545, 17.5), (13.8, 141.0)] {
        let s = ColourScale::for_costs(&[lo, hi]).unwrap();
        let ticks = s.ticks();
        assert!(ticks.len() >= 3, "{lo}–{hi}: {ticks:?}");
        let mut u = vec![s.lo];
        u.extend(ticks.iter().map(|&t| s.fwd(t)));
        u.push(s.hi);
        for w in u.windows(2) {
            assert!(w[1] > w[0], "{lo}–{hi}: ticks inside and increasing");
            assert!(
                w[1] - w[0] <= 0.3 * (s.hi - s.lo) + 1e-12,
                "{lo}–{hi}: {ticks:?}"
            );
        }
    }
    // Fig. 3's range: 6.55–16.8 used to show only 10 and 15.
    let fine = map(
        "fine",
        grid(-0.921, 0.001, 21),
        grid(-0.921, 0.001, 21),
        |_| None,
    );
    let svg = svg_of(&fine, "ticks_map");
    let ok: Vec<f64> = fine.cost.iter().flatten().flatten().copied().collect();
    let min = ok.iter().copied().fold(f64::INFINITY, f64::min);
    let printed = format!("min {}", significant(min));
    assert!(svg.contains(&printed), "bar lacks {printed:?}");
}

/// Three significant digits, as the bar prints its ends.
fn significant(v: f64) -> String {
    let e = v.abs().log10().floor() as i32;
    let d = (2 - e).clamp(0, 6) as usize;
    let s = format!("{v:.d$}");
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_owned()
    } else {
        s
    }
}

#[test]
fn map_labels_never_overlap_each_other_or_what_they_mark() {
    // The coarse map puts the optimum (−0.9, −0.9) a few pixels from S
    // in the corner next to unreachable cells; the fine map spreads them.
    let fine = {
        let mut m = map(
            "fine",
            grid(-0.921, 0.001, 21),
            grid(-0.921, 0.001, 21),
            |_| None,
        );
        m.door = Some(PAPER_DOOR);
        m
    };
    for m in [coarse(|_| None), fine] {
        let l = cost_map_layout(&m).unwrap();
        let marks: Vec<_> = l
            .labels
            .iter()
            .filter(|x| x.kind == LabelKind::Mark)
            .collect();
        assert_eq!(
            marks.len(),
            2,
            "{}: both S and the optimum are labelled",
            m.title
        );
        assert!(l.labels.iter().any(|x| x.kind == LabelKind::Isoline));
        for (i, a) in l.labels.iter().enumerate() {
            assert!(
                inside(&a.rect, &l.plot),
                "{}: {:?} leaves the plot",
                m.title,
                a.text
            );
            for b in &l.labels[i + 1..] {
                assert!(
                    !overlaps(&a.rect, &b.rect),
                    "{}: {:?} overlaps {:?}",
                    m.title,
                    a.text,
                    b.text
                );
            }
            for k in &l.marks {
                assert!(
                    !overlaps(&a.rect, &k.rect),
                    "{}: {:?} covers {:?}",
                    m.title,
                    a.text,
                    k.kind
                );
            }
            for o in &l.obstacles {
                assert!(
                    !overlaps(&a.rect, o),
                    "{}: {:?} covers the door",
                    m.title,
                    a.text
                );
            }
        }
        assert!(l.marks.iter().any(|k| k.kind == MarkKind::Optimum));
        assert!(l.marks.iter().any(|k| k.kind == MarkKind::Singular));
    }
}

fn inside(a: &PxBox, b: &PxBox) -> bool {
    a[0] >= b[0] && a[1] >= b[1] && a[2] <= b[2] && a[3] <= b[3]
}

proptest! {
    /// Whatever the points and sizes, placed boxes stay inside, clear of
    /// every point's box and of each other.
    #[test]
    fn placed_labels_never_overlap(
        pts in prop::collection::vec((20i32..480, 20i32..480), 1..8),
        sizes in prop::collection::vec((10i32..160, 10i32..30), 8),
    ) {
        let bounds = [0, 0, 500, 500];
        let mut p = Placer::new(bounds);
        for &q in &pts {
            p.block(around(q, 8));
        }
        let mut placed: Vec<PxBox> = Vec::new();
        for (q, &s) in pts.iter().zip(&sizes) {
            if let Some(x) = p.place_near(*q, s, 10) {
                prop_assert!(inside(&x.rect, &bounds));
                for r in &pts {
                    prop_assert!(!overlaps(&x.rect, &around(*r, 8)));
                }
                for r in &placed {
                    prop_assert!(!overlaps(&x.rect, r));
                }
                prop_assert_eq!(x.rect[2] - x.rect[0], s.0);
                placed.push(x.rect);
            }
        }
    }
}

#[test]
fn the_door_outline_follows_the_hinge_the_door_and_the_knob() {
    let window = [-1.025, 0.025, -1.025, 0.025];
    let d = door_outline(&PAPER_DOOR, window);
    assert_eq!(d.hinge, Some((0.0, 0.0)));
    assert_eq!(d.closed, vec![vec![(0.0, 0.0), (-0.5, 0.0)]]);
    let open = &d.open[0];
    assert_eq!(open[0], (0.0, 0.0));
    assert!((open[1].0).abs() < 1e-12 && (open[1].1 + 0.5).abs() < 1e-12);
    assert_eq!(d.arc.len(), 1);
    let arc = &d.arc[0];
    for &(x, y) in arc {
        assert!(
            (x.hypot(y) - 0.5).abs() < 1e-12,
            "knob at l3 from the hinge"
        );
        let phi = (-y).atan2(-x);
        assert!((-1e-12..=PI / 2.0 + 1e-12).contains(&phi));
    }
    assert_eq!(arc[0], (-0.5, 0.0));
    assert!((arc[arc.len() - 1].0).abs() < 1e-12);
    assert_eq!(d.knobs.len(), 2);

    // A window around S sees no door; one cut through the arc sees a piece of it.
    assert!(door_outline(&PAPER_DOOR, [-0.936, -0.886, -0.936, -0.886]).is_empty());
    let cut = door_outline(&PAPER_DOOR, [-0.6, -0.3, -0.45, -0.2]);
    assert!(cut.hinge.is_none() && cut.closed.is_empty() && cut.open.is_empty());
    assert!(!cut.arc.is_empty());
    for &(x, y) in cut.arc.iter().flatten() {
        assert!((-0.6 - 1e-12..=-0.3 + 1e-12).contains(&x));
        assert!((-0.45 - 1e-12..=-0.2 + 1e-12).contains(&y));
        // Cut ends lie on a chord between two of the arc's samples.
        assert!((x.hypot(y) - 0.5).abs() < 1e-5);
    }
    // Nothing drawable from a door without a length.
    let bad = Door {
        length: f64::NAN,
        final_angle: 1.0,
        ..PAPER_DOOR
    };
    assert!(door_outline(&bad, window).is_empty());

    let svg = svg_of(&coarse(|_| None), "door_map");
    assert!(svg.contains("knob path") && svg.contains("hinge"));
    assert!(svg.contains("door, φ = 0° and 90°"));
    let no_door = {
        let mut m = coarse(|_| None);
        m.door = None;
        svg_of(&m, "no_door_map")
    };
    assert!(!no_door.contains("knob path"));
}

#[test]
fn every_status_has_its_own_legend_entry_and_look() {
    let m = coarse(|b| {
        if (b[0] + 0.5).abs() < 1e-9 && b[1] > -0.45 {
            Some(CellStatus::Failed)
        } else if (b[0] + 0.3).abs() < 1e-9 && b[1] > -0.45 {
            Some(CellStatus::Unresolved)
        } else if (b[1] + 0.2).abs() < 1e-9 && b[0] < -0.6 {
            Some(CellStatus::Infeasible)
        } else {
            None
        }
    });
    let svg = svg_of(&m, "statuses_map");
    assert!(balanced(&svg));
    for name in ["unreachable", "solver failed", "unresolved", "infeasible"] {
        assert!(svg.contains(name), "legend lacks {name:?}");
    }
    // Failed and unresolved cells carry a symbol, not a hatch alone.
    assert!(svg.contains("\n!\n") && svg.contains("\n?\n"));

    assert_eq!(CellStatus::from_label("unresolved"), CellStatus::Unresolved);
    assert_eq!(CellStatus::from_label("failed"), CellStatus::Failed);
    assert_eq!(CellStatus::from_label("ok"), CellStatus::Ok);
    assert_eq!(CellStatus::from_label("something new"), CellStatus::Failed);
    let json = serde_json::to_string(&CellStatus::Unresolved).unwrap();
    assert_eq!(json, "\"unresolved\"");
}

#[test]
fn figure_files_from_before_the_door_and_cases_still_load() {
    let old_map = r#"{"title":"t","x":[0,1],"y":[0,1],"cost":[[1,2],[3,null]],
        "status":[["ok","ok"],["ok","unreachable"]],"optimum":[0,0],
        "singular_location":null,"cost_label":"J","unit":"N"}"#;
    let m: CostMap = serde_json::from_str(old_map).unwrap();
    assert!(m.door.is_none());
    let old_series = r#"{"name":"φ","axis":"φ","unit":"rad","values":[0,1]}"#;
    let s: Series = serde_json::from_str(old_series).unwrap();
    assert!(s.case.is_none());
}

#[test]
fn a_case_keeps_one_colour_in_every_panel() {
    let t: Vec<f64> = (0..=50).map(|k| k as f64 / 25.0).collect();
    let mut series = Vec::new();
    for (case, a) in [("without limit", 1.0), ("with Fₘₐₓ = 20 N", 0.8)] {
        for q in ["φ", "dφ/dt", "d²φ/dt²"] {
            series.push(Series {
                name: format!("{q}, {case}"),
                axis: q.into(),
                unit: "rad".into(),
                values: t.iter().map(|x| a * (x * 2.0).sin()).collect(),
                t: None,
                case: Some(case.into()),
            });
        }
    }
    let h = TimeHistory {
        title: "cases".into(),
        t: t.clone(),
        series,
        hlines: vec![],
        x_label: None,
        markers: false,
        points_only: Vec::new(),
        dashed: Vec::new(),
    };
    let dir = out_dir("cases_history");
    draw_time_history(&h, &dir, "cases").unwrap();
    let svg = std::fs::read_to_string(dir.join("cases.svg")).unwrap();
    // Curves are the polylines with more points than an axis or a tick.
    let mut colours: Vec<&str> = svg
        .lines()
        .filter(|l| l.starts_with("<polyline") && l.matches(',').count() > 20)
        .filter_map(|l| l.split("stroke=\"").nth(1)?.split('"').next())
        .collect();
    assert_eq!(colours.len(), 6, "three panels of two curves");
    colours.sort();
    colours.dedup();
    assert_eq!(colours.len(), 2, "one colour per case: {colours:?}");
    // One legend, of the cases, under the title.
    assert_eq!(svg.matches("without limit").count(), 1);
}

#[test]
fn a_boundary_is_in_the_legend_only_where_the_map_crosses_it() {
    let mut m = coarse(|_| None);
    let mut costs: Vec<f64> = m.cost.iter().flatten().flatten().copied().collect();
    costs.sort_by(f64::total_cmp);
    let (lo, mid, hi) = (costs[0], costs[costs.len() / 2], costs[costs.len() - 1]);
    let label = "s = 1 (limits just met)";
    for (value, name, crosses) in [
        (mid, "boundary_crossed", true),
        (0.5 * lo, "boundary_below", false),
    ] {
        m.boundary = Some(door::figures::Boundary {
            value,
            label: label.to_owned(),
        });
        let svg = svg_of(&m, name);
        assert_eq!(
            svg.contains(label),
            crosses,
            "{name}: boundary at {value}, costs {lo}..{hi}"
        );
    }
}
