//! `UaavController`: the backstepping trajectory-tracking controller with its
//! disturbance observer ([`uaav::control`]) as an FMI 2.0 Co-Simulation FMU
//! (docs/design.md §4 and §5).
//!
//! Time semantics (docs/controller.md section 4):
//! - Whenever the master sets inputs, the next `fmi2GetReal` returns the
//!   outputs for them at the current communication point (direct
//!   feedthrough, declared in ModelStructure). New `eta.*`/`nu.*` are a new
//!   measurement ([`Sample::Measured`]), with the τ the plant held over the
//!   last step from `appliedTau.*` when the master set them.
//! - `fmi2DoStep(t, h)` commits the sample at t (the observer and the
//!   command filter advance only there). Afterwards every output belongs to
//!   t + h: evaluated there with the inputs held ([`Sample::Held`]: for the
//!   state predicted from the last sample; the reference moves on, nothing
//!   is measured) until new inputs arrive.
//! - `appliedTau.*` never set (a third-party plant without that output): the
//!   observer takes the controller's own last τ as the one the plant held,
//!   which is right under Gauss–Seidel exchange only; logged once under
//!   `logExchange`.

use fmi2_export::Initial::Calculated;
use fmi2_export::{
    export_fmi2, Connection, DefaultExperiment, Documentation, Log, Model, ModelError, ModelInfo,
    Value, Variable,
};
use nalgebra::Vector6;
use serde::{Deserialize, Serialize};
use uaav::control::{
    AlphaDotMode, ControlError, ControlOutput, Controller, ControllerParams, EstimateLevel,
    ObserverOrder, Pending, ReferenceMode, ReferenceSample, Sample,
};
use uaav::physics::params::ParamError;
use uaav::physics::plant::State;

/// modelIdentifier: the name of the shared library inside the FMU.
pub const MODEL_IDENTIFIER: &str = uaav::interface::CONTROLLER_MODEL;

/// The log category of the exchange assumption.
const LOG_EXCHANGE: &str = "logExchange";

/// Bits of the `appliedTau.*` channels the observer uses: X, Y, Z, M.
const OBSERVED_CHANNELS: u8 = 0b01_0111;

/// The FMU's whole value: parameters, inputs, the controller and its outputs.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct UaavController {
    /// Parameters as set by the master (start values: the paper's controller).
    params: ControllerParams,
    /// Built from `params` at fmi2ExitInitializationMode.
    controller: Option<Controller>,
    /// The measured plant state [η; ν] (inputs `eta.*`, `nu.*`).
    measured: State,
    /// The external reference (inputs `referenceInput.*`, used when
    /// `reference.mode` = 1).
    external: ReferenceSample,
    /// The τ the plant held over the last step (inputs `appliedTau.*`).
    applied: Vector6<f64>,
    /// `eta.*`/`nu.*` were set since the last committed sample: they are a
    /// new measurement.
    state_fresh: bool,
    /// Bit i: `appliedTau` channel i was set since the last committed sample.
    applied_set: u8,
    /// The Gauss–Seidel fallback has been logged.
    fallback_logged: bool,
    /// The outputs at the current communication point.
    out: ControlOutput,
    /// The checked sample `out` was computed from, for fmi2DoStep to accept
    /// (the layer brings the outputs up to date before a step:
    /// [`Model::OUTPUTS_BEFORE_STEP`]); `None` when it was refused, before
    /// initialization, and in a deserialized state.
    #[serde(skip)]
    pending: Option<Pending>,
}

impl Default for UaavController {
    /// The paper's controller; the measured-state inputs start at the
    /// default scenario's initial state (docs/design.md §6), so a master that does not
    /// propagate the plant's initial outputs before the first step (fmpy's
    /// SSP runner) still starts the default scenario consistently.
    fn default() -> Self {
        let params = ControllerParams::default();
        let mut measured = State::zeros();
        measured
            .fixed_rows_mut::<6>(0)
            .copy_from(&params.nominal.initial.eta);
        measured
            .fixed_rows_mut::<6>(6)
            .copy_from(&params.nominal.initial.nu);
        Self {
            params,
            controller: None,
            measured,
            external: ReferenceSample::default(),
            applied: Vector6::zeros(),
            state_fresh: false,
            applied_set: 0,
            fallback_logged: false,
            out: ControlOutput::default(),
            pending: None,
        }
    }
}

