//! Sec. VI: the singular location S and what happens there. [`degenerate`]
//! checks (20)–(21) at the stretched arm (VI-A), [`energy`] tabulates the
//! work of a bounded torque (VI-B), and [`report`] puts them together
//! (the limit of τ and F at a stretched end at rest is
//! [`crate::dynamics::one_sided`]).

pub mod degenerate;
pub mod energy;
pub mod report;

pub use report::{singular_report, to_text, SingularReport};
