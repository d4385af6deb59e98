//! Numbers in messages and reports: as typed where that is short, else in
//! e-notation, so that an absurd input never prints as 300 digits.

/// `v` for a message.
pub fn num(v: f64) -> String {
    let a = v.abs();
    if v != 0.0 && a.is_finite() && !(1e-4..1e7).contains(&a) {
        format!("{v:e}")
    } else {
        format!("{v}")
    }
}
