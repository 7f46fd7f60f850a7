//! `cargo run --release -p fmu-build`: builds every FMU of the workspace.
//!
//! For each FMU it builds the release cdylib, writes the generated
//! `modelDescription.xml` into `modelDescription/<id>.xml` (the copy kept in
//! the repository, which a test compares against the generator) and packs
//! `target/fmu/<id>.fmu`. Archives are deterministic: fixed entry order,
//! timestamps and permissions, so an unchanged build is byte-identical.

use std::error::Error;
use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::Command;

use zip::write::SimpleFileOptions;
use zip::{CompressionMethod, DateTime, ZipWriter};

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
        let archive = pack(fmu.model_identifier, &xml, &binary, &(fmu.documentation)())?;
        let path = out_dir.join(format!("{}.fmu", fmu.model_identifier));
        write_if_changed(&path, &archive)?;
        println!("fmu-build: {} ({} bytes)", path.display(), archive.len());
    }
    Ok(())
}

/// The FMU archive: modelDescription.xml, the linux64 binary and the
/// documentation, in this order, with fixed metadata.
fn pack(id: &str, xml: &str, binary: &[u8], doc: &str) -> zip::result::ZipResult<Vec<u8>> {
    let mut zip = ZipWriter::new(std::io::Cursor::new(Vec::new()));
    let file = SimpleFileOptions::default()
        .compression_method(CompressionMethod::Deflated)
        .last_modified_time(DateTime::default())
        .unix_permissions(0o644);
    let dir = file
        .compression_method(CompressionMethod::Stored)
        .unix_permissions(0o755);
    zip.start_file("modelDescription.xml", file)?;
    zip.write_all(xml.as_bytes())?;
    zip.add_directory("binaries/", dir)?;
    zip.add_directory("binaries/linux64/", dir)?;
    zip.start_file(
        format!("binaries/linux64/{id}.so"),
        file.unix_permissions(0o755),
    )?;
    zip.write_all(binary)?;
    zip.add_directory("documentation/", dir)?;
    zip.start_file("documentation/index.html", file)?;
    zip.write_all(doc.as_bytes())?;
    Ok(zip.finish()?.into_inner())
}

/// Writes `bytes` unless the file already holds exactly them (keeps mtimes
/// of unchanged outputs, so downstream staleness checks stay meaningful).
fn write_if_changed(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    if fs::read(path).is_ok_and(|old| old == bytes) {
        return Ok(());
    }
    fs::write(path, bytes)
}
