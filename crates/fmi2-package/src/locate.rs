//! Finding a built package (`.fmu`, `.ssp`) without building it.

use std::path::{Path, PathBuf};

/// The folders a package is looked for in, in order.
#[derive(Debug, Clone)]
pub struct Search {
    dirs: Vec<PathBuf>,
    env_var: String,
    from_env: bool,
}

impl Search {
    /// When the environment variable `env_var` is set (and not empty): the
    /// folder it names, only. Otherwise: the folder of the running
    /// executable, `../fmu` from it (`target/fmu/` for a binary cargo put
    /// in `target/release/`), then `target/fmu/` and `.` of the working
    /// directory.
    pub fn new(env_var: &str) -> Search {
        let given = std::env::var_os(env_var).filter(|v| !v.is_empty());
        let from_env = given.is_some();
        let dirs = match given {
            Some(dir) => vec![PathBuf::from(dir)],
            None => {
                let mut dirs = Vec::new();
                if let Some(exe_dir) = std::env::current_exe()
                    .ok()
                    .and_then(|e| e.parent().map(Path::to_path_buf))
                {
                    dirs.push(exe_dir.join("..").join("fmu"));
                    dirs.insert(0, exe_dir);
                }
                dirs.push(Path::new("target").join("fmu"));
                dirs.push(PathBuf::from("."));
                dirs
            }
        };
        Search {
            dirs,
            env_var: env_var.to_string(),
            from_env,
        }
    }

    /// Also looks in `dir`, after the others (not when the environment
    /// variable chose the folder).
    pub fn also(mut self, dir: impl Into<PathBuf>) -> Search {
        if !self.from_env {
            self.dirs.push(dir.into());
        }
        self
    }

    /// The folders, in the order they are searched.
    pub fn dirs(&self) -> &[PathBuf] {
        &self.dirs
    }

    /// The first `<dir>/<file_name>` that is a file (`<file_name>` alone
    /// for the folder `.`).
    pub fn find(&self, file_name: &str) -> Result<PathBuf, NotFound> {
        self.dirs
            .iter()
            .map(|d| {
                if d == Path::new(".") {
                    PathBuf::from(file_name)
                } else {
                    d.join(file_name)
                }
            })
            .find(|p| p.is_file())
            .ok_or_else(|| NotFound {
                file_name: file_name.to_string(),
                searched: self.dirs.clone(),
                env_var: self.env_var.clone(),
                from_env: self.from_env,
            })
    }
}

/// No folder of a [`Search`] holds the package.
#[derive(Debug, Clone)]
pub struct NotFound {
    /// The package's file name.
    pub file_name: String,
    /// The folders searched, in order.
    pub searched: Vec<PathBuf>,
    /// The environment variable that names the folder.
    pub env_var: String,
    /// Whether that variable was set (then it was the only folder).
    pub from_env: bool,
}

impl std::fmt::Display for NotFound {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let dirs: Vec<String> = self
            .searched
            .iter()
            .map(|d| d.display().to_string())
            .collect();
        if self.from_env {
            write!(
                f,
                "no {} in {} (the folder {} names)",
                self.file_name,
                dirs.join(", "),
                self.env_var
            )
        } else {
            write!(
                f,
                "no {} in {} (set {} to the folder that holds it)",
                self.file_name,
                dirs.join(", "),
                self.env_var
            )
        }
    }
}

impl std::error::Error for NotFound {}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_default_folders_start_next_to_the_executable() {
        let s = Search::new("FMI2_PACKAGE_TEST_UNSET_VARIABLE").also("/elsewhere");
        let exe_dir = std::env::current_exe()
            .unwrap()
            .parent()
            .unwrap()
            .to_path_buf();
        assert_eq!(
            s.dirs(),
            [
                exe_dir.clone(),
                exe_dir.join("..").join("fmu"),
                Path::new("target").join("fmu"),
                PathBuf::from("."),
                PathBuf::from("/elsewhere"),
            ]
        );
        let e = s.find("no-such-package.ssp").unwrap_err();
        assert!(
            e.to_string().starts_with("no no-such-package.ssp in "),
            "{e}"
        );
        assert!(
            e.to_string()
                .ends_with("(set FMI2_PACKAGE_TEST_UNSET_VARIABLE to the folder that holds it)"),
            "{e}"
        );
    }

    #[test]
    fn the_environment_variable_names_the_only_folder() {
        let dir = std::env::temp_dir().join(format!("fmi2-package-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::write(dir.join("P.fmu"), b"x").unwrap();
        // The variable is private to this test.
        std::env::set_var("FMI2_PACKAGE_TEST_DIR", &dir);
        let s = Search::new("FMI2_PACKAGE_TEST_DIR").also("/elsewhere");
        assert_eq!(s.dirs(), std::slice::from_ref(&dir));
        assert_eq!(s.find("P.fmu").unwrap(), dir.join("P.fmu"));
        let e = s.find("Q.fmu").unwrap_err();
        assert_eq!(
            e.to_string(),
            format!(
                "no Q.fmu in {} (the folder FMI2_PACKAGE_TEST_DIR names)",
                dir.display()
            )
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
