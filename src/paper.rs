//! `uaav paper`: the paper's simulation (SPEC 6, 7) from one command.
//!
//! Builds the FMUs and the SSP package with fmu-build (cargo decides whether
//! anything is stale), runs the closed loop through the SSP with the
//! project's master twice (the paper's observer, `observer.order = 1`, and
//! ours, `observer.order = 2`), and writes into the output folder:
//! `results.csv` (order 1), `results_order2.csv`, `summary.json` (the
//! metrics of [`crate::report::metrics`] for both runs, the scenario and the
//! wall time) and the figures of [`crate::report::figures`].

use std::fmt;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;

use crate::master::{self, RunConfig, RunResult, Scheme, StartValue};
use crate::report::{self, Table};

/// Which loads and which nominal model (SPEC 6: the default scenario and
/// the variants worth shipping).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Scenario {
    /// SPEC 6: the synthetic loads of eq 30, wind and waves off.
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

impl std::str::FromStr for Scenario {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "default" => Ok(Scenario::Default),
            "physical" => Ok(Scenario::Physical),
            "mismatch" => Ok(Scenario::Mismatch),
            _ => Err(format!(
                "unknown scenario {s:?}: expected default, physical or mismatch"
            )),
        }
    }
}

/// Why the paper job failed.
#[derive(Debug)]
pub enum PaperError {
    /// Building the FMUs failed.
    Build(String),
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
            PaperError::Build(m) => write!(f, "building the FMUs: {m}"),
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

/// The workspace this binary was built from.
fn workspace() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// `target/fmu/UaavClosedLoop.ssp`, after building it with fmu-build.
pub fn build_package() -> Result<PathBuf, PaperError> {
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let status = Command::new(cargo)
        .current_dir(workspace())
        .args(["run", "--release", "--locked", "-q", "-p", "fmu-build"])
        .status()
        .map_err(|e| PaperError::Build(format!("cannot start cargo: {e}")))?;
    if !status.success() {
        return Err(PaperError::Build(format!("fmu-build failed ({status})")));
    }
    let target = std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .map(|p| {
            if p.is_absolute() {
                p
            } else {
                workspace().join(p)
            }
        })
        .unwrap_or_else(|| workspace().join("target"));
    Ok(target.join("fmu").join("UaavClosedLoop.ssp"))
}

/// One closed-loop run of `ssp` with the scenario and observer order.
fn closed_loop(
    ssp: &Path,
    scenario: Scenario,
    order: i32,
    progress: bool,
) -> Result<RunResult, PaperError> {
    let mut config = RunConfig::new(ssp);
    config.scheme = Scheme::GaussSeidel;
    config.progress = progress;
    config.set = scenario.start_values();
    config.set.push(
        format!("controller.observer.order={order}")
            .parse()
            .expect("a well-formed start value"),
    );
    Ok(master::run(&config)?)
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

/// The whole job: build, run both observer orders, write results, summary
/// and figures into `out`.
pub fn paper(out: &Path, scenario: Scenario, progress: bool) -> Result<PaperOutput, PaperError> {
    let started = Instant::now();
    let ssp = build_package()?;
    std::fs::create_dir_all(out).map_err(|e| PaperError::Io(out.to_path_buf(), e))?;

    let mut files = Vec::new();
    let mut tables = Vec::new();
    let mut summaries = Vec::new();
    for (order, csv) in [(1, "results.csv"), (2, "results_order2.csv")] {
        let run = closed_loop(&ssp, scenario, order, progress)?;
        let path = out.join(csv);
        write(path.clone(), &master::output::results_csv(&run))?;
        files.push(path);
        let table = Table::from_row_major(&run.columns, &run.data)?;
        let mut summary = report::summarize(&table)?;
        summary.wall_time_s = Some(run.wall_time_s);
        summaries.push((order, summary));
        tables.push(table);
    }
    files.extend(report::draw_all(&tables[0], Some(&tables[1]), out)?);

    let mut summary = serde_json::to_value(summaries[0].1).expect("a Summary serializes");
    let extra = serde_json::json!({
        "scenario": scenario.name(),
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
