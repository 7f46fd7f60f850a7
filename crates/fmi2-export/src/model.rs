//! The model-author side of the export layer: what a model declares and
//! implements. Everything FMI-generic (state machine, C ABI, value
//! references, FMU state, modelDescription.xml) is derived from this.

use serde::{de::DeserializeOwned, Serialize};

/// FMI 2.0 causality of a variable (FMI 2.0 section 2.2.7).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Causality {
    /// Set by the environment before or during initialization (and at
    /// communication points when tunable).
    Parameter,
    /// Computed from parameters during initialization.
    CalculatedParameter,
    /// Set by the environment at communication points.
    Input,
    /// Computed by the model, read by the environment.
    Output,
    /// Internal, visible for inspection only.
    Local,
}

/// FMI 2.0 variability of a variable.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Variability {
    /// Never changes.
    Constant,
    /// Fixed after initialization.
    Fixed,
    /// Constant between communication points; may change at one.
    Tunable,
    /// Changes only at communication points (every non-Real output/input).
    Discrete,
    /// Changes continuously in time (Real only).
    Continuous,
}

/// FMI 2.0 `initial` attribute. `None` in [`Variable::initial`] means the
/// attribute is omitted (FMI default for the causality/variability pair).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Initial {
    /// Initialized with the start value.
    Exact,
    /// The start value is a guess for an iteration in initialization.
    Approx,
    /// Computed during initialization; no start value is declared.
    Calculated,
}

/// Type, constraints and accessors of a variable. The start value written to
/// modelDescription.xml is the getter applied to `M::default()`, so the XML
/// can never disagree with the model's defaults.
///
/// `set` is `None` for variables the environment never sets (outputs,
/// calculated parameters, locals, constants); a settable variable (parameter,
/// input) needs `Some`. The layer checks the FMI rules, finiteness and
/// `min`/`max` before it calls `set`, so a setter only stores the value.
pub enum Value<M> {
    /// `<Real>`: an `f64`.
    Real {
        /// Name of a unit of [`ModelInfo::units`].
        unit: Option<&'static str>,
        /// Name of one of that unit's display units.
        display_unit: Option<&'static str>,
        /// Smallest allowed value (inclusive); checked on set.
        min: Option<f64>,
        /// Largest allowed value (inclusive); checked on set.
        max: Option<f64>,
        /// Reads the value.
        get: RealGet<M>,
        /// Stores a checked value.
        set: Option<RealSet<M>>,
    },
    /// `<Integer>`: an `i32`.
    Integer {
        /// Smallest allowed value (inclusive); checked on set.
        min: Option<i32>,
        /// Largest allowed value (inclusive); checked on set.
        max: Option<i32>,
        /// Reads the value.
        get: fn(&M) -> i32,
        /// Stores a checked value.
        set: Option<fn(&mut M, i32)>,
    },
    /// `<Boolean>`.
    Boolean {
        /// Reads the value.
        get: fn(&M) -> bool,
        /// Stores a value.
        set: Option<fn(&mut M, bool)>,
    },
    /// `<String>`: UTF-8 without NUL characters.
    String {
        /// Reads the value.
        get: fn(&M) -> &str,
        /// Stores a value (the layer refuses NULL and non-UTF-8 input).
        set: Option<fn(&mut M, &str)>,
    },
}

/// How the layer reads a `<Real>`.
///
/// A model that keeps several variables in one array (a state vector, a
/// force vector) declares them as elements of it: a get of consecutive
/// value references that are consecutive elements of the same slice then
/// calls the slice's accessor once and copies the run, instead of calling
/// one getter per value.
pub enum RealGet<M> {
    /// The value a function computes from the model.
    Value(fn(&M) -> f64),
    /// Element `index` of the slice the function returns (its length must
    /// not depend on the model's state: [`crate::check_declaration`] checks
    /// `index` against the slice of `M::default()`).
    Element(fn(&M) -> &[f64], usize),
}

/// How the layer stores a checked `<Real>`.
pub enum RealSet<M> {
    /// A function storing one value.
    Value(fn(&mut M, f64)),
    /// Element `index` of a block: the function stores `values` as
    /// elements `first..first + values.len()` of the block (the layer
    /// passes a run of consecutive value references declared as
    /// consecutive elements of the same function in one call).
    Element(fn(&mut M, usize, &[f64]), usize),
}

