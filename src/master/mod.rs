//! A co-simulation master for FMI 2.0 Co-Simulation FMUs wired by an SSP
//! 1.0 package: `uaav run FILE.ssp` and [`run`].
//!
//! - [`ssp`] reads and writes the package (SystemStructure.ssd and the FMUs
//!   under `resources/`);
//! - [`model`] reads each FMU's modelDescription.xml (variables, output
//!   dependencies);
//! - [`fmu`] loads an FMU with the `fmi` crate and checks every call;
//! - [`graph`] resolves the connections and orders them for Gauss–Seidel;
//! - [`run`](mod@run) is the communication loop;
//! - [`output`] writes `results.csv` and `summary.json`;
//! - [`package`] writes FMU archives the way fmu-build does.
//!
//! Nothing here knows the UAAV FMUs: the master runs whatever FMUs the
//! SSP names, wired by its connections.

use std::fmt;

pub mod fmu;
pub mod graph;
pub mod model;
pub mod output;
pub mod package;
pub mod run;
pub mod ssp;

pub use run::{run, RunConfig, RunResult, Scheme, StartValue};

/// Why a run failed.
#[derive(Debug)]
pub enum MasterError {
    /// The SSP package cannot be read or is not supported.
    Ssp(ssp::SspError),
    /// The system or the run configuration is inconsistent (unknown
    /// component or variable, bad connection, bad time grid, ...).
    Setup(String),
    /// The connections form a feedthrough cycle (listed), which a
    /// Gauss–Seidel master without iteration cannot solve.
    AlgebraicLoop(Vec<String>),
    /// An FMI call of a component returned fmi2Discard, fmi2Error or
    /// fmi2Fatal (or the FMU could not be instantiated).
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
    /// Writing the results failed.
    Io(String),
}

impl fmt::Display for MasterError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            MasterError::Ssp(e) => write!(f, "{e}"),
            MasterError::Setup(m) => f.write_str(m),
            MasterError::AlgebraicLoop(links) => write!(
                f,
                "algebraic loop: each of these connections needs the one before it at the same \
                 communication point (direct feedthrough): {} -> (back to the first); \
                 break the loop or use --scheme jacobi",
                links.join(", ")
            ),
            MasterError::Fmi {
                component,
                function,
                time,
                status,
                messages,
            } => {
                write!(f, "component {component}: {function}")?;
                if let Some(t) = time {
                    write!(f, " at t = {t} s")?;
                }
                write!(f, " returned {status}")?;
                for m in messages {
                    write!(f, "\n  FMU log: {m}")?;
                }
                Ok(())
            }
            MasterError::Io(m) => write!(f, "output: {m}"),
        }
    }
}

impl std::error::Error for MasterError {}

impl From<ssp::SspError> for MasterError {
    fn from(e: ssp::SspError) -> Self {
        MasterError::Ssp(e)
    }
}
