//! `uaav bench`: what the FMUs cost beyond their physics, measured in one
//! process.
//!
//! Every figure is measured once per *round*, the rounds repeat, and a
//! ratio is taken within a round (the two sides run back to back), so a
//! machine whose speed drifts moves both sides of a ratio alike. Each
//! figure is reported as the median over the rounds with its minimum and
//! maximum ([`Stat`]).
//!
//! Per round:
//! - the plant's `fmi2DoStep` through the C ABI of the packaged UaavPlant,
//!   per disturbance configuration (calm; eq 30 synthetic loads; wind;
//!   waves; all three), 1 ms steps under a constant τ;
//! - the controller's `fmi2DoStep` per observer order (0, 1, 2) at a fixed
//!   measured state;
//! - the closed loop of the package through the master ([`crate::master::run`],
//!   its communication loop alone) and the same loop called directly in Rust,
//!   the monolithic floor: [`Plant`] and [`Controller`] in the order of a
//!   Gauss–Seidel master, stepping over the master's t_{k+1} − t_k, each
//!   point's row of all the package's outputs stored (the two loops
//!   compute the same table bit for bit: checked on the first round,
//!   [`BenchError::Floor`]);
//!   each nine times, alternating, the round's figure of each the median
//!   of its nine ([`LOOP_PAIRS`]);
//! - the whole `uaav run` process against the whole process of the
//!   monolithic example (`examples/closed_loop`, results written to a file),
//!   each three times, alternating, the medians of the three
//!   ([`PROCESS_PAIRS`]);
//! - when a Python with fmpy is found: the loop driven from fmpy (the batch
//!   tool's loop, in its own process; its loop time alone);
//! - when a pythonfmu plant is found: the loop with it in place of UaavPlant
//!   (shorter: such a plant costs milliseconds per step), per step against
//!   the FMU loop's per step. `uaav bench` takes UaavPortPlant
//!   (tests/thirdparty/uaav_port.py: UaavPlant's own physics in Python, the
//!   same trajectory) when it finds it; the report names the plant
//!   ([`Report::pythonfmu_plant`]).
//!
//! What cannot be measured (a missing example binary, no Python, no
//! pythonfmu plant) is left out and named in [`Report::skipped`].

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;

use nalgebra::Vector6;
use serde::Serialize;

use crate::control::{Controller, ControllerParams, ReferenceSample, Sample};
use crate::interface::{APPLIED_TAU, STATE};
use crate::master::fmu::Slave;
use crate::master::ssp::Ssp;
use crate::master::{self, MasterError, RunConfig, Scheme};
use crate::physics::{Diagnosis, Plant, PlantParams};

/// Communication step of the per-FMU measurements (s).
const H: f64 = 1e-3;
/// The constant τ of the plant measurement (as `benches/plant.rs`).
const TAU: [f64; 6] = [200.0, 0.0, 30.0, 0.0, -100.0, 0.0];
/// Stop time of the loop with a pythonfmu plant (s): 100 steps of 1 ms.
const PYTHONFMU_STOP: f64 = 0.1;
/// How many times a round runs the FMI loop and the monolithic floor
/// (alternating): one run of either, about 25 ms, can be stretched by a few
/// per cent by whatever else the machine does; the median of nine is not,
/// unless five of them are (with three, five rounds' medians of the ratio
/// moved by ±2 % between runs of one build; with nine, by ±1 %).
const LOOP_PAIRS: usize = 9;
/// How many times a round runs the `uaav run` process and the monolithic
/// example's (alternating), for the same reason: one process of about
/// 45 ms was now and then stretched by half (round ratios up to 1.97).
const PROCESS_PAIRS: usize = 3;

/// The disturbance configurations of the plant measurement: name and the
/// values of `synthetic.enabled`, `wind.enabled`, `waves.enabled`.
pub const PLANT_CONFIGS: [(&str, [bool; 3]); 5] = [
    ("calm", [false, false, false]),
    ("eq30", [true, false, false]),
    ("wind", [false, true, false]),
    ("waves", [false, false, true]),
    ("all", [true, true, true]),
];