impl<M> RealGet<M> {
    /// The value in `model`.
    #[inline]
    pub fn read(&self, model: &M) -> f64 {
        match *self {
            RealGet::Value(get) => get(model),
            RealGet::Element(slice, index) => slice(model)[index],
        }
    }
}

impl<M> RealSet<M> {
    /// Stores `x` into `model`.
    #[inline]
    pub fn write(&self, model: &mut M, x: f64) {
        match *self {
            RealSet::Value(set) => set(model, x),
            RealSet::Element(set, index) => set(model, index, std::slice::from_ref(&x)),
        }
    }
}

impl<M> Value<M> {
    /// The FMI type name: `Real`, `Integer`, `Boolean` or `String`.
    pub fn type_name(&self) -> &'static str {
        match self {
            Value::Real { .. } => "Real",
            Value::Integer { .. } => "Integer",
            Value::Boolean { .. } => "Boolean",
            Value::String { .. } => "String",
        }
    }

    /// Whether the environment can set the variable: the setter is `Some`.
    pub const fn has_setter(&self) -> bool {
        match self {
            Value::Real { set, .. } => set.is_some(),
            Value::Integer { set, .. } => set.is_some(),
            Value::Boolean { set, .. } => set.is_some(),
            Value::String { set, .. } => set.is_some(),
        }
    }

    /// A `<Real>` without unit or limits (add them with [`Variable::unit`],
    /// [`Variable::bounds`]).
    pub const fn real(get: fn(&M) -> f64, set: Option<fn(&mut M, f64)>) -> Self {
        Value::Real {
            unit: None,
            display_unit: None,
            min: None,
            max: None,
            get: RealGet::Value(get),
            set: match set {
                Some(set) => Some(RealSet::Value(set)),
                None => None,
            },
        }
    }

    /// A `<Real>` that is element `index` of an array of the model: `get`
    /// returns the array as a slice, `set(model, first, values)` stores
    /// `values` as its elements `first..` (see [`RealGet::Element`],
    /// [`RealSet::Element`]). Declare the elements of one array with the
    /// same two functions, at consecutive value references, e.g.
    ///
    /// ```
    /// # use fmi2_export::{Value, Variable};
    /// # struct Arm { q: [f64; 2] }
    /// type Var = Variable<Arm>;
    /// fn q(m: &Arm) -> &[f64] { &m.q }
    /// fn set_q(m: &mut Arm, first: usize, v: &[f64]) {
    ///     m.q[first..first + v.len()].copy_from_slice(v)
    /// }
    /// static VARIABLES: [Var; 2] = [
    ///     Var::input("q1", "Joint 1", Value::real_element(q, Some(set_q), 0)),
    ///     Var::input("q2", "Joint 2", Value::real_element(q, Some(set_q), 1)),
    /// ];
    /// ```
    pub const fn real_element(
        get: fn(&M) -> &[f64],
        set: Option<fn(&mut M, usize, &[f64])>,
        index: usize,
    ) -> Self {
        Value::Real {
            unit: None,
            display_unit: None,
            min: None,
            max: None,
            get: RealGet::Element(get, index),
            set: match set {
                Some(set) => Some(RealSet::Element(set, index)),
                None => None,
            },
        }
    }

    /// An `<Integer>` without limits (add them with [`Variable::integer_bounds`]).
    pub const fn integer(get: fn(&M) -> i32, set: Option<fn(&mut M, i32)>) -> Self {
        Value::Integer {
            min: None,
            max: None,
            get,
            set,
        }
    }

    /// A `<Boolean>`.
    pub const fn boolean(get: fn(&M) -> bool, set: Option<fn(&mut M, bool)>) -> Self {
        Value::Boolean { get, set }
    }

    /// A `<String>`.
    pub const fn string(get: fn(&M) -> &str, set: Option<fn(&mut M, &str)>) -> Self {
        Value::String { get, set }
    }
}

/// One model variable. Its value reference is its position in
/// [`ModelInfo::variables`] plus one (value reference 0 is the independent
/// variable `time`, which the layer declares itself).
pub struct Variable<M> {
    /// FMI structured name, e.g. `vehicle.mass`, `eta.x`.
    pub name: &'static str,
    /// One-line description (the XML `description`; may be empty).
    pub description: &'static str,
    /// FMI causality.
    pub causality: Causality,
    /// FMI variability.
    pub variability: Variability,
    /// Explicit `initial`; `None` takes FMI's default for the
    /// causality/variability pair (see [`Variable::effective_initial`]).
    pub initial: Option<Initial>,
    /// Type, constraints and accessors.
    pub value: Value<M>,
    /// For outputs: names of the inputs this output depends on
    /// algebraically (direct feedthrough). Empty: depends on none.
    pub depends_on: &'static [&'static str],
}

