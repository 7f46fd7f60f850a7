//! Loading an FMU's binary, and the Python runtime some binaries need.
//!
//! An FMU exported by pythonfmu (and similar tools) embeds a Python model
//! in a small C++ library that calls the Python C API but does not link
//! libpython: it leaves `Py*` / `_Py*` symbols undefined and expects the
//! host process to provide them. A Python host (fmpy) does; a native
//! master must load libpython first, with `RTLD_GLOBAL` so that the FMU's
//! library resolves against it. [`prepare`] does that once per process
//! for every binary that needs it, and reports a binary that cannot be
//! loaded as such, before the `fmi` crate's fmi2Instantiate.
//!
//! Which Python: `$UAAV_LIBPYTHON` (a path to the shared library) if set,
//! else the shared library of the interpreter `$UAAV_PYTHON` (default
//! `python3` on `PATH`), found from its `sysconfig`. The embedded
//! interpreter must also import the FMU's own packages (pythonfmu itself):
//! the interpreter's `sys.path` is appended to `PYTHONPATH` before the
//! library is loaded, so a virtual environment's packages are seen.
//!
//! The master owns the interpreter, as a Python host does: it initializes it
//! ([`initialize`]) and never finalizes it, and neither libpython nor a
//! library that uses it is ever unloaded. (pythonfmu initializes Python
//! itself when it finds no interpreter running, and then finalizes it in its
//! library's unload destructor, in the middle of the process when the `fmi`
//! crate unloads it.) And it ends the process without exit-time destructors
//! once a Python runtime is loaded ([`exit_if_python_loaded`]): with a model
//! that imports numpy, the exit handler of numpy's bundled libgfortran
//! (`_dl_fini` → `_gfortrani_close_units` → `free`, from gdb on the core)
//! aborted the process with "free(): corrupted unsorted chunks" (status
//! 134) after complete runs — intermittently with the interpreter left to
//! pythonfmu, in every Jacobi run at a 1 ms step with it initialized here.
//! Under valgrind the same run shows no invalid write and no invalid or
//! double free, and its results equal fmpy's (a Python host) to 1e-14:
//! neither the master nor the `fmi` crate frees twice (each instance is
//! freed before its library), and the fault lies in the teardown of the
//! model's native libraries at exit, which is skipped
//! (tests/fmpy/test_thirdparty_models.py runs such an FMU ten times, with
//! and without libpython preloaded).
//!
//! Only the process side of loading: nothing here calls an fmi2 function or
//! reads the FMU's description. Failures are [`RuntimeError`]s, whose texts
//! the command line prints as they are.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::{Mutex, OnceLock};

