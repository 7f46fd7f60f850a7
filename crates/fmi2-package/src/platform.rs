//! The platforms of FMI 2.0 binaries: the folder under `binaries/` and the
//! file extension (FMI 2.0.4 §2.3), from a Rust target triple or the host.

/// An FMI 2.0 binary platform: `binaries/<folder>/<modelIdentifier>.<extension>`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Platform {
    folder: &'static str,
    os: Os,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
enum Os {
    Linux,
    Windows,
    Darwin,
}

impl Platform {
    const fn new(folder: &'static str, os: Os) -> Platform {
        Platform { folder, os }
    }
    /// x86-64 Linux.
    pub const LINUX64: Platform = Platform::new("linux64", Os::Linux);
    /// 32-bit x86 Linux.
    pub const LINUX32: Platform = Platform::new("linux32", Os::Linux);
    /// x86-64 Windows.
    pub const WIN64: Platform = Platform::new("win64", Os::Windows);
    /// 32-bit x86 Windows.
    pub const WIN32: Platform = Platform::new("win32", Os::Windows);
    /// x86-64 macOS.
    pub const DARWIN64: Platform = Platform::new("darwin64", Os::Darwin);
    /// Every platform FMI 2.0 names that this crate knows.
    pub const ALL: [Platform; 5] = [
        Platform::LINUX64,
        Platform::LINUX32,
        Platform::WIN64,
        Platform::WIN32,
        Platform::DARWIN64,
    ];

    /// The folder under `binaries/`, e.g. `linux64`.
    pub fn folder(self) -> &'static str {
        self.folder
    }

    /// The shared library's extension without the dot: `so`, `dll` or `dylib`.
    pub fn extension(self) -> &'static str {
        match self.os {
            Os::Linux => "so",
            Os::Windows => "dll",
            Os::Darwin => "dylib",
        }
    }

    /// The binary's path inside the FMU, e.g. `binaries/linux64/UaavPlant.so`.
    pub fn binary_path(self, model_identifier: &str) -> String {
        format!(
            "binaries/{}/{model_identifier}.{}",
            self.folder,
            self.extension()
        )
    }

    /// The file cargo writes for the `cdylib` of package `package` on this
    /// platform: `lib<name>.so`, `<name>.dll`, `lib<name>.dylib`, with `-`
    /// of the package name as `_`.
    pub fn cdylib_file_name(self, package: &str) -> String {
        let name = package.replace('-', "_");
        match self.os {
            Os::Windows => format!("{name}.dll"),
            _ => format!("lib{name}.{}", self.extension()),
        }
    }

    /// The platform of an operating system and architecture as Rust names
    /// them (`std::env::consts::{OS, ARCH}`: `linux`, `windows`, `macos`;
    /// `x86_64`, `x86`); `None` for one FMI 2.0 has no folder for.
    pub fn from_os_arch(os: &str, arch: &str) -> Option<Platform> {
        let bits64 = match arch {
            "x86_64" => true,
            "x86" | "i386" | "i586" | "i686" => false,
            _ => return None,
        };
        match (os, bits64) {
            ("linux", true) => Some(Platform::LINUX64),
            ("linux", false) => Some(Platform::LINUX32),
            ("windows", true) => Some(Platform::WIN64),
            ("windows", false) => Some(Platform::WIN32),
            ("macos" | "darwin", true) => Some(Platform::DARWIN64),
            _ => None,
        }
    }

    /// The platform of a Rust target triple such as
    /// `x86_64-unknown-linux-gnu`, `x86_64-pc-windows-msvc`,
    /// `i686-unknown-linux-gnu` or `x86_64-apple-darwin`; a glibc suffix as
    /// cargo-zigbuild takes it (`x86_64-unknown-linux-gnu.2.17`) is ignored.
    pub fn from_target(triple: &str) -> Option<Platform> {
        let mut parts = triple.split('-');
        let arch = parts.next()?;
        let os = parts.find_map(|p| {
            let p = p.split('.').next().unwrap_or(p);
            match p {
                "linux" => Some("linux"),
                "windows" => Some("windows"),
                "darwin" => Some("macos"),
                _ => None,
            }
        })?;
        Platform::from_os_arch(os, arch)
    }

    /// The platform this code runs on, if FMI 2.0 has a folder for it.
    pub fn host() -> Option<Platform> {
        Platform::from_os_arch(std::env::consts::OS, std::env::consts::ARCH)
    }
}

impl std::fmt::Display for Platform {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.folder)
    }
}

#[cfg(test)]
mod tests {
    use super::Platform;

    #[test]
    fn target_triples_name_their_folder_and_extension() {
        for (triple, folder, path, cdylib) in [
            (
                "x86_64-unknown-linux-gnu",
                "linux64",
                "binaries/linux64/M.so",
                "libmy_fmu.so",
            ),
            (
                "x86_64-unknown-linux-gnu.2.17",
                "linux64",
                "binaries/linux64/M.so",
                "libmy_fmu.so",
            ),
            (
                "x86_64-unknown-linux-musl",
                "linux64",
                "binaries/linux64/M.so",
                "libmy_fmu.so",
            ),
            (
                "i686-unknown-linux-gnu",
                "linux32",
                "binaries/linux32/M.so",
                "libmy_fmu.so",
            ),
            (
                "x86_64-pc-windows-msvc",
                "win64",
                "binaries/win64/M.dll",
                "my_fmu.dll",
            ),
            (
                "x86_64-pc-windows-gnu",
                "win64",
                "binaries/win64/M.dll",
                "my_fmu.dll",
            ),
            (
                "i686-pc-windows-msvc",
                "win32",
                "binaries/win32/M.dll",
                "my_fmu.dll",
            ),
            (
                "x86_64-apple-darwin",
                "darwin64",
                "binaries/darwin64/M.dylib",
                "libmy_fmu.dylib",
            ),
        ] {
            let p = Platform::from_target(triple).unwrap_or_else(|| panic!("{triple}"));
            assert_eq!(p.folder(), folder, "{triple}");
            assert_eq!(p.binary_path("M"), path, "{triple}");
            assert_eq!(p.cdylib_file_name("my-fmu"), cdylib, "{triple}");
        }
    }

    #[test]
    fn targets_without_an_fmi2_folder_have_no_platform() {
        for triple in [
            "aarch64-unknown-linux-gnu",
            "wasm32-unknown-unknown",
            "x86_64-unknown-freebsd",
            "aarch64-apple-darwin",
            "",
        ] {
            assert_eq!(Platform::from_target(triple), None, "{triple}");
        }
    }

    #[test]
    fn the_host_is_the_platform_of_its_os_and_arch() {
        assert_eq!(
            Platform::host(),
            Platform::from_os_arch(std::env::consts::OS, std::env::consts::ARCH)
        );
        if cfg!(all(target_os = "linux", target_arch = "x86_64")) {
            assert_eq!(Platform::host(), Some(Platform::LINUX64));
        }
    }
}
