//! The arm's motion at the optimum: a strip of frames drawn to one scale
//! (`<stem>.svg`, `<stem>.png`) and an animated SVG (`<stem>_anim.svg`).

use super::data::Mechanism;
use super::error::FigureError;
use super::mechanism::{arc, check, draw_body, draw_fixed, draw_pose, extent, pose};
use super::render::{check_stem, write_file, write_svg_png, Figure};
use super::scale::PngScale;
use super::style::*;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use std::f64::consts::PI;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// Frames shown in the strip, at most.
const MAX_PANELS: usize = 8;
const WIDTH: u32 = 880;
const ROW_PX: u32 = 250;

/// Draws the strip and the animation of `m`; returns the three paths.
pub fn draw_motion(m: &Mechanism, dir: &Path, stem: &str) -> Result<Vec<PathBuf>, FigureError> {
    draw(m, dir, stem, PngScale::ONE)
}

/// [`draw_motion`] with the strip's PNG at `scale`.
pub(crate) fn draw(
    m: &Mechanism,
    dir: &Path,
    stem: &str,
    scale: PngScale,
) -> Result<Vec<PathBuf>, FigureError> {
    check(m, stem)?;
    check_stem(stem)?;
    let mut out = write_svg_png(&Strip { m }, dir, stem, scale)?;
    let anim = dir.join(format!("{stem}_anim.svg"));
    write_file(&anim, animated_svg(m).as_bytes())?;
    out.push(anim);
    Ok(out)
}

/// Indices of up to `MAX_PANELS` frames, evenly spread, ends included.
fn shown(n: usize) -> Vec<usize> {
    let k = n.min(MAX_PANELS);
    if k <= 1 {
        return vec![0];
    }
    (0..k)
        .map(|i| ((i * (n - 1)) as f64 / (k - 1) as f64).round() as usize)
        .collect()
}

struct Strip<'a> {
    m: &'a Mechanism,
}

impl Strip<'_> {
    fn grid(&self) -> (usize, usize) {
        let k = shown(self.m.frames.len()).len();
        let rows = if k <= 4 { 1 } else { 2 };
        (rows, k.div_ceil(rows))
    }
}

impl Figure for Strip<'_> {
    fn size(&self) -> (u32, u32) {
        (WIDTH, ROW_PX * self.grid().0 as u32 + 80)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), FigureError> {
        let m = self.m;
        root.fill(&WHITE)?;
        let body = root.titled(&m.title, text(TITLE_PX))?;
        let (rows, cols) = self.grid();
        let [x0, x1, y0, y1] = extent(m, 0.08);
        let (bw_all, bh_all) = body.dim_in_pixel();
        let (panels, foot) = body.split_vertically(bh_all - 34);
        let cells = panels.split_evenly((rows, cols));
        let grey = RGBColor(150, 150, 150);
        let aspect = (x1 - x0) / (y1 - y0);
        let mut scale_px = None;
        for (cell, &i) in cells.iter().zip(&shown(m.frames.len())) {
            let f = m.frames[i];
            // The square panel sits under its caption, centred in the cell.
            let (cw, ch) = cell.dim_in_pixel();
            let (cw, ch) = (cw as i32, ch as i32);
            let (cap, pad) = (26, 8);
            let bw = ((cw - 2 * pad) as f64).min((ch - cap - 2 * pad) as f64 * aspect);
            let (bw, bh) = (bw.round() as i32, (bw / aspect).round() as i32);
            let left = (cw - bw) / 2;
            let top = cap + (ch - cap - bh) / 2;
            let caption = format!("t = {:.2} s, φ = {:.0}°", f.t, f.phi * 180.0 / PI);
            cell.draw(&Text::new(
                caption,
                (cw / 2, top - 6),
                text(NOTE_PX).pos(Pos::new(HPos::Center, VPos::Bottom)),
            ))?;
            let mut chart = ChartBuilder::on(cell)
                .margin_left(left)
                .margin_right(cw - left - bw)
                .margin_top(top)
                .margin_bottom(ch - top - bh)
                .build_cartesian_2d(x0..x1, y0..y1)?;
            chart.draw_series(std::iter::once(Rectangle::new(
                [(x0, y0), (x1, y1)],
                BLACK.mix(0.3).stroke_width(1),
            )))?;
            chart.draw_series(DashedLineSeries::new(arc(m), 6, 4, grey.stroke_width(1)))?;
            if let Some(b) = &m.body {
                let k = bw as f64 / (x1 - x0);
                draw_body(&mut chart, &pose(m, &f), b, k, PALETTE[0], (x0, x1))?;
            }
            draw_pose(
                &mut chart,
                &pose(m, &f),
                PALETTE[0],
                RGBColor(165, 165, 165),
                3,
            )?;
            draw_fixed(&mut chart, (m.base[0], m.base[1]), 4)?;
            scale_px.get_or_insert(bw as f64 / (x1 - x0));
        }
        // One scale bar for all panels, which share the scale.
        if let Some(k) = scale_px {
            let len = if x1 - x0 > 1.0 {
                0.5
            } else {
                nice_step(0.3 * (x1 - x0))
            };
            let (bx1, by) = (bw_all as i32 - 30, 14);
            let bx0 = bx1 - (len * k).round() as i32;
            foot.draw(&PathElement::new(
                vec![(bx0, by), (bx1, by)],
                BLACK.stroke_width(3),
            ))?;
            foot.draw(&Text::new(
                format!("{} m (all panels to scale)", fmt_num(len)),
                (bx0 - 10, by),
                text(TICK_PX).pos(Pos::new(HPos::Right, VPos::Center)),
            ))?;
        }
        Ok(())
    }
}

