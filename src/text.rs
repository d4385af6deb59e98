//! Numbers in messages and reports: as typed where that is short, else in
//! e-notation, so that an absurd input never prints as 300 digits (one
//! copy, in door-params, whose errors print numbers too).

pub use door_params::num;
