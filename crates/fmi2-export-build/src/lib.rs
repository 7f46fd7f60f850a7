//! The build-script helper of an FMU crate made with fmi2-export: a
//! build-dependency with no dependencies of its own.
//!
//! ```rust,ignore
//! // build.rs
//! fn main() {
//!     fmi2_export_build::export_only_fmi2_symbols();
//! }
//! ```
#![warn(missing_docs)]

use std::env;
use std::fs;
use std::path::PathBuf;

/// Makes the FMU's `cdylib` export only the `fmi2*` functions.
///
/// Call it from the FMU crate's `build.rs`. On ELF targets it writes the
/// linker version script `{ global: fmi2*; local: callback_log; *; };` into `OUT_DIR` and
/// passes it with `cargo:rustc-cdylib-link-arg=-Wl,--version-script=...`.
/// `callback_log` (a `#[no_mangle]` function of fmi-sys's fmi2 feature) is
/// named explicitly: rustc's own version script lists it as global, and in
/// GNU ld an explicit name wins over the `local: *` wildcard. On
/// macOS it passes an exported-symbols list instead; on Windows nothing is
/// needed (a cdylib exports only its `#[no_mangle]` functions there).
pub fn export_only_fmi2_symbols() {
    let out =
        PathBuf::from(env::var_os("OUT_DIR").expect("OUT_DIR is set by cargo for build scripts"));
    let os = env::var("CARGO_CFG_TARGET_OS").unwrap_or_default();
    match os.as_str() {
        "macos" | "ios" => {
            let path = out.join("fmi2-exports.txt");
            fs::write(&path, "_fmi2*\n").expect("write the exported-symbols list");
            println!(
                "cargo:rustc-cdylib-link-arg=-Wl,-exported_symbols_list,{}",
                path.display()
            );
        }
        "windows" => {}
        _ => {
            let path = out.join("fmi2-exports.map");
            fs::write(
                &path,
                "{\n  global: fmi2*;\n  local: callback_log; *;\n};\n",
            )
            .expect("write the version script");
            println!(
                "cargo:rustc-cdylib-link-arg=-Wl,--version-script={}",
                path.display()
            );
        }
    }
}