/// A looping SMIL animation at real time: door, links and joints move
/// through every frame; a bar at the bottom shows elapsed time.
pub(crate) fn animated_svg(m: &Mechanism) -> String {
    let (w, h) = (800.0, 640.0);
    let [x0, x1, y0, y1] = extent(m, 0.1);
    let (top, bottom_bar) = (50.0, 60.0);
    let s = ((w - 40.0) / (x1 - x0)).min((h - top - bottom_bar) / (y1 - y0));
    let ox = 0.5 * (w - s * (x1 - x0));
    let px = |p: (f64, f64)| (ox + s * (p.0 - x0), top + s * (y1 - p.1));
    let t_first = m.frames[0].t;
    let dur = (m.frames[m.frames.len() - 1].t - t_first).max(1e-3);
    let key_times: Vec<String> = m
        .frames
        .iter()
        .map(|f| format!("{:.5}", ((f.t - t_first) / dur).clamp(0.0, 1.0)))
        .collect();
    // SMIL needs strictly increasing key times from 0 to 1, so fall back
    // to even spacing if the frame times are not.
    let increasing = m.frames.windows(2).all(|w| w[1].t > w[0].t) && m.frames.len() > 1;
    let key_times = if increasing {
        key_times.join(";")
    } else {
        let n = m.frames.len().max(2) - 1;
        (0..=n)
            .map(|k| format!("{:.5}", k as f64 / n as f64))
            .collect::<Vec<_>>()
            .join(";")
    };
    let poses: Vec<_> = m.frames.iter().map(|f| pose(m, f)).collect();
    let track = |get: &dyn Fn(&super::mechanism::Pose) -> (f64, f64), coord: usize| {
        let vals: Vec<String> = poses
            .iter()
            .map(|p| {
                let q = px(get(p));
                format!("{:.2}", if coord == 0 { q.0 } else { q.1 })
            })
            .collect();
        // A single frame still needs two values to animate.
        if vals.len() == 1 {
            format!("{0};{0}", vals[0])
        } else {
            vals.join(";")
        }
    };
    let anim = |attr: &str, values: String| {
        format!(
            r#"<animate attributeName="{attr}" values="{values}" keyTimes="{key_times}" dur="{dur:.3}s" repeatCount="indefinite" calcMode="linear"/>"#
        )
    };
    let (hx, hy) = px((0.0, 0.0));
    let (bx, by) = px((m.base[0], m.base[1]));
    let p0 = poses[0];
    let (e0, k0) = (px(p0.elbow), px(p0.knob));
    // Link 2 ends at the wrist of a three-link arm, at the hand otherwise.
    let tip = |p: &super::mechanism::Pose| p.wrist.unwrap_or(p.hand);
    let a0 = px(tip(&p0));
    let mut svg = String::new();
    let _ = write!(
        svg,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}" font-family="sans-serif">
<rect width="100%" height="100%" fill="white"/>
<text x="{cx}" y="32" font-size="22" text-anchor="middle">{title} (animated, real time, T = {dur:.2} s)</text>
"#,
        cx = w / 2.0,
        title = xml_escape(&m.title),
    );
    let arc_pts: Vec<String> = arc(m)
        .into_iter()
        .map(|p| {
            let q = px(p);
            format!("{:.2},{:.2}", q.0, q.1)
        })
        .collect();
    let _ = writeln!(
        svg,
        r#"<polyline points="{}" fill="none" stroke="rgb(150,150,150)" stroke-width="2" stroke-dasharray="8 5"/>"#,
        arc_pts.join(" ")
    );
    let _ = writeln!(
        svg,
        r#"<line x1="{hx:.2}" y1="{hy:.2}" x2="{:.2}" y2="{:.2}" stroke="rgb(165,165,165)" stroke-width="10" stroke-linecap="round">{}{}</line>"#,
        k0.0,
        k0.1,
        anim("x2", track(&|p| p.knob, 0)),
        anim("y2", track(&|p| p.knob, 1))
    );
    let blue = "rgb(31,119,180)";
    let _ = writeln!(
        svg,
        r#"<line x1="{bx:.2}" y1="{by:.2}" x2="{:.2}" y2="{:.2}" stroke="{blue}" stroke-width="6" stroke-linecap="round">{}{}</line>"#,
        e0.0,
        e0.1,
        anim("x2", track(&|p| p.elbow, 0)),
        anim("y2", track(&|p| p.elbow, 1))
    );
    let _ = writeln!(
        svg,
        r#"<line x1="{:.2}" y1="{:.2}" x2="{:.2}" y2="{:.2}" stroke="{blue}" stroke-width="6" stroke-linecap="round">{}{}{}{}</line>"#,
        e0.0,
        e0.1,
        a0.0,
        a0.1,
        anim("x1", track(&|p| p.elbow, 0)),
        anim("y1", track(&|p| p.elbow, 1)),
        anim("x2", track(&tip, 0)),
        anim("y2", track(&tip, 1))
    );
    type Get<'a> = &'a dyn Fn(&super::mechanism::Pose) -> (f64, f64);
    let mut joints: Vec<((f64, f64), Get<'_>)> =
        vec![(e0, &|p: &super::mechanism::Pose| p.elbow), (a0, &tip)];
    let hand = |p: &super::mechanism::Pose| p.hand;
    if p0.wrist.is_some() {
        let h0 = px(p0.hand);
        let _ = writeln!(
            svg,
            r#"<line x1="{:.2}" y1="{:.2}" x2="{:.2}" y2="{:.2}" stroke="{blue}" stroke-width="6" stroke-linecap="round">{}{}{}{}</line>"#,
            a0.0,
            a0.1,
            h0.0,
            h0.1,
            anim("x1", track(&tip, 0)),
            anim("y1", track(&tip, 1)),
            anim("x2", track(&hand, 0)),
            anim("y2", track(&hand, 1))
        );
        joints.push((h0, &hand));
    }
    for (q, get) in joints {
        let _ = writeln!(
            svg,
            r#"<circle cx="{:.2}" cy="{:.2}" r="6" fill="white" stroke="{blue}" stroke-width="2">{}{}</circle>"#,
            q.0,
            q.1,
            anim("cx", track(get, 0)),
            anim("cy", track(get, 1))
        );
    }
    let _ = writeln!(
        svg,
        r#"<circle cx="{hx:.2}" cy="{hy:.2}" r="6" fill="black"/><text x="{:.2}" y="{:.2}" font-size="16">hinge</text>"#,
        hx + 10.0,
        hy - 12.0
    );
    let _ = writeln!(
        svg,
        r#"<rect x="{:.2}" y="{:.2}" width="14" height="14" fill="black"/><text x="{:.2}" y="{:.2}" font-size="16">{} ({:.3}, {:.3})</text>"#,
        bx - 7.0,
        by - 7.0,
        bx + 12.0,
        by + 22.0,
        xml_escape(&m.base_label),
        m.base[0],
        m.base[1]
    );
    let (bar_y, bar_w) = (h - 30.0, w - 200.0);
    let _ = writeln!(
        svg,
        r#"<rect x="100" y="{bar_y}" width="{bar_w}" height="10" fill="none" stroke="black"/><rect x="100" y="{bar_y}" width="0" height="10" fill="{blue}"><animate attributeName="width" values="0;{bar_w}" dur="{dur:.3}s" repeatCount="indefinite"/></rect>"#
    );
    let _ = writeln!(
        svg,
        r#"<text x="90" y="{:.1}" font-size="16" text-anchor="end">t = {}</text><text x="{:.1}" y="{:.1}" font-size="16">{} s</text>"#,
        bar_y + 10.0,
        fmt_num(t_first),
        110.0 + bar_w,
        bar_y + 10.0,
        fmt_num(t_first + dur)
    );
    svg.push_str("</svg>\n");
    svg
}

fn xml_escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}
