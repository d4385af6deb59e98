//! Moved from the unit tests of src/search/grid.rs.

use door::search::{fine_spec, GridError, GridSpec};

#[test]
fn grid_includes_both_ends_without_drift() {
    let g = GridSpec {
        x: (-1.0, 0.0),
        y: (-1.0, 0.0),
        step: 0.05,
    };
    assert_eq!(g.shape().unwrap(), (21, 21));
    let pts = g.points().unwrap();
    assert_eq!(pts[0], [-1.0, -1.0]);
    assert!(pts[20][0].abs() < 1e-15);
    assert!((pts[2][0] + 0.9).abs() < 1e-15);
    let f = fine_spec([-0.9, -0.9], 0.05, 0.001);
    assert_eq!(f.shape().unwrap(), (101, 101));
}

#[test]
fn bad_specs_are_errors() {
    let mut g = GridSpec {
        x: (0.0, 1.0),
        y: (0.0, 1.0),
        step: 0.0,
    };
    assert!(matches!(g.shape(), Err(GridError::Step(_))));
    g.step = 0.1;
    g.x = (1.0, 0.0);
    assert!(matches!(g.shape(), Err(GridError::Range { axis: 'x', .. })));
}
