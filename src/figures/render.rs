//! One figure, two files: renders a `Figure` to SVG (as text) and to PNG
//! (an in-memory RGB buffer encoded with `png`), each written atomically.

use super::{font, FigureError};
use crate::io::write_atomic;
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::{Path, PathBuf};

/// A drawing that can target any plotters backend.
pub(crate) trait Figure {
    /// Canvas size in pixels (SVG user units).
    fn size(&self) -> (u32, u32);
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

/// Writes `dir/<stem>.svg` and `dir/<stem>.png`.
pub(crate) fn write_svg_png(
    fig: &impl Figure,
    dir: &Path,
    stem: &str,
) -> Result<Vec<PathBuf>, FigureError> {
    check_stem(stem)?;
    if !font::ensure_registered() {
        return Err(FigureError::Font);
    }
    let size = fig.size();

    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, size).into_drawing_area();
        fig.draw(&root)?;
        root.present()?;
    }
    let svg_path = dir.join(format!("{stem}.svg"));
    write_file(&svg_path, svg.as_bytes())?;

    let mut rgb = vec![0u8; size.0 as usize * size.1 as usize * 3];
    {
        let root = BitMapBackend::with_buffer(&mut rgb, size).into_drawing_area();
        fig.draw(&root)?;
        root.present()?;
    }
    let png_path = dir.join(format!("{stem}.png"));
    let bytes = encode_png(&rgb, size).map_err(|source| FigureError::Png {
        path: png_path.clone(),
        source,
    })?;
    write_file(&png_path, &bytes)?;
    Ok(vec![svg_path, png_path])
}

pub(crate) fn write_file(path: &Path, bytes: &[u8]) -> Result<(), FigureError> {
    write_atomic(path, bytes).map_err(|source| FigureError::Io {
        path: path.to_path_buf(),
        source,
    })
}

fn encode_png(rgb: &[u8], (w, h): (u32, u32)) -> Result<Vec<u8>, png::EncodingError> {
    let mut out = Vec::new();
    let mut enc = png::Encoder::new(&mut out, w, h);
    enc.set_color(png::ColorType::Rgb);
    enc.set_depth(png::BitDepth::Eight);
    enc.set_compression(png::Compression::Best);
    let mut writer = enc.write_header()?;
    writer.write_image_data(rgb)?;
    writer.finish()?;
    Ok(out)
}