/// A unit of `<UnitDefinitions>`: SI base-unit exponents and display units.
#[derive(Debug, Clone, Copy)]
pub struct UnitDefinition {
    /// The unit's name as variables refer to it, e.g. `m/s`, `N.m`, `1`.
    pub name: &'static str,
    /// Exponents of kg, m, s, A, K, mol, cd, rad.
    pub base: [i32; 8],
    /// `(name, factor, offset)` of each display unit.
    pub display: &'static [(&'static str, f64, f64)],
}

/// `<DefaultExperiment>`.
#[derive(Debug, Clone, Copy)]
pub struct DefaultExperiment {
    /// Default start time (s); also the instance's start time until
    /// fmi2SetupExperiment sets one.
    pub start_time: f64,
    /// Default stop time (s).
    pub stop_time: f64,
    /// Default relative tolerance, if the model has a use for one.
    pub tolerance: Option<f64>,
    /// Default communication step size (s).
    pub step_size: f64,
}

/// Static description of one FMU.
pub struct ModelInfo<M: 'static> {
    /// `modelIdentifier`: the shared library's base name and a C identifier.
    pub model_identifier: &'static str,
    /// `modelName`.
    pub model_name: &'static str,
    /// One-paragraph description (XML `description`, documentation heading).
    pub description: &'static str,
    /// Model version (XML `version`, documentation page); empty: omitted.
    pub version: &'static str,
    /// Author (XML `author`, documentation page); empty: omitted.
    pub author: &'static str,
    /// Copyright notice (XML `copyright`, documentation page), e.g.
    /// `Copyright 2026 Someone`; empty: omitted.
    pub copyright: &'static str,
    /// Licence terms (XML `license`, documentation page): an SPDX expression
    /// and where the licence texts are, e.g. `MIT; text:
    /// documentation/licenses/LICENSE-MIT`; empty: omitted.
    pub license: &'static str,
    /// `<DefaultExperiment>`.
    pub default_experiment: DefaultExperiment,
    /// Every unit the variables use (the layer adds `s` for `time` if it is missing).
    pub units: &'static [UnitDefinition],
    /// `(name, description)` of the model's own log categories; the layer
    /// adds its standard ones (`logStatusError`, `logStatusWarning`, `logEvents`, ...).
    pub log_categories: &'static [(&'static str, &'static str)],
    /// The variables, in value-reference order (vr = index + 1).
    pub variables: &'static [Variable<M>],
}

/// A domain error: becomes fmi2Error plus a logged message at the C boundary,
/// or, from [`Model::do_step`] with [`ModelError::stopped`], fmi2Discard.
#[derive(Debug, Clone, PartialEq)]
pub struct ModelError {
    /// The variable at fault, if one is (its name is logged).
    pub variable: Option<&'static str>,
    /// What is wrong, for a human.
    pub message: String,
    /// Only from [`Model::do_step`]: the step ended early at this time, with
    /// the model's state consistent there (fmi2Discard, and
    /// fmi2LastSuccessfulTime reports it).
    pub stopped_at: Option<f64>,
}

impl ModelError {
    /// An error not attributed to a variable.
    pub fn new(message: impl Into<String>) -> Self {
        Self {
            variable: None,
            message: message.into(),
            stopped_at: None,
        }
    }
    /// An error attributed to `variable` (its name is logged first).
    pub fn variable(variable: &'static str, message: impl Into<String>) -> Self {
        Self {
            variable: Some(variable),
            message: message.into(),
            stopped_at: None,
        }
    }
    /// From [`Model::do_step`] only: the model advanced to `at` (after the
    /// step's start, before its end), its state and outputs belong to `at`,
    /// and it stopped for `message` (e.g. its work limit). The layer returns
    /// fmi2Discard, enters StepFailed and reports `at` as
    /// fmi2LastSuccessfulTime; the master may restore an FMU state and retry
    /// with smaller steps. Any other `at` is treated as a plain error.
    pub fn stopped(at: f64, message: impl Into<String>) -> Self {
        Self {
            variable: None,
            message: message.into(),
            stopped_at: Some(at),
        }
    }
}

