//! Export only the fmi2* symbols from the cdylib.
fn main() {
    fmi2_export_build::export_only_fmi2_symbols();
}
