//! The bundled font: DejaVu Sans (Bitstream Vera licence, see
//! `assets/fonts/LICENSE-DejaVu.txt`), registered once with plotters.

use plotters::style::{register_font, FontStyle};
use std::sync::OnceLock;

/// Family name the figures ask for. SVG output names it as is, so a viewer
/// uses its own sans-serif; PNGs are rendered with the bundled TTF.
pub const FAMILY: &str = "sans-serif";

pub(crate) static DEJAVU_SANS: &[u8] = include_bytes!("../../assets/fonts/DejaVuSans.ttf");

/// Registers the bundled font for every style; cheap after the first call.
/// Plotters measures text with it for SVG too, so call before any drawing.
pub fn ensure_registered() -> bool {
    static DONE: OnceLock<bool> = OnceLock::new();
    *DONE.get_or_init(|| {
        [
            FontStyle::Normal,
            FontStyle::Bold,
            FontStyle::Italic,
            FontStyle::Oblique,
        ]
        .into_iter()
        .all(|style| register_font(FAMILY, style, DEJAVU_SANS).is_ok())
    })
}
