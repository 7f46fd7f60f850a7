//! `cargo run --release -p fmu-build`: builds every FMU of the workspace.
//!
//! For each FMU it builds the release cdylib, writes the generated
//! `modelDescription.xml` into `modelDescription/<id>.xml` (the copy kept in
//! the repository, which a test compares against the generator) and packs
//! `target/fmu/<id>.fmu`. Archives are deterministic: fixed entry order,
//! timestamps and permissions, so an unchanged build is byte-identical.

use std::error::Error;
use std::fs;
use std::path::{Path, PathBuf};
use std::process::Command;

use uaav::interface::closed_loop_connections;
use uaav::master::package::pack_fmu;
use uaav::master::ssp::{self, Connection, Experiment, SspFmu, SystemStructure};

/// One FMU of the workspace: where its code is and how to describe it.
struct FmuCrate {
    /// Cargo package that builds the cdylib.
    package: &'static str,
    /// modelIdentifier: the name of the shared library inside the FMU.
    model_identifier: &'static str,
    model_description: fn() -> String,
    documentation: fn() -> String,
}

const FMUS: &[FmuCrate] = &[
    FmuCrate {
        package: "uaav-plant",
        model_identifier: uaav_plant::MODEL_IDENTIFIER,
        model_description: uaav_plant::model_description_xml,
        documentation: uaav_plant::documentation_html,
    },
    FmuCrate {
        package: "uaav-controller",
        model_identifier: uaav_controller::MODEL_IDENTIFIER,
        model_description: uaav_controller::model_description_xml,
        documentation: uaav_controller::documentation_html,
    },
];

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
    let status = Command::new(cargo)
        .current_dir(&workspace)
        .args(["build", "--release", "--locked", "--lib"])
        .args(&packages)
        .status()?;
    if !status.success() {
        return Err(format!("cargo build of {packages:?} failed ({status})").into());
    }

    let out_dir = target.join("fmu");
    fs::create_dir_all(&out_dir)?;
    let md_dir = workspace.join("modelDescription");
    fs::create_dir_all(&md_dir)?;
    let mut archives = Vec::new();
    for fmu in FMUS {
        let xml = (fmu.model_description)();
        write_if_changed(
            &md_dir.join(format!("{}.xml", fmu.model_identifier)),
            xml.as_bytes(),
        )?;
        let lib = target
            .join("release")
            .join(format!("lib{}.so", fmu.package.replace('-', "_")));
        let binary = fs::read(&lib).map_err(|e| format!("{}: {e}", lib.display()))?;
        let archive = pack_fmu(fmu.model_identifier, &xml, &binary, &(fmu.documentation)())?;
        let path = out_dir.join(format!("{}.fmu", fmu.model_identifier));
        write_if_changed(&path, &archive)?;
        println!("fmu-build: {} ({} bytes)", path.display(), archive.len());
        archives.push(archive);
    }

    // The closed loop of SPEC 5 as an SSP 1.0 package, default experiment of
    // SPEC 6 (0 ... 2.5 s, 1 ms).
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
fn write_if_changed(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    if fs::read(path).is_ok_and(|old| old == bytes) {
        return Ok(());
    }
    fs::write(path, bytes)
}
