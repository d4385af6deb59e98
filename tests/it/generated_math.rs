//! The generated crate's `math::portable` functions (used without the
//! `std` feature) against std's, to ≤ 1e−15 relative (a few ulps).

use generated::math::portable;
use proptest::prelude::*;

fn close(what: &str, x: f64, got: f64, want: f64, tol: f64) {
    let err = (got - want).abs();
    assert!(
        err <= tol * want.abs().max(f64::MIN_POSITIVE),
        "{what}({x}): {got} vs std {want}, rel {:e}",
        err / want.abs()
    );
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(20000))]

    #[test]
    fn sqrt_matches_std(x in 0.0f64..1e6, tiny in 1e-310f64..1e-300) {
        close("sqrt", x, portable::sqrt(x), x.sqrt(), 2.3e-16);
        close("sqrt", tiny, portable::sqrt(tiny), tiny.sqrt(), 2.3e-16);
    }

    #[test]
    fn sin_cos_match_std(x in -100.0f64..100.0) {
        // Near a zero the relative error of any reduction grows; 1e−15 of
        // the function's scale there is still a few ulps of the argument.
        let tol = 1e-15;
        let (s, c) = (x.sin(), x.cos());
        assert!((portable::sin(x) - s).abs() <= tol * s.abs().max(1e-3), "sin({x})");
        assert!((portable::cos(x) - c).abs() <= tol * c.abs().max(1e-3), "cos({x})");
    }

    #[test]
    fn tanh_matches_std(x in -30.0f64..30.0, small in -1e-6f64..1e-6) {
        close("tanh", x, portable::tanh(x), x.tanh(), 1e-15);
        close("tanh", small, portable::tanh(small), small.tanh(), 1e-15);
    }

    #[test]
    fn atan2_and_acos_match_std(y in -10.0f64..10.0, x in -10.0f64..10.0, c in -1.0f64..=1.0) {
        close("atan2", y / x, portable::atan2(y, x), y.atan2(x), 1e-15);
        close("acos", c, portable::acos(c), c.acos(), 1e-15);
    }
}

#[test]
fn special_values_match_std() {
    let specials = [
        0.0,
        -0.0,
        1.0,
        -1.0,
        f64::INFINITY,
        f64::NEG_INFINITY,
        1e-300,
        1e300,
    ];
    for &y in &specials {
        for &x in &specials {
            let (a, b) = (portable::atan2(y, x), y.atan2(x));
            assert!(
                a == b || (a - b).abs() <= 1e-15 * b.abs(),
                "atan2({y}, {x}): {a} vs {b}"
            );
            assert_eq!(
                a.is_sign_negative(),
                b.is_sign_negative(),
                "sign of atan2({y}, {x})"
            );
        }
    }
    assert!(portable::sqrt(-1.0).is_nan() && portable::sqrt(f64::NAN).is_nan());
    assert_eq!(portable::sqrt(f64::INFINITY), f64::INFINITY);
    assert_eq!(portable::sqrt(0.0), 0.0);
    assert!(portable::sin(f64::INFINITY).is_nan() && portable::acos(1.5).is_nan());
    for x in [0.5, 1.0, 2.0, 4.0, 9.0, 1e-20, 2.0f64.powi(-530)] {
        assert_eq!(portable::sqrt(x * x), x, "exact square {x}²");
    }
    assert_eq!(portable::acos(1.0), 0.0);
    assert_eq!(portable::sin(0.0), 0.0);
    assert_eq!(portable::cos(0.0), 1.0);
}
