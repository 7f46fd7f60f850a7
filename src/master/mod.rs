//! A co-simulation master for FMI 2.0 Co-Simulation FMUs wired by an SSP
//! 1.0 package: `uaav run FILE.ssp` and [`run`].
//!
//! - [`ssp`] reads and writes the package (SystemStructure.ssd and the FMUs
//!   under `resources/`);
//! - [`model`] reads each FMU's modelDescription.xml (variables, output
//!   dependencies);
//! - [`fmu`] loads an FMU with the `fmi` crate and checks every call;
//! - [`runtime`] makes an FMU's binary loadable (the Python runtime a
//!   pythonfmu FMU needs) and reports one that cannot be loaded;
//! - [`graph`] resolves the connections and orders them for Gauss–Seidel;
//! - [`run`](mod@run) is the communication loop;
//! - [`output`] writes `results.csv` and `summary.json`;
//! - [`package`] writes FMU archives the way fmu-build does.
//!
//! Nothing here knows the UAAV FMUs: the master runs whatever FMUs the
//! SSP names, wired by its connections. What may not live here: anything
//! specific to this vehicle (that is [`crate::paper`] and
//! [`crate::interface`]), and packaging rules of its own (platform folders
//! and archive layout are `fmi2-package`'s).
//!
//! This file holds only the module list and the errors shared across the
//! modules ([`MasterError`], [`FormError`]); each module's errors are typed
//! (`thiserror`), with the messages the command line prints. FMI enums and
//! XML escaping come from the export layer (`fmi2_export`) rather than
//! being declared again here.

pub mod fmu;
pub mod graph;
pub mod model;
pub mod output;
pub mod package;
pub mod run;
pub mod runtime;
pub mod ssp;

pub use run::{run, RunConfig, RunResult, Scheme, StartValue};

/// A command-line value not of the form it must have, e.g. a `--set`
/// that is not `COMPONENT.VARIABLE=VALUE`.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("\"{text}\" is not {form}")]
pub struct FormError {
    /// The value given (or the part of it that is wrong).
    pub text: String,
    /// The form it must have, e.g. `COMPONENT.VARIABLE=VALUE`.
    pub form: &'static str,
}

impl FormError {
    /// `text` is not `form`.
    pub fn new(text: &str, form: &'static str) -> Self {
        Self {
            text: text.into(),
            form,
        }
    }
}

/// Why a run failed.
#[derive(Debug, thiserror::Error)]
pub enum MasterError {
    /// The SSP package cannot be read or is not supported.
    #[error(transparent)]
    Ssp(#[from] ssp::SspError),
    /// The system or the run configuration is inconsistent (unknown
    /// component or variable, bad connection, bad time grid, ...): the
    /// message names what.
    #[error("{0}")]
    Setup(String),
    /// The connections form a feedthrough cycle, which a Gauss–Seidel
    /// master without iteration cannot solve.
    #[error(
        "algebraic loop: each of these connections needs the one before it at the same \
         communication point (direct feedthrough): {} -> (back to the first). It comes \
         from the direct feedthrough that {} declare{} in ModelStructure/Outputs. If a \
         component's outputs do not really depend on its inputs at a communication point \
         (an exporter that cannot declare dependencies=\"\", e.g. pythonfmu), give \
         --assume-no-feedthrough COMPONENT (or record it in the package with `uaav swap \
         --assume-no-feedthrough`); else use --scheme jacobi, which breaks the loop with a \
         one-step delay",
        .links.join(", "),
        .components.join(" and "),
        if .components.len() == 1 { "s" } else { "" }
    )]
    AlgebraicLoop {
        /// The cycle's connections, each needing the one before it.
        links: Vec<String>,
        /// The components whose declared direct feedthrough closes the
        /// cycle (the source of each of those connections).
        components: Vec<String>,
    },
    /// An FMI call of a component returned fmi2Discard, fmi2Error or
    /// fmi2Fatal (or the FMU could not be instantiated).
    #[error(
        "component {component}: {function}{} returned {status}{}",
        at_time(*.time),
        fmu_log(.messages)
    )]
    Fmi {
        /// Component (instance) name.
        component: String,
        /// The fmi2 function, e.g. `fmi2DoStep`.
        function: &'static str,
        /// Simulation time of the call, when there is one.
        time: Option<f64>,
        /// The status (or reason) returned.
        status: String,
        /// What the FMU logged during the call.
        messages: Vec<String>,
    },
    /// Writing the results failed (the file and the I/O error).
    #[error("output: {0}")]
    Io(String),
}

/// ` at t = 1.5 s` for a call at a simulation time, else nothing.
fn at_time(time: Option<f64>) -> String {
    time.map(|t| format!(" at t = {t} s")).unwrap_or_default()
}

/// One `\n  FMU log: …` line per message.
fn fmu_log(messages: &[String]) -> String {
    messages
        .iter()
        .map(|m| format!("\n  FMU log: {m}"))
        .collect()
}
