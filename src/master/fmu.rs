//! One FMI 2.0 Co-Simulation instance, loaded with the `fmi` crate, whose
//! every call is checked: a status of fmi2Discard, fmi2Error or fmi2Fatal
//! becomes a [`MasterError::Fmi`] naming the component, the function, the
//! simulation time and what the FMU logged.
//!
//! The FMU's logger callback (fmi-sys forwards it to the `log` crate) is
//! captured per thread ([`install_log_capture`]): the messages logged
//! during the failing call are attached to the error.
//!
//! The only module that calls the `fmi` crate's instance API. Not here: the
//! description of the FMU (read once by [`super::model`], never from the
//! importer's schema), making its binary loadable ([`super::runtime`]) and
//! the order of the calls ([`super::run`](mod@super::run)).

use std::cell::RefCell;
use std::ffi::CString;

use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common, InstanceCS};
use fmi::fmi2::{Fmi2Error, Fmi2Res};
use fmi::traits::FmiImport;

use super::model::{Causality, ModelDescription, ModelDescriptionError, VarType};
use super::runtime::RuntimeError;
use super::unpack::{Claim, UnpackError};
use super::MasterError;

/// Why a component's FMU cannot be loaded (in [`MasterError::Load`], which
/// names the component and its FMU).
#[derive(Debug, thiserror::Error)]
pub enum LoadError {
    /// Its modelDescription.xml is missing or unusable.
    #[error(transparent)]
    ModelDescription(#[from] ModelDescriptionError),
    /// The FMU is not FMI 2.0 (its fmiVersion).
    #[error("fmiVersion {0} is not 2.0")]
    FmiVersion(String),
    /// The FMU has no Co-Simulation interface.
    #[error("the FMU has no Co-Simulation interface")]
    NoCoSimulation,
    /// The archive cannot be unpacked.
    #[error(transparent)]
    Unpack(#[from] UnpackError),
    /// The `fmi` crate cannot read the FMU or name its binary.
    #[error(transparent)]
    Import(#[from] fmi::Error),
    /// The binary cannot be made loadable (e.g. no Python runtime for a
    /// pythonfmu FMU).
    #[error(transparent)]
    Runtime(#[from] RuntimeError),
}

/// Why a start value cannot be set (in [`MasterError::StartValue`], which
/// names the component, the variable and the value).
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
pub enum StartValueError {
    /// The variable is neither a parameter nor an input.
    #[error("only parameters and inputs can be set")]
    NotSettable,
    /// The variable is a Real and the value is not a number.
    #[error("not a number")]
    NotANumber,
    /// The variable is an Integer and the value is not an `i32`.
    #[error("not an integer")]
    NotAnInteger,
    /// The variable is a Boolean and the value is none of `true`, `false`,
    /// `1`, `0`.
    #[error("not a Boolean (true, false, 1, 0)")]
    NotABoolean,
    /// The variable is a String and the value contains a NUL character.
    #[error("contains NUL")]
    ContainsNul,
}

/// Messages logged by FMUs on this thread, at most [`LOG_KEEP`].
const LOG_KEEP: usize = 64;

thread_local! {
    static CAPTURED: RefCell<Vec<String>> = const { RefCell::new(Vec::new()) };
}

/// A `log::Log` that keeps the FMUs' messages of the calling thread.
struct Capture;

impl log::Log for Capture {
    fn enabled(&self, _: &log::Metadata<'_>) -> bool {
        true
    }

    fn log(&self, record: &log::Record<'_>) {
        // fmi-sys logs FMU messages with the instance name as target.
        if record.module_path() != Some("logger") {
            return;
        }
        let line = format!(
            "[{}] {}: {}",
            record.level(),
            record.target(),
            record.args()
        );
        CAPTURED.with(|c| {
            let mut c = c.borrow_mut();
            if c.len() == LOG_KEEP {
                c.remove(0);
            }
            c.push(line);
        });
    }

    fn flush(&self) {}
}

static CAPTURE: Capture = Capture;

/// Installs the capture as the `log` logger, unless the program already has
/// one (then FMU messages go there and errors carry none).
pub fn install_log_capture() {
    if log::set_logger(&CAPTURE).is_ok() {
        log::set_max_level(log::LevelFilter::Info);
    }
}

/// Takes the messages captured on this thread so far.
fn take_messages() -> Vec<String> {
    CAPTURED.with(|c| std::mem::take(&mut *c.borrow_mut()))
}

/// The log category of the messages that explain an fmi2Warning.
const WARNING_CATEGORY: &str = "logStatusWarning";

/// How many fmi2Warning returns a [`Slave`] keeps between two
/// [`Slave::take_warnings`] (the rest are counted).
const WARNINGS_KEPT: usize = 16;

/// A loaded and instantiated FMU.
pub struct Slave {
    /// The instance; declared first so that it is freed before the
    /// extracted FMU directory is removed.
    instance: InstanceCS,
    /// The unpacked FMU (its temporary directory lives as long as this).
    _import: Fmi2Import,
    /// Component name in the system (also the FMI instance name).
    pub name: String,
    /// The FMU's modelDescription.xml.
    pub md: ModelDescription,
    /// Its fmi2Warning returns so far, each with what it logged
    /// ([`Slave::take_warnings`]; at most [`WARNINGS_KEPT`], then a count).
    warnings: Vec<String>,
    /// fmi2Warning returns beyond [`WARNINGS_KEPT`].
    warnings_dropped: usize,
    /// The claim on the cached binary; declared last so that it is released
    /// after the library is unloaded.
    _claim: Claim,
}

fn status_name(e: &Fmi2Error) -> String {
    match e {
        Fmi2Error::Discard => "fmi2Discard".into(),
        Fmi2Error::Error => "fmi2Error".into(),
        Fmi2Error::Fatal => "fmi2Fatal".into(),
        other => other.to_string(),
    }
}

impl Slave {
    /// Extracts, loads and instantiates (fmi2Instantiate, Co-Simulation)
    /// the `.fmu` in `bytes` as component `name`.
    pub fn load(name: &str, source: &str, bytes: &[u8]) -> Result<Self, MasterError> {
        let failed = |problem: LoadError| MasterError::Load {
            component: name.into(),
            fmu: source.into(),
            problem: Box::new(problem),
        };
        let md = super::model::read_model_description(bytes).map_err(|e| failed(e.into()))?;
        if md.fmi_version != "2.0" {
            return Err(failed(LoadError::FmiVersion(md.fmi_version)));
        }
        if md.cs_model_identifier.is_none() {
            return Err(failed(LoadError::NoCoSimulation));
        }
        let unpacked = super::unpack::unpack(bytes, &super::unpack::Cache::from_env())
            .map_err(|e| failed(e.into()))?;
        let md_path = unpacked.dir.path().join("modelDescription.xml");
        let xml = std::fs::read_to_string(&md_path).map_err(|source| {
            failed(
                UnpackError::Io {
                    path: md_path.clone(),
                    source,
                }
                .into(),
            )
        })?;
        let mut claim = unpacked.claim;
        let import = Fmi2Import::new(unpacked.dir, &xml).map_err(|e| failed(e.into()))?;
        let id = md.cs_model_identifier.as_deref().unwrap_or_default();
        let binary = import.shared_lib_path(id).map_err(|e| failed(e.into()))?;
        let prepared = super::runtime::prepare(
            &import.archive_path().join(&binary),
            &binary.display().to_string(),
        )
        .map_err(|e| failed(e.into()))?;
        let python = prepared.python;
        if python.is_some() {
            // Its library stays loaded for good (runtime::prepare).
            claim.keep_loaded();
        }
        take_messages();
        let instance = import
            .instantiate_cs(name, false, false)
            .map_err(|e| MasterError::Fmi {
                component: name.into(),
                function: "fmi2Instantiate",
                time: None,
                status: match python {
                    // The model's own imports are the usual cause.
                    Some(py) => format!(
                        "{e} (the FMU runs Python code in the interpreter of {}: if the model \
                         imports a package that interpreter lacks, set UAAV_PYTHON to the \
                         python of the environment that has it)",
                        py.interpreter.as_deref().unwrap_or("the loaded libpython")
                    ),
                    None => e.to_string(),
                },
                messages: take_messages(),
            })?;
        // The fmi crate holds the library now.
        drop(prepared);
        let mut slave = Self {
            instance,
            _import: import,
            name: name.into(),
            md,
            warnings: Vec::new(),
            warnings_dropped: 0,
            _claim: claim,
        };
        // The messages that explain an fmi2Warning, where the FMU names
        // the category the standard suggests for them (FMI 2.0 section
        // 2.2.4): logging is otherwise off.
        if slave
            .md
            .log_categories
            .iter()
            .any(|c| c == WARNING_CATEGORY)
        {
            let r = slave.instance.set_debug_logging(true, &[WARNING_CATEGORY]);
            slave.check("fmi2SetDebugLogging", None, r)?;
        }
        Ok(slave)
    }

    /// The fmi2Warning returns since the last call, each as `FUNCTION at t
    /// = T: what the FMU logged` (most recent messages last).
    pub fn take_warnings(&mut self) -> Vec<String> {
        let mut w = std::mem::take(&mut self.warnings);
        if self.warnings_dropped > 0 {
            w.push(format!(
                "{} more fmi2Warning returns not listed",
                std::mem::take(&mut self.warnings_dropped)
            ));
        }
        w
    }

    /// Keeps an fmi2Warning return of `function` (out of line: rare).
    #[cold]
    #[inline(never)]
    fn warned(&mut self, function: &'static str, time: Option<f64>) {
        let messages = take_messages();
        if self.warnings.len() == WARNINGS_KEPT {
            self.warnings_dropped += 1;
            return;
        }
        let at = time.map(|t| format!(" at t = {t}")).unwrap_or_default();
        let said = if messages.is_empty() {
            "nothing logged".to_string()
        } else {
            messages.join("; ")
        };
        self.warnings
            .push(format!("{function}{at} returned fmi2Warning: {said}"));
    }

    /// Turns the result of an fmi2 call into the master's error, with the
    /// messages the FMU logged meanwhile.
    #[inline]
    fn check(
        &mut self,
        function: &'static str,
        time: Option<f64>,
        r: Result<Fmi2Res, Fmi2Error>,
    ) -> Result<(), MasterError> {
        match r {
            Ok(Fmi2Res::OK) => Ok(()),
            Ok(Fmi2Res::Warning) => {
                self.warned(function, time);
                Ok(())
            }
            r => Err(self.failure(function, time, r)),
        }
    }

    /// The error of a status [`Slave::check`] does not accept (out of line:
    /// the step path only tests the status).
    #[cold]
    #[inline(never)]
    fn failure(
        &self,
        function: &'static str,
        time: Option<f64>,
        r: Result<Fmi2Res, Fmi2Error>,
    ) -> MasterError {
        let status = match r {
            Err(e) => status_name(&e),
            // The one success status `check` refuses.
            Ok(_) => "fmi2Pending (asynchronous steps are not supported)".into(),
        };
        MasterError::Fmi {
            component: self.name.clone(),
            function,
            time,
            status,
            messages: take_messages(),
        }
    }

    /// fmi2SetupExperiment(start, stop).
    pub fn setup_experiment(&mut self, start: f64, stop: f64) -> Result<(), MasterError> {
        let r = self.instance.setup_experiment(None, start, Some(stop));
        self.check("fmi2SetupExperiment", Some(start), r)
    }

    /// fmi2EnterInitializationMode.
    pub fn enter_initialization(&mut self, start: f64) -> Result<(), MasterError> {
        let r = self.instance.enter_initialization_mode();
        self.check("fmi2EnterInitializationMode", Some(start), r)
    }

    /// fmi2ExitInitializationMode.
    pub fn exit_initialization(&mut self, start: f64) -> Result<(), MasterError> {
        let r = self.instance.exit_initialization_mode();
        self.check("fmi2ExitInitializationMode", Some(start), r)
    }

    /// Sets the start value of variable `var` from its text `value`
    /// (before initialization). Only parameters and inputs can be set.
    pub fn set_start(&mut self, var: &str, value: &str, time: f64) -> Result<(), MasterError> {
        let bad = |problem: StartValueError| MasterError::StartValue {
            component: self.name.clone(),
            variable: var.into(),
            value: value.into(),
            problem,
        };
        let (_, v) = self
            .md
            .variable(var)
            .ok_or_else(|| MasterError::UnknownVariable {
                component: self.name.clone(),
                variable: var.into(),
                value: value.into(),
                near: self.md.closest(var, |v| {
                    matches!(v.causality, Some(Causality::Parameter | Causality::Input))
                }),
            })?;
        if !matches!(v.causality, Some(Causality::Parameter | Causality::Input)) {
            return Err(bad(StartValueError::NotSettable));
        }
        let vr = [v.value_reference];
        let value = value.trim();
        let r = match v.var_type {
            VarType::Real => {
                let x: f64 = value
                    .parse()
                    .map_err(|_| bad(StartValueError::NotANumber))?;
                self.instance.set_real(&vr, &[x])
            }
            VarType::Integer => {
                let x: i32 = value
                    .parse()
                    .map_err(|_| bad(StartValueError::NotAnInteger))?;
                self.instance.set_integer(&vr, &[x])
            }
            VarType::Boolean => {
                let x = match value {
                    "true" | "1" => 1,
                    "false" | "0" => 0,
                    _ => return Err(bad(StartValueError::NotABoolean)),
                };
                self.instance.set_boolean(&vr, &[x])
            }
            VarType::String => {
                let s = CString::new(value).map_err(|_| bad(StartValueError::ContainsNul))?;
                self.instance.set_string(&vr, &[s]).map(|()| Fmi2Res::OK)
            }
        };
        self.check("fmi2Set (start value)", Some(time), r)
    }

    /// fmi2GetReal.
    pub fn get_real(&mut self, vrs: &[u32], out: &mut [f64], t: f64) -> Result<(), MasterError> {
        let r = self.instance.get_real(vrs, out);
        self.check("fmi2GetReal", Some(t), r)
    }

    /// fmi2GetInteger.
    pub fn get_integer(&mut self, vrs: &[u32], out: &mut [i32], t: f64) -> Result<(), MasterError> {
        let r = self.instance.get_integer(vrs, out);
        self.check("fmi2GetInteger", Some(t), r)
    }

    /// fmi2GetBoolean.
    pub fn get_boolean(&mut self, vrs: &[u32], out: &mut [i32], t: f64) -> Result<(), MasterError> {
        let r = self.instance.get_boolean(vrs, out);
        self.check("fmi2GetBoolean", Some(t), r)
    }

    /// fmi2SetReal.
    pub fn set_real(&mut self, vrs: &[u32], v: &[f64], t: f64) -> Result<(), MasterError> {
        let r = self.instance.set_real(vrs, v);
        self.check("fmi2SetReal", Some(t), r)
    }

    /// fmi2SetInteger.
    pub fn set_integer(&mut self, vrs: &[u32], v: &[i32], t: f64) -> Result<(), MasterError> {
        let r = self.instance.set_integer(vrs, v);
        self.check("fmi2SetInteger", Some(t), r)
    }

    /// fmi2SetBoolean.
    pub fn set_boolean(&mut self, vrs: &[u32], v: &[i32], t: f64) -> Result<(), MasterError> {
        let r = self.instance.set_boolean(vrs, v);
        self.check("fmi2SetBoolean", Some(t), r)
    }

    /// fmi2DoStep from `t` over `h` (newStep = true).
    pub fn do_step(&mut self, t: f64, h: f64) -> Result<(), MasterError> {
        let r = self.instance.do_step(t, h, true);
        self.check("fmi2DoStep", Some(t), r)
    }

    /// fmi2Terminate.
    pub fn terminate(&mut self, t: f64) -> Result<(), MasterError> {
        let r = self.instance.terminate();
        self.check("fmi2Terminate", Some(t), r)
    }
}
