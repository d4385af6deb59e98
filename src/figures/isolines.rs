//! Isolines of a gridded field with holes: marching squares from the
//! `contour` crate, keeping only the pieces computed from real samples.

use contour::ContourBuilder;

/// A polyline in data coordinates.
pub type Polyline = Vec<(f64, f64)>;

/// Isolines of `field[iy][ix]` at each of `levels`, mapped onto the nodes
/// `x`, `y` (increasing, possibly non-uniform). `None` samples are holes.
///
/// The crate pads the grid and closes every ring around it, and knows no
/// holes; so holes are filled with a value above every level and each
/// segment is kept only if both its ends lie on grid edges whose two
/// samples are real. What survives depends on real samples alone.
pub fn isolines(
    x: &[f64],
    y: &[f64],
    field: &[Vec<Option<f64>>],
    levels: &[f64],
) -> Vec<(f64, Vec<Polyline>)> {
    let (nx, ny) = (x.len(), y.len());
    let top = field
        .iter()
        .flatten()
        .flatten()
        .chain(levels)
        .fold(f64::NEG_INFINITY, |a, &b| a.max(b));
    let filled: Vec<f64> = field
        .iter()
        .flat_map(|row| row.iter().map(|v| v.unwrap_or(top + 1.0)))
        .collect();
    let real = |ix: usize, iy: usize| field[iy][ix].is_some();
    // The crate puts sample i at i + 0.5; `node` undoes that and checks
    // that every sample the point was interpolated from is real.
    let on_real_edge = |gx: f64, gy: f64| {
        let (fx, fy) = (gx - 0.5, gy - 0.5);
        let eps = 1e-9;
        if fx < -eps || fy < -eps || fx > (nx - 1) as f64 + eps || fy > (ny - 1) as f64 + eps {
            return false;
        }
        let (x0, x1) = span(fx, nx);
        let (y0, y1) = span(fy, ny);
        real(x0, y0) && real(x1, y0) && real(x0, y1) && real(x1, y1)
    };
    let to_data = |gx: f64, gy: f64| (interp(x, gx - 0.5), interp(y, gy - 0.5));

    let builder = ContourBuilder::new(nx, ny, true);
    let Ok(lines) = builder.lines(&filled, levels) else {
        return Vec::new();
    };
    lines
        .into_iter()
        .map(|line| {
            let (geometry, level) = line.into_inner();
            let mut pieces = Vec::new();
            for ring in geometry.0 {
                let mut current: Polyline = Vec::new();
                for seg in ring.0.windows(2) {
                    let (a, b) = (seg[0], seg[1]);
                    if on_real_edge(a.x, a.y) && on_real_edge(b.x, b.y) {
                        if current.is_empty() {
                            current.push(to_data(a.x, a.y));
                        }
                        current.push(to_data(b.x, b.y));
                    } else if !current.is_empty() {
                        pieces.push(std::mem::take(&mut current));
                    }
                }
                if !current.is_empty() {
                    pieces.push(current);
                }
            }
            (level, pieces)
        })
        .collect()
}

/// The two sample indices around fractional index `f` (equal on a node).
fn span(f: f64, n: usize) -> (usize, usize) {
    let r = f.round();
    if (f - r).abs() < 1e-9 {
        let i = (r as usize).min(n - 1);
        (i, i)
    } else {
        let i = (f.floor() as usize).min(n - 2);
        (i, i + 1)
    }
}

/// Linear interpolation of `nodes` at fractional index `f`.
fn interp(nodes: &[f64], f: f64) -> f64 {
    if nodes.len() == 1 {
        return nodes[0];
    }
    let i = (f.floor().max(0.0) as usize).min(nodes.len() - 2);
    let s = f - i as f64;
    nodes[i] + (nodes[i + 1] - nodes[i]) * s
}
