//! `uaav`: the project's command line.
//!
//! `uaav run FILE.ssp [--stop T] [--step H] [--scheme gauss-seidel|jacobi]
//! [--set COMPONENT.VARIABLE=VALUE]... --out DIR` co-simulates the FMI 2.0
//! Co-Simulation FMUs of an SSP package (see [`uaav::master`]) and writes
//! `DIR/results.csv` and `DIR/summary.json`.
//!
//! `uaav swap BASE.ssp --replace COMPONENT=MY.fmu [--replace …]
//! [--assume-no-feedthrough COMPONENT]... --out NEW.ssp` writes a package
//! with other FMUs in place of some components, after checking them against
//! its connections (see [`uaav::swap`]).
//!
//! `uaav paper [--out DIR] [--scenario default|physical|mismatch] [--ssp FILE]
//! [--set COMPONENT.VARIABLE=VALUE]...` is the main job: the paper's closed
//! loop through the shipped SSP package, its metrics and figures (see
//! [`uaav::paper`]).
//!
//! `uaav bench [--json] [--repeats N] [--steps N] [--ssp FILE] [--python
//! PY] [--pythonfmu-plant FMU]` measures what the FMUs cost beyond their
//! physics (see [`uaav::bench`]).

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand, ValueEnum};
use uaav::master::{self, RunConfig, Scheme, StartValue};

/// Command line of `uaav`.
#[derive(Parser, Debug)]
#[command(name = "uaav", version, about = "UAAV co-simulation tools")]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

/// Subcommands.
#[derive(Subcommand, Debug)]
enum Command {
    /// Co-simulate the FMUs of an SSP 1.0 package.
    Run(RunArgs),
    /// Write a new SSP package with other FMUs in place of some components,
    /// after checking each against the package's connections.
    Swap(SwapArgs),
    /// Reproduce the paper: run the closed loop of the built SSP with both
    /// observers, write results, summary.json and the figures.
    Paper(PaperArgs),
    /// Measure what the FMUs cost beyond their physics: each FMU's
    /// fmi2DoStep, the FMI loop against the same loop in Rust, whole
    /// processes, fmpy and a pythonfmu plant (medians of interleaved rounds).
    Bench(BenchArgs),
}

/// Arguments of `uaav bench`.
#[derive(clap::Args, Debug)]
struct BenchArgs {
    /// Print one JSON object instead of the table.
    #[arg(long)]
    json: bool,
    /// Rounds; each measures everything once.
    #[arg(long, default_value_t = 5, value_parser = clap::value_parser!(u16).range(1..))]
    repeats: u16,
    /// Steps of 1 ms of each per-FMU measurement.
    #[arg(long, default_value_t = 500, value_parser = clap::value_parser!(u32).range(1..))]
    steps: u32,
    /// The SSP package [default: found as `uaav paper` finds it].
    #[arg(long)]
    ssp: Option<PathBuf>,
    /// The Python with fmpy and uaav_batch for the fmpy loop [default:
    /// $UAAV_PYTHON, else .venv/bin/python; not measured when it lacks them].
    #[arg(long)]
    python: Option<PathBuf>,
    /// A pythonfmu plant FMU for the loop with it [default:
    /// UaavPortPlant.fmu (UaavPlant's physics in Python), else
    /// ThirdPartyPlant.fmu, in ../thirdparty from this binary (tests/run
    /// builds both); not measured when there is none].
    #[arg(long)]
    pythonfmu_plant: Option<PathBuf>,
}

fn bench(args: BenchArgs) -> Result<(), Box<dyn std::error::Error>> {
    let exe_dir = std::env::current_exe()?
        .parent()
        .map(std::path::Path::to_path_buf)
        .unwrap_or_default();
    let python = args
        .python
        .or_else(|| std::env::var_os("UAAV_PYTHON").map(PathBuf::from))
        .or_else(|| Some(PathBuf::from(".venv/bin/python")))
        .filter(|p| {
            std::process::Command::new(p)
                .args(["-c", "import fmpy, uaav_batch"])
                .output()
                .is_ok_and(|o| o.status.success())
        });
    if let (Some(p), None) = (&python, std::env::var_os("UAAV_PYTHON")) {
        // The pythonfmu plant runs in this interpreter's environment.
        std::env::set_var("UAAV_PYTHON", p);
    }
    let pythonfmu_plant = match args.pythonfmu_plant {
        Some(p) if !p.is_file() => {
            return Err(format!("--pythonfmu-plant {}: no such file", p.display()).into())
        }
        Some(p) => Some(p),
        None => ["UaavPortPlant.fmu", "ThirdPartyPlant.fmu"]
            .iter()
            .map(|name| exe_dir.join("../thirdparty").join(name))
            .find(|p| p.is_file()),
    };
    let config = uaav::bench::BenchConfig {
        ssp: uaav::paper::find_package(args.ssp.as_deref())?,
        repeats: usize::from(args.repeats),
        steps: args.steps as usize,
        python,
        pythonfmu_plant,
        monolithic_example: Some(exe_dir.join("examples/closed_loop")).filter(|p| p.is_file()),
    };
    let report = uaav::bench::bench(&config)?;
    if args.json {
        println!("{}", serde_json::to_string_pretty(&report)?);
    } else {
        print!("{}", uaav::bench::table(&report));
    }
    Ok(())
}