/// Why an FMU's binary cannot be loaded, or no Python runtime can be.
#[derive(Debug, Clone, thiserror::Error)]
pub enum RuntimeError {
    /// The binary is not an ELF shared library `object` can read.
    #[error("not a readable ELF library: {0}")]
    NotElf(String),
    /// The interpreter could not be started.
    #[error("cannot run {command}: {reason}")]
    CannotRun {
        /// The interpreter command.
        command: String,
        /// The I/O error.
        reason: String,
    },
    /// The interpreter ran and failed.
    #[error("{command} failed: {stderr}")]
    InterpreterFailed {
        /// The interpreter command.
        command: String,
        /// What it wrote to stderr.
        stderr: String,
    },
    /// The interpreter's answer is not the JSON asked for.
    #[error("{command}: unexpected answer ({reason})")]
    UnexpectedAnswer {
        /// The interpreter command.
        command: String,
        /// The JSON error.
        reason: String,
    },
    /// No interpreter to ask for its shared library, and no
    /// `UAAV_LIBPYTHON`.
    #[error("no Python interpreter to ask for its library ({0})")]
    NoInterpreter(Box<RuntimeError>),
    /// The interpreter has no shared libpython.
    #[error(
        "{command} has no shared libpython (a statically linked interpreter, or the \
         library package is not installed)"
    )]
    NoSharedLibrary {
        /// The interpreter command.
        command: String,
    },
    /// Every candidate libpython failed to load.
    #[error("cannot load libpython: {}", .failures.join("; "))]
    LoadLibpython {
        /// `path: loader message` of each candidate.
        failures: Vec<String>,
    },
    /// The loaded libpython could not be initialized.
    #[error("{}: {source}", .library.display())]
    Initialize {
        /// The library.
        library: PathBuf,
        /// Why.
        source: Box<RuntimeError>,
    },
    /// libpython lacks a symbol of the C API.
    #[error("no {symbol} in libpython: {reason}")]
    MissingSymbol {
        /// The symbol, e.g. `Py_InitializeEx`.
        symbol: String,
        /// The loader's message.
        reason: String,
    },
    /// `Py_InitializeEx` returned with the interpreter still not running.
    #[error("Py_InitializeEx did not initialize the interpreter")]
    NotInitialized,
    /// The FMU has no binary for this platform.
    #[error(
        "cannot load {shown}: the FMU has no binary for this platform (binaries/ holds: {})",
        if .platforms.is_empty() { "nothing" } else { .platforms.as_str() }
    )]
    NoBinary {
        /// The binary's path as shown, e.g. `binaries/linux64/X.so`.
        shown: String,
        /// The platform folders the FMU has, comma-separated.
        platforms: String,
    },
    /// The binary cannot be read or loaded.
    #[error("cannot load {shown}: {reason}")]
    CannotLoad {
        /// The binary's path as shown.
        shown: String,
        /// The I/O, ELF or loader message.
        reason: String,
    },
    /// The binary needs a Python runtime and none could be loaded.
    #[error(
        "cannot load {shown}: it needs a Python runtime in the host (it leaves {undefined} \
         Python C-API symbols undefined, e.g. {example}), and none could be loaded: {source}. \
         Install the shared libpython of the Python that has the FMU's packages (Debian: \
         apt-get install libpython3.11), or set UAAV_LIBPYTHON=/path/to/libpython3.X.so.1.0 \
         (and UAAV_PYTHON=/path/to/python for its packages)"
    )]
    NoPython {
        /// The binary's path as shown.
        shown: String,
        /// How many Python symbols it leaves undefined.
        undefined: usize,
        /// The first of them.
        example: String,
        /// Why no runtime could be loaded.
        source: Box<RuntimeError>,
    },
}

/// The Python C-API symbols that `binary` (a shared library) leaves
/// undefined, i.e. expects from the host process.
///
/// `binary` is the bytes in memory or, through [`object::ReadCache`], a file
/// of which only the headers and the dynamic symbol table are read.
pub fn python_symbols<'d, R: object::ReadRef<'d>>(binary: R) -> Result<Vec<String>, RuntimeError> {
    use object::{Object, ObjectSymbol};
    let file = object::File::parse(binary).map_err(|e| RuntimeError::NotElf(e.to_string()))?;
    Ok(file
        .dynamic_symbols()
        .filter(|s| s.is_undefined())
        .filter_map(|s| s.name().ok().map(str::to_string))
        .filter(|n| n.starts_with("Py") || n.starts_with("_Py"))
        .collect())
}

/// The Python runtime of this process, once loaded.
#[derive(Debug)]
pub struct PythonRuntime {
    /// The shared library loaded, or `None` when the process already had
    /// the Python C API (a Python host, or `LD_PRELOAD`).
    pub library: Option<PathBuf>,
    /// The interpreter whose `sys.path` was added to `PYTHONPATH`, if any.
    pub interpreter: Option<String>,
}

static RUNTIME: OnceLock<Result<PythonRuntime, RuntimeError>> = OnceLock::new();
/// Libraries kept loaded for the life of the process (libpython and the
/// FMU binaries that use it).
static KEPT: Mutex<Vec<libloading::Library>> = Mutex::new(Vec::new());

fn keep(lib: libloading::Library) {
    KEPT.lock().unwrap_or_else(|e| e.into_inner()).push(lib);
}

/// The process's Python runtime: loads it on first use (module doc).
pub fn python() -> Result<&'static PythonRuntime, RuntimeError> {
    RUNTIME
        .get_or_init(load_python)
        .as_ref()
        .map_err(Clone::clone)
}

