//! Where a mobile robot with a two-link arm should park to pull a door
//! open, and how it should move the door, so that ∫‖τ‖² dt is smallest.
//!
//! The pipeline, one module per stage: a params file (`door-params`) →
//! [`dynamics`] (the generated evaluators behind the hot-loop [`dynamics::Kernel`]
//! and the Sec. VI [`dynamics::Mechanics`], the hand-written baseline,
//! reachability) → [`motion`] (splines, subspaces, quadrature nodes) →
//! [`cost`] (J and its gradient, with the per-node [`limits`]) → [`solve`]
//! (the motion at one base: one quasi-Newton loop, barrier stages under a
//! limit) → [`base`] (one base end to end, its status and histories) →
//! [`search`] (grids, coarse-to-fine, refinement) → [`reproduce`] and the
//! CLI, drawn by [`figures`]. [`singular`] is Sec. VI.
//!
//! Layers, lowest first: a module uses only modules on lower layers
//! (`tests/it/module_order.rs` checks it, and that no two files of one
//! folder use each other).
//! 1. `text`, `io`, `numerics`
//! 2. `dynamics`, `figures`, `nlink`
//! 3. `motion`, `singular`, `geometry`
//! 4. `limits`
//! 5. `cost`
//! 6. `solve`
//! 7. `base`
//! 8. `search`
//! 9. `sweep`
//! 10. `reproduce`

pub mod base;
pub mod cost;
pub mod dynamics;
pub mod figures;
pub mod geometry;
pub mod io;
pub mod limits;
pub mod motion;
pub mod nlink;
pub mod numerics;
pub mod reproduce;
pub mod search;
pub mod singular;
pub mod solve;
pub mod sweep;
pub mod text;

pub use door_params as params;