/// What to measure and how often.
#[derive(Debug, Clone)]
pub struct BenchConfig {
    /// The SSP package of the closed loop (UaavClosedLoop.ssp).
    pub ssp: PathBuf,
    /// Rounds (each measures everything once).
    pub repeats: usize,
    /// Steps of each per-FMU measurement.
    pub steps: usize,
    /// The Python with fmpy and the batch tool (`uaav_batch`) for the fmpy
    /// loop; `None`: not measured.
    pub python: Option<PathBuf>,
    /// A pythonfmu plant FMU for the loop with it; `None`: not measured.
    pub pythonfmu_plant: Option<PathBuf>,
    /// The monolithic example binary (`examples/closed_loop`); `None`: the
    /// whole-process ratio is not measured.
    pub monolithic_example: Option<PathBuf>,
}

/// A figure over the rounds.
#[derive(Debug, Clone, Copy, Serialize, PartialEq)]
pub struct Stat {
    /// Median.
    pub median: f64,
    /// Smallest value.
    pub min: f64,
    /// Largest value.
    pub max: f64,
    /// Number of rounds.
    pub n: usize,
}

impl Stat {
    /// The statistics of `values` (at least one).
    pub fn of(values: &[f64]) -> Self {
        assert!(!values.is_empty(), "a statistic of no values");
        let mut v = values.to_vec();
        v.sort_by(f64::total_cmp);
        let n = v.len();
        let median = if n % 2 == 1 {
            v[n / 2]
        } else {
            0.5 * (v[n / 2 - 1] + v[n / 2])
        };
        Self {
            median,
            min: v[0],
            max: v[n - 1],
            n,
        }
    }
}

/// The result of `uaav bench`; `--json` prints it as one object.
#[derive(Debug, Clone, Serialize)]
pub struct Report {
    /// The FMI loop's time over the monolithic loop's, loop only, same
    /// scenario, paired per round.
    pub fmi_overhead_ratio: Stat,
    /// The `uaav run` process over the monolithic example's process (load,
    /// unzip, output writing included), paired per round.
    pub whole_run_ratio: Option<Stat>,
    /// The plant step with waves over the calm step, paired per round.
    pub waves_over_calm: Stat,
    /// The loop with the pythonfmu plant over the FMU loop, per step.
    pub speedup_vs_pythonfmu: Option<Stat>,
    /// The file name of the pythonfmu plant of `speedup_vs_pythonfmu` and
    /// `pythonfmu_loop_step_ns` (e.g. `UaavPortPlant.fmu`).
    pub pythonfmu_plant: Option<String>,
    /// The closed loop driven from fmpy: its loop alone (s).
    pub fmpy_loop_s: Option<Stat>,
    /// The communication loop of `uaav run` (s).
    pub fmi_loop_s: Stat,
    /// The monolithic loop (s).
    pub monolithic_loop_s: Stat,
    /// The `uaav run` process (s).
    pub uaav_run_process_s: Option<Stat>,
    /// The `uaav run` process's own wall time from reading the package to
    /// terminating the FMUs (`wall_time_s` of its summary.json, s): the
    /// rest of [`Report::uaav_run_process_s`] is starting the process,
    /// writing the results and exiting.
    pub uaav_run_wall_s: Option<Stat>,
    /// The monolithic example's process (s).
    pub monolithic_process_s: Option<Stat>,
    /// The pythonfmu loop per communication step (ns).
    pub pythonfmu_loop_step_ns: Option<Stat>,
    /// The FMI loop per communication step (ns).
    pub fmi_loop_step_ns: Stat,
    /// The plant's fmi2DoStep per configuration of [`PLANT_CONFIGS`] (ns).
    pub plant_step_ns: BTreeMap<String, Stat>,
    /// The controller's fmi2DoStep per observer order (`order0` … `order2`, ns).
    pub controller_step_ns: BTreeMap<String, Stat>,
    /// Communication steps of the closed loop.
    pub loop_steps: usize,
    /// Rounds.
    pub rounds: usize,
    /// What was not measured, and why.
    pub skipped: Vec<String>,
}

