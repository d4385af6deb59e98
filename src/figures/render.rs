//! One figure, two files: draws a `Figure` to SVG text with plotters, then
//! renders that SVG to PNG with resvg (`raster`), each written atomically.

use super::error::FigureError;
use super::font;
use super::raster::svg_to_png;
use super::scale::PngScale;
use crate::io::write_atomic;
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::{Path, PathBuf};

/// A drawing that can target any plotters backend.
pub(crate) trait Figure {
    /// Canvas size in SVG user units (PNG pixels at scale 1).
    fn size(&self) -> (u32, u32);
    /// Drawing units per SVG unit: plotters draws at whole drawing units,
    /// so a figure of smooth curves draws at a multiple of its size, and
    /// its SVG declares the nominal size over that finer viewBox.
    fn oversample(&self) -> u32 {
        1
    }
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), FigureError>;
}

/// Rejects stems that would write outside `dir` or name no file.
pub(crate) fn check_stem(stem: &str) -> Result<(), FigureError> {
    if stem.is_empty() || stem.contains(['/', '\\']) || stem.starts_with('.') {
        return Err(FigureError::InvalidData {
            stem: stem.to_string(),
            reason: "file stem must be a plain, non-hidden file name".into(),
        });
    }
    Ok(())
}

/// The figure as SVG text.
pub(crate) fn svg_text(fig: &impl Figure) -> Result<String, FigureError> {
    if !font::ensure_registered() {
        return Err(FigureError::Font);
    }
    let (w, h) = fig.size();
    let k = fig.oversample().max(1);
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (w * k, h * k)).into_drawing_area();
        fig.draw(&root)?;
        root.present()?;
    }
    if k > 1 {
        // Plotters opens with `<svg width=".." height=".." viewBox="0 0 .. ..">`
        // at the drawing size; the width and height become the nominal size.
        let drawn = format!("<svg width=\"{}\" height=\"{}\" ", w * k, h * k);
        let nominal = format!("<svg width=\"{w}\" height=\"{h}\" ");
        if !svg.starts_with(&drawn) {
            return Err(FigureError::Draw(
                "plotters' SVG header is not the expected one".into(),
            ));
        }
        svg.replace_range(..drawn.len(), &nominal);
    }
    Ok(svg)
}

/// Writes `dir/<stem>.svg` and, rendered from it, `dir/<stem>.png`, so
/// the two always show the same drawing.
pub(crate) fn write_svg_png(
    fig: &impl Figure,
    dir: &Path,
    stem: &str,
    scale: PngScale,
) -> Result<Vec<PathBuf>, FigureError> {
    check_stem(stem)?;
    let svg = svg_text(fig)?;
    let svg_path = dir.join(format!("{stem}.svg"));
    write_file(&svg_path, svg.as_bytes())?;
    let png_path = dir.join(format!("{stem}.png"));
    let bytes = svg_to_png(&svg, scale.get()).map_err(|error| FigureError::Png {
        path: png_path.clone(),
        error,
    })?;
    write_file(&png_path, &bytes)?;
    Ok(vec![svg_path, png_path])
}

pub(crate) fn write_file(path: &Path, bytes: &[u8]) -> Result<(), FigureError> {
    write_atomic(path, bytes).map_err(|error| FigureError::Io {
        path: path.to_path_buf(),
        error,
    })
}
