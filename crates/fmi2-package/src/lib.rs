//! FMI 2.0 packages, for the tools that write and read them (never linked
//! into an FMU):
//!
//! - [`Platform`]: the folder under `binaries/` and the library extension,
//!   from a Rust target triple ([`Platform::from_target`]) or the host
//!   ([`Platform::host`]): `linux64`/`linux32` (`.so`), `win64`/`win32`
//!   (`.dll`), `darwin64` (`.dylib`).
//! - [`Fmu::write`]: a deterministic `.fmu` archive (fixed timestamps and
//!   permissions, sorted entries), so the same contents give the same bytes.
//! - [`read_binary`], [`read_host_binary`], [`platforms`]: a binary out of
//!   an `.fmu`.
//! - [`Search`]: where a built package is looked for (an environment
//!   variable's folder, else next to the executable, `target/fmu/`, `.`).
//!
//! What may not live here: building (cargo, zig: that is the build tool's)
//! and anything about one model (its XML and documentation come from
//! `fmi2-export` and the FMU crate).

mod archive;
mod locate;
mod platform;

pub use archive::{platforms, read_binary, read_host_binary, Fmu, ReadError};
pub use locate::{NotFound, Search};
pub use platform::Platform;