impl UaavController {
    /// What the inputs held now are: a new measurement (with the applied τ
    /// of the channels the master set, the controller's own committed τ
    /// for the others) or the committed sample's state, held.
    fn sample(&self) -> Sample {
        if !self.state_fresh {
            return Sample::Held;
        }
        if self.applied_set == 0 {
            return Sample::GAUSS_SEIDEL;
        }
        let own = self
            .controller
            .as_ref()
            .and_then(|c| c.committed())
            .map_or_else(Vector6::zeros, |c| c.output.tau);
        let applied = Vector6::from_fn(|i, _| {
            if self.applied_set & (1 << i) != 0 {
                self.applied[i]
            } else {
                own[i]
            }
        });
        Sample::Measured {
            applied: Some(applied),
        }
    }

    /// Logs, once, that the observer assumes Gauss–Seidel exchange for the
    /// `appliedTau` channels the master did not set, when the sample about
    /// to be committed measures a step.
    fn log_fallback(&mut self, t: f64, log: &dyn Log) {
        let measures = self
            .controller
            .as_ref()
            .and_then(|c| c.committed())
            .is_some_and(|c| c.measured && t > c.t);
        let missing = OBSERVED_CHANNELS & !self.applied_set;
        if self.fallback_logged
            || !self.state_fresh
            || !measures
            || missing == 0
            || !log.enabled(LOG_EXCHANGE)
        {
            return;
        }
        let names: Vec<&str> = uaav::interface::APPLIED_TAU
            .iter()
            .enumerate()
            .filter(|(i, _)| missing & (1 << i) != 0)
            .map(|(_, n)| *n)
            .collect();
        log.log(
            LOG_EXCHANGE,
            &format!(
                "t = {t}: {} not set by the master: the observer takes this controller's own \
                 last tau as the one the plant held over the step, which assumes Gauss-Seidel \
                 exchange (connect the plant's appliedTau.* outputs for any other order; logged once)",
                names.join(", ")
            ),
        );
        self.fallback_logged = true;
    }

    /// The outputs in InitializationMode: those of the start values (the
    /// last ones if the parameters do not make a controller). Out of line:
    /// a controller built here is big, and a step's stack frames stay
    /// small without it.
    #[cold]
    #[inline(never)]
    fn initial_output(&self, t: f64, sample: Sample) -> ControlOutput {
        match Controller::new(self.params.clone()) {
            Ok(c) => c.output(t, &self.measured, &self.external, sample),
            Err(_) => self.out,
        }
    }
}

/// A parameter error as a model error naming the FMI variable of the
/// field at fault ([`FIELD_NAMES`]). A field without a row (none that
/// [`ControllerParams::validate`] reports for a value the FMU can set: the
/// tests check it) is still an error, named by its field path.
fn model_error(e: ParamError) -> ModelError {
    match uaav::interface::declaration::fmi_name(FIELD_NAMES, &e.field) {
        Some(name) => ModelError::variable(name, e.message),
        None => ModelError::new(e.to_string()),
    }
}

