//! `uaav paper`: the paper's simulation (docs/design.md §6, §7) from one command.
//!
//! Finds the SSP package fmu-build wrote ([`find_package`]: the one given,
//! else the first found by the packaging library's search; it builds
//! nothing), runs the closed loop through it
//! with the project's master twice (the paper's observer, `observer.order = 1`, and
//! ours, `observer.order = 2`), and writes into the output folder:
//! `results.csv` (order 1), `results_order2.csv`, `summary.json` (the
//! metrics of [`crate::report::metrics`] for both runs, the scenario and the
//! wall time) and the figures of [`crate::report::figures`].

use std::fmt;
use std::path::{Path, PathBuf};
use std::time::Instant;

use crate::master::{self, RunConfig, RunResult, Scheme, StartValue};
use crate::report::{self, Table};

/// Which loads and which nominal model (docs/design.md §6: the default scenario and
/// the variants worth shipping).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Scenario {
    /// docs/design.md §6: the synthetic loads of eq 30, wind and waves off.
    Default,
    /// Wind (eq 6) and waves (eq 7-11) instead of eq 30.
    Physical,
    /// The default loads, with the controller's nominal mass and inertia
    /// 20% above the plant's.
    Mismatch,
}

impl Scenario {
    /// Its name on the command line and in summary.json.
    pub fn name(self) -> &'static str {
        match self {
            Scenario::Default => "default",
            Scenario::Physical => "physical",
            Scenario::Mismatch => "mismatch",
        }
    }

    /// The start values that make the scenario from the SSP's defaults.
    pub fn start_values(self) -> Vec<StartValue> {
        let set = |s: &str| s.parse::<StartValue>().expect("a well-formed start value");
        match self {
            Scenario::Default => vec![],
            Scenario::Physical => vec![
                set("plant.synthetic.enabled=false"),
                set("plant.wind.enabled=true"),
                set("plant.waves.enabled=true"),
            ],
            Scenario::Mismatch => {
                let plant = crate::physics::PlantParams::default().vehicle;
                [
                    ("mass", plant.mass),
                    ("Ix", plant.i_x),
                    ("Iy", plant.i_y),
                    ("Iz", plant.i_z),
                ]
                .iter()
                .map(|(name, v)| set(&format!("controller.nominal.vehicle.{name}={}", 1.2 * v)))
                .collect()
            }
        }
    }
}

/// A scenario name that is none of `default`, `physical`, `mismatch` (the
/// name given).
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("unknown scenario {0:?}: expected default, physical or mismatch")]
pub struct UnknownScenario(pub String);

impl std::str::FromStr for Scenario {
    type Err = UnknownScenario;
    fn from_str(s: &str) -> Result<Self, UnknownScenario> {
        match s {
            "default" => Ok(Scenario::Default),
            "physical" => Ok(Scenario::Physical),
            "mismatch" => Ok(Scenario::Mismatch),
            _ => Err(UnknownScenario(s.into())),
        }
    }
}

/// What `uaav paper` runs.
#[derive(Debug, Clone)]
pub struct PaperConfig {
    /// Output folder.
    pub out: PathBuf,
    /// The scenario (its start values come first).
    pub scenario: Scenario,
    /// The SSP package; `None`: [`find_package`].
    pub ssp: Option<PathBuf>,
    /// Start values after the scenario's (`--set`, both runs).
    pub set: Vec<StartValue>,
    /// Draw progress bars.
    pub progress: bool,
}

impl Scenario {
    /// What the observer metrics of this scenario mean, when they do not
    /// measure the observer (printed with them, and in summary.json).
    pub fn caveat(self) -> Option<&'static str> {
        match self {
            Scenario::Default => None,
            Scenario::Physical => Some(
                "the observer estimates the lumped disturbance, everything the calm-water \
                 nominal model does not predict (chiefly the change of buoyancy and immersion \
                 the waves cause), while the plant's disturbance.* holds only the wind and wave \
                 loads: the relative errors against disturbance.* measure that model \
                 difference, not observer error",
            ),
            Scenario::Mismatch => Some(
                "the observer estimates the lumped disturbance, which includes the 20 % mass and \
                 inertia error times the commanded acceleration, not only the plant's \
                 disturbance.*: its relative errors against disturbance.* measure that model \
                 error, not observer error",
            ),
        }
    }
}

