//! The door motion φ(t) and how the cost sees it: the quintic (or cubic)
//! spline of (15)–(17) ([`spline`]), the subspaces the optimiser moves in
//! ([`subspace`]), the quadrature rules on [0, T] ([`quadrature`]), the
//! motion at each quadrature node ([`nodes`]), and the adaptive dense
//! integral that checks them ([`kronrod`]).

mod blocked;
pub mod kronrod;
pub mod nodes;
pub mod quadrature;
pub mod spline;
pub mod subspace;

pub use nodes::NodeMaps;
pub use quadrature::{QuadOptions, Rule};
pub use spline::{SplineKind, SplineMap, Trajectory};
pub use subspace::{RestEnds, SplineError, Subspace};
