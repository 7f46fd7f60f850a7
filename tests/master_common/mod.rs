//! Shared helpers of the master tests: the fixture FMUs (tests/fixtures:
//! `Sine` and `Lag`, built and packed here, once per test binary), SSP
//! packages of small systems made of them, and running the `uaav` binary.
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::sync::OnceLock;

use uaav::master::ssp::{self, Connection, Experiment, SspFmu, SystemStructure};

/// The packed fixture FMUs.
pub struct Fixtures {
    /// `Sine.fmu`: y = amplitude sin(omega t).
    pub sine: Vec<u8>,
    /// `Lag.fmu`: T x' = u - x, y = x + d u.
    pub lag: Vec<u8>,
}

/// The `uaav` binary under test.
pub fn uaav_exe() -> PathBuf {
    PathBuf::from(env!("CARGO_BIN_EXE_uaav"))
}

/// Builds the fixture crates (cdylib and the XML printer) into the target
/// directory of this test build and packs `Sine.fmu` and `Lag.fmu`.
pub fn fixtures() -> &'static Fixtures {
    static F: OnceLock<Fixtures> = OnceLock::new();
    F.get_or_init(|| {
        let exe = uaav_exe();
        let profile_dir = exe.parent().expect("binary has a directory");
        let target = profile_dir.parent().expect("profile dir has a parent");
        let release = profile_dir.file_name().is_some_and(|n| n == "release");
        let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
        let mut cmd = Command::new(cargo);
        cmd.current_dir(env!("CARGO_MANIFEST_DIR"))
            // The whole workspace's libraries and binaries, not `-p` of the
            // two: cargo unifies features over the packages a command
            // names, and with the workspace's features (those of the test
            // build that runs this) nothing below the fixtures is rebuilt.
            .args(["build", "--locked", "--workspace", "--lib", "--bins"])
            .arg("--target-dir")
            .arg(target);
        if release {
            cmd.arg("--release");
        }
        let status = cmd.status().expect("run cargo");
        assert!(status.success(), "building the fixture FMUs failed");
        let pack_one = |krate: &str, id: &str| {
            let lib = profile_dir.join(format!("lib{}.so", krate.replace('-', "_")));
            let binary = std::fs::read(&lib).unwrap_or_else(|e| panic!("{}: {e}", lib.display()));
            let printer = profile_dir.join(format!("{krate}-xml"));
            let text = |args: &[&str]| {
                let out = Command::new(&printer)
                    .args(args)
                    .output()
                    .expect("run XML printer");
                assert!(out.status.success());
                String::from_utf8(out.stdout).expect("UTF-8")
            };
            pack(id, &text(&[]), &binary, &text(&["--doc"]))
        };
        Fixtures {
            sine: pack_one("fmu-sine", "Sine"),
            lag: pack_one("fmu-lag", "Lag"),
        }
    })
}

/// An FMU archive in the layout fmu-build writes.
pub fn pack(id: &str, xml: &str, binary: &[u8], doc: &str) -> Vec<u8> {
    uaav::master::package::pack_fmu(id, xml, binary, doc).expect("pack the FMU")
}

/// Which fixture a component instantiates.
#[derive(Clone, Copy, Debug)]
pub enum Kind {
    /// `Sine.fmu`.
    Sine,
    /// `Lag.fmu`.
    Lag,
}

/// The SSP package of `components` wired by `connections`.
pub fn package(
    name: &str,
    components: &[(&str, Kind)],
    connections: &[Connection],
    experiment: Experiment,
) -> (SystemStructure, Vec<u8>) {
    let f = fixtures();
    let fmus: Vec<SspFmu<'_>> = components
        .iter()
        .map(|&(c, k)| match k {
            Kind::Sine => SspFmu {
                component: c,
                file_name: "Sine.fmu",
                bytes: &f.sine,
            },
            Kind::Lag => SspFmu {
                component: c,
                file_name: "Lag.fmu",
                bytes: &f.lag,
            },
        })
        .collect();
    let s = SystemStructure::from_fmus(name, &fmus, connections, experiment).expect("structure");
    let bytes = ssp::write(&s, &fmus).expect("write SSP");
    (s, bytes)
}

/// The chain `src (Sine) -> lag1 (Lag, feedthrough y) -> lag2 (Lag)`,
/// listed backwards (lag2, lag1, src; the lag1 -> lag2 connection first) so
/// that only a real feedthrough ordering gets Gauss-Seidel right.
/// 0 to 1 s, step 1 ms.
pub fn chain_package() -> Vec<u8> {
    package(
        "Chain",
        &[
            ("lag2", Kind::Lag),
            ("lag1", Kind::Lag),
            ("src", Kind::Sine),
        ],
        &[
            Connection::new("lag1", "y", "lag2", "u"),
            Connection::new("src", "y", "lag1", "u"),
        ],
        Experiment {
            start_time: Some(0.0),
            stop_time: Some(1.0),
            step_size: Some(1e-3),
        },
    )
    .1
}

/// A fresh scratch directory under the target directory.
pub fn scratch(name: &str) -> PathBuf {
    let dir = uaav_exe().parent().unwrap().join("master-tests").join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Writes `bytes` to `dir/name` and returns the path.
pub fn write_file(dir: &Path, name: &str, bytes: &[u8]) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, bytes).unwrap();
    p
}

/// Runs `uaav run SSP --out OUT ARGS...`.
pub fn uaav_run(ssp: &Path, out: &Path, args: &[&str]) -> Output {
    Command::new(uaav_exe())
        .arg("run")
        .arg(ssp)
        .arg("--out")
        .arg(out)
        .args(args)
        .output()
        .expect("run uaav")
}

/// A parsed results.csv: header and rows.
pub struct Table {
    /// Column names.
    pub columns: Vec<String>,
    /// Rows of numbers.
    pub rows: Vec<Vec<f64>>,
}

impl Table {
    /// Reads `dir/results.csv`.
    pub fn read(dir: &Path) -> Self {
        let text = std::fs::read_to_string(dir.join("results.csv")).expect("results.csv");
        let mut lines = text.lines();
        let columns = lines
            .next()
            .expect("header")
            .split(',')
            .map(String::from)
            .collect();
        let rows = lines
            .map(|l| l.split(',').map(|v| v.parse().expect("number")).collect())
            .collect();
        Self { columns, rows }
    }

    /// Column `name`.
    pub fn col(&self, name: &str) -> Vec<f64> {
        let j = self
            .columns
            .iter()
            .position(|c| c == name)
            .unwrap_or_else(|| panic!("no column {name} in {:?}", self.columns));
        self.rows.iter().map(|r| r[j]).collect()
    }
}
