//! The commands of `door-opt`, one module each.
//!
//! Layers, lowest first (tests/it/module_order.rs checks them):
//! 1. `args`, `progress`, `split_values`
//! 2. `common`
//! 3. `interrupt`, `outputs`
//! 4. `sweep_report`
//! 5. `sweep`
//! 6. `optimize`, `grid`, `singular`, `plot`, `reproduce`

pub mod args;
pub mod common;
pub mod grid;
pub mod interrupt;
pub mod optimize;
pub mod outputs;
pub mod plot;
pub mod progress;
pub mod reproduce;
pub mod singular;
pub mod split_values;
pub mod sweep;
pub mod sweep_report;
