//! Figures of the paper, drawn with plotters from plain data (`data`) into
//! `DIR/<stem>.svg` and rendered from it into `DIR/<stem>.png`; `draw_all_at`
//! is the entry point.

pub mod colour_scale;
mod cost_map;
pub mod data;
mod error;
mod font;
mod history;
pub mod isolines;
pub mod labels;
mod mechanism;
mod motion;
mod raster;
mod render;
pub mod scale;
mod style;

pub use cost_map::{
    cost_map_layout, door_outline, draw_cost_map, DoorOutline, Label, LabelKind, MapLayout, Mark,
    MarkKind, Polyline,
};
pub use data::{
    BodyShapes, Boundary, CellStatus, CostMap, Door, FigureSet, Frame, HLine, Mechanism, Series,
    TimeHistory,
};
pub use error::FigureError;
pub use history::draw_time_history;
pub use mechanism::draw_mechanism;
pub use motion::draw_motion;
pub use raster::RasterError;
pub use scale::PngScale;

use rayon::prelude::*;

use std::path::{Path, PathBuf};

/// [`draw_all_at`] with PNGs at one pixel per SVG unit.
pub fn draw_all(set: &FigureSet, dir: &Path) -> Result<Vec<PathBuf>, FigureError> {
    draw_all_at(set, dir, PngScale::ONE)
}

/// Draws every figure of `set` into `dir` (created if missing), PNGs at
/// `scale` pixels per SVG unit, and returns the written paths in order:
/// maps, histories, mechanisms, motions.
pub fn draw_all_at(
    set: &FigureSet,
    dir: &Path,
    scale: PngScale,
) -> Result<Vec<PathBuf>, FigureError> {
    // Each figure is drawn on its own (rayon, in the set's order).
    type Draw<'a> = Box<dyn Fn() -> Result<Vec<PathBuf>, FigureError> + Send + Sync + 'a>;
    let mut jobs: Vec<Draw<'_>> = Vec::new();
    for (stem, map) in &set.maps {
        jobs.push(Box::new(move || cost_map::draw(map, dir, stem, scale)));
    }
    for (stem, history) in &set.histories {
        jobs.push(Box::new(move || history::draw(history, dir, stem, scale)));
    }
    for (stem, mechanism) in &set.mechanisms {
        jobs.push(Box::new(move || {
            mechanism::draw(mechanism, dir, stem, scale)
        }));
    }
    for (stem, motion) in &set.motions {
        jobs.push(Box::new(move || motion::draw(motion, dir, stem, scale)));
    }
    let drawn: Vec<_> = jobs.par_iter().map(|draw| draw()).collect();
    let mut written = Vec::new();
    for files in drawn {
        written.extend(files?);
    }
    Ok(written)
}