/// Why the benchmark stopped.
#[derive(Debug, thiserror::Error)]
pub enum BenchError {
    /// The package could not be read.
    #[error(transparent)]
    Ssp(#[from] master::ssp::SspError),
    /// The package lacks a component the benchmark drives.
    #[error("{ssp}: no component `{component}`")]
    NoComponent {
        /// The package.
        ssp: PathBuf,
        /// `plant` or `controller`.
        component: &'static str,
    },
    /// A component lacks a variable the benchmark sets.
    #[error("component {component} has no variable {variable}")]
    NoVariable {
        /// The component.
        component: String,
        /// The variable.
        variable: String,
    },
    /// An FMU call or the master failed.
    #[error(transparent)]
    Master(#[from] MasterError),
    /// The monolithic loop failed.
    #[error("the monolithic loop: {0}")]
    Monolithic(String),
    /// The monolithic loop's table is not the master's: the ratio would
    /// not compare the same computation (a package other than the shipped
    /// closed loop in its default scenario).
    #[error(
        "the monolithic floor computes the shipped closed loop in its default scenario, and \
         this package's results differ from it ({0}): fmi_overhead_ratio would compare \
         different computations"
    )]
    Floor(String),
    /// A child process could not run or failed.
    #[error("{what}: {reason}")]
    Process {
        /// The command.
        what: String,
        /// Its error or exit status and stderr.
        reason: String,
    },
    /// The pythonfmu plant could not be swapped in.
    #[error(transparent)]
    Swap(#[from] crate::swap::SwapError),
    /// A temporary directory could not be made.
    #[error("temporary directory: {0}")]
    Io(#[from] std::io::Error),
}

/// The `.fmu` bytes of `component` in the package.
fn fmu_of(ssp: &Ssp, path: &Path, component: &'static str) -> Result<Vec<u8>, BenchError> {
    ssp.structure
        .components
        .iter()
        .find(|c| c.name == component)
        .and_then(|c| ssp.files.get(&c.source))
        .cloned()
        .ok_or_else(|| BenchError::NoComponent {
            ssp: path.to_path_buf(),
            component,
        })
}

/// Value references of `names` in `slave`'s model description.
fn vrs(slave: &Slave, names: &[&str]) -> Result<Vec<u32>, BenchError> {
    names
        .iter()
        .map(|n| {
            slave
                .md
                .variable(n)
                .map(|(_, v)| v.value_reference)
                .ok_or_else(|| BenchError::NoVariable {
                    component: slave.name.clone(),
                    variable: (*n).to_string(),
                })
        })
        .collect()
}

/// ns per `fmi2DoStep` of the plant in configuration `flags`: a fresh
/// instance, initialized, then `steps` steps of [`H`] under [`TAU`].
fn plant_step_ns(fmu: &[u8], flags: [bool; 3], steps: usize) -> Result<f64, BenchError> {
    let mut s = Slave::load("plant", "UaavPlant.fmu", fmu)?;
    for (name, on) in ["synthetic.enabled", "wind.enabled", "waves.enabled"]
        .iter()
        .zip(flags)
    {
        s.set_start(name, if on { "true" } else { "false" }, 0.0)?;
    }
    s.setup_experiment(0.0, steps as f64 * H)?;
    s.enter_initialization(0.0)?;
    s.exit_initialization(0.0)?;
    let tau = vrs(&s, &crate::interface::TAU)?;
    s.set_real(&tau, &TAU, 0.0)?;
    let t0 = Instant::now();
    for k in 0..steps {
        s.do_step(k as f64 * H, H)?;
    }
    let ns = t0.elapsed().as_secs_f64() * 1e9 / steps as f64;
    s.terminate(steps as f64 * H)?;
    Ok(ns)
}

/// ns per `fmi2DoStep` of the controller with observer `order`, the
/// measured state the default plant's initial state and the applied τ
/// constant, set before every step as a master does.
fn controller_step_ns(fmu: &[u8], order: i32, steps: usize) -> Result<f64, BenchError> {
    let mut s = Slave::load("controller", "UaavController.fmu", fmu)?;
    s.set_start("observer.order", &order.to_string(), 0.0)?;
    s.setup_experiment(0.0, steps as f64 * H)?;
    s.enter_initialization(0.0)?;
    let x = Plant::new(PlantParams::default())
        .map_err(monolithic)?
        .initial_state();
    let state = vrs(&s, &STATE)?;
    let applied = vrs(&s, &APPLIED_TAU)?;
    s.set_real(&state, x.as_slice(), 0.0)?;
    s.exit_initialization(0.0)?;
    let t0 = Instant::now();
    for k in 0..steps {
        let t = k as f64 * H;
        s.set_real(&state, x.as_slice(), t)?;
        s.set_real(&applied, &TAU, t)?;
        s.do_step(t, H)?;
    }
    let ns = t0.elapsed().as_secs_f64() * 1e9 / steps as f64;
    s.terminate(steps as f64 * H)?;
    Ok(ns)
}

/// A failure of the monolithic loop (or of building its plant or controller).
fn monolithic(e: impl std::fmt::Display) -> BenchError {
    BenchError::Monolithic(e.to_string())
}

/// The columns of the monolithic floor's table: every output of the
/// shipped package's two components, named and ordered as the master's
/// table of that package names and orders them (the plant's outputs, then
/// the controller's, each in the order of its modelDescription).
pub fn monolithic_columns() -> Vec<String> {
    let axes = ["X", "Y", "Z", "K", "M", "N"];
    let mut c = vec!["time".to_string()];
    let mut plant = |name: &str| c.push(format!("plant.{name}"));
    STATE.iter().for_each(|n| plant(n));
    ["height", "immersion", "phase"]
        .iter()
        .for_each(|n| plant(n));
    axes.iter().for_each(|a| plant(&format!("disturbance.{a}")));
    plant("waveElevation");
    APPLIED_TAU.iter().for_each(|n| plant(n));
    let mut controller = |name: &str| c.push(format!("controller.{name}"));
    crate::interface::TAU.iter().for_each(|n| controller(n));
    for a in ["X", "Y", "Z", "M"] {
        controller(&format!("disturbanceEstimate.{a}"));
    }
    for group in ["reference", "error"] {
        for a in ["x", "y", "z", "theta"] {
            controller(&format!("{group}.{a}"));
        }
    }
    controller("lyapunov");
    c
}

/// Width of a row of the floor's table ([`monolithic_columns`]).
const FLOOR_COLUMNS: usize = 48;

/// The monolithic floor: `n` steps of `h` of the default closed loop in
/// Rust, no FMI, each point's row of outputs ([`monolithic_columns`])
/// stored as the master stores its table. Returns the loop's time (s).
pub fn monolithic_loop_s(n: usize, h: f64) -> Result<f64, BenchError> {
    let (s, rows) = monolithic_run(n, h)?;
    std::hint::black_box(&rows);
    Ok(s)
}

/// The floor's loop time (s) and its table (row-major, [`monolithic_columns`]).
fn monolithic_run(n: usize, h: f64) -> Result<(f64, Vec<f64>), BenchError> {
    let plant = Plant::new(PlantParams::default()).map_err(monolithic)?;
    let mut ctrl = Controller::new(ControllerParams::default()).map_err(monolithic)?;
    // The table as the master keeps it: zeroed memory, every row written
    // in the loop.
    let mut rows = vec![0.0; (n + 1) * FLOOR_COLUMNS];
    let t0 = Instant::now();
    monolithic_loop(&plant, &mut ctrl, n, h, &mut rows)?;
    Ok((t0.elapsed().as_secs_f64(), rows))
}

/// Checks that the master's table `r` of the package is the floor's
/// bit for bit: the same columns, every row equal.
fn check_floor(r: &master::RunResult) -> Result<(), BenchError> {
    let columns = monolithic_columns();
    if r.columns != columns {
        return Err(BenchError::Floor(format!(
            "its {} columns are not the floor's {} ({})",
            r.columns.len(),
            columns.len(),
            columns.join(", ")
        )));
    }
    let (_, rows) = monolithic_run(r.steps, r.step)?;
    let differs = r
        .data
        .iter()
        .zip(&rows)
        .position(|(a, b)| a.to_bits() != b.to_bits());
    if let Some(i) = differs {
        let (k, j) = (i / FLOOR_COLUMNS, i % FLOOR_COLUMNS);
        return Err(BenchError::Floor(format!(
            "{} at t = {}: {:e} through the FMUs, {:e} in the floor",
            columns[j],
            rows[k * FLOOR_COLUMNS],
            r.data[i],
            rows[i]
        )));
    }
    if r.data.len() != rows.len() {
        return Err(BenchError::Floor(format!(
            "{} values against the floor's {}",
            r.data.len(),
            rows.len()
        )));
    }
    Ok(())
}

/// The loop of [`monolithic_loop_s`], from the plant's initial state. Kept
/// out of line, like the master's loop, so that a profile
/// (tools/instructions) counts it by name.
#[inline(never)]
fn monolithic_loop(
    plant: &Plant,
    ctrl: &mut Controller,
    n: usize,
    h: f64,
    rows: &mut [f64],
) -> Result<(), BenchError> {
    let ext = ReferenceSample::default();
    let mut x = plant.initial_state();
    // The diagnosis at the current point: evaluated at the start, then
    // what each step reports of its end, as the plant FMU does; the τ the
    // plant held over the step that ended there (zero at the start).
    let mut diagnosis = None;
    let mut applied = Vector6::zeros();
    for (k, row) in rows.chunks_exact_mut(FLOOR_COLUMNS).enumerate().take(n + 1) {
        let t = k as f64 * h;
        let c = ctrl
            .commit(t, &x, &ext, Sample::GAUSS_SEIDEL)
            .map_err(monolithic)?;
        let d = diagnosis.unwrap_or_else(|| Diagnosis::from(&plant.evaluate(t, &x, &c.tau)));
        let mut at = 0;
        let mut put = |values: &[f64]| {
            row[at..at + values.len()].copy_from_slice(values);
            at += values.len();
        };
        put(&[t]);
        put(x.as_slice());
        put(&[-x[2], d.immersion, f64::from(d.phase as i32)]);
        put(d.disturbance.as_slice());
        put(&[d.wave_elevation]);
        put(applied.as_slice());
        put(c.tau.as_slice());
        put(c.disturbance_estimate.as_slice());
        put(c.reference.as_slice());
        put(c.error.as_slice());
        put(&[c.lyapunov]);
        debug_assert_eq!(at, FLOOR_COLUMNS);
        if k < n {
            // Over [t_k, t_k+1] of the grid, as the master steps (its
            // step size is t_k+1 − t_k, not h: the two differ in the last bit).
            let dt = (k + 1) as f64 * h - t;
            let (_, end) = plant
                .integrate_diagnosed(t, dt, &mut x, &c.tau)
                .map_err(monolithic)?;
            diagnosis = Some(end);
            applied = c.tau;
        }
    }
    Ok(())
}

/// `wall_time_s` of the summary.json a `uaav run` wrote into `dir`.
fn summary_wall_s(dir: &Path) -> Result<f64, BenchError> {
    let path = dir.join("summary.json");
    let failed = |reason: String| BenchError::Process {
        what: format!("uaav run's {}", path.display()),
        reason,
    };
    let text = std::fs::read_to_string(&path).map_err(|e| failed(e.to_string()))?;
    let summary: serde_json::Value =
        serde_json::from_str(&text).map_err(|e| failed(e.to_string()))?;
    summary["wall_time_s"]
        .as_f64()
        .ok_or_else(|| failed("no number wall_time_s".into()))
}

/// Wall-clock time of `command` as a whole process (s); fails naming it
/// when it cannot start or exits unsuccessfully.
fn process_s(what: &str, command: &mut Command) -> Result<f64, BenchError> {
    let t0 = Instant::now();
    let out = command.output().map_err(|e| BenchError::Process {
        what: what.into(),
        reason: e.to_string(),
    })?;
    let s = t0.elapsed().as_secs_f64();
    if !out.status.success() {
        return Err(BenchError::Process {
            what: what.into(),
            reason: format!(
                "{} ({})",
                out.status,
                String::from_utf8_lossy(&out.stderr).trim()
            ),
        });
    }
    Ok(s)
}

/// The fmpy loop's time (s): the batch tool's loop over the two FMUs of the
/// package, in a Python process of its own; its first run (instantiation
/// and the loop) is not counted.
fn fmpy_loop_s(python: &Path, dir: &Path) -> Result<f64, BenchError> {
    const SCRIPT: &str = "import sys\n\
from uaav_batch.loop import ClosedLoop\n\
loop = ClosedLoop(sys.argv[1], sys.argv[2])\n\
loop.run({})\n\
print(loop.run({}).loop_s)\n\
loop.close()\n";
    let what = format!("{} (the fmpy loop)", python.display());
    let out = Command::new(python)
        .args(["-c", SCRIPT])
        .arg(dir.join("UaavPlant.fmu"))
        .arg(dir.join("UaavController.fmu"))
        .output()
        .map_err(|e| BenchError::Process {
            what: what.clone(),
            reason: e.to_string(),
        })?;
    let text = String::from_utf8_lossy(&out.stdout);
    match (out.status.success(), text.trim().parse::<f64>()) {
        (true, Ok(s)) => Ok(s),
        _ => Err(BenchError::Process {
            what,
            reason: format!(
                "{} ({})",
                out.status,
                String::from_utf8_lossy(&out.stderr).trim()
            ),
        }),
    }
}

/// Runs every measurement `config.repeats` times, interleaved.
pub fn bench(config: &BenchConfig) -> Result<Report, BenchError> {
    let ssp = Ssp::read(&config.ssp)?;
    let plant_fmu = fmu_of(&ssp, &config.ssp, "plant")?;
    let controller_fmu = fmu_of(&ssp, &config.ssp, "controller")?;
    let tmp = TempDir::new("uaav-bench")?;
    std::fs::write(tmp.0.join("UaavPlant.fmu"), &plant_fmu)?;
    std::fs::write(tmp.0.join("UaavController.fmu"), &controller_fmu)?;
    let mut skipped = Vec::new();

    // The package with the pythonfmu plant in place of UaavPlant.
    let pythonfmu_ssp = match &config.pythonfmu_plant {
        Some(plant) => {
            let swapped = crate::swap::swap(&crate::swap::SwapConfig {
                base: config.ssp.clone(),
                replace: vec![crate::swap::Replacement {
                    component: "plant".into(),
                    fmu: plant.clone(),
                }],
                assume_no_feedthrough: vec!["plant".into()],
            })?;
            let path = tmp.0.join("pythonfmu.ssp");
            crate::swap::write(&swapped, &path)?;
            Some(path)
        }
        None => {
            skipped.push("the loop with a pythonfmu plant: none given or found".to_string());
            None
        }
    };
    if config.python.is_none() {
        skipped.push("the fmpy loop: no Python with fmpy found".into());
    }
    if config.monolithic_example.is_none() {
        skipped.push(
            "the whole-process ratio: examples/closed_loop not built (cargo build --release \
             --example closed_loop)"
                .into(),
        );
    }

    let mut plant: BTreeMap<&str, Vec<f64>> = BTreeMap::new();
    let mut controller: BTreeMap<String, Vec<f64>> = BTreeMap::new();
    let (mut waves_over_calm, mut fmi_loop, mut mono_loop, mut overhead) =
        (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    let (mut run_proc, mut mono_proc, mut whole) = (Vec::new(), Vec::new(), Vec::new());
    let mut run_wall = Vec::new();
    let (mut fmpy, mut py_step, mut speedup) = (Vec::new(), Vec::new(), Vec::new());
    let mut loop_steps = 0;
    let mut fmi_step = Vec::new();
    for _ in 0..config.repeats {
        for (name, flags) in PLANT_CONFIGS {
            let ns = plant_step_ns(&plant_fmu, flags, config.steps)?;
            plant.entry(name).or_default().push(ns);
        }
        let round = |name: &str| *plant[name].last().expect("measured this round");
        waves_over_calm.push(round("waves") / round("calm"));
        for order in 0..=2 {
            let ns = controller_step_ns(&controller_fmu, order, config.steps)?;
            controller
                .entry(format!("order{order}"))
                .or_default()
                .push(ns);
        }

        // The two loops LOOP_PAIRS times each, alternating; the round's
        // figure of each is its median, the ratio theirs.
        let (mut fmi_times, mut mono_times) = (Vec::new(), Vec::new());
        for _ in 0..LOOP_PAIRS {
            let mut run = RunConfig::new(&config.ssp);
            run.scheme = Scheme::GaussSeidel;
            run.progress = false;
            let result = master::run(&run)?;
            if loop_steps == 0 {
                check_floor(&result)?;
            }
            mono_times.push(monolithic_loop_s(result.steps, result.step)?);
            fmi_times.push(result.loop_time_s);
            loop_steps = result.steps;
        }
        let (fmi_s, mono_s) = (Stat::of(&fmi_times).median, Stat::of(&mono_times).median);
        fmi_loop.push(fmi_s);
        fmi_step.push(fmi_s * 1e9 / loop_steps as f64);
        mono_loop.push(mono_s);
        overhead.push(fmi_s / mono_s);

        if let Some(example) = &config.monolithic_example {
            let exe = std::env::current_exe()?;
            let out = tmp.0.join("run");
            let (mut a, mut b, mut inside) = (Vec::new(), Vec::new(), Vec::new());
            for _ in 0..PROCESS_PAIRS {
                a.push(process_s(
                    "uaav run",
                    Command::new(&exe)
                        .arg("run")
                        .arg(&config.ssp)
                        .arg("--out")
                        .arg(&out)
                        .arg("--quiet"),
                )?);
                inside.push(summary_wall_s(&out)?);
                b.push(process_s(
                    &example.display().to_string(),
                    Command::new(example)
                        .arg("--out")
                        .arg(tmp.0.join("monolithic.csv")),
                )?);
            }
            run_wall.push(Stat::of(&inside).median);
            let (a, b) = (Stat::of(&a).median, Stat::of(&b).median);
            run_proc.push(a);
            mono_proc.push(b);
            whole.push(a / b);
        }

        if let Some(python) = &config.python {
            fmpy.push(fmpy_loop_s(python, &tmp.0)?);
        }

        if let Some(path) = &pythonfmu_ssp {
            let mut run = RunConfig::new(path);
            run.scheme = Scheme::GaussSeidel;
            run.progress = false;
            run.stop = Some(PYTHONFMU_STOP);
            let py = master::run(&run)?;
            let per_step = py.loop_time_s * 1e9 / py.steps as f64;
            py_step.push(per_step);
            speedup.push(per_step / *fmi_step.last().expect("measured this round"));
        }
    }
    let opt = |v: &[f64]| (!v.is_empty()).then(|| Stat::of(v));
    Ok(Report {
        fmi_overhead_ratio: Stat::of(&overhead),
        whole_run_ratio: opt(&whole),
        waves_over_calm: Stat::of(&waves_over_calm),
        speedup_vs_pythonfmu: opt(&speedup),
        pythonfmu_plant: config
            .pythonfmu_plant
            .as_ref()
            .and_then(|p| p.file_name())
            .map(|n| n.to_string_lossy().into_owned()),
        fmpy_loop_s: opt(&fmpy),
        fmi_loop_s: Stat::of(&fmi_loop),
        monolithic_loop_s: Stat::of(&mono_loop),
        uaav_run_process_s: opt(&run_proc),
        uaav_run_wall_s: opt(&run_wall),
        monolithic_process_s: opt(&mono_proc),
        pythonfmu_loop_step_ns: opt(&py_step),
        fmi_loop_step_ns: Stat::of(&fmi_step),
        plant_step_ns: plant
            .into_iter()
            .map(|(k, v)| (k.to_string(), Stat::of(&v)))
            .collect(),
        controller_step_ns: controller
            .into_iter()
            .map(|(k, v)| (k, Stat::of(&v)))
            .collect(),
        loop_steps,
        rounds: config.repeats,
        skipped,
    })
}

/// The report as the table `uaav bench` prints without `--json`.
pub fn table(r: &Report) -> String {
    let mut s = String::new();
    let row = |s: &mut String, what: &str, v: Option<&Stat>, unit: &str, scale: f64| {
        if let Some(v) = v {
            s.push_str(&format!(
                "{what:<44} {:>12.3} {unit:<3} (min {:.3}, max {:.3})\n",
                v.median * scale,
                v.min * scale,
                v.max * scale
            ));
        }
    };
    s.push_str(&format!(
        "uaav bench: {} rounds, medians; loop of {} steps\n",
        r.rounds, r.loop_steps
    ));
    row(
        &mut s,
        "fmi_overhead_ratio (FMI loop / monolithic)",
        Some(&r.fmi_overhead_ratio),
        "",
        1.0,
    );
    row(
        &mut s,
        "whole_run_ratio (uaav run / example process)",
        r.whole_run_ratio.as_ref(),
        "",
        1.0,
    );
    row(
        &mut s,
        "waves_over_calm (plant step)",
        Some(&r.waves_over_calm),
        "",
        1.0,
    );
    row(
        &mut s,
        "speedup_vs_pythonfmu (per loop step)",
        r.speedup_vs_pythonfmu.as_ref(),
        "",
        1.0,
    );
    if let (Some(_), Some(name)) = (&r.speedup_vs_pythonfmu, &r.pythonfmu_plant) {
        s.push_str(&format!("  (the pythonfmu plant: {name})\n"));
    }
    row(&mut s, "fmpy loop", r.fmpy_loop_s.as_ref(), "s", 1.0);
    row(
        &mut s,
        "FMI loop (uaav run, loop only)",
        Some(&r.fmi_loop_s),
        "s",
        1.0,
    );
    row(
        &mut s,
        "monolithic loop",
        Some(&r.monolithic_loop_s),
        "s",
        1.0,
    );
    row(
        &mut s,
        "uaav run process",
        r.uaav_run_process_s.as_ref(),
        "s",
        1.0,
    );
    row(
        &mut s,
        "  of it, its own wall time (summary.json)",
        r.uaav_run_wall_s.as_ref(),
        "s",
        1.0,
    );
    row(
        &mut s,
        "monolithic example process",
        r.monolithic_process_s.as_ref(),
        "s",
        1.0,
    );
    for (k, v) in &r.plant_step_ns {
        row(
            &mut s,
            &format!("plant fmi2DoStep, {k}"),
            Some(v),
            "µs",
            1e-3,
        );
    }
    for (k, v) in &r.controller_step_ns {
        row(
            &mut s,
            &format!("controller fmi2DoStep, {k}"),
            Some(v),
            "µs",
            1e-3,
        );
    }
    row(
        &mut s,
        "pythonfmu loop per step",
        r.pythonfmu_loop_step_ns.as_ref(),
        "µs",
        1e-3,
    );
    for k in &r.skipped {
        s.push_str(&format!("not measured: {k}\n"));
    }
    s
}

/// A directory removed when dropped.
struct TempDir(PathBuf);

impl TempDir {
    fn new(prefix: &str) -> std::io::Result<Self> {
        let nanos = std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map(|d| d.subsec_nanos())
            .unwrap_or(0);
        let dir = std::env::temp_dir().join(format!("{prefix}-{}-{nanos}", std::process::id()));
        std::fs::create_dir_all(&dir)?;
        Ok(Self(dir))
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stat_is_median_min_max() {
        assert_eq!(
            Stat::of(&[3.0, 1.0, 2.0]),
            Stat {
                median: 2.0,
                min: 1.0,
                max: 3.0,
                n: 3
            }
        );
        assert_eq!(Stat::of(&[4.0, 1.0, 2.0, 3.0]).median, 2.5);
    }

    #[test]
    fn the_monolithic_loop_runs_the_default_scenario() {
        let s = monolithic_loop_s(100, 1e-3).expect("loop");
        assert!(s > 0.0 && s < 5.0, "{s}");
    }

    /// A table as the master would return it.
    fn table(columns: Vec<String>, data: Vec<f64>, steps: usize) -> master::RunResult {
        master::RunResult {
            columns,
            data,
            scheme: Scheme::GaussSeidel,
            start: 0.0,
            stop: steps as f64 * 1e-3,
            step: 1e-3,
            steps,
            components: Vec::new(),
            connection_order: Vec::new(),
            warnings: Vec::new(),
            wall_time_s: 0.0,
            loop_time_s: 0.0,
            load_time_s: 0.0,
        }
    }

    /// The floor's rows are as wide as its columns, which are unique; the
    /// check accepts the floor's own table and refuses one value changed in
    /// its last bit (naming the column and time), other columns and a
    /// shorter table.
    #[test]
    fn the_floor_check_accepts_its_own_table_and_refuses_any_difference() {
        let columns = monolithic_columns();
        assert_eq!(columns.len(), FLOOR_COLUMNS);
        let unique: std::collections::BTreeSet<_> = columns.iter().collect();
        assert_eq!(unique.len(), columns.len());
        let steps = 20;
        let (_, rows) = monolithic_run(steps, 1e-3).expect("floor");
        assert_eq!(rows.len(), (steps + 1) * FLOOR_COLUMNS);
        check_floor(&table(columns.clone(), rows.clone(), steps)).expect("its own table");

        let mut changed = rows.clone();
        let at = 7 * FLOOR_COLUMNS + 47;
        changed[at] = f64::from_bits(changed[at].to_bits() ^ 1);
        let e = check_floor(&table(columns.clone(), changed, steps)).unwrap_err();
        assert!(
            e.to_string().contains("controller.lyapunov at t = 0.007"),
            "{e}"
        );

        let mut renamed = columns.clone();
        renamed[3] = "plant.eta.q".into();
        let e = check_floor(&table(renamed, rows.clone(), steps)).unwrap_err();
        assert!(e.to_string().contains("columns are not the floor's"), "{e}");

        let short = rows[..rows.len() - FLOOR_COLUMNS].to_vec();
        let e = check_floor(&table(columns, short, steps)).unwrap_err();
        assert!(e.to_string().contains("values against the floor's"), "{e}");
    }
}