/// Constructors, `const` so that a model declares its variables in a
/// `static`: pick the causality, then refine with the builder methods.
/// Name the model type in the path (an alias does it once), so that the
/// accessor closures need no annotations, e.g.
///
/// ```
/// # use fmi2_export::{Value, Variable};
/// # struct Spring { x: f64, force: f64 }
/// type Var = Variable<Spring>;
/// static VARIABLES: [Var; 2] = [
///     Var::input(
///         "force",
///         "External force",
///         Value::real(|m| m.force, Some(|m, v| m.force = v)),
///     )
///     .unit("N")
///     .bounds(Some(-1e6), Some(1e6)),
///     Var::output("x", "Position", Value::real(|m| m.x, None))
///         .unit("m")
///         .depends_on(&["force"]),
/// ];
/// ```
///
/// Each leaves `initial` to FMI's default and `depends_on` empty; the
/// variability is the usual one of the causality (continuous for a Real
/// input or output, discrete for the other types, fixed for parameters).
impl<M> Variable<M> {
    /// A variable of any causality and variability.
    pub const fn new(
        name: &'static str,
        description: &'static str,
        causality: Causality,
        variability: Variability,
        value: Value<M>,
    ) -> Self {
        Self {
            name,
            description,
            causality,
            variability,
            initial: None,
            value,
            depends_on: &[],
        }
    }

    /// An input: continuous if Real, else discrete.
    pub const fn input(name: &'static str, description: &'static str, value: Value<M>) -> Self {
        let variability = Self::time_variability(&value);
        Self::new(name, description, Causality::Input, variability, value)
    }

    /// An output: continuous if Real, else discrete (`initial` calculated
    /// by FMI's default).
    pub const fn output(name: &'static str, description: &'static str, value: Value<M>) -> Self {
        let variability = Self::time_variability(&value);
        Self::new(name, description, Causality::Output, variability, value)
    }

    /// A fixed parameter (make it tunable with [`Variable::variability`]).
    pub const fn parameter(name: &'static str, description: &'static str, value: Value<M>) -> Self {
        Self::new(
            name,
            description,
            Causality::Parameter,
            Variability::Fixed,
            value,
        )
    }

    /// Continuous for a Real, discrete for the other types (FMI 2.0 allows
    /// continuous only for Real).
    const fn time_variability(value: &Value<M>) -> Variability {
        match value {
            Value::Real { .. } => Variability::Continuous,
            _ => Variability::Discrete,
        }
    }

    /// With another variability.
    pub const fn variability(mut self, variability: Variability) -> Self {
        self.variability = variability;
        self
    }

    /// With an explicit `initial`.
    pub const fn initial(mut self, initial: Initial) -> Self {
        self.initial = Some(initial);
        self
    }

    /// An output with direct feedthrough from the inputs named.
    pub const fn depends_on(mut self, inputs: &'static [&'static str]) -> Self {
        self.depends_on = inputs;
        self
    }

    /// A Real's unit (a name of [`ModelInfo::units`]); panics (at compile
    /// time in a `static`) for another type.
    pub const fn unit(mut self, name: &'static str) -> Self {
        match &mut self.value {
            Value::Real { unit, .. } => *unit = Some(name),
            _ => panic!("only a Real has a unit"),
        }
        self
    }

    /// A Real's display unit (one of its unit's); panics for another type.
    pub const fn display_unit(mut self, name: &'static str) -> Self {
        match &mut self.value {
            Value::Real { display_unit, .. } => *display_unit = Some(name),
            _ => panic!("only a Real has a display unit"),
        }
        self
    }

    /// A Real's `min` and `max` (inclusive; `None`: unbounded); panics for
    /// another type.
    pub const fn bounds(mut self, lower: Option<f64>, upper: Option<f64>) -> Self {
        match &mut self.value {
            Value::Real { min, max, .. } => {
                *min = lower;
                *max = upper;
            }
            _ => panic!("bounds: not a Real (use integer_bounds)"),
        }
        self
    }

    /// An Integer's `min` and `max` (inclusive; `None`: unbounded); panics
    /// for another type.
    pub const fn integer_bounds(mut self, lower: Option<i32>, upper: Option<i32>) -> Self {
        match &mut self.value {
            Value::Integer { min, max, .. } => {
                *min = lower;
                *max = upper;
            }
            _ => panic!("integer_bounds: not an Integer"),
        }
        self
    }
}

