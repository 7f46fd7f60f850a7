//! The model-author side of the export layer: what a model declares and
//! implements. Everything FMI-generic (state machine, C ABI, value
//! references, FMU state, modelDescription.xml) is derived from this.

use serde::{de::DeserializeOwned, Serialize};

/// FMI 2.0 causality of a variable (FMI 2.0 section 2.2.7).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Causality {
    Parameter,
    CalculatedParameter,
    Input,
    Output,
    Local,
}

/// FMI 2.0 variability of a variable.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Variability {
    Constant,
    Fixed,
    Tunable,
    Discrete,
    Continuous,
}

/// FMI 2.0 `initial` attribute. `None` in [`Variable::initial`] means the
/// attribute is omitted (FMI default for the causality/variability pair).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Initial {
    Exact,
    Approx,
    Calculated,
}

/// Type, constraints and accessors of a variable. The start value written to
/// modelDescription.xml is the getter applied to `M::default()`, so the XML
/// can never disagree with the model's defaults.
pub enum Value<M> {
    Real {
        unit: Option<&'static str>,
        display_unit: Option<&'static str>,
        min: Option<f64>,
        max: Option<f64>,
        get: fn(&M) -> f64,
        set: Option<fn(&mut M, f64)>,
    },
    Integer {
        min: Option<i32>,
        max: Option<i32>,
        get: fn(&M) -> i32,
        set: Option<fn(&mut M, i32)>,
    },
    Boolean {
        get: fn(&M) -> bool,
        set: Option<fn(&mut M, bool)>,
    },
    String {
        get: fn(&M) -> &str,
        set: Option<fn(&mut M, &str)>,
    },
}

/// One model variable. Its value reference is its position in
/// [`ModelInfo::variables`] plus one (value reference 0 is the independent
/// variable `time`, which the layer declares itself).
pub struct Variable<M> {
    /// FMI structured name, e.g. `vehicle.mass`, `eta.x`.
    pub name: &'static str,
    pub description: &'static str,
    pub causality: Causality,
    pub variability: Variability,
    pub initial: Option<Initial>,
    pub value: Value<M>,
    /// For outputs: names of the inputs this output depends on
    /// algebraically (direct feedthrough). Empty: depends on none.
    pub depends_on: &'static [&'static str],
}

/// A unit of `<UnitDefinitions>`: SI base-unit exponents and display units.
#[derive(Debug, Clone, Copy)]
pub struct UnitDefinition {
    pub name: &'static str,
    /// Exponents of kg, m, s, A, K, mol, cd, rad.
    pub base: [i32; 8],
    /// `(name, factor, offset)` of each display unit.
    pub display: &'static [(&'static str, f64, f64)],
}

/// `<DefaultExperiment>`.
#[derive(Debug, Clone, Copy)]
pub struct DefaultExperiment {
    pub start_time: f64,
    pub stop_time: f64,
    pub tolerance: Option<f64>,
    pub step_size: f64,
}

/// Static description of one FMU.
pub struct ModelInfo<M: 'static> {
    pub model_identifier: &'static str,
    pub model_name: &'static str,
    pub description: &'static str,
    pub version: &'static str,
    pub author: &'static str,
    pub default_experiment: DefaultExperiment,
    pub units: &'static [UnitDefinition],
    /// `(name, description)` of the model's own log categories; the layer
    /// adds its standard ones (`logStatusError`, `logStatusWarning`, `logEvents`, ...).
    pub log_categories: &'static [(&'static str, &'static str)],
    pub variables: &'static [Variable<M>],
}

/// A domain error: becomes fmi2Error plus a logged message at the C boundary.
#[derive(Debug, Clone, PartialEq)]
pub struct ModelError {
    /// The variable at fault, if one is (its name is logged).
    pub variable: Option<&'static str>,
    pub message: String,
}

impl ModelError {
    pub fn new(message: impl Into<String>) -> Self {
        Self { variable: None, message: message.into() }
    }
    pub fn variable(variable: &'static str, message: impl Into<String>) -> Self {
        Self { variable: Some(variable), message: message.into() }
    }
}

impl std::fmt::Display for ModelError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self.variable {
            Some(v) => write!(f, "{v}: {}", self.message),
            None => f.write_str(&self.message),
        }
    }
}

impl std::error::Error for ModelError {}

/// Logging handle passed to the model; formats nothing unless the category
/// is enabled by the master.
pub trait Log {
    fn enabled(&self, category: &str) -> bool;
    fn log(&self, category: &str, message: &str);
}

/// A model exported as an FMI 2.0 Co-Simulation FMU.
///
/// The whole model (parameters, state, outputs) is one value of `Self`; the
/// layer clones it for fmi2GetFMUstate and serializes it with serde for
/// fmi2SerializeFMUstate, so a restored instance continues bit for bit.
pub trait Model: Default + Clone + Serialize + DeserializeOwned + Send + 'static {
    /// The static description: identity, units, variables.
    fn info() -> &'static ModelInfo<Self>;

    /// Check every parameter (not only its min/max, which the layer checks on
    /// set): called at fmi2ExitInitializationMode and after a tunable
    /// parameter changed at a communication point. Name the variable at fault.
    fn validate(&self) -> Result<(), ModelError>;

    /// fmi2ExitInitializationMode: parameters are final; build derived data
    /// and set the state from the initial-condition parameters.
    fn initialize(&mut self, start_time: f64, log: &dyn Log) -> Result<(), ModelError>;

    /// Advance from `t` to exactly `t + h`. Must not allocate.
    fn do_step(&mut self, t: f64, h: f64, log: &dyn Log) -> Result<(), ModelError>;

    /// Recompute outputs that depend algebraically on inputs; called by the
    /// layer before outputs are read whenever inputs changed since the last
    /// call (direct feedthrough). Must not allocate.
    fn update_outputs(&mut self, _t: f64) {}

    /// Rebuild data skipped by serde (caches) after deserialization.
    fn after_deserialize(&mut self) {}
}