/// Arguments of `uaav paper`.
#[derive(clap::Args, Debug)]
struct PaperArgs {
    /// Output directory.
    #[arg(long, default_value = "out/paper")]
    out: PathBuf,
    /// default (eq 30 loads), physical (wind and waves) or mismatch (nominal
    /// mass and inertia 20% high).
    #[arg(long, default_value = "default")]
    scenario: uaav::paper::Scenario,
    /// The SSP package [default: UaavClosedLoop.ssp in $UAAV_PACKAGE_DIR,
    /// else next to this binary, in ../fmu from it, target/fmu or the
    /// working directory; build it with `cargo run --release -p fmu-build`].
    #[arg(long)]
    ssp: Option<PathBuf>,
    /// Start value COMPONENT.VARIABLE=VALUE for both runs, after the
    /// scenario's (repeatable; e.g. controller.controller.k2=5).
    #[arg(long = "set", value_name = "COMPONENT.VARIABLE=VALUE")]
    set: Vec<StartValue>,
    /// No progress bar.
    #[arg(long, short)]
    quiet: bool,
}

fn paper(args: PaperArgs) -> Result<(), Box<dyn std::error::Error>> {
    let config = uaav::paper::PaperConfig {
        out: args.out.clone(),
        scenario: args.scenario,
        ssp: args.ssp,
        set: args.set,
        progress: !args.quiet,
    };
    let out = uaav::paper::paper(&config)?;
    let s = &out.summary;
    let num = |v: &serde_json::Value, scale: f64, digits: usize, unit: &str| {
        v.as_f64().map_or("-".to_string(), |x| {
            format!("{:.digits$} {unit}", scale * x)
        })
    };
    println!(
        "uaav paper ({} scenario) -> {}",
        args.scenario.name(),
        args.out.display()
    );
    println!(
        "  nose out {}, fully out {}",
        num(&s["nose_out_s"], 1.0, 3, "s"),
        num(&s["fully_out_s"], 1.0, 3, "s")
    );
    for c in ["X", "Y", "Z", "M"] {
        println!(
            "  observer {c}: relative error order 1 {}, order 2 {}",
            num(&s["observer"][c]["relative_error"], 100.0, 2, "%"),
            num(&s["order2"]["observer"][c]["relative_error"], 100.0, 2, "%")
        );
    }
    if let Some(caveat) = args.scenario.caveat() {
        println!("  (in this scenario {caveat})");
    }
    for (a, scale, digits, unit) in [
        ("x", 1e3, 2, "mm"),
        ("z", 1e3, 2, "mm"),
        ("theta", 1.0, 6, "rad"),
    ] {
        println!(
            "  max |e_{a}| after 0.5 s: order 1 {}, order 2 {}",
            num(&s["tracking"][a]["max_abs_after"], scale, digits, unit),
            num(
                &s["order2"]["tracking"][a]["max_abs_after"],
                scale,
                digits,
                unit
            )
        );
    }
    println!(
        "  {} files, total {}",
        out.files.len(),
        num(&s["total_wall_time_s"], 1.0, 3, "s")
    );
    Ok(())
}

/// Coupling scheme on the command line.
#[derive(ValueEnum, Clone, Copy, Debug)]
enum SchemeArg {
    /// Inputs set in the order of the feedthrough graph (no delay).
    GaussSeidel,
    /// All outputs sampled first, then all inputs set (one-step delay
    /// through direct feedthrough).
    Jacobi,
}

