//! Where to park: the grid search over base locations (Sec. IV-B), the
//! paper's coarse-to-fine pair of grids, and the continuous refinement of
//! the best grid point; and a grid's summary as JSON. A grid's rows are
//! handed over in order as they finish (`in_order`), and its run time is
//! estimated before it starts (`estimate`).

pub mod coarse_to_fine;
pub mod estimate;
pub mod grid;
mod in_order;
pub mod json;
pub mod refine;
pub mod summary;

pub use coarse_to_fine::{best_on_edge, coarse_to_fine, fine_around, fine_spec, FOLLOW_MOVES};
pub use grid::{
    solve_grid, solve_grid_continued, solve_row_range, solve_rows, solve_rows_watched, GridError,
    GridOptions, GridResult, GridSpec, Watch, LARGE_GRID,
};
pub use json::grid_json;
pub use refine::{refine, RefineOptions, RefineStop, Refined};
pub use summary::{GridBest, GridSummary};
