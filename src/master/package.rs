//! FMU archives for the host platform, on the packaging library
//! [`fmi2_package`] (which fmu-build uses too): writing them the way
//! fmu-build does (the test fixtures), reading their binary back, finding a
//! built package.

pub use fmi2_package::{read_host_binary, NotFound, Platform, ReadError, Search};

/// The host's platform, or the error the zip layer reports when FMI 2.0
/// has no binary folder for it.
fn host() -> zip::result::ZipResult<Platform> {
    Platform::host().ok_or_else(|| {
        std::io::Error::new(
            std::io::ErrorKind::Unsupported,
            format!(
                "FMI 2.0 has no binary folder for {} {}",
                std::env::consts::ARCH,
                std::env::consts::OS
            ),
        )
        .into()
    })
}

/// An FMU archive with `binary` for the host platform: `modelDescription.xml`,
/// `binaries/<host platform>/<id>.<ext>` (e.g. `binaries/linux64/<id>.so`) and
/// `documentation/index.html`, deterministic ([`fmi2_package::Fmu::write`]).
pub fn pack_fmu(id: &str, xml: &str, binary: &[u8], doc: &str) -> zip::result::ZipResult<Vec<u8>> {
    pack_fmu_with_documentation(id, xml, binary, doc, &[])
}

/// [`pack_fmu`] with more documentation files: each `(path, bytes)` of
/// `files` becomes `documentation/<path>` (a relative path with `/`
/// separators, e.g. `licenses/LICENSE-MIT`), sorted by path, with its
/// folders; a path that is absolute or climbs out of `documentation/` is
/// refused.
pub fn pack_fmu_with_documentation(
    id: &str,
    xml: &str,
    binary: &[u8],
    doc: &str,
    files: &[(&str, &[u8])],
) -> zip::result::ZipResult<Vec<u8>> {
    fmi2_package::Fmu {
        model_identifier: id,
        model_description: xml,
        binaries: &[(host()?, binary)],
        documentation: doc,
        documentation_files: files,
    }
    .write()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_packed_binary_reads_back_for_the_host() {
        let Some(platform) = Platform::host() else {
            return;
        };
        let fmu = pack_fmu("M", "<fmiModelDescription/>", b"library", "<html/>").unwrap();
        assert_eq!(read_host_binary(&fmu, "M").unwrap(), b"library");
        assert_eq!(fmi2_package::platforms(&fmu).unwrap(), [platform.folder()]);
        assert!(read_host_binary(&fmu, "N")
            .unwrap_err()
            .to_string()
            .contains(&platform.binary_path("N")));
    }
}
