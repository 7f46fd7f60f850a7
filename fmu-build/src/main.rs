//! `cargo run --release -p fmu-build`: builds every FMU of the workspace.
//!
//! For each FMU it builds the cdylib (profile [`SHIPPED_PROFILE`]) for [`SHIPPED_TARGET`] against
//! glibc [`SHIPPED_GLIBC`] with cargo-zigbuild (zig as the linker, so the
//! binary loads on Linux distributions as old as that glibc), writes the generated
//! `modelDescription.xml` into `modelDescription/<id>.xml` (the copy kept in
//! the repository, which a test compares against the generator) and packs
//! `target/fmu/<id>.fmu` with the packaging library `fmi2-package` (the
//! binary under the platform folder of the target), with the workspace's
//! licence texts under `documentation/licenses/`. Archives are
//! deterministic: sorted entries, fixed timestamps and permissions, so an
//! unchanged build is byte-identical.
//!
//! fmu-build runs the workspace's `.venv/bin/cargo-zigbuild` when there is
//! one, else `cargo-zigbuild` from `PATH`. cargo-zigbuild finds zig as
//! `python3 -m ziglang` or `zig` on `PATH`; unless
//! `CARGO_ZIGBUILD_PYTHON_PATH` is set, fmu-build points it at the
//! workspace's `.venv/bin/python` when there is one (tests/run and
//! tools/main install both wheels there).

use std::error::Error;
use std::fs;
use std::path::{Path, PathBuf};
use std::process::Command;

use fmi2_package::{Fmu, Platform};
use uaav::interface::closed_loop_connections;
use uaav::master::ssp::{self, Connection, Experiment, SspFmu, SystemStructure};

/// One FMU of the workspace. Its package builds the cdylib and a
/// `<package>-describe` binary that prints the modelDescription.xml (and,
/// with `--doc`, documentation/index.html) generated from the FMU's one
/// variable declaration. (fmu-build runs that binary instead of linking the
/// FMU crates: two FMUs in one binary would clash on their fmi2* symbols,
/// and one cargo invocation builds both with the same features.)
struct FmuCrate {
    /// Cargo package.
    package: &'static str,
    /// modelIdentifier: the name of the shared library inside the FMU.
    model_identifier: &'static str,
}

/// The Rust target of the shipped binaries (x86-64 Linux, `linux64`).
const SHIPPED_TARGET: &str = "x86_64-unknown-linux-gnu";

/// The glibc the shipped binaries are linked against: they need no newer
/// one (tests/fmpy/test_documentation.py checks their symbol versions).
const SHIPPED_GLIBC: &str = "2.17";

/// The Cargo profile of the shipped binaries (Cargo.toml: one codegen unit,
/// thin LTO).
const SHIPPED_PROFILE: &str = "dist";

/// How the build tools are installed, for the error when they are missing.
const ZIGBUILD_HELP: &str = "it needs cargo-zigbuild and zig (the cargo-zigbuild and \
    ziglang wheels in .venv): `ensure_zigbuild` of tests/lib.sh installs both at their pinned \
    versions (tests/run and tools/main run it)";

/// The licence texts at the workspace root that every FMU carries as
/// `documentation/licenses/<name>` (its documentation page links them).
const LICENSE_FILES: [&str; 2] = ["LICENSE-MIT", "LICENSE-APACHE"];

const FMUS: &[FmuCrate] = &[
    FmuCrate {
        package: "uaav-plant",
        model_identifier: "UaavPlant",
    },
    FmuCrate {
        package: "uaav-controller",
        model_identifier: "UaavController",
    },
];

/// Runs `<target>/release/<package>-describe [args]` and returns its output.
fn describe(target: &Path, package: &str, args: &[&str]) -> Result<String, Box<dyn Error>> {
    let exe = target.join("release").join(format!("{package}-describe"));
    let out = Command::new(&exe)
        .args(args)
        .output()
        .map_err(|e| format!("{}: {e}", exe.display()))?;
    if !out.status.success() {
        return Err(format!("{} failed ({})", exe.display(), out.status).into());
    }
    Ok(String::from_utf8(out.stdout)?)
}

fn main() {
    if let Err(e) = run() {
        eprintln!("fmu-build: {e}");
        std::process::exit(1);
    }
}

