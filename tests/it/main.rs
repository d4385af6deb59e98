//! The integration tests of the door crate, one binary.

mod golden;
