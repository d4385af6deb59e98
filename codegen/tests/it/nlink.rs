//! The N-link derivation's size: the closed forms swell with N, the
//! unrolled recursion grows linearly, so from N = 3 on the recursion is the
//! smaller inverse dynamics (the table of OPCOUNTS.md, extended to N = 5; N = 6 takes two minutes to derive).

use door_codegen::cse::Program;
use door_codegen::nlink;

fn ops(m: &nlink::NLink, name: &str) -> f64 {
    let f = m.functions.iter().find(|f| f.name == name).unwrap();
    let c = Program::new(&m.arena, &f.outputs).counts_after(&m.arena);
    c.adds + c.muls + c.divs + c.transcendental
}

#[test]
fn closed_forms_swell_and_the_recursion_does_not() {
    let mut rnea = Vec::new();
    for n in 2..=5 {
        let start = std::time::Instant::now();
        let m = nlink::build(n);
        let (closed, rec) = (
            ops(&m, "inverse_dynamics"),
            ops(&m, "inverse_dynamics_rnea"),
        );
        eprintln!(
            "N = {n}: Mθ̈ + h {closed}, RNEA {rec}, M {}, derived in {:.1} ms",
            ops(&m, "mass_matrix"),
            start.elapsed().as_secs_f64() * 1e3
        );
        if n >= 3 {
            assert!(rec < closed, "N = {n}: {rec} ≥ {closed}");
        }
        rnea.push(rec);
    }
    // Linear: the same cost per added link.
    let steps: Vec<f64> = rnea.windows(2).map(|w| w[1] - w[0]).collect();
    assert!(steps[1..].iter().all(|s| *s == steps[1]), "{steps:?}");
}