/// Ends the process with `code` now, without the exit handlers and library
/// destructors of `exit`, when a Python runtime was loaded for an FMU;
/// returns otherwise. Called by the command line once every output is
/// written: stdout and stderr are flushed first. A Python model's native
/// libraries (numpy's OpenBLAS and libgfortran) run their destructors at
/// exit against an interpreter that an FMU may have finalized, or that still
/// holds their objects; with a numpy model, libgfortran's
/// `_gfortrani_close_units` aborted the process in `free()` after a complete
/// run (module doc). Nothing of the run is lost by skipping them: the files
/// are closed and the FMU instances freed before this is called.
pub fn exit_if_python_loaded(code: i32) {
    if !matches!(RUNTIME.get(), Some(Ok(_))) {
        return;
    }
    use std::io::Write;
    let _ = std::io::stdout().flush();
    let _ = std::io::stderr().flush();
    extern "C" {
        fn _exit(status: std::ffi::c_int) -> !;
    }
    // SAFETY: `_exit` ends the process; every buffer of ours is flushed and
    // every file the run wrote is closed.
    unsafe { _exit(code) }
}

/// True when the process can already resolve the Python C API.
fn process_has_python() -> bool {
    let this = libloading::os::unix::Library::this();
    // SAFETY: only the address of the symbol is looked up, nothing is called.
    unsafe { this.get::<*const ()>(b"Py_IsInitialized\0").is_ok() }
}

/// What an interpreter says about itself: its shared library candidates and
/// its `sys.path`.
struct Interpreter {
    command: String,
    libraries: Vec<PathBuf>,
    sys_path: Vec<String>,
}

const QUERY: &str = "import json, sys, sysconfig\n\
v = sysconfig.get_config_var\n\
print(json.dumps({'libdir': v('LIBDIR'), 'instsoname': v('INSTSONAME'), 'ldlibrary': v('LDLIBRARY'),\n\
  'multiarch': v('MULTIARCH'), 'version': v('VERSION'), 'path': [p for p in sys.path if p]}))";

fn ask(command: &str) -> Result<Interpreter, RuntimeError> {
    let out = Command::new(command)
        .args(["-c", QUERY])
        .output()
        .map_err(|e| RuntimeError::CannotRun {
            command: command.into(),
            reason: e.to_string(),
        })?;
    if !out.status.success() {
        return Err(RuntimeError::InterpreterFailed {
            command: command.into(),
            stderr: String::from_utf8_lossy(&out.stderr).trim().into(),
        });
    }
    let v: serde_json::Value =
        serde_json::from_slice(&out.stdout).map_err(|e| RuntimeError::UnexpectedAnswer {
            command: command.into(),
            reason: e.to_string(),
        })?;
    let s = |k: &str| v[k].as_str().map(str::to_string);
    let mut names = Vec::new();
    if let Some(n) = s("instsoname") {
        names.push(n);
    }
    if let Some(n) = s("ldlibrary").filter(|n| n.contains(".so")) {
        names.push(n);
    }
    if let Some(ver) = s("version") {
        names.push(format!("libpython{ver}.so.1.0"));
        names.push(format!("libpython{ver}.so"));
    }
    let mut dirs = Vec::new();
    if let Some(d) = s("libdir") {
        dirs.push(PathBuf::from(d));
    }
    if let Some(m) = s("multiarch") {
        dirs.push(Path::new("/usr/lib").join(m));
    }
    dirs.push(PathBuf::from("/usr/lib"));
    dirs.push(PathBuf::from("/usr/local/lib"));
    let mut libraries = Vec::new();
    for d in &dirs {
        for n in &names {
            let p = d.join(n);
            if p.is_file() && !libraries.contains(&p) {
                libraries.push(p);
            }
        }
    }
    let sys_path = v["path"]
        .as_array()
        .map(|a| {
            a.iter()
                .filter_map(|p| p.as_str().map(str::to_string))
                .collect()
        })
        .unwrap_or_default();
    Ok(Interpreter {
        command: command.to_string(),
        libraries,
        sys_path,
    })
}

/// Appends `entries` to `PYTHONPATH` (the user's entries stay first).
fn extend_pythonpath(entries: &[String]) {
    let mut paths: Vec<PathBuf> = std::env::var_os("PYTHONPATH")
        .map(|p| std::env::split_paths(&p).collect())
        .unwrap_or_default();
    for e in entries {
        let p = PathBuf::from(e);
        if p.is_dir() && !paths.contains(&p) {
            paths.push(p);
        }
    }
    if let Ok(joined) = std::env::join_paths(paths) {
        // The master is single-threaded while it loads FMUs; nothing reads
        // the environment concurrently.
        std::env::set_var("PYTHONPATH", joined);
    }
}

