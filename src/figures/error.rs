//! Why a figure could not be drawn or written: one error for every figure.

use std::path::PathBuf;

use super::raster::RasterError;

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
    // The causes are fields named `error`, not `source`: they are part of
    // the message, so an error chain does not print them twice.
    #[error("rendering {path}: {error}")]
    Png { path: PathBuf, error: RasterError },
    #[error("writing {path}: {error}")]
    Io {
        path: PathBuf,
        error: std::io::Error,
    },
}

impl<E: std::error::Error + Send + Sync> From<plotters::drawing::DrawingAreaErrorKind<E>>
    for FigureError
{
    fn from(e: plotters::drawing::DrawingAreaErrorKind<E>) -> Self {
        FigureError::Draw(e.to_string())
    }
}