/// Why the paper job failed.
#[derive(Debug)]
pub enum PaperError {
    /// The SSP package cannot be found.
    Build(String),
    /// The request cannot be run as given.
    Config(String),
    /// The co-simulation failed.
    Master(master::MasterError),
    /// Metrics or figures failed.
    Report(report::ReportError),
    /// Writing the outputs failed.
    Io(PathBuf, std::io::Error),
}

impl fmt::Display for PaperError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            PaperError::Build(m) => write!(f, "the SSP package: {m}"),
            PaperError::Config(m) => f.write_str(m),
            PaperError::Master(e) => write!(f, "{e}"),
            PaperError::Report(e) => write!(f, "{e}"),
            PaperError::Io(p, e) => write!(f, "{}: {e}", p.display()),
        }
    }
}

impl std::error::Error for PaperError {}

impl From<master::MasterError> for PaperError {
    fn from(e: master::MasterError) -> Self {
        PaperError::Master(e)
    }
}

impl From<report::ReportError> for PaperError {
    fn from(e: report::ReportError) -> Self {
        PaperError::Report(e)
    }
}

/// The package's file name as fmu-build writes it.
pub const PACKAGE: &str = "UaavClosedLoop.ssp";

/// The environment variable naming the folder that holds [`PACKAGE`].
pub const PACKAGE_DIR_VAR: &str = "UAAV_PACKAGE_DIR";

/// The command that builds the packages.
pub const BUILD_COMMAND: &str = "cargo run --release -p fmu-build";

/// The SSP package to run, as fmu-build built it (nothing is built here):
/// `given` if any (it must exist); else [`PACKAGE`] in the folder
/// `UAAV_PACKAGE_DIR` names when it is set; else the first of: next to
/// this executable, `../fmu/` from it (`target/fmu/` for a cargo-built
/// `target/release/uaav`), `target/fmu/` and `.` of the working directory
/// ([`crate::master::package::Search`]).
pub fn find_package(given: Option<&Path>) -> Result<PathBuf, PaperError> {
    if let Some(p) = given {
        return if p.is_file() {
            Ok(p.to_path_buf())
        } else {
            Err(PaperError::Build(format!(
                "--ssp {}: no such file",
                p.display()
            )))
        };
    }
    crate::master::package::Search::new(PACKAGE_DIR_VAR)
        .find(PACKAGE)
        .map_err(|e| {
            PaperError::Build(format!(
                "{e}: build the packages first with `{BUILD_COMMAND}` (it writes \
                 target/fmu/{PACKAGE}), or give --ssp PATH/{PACKAGE}"
            ))
        })
}

/// One closed-loop run of `ssp` with the scenario, the observer order and
/// then the user's start values.
fn closed_loop(ssp: &Path, config: &PaperConfig, order: i32) -> Result<RunResult, PaperError> {
    let mut run = RunConfig::new(ssp);
    run.scheme = Scheme::GaussSeidel;
    run.progress = config.progress;
    run.set = config.scenario.start_values();
    run.set.push(
        format!("controller.observer.order={order}")
            .parse()
            .expect("a well-formed start value"),
    );
    run.set.extend(config.set.iter().cloned());
    Ok(master::run(&run)?)
}

fn write(path: PathBuf, text: &str) -> Result<(), PaperError> {
    std::fs::write(&path, text).map_err(|e| PaperError::Io(path, e))
}

/// What `uaav paper` wrote.
pub struct PaperOutput {
    /// summary.json as written.
    pub summary: serde_json::Value,
    /// Every file written.
    pub files: Vec<PathBuf>,
}

