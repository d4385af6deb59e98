//! The commands of `door-opt`, one module each.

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
pub mod three_link;