impl<M> Variable<M> {
    /// The `initial` that applies: the declared one, else FMI 2.0's
    /// default for the causality/variability pair (`None` for inputs,
    /// which have no `initial` but always a start value).
    pub fn effective_initial(&self) -> Option<Initial> {
        if self.initial.is_some() {
            return self.initial;
        }
        match (self.causality, self.variability) {
            (Causality::Input, _) => None,
            (_, Variability::Constant) => Some(Initial::Exact),
            (Causality::Parameter, _) => Some(Initial::Exact),
            _ => Some(Initial::Calculated),
        }
    }

    /// Whether FMI 2.0 requires (and allows) a start value in the XML.
    pub fn has_start(&self) -> bool {
        self.causality == Causality::Input
            || matches!(
                self.effective_initial(),
                Some(Initial::Exact | Initial::Approx)
            )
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
///
/// Check [`Log::enabled`] before formatting, so a step allocates nothing
/// while logging is off.
pub trait Log {
    /// Whether messages of `category` reach the master now.
    fn enabled(&self, category: &str) -> bool;
    /// Sends `message` (status fmi2OK) if `category` is enabled.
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

    /// Advance from `t` to exactly `t + h`. Must not allocate (on success).
    /// A model that cannot finish the step in bounded work advances as far
    /// as it can and returns [`ModelError::stopped`] (fmi2Discard).
    fn do_step(&mut self, t: f64, h: f64, log: &dyn Log) -> Result<(), ModelError>;

    /// Recompute outputs that depend algebraically on inputs (direct
    /// feedthrough). The layer calls it before the first fmi2GetXxx after
    /// anything changed: a set, initialize, a step, an FMU state restore or a
    /// reset. So it may run in InitializationMode before
    /// [`Model::initialize`] and must then cope with start values. Must not
    /// allocate.
    fn update_outputs(&mut self, _t: f64) {}

    /// `true`: [`Model::do_step`] finds the outputs current. The layer then
    /// also calls [`Model::update_outputs`] before a step when anything
    /// changed since it last did (as before a get), so a model can accept
    /// at the step what it computed for its outputs instead of computing
    /// it again. `false` (the default) saves that call for a model whose
    /// step does not need it.
    const OUTPUTS_BEFORE_STEP: bool = false;

    /// A tunable parameter changed at the communication point `t` and the
    /// new values passed [`Model::validate`]: rebuild data derived from
    /// parameters and recompute the outputs they change, so that an output
    /// read next belongs to the new values at `t` (not only those with
    /// direct feedthrough, which [`Model::update_outputs`] refreshes). Must
    /// not fail (validation already happened).
    fn parameters_changed(&mut self, _t: f64) {}

    /// What is not quite right about the experiment fmi2SetupExperiment
    /// set, given the final parameters (e.g. a stop time past the range a
    /// model is valid on), for a human; `None` (the default) when nothing
    /// is. Asked at fmi2ExitInitializationMode after [`Model::initialize`]
    /// succeeded: a message makes that call return fmi2Warning, sent under
    /// `logStatusWarning` when the master has that category on. The
    /// simulation can go on (FMI 2.0 section 2.1.3, fmi2Warning).
    fn experiment_warning(&self, _start_time: f64, _stop_time: Option<f64>) -> Option<String> {
        None
    }

    /// A cheap check of the model's state (e.g. that it is finite), called
    /// after fmi2ExitInitializationMode's [`Model::initialize`], after every
    /// [`Model::do_step`] and after fmi2DeSerializeFMUstate. An error makes
    /// that call fmi2Error, so a state that went wrong never reaches the
    /// master under fmi2OK. Must not allocate on success.
    fn check(&self) -> Result<(), ModelError> {
        Ok(())
    }

    /// Rebuild data skipped by serde (caches) after deserialization; the
    /// decoded parameters have passed [`Model::validate`] when the state was
    /// taken after initialization. An error refuses the blob.
    fn after_deserialize(&mut self) -> Result<(), ModelError> {
        Ok(())
    }

    /// Revision of the meaning of the serialized model, part of a blob's
    /// layout identity with the traced serde shape of `Self`
    /// ([`crate::snapshot`]): raise it when a change keeps the shape (names
    /// and types of the fields) but changes what the values mean, so that
    /// blobs of older builds are refused instead of misread.
    const STATE_REVISION: u32 = 0;
}