/// The whole job: find the package, run both observer orders, write
/// results, summary and figures into `config.out`. A `--set` of
/// `controller.observer.order` is refused: the job runs both.
pub fn paper(config: &PaperConfig) -> Result<PaperOutput, PaperError> {
    let started = Instant::now();
    if let Some(s) = config
        .set
        .iter()
        .find(|s| s.component == "controller" && s.variable == "observer.order")
    {
        return Err(PaperError::Config(format!(
            "--set {}.{}={}: uaav paper runs both observer orders; use uaav run for one",
            s.component, s.variable, s.value
        )));
    }
    let (out, scenario) = (config.out.as_path(), config.scenario);
    let ssp = find_package(config.ssp.as_deref())?;
    std::fs::create_dir_all(out).map_err(|e| PaperError::Io(out.to_path_buf(), e))?;

    let mut files = Vec::new();
    let mut tables = Vec::new();
    let mut summaries = Vec::new();
    for (order, csv) in [(1, "results.csv"), (2, "results_order2.csv")] {
        let run = closed_loop(&ssp, config, order)?;
        let path = out.join(csv);
        write(path.clone(), &master::output::results_csv(&run))?;
        files.push(path);
        let table = Table::from_row_major(&run.columns, &run.data)?;
        let mut summary = report::summarize(&table)?;
        summary.wall_time_s = Some(run.wall_time_s);
        summaries.push((order, summary));
        tables.push(table);
    }
    files.extend(report::draw_all(
        &tables[0],
        Some(&tables[1]),
        out,
        &report::figures::FigureOptions {
            scenario: scenario.name(),
            applied_is_target: scenario == Scenario::Default,
        },
    )?);

    let mut summary = serde_json::to_value(summaries[0].1).expect("a Summary serializes");
    let extra = serde_json::json!({
        "scenario": scenario.name(),
        "scenario_caveat": scenario.caveat(),
        "set": config.set.iter().map(|s| format!("{}.{}={}", s.component, s.variable, s.value)).collect::<Vec<_>>(),
        "observer_order": 1,
        "order2": summaries[1].1,
        "package": ssp.display().to_string(),
        "total_wall_time_s": started.elapsed().as_secs_f64(),
    });
    if let (Some(map), serde_json::Value::Object(more)) = (summary.as_object_mut(), extra) {
        map.extend(more);
    }
    let path = out.join("summary.json");
    write(
        path.clone(),
        &(serde_json::to_string_pretty(&summary).expect("JSON") + "\n"),
    )?;
    files.push(path);
    Ok(PaperOutput { summary, files })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_unknown_scenario_names_the_known_ones() {
        assert_eq!("physical".parse(), Ok(Scenario::Physical));
        assert_eq!(
            "calm".parse::<Scenario>().unwrap_err().to_string(),
            "unknown scenario \"calm\": expected default, physical or mismatch"
        );
    }

    #[test]
    fn the_package_is_found_in_the_folder_the_variable_names_or_the_error_says_how_to_build_it() {
        let dir = std::env::temp_dir().join(format!("uaav-paper-find-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        // No other test of this binary reads the variable.
        std::env::set_var(PACKAGE_DIR_VAR, &dir);
        let missing = find_package(None).unwrap_err().to_string();
        std::fs::write(dir.join(PACKAGE), b"").unwrap();
        let found = find_package(None);
        std::env::remove_var(PACKAGE_DIR_VAR);
        std::fs::remove_dir_all(&dir).unwrap();
        assert!(
            missing.starts_with(&format!(
                "the SSP package: no {PACKAGE} in {}",
                dir.display()
            )),
            "{missing}"
        );
        assert!(
            missing.contains("build the packages first with `cargo run --release -p fmu-build`"),
            "{missing}"
        );
        assert_eq!(found.unwrap(), dir.join(PACKAGE));
        let given = find_package(Some(Path::new("no/such.ssp"))).unwrap_err();
        assert_eq!(
            given.to_string(),
            "the SSP package: --ssp no/such.ssp: no such file"
        );
    }
}