fn run() -> Result<(), Box<dyn Error>> {
    let workspace = Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .ok_or("fmu-build must live inside the workspace")?
        .to_path_buf();
    let target = std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .map(|p| {
            if p.is_absolute() {
                p
            } else {
                workspace.join(p)
            }
        })
        .unwrap_or_else(|| workspace.join("target"));

    let packages: Vec<&str> = FMUS.iter().flat_map(|f| ["-p", f.package]).collect();
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    // The describe binaries run here: built for the host, with every binary
    // of the workspace. (Cargo unifies features over the packages a command
    // names: `-p` of the FMU crates alone would build `uaav` and a dozen
    // crates below it a second time, with other features than the
    // workspace's build and tests use. After `cargo build --release
    // --workspace --bins`, as tests/run and tools/main do, this is a no-op.)
    let status = Command::new(&cargo)
        .current_dir(&workspace)
        .args(["build", "--release", "--locked", "--workspace", "--bins"])
        .status()?;
    if !status.success() {
        return Err(format!("cargo build of the workspace's binaries failed ({status})").into());
    }
    // The shipped cdylibs: for SHIPPED_TARGET against glibc SHIPPED_GLIBC.
    let platform = Platform::from_target(SHIPPED_TARGET)
        .ok_or_else(|| format!("{SHIPPED_TARGET} has no FMI 2.0 platform folder"))?;
    let venv_bin = workspace.join(".venv").join("bin");
    let venv_zigbuild = venv_bin.join("cargo-zigbuild");
    let mut zigbuild = Command::new(if venv_zigbuild.is_file() {
        venv_zigbuild.into_os_string()
    } else {
        "cargo-zigbuild".into()
    });
    // Run from the target directory, not the workspace: zig 0.17 reports its
    // library directory relative to the working directory when it lies
    // below it (.venv/...), cargo-zigbuild hands that path to bindgen, and
    // fmi-sys's build script, which runs in its own directory, then finds
    // no stddef.h. From a directory that does not contain .venv the path is
    // absolute.
    fs::create_dir_all(&target)?;
    zigbuild
        .current_dir(&target)
        .env("CARGO", &cargo)
        .args([
            "zigbuild",
            "--profile",
            SHIPPED_PROFILE,
            "--locked",
            "--lib",
        ])
        .arg("--manifest-path")
        .arg(workspace.join("Cargo.toml"))
        .arg("--target-dir")
        .arg(&target)
        .arg("--target")
        .arg(format!("{SHIPPED_TARGET}.{SHIPPED_GLIBC}"))
        .args(&packages);
    let venv_python = venv_bin.join("python");
    if std::env::var_os("CARGO_ZIGBUILD_PYTHON_PATH").is_none() && venv_python.is_file() {
        zigbuild.env("CARGO_ZIGBUILD_PYTHON_PATH", &venv_python);
    }
    let status = zigbuild
        .status()
        .map_err(|e| format!("cannot start cargo zigbuild: {e}"))?;
    if !status.success() {
        return Err(
            format!("cargo zigbuild of {packages:?} failed ({status}); {ZIGBUILD_HELP}").into(),
        );
    }

    let out_dir = target.join("fmu");
    fs::create_dir_all(&out_dir)?;
    let md_dir = workspace.join("modelDescription");
    fs::create_dir_all(&md_dir)?;
    let licenses = LICENSE_FILES
        .iter()
        .map(|name| {
            let path = workspace.join(name);
            let text = fs::read(&path).map_err(|e| format!("{}: {e}", path.display()))?;
            Ok((format!("licenses/{name}"), text))
        })
        .collect::<Result<Vec<(String, Vec<u8>)>, String>>()?;
    let documentation: Vec<(&str, &[u8])> = licenses
        .iter()
        .map(|(path, text)| (path.as_str(), text.as_slice()))
        .collect();
    let mut archives = Vec::new();
    for fmu in FMUS {
        let xml = describe(&target, fmu.package, &[])?;
        write_if_changed(
            &md_dir.join(format!("{}.xml", fmu.model_identifier)),
            xml.as_bytes(),
        )?;
        let lib = target
            .join(SHIPPED_TARGET)
            .join(SHIPPED_PROFILE)
            .join(platform.cdylib_file_name(fmu.package));
        let binary = fs::read(&lib).map_err(|e| format!("{}: {e}", lib.display()))?;
        let archive = Fmu {
            model_identifier: fmu.model_identifier,
            model_description: &xml,
            binaries: &[(platform, &binary)],
            documentation: &describe(&target, fmu.package, &["--doc"])?,
            documentation_files: &documentation,
        }
        .write()?;
        let path = out_dir.join(format!("{}.fmu", fmu.model_identifier));
        write_if_changed(&path, &archive)?;
        println!("fmu-build: {} ({} bytes)", path.display(), archive.len());
        archives.push(archive);
    }

    // The closed loop of docs/design.md §5 as an SSP 1.0 package, default experiment of
    // docs/design.md §6 (0 ... 2.5 s, 1 ms).
    let fmus = [
        SspFmu {
            component: "plant",
            file_name: "UaavPlant.fmu",
            bytes: &archives[0],
        },
        SspFmu {
            component: "controller",
            file_name: "UaavController.fmu",
            bytes: &archives[1],
        },
    ];
    let connections: Vec<Connection> = closed_loop_connections("plant", "controller")
        .map(|(a, x, b, y)| Connection::new(a, x, b, y))
        .collect();
    let experiment = Experiment {
        start_time: Some(0.0),
        stop_time: Some(2.5),
        step_size: Some(1e-3),
    };
    let structure = SystemStructure::from_fmus("UaavClosedLoop", &fmus, &connections, experiment)?;
    let package = ssp::write(&structure, &fmus)?;
    let path = out_dir.join("UaavClosedLoop.ssp");
    write_if_changed(&path, &package)?;
    println!("fmu-build: {} ({} bytes)", path.display(), package.len());
    Ok(())
}

/// Writes `bytes` unless the file already holds exactly them (keeps mtimes
/// of unchanged outputs, so downstream staleness checks stay meaningful).
/// A changed file is written beside it and renamed over it, so that a
/// reader (a simulation loading the FMU while it is rebuilt) sees the old
/// file or the new one, never part of one.
fn write_if_changed(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    if fs::read(path).is_ok_and(|old| old == bytes) {
        return Ok(());
    }
    let name = path.file_name().unwrap_or_default().to_string_lossy();
    let partial = path.with_file_name(format!(".{name}.{}.partial", std::process::id()));
    fs::write(&partial, bytes)?;
    fs::rename(&partial, path).inspect_err(|_| {
        let _ = fs::remove_file(&partial);
    })
}
