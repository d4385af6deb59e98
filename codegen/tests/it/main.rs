//! The generator's integration tests, one binary: bad params files through
//! the real binary, snapshots of emitted code, the staleness of the
//! checked-in `generated/`, and the build-time `generate` path.

mod bad_params;
mod build_time;
mod nlink;
mod snapshots;
mod staleness;
