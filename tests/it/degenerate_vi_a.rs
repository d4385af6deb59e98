//! Sec. VI-A: on the degenerate path a bounded torque moves the knob only
//! through its fourth derivative.

use door::dynamics::handwritten::Handwritten;
use door::singular::degenerate::degenerate_check;

#[test]
fn only_the_fourth_derivative_moves_along_the_arm() {
    let m = crate::support::paper().mechanism;
    let d = Handwritten::new(m);
    for theta1 in [0.0, 0.7, -2.0] {
        let c = degenerate_check(&d, theta1, [0.5, -1.0]);
        assert!(c.along_velocity.abs() < 1e-15);
        assert!(c.along_acceleration.abs() < 1e-12);
        assert!(c.along_fourth.abs() > 1e-3, "{c:?}");
        assert!(c.theta_dd.iter().all(|v| v.is_finite()));
    }
}
