//! Generates the evaluator for `my_arm.toml` into OUT_DIR at build time.

fn main() {
    let out = std::env::var("OUT_DIR").expect("cargo sets OUT_DIR");
    println!("cargo:rerun-if-changed=my_arm.toml");
    if let Err(e) = door_codegen::generate("my_arm.toml", &out) {
        // A bad params file fails the build with the file and field named.
        panic!("{e}");
    }
}
