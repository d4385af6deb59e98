//! Figures of the paper, drawn with plotters from plain data (`data`) into
//! `DIR/<stem>.svg` and `DIR/<stem>.png`; `draw_all` is the entry point.

mod contour_map;
pub mod data;
mod font;
mod history;
pub mod isolines;
mod mechanism;
mod motion;
mod render;
mod style;

pub use contour_map::draw_cost_map;
pub use data::{CellStatus, CostMap, FigureSet, Frame, HLine, Mechanism, Series, TimeHistory};
pub use history::draw_time_history;
pub use mechanism::draw_mechanism;
pub use motion::draw_motion;

use std::path::{Path, PathBuf};

/// Why a figure could not be drawn or written.
#[derive(Debug, thiserror::Error)]
pub enum FigureError {
    /// The data do not describe a drawable figure (names the figure and field).
    #[error("figure {stem}: {reason}")]
    InvalidData { stem: String, reason: String },
    /// Plotters failed while drawing.
    #[error("drawing failed: {0}")]
    Draw(String),
    /// The bundled font could not be registered.
    #[error("the bundled font could not be registered")]
    Font,
    #[error("encoding {path}: {source}")]
    Png {
        path: PathBuf,
        source: png::EncodingError,
    },
    #[error("writing {path}: {source}")]
    Io {
        path: PathBuf,
        source: std::io::Error,
    },
}

impl<E: std::error::Error + Send + Sync> From<plotters::drawing::DrawingAreaErrorKind<E>>
    for FigureError
{
    fn from(e: plotters::drawing::DrawingAreaErrorKind<E>) -> Self {
        FigureError::Draw(e.to_string())
    }
}

/// Draws every figure of `set` into `dir` (created if missing) and returns
/// the written paths in order: maps, histories, mechanisms, motions.
pub fn draw_all(set: &FigureSet, dir: &Path) -> Result<Vec<PathBuf>, FigureError> {
    let mut written = Vec::new();
    for (stem, map) in &set.maps {
        written.extend(draw_cost_map(map, dir, stem)?);
    }
    for (stem, history) in &set.histories {
        written.extend(draw_time_history(history, dir, stem)?);
    }
    for (stem, mechanism) in &set.mechanisms {
        written.extend(draw_mechanism(mechanism, dir, stem)?);
    }
    for (stem, motion) in &set.motions {
        written.extend(draw_motion(motion, dir, stem)?);
    }
    Ok(written)
}
