//! Writing an FMU archive deterministically, and reading a binary out of one.

use std::io::{Cursor, Read, Write};

use zip::result::{ZipError, ZipResult};
use zip::write::SimpleFileOptions;
use zip::{CompressionMethod, DateTime, ZipArchive, ZipWriter};

use crate::Platform;

/// What goes into one `.fmu`.
#[derive(Debug, Clone, Copy)]
pub struct Fmu<'a> {
    /// The modelIdentifier: the binaries' file name without extension.
    pub model_identifier: &'a str,
    /// `modelDescription.xml`.
    pub model_description: &'a str,
    /// One shared library per platform, as `binaries/<folder>/<id>.<ext>`.
    pub binaries: &'a [(Platform, &'a [u8])],
    /// `documentation/index.html`.
    pub documentation: &'a str,
    /// More documentation files: each `(path, bytes)` becomes
    /// `documentation/<path>`, `path` relative with `/` separators (e.g.
    /// `licenses/LICENSE-MIT`).
    pub documentation_files: &'a [(&'a str, &'a [u8])],
}

fn invalid(message: String) -> ZipError {
    std::io::Error::new(std::io::ErrorKind::InvalidInput, message).into()
}

impl Fmu<'_> {
    /// The archive's bytes: `modelDescription.xml`, the binaries sorted by
    /// platform folder, `documentation/index.html` and the other
    /// documentation files sorted by path, each folder before what it holds.
    /// Every entry has the timestamp 1980-01-01 00:00, files 0644 (binaries
    /// 0755) and folders 0755, so the same contents give the same bytes. A
    /// platform given twice, a documentation path given twice or one that
    /// is absolute or climbs out of `documentation/` is refused.
    pub fn write(&self) -> ZipResult<Vec<u8>> {
        let mut binaries = self.binaries.to_vec();
        binaries.sort_by_key(|(p, _)| p.folder());
        if let Some(w) = binaries.windows(2).find(|w| w[0].0 == w[1].0) {
            return Err(invalid(format!("two binaries for platform {}", w[0].0)));
        }
        let mut files = self.documentation_files.to_vec();
        files.sort_by_key(|(path, _)| *path);
        for (k, (path, _)) in files.iter().enumerate() {
            if path
                .split('/')
                .any(|p| p.is_empty() || p == "." || p == "..")
            {
                return Err(invalid(format!(
                    "documentation file `{path}` is not a plain relative path"
                )));
            }
            if *path == "index.html" || k > 0 && files[k - 1].0 == *path {
                return Err(invalid(format!(
                    "documentation file `{path}` is given twice"
                )));
            }
        }

        let mut zip = ZipWriter::new(Cursor::new(Vec::new()));
        let file = SimpleFileOptions::default()
            .compression_method(CompressionMethod::Deflated)
            .last_modified_time(DateTime::default())
            .unix_permissions(0o644);
        let dir = file
            .compression_method(CompressionMethod::Stored)
            .unix_permissions(0o755);
        zip.start_file("modelDescription.xml", file)?;
        zip.write_all(self.model_description.as_bytes())?;
        zip.add_directory("binaries/", dir)?;
        for (platform, bytes) in &binaries {
            zip.add_directory(format!("binaries/{}/", platform.folder()), dir)?;
            zip.start_file(
                platform.binary_path(self.model_identifier),
                file.unix_permissions(0o755),
            )?;
            zip.write_all(bytes)?;
        }
        zip.add_directory("documentation/", dir)?;
        zip.start_file("documentation/index.html", file)?;
        zip.write_all(self.documentation.as_bytes())?;
        let mut folders: Vec<String> = Vec::new();
        for (path, bytes) in &files {
            let parts: Vec<&str> = path.split('/').collect();
            for depth in 1..parts.len() {
                let folder = format!("documentation/{}/", parts[..depth].join("/"));
                if !folders.contains(&folder) {
                    zip.add_directory(folder.as_str(), dir)?;
                    folders.push(folder);
                }
            }
            zip.start_file(format!("documentation/{path}"), file)?;
            zip.write_all(bytes)?;
        }
        Ok(zip.finish()?.into_inner())
    }
}

/// Why a binary could not be read out of an FMU.
#[derive(Debug)]
pub enum ReadError {
    /// The bytes are not a readable zip archive.
    Zip(ZipError),
    /// FMI 2.0 has no platform folder for the host.
    NoHostPlatform {
        /// `std::env::consts::OS`.
        os: &'static str,
        /// `std::env::consts::ARCH`.
        arch: &'static str,
    },
    /// The FMU has no binary at `path`.
    Missing {
        /// The path looked for, e.g. `binaries/linux64/X.so`.
        path: String,
        /// The folders `binaries/` holds, sorted.
        platforms: Vec<String>,
    },
}

impl std::fmt::Display for ReadError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            ReadError::Zip(e) => write!(f, "not a readable FMU archive: {e}"),
            ReadError::NoHostPlatform { os, arch } => {
                write!(f, "FMI 2.0 has no binary folder for {arch} {os}")
            }
            ReadError::Missing { path, platforms } => write!(
                f,
                "the FMU has no {path} (binaries/ holds: {})",
                if platforms.is_empty() {
                    "nothing".to_string()
                } else {
                    platforms.join(", ")
                }
            ),
        }
    }
}

impl std::error::Error for ReadError {}

impl From<ZipError> for ReadError {
    fn from(e: ZipError) -> Self {
        ReadError::Zip(e)
    }
}

