//! The test model built as a shared library (a real FMU binary), used by the
//! tests that load it with `fmi2_export_testing::load` and inspect its symbols.
#[path = "../tests/common/mod.rs"]
mod common;

fmi2_export::export_fmi2!(common::Spring);
