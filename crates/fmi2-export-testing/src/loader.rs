//! [`load`]: an FMU's shared library as an [`Fmi2Functions`] table, for
//! tests that drive the built binary instead of the linked crate.

use std::ffi::c_void;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use fmi2_export::Fmi2Functions;

/// Why a shared library could not be loaded as an FMU.
#[derive(Debug, thiserror::Error)]
pub enum LoadError {
    /// The dynamic loader refused the file.
    #[error("cannot load {}: {source}", path.display())]
    Open {
        /// The library.
        path: PathBuf,
        /// The loader's reason.
        source: libloading::Error,
    },
    /// An fmi2 function is not exported.
    #[error("{}: missing {name}: {source}", path.display())]
    Missing {
        /// The library.
        path: PathBuf,
        /// The C name of the function.
        name: &'static str,
        /// The loader's reason.
        source: libloading::Error,
    },
}

/// Loads a built FMU shared library and resolves every fmi2 function; the
/// table keeps the library mapped while it lives.
///
/// # Safety
/// Loading runs the library's initialisers; `path` must be an FMI 2.0
/// Co-Simulation binary whose symbols have the standard's signatures.
pub unsafe fn load(path: impl AsRef<Path>) -> Result<Fmi2Functions, LoadError> {
    let path = path.as_ref();
    // SAFETY: the caller vouches for the library (see above).
    let library = unsafe { libloading::Library::new(path) }.map_err(|source| LoadError::Open {
        path: path.to_owned(),
        source,
    })?;
    let library = Arc::new(library);
    let resolve = |name: &'static str| {
        let symbol = format!("{name}\0");
        // SAFETY: only the address is read; `Fmi2Functions::from_symbols`
        // gives it the type of the function named, per the caller's contract.
        unsafe { library.get::<*const c_void>(symbol.as_bytes()) }
            .map(|s| *s)
            .map_err(|source| LoadError::Missing {
                path: path.to_owned(),
                name,
                source,
            })
    };
    // SAFETY: each address is the function of that name of an FMI 2.0
    // binary (the caller's contract); `library` stays mapped in the table.
    unsafe { Fmi2Functions::from_symbols(resolve, library.clone()) }
}