/// Arguments of `uaav run`.
#[derive(clap::Args, Debug)]
struct RunArgs {
    /// The SSP package (.ssp).
    ssp: PathBuf,
    /// Start time in s [default: the SSP's DefaultExperiment, else 0].
    #[arg(long)]
    start: Option<f64>,
    /// Stop time in s [default: the SSP's DefaultExperiment].
    #[arg(long)]
    stop: Option<f64>,
    /// Communication step in s [default: the SSP's, else the FMUs' smallest].
    #[arg(long)]
    step: Option<f64>,
    /// Coupling scheme.
    #[arg(long, value_enum, default_value = "gauss-seidel")]
    scheme: SchemeArg,
    /// Start value COMPONENT.VARIABLE=VALUE, set before initialization
    /// (repeatable; the component name is the part before the first dot).
    #[arg(long = "set", value_name = "COMPONENT.VARIABLE=VALUE")]
    set: Vec<StartValue>,
    /// Take COMPONENT's outputs as independent of its inputs at a
    /// communication point, whatever its ModelStructure declares (for an
    /// exporter that cannot declare dependencies=""; repeatable; reported
    /// as a warning).
    #[arg(long = "assume-no-feedthrough", value_name = "COMPONENT")]
    assume_no_feedthrough: Vec<String>,
    /// Output directory for results.csv and summary.json.
    #[arg(long)]
    out: PathBuf,
    /// No progress bar.
    #[arg(long, short)]
    quiet: bool,
}

fn run(args: RunArgs) -> Result<(), master::MasterError> {
    let config = RunConfig {
        ssp: args.ssp.clone(),
        start: args.start,
        stop: args.stop,
        step: args.step,
        scheme: match args.scheme {
            SchemeArg::GaussSeidel => Scheme::GaussSeidel,
            SchemeArg::Jacobi => Scheme::Jacobi,
        },
        set: args.set,
        assume_no_feedthrough: args.assume_no_feedthrough,
        progress: !args.quiet,
    };
    let result = master::run(&config)?;
    master::output::write(&result, &args.ssp, &args.out)?;
    for w in &result.warnings {
        eprintln!("uaav run: warning: {w}");
    }
    println!(
        "uaav run: {} components, {} connections, {} steps of {} s ({}) in {:.3} s -> {}",
        result.components.len(),
        result.connection_order.len(),
        result.steps,
        result.step,
        result.scheme.as_str(),
        result.wall_time_s,
        args.out.display()
    );
    Ok(())
}

/// Arguments of `uaav swap`.
#[derive(clap::Args, Debug)]
struct SwapArgs {
    /// The package to start from (.ssp), e.g. target/fmu/UaavClosedLoop.ssp.
    base: PathBuf,
    /// COMPONENT=FILE.fmu: the FMU that takes the component's place
    /// (repeatable, at least one).
    #[arg(long = "replace", value_name = "COMPONENT=FILE.fmu", required = true)]
    replace: Vec<uaav::swap::Replacement>,
    /// Record in the package that `uaav run` shall take COMPONENT's outputs
    /// as independent of its inputs at a communication point (repeatable).
    #[arg(long = "assume-no-feedthrough", value_name = "COMPONENT")]
    assume_no_feedthrough: Vec<String>,
    /// The new package (.ssp); refused if it is the base package.
    #[arg(long)]
    out: PathBuf,
}

fn swap(args: SwapArgs) -> Result<(), Box<dyn std::error::Error>> {
    let config = uaav::swap::SwapConfig {
        base: args.base.clone(),
        replace: args.replace,
        assume_no_feedthrough: args.assume_no_feedthrough,
    };
    let same = |a: &std::path::Path, b: &std::path::Path| match (a.canonicalize(), b.canonicalize())
    {
        (Ok(a), Ok(b)) => a == b,
        _ => false,
    };
    if same(&args.base, &args.out) {
        return Err(uaav::swap::SwapError::OutIsBase(args.out).into());
    }
    let swapped = uaav::swap::swap(&config)?;
    uaav::swap::write(&swapped, &args.out)?;
    println!(
        "uaav swap: {} components, {} connections -> {}",
        swapped.structure.components.len(),
        swapped.structure.connections.len(),
        args.out.display()
    );
    for d in &swapped.dropped {
        println!("  dropped (optional): {d}");
    }
    for n in &swapped.notes {
        println!("  note: {n}");
    }
    if !swapped.next.is_empty() {
        println!("next, tell the controller about the new vehicle:");
        for n in &swapped.next {
            println!("  {n}");
        }
    }
    Ok(())
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let outcome: Result<(), Box<dyn std::error::Error>> = match cli.command {
        Command::Run(args) => run(args).map_err(Into::into),
        Command::Swap(args) => swap(args),
        Command::Paper(args) => paper(args),
        Command::Bench(args) => bench(args),
    };
    let code = match outcome {
        Ok(()) => 0,
        Err(e) => {
            eprintln!("uaav: error: {e}");
            1
        }
    };
    // A Python model's libraries must not run their destructors at exit
    // (uaav::master::runtime): end here when one was loaded.
    uaav::master::runtime::exit_if_python_loaded(code);
    ExitCode::from(code as u8)
}
