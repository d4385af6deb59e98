//! The commands of `door-opt`, one module each.
//!
//! Layers, lowest first (tests/it/module_order.rs checks them):
//! 1. `args`, `progress`, `split_values`
//! 2. `common`
//! 3. `interrupt`
//! 4. `sweep`
//! 5. `optimize`, `grid`, `singular`, `plot`, `reproduce`

pub mod args;
pub mod common;
pub mod grid;
pub mod interrupt;
pub mod optimize;
pub mod plot;
pub mod progress;
pub mod reproduce;
pub mod singular;
pub mod split_values;
pub mod sweep;
