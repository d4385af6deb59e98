//! PNG from a figure's SVG text: resvg renders it anti-aliased at a scale,
//! with the bundled DejaVu Sans as the only font (no system font is read).

use super::font::DEJAVU_SANS;
use resvg::{tiny_skia, usvg};
use std::sync::{Arc, OnceLock};

/// Family name of the bundled font, as its name table gives it.
const BUNDLED_FAMILY: &str = "DejaVu Sans";

/// A font database holding only the bundled font, which also stands in
/// for the generic families the SVG names ("sans-serif").
fn fonts() -> Arc<usvg::fontdb::Database> {
    static DB: OnceLock<Arc<usvg::fontdb::Database>> = OnceLock::new();
    DB.get_or_init(|| {
        let mut db = usvg::fontdb::Database::new();
        db.load_font_data(DEJAVU_SANS.to_vec());
        db.set_sans_serif_family(BUNDLED_FAMILY);
        db.set_serif_family(BUNDLED_FAMILY);
        db.set_monospace_family(BUNDLED_FAMILY);
        Arc::new(db)
    })
    .clone()
}

/// Why the SVG could not be rasterised (our own SVG, so a bug if it happens).
#[derive(Debug, thiserror::Error)]
pub enum RasterError {
    #[error("parsing the SVG: {0}")]
    Parse(#[from] usvg::Error),
    #[error("a {0}×{1} pixel image cannot be allocated")]
    Size(u32, u32),
    #[error("encoding the PNG: {0}")]
    Encode(#[from] png::EncodingError),
}

/// `svg` rendered at `scale` (1 = one pixel per SVG unit) on white, as an
/// 8-bit RGB PNG.
pub(crate) fn svg_to_png(svg: &str, scale: f64) -> Result<Vec<u8>, RasterError> {
    let opt = usvg::Options {
        font_family: BUNDLED_FAMILY.to_owned(),
        fontdb: fonts(),
        ..usvg::Options::default()
    };
    let tree = usvg::Tree::from_str(svg, &opt)?;
    let size = tree.size();
    let w = (f64::from(size.width()) * scale).round() as u32;
    let h = (f64::from(size.height()) * scale).round() as u32;
    let mut pixmap = tiny_skia::Pixmap::new(w, h).ok_or(RasterError::Size(w, h))?;
    pixmap.fill(tiny_skia::Color::WHITE);
    let s = scale as f32;
    resvg::render(
        &tree,
        tiny_skia::Transform::from_scale(s, s),
        &mut pixmap.as_mut(),
    );
    // The pixmap is opaque (white underneath), so premultiplied RGBA is
    // plain RGBA and the alpha byte can be dropped.
    let rgb: Vec<u8> = pixmap
        .data()
        .chunks_exact(4)
        .flat_map(|p| [p[0], p[1], p[2]])
        .collect();
    Ok(encode_rgb(&rgb, (w, h))?)
}

fn encode_rgb(rgb: &[u8], (w, h): (u32, u32)) -> Result<Vec<u8>, png::EncodingError> {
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
