//! Symbolic derivation of the arm–door dynamics and emission of
//! branch-free Rust evaluators into `generated/`.

pub mod params;