impl Model for UaavController {
    fn info() -> &'static ModelInfo<Self> {
        &INFO
    }

    /// fmi2DoStep accepts the sample update_outputs evaluated.
    const OUTPUTS_BEFORE_STEP: bool = true;

    fn validate(&self) -> Result<(), ModelError> {
        self.params.validate().map_err(model_error)
    }

    fn initialize(&mut self, start_time: f64, log: &dyn Log) -> Result<(), ModelError> {
        let c = Controller::new(self.params.clone()).map_err(model_error)?;
        self.out = c.output(start_time, &self.measured, &self.external, self.sample());
        if log.enabled("logEvents") {
            log.log(
                "logEvents",
                &format!(
                    "initialized at t = {start_time}: observer order {}, alpha-dot mode {}",
                    self.params.observer.order.code(),
                    self.params.alpha_dot.code()
                ),
            );
        }
        self.controller = Some(c);
        Ok(())
    }

    /// A run past the built-in reference's range ([`uaav::control::ReferenceParams::range_warning`]).
    fn experiment_warning(&self, start_time: f64, stop_time: Option<f64>) -> Option<String> {
        self.params
            .reference
            .range_warning(start_time, stop_time.unwrap_or(start_time))
    }

    fn do_step(&mut self, t: f64, _h: f64, log: &dyn Log) -> Result<(), ModelError> {
        self.log_fallback(t, log);
        let sample = self.sample();
        let c = self
            .controller
            .as_mut()
            .ok_or_else(|| ModelError::new("fmi2DoStep before initialization"))?;
        // The sample at t (the inputs held at this communication point) is
        // accepted: the one the outputs were computed from, which the layer
        // brought up to date for this step; evaluated again only when there
        // is none of this time or it is stale (neither happens in a step
        // the layer calls), or to tell why the inputs are refused. The
        // outputs are re-evaluated at t + h by update_outputs.
        let commit = |c: &mut Controller| c.commit(t, &self.measured, &self.external, sample);
        let accepted = match self.pending.as_ref().filter(|p| p.t() == t) {
            Some(p) => match c.accept(p) {
                Err(ControlError::Stale { .. }) => commit(c),
                accepted => accepted,
            },
            None => commit(c),
        };
        self.pending = None;
        accepted.map_err(|e| ModelError::new(format!("sample at t = {t} refused: {e}")))?;
        self.state_fresh = false;
        self.applied_set = 0;
        Ok(())
    }

    fn update_outputs(&mut self, t: f64) {
        let sample = self.sample();
        self.pending = None;
        match &self.controller {
            Some(c) => match c.evaluate(t, &self.measured, &self.external, sample) {
                Ok(p) => {
                    self.out = *p.output();
                    self.pending = Some(p);
                }
                // Inputs the commit refuses: shown as they are, and
                // refused at fmi2DoStep.
                Err(_) => self.out = c.output(t, &self.measured, &self.external, sample),
            },
            None => self.out = self.initial_output(t, sample),
        }
    }
}

export_fmi2!(UaavController);

/// modelDescription.xml of this FMU.
pub fn model_description_xml() -> String {
    fmi2_export::model_description_xml::<UaavController>()
}

/// modelIdentifier of the plant the closed loop wires this controller to
/// (`fmus/uaav-plant`).
pub const PLANT: &str = uaav::interface::PLANT_MODEL;

/// The licence texts fmu-build packs into the FMU, relative to
/// `documentation/` (the files the `license` attribute names).
pub const LICENSE_FILES: [&str; 2] = uaav::interface::package::LICENSE_FILES;

/// The connections of the closed loop ([`uaav::interface::closed_loop_wiring`])
/// between [`PLANT`] and this controller, as the documentation lists them.
pub fn closed_loop_connections() -> Vec<Connection<'static>> {
    uaav::interface::closed_loop_wiring()
        .map(Connection::from)
        .collect()
}

/// documentation/index.html of this FMU: the controller, its licence and
/// platforms, its connections in the closed loop and every variable.
pub fn documentation_html() -> String {
    fmi2_export::documentation_page::<UaavController>(&Documentation {
        model_html: include_str!("documentation.html"),
        project_html: uaav::interface::package::PROJECT_HTML,
        license_files: &LICENSE_FILES,
        platforms_html: uaav::interface::package::PLATFORMS_HTML,
        connections: &closed_loop_connections(),
    })
}

// ---------------------------------------------------------------------------
// The declaration.

/// The measured-state inputs (docs/design.md §5: exactly the plant's output names).
const STATE_INPUTS: [&str; 12] = uaav::interface::STATE;

/// The external reference inputs (used when `reference.mode` = 1).
const REFERENCE_INPUTS: [&str; 12] = [
    "referenceInput.x",
    "referenceInput.y",
    "referenceInput.z",
    "referenceInput.theta",
    "referenceInput.dx",
    "referenceInput.dy",
    "referenceInput.dz",
    "referenceInput.dtheta",
    "referenceInput.ddx",
    "referenceInput.ddy",
    "referenceInput.ddz",
    "referenceInput.ddtheta",
];

/// The applied-τ inputs (the plant's `appliedTau.*`).
const APPLIED_INPUTS: [&str; 6] = uaav::interface::APPLIED_TAU;