fn load_python() -> Result<PythonRuntime, RuntimeError> {
    let command = std::env::var("UAAV_PYTHON").unwrap_or_else(|_| "python3".into());
    let interpreter = ask(&command);
    if let Ok(i) = &interpreter {
        extend_pythonpath(&i.sys_path);
    }
    if process_has_python() {
        initialize(&libloading::os::unix::Library::this())?;
        return Ok(PythonRuntime {
            library: None,
            interpreter: interpreter.ok().map(|i| i.command),
        });
    }
    let candidates: Vec<PathBuf> = match (std::env::var_os("UAAV_LIBPYTHON"), &interpreter) {
        (Some(p), _) => vec![PathBuf::from(p)],
        (None, Ok(i)) => i.libraries.clone(),
        (None, Err(e)) => return Err(RuntimeError::NoInterpreter(Box::new(e.clone()))),
    };
    if candidates.is_empty() {
        return Err(RuntimeError::NoSharedLibrary { command });
    }
    let mut failures = Vec::new();
    for path in &candidates {
        // SAFETY: loading libpython runs no Python code (its initializers
        // only set up the library); it is never unloaded (kept below).
        let opened = unsafe {
            libloading::os::unix::Library::open(
                Some(path),
                libloading::os::unix::RTLD_NOW | libloading::os::unix::RTLD_GLOBAL,
            )
        };
        match opened {
            Ok(lib) => {
                initialize(&lib).map_err(|e| RuntimeError::Initialize {
                    library: path.clone(),
                    source: Box::new(e),
                })?;
                keep(lib.into());
                return Ok(PythonRuntime {
                    library: Some(path.clone()),
                    interpreter: interpreter.ok().map(|i| i.command),
                });
            }
            Err(e) => failures.push(format!("{}: {e}", path.display())),
        }
    }
    Err(RuntimeError::LoadLibpython { failures })
}

/// Initializes the interpreter of `lib` unless it runs already, the way a
/// Python host would: `Py_InitializeEx(0)` (no signal handlers: Ctrl-C stays
/// the master's), then `PyEval_SaveThread` so that no thread holds the GIL
/// and an FMU can take it from any thread (`PyGILState_Ensure`). The
/// interpreter is never finalized: an FMU that finds it running (pythonfmu
/// checks `Py_IsInitialized`) leaves it alone at unload and at exit, as it
/// does inside fmpy (module doc).
fn initialize(lib: &libloading::os::unix::Library) -> Result<(), RuntimeError> {
    type IsInitialized = unsafe extern "C" fn() -> std::ffi::c_int;
    type InitializeEx = unsafe extern "C" fn(std::ffi::c_int);
    type SaveThread = unsafe extern "C" fn() -> *mut std::ffi::c_void;
    // SAFETY: the symbols are the Python C API's, with these signatures
    // (Python 3 stable ABI); they are called once, from the master's thread,
    // before any FMU that uses Python is loaded.
    unsafe {
        let symbol = |name: &[u8]| {
            let shown = String::from_utf8_lossy(&name[..name.len() - 1]).into_owned();
            move |e: libloading::Error| RuntimeError::MissingSymbol {
                symbol: shown,
                reason: e.to_string(),
            }
        };
        let is_initialized = lib
            .get::<IsInitialized>(b"Py_IsInitialized\0")
            .map_err(symbol(b"Py_IsInitialized\0"))?;
        if is_initialized() != 0 {
            return Ok(());
        }
        let initialize_ex = lib
            .get::<InitializeEx>(b"Py_InitializeEx\0")
            .map_err(symbol(b"Py_InitializeEx\0"))?;
        let save_thread = lib
            .get::<SaveThread>(b"PyEval_SaveThread\0")
            .map_err(symbol(b"PyEval_SaveThread\0"))?;
        initialize_ex(0);
        if is_initialized() == 0 {
            return Err(RuntimeError::NotInitialized);
        }
        // The main thread's state is kept for the life of the process.
        save_thread();
    }
    Ok(())
}

