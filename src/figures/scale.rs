//! Resolution of the PNGs: pixels per SVG unit, checked where it enters
//! (the command line or a caller of `draw_all_at`).

use std::fmt;
use std::str::FromStr;

/// PNG pixels per SVG unit, a finite number in [`PngScale::MIN`, `PngScale::MAX`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PngScale(f64);

impl PngScale {
    /// Smallest scale: below it the text is too small to read.
    pub const MIN: f64 = 0.5;
    /// Largest scale: an 860×640 figure becomes 6880×5120 pixels.
    pub const MAX: f64 = 8.0;
    /// One pixel per SVG unit.
    pub const ONE: PngScale = PngScale(1.0);
    /// The command line's default: crisp on high-density screens and in the
    /// README, where the images are shown at about half their pixel width.
    pub const DEFAULT: PngScale = PngScale(2.0);

    /// `v` if it is a finite number in range, else why not.
    pub fn new(v: f64) -> Result<Self, String> {
        if !v.is_finite() {
            return Err(format!("{v} is not a finite number"));
        }
        if !(Self::MIN..=Self::MAX).contains(&v) {
            return Err(format!(
                "{v} is out of range: use a factor from {} to {}",
                Self::MIN,
                Self::MAX
            ));
        }
        Ok(PngScale(v))
    }

    pub fn get(self) -> f64 {
        self.0
    }
}

impl FromStr for PngScale {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, String> {
        let v: f64 = s
            .trim()
            .parse()
            .map_err(|_| format!("{s:?} is not a number (e.g. 2 for twice the SVG size)"))?;
        PngScale::new(v)
    }
}

impl fmt::Display for PngScale {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.0)
    }
}
