//! Everything a cost map places, in canvas units, worked out before any
//! drawing: the markers, the door, the labels (kept clear of each other
//! and of what they mark), the clipped cells and the legend.

use super::super::colour_scale::ColourScale;
use super::super::data::{CellStatus, CostMap};
use super::super::labels::{around, Placer, PxBox};
use super::super::style::{decimals_for, fmt_num, measure, NOTE_PX};
use super::cells::{cell, Cell, STATUSES};
use super::contours::{isolines_px, label_spots, Isoline};
use super::door::{door_outline, DoorOutline};
use super::geometry::Geometry;

/// Text size of the isoline labels.
pub(super) const ISOLINE_PX: f64 = 14.0;
/// Isoline pieces at least this long (SVG units) get a label of their own.
const LONG_PIECE: f64 = 150.0;
/// Labels of one isoline level, at most.
const MAX_ISOLINE_LABELS: usize = 3;
/// Half-size of the optimum's and S's markers.
pub(super) const MARK_R: i32 = 7;

/// What a marker stands for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MarkKind {
    Optimum,
    /// A second base named beside the optimum.
    Other,
    Singular,
    Hinge,
}

/// A marker and the box it covers.
#[derive(Clone, Debug, PartialEq)]
pub struct Mark {
    pub kind: MarkKind,
    pub at: (i32, i32),
    pub rect: PxBox,
}

/// What a label names.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LabelKind {
    /// The optimum or S (with a leader line when set apart).
    Mark,
    /// The value of an isoline.
    Isoline,
}

/// A placed label: its text and the box it covers (background included).
#[derive(Clone, Debug, PartialEq)]
pub struct Label {
    pub kind: LabelKind,
    pub text: String,
    pub rect: PxBox,
    pub leader: Option<[(i32, i32); 2]>,
}

/// A legend entry under the colour bar.
#[derive(Clone, Debug, PartialEq)]
pub(super) enum Swatch {
    Status(CellStatus),
    Clipped,
    Door,
    Knob,
    Hinge,
    Boundary,
    Wall,
    Sector,
    Footprint,
}

/// The placed parts of one cost map.
#[derive(Clone, Debug)]
pub struct MapLayout {
    /// The plot box on the canvas [x0, y0, x1, y1].
    pub plot: PxBox,
    pub marks: Vec<Mark>,
    pub labels: Vec<Label>,
    /// Boxes no label may cover besides the marks: the door's lines.
    pub obstacles: Vec<PxBox>,
    /// Cells (ix, iy) above the colour scale, drawn in its top colour and marked.
    pub clipped: Vec<(usize, usize)>,
    /// Costs of the isolines (the colour bar's ticks).
    pub levels: Vec<f64>,
    /// The door inside the window, in data coordinates [m].
    pub door: DoorOutline,
    pub(super) isolines: Vec<Isoline>,
    /// The bold level, if any.
    pub(super) boundary: Vec<Isoline>,
    pub(super) legend: Vec<(Swatch, String)>,
}