/// The platform folders under `binaries/` of the FMU in `fmu`, sorted.
pub fn platforms(fmu: &[u8]) -> ZipResult<Vec<String>> {
    let archive = ZipArchive::new(Cursor::new(fmu))?;
    let mut found = Vec::new();
    for name in archive.file_names() {
        let name = name?;
        if let Some((folder, _)) = name
            .strip_prefix("binaries/")
            .and_then(|rest| rest.split_once('/'))
        {
            found.push(folder.to_string());
        }
    }
    found.sort();
    found.dedup();
    Ok(found)
}

/// The bytes of `binaries/<platform>/<model_identifier>.<ext>` of the FMU in `fmu`.
pub fn read_binary(
    fmu: &[u8],
    model_identifier: &str,
    platform: Platform,
) -> Result<Vec<u8>, ReadError> {
    let path = platform.binary_path(model_identifier);
    let mut archive = ZipArchive::new(Cursor::new(fmu))?;
    let mut entry = match archive.by_name(&path) {
        Ok(entry) => entry,
        Err(ZipError::FileNotFound) => {
            return Err(ReadError::Missing {
                path,
                platforms: platforms(fmu)?,
            })
        }
        Err(e) => return Err(e.into()),
    };
    let mut bytes = Vec::new();
    entry
        .read_to_end(&mut bytes)
        .map_err(|e| ReadError::Zip(e.into()))?;
    Ok(bytes)
}

/// [`read_binary`] for the host's platform ([`Platform::host`]).
pub fn read_host_binary(fmu: &[u8], model_identifier: &str) -> Result<Vec<u8>, ReadError> {
    let platform = Platform::host().ok_or(ReadError::NoHostPlatform {
        os: std::env::consts::OS,
        arch: std::env::consts::ARCH,
    })?;
    read_binary(fmu, model_identifier, platform)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn names(bytes: &[u8]) -> Vec<String> {
        let archive = ZipArchive::new(Cursor::new(bytes)).unwrap();
        archive
            .file_names()
            .map(|n| n.unwrap().into_owned())
            .collect()
    }

    fn fmu<'a>(binaries: &'a [(Platform, &'a [u8])], files: &'a [(&'a str, &'a [u8])]) -> Fmu<'a> {
        Fmu {
            model_identifier: "M",
            model_description: "<fmiModelDescription/>",
            binaries,
            documentation: "<html/>",
            documentation_files: files,
        }
    }

    #[test]
    fn entries_are_sorted_and_the_bytes_do_not_depend_on_the_order_given() {
        let mut binaries = [(Platform::WIN64, &b"dll"[..]), (Platform::LINUX64, b"so")];
        let mut files = [
            ("licenses/B", &b"b"[..]),
            ("licenses/A", b"a"),
            ("notes.txt", b"n"),
        ];
        let a = fmu(&binaries, &files).write().unwrap();
        binaries.reverse();
        files.reverse();
        let b = fmu(&binaries, &files).write().unwrap();
        assert_eq!(a, b);
        assert_eq!(
            names(&a),
            [
                "modelDescription.xml",
                "binaries/",
                "binaries/linux64/",
                "binaries/linux64/M.so",
                "binaries/win64/",
                "binaries/win64/M.dll",
                "documentation/",
                "documentation/index.html",
                "documentation/licenses/",
                "documentation/licenses/A",
                "documentation/licenses/B",
                "documentation/notes.txt",
            ]
        );
        let mut archive = ZipArchive::new(Cursor::new(&a[..])).unwrap();
        for k in 0..archive.len() {
            let e = archive.by_index(k).unwrap();
            let name = e.name().unwrap().into_owned();
            assert_eq!(e.last_modified(), Some(DateTime::default()), "{name}");
            let mode = if e.is_dir() || name.starts_with("binaries/") {
                0o755
            } else {
                0o644
            };
            assert_eq!(e.unix_mode().map(|m| m & 0o777), Some(mode), "{name}");
        }
    }

    #[test]
    fn a_binary_reads_back_for_its_platform_and_a_missing_one_names_what_is_there() {
        let bytes = fmu(
            &[(Platform::LINUX64, b"so"), (Platform::WIN32, b"dll")],
            &[],
        )
        .write()
        .unwrap();
        assert_eq!(platforms(&bytes).unwrap(), ["linux64", "win32"]);
        assert_eq!(read_binary(&bytes, "M", Platform::LINUX64).unwrap(), b"so");
        assert_eq!(read_binary(&bytes, "M", Platform::WIN32).unwrap(), b"dll");
        let e = read_binary(&bytes, "M", Platform::DARWIN64).unwrap_err();
        assert_eq!(
            e.to_string(),
            "the FMU has no binaries/darwin64/M.dylib (binaries/ holds: linux64, win32)"
        );
        if Platform::host() == Some(Platform::LINUX64) {
            assert_eq!(read_host_binary(&bytes, "M").unwrap(), b"so");
        }
        assert!(matches!(
            read_binary(b"not a zip", "M", Platform::LINUX64),
            Err(ReadError::Zip(_))
        ));
    }

    #[test]
    fn bad_documentation_paths_and_repeated_entries_are_refused() {
        for files in [
            &[("/etc/passwd", &b""[..])][..],
            &[("../x", &b""[..])],
            &[("a//b", &b""[..])],
            &[("./a", &b""[..])],
            &[("index.html", &b""[..])],
            &[("a", &b""[..]), ("a", &b""[..])],
        ] {
            assert!(fmu(&[], files).write().is_err(), "{files:?}");
        }
        let twice = [
            (Platform::LINUX64, &b"1"[..]),
            (Platform::LINUX64, &b"2"[..]),
        ];
        assert!(fmu(&twice, &[]).write().is_err());
    }
}
