//! The commands of `door-opt`, one module each.
//!
//! Layers, lowest first (tests/it/module_order.rs checks them):
//! 1. `args`, `progress`
//! 2. `common`
//! 3. `sweep`
//! 4. `optimize`, `grid`, `singular`, `plot`, `reproduce`

pub mod args;
pub mod common;
pub mod grid;
pub mod optimize;
pub mod plot;
pub mod progress;
pub mod reproduce;
pub mod singular;
pub mod sweep;
