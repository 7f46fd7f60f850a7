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
pub mod unpack;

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
    /// The SSP has no components.
    #[error("the SSP has no components")]
    NoComponents,
    /// A component's FMU cannot be loaded.
    #[error("component {component} ({fmu}): {problem}")]
    Load {
        /// Component name.
        component: String,
        /// Its FMU inside the package, e.g. `resources/Lag.fmu`.
        fmu: String,
        /// What is wrong with the FMU (boxed: the `fmi` crate's error is
        /// large).
        #[source]
        problem: Box<fmu::LoadError>,
    },
    /// A connection cannot be executed.
    #[error("connection {connection}: {problem}")]
    Connection {
        /// The connection as written in the SSD.
        connection: ssp::Connection,
        /// What is wrong with it (boxed, to keep the error small).
        #[source]
        problem: Box<graph::ConnectionError>,
    },
    /// A component named by a start value or by `--assume-no-feedthrough`
    /// that the system does not have.
    #[error(
        "{what} {component}: no such component (components: {})",
        .components.join(", ")
    )]
    UnknownComponent {
        /// What names it: `start value for` or `--assume-no-feedthrough`.
        what: &'static str,
        /// The name given.
        component: String,
        /// The system's components.
        components: Vec<String>,
    },
    /// A start value (SSP binding or `--set`) for a variable the component
    /// does not have.
    #[error(
        "--set {component}.{variable}={value}: {component} has no variable {variable}{}",
        did_you_mean(.component, .value, .near)
    )]
    UnknownVariable {
        /// Component name.
        component: String,
        /// The variable name given.
        variable: String,
        /// The value given.
        value: String,
        /// The component's parameters and inputs of the closest names.
        near: Vec<String>,
    },
    /// A start value that cannot be set: the variable is not a parameter or
    /// an input, or the value is not of its type.
    #[error("--set {component}.{variable}={value}: {problem}")]
    StartValue {
        /// Component name.
        component: String,
        /// Variable name.
        variable: String,
        /// The value given.
        value: String,
        /// What is wrong.
        #[source]
        problem: fmu::StartValueError,
    },
    /// No usable time grid (stop time, step size).
    #[error(transparent)]
    TimeGrid(#[from] run::TimeGridError),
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
    /// Writing the results failed.
    #[error("output: {}: {source}", .path.display())]
    Io {
        /// The file or folder.
        path: std::path::PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
    /// summary.json cannot be serialized.
    #[error("output: {0}")]
    Json(#[source] serde_json::Error),
}

/// ` at t = 1.5 s` for a call at a simulation time, else nothing.
fn at_time(time: Option<f64>) -> String {
    time.map(|t| format!(" at t = {t} s")).unwrap_or_default()
}

/// `; did you mean --set c.a=v or --set c.b=v` for the close names, else
/// nothing.
fn did_you_mean(component: &str, value: &str, near: &[String]) -> String {
    if near.is_empty() {
        return String::new();
    }
    // The component is the text before the first dot, the rest is the
    // variable: `controller.k2` of component `controller` is
    // `--set controller.controller.k2=…`.
    let forms: Vec<String> = near
        .iter()
        .map(|n| format!("--set {component}.{n}={value}"))
        .collect();
    format!("; did you mean {}", forms.join(" or "))
}

/// One `\n  FMU log: …` line per message.
fn fmu_log(messages: &[String]) -> String {
    messages
        .iter()
        .map(|m| format!("\n  FMU log: {m}"))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::fmu::{LoadError, StartValueError};
    use super::graph::ConnectionError;
    use super::model::{Causality, ModelDescriptionError, PortError, VarType};
    use super::run::{step_count, TimeGridError};
    use super::ssp::Connection;
    use super::MasterError;

    fn load(problem: LoadError) -> MasterError {
        MasterError::Load {
            component: "lag1".into(),
            fmu: "resources/Lag.fmu".into(),
            problem: Box::new(problem),
        }
    }

    fn connection(problem: ConnectionError) -> MasterError {
        MasterError::Connection {
            connection: Connection::new("a", "y", "b", "u"),
            problem: Box::new(problem),
        }
    }

    fn start(variable: &str, value: &str, problem: StartValueError) -> MasterError {
        MasterError::StartValue {
            component: "lag1".into(),
            variable: variable.into(),
            value: value.into(),
            problem,
        }
    }

    fn unknown_variable(variable: &str, value: &str, near: &[&str]) -> MasterError {
        MasterError::UnknownVariable {
            component: "lag1".into(),
            variable: variable.into(),
            value: value.into(),
            near: near.iter().map(|n| n.to_string()).collect(),
        }
    }

    /// The messages the command line prints (and tests of it match on).
    #[test]
    fn setup_errors_print_the_messages_of_the_command_line() {
        let components = vec!["a".to_string(), "b".to_string()];
        let cases = [
            (MasterError::NoComponents, "the SSP has no components"),
            (
                load(LoadError::FmiVersion("3.0".into())),
                "component lag1 (resources/Lag.fmu): fmiVersion 3.0 is not 2.0",
            ),
            (
                load(LoadError::NoCoSimulation),
                "component lag1 (resources/Lag.fmu): the FMU has no Co-Simulation interface",
            ),
            (
                load(ModelDescriptionError::Missing.into()),
                "component lag1 (resources/Lag.fmu): no modelDescription.xml in the FMU",
            ),
            (
                connection(ConnectionError::NoComponent("b".into())),
                "connection a.y -> b.u: no component b",
            ),
            (
                connection(
                    PortError::Causality {
                        component: "a".into(),
                        variable: "y".into(),
                        want: Causality::Output,
                    }
                    .into(),
                ),
                "connection a.y -> b.u: a.y is not an output",
            ),
            (
                connection(ConnectionError::TypeMismatch {
                    output: VarType::Real,
                    input: VarType::Integer,
                }),
                "connection a.y -> b.u: Real output to Integer input",
            ),
            (
                connection(ConnectionError::StringConnection),
                "connection a.y -> b.u: String connections are not supported",
            ),
            (
                connection(ConnectionError::AlreadyDriven("c.y -> b.u".into())),
                "connection a.y -> b.u: the input is already driven by c.y -> b.u",
            ),
            (
                MasterError::UnknownComponent {
                    what: "--assume-no-feedthrough",
                    component: "c".into(),
                    components: components.clone(),
                },
                "--assume-no-feedthrough c: no such component (components: a, b)",
            ),
            (
                MasterError::UnknownComponent {
                    what: "start value for",
                    component: "c".into(),
                    components,
                },
                "start value for c: no such component (components: a, b)",
            ),
            (
                unknown_variable("nope", "1", &[]),
                "--set lag1.nope=1: lag1 has no variable nope",
            ),
            (
                unknown_variable("t", "0.1", &["T", "k.T"]),
                "--set lag1.t=0.1: lag1 has no variable t; did you mean --set lag1.T=0.1 or \
                 --set lag1.k.T=0.1",
            ),
            (
                start("y", "1", StartValueError::NotSettable),
                "--set lag1.y=1: only parameters and inputs can be set",
            ),
            (
                start("T", "x", StartValueError::NotANumber),
                "--set lag1.T=x: not a number",
            ),
            (
                start("n", "1.5", StartValueError::NotAnInteger),
                "--set lag1.n=1.5: not an integer",
            ),
            (
                start("on", "yes", StartValueError::NotABoolean),
                "--set lag1.on=yes: not a Boolean (true, false, 1, 0)",
            ),
            (
                start("s", "a\0b", StartValueError::ContainsNul),
                "--set lag1.s=a\0b: contains NUL",
            ),
            (
                TimeGridError::NoStopTime.into(),
                "no stop time: give --stop",
            ),
            (
                TimeGridError::NoStepSize.into(),
                "no step size: give --step",
            ),
            (
                step_count(0.0, 0.0, 0.1).unwrap_err(),
                "bad time grid: start 0, stop 0, step 0.1 (need finite values, step > 0, \
                 stop > start)",
            ),
            (
                step_count(0.0, 1e10, 1.0).unwrap_err(),
                "10000000000 steps is too many",
            ),
        ];
        for (e, text) in cases {
            assert_eq!(e.to_string(), text, "{e:?}");
        }
        let io = || std::io::Error::from(std::io::ErrorKind::NotFound);
        let e = MasterError::Io {
            path: "out/results.csv".into(),
            source: io(),
        };
        assert_eq!(e.to_string(), format!("output: out/results.csv: {}", io()));
    }
}
