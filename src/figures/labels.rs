//! Collision-free placement of text boxes, in pixels: each label goes to
//! the first candidate spot that is inside the bounds and clear of every
//! box taken so far (markers, lines, earlier labels).

/// Pixel box [x0, y0, x1, y1], x right and y down, x1 > x0 and y1 > y0.
pub type PxBox = [i32; 4];

/// Whether two boxes share any area (touching edges do not).
pub fn overlaps(a: &PxBox, b: &PxBox) -> bool {
    a[0] < b[2] && b[0] < a[2] && a[1] < b[3] && b[1] < a[3]
}

/// Whether `a` lies within `bounds`.
pub fn inside(a: &PxBox, bounds: &PxBox) -> bool {
    a[0] >= bounds[0] && a[1] >= bounds[1] && a[2] <= bounds[2] && a[3] <= bounds[3]
}

/// The square of half-width `r` around `p`.
pub fn around(p: (i32, i32), r: i32) -> PxBox {
    [p.0 - r, p.1 - r, p.0 + r, p.1 + r]
}

/// A label placed near its point; `leader` is a line from the point's
/// marker to the box when the box sits too far away to read as its label.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Placed {
    pub rect: PxBox,
    pub leader: Option<[(i32, i32); 2]>,
}

/// Boxes taken so far inside fixed bounds.
#[derive(Clone, Debug)]
pub struct Placer {
    bounds: PxBox,
    taken: Vec<PxBox>,
}

/// Directions tried around a point, in order of preference: the four
/// diagonals first (the label then reads as belonging to the point), then
/// the sides, then the directions between.
const DIRECTIONS: [f64; 16] = [
    45.0, 315.0, 135.0, 225.0, 0.0, 180.0, 90.0, 270.0, 22.5, 337.5, 157.5, 202.5, 67.5, 292.5,
    112.5, 247.5,
];

impl Placer {
    pub fn new(bounds: PxBox) -> Self {
        Self {
            bounds,
            taken: Vec::new(),
        }
    }

    /// Marks `b` as taken: no later label may cover it.
    pub fn block(&mut self, b: PxBox) {
        self.taken.push(b);
    }

    /// Every box taken so far, blocked or placed, in order.
    pub fn taken(&self) -> &[PxBox] {
        &self.taken
    }

    /// Whether a label could go at `b`.
    pub fn is_free(&self, b: &PxBox) -> bool {
        inside(b, &self.bounds) && self.taken.iter().all(|t| !overlaps(b, t))
    }

    /// A box of `size` whose nearest edge is `gap` pixels or more from
    /// `p`, trying ever larger distances and all directions; it is taken
    /// on success. `None` when no spot in the bounds is free.
    pub fn place_near(&mut self, p: (i32, i32), size: (i32, i32), gap: i32) -> Option<Placed> {
        let (w, h) = size;
        let extra = [0, 12, 28, 48, 76, 110, 150, 200, 260];
        for d in extra.iter().map(|e| gap + e) {
            for deg in DIRECTIONS {
                let (s, c) = deg.to_radians().sin_cos();
                // y grows downwards on screen, so "up" is −sin.
                let (dx, dy) = (c, -s);
                let x0 = offset(p.0, dx, d, w);
                let y0 = offset(p.1, dy, d, h);
                let rect = [x0, y0, x0 + w, y0 + h];
                if self.is_free(&rect) {
                    self.taken.push(rect);
                    // Beyond the nearest ring a label could be taken for
                    // another point's: a leader line ties it to its own.
                    let leader = (d > gap).then(|| [p, nearest_point(&rect, p)]);
                    return Some(Placed { rect, leader });
                }
            }
        }
        None
    }

    /// A box of `size` centred on the first of `spots` where it is free;
    /// it is taken on success.
    pub fn place_on(&mut self, spots: &[(i32, i32)], size: (i32, i32)) -> Option<PxBox> {
        let (w, h) = size;
        let rect = spots
            .iter()
            .map(|&(x, y)| [x - w / 2, y - h / 2, x - w / 2 + w, y - h / 2 + h])
            .find(|r| self.is_free(r))?;
        self.taken.push(rect);
        Some(rect)
    }
}

/// Start of a box of length `len` along one axis, for direction component
/// `dir` at distance `d` from `p`: beside the point for a clear component
/// (the near edge at `dir·d`), centred on `p + dir·d` for a nearly zero one.
fn offset(p: i32, dir: f64, d: i32, len: i32) -> i32 {
    let at = p + (dir * d as f64).round() as i32;
    if dir > 0.3 {
        at
    } else if dir < -0.3 {
        at - len
    } else {
        at - len / 2
    }
}

/// The point of `r` nearest to `p`.
fn nearest_point(r: &PxBox, p: (i32, i32)) -> (i32, i32) {
    (p.0.clamp(r[0], r[2]), p.1.clamp(r[1], r[3]))
}