/// Makes the FMU binary at `path` (`shown` is how messages name it, e.g.
/// `binaries/linux64/X.so`) loadable by the `fmi` crate: checks that it
/// exists, loads the Python runtime first if it needs one, and loads it
/// once to report a failure as "cannot load …" with the loader's message.
/// Returns the Python runtime when the binary uses one, and the library
/// loaded: hold it until the `fmi` crate has loaded the same file, so that
/// the dynamic loader maps and relocates it once, not twice.
/// A binary that uses Python stays loaded for the life of the process
/// (unloading it would run its Python teardown while the runtime and other
/// instances may still use it).
pub fn prepare(path: &Path, shown: &str) -> Result<Prepared, RuntimeError> {
    let cannot_load = |e: &dyn std::fmt::Display| RuntimeError::CannotLoad {
        shown: shown.into(),
        reason: e.to_string(),
    };
    let file = std::fs::File::open(path).map_err(|e| {
        if e.kind() == std::io::ErrorKind::NotFound {
            let platforms = path
                .parent()
                .and_then(Path::parent)
                .and_then(|b| std::fs::read_dir(b).ok())
                .map(|d| {
                    let mut v: Vec<String> = d
                        .filter_map(|e| {
                            e.ok().map(|e| e.file_name().to_string_lossy().into_owned())
                        })
                        .collect();
                    v.sort();
                    v.join(", ")
                })
                .unwrap_or_default();
            RuntimeError::NoBinary {
                shown: shown.into(),
                platforms,
            }
        } else {
            cannot_load(&e)
        }
    })?;
    // Only the ELF headers and the dynamic symbols are read, not the whole
    // library.
    let cache = object::ReadCache::new(file);
    let needs = python_symbols(&cache).map_err(|e| cannot_load(&e))?;
    drop(cache);
    if !needs.is_empty() {
        python().map_err(|e| RuntimeError::NoPython {
            shown: shown.into(),
            undefined: needs.len(),
            example: needs[0].clone(),
            source: Box::new(e),
        })?;
    }
    // SAFETY: the FMU's library is loaded as the `fmi` crate will load it;
    // its initializers are the FMU's own.
    let lib = unsafe { libloading::Library::new(path) }.map_err(|e| cannot_load(&e))?;
    if needs.is_empty() {
        return Ok(Prepared {
            python: None,
            _loaded: Some(lib),
        });
    }
    keep(lib);
    Ok(Prepared {
        python: Some(python()?),
        _loaded: None,
    })
}

/// What [`prepare`] found and holds.
#[derive(Debug)]
pub struct Prepared {
    /// The Python runtime the binary uses, if any.
    pub python: Option<&'static PythonRuntime>,
    /// The binary, loaded (`None` when it is kept loaded for good).
    _loaded: Option<libloading::Library>,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn python_symbols_of_a_native_binary_are_none() {
        let exe = std::fs::read(std::env::current_exe().unwrap()).unwrap();
        assert_eq!(
            python_symbols(exe.as_slice()).unwrap(),
            Vec::<String>::new()
        );
        // Read from the file, only what the symbol table needs: the same.
        let file = std::fs::File::open(std::env::current_exe().unwrap()).unwrap();
        assert_eq!(
            python_symbols(&object::ReadCache::new(file)).unwrap(),
            Vec::<String>::new()
        );
        assert!(python_symbols(&b"not an ELF file"[..])
            .unwrap_err()
            .to_string()
            .starts_with("not a readable ELF library"));
    }

    #[test]
    fn a_missing_binary_names_the_platforms_the_fmu_has() {
        // The FMU holds binaries for two platforms, neither the host's.
        let host = fmi2_package::Platform::host().expect("a platform FMI 2.0 names");
        let others: Vec<&str> = fmi2_package::Platform::ALL
            .iter()
            .map(|p| p.folder())
            .filter(|&f| f != host.folder())
            .take(2)
            .collect();
        let dir = std::env::temp_dir().join(format!("uaav-runtime-{}", std::process::id()));
        for folder in &others {
            std::fs::create_dir_all(dir.join("binaries").join(folder)).unwrap();
        }
        let shown = host.binary_path("X");
        let e = prepare(&dir.join(&shown), &shown).unwrap_err().to_string();
        std::fs::remove_dir_all(&dir).unwrap();
        let mut listed = others.clone();
        listed.sort();
        assert_eq!(
            e,
            format!(
                "cannot load {shown}: the FMU has no binary for this platform \
                 (binaries/ holds: {})",
                listed.join(", ")
            )
        );
    }
}
