//! Generates the evaluators for `my_arm.toml` and `three_link.toml` into
//! OUT_DIR at build time.

fn main() {
    let out = std::env::var("OUT_DIR").expect("cargo sets OUT_DIR");
    println!("cargo:rerun-if-changed=my_arm.toml");
    if let Err(e) = door_codegen::generate("my_arm.toml", &out) {
        // A bad params file fails the build with the file and field named.
        panic!("{e}");
    }
    // The three-link arm with a rigid grasp (issue 22): its N-link
    // evaluators, all parameters at run time, the file's values as PARAMS.
    println!("cargo:rerun-if-changed=three_link.toml");
    if let Err(e) = door_codegen::generate_arm("three_link.toml", &out) {
        panic!("{e}");
    }
}
