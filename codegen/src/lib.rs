//! Symbolic derivation of the arm–door dynamics and emission of
//! branch-free Rust evaluators into `generated/`.
//!
//! The pipeline, one module per stage: [`params`] (model files) →
//! [`derive`] (mechanism → expressions, in the [`expr`] arena with the
//! [`simplify`]ing constructors, [`diff`]erentiation and the [`poly`]
//! normal form) → [`kernel`] (the fused hot-loop evaluator) → [`model`]
//! (folding parameters) → [`cse`] (straight-line code, op counts) →
//! [`emit`] / [`emit_crate`] (Rust source) → [`generate`] (all files).

pub mod cse;
pub mod derive;
pub mod diff;
pub mod emit;
pub mod emit_crate;
pub mod expr;
pub mod generate;
pub mod kernel;
pub mod model;
pub mod params;
pub mod poly;
pub mod simplify;