/// `a` followed by `b` (for the dependency lists below).
const fn concat<const A: usize, const B: usize, const N: usize>(
    a: [&'static str; A],
    b: [&'static str; B],
) -> [&'static str; N] {
    assert!(A + B == N, "concat: wrong output length");
    let mut out = [""; N];
    let mut i = 0;
    while i < A {
        out[i] = a[i];
        i += 1;
    }
    while i < N {
        out[i] = b[i - A];
        i += 1;
    }
    out
}

/// e₁, V₂: the measured state against the reference.
const TRACKING_DEPS: [&str; 24] = concat(STATE_INPUTS, REFERENCE_INPUTS);
/// d̂: the measurement uses the state and the applied τ.
const ESTIMATE_DEPS: [&str; 18] = concat(STATE_INPUTS, APPLIED_INPUTS);
/// τ X, Y, Z, M (eq 21): tracking and the estimate.
const CONTROL_DEPS: [&str; 30] = concat(TRACKING_DEPS, APPLIED_INPUTS);

/// The declaration's constructors, with the model type fixed.
type Var = Variable<UaavController>;

// The arrays whose elements are variables: one accessor per array, so that
// a get or set of its elements in a row is one call
// (`fmi2_export::Value::real_element`).

/// τ (outputs tau.*).
fn tau(m: &UaavController) -> &[f64] {
    m.out.tau.as_slice()
}
/// d̂ (outputs disturbanceEstimate.*).
fn estimate(m: &UaavController) -> &[f64] {
    m.out.disturbance_estimate.as_slice()
}
/// x₁d (outputs reference.*).
fn reference(m: &UaavController) -> &[f64] {
    m.out.reference.as_slice()
}
/// e₁ (outputs error.*).
fn error(m: &UaavController) -> &[f64] {
    m.out.error.as_slice()
}
/// The measured state (inputs eta.*, nu.*).
fn measured(m: &UaavController) -> &[f64] {
    m.measured.as_slice()
}
/// Stores inputs eta.*, nu.* from element `first` on: the state is fresh.
fn set_measured(m: &mut UaavController, first: usize, values: &[f64]) {
    m.measured.as_mut_slice()[first..first + values.len()].copy_from_slice(values);
    m.state_fresh = true;
}
/// The external x₁d (inputs referenceInput.x … .theta).
fn external_x1d(m: &UaavController) -> &[f64] {
    m.external.x1d.as_slice()
}
/// Stores inputs referenceInput.x … .theta from element `first` on.
fn set_external_x1d(m: &mut UaavController, first: usize, values: &[f64]) {
    m.external.x1d.as_mut_slice()[first..first + values.len()].copy_from_slice(values);
}
/// The external ẋ₁d (inputs referenceInput.dx … .dtheta).
fn external_dx1d(m: &UaavController) -> &[f64] {
    m.external.dx1d.as_slice()
}
/// Stores inputs referenceInput.dx … .dtheta from element `first` on.
fn set_external_dx1d(m: &mut UaavController, first: usize, values: &[f64]) {
    m.external.dx1d.as_mut_slice()[first..first + values.len()].copy_from_slice(values);
}
/// The external ẍ₁d (inputs referenceInput.ddx … .ddtheta).
fn external_ddx1d(m: &UaavController) -> &[f64] {
    m.external.ddx1d.as_slice()
}
/// Stores inputs referenceInput.ddx … .ddtheta from element `first` on.
fn set_external_ddx1d(m: &mut UaavController, first: usize, values: &[f64]) {
    m.external.ddx1d.as_mut_slice()[first..first + values.len()].copy_from_slice(values);
}
/// The τ the plant held (inputs appliedTau.*).
fn applied(m: &UaavController) -> &[f64] {
    m.applied.as_slice()
}
/// Stores inputs appliedTau.* from element `first` on, each marked as set.
fn set_applied(m: &mut UaavController, first: usize, values: &[f64]) {
    m.applied.as_mut_slice()[first..first + values.len()].copy_from_slice(values);
    // One bit per element set: bits first..first + n (at most 6).
    m.applied_set |= (((1u16 << values.len()) - 1) << first) as u8;
}

/// Builds [`VARIABLES`]: the interface of docs/design.md §5, the controller's own
/// parameters (`$own`) and the nominal model's vehicle parameters
/// ([`uaav::vehicle_parameters!`], prefixed `nominal.`); and from the same
/// entries [`FIELD_NAMES`].
macro_rules! declare_variables {
    ([$($own:tt),* $(,)?], [$($shared:tt),* $(,)?]) => {
        /// The FMI name of every parameter declared from a list, by its
        /// field path in [`ControllerParams`] (what [`ParamError::field`]
        /// names): the nominal plant's under `nominal.`.
        static FIELD_NAMES: &[(&str, &str)] = &[
            $(uaav::parameter_field!("", "", $own),)*
            $(uaav::parameter_field!("nominal.", "nominal.", $shared),)*
        ];

        /// Every variable of UaavController, in value-reference order (vr = index + 1).
        pub static VARIABLES: &[Variable<UaavController>] = &[
            // --- control outputs (direct feedthrough) ---------------------
            Var::output("tau.X", "Control surge force, body x (eq 21, 28)", Value::real_element(tau, None, 0)).unit("N").initial(Calculated).depends_on(&CONTROL_DEPS),
            Var::output("tau.Y", "Control sway force, body y", Value::real_element(tau, None, 1)).unit("N").initial(Calculated).depends_on(&CONTROL_DEPS),
            Var::output("tau.Z", "Control heave force, body z", Value::real_element(tau, None, 2)).unit("N").initial(Calculated).depends_on(&CONTROL_DEPS),
            Var::output("tau.K", "Control roll moment (roll/yaw PD regulator)", Value::real_element(tau, None, 3)).unit("N.m").initial(Calculated).depends_on(&STATE_INPUTS),
            Var::output("tau.M", "Control pitch moment", Value::real_element(tau, None, 4)).unit("N.m").initial(Calculated).depends_on(&CONTROL_DEPS),
            Var::output("tau.N", "Control yaw moment (roll/yaw PD regulator)", Value::real_element(tau, None, 5)).unit("N.m").initial(Calculated).depends_on(&STATE_INPUTS),
            Var::output("disturbanceEstimate.X", "Observer estimate of the surge disturbance force", Value::real_element(estimate, None, 0)).unit("N").initial(Calculated).depends_on(&ESTIMATE_DEPS),
            Var::output("disturbanceEstimate.Y", "Observer estimate of the sway disturbance force", Value::real_element(estimate, None, 1)).unit("N").initial(Calculated).depends_on(&ESTIMATE_DEPS),
            Var::output("disturbanceEstimate.Z", "Observer estimate of the heave disturbance force", Value::real_element(estimate, None, 2)).unit("N").initial(Calculated).depends_on(&ESTIMATE_DEPS),
            Var::output("disturbanceEstimate.M", "Observer estimate of the pitch disturbance moment", Value::real_element(estimate, None, 3)).unit("N.m").initial(Calculated).depends_on(&ESTIMATE_DEPS),
            Var::output("reference.x", "Desired north position x_d", Value::real_element(reference, None, 0)).unit("m").initial(Calculated).depends_on(&REFERENCE_INPUTS),
            Var::output("reference.y", "Desired east position y_d", Value::real_element(reference, None, 1)).unit("m").initial(Calculated).depends_on(&REFERENCE_INPUTS),
            Var::output("reference.z", "Desired down position z_d = -h_d (NED)", Value::real_element(reference, None, 2)).unit("m").initial(Calculated).depends_on(&REFERENCE_INPUTS),
            Var::output("reference.theta", "Desired pitch angle theta_d", Value::real_element(reference, None, 3)).unit("rad").initial(Calculated).depends_on(&REFERENCE_INPUTS),
            Var::output("error.x", "Tracking error e1 = x - x_d (eq 15)", Value::real_element(error, None, 0)).unit("m").initial(Calculated).depends_on(&TRACKING_DEPS),
            Var::output("error.y", "Tracking error y - y_d", Value::real_element(error, None, 1)).unit("m").initial(Calculated).depends_on(&TRACKING_DEPS),
            Var::output("error.z", "Tracking error z - z_d (NED)", Value::real_element(error, None, 2)).unit("m").initial(Calculated).depends_on(&TRACKING_DEPS),
            Var::output("error.theta", "Tracking error theta - theta_d", Value::real_element(error, None, 3)).unit("rad").initial(Calculated).depends_on(&TRACKING_DEPS),
            Var::output("lyapunov", "V2 = (e1'e1 + e2'e2)/2 (eq 19)", Value::real(|m| m.out.lyapunov, None)).unit("1").initial(Calculated).depends_on(&TRACKING_DEPS),
            // --- measured state (docs/design.md §5) ----------------------------------
            Var::input("eta.x", "Measured north position (NED)", Value::real_element(measured, Some(set_measured), 0)).unit("m"),
            Var::input("eta.y", "Measured east position", Value::real_element(measured, Some(set_measured), 1)).unit("m"),
            Var::input("eta.z", "Measured down position (z > 0 under water)", Value::real_element(measured, Some(set_measured), 2)).unit("m"),
            Var::input("eta.phi", "Measured roll angle (eq 2)", Value::real_element(measured, Some(set_measured), 3)).unit("rad"),
            Var::input("eta.theta", "Measured pitch angle", Value::real_element(measured, Some(set_measured), 4)).unit("rad"),
            Var::input("eta.psi", "Measured yaw angle", Value::real_element(measured, Some(set_measured), 5)).unit("rad"),
            Var::input("nu.u", "Measured surge velocity", Value::real_element(measured, Some(set_measured), 6)).unit("m/s"),
            Var::input("nu.v", "Measured sway velocity", Value::real_element(measured, Some(set_measured), 7)).unit("m/s"),
            Var::input("nu.w", "Measured heave velocity", Value::real_element(measured, Some(set_measured), 8)).unit("m/s"),
            Var::input("nu.p", "Measured roll rate", Value::real_element(measured, Some(set_measured), 9)).unit("rad/s"),
            Var::input("nu.q", "Measured pitch rate", Value::real_element(measured, Some(set_measured), 10)).unit("rad/s"),
            Var::input("nu.r", "Measured yaw rate", Value::real_element(measured, Some(set_measured), 11)).unit("rad/s"),
            // --- external reference (reference.mode = 1) ------------------
            Var::input("referenceInput.x", "External x_d", Value::real_element(external_x1d, Some(set_external_x1d), 0)).unit("m"),
            Var::input("referenceInput.y", "External y_d", Value::real_element(external_x1d, Some(set_external_x1d), 1)).unit("m"),
            Var::input("referenceInput.z", "External z_d (NED)", Value::real_element(external_x1d, Some(set_external_x1d), 2)).unit("m"),
            Var::input("referenceInput.theta", "External theta_d", Value::real_element(external_x1d, Some(set_external_x1d), 3)).unit("rad"),
            Var::input("referenceInput.dx", "External dx_d/dt", Value::real_element(external_dx1d, Some(set_external_dx1d), 0)).unit("m/s"),
            Var::input("referenceInput.dy", "External dy_d/dt", Value::real_element(external_dx1d, Some(set_external_dx1d), 1)).unit("m/s"),
            Var::input("referenceInput.dz", "External dz_d/dt", Value::real_element(external_dx1d, Some(set_external_dx1d), 2)).unit("m/s"),
            Var::input("referenceInput.dtheta", "External dtheta_d/dt", Value::real_element(external_dx1d, Some(set_external_dx1d), 3)).unit("rad/s"),
            Var::input("referenceInput.ddx", "External d2x_d/dt2", Value::real_element(external_ddx1d, Some(set_external_ddx1d), 0)).unit("m/s2"),
            Var::input("referenceInput.ddy", "External d2y_d/dt2", Value::real_element(external_ddx1d, Some(set_external_ddx1d), 1)).unit("m/s2"),
            Var::input("referenceInput.ddz", "External d2z_d/dt2", Value::real_element(external_ddx1d, Some(set_external_ddx1d), 2)).unit("m/s2"),
            Var::input("referenceInput.ddtheta", "External d2theta_d/dt2", Value::real_element(external_ddx1d, Some(set_external_ddx1d), 3)).unit("rad/s2"),
            // --- the tau the plant held over the last step ----------------
            Var::input("appliedTau.X", "Surge force the plant held over the step that ended here (plant output appliedTau.X); unset: this controller's own last tau.X (Gauss-Seidel)", Value::real_element(applied, Some(set_applied), 0)).unit("N"),
            Var::input("appliedTau.Y", "Sway force the plant held over the last step", Value::real_element(applied, Some(set_applied), 1)).unit("N"),
            Var::input("appliedTau.Z", "Heave force the plant held over the last step", Value::real_element(applied, Some(set_applied), 2)).unit("N"),
            Var::input("appliedTau.K", "Roll moment the plant held over the last step (not used by the observer)", Value::real_element(applied, Some(set_applied), 3)).unit("N.m"),
            Var::input("appliedTau.M", "Pitch moment the plant held over the last step", Value::real_element(applied, Some(set_applied), 4)).unit("N.m"),
            Var::input("appliedTau.N", "Yaw moment the plant held over the last step (not used by the observer)", Value::real_element(applied, Some(set_applied), 5)).unit("N.m"),
            // --- enumerations (the layer has checked a code against min/max
            // before the setter sees it) ------------------------------------
            Var::parameter("observer.order", "Disturbance observer: 0 off, 1 the paper's first-order NDO (eq 23-27), 2 second-order (d, d-dot) observer", Value::integer(|m| m.params.observer.order.code(), Some(|m, v| if let Some(c) = ObserverOrder::from_code(v) { m.params.observer.order = c; }))).integer_bounds(Some(0), Some(2)),
            Var::parameter("observer.level", "What the observer filters: 0 the disturbance acceleration (paper), 1 the generalized force (exact lag while the mass matrix changes)", Value::integer(|m| m.params.observer.level.code(), Some(|m, v| if let Some(c) = EstimateLevel::from_code(v) { m.params.observer.level = c; }))).integer_bounds(Some(0), Some(1)),
            Var::parameter("controller.alphaDotMode", "alpha1-dot: 0 analytic (eq 21), 1 second-order command filter with compensated tracking error (eq 28)", Value::integer(|m| m.params.alpha_dot.code(), Some(|m, v| if let Some(c) = AlphaDotMode::from_code(v) { m.params.alpha_dot = c; }))).integer_bounds(Some(0), Some(1)),
            Var::parameter("reference.mode", "Reference: 0 built-in eq 31, 1 the referenceInput.* inputs", Value::integer(|m| m.params.reference.mode.code(), Some(|m, v| if let Some(c) = ReferenceMode::from_code(v) { m.params.reference.mode = c; }))).integer_bounds(Some(0), Some(1)),
            $(uaav::parameter_variable!(UaavController, [params], "", $own),)*
            $(uaav::parameter_variable!(UaavController, [params.nominal], "nominal.", $shared),)*
        ];
    };
}

uaav::vehicle_parameters!(declare_variables!([
    (real, "controller.k1", Fixed, "1/s", Some(0.0), None, "Backstepping gain k1 of alpha1 = f1^-1(-k1 e1 + x1d-dot) (eq 17)", [gains.k1]),
    (real, "controller.k2", Fixed, "1/s", Some(0.5), None, "Backstepping gain k2 of the control law (eq 21); > 0.5 so that min(2k1, 2k2 - 1) > 0 (eq 29)", [gains.k2]),
    (real, "observer.c", Fixed, "1/s", Some(0.0), None, "Observer bandwidth c (eq 25; the paper's c = 50)", [observer.c]),
    (real, "filter.omega", Fixed, "rad/s", Some(0.0), None, "Natural frequency of the second-order command filter (eq 28)", [filter.omega]),
    (real, "filter.zeta", Fixed, "1", Some(0.0), None, "Damping ratio of the command filter", [filter.zeta]),
    (real, "rollYaw.kpPhi", Fixed, "N.m/rad", Some(0.0), None, "Roll PD regulator, proportional gain (extension: the 4-DOF design assumes phi = 0)", [roll_yaw.kp_phi]),
    (real, "rollYaw.kdPhi", Fixed, "N.m.s/rad", Some(0.0), None, "Roll PD regulator, derivative gain", [roll_yaw.kd_phi]),
    (real, "rollYaw.kpPsi", Fixed, "N.m/rad", Some(0.0), None, "Yaw PD regulator, proportional gain (the 4-DOF design assumes psi = 0)", [roll_yaw.kp_psi]),
    (real, "rollYaw.kdPsi", Fixed, "N.m.s/rad", Some(0.0), None, "Yaw PD regulator, derivative gain", [roll_yaw.kd_psi]),
    (switch, "limits.enabled", Fixed, "Clamp each tau channel to +-limits.*", [limits.enabled]),
    (real, "limits.X", Fixed, "N", Some(0.0), None, "Limit on |tau.X| when limits are enabled", [limits.max[0]]),
    (real, "limits.Y", Fixed, "N", Some(0.0), None, "Limit on |tau.Y|", [limits.max[1]]),
    (real, "limits.Z", Fixed, "N", Some(0.0), None, "Limit on |tau.Z|", [limits.max[2]]),
    (real, "limits.K", Fixed, "N.m", Some(0.0), None, "Limit on |tau.K|", [limits.max[3]]),
    (real, "limits.M", Fixed, "N.m", Some(0.0), None, "Limit on |tau.M|", [limits.max[4]]),
    (real, "limits.N", Fixed, "N.m", Some(0.0), None, "Limit on |tau.N|", [limits.max[5]]),
    (real, "reference.thetaD", Fixed, "rad", None, None, "Desired pitch angle of the built-in reference (the paper's theta_d0)", [reference.theta_d]),
]));

static INFO: ModelInfo<UaavController> = ModelInfo {
    model_identifier: MODEL_IDENTIFIER,
    model_name: "UaavController",
    description:
        "Backstepping trajectory-tracking controller with nonlinear disturbance observer for an \
                  unmanned aerial-aquatic vehicle (Cao et al., J. Mar. Sci. Eng. 2024, 12(1), 60, \
                  doi:10.3390/jmse12010060)",
    version: env!("CARGO_PKG_VERSION"),
    author: "the uaav-fmu developers",
    copyright: "Copyright 2026 the uaav-fmu developers",
    license: concat!(
        env!("CARGO_PKG_LICENSE"),
        "; texts: documentation/licenses/LICENSE-MIT, documentation/licenses/LICENSE-APACHE"
    ),
    default_experiment: DefaultExperiment {
        start_time: 0.0,
        stop_time: 2.5,
        tolerance: None,
        step_size: 1e-3,
    },
    units: uaav::unit_definitions!(),
    log_categories: &[(
        LOG_EXCHANGE,
        "What the observer assumes about the master's exchange: logged once when appliedTau.* \
         is not set and the controller's own last tau is taken as the one the plant held",
    )],
    variables: VARIABLES,
};

#[cfg(test)]
mod tests {
    use super::*;
    use fmi2_export_testing::parameters::{
        check_each_invalid_parameter_is_named, check_field_table, refused,
    };

    /// The enumeration parameters, declared outside the lists: their
    /// setters store valid codes only, so validation never refuses them.
    const ENUMERATIONS: [&str; 4] = [
        "observer.order",
        "observer.level",
        "controller.alphaDotMode",
        "reference.mode",
    ];

    #[test]
    fn every_parameter_but_the_enumerations_has_one_row_of_the_field_table() {
        check_field_table::<UaavController>(FIELD_NAMES, &ENUMERATIONS);
        // The paths are spelt as ParamError spells them, indices and the
        // nominal plant's prefix included.
        assert!(FIELD_NAMES.contains(&("limits.max[4]", "limits.M")));
        assert!(FIELD_NAMES.contains(&(
            "nominal.vehicle.linear_damping_air[5]",
            "nominal.vehicle.linearDampingAir.r"
        )));
    }

    /// Each Real or Integer parameter made invalid on its own (bypassing
    /// the layer's range check) is refused naming that very variable: the
    /// field path validation reports for it has its row in the table.
    #[test]
    fn a_parameter_made_invalid_is_refused_under_its_own_name() {
        let checked = check_each_invalid_parameter_is_named::<UaavController>(FIELD_NAMES);
        assert!(checked >= 40, "only {checked} parameters checked");
    }

    /// The checks that are not about a single value name the field they
    /// are stated on.
    #[test]
    fn checks_of_several_values_name_a_declared_variable() {
        type Mutation = fn(&mut ControllerParams);
        let cases: [(&str, Mutation); 3] = [
            // K̃ = min(2k1, 2k2 - 1) of eq 29 not positive.
            ("controller.k2", |p| p.gains.k2 = 0.4),
            // An enabled limit of zero.
            ("limits.M", |p| {
                p.limits.enabled = true;
                p.limits.max[4] = 0.0;
            }),
            // The nominal plant's M_RB of eq 4 not positive definite.
            ("nominal.vehicle.Ix", |p| p.nominal.vehicle.i_xy = 10.0),
        ];
        for (name, f) in cases {
            let mut m = UaavController::default();
            f(&mut m.params);
            assert_eq!(refused(&m), name);
        }
    }
}
