//! Snapshots of the emitted code for tiny expressions: straight-line
//! `let`s in arena order, shared nodes computed once, constants inlined.

use door_codegen::emit;
use door_codegen::expr::Arena;
use door_codegen::module::{Arg, Function, Ret};

fn emit_one(text: &[&str], dims: Vec<usize>) -> String {
    emit_with(text, dims, "&[f64; 2]")
}

/// `ty` "&[math::Lanes; 2]" makes the function batched.
fn emit_with(text: &[&str], dims: Vec<usize>, ty: &'static str) -> String {
    let mut a = Arena::new();
    let outputs = text.iter().map(|t| a.parse(t).unwrap()).collect();
    let x = a.var("x");
    let y = a.var("y");
    let f = Function {
        name: "f",
        doc: "Doc.".to_owned(),
        args: vec![Arg {
            name: "v",
            ty,
            vars: vec![(x, "v[0]".to_owned()), (y, "v[1]".to_owned())],
        }],
        ret: Ret::Array(dims),
        outputs,
        batched: ty.contains("Lanes"),
    };
    emit::render("", emit::function(&a, &f))
}

#[test]
fn shared_subexpression_is_computed_once() {
    let got = emit_one(&["(+ (sin (* x y)) (powi (sin (* x y)) 3))"], vec![]);
    let want = "\
/// Doc.
#[inline]
pub fn f(v: &[f64; 2]) -> f64 {
    let v0 = v[0] * v[1];
    let v1 = math::sin(v0);
    let v2 = v1 * v1 * v1;
    v1 + v2
}
";
    assert_eq!(got, want);
}

#[test]
fn batched_functions_loop_the_scalar_code_over_the_lanes() {
    // Parameters and constants are shared; the batched input is read at
    // lane l; LLVM vectorises the whole loop body.
    let got = emit_with(
        &["(* 2 (sin x))", "(/ 1 (powi y 2))"],
        vec![2],
        "&[math::Lanes; 2]",
    );
    let want = "\
/// Doc.
#[inline(always)]
pub fn f(v: &[math::Lanes; 2]) -> [math::Lanes; 2] {
    let mut out = [[0.0; math::LANES]; 2];
    for l in 0..math::LANES {
        let v0 = math::sin(v[0].0[l]);
        let v1 = 2.0 * v0;
        let v2 = v[1].0[l] * v[1].0[l];
        let v3 = 1.0 / v2;
        let lane = [v1, v3];
        for (o, v) in out.iter_mut().zip(lane) {
            o[l] = v;
        }
    }
    [math::Lanes(out[0]), math::Lanes(out[1])]
}
";
    assert_eq!(got, want);
}

#[test]
fn constants_fold_and_arrays_nest() {
    let got = emit_one(
        &["(* 2 (* 3 x))", "(- (/ y 4) 1)", "(+ 1 2)", "(neg y)"],
        vec![2, 2],
    );
    let want = "\
/// Doc.
#[inline]
pub fn f(v: &[f64; 2]) -> [[f64; 2]; 2] {
    let v0 = 6.0 * v[0];
    let v1 = 0.25 * v[1];
    let v2 = v1 - 1.0;
    let v3 = -v[1];
    [[v0, v2], [3.0, v3]]
}
";
    assert_eq!(got, want);
}

#[test]
fn unused_arguments_are_marked_and_clamps_are_branch_free() {
    let got = emit_one(&["(min (max 7 -1) 1)"], vec![1]);
    assert!(
        got.contains("pub fn f(_v: &[f64; 2]) -> [f64; 1] {\n    [1.0]\n}"),
        "{got}"
    );
    let got = emit_one(&["(sqrt (min (max x -1) 1))"], vec![]);
    let want = "\
/// Doc.
#[inline]
pub fn f(v: &[f64; 2]) -> f64 {
    let v0 = f64::max(-1.0, v[0]);
    let v1 = f64::min(1.0, v0);
    math::sqrt(v1)
}
";
    assert_eq!(got, want);
}

#[test]
fn batched_functions_call_tanh_outside_the_vectorised_loop() {
    // libm's tanh has no vector form: its argument is computed in a first
    // loop, the calls run in their own, and the rest in the last loop.
    let got = emit_with(&["(* y (tanh (* 2 x)))"], vec![1], "&[math::Lanes; 2]");
    let want = "\
/// Doc.
#[inline(always)]
#[allow(clippy::needless_range_loop)]
pub fn f(v: &[math::Lanes; 2]) -> [math::Lanes; 1] {
    let mut out = [[0.0; math::LANES]; 1];
    let mut v0 = [0.0; math::LANES];
    let mut v1 = [0.0; math::LANES];
    for l in 0..math::LANES {
        v0[l] = 2.0 * v[0].0[l];
    }
    for l in 0..math::LANES {
        v1[l] = math::tanh(v0[l]);
    }
    for l in 0..math::LANES {
        let v2 = v[1].0[l] * v1[l];
        let lane = [v2];
        for (o, v) in out.iter_mut().zip(lane) {
            o[l] = v;
        }
    }
    [math::Lanes(out[0])]
}
";
    assert_eq!(got, want);
}
