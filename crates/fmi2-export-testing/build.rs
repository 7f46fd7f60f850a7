//! Compiles the variadic logger shim of `fmi2_export_testing::driver`
//! (stable Rust cannot define a C-variadic function).
fn main() {
    println!("cargo:rerun-if-changed=csrc/capture_logger.c");
    println!("cargo:rerun-if-changed=build.rs");
    cc::Build::new()
        .file("csrc/capture_logger.c")
        .warnings(true)
        .compile("fmi2export_capture");
}
