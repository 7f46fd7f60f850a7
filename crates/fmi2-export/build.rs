//! Restricts the exports of the example FMU binary (`examples/spring_fmu.rs`)
//! to `fmi2*`.
fn main() {
    println!("cargo:rerun-if-changed=build.rs");
    let out = std::path::PathBuf::from(std::env::var_os("OUT_DIR").expect("OUT_DIR"));
    if std::env::var("CARGO_CFG_TARGET_OS").as_deref() == Ok("linux") {
        let map = out.join("fmi2-exports.map");
        std::fs::write(&map, "{\n  global: fmi2*;\n  local: callback_log; *;\n};\n")
            .expect("write version script");
        println!(
            "cargo:rustc-link-arg=-Wl,--version-script={}",
            map.display()
        );
    }
}
