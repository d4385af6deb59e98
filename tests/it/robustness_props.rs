//! Property tests: the params loader never panics, and no NaN or infinity
//! reaches a result, singular and unreachable bases included.

use std::path::Path;

use proptest::prelude::*;

use door::base::history::history;
use door::base::{BaseSolver, Options};
use door::dynamics::generated::GeneratedModel;
use door::dynamics::reach::Reachability;
use door::params::Source;

const PAPER: &str = door::params::PAPER_TOML;

proptest! {
    #![proptest_config(ProptestConfig::with_cases(400))]

    #[test]
    fn loader_never_panics_on_bytes(bytes in proptest::collection::vec(any::<u8>(), 0..400)) {
        let text = String::from_utf8_lossy(&bytes);
        let _ = door::params::parse(&text, Path::new("fuzz.toml"));
    }

    #[test]
    fn loader_never_panics_on_mutated_toml(cut in 0usize..2000, insert in "[ -~\n]{0,12}") {
        let at = cut.min(PAPER.len());
        let at = (0..=at).rev().find(|&i| PAPER.is_char_boundary(i)).unwrap_or(0);
        let text = format!("{}{}{}", &PAPER[..at], insert, &PAPER[at..]);
        match door::params::parse(&text, Path::new("fuzz.toml")) {
            Ok(p) => {
                // The bodies' numbers and the friction's smoothing are
                // positive; a closer and friction may be absent (zero); the
                // closer's spring rate (index 13) may be negative.
                let v = p.mechanism.values();
                prop_assert!(v.iter().enumerate().all(|(i, v)| v.is_finite() && (i == 13 || *v >= 0.0)));
                prop_assert!(v[..12].iter().chain(&v[17..]).all(|v| *v > 0.0));
            }
            Err(e) => prop_assert!(e.to_string().starts_with("fuzz.toml: ")),
        }
    }

    #[test]
    fn loader_never_panics_on_arbitrary_values(key in "[a-z_.]{1,12}", value in prop_oneof![
        any::<f64>().prop_map(|v| format!("{v:?}")),
        any::<i64>().prop_map(|v| v.to_string()),
        "\"[a-z]{0,5}\"".prop_map(|s| s),
        Just("[1, 2]".to_owned()),
        Just("{ a = 1 }".to_owned()),
    ]) {
        for line in ["l1 = 0.5 ", "mass = 32.1", "segments = 4", "runtime = []"] {
            let text = PAPER.replacen(line, &format!("{key} = {value}"), 1);
            let _ = door::params::parse(&text, Path::new("fuzz.toml"));
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(120))]

    /// Any base, near S and the reach limits included: the result is a
    /// status, with a finite cost or none, and finite histories.
    #[test]
    fn solves_never_report_nan(x in -1.3f64..0.3, y in -1.3f64..0.3, near_s in any::<bool>(), d in 0.0f64..1e-3) {
        let f = Source::paper().file;
        let model = GeneratedModel::for_mechanism(&f.mechanism);
        let opt = BaseSolver::new(&model, &f.mechanism, &f.task, Options::default());
        let base = if near_s {
            let s = Reachability::new(&f.mechanism, &f.task).singular_location().unwrap();
            [s[0] + d, s[1] + d * (x - 0.5)]
        } else {
            [x, y]
        };
        let r = opt.solve_at(base, None);
        prop_assert!(r.cost.is_none_or(|c| c.is_finite() && c >= 0.0), "{:?}", r.cost);
        prop_assert_eq!(r.cost.is_some(), r.status.is_ok());
        if let Some(rep) = &r.report {
            prop_assert!(rep.phi.iter().all(|v| v.is_finite()));
            let h = history(&model, &opt.trajectory(&rep.phi), base, f.task.duration, 101);
            for i in &h {
                prop_assert!(i.phi.iter().all(|v| v.is_finite()));
                for v in i.tau.iter().chain(i.force.iter()) {
                    prop_assert!(v.iter().all(|c| c.is_finite()));
                }
            }
        }
        let json = serde_json::to_string(&r).unwrap();
        prop_assert!(!json.contains("NaN") && !json.contains("inf"));
    }
}