impl MapLayout {
    pub(super) fn new(map: &CostMap, scale: &ColourScale, g: &Geometry) -> Self {
        let (nx, ny) = (map.x.len(), map.y.len());
        let clipped: Vec<(usize, usize)> = (0..ny)
            .flat_map(|iy| (0..nx).map(move |ix| (ix, iy)))
            .filter(|&(ix, iy)| cell(map, scale, ix, iy) == Cell::Clipped)
            .collect();
        let door = map
            .door
            .map(|d| door_outline(&d, g.window))
            .unwrap_or_default();

        let [p0, q0, p1, q1] = g.plot;
        let mut placer = Placer::new([p0 + 2, q0 + 2, p1 - 2, q1 - 2]);
        let mut marks = Vec::new();
        if let Some(h) = door.hinge {
            marks.push(mark(MarkKind::Hinge, g.pt(h.0, h.1), 6));
        }
        let mut named = Vec::new();
        let d = decimals_for(map.x[1] - map.x[0]).max(decimals_for(map.y[1] - map.y[0]));
        if let Some(s) = map.singular_location {
            if g.contains(s[0], s[1]) {
                marks.push(mark(MarkKind::Singular, g.pt(s[0], s[1]), MARK_R + 2));
                named.push((
                    marks.len() - 1,
                    format!("S ({:.*}, {:.*})", d + 1, s[0], d + 1, s[1]),
                ));
            }
        }
        let o = map.optimum;
        marks.push(mark(MarkKind::Optimum, g.pt(o[0], o[1]), MARK_R + 2));
        named.push((
            marks.len() - 1,
            format!(
                "{} ({:.*}, {:.*})",
                map.optimum_label.as_deref().unwrap_or("optimum"),
                d,
                o[0],
                d,
                o[1]
            ),
        ));
        if let Some((p, label)) = &map.other {
            if g.contains(p[0], p[1]) {
                marks.push(mark(MarkKind::Other, g.pt(p[0], p[1]), MARK_R + 2));
                named.push((
                    marks.len() - 1,
                    format!("{label} ({:.*}, {:.*})", d + 2, p[0], d + 2, p[1]),
                ));
            }
        }
        for m in &marks {
            placer.block(m.rect);
        }
        let mut obstacles = Vec::new();
        for line in door.closed.iter().chain(&door.open) {
            let px: Vec<(i32, i32)> = line.iter().map(|&(x, y)| g.pt(x, y)).collect();
            obstacles.extend(along(&px, 5));
        }
        for b in &obstacles {
            placer.block(*b);
        }

        let mut labels = Vec::new();
        // The optimum first: it is what the figure is about.
        named.sort_by_key(|(i, _)| marks[*i].kind != MarkKind::Optimum);
        for (i, text) in named {
            let (w, h) = measure(&text, NOTE_PX);
            let size = (w + 8, h + 6);
            if let Some(p) = placer.place_near(marks[i].at, size, MARK_R + 4) {
                labels.push(Label {
                    kind: LabelKind::Mark,
                    text,
                    rect: p.rect,
                    leader: p.leader,
                });
            }
        }

        let levels = scale.ticks();
        let isolines = isolines_px(map, scale, g, &levels);
        for line in &isolines {
            let text = fmt_num(line.value);
            let (w, h) = measure(&text, ISOLINE_PX);
            let size = (w + 6, h + 2);
            let pieces = label_spots(line, size.0);
            // The level's first label on whichever piece has room, longest
            // first; then one on each other long piece, so that a level
            // split by non-ok cells is named on each side.
            let first = pieces
                .iter()
                .enumerate()
                .find_map(|(i, (_, spots))| Some((i, placer.place_on(spots, size)?)));
            let Some((first, rect)) = first else { continue };
            let mut rects = vec![rect];
            for (i, (len, spots)) in pieces.iter().enumerate() {
                if i != first && *len >= LONG_PIECE && rects.len() < MAX_ISOLINE_LABELS {
                    rects.extend(placer.place_on(spots, size));
                }
            }
            labels.extend(rects.into_iter().map(|rect| Label {
                kind: LabelKind::Isoline,
                text: text.clone(),
                rect,
                leader: None,
            }));
        }

        let mut legend: Vec<(Swatch, String)> = STATUSES
            .into_iter()
            .filter(|s| has_status(map, scale, *s))
            .map(|s| (Swatch::Status(s), super::cells::look(s).name.to_owned()))
            .collect();
        if !clipped.is_empty() {
            let top = scale.ends().1;
            legend.push((
                Swatch::Clipped,
                format!("{} ≥ {} (clipped)", map.cost_label, fmt_sig(top)),
            ));
        }
        if !(door.closed.is_empty() && door.open.is_empty()) {
            let deg = map.door.map_or(0.0, |d| d.final_angle.to_degrees());
            legend.push((
                Swatch::Door,
                format!("door, φ = 0° and {}°", fmt_num((deg * 10.0).round() / 10.0)),
            ));
        }
        if !door.arc.is_empty() {
            legend.push((Swatch::Knob, "knob path".to_owned()));
        }
        if door.hinge.is_some() {
            legend.push((Swatch::Hinge, "hinge".to_owned()));
        }
        if !door.sector.is_empty() {
            legend.push((Swatch::Sector, "the leaf's swept sector".to_owned()));
        }
        if !door.wall.is_empty() {
            legend.push((Swatch::Wall, "wall".to_owned()));
        }
        if map.door.and_then(|d| d.footprint).is_some() {
            legend.push((Swatch::Footprint, "the robot's footprint".to_owned()));
        }
        let boundary = match &map.boundary {
            Some(b) => {
                // Named only where the map crosses it.
                let lines = isolines_px(map, scale, g, &[b.value]);
                if lines.iter().any(|l| !l.pieces.is_empty()) {
                    legend.push((Swatch::Boundary, b.label.clone()));
                }
                lines
            }
            None => Vec::new(),
        };

        Self {
            plot: g.plot,
            marks,
            labels,
            obstacles,
            clipped,
            levels,
            door,
            isolines,
            boundary,
            legend,
        }
    }
}

fn mark(kind: MarkKind, at: (i32, i32), r: i32) -> Mark {
    Mark {
        kind,
        at,
        rect: around(at, r),
    }
}

/// Whether any cell shows status `s` (an ok cell without a cost shows failed).
fn has_status(map: &CostMap, scale: &ColourScale, s: CellStatus) -> bool {
    (0..map.y.len())
        .any(|iy| (0..map.x.len()).any(|ix| cell(map, scale, ix, iy) == Cell::Status(s)))
}

/// Boxes of half-width `r` every `r` units along a polyline.
fn along(line: &[(i32, i32)], r: i32) -> Vec<PxBox> {
    let mut out = Vec::new();
    for w in line.windows(2) {
        let (a, b) = (w[0], w[1]);
        let len = ((b.0 - a.0) as f64).hypot((b.1 - a.1) as f64);
        let n = (len / r as f64).ceil().max(1.0) as i32;
        for k in 0..=n {
            let t = k as f64 / n as f64;
            let p = (
                a.0 + ((b.0 - a.0) as f64 * t).round() as i32,
                a.1 + ((b.1 - a.1) as f64 * t).round() as i32,
            );
            out.push(around(p, r));
        }
    }
    out
}

/// Three significant digits, for the ends of the colour bar.
pub(super) fn fmt_sig(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return fmt_num(v);
    }
    let e = v.abs().log10().floor() as i32;
    let d = (2 - e).clamp(0, 6) as usize;
    fmt_num(format!("{v:.d$}").parse().unwrap_or(v))
}
