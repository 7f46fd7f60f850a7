//! `UaavController`: the backstepping trajectory-tracking controller with its
//! disturbance observer ([`uaav::control`]) as an FMI 2.0 Co-Simulation FMU
//! (SPEC sections 4 and 5).
//!
//! Sampling: τ depends algebraically on the measured state (direct
//! feedthrough). Whenever the master sets inputs, the next `fmi2GetReal`
//! returns [`Controller::output`] for them; `fmi2DoStep(t, h)` commits the
//! sample at t (the observer and the command filter advance only there), and
//! until new inputs arrive the outputs stay those of the committed sample, so
//! a Jacobi master reads the τ that was computed for the previous inputs.

use fmi2_export::{
    export_fmi2, Causality, DefaultExperiment, Initial, Log, Model, ModelError, ModelInfo, Value,
    Variability, Variable,
};
use serde::{Deserialize, Serialize};
use uaav::control::{
    AlphaDotMode, ControlOutput, Controller, ControllerParams, EstimateLevel, ObserverOrder,
    ReferenceMode, ReferenceSample,
};
use uaav::physics::params::ParamError;
use uaav::physics::plant::State;

/// modelIdentifier: the name of the shared library inside the FMU.
pub const MODEL_IDENTIFIER: &str = "UaavController";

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
    /// Inputs were set since the last committed sample.
    fresh: bool,
    /// The outputs at the current communication point.
    out: ControlOutput,
}

impl Default for UaavController {
    /// The paper's controller; the measured-state inputs start at the
    /// default scenario's initial state (SPEC 6), so a master that does not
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
            fresh: true,
            out: ControlOutput::default(),
        }
    }
}

/// A parameter error as a model error naming the FMI variable: the nominal
/// model's fields are declared with the prefix `nominal.`.
fn model_error(e: ParamError) -> ModelError {
    let name = VARIABLES
        .iter()
        .map(|v| v.name)
        .find(|n| *n == e.field || n.strip_prefix("nominal.") == Some(e.field))
        .unwrap_or(e.field);
    ModelError::variable(name, e.message)
}

impl Model for UaavController {
    fn info() -> &'static ModelInfo<Self> {
        &INFO
    }

    fn validate(&self) -> Result<(), ModelError> {
        self.params.validate().map_err(model_error)
    }

    fn initialize(&mut self, start_time: f64, log: &dyn Log) -> Result<(), ModelError> {
        let c = Controller::new(self.params.clone()).map_err(model_error)?;
        self.out = c.output(start_time, &self.measured, &self.external);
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
        self.fresh = true;
        Ok(())
    }

    fn do_step(&mut self, t: f64, _h: f64, _log: &dyn Log) -> Result<(), ModelError> {
        let c = self
            .controller
            .as_mut()
            .ok_or_else(|| ModelError::new("fmi2DoStep before initialization"))?;
        // The sample at t (the inputs the master set at this communication
        // point) is accepted: its τ is what the plant holds over the step.
        self.out = c
            .commit(t, &self.measured, &self.external)
            .map_err(|e| ModelError::new(format!("sample at t = {t} refused: {e}")))?;
        self.fresh = false;
        Ok(())
    }

    fn update_outputs(&mut self, t: f64) {
        match &self.controller {
            Some(c) if self.fresh || c.committed().is_none() => {
                self.out = c.output(t, &self.measured, &self.external);
            }
            Some(_) => {} // stale inputs: keep the committed sample's outputs
            None => {
                // InitializationMode: the outputs of the start values.
                if let Ok(c) = Controller::new(self.params.clone()) {
                    self.out = c.output(t, &self.measured, &self.external);
                }
            }
        }
    }
}

export_fmi2!(UaavController);

/// modelDescription.xml of this FMU.
pub fn model_description_xml() -> String {
    fmi2_export::model_description_xml::<UaavController>()
}

/// documentation/index.html of this FMU.
pub fn documentation_html() -> String {
    fmi2_export::documentation_html::<UaavController>(include_str!("documentation.html"))
}

// ---------------------------------------------------------------------------
// The declaration.

/// The measured-state inputs (SPEC 5: exactly the plant's output names).
const STATE_INPUTS: &[&str] = &uaav::interface::STATE;

/// Every input: the state and the external reference.
const ALL_INPUTS: &[&str] = &[
    "eta.x",
    "eta.y",
    "eta.z",
    "eta.phi",
    "eta.theta",
    "eta.psi",
    "nu.u",
    "nu.v",
    "nu.w",
    "nu.p",
    "nu.q",
    "nu.r",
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

/// A Real input; setting it marks the inputs fresh.
macro_rules! input {
    ($name:literal, $unit:literal, $desc:literal, |$m:ident| $place:expr) => {
        Variable {
            name: $name,
            description: $desc,
            causality: Causality::Input,
            variability: Variability::Continuous,
            initial: None,
            value: Value::Real {
                unit: Some($unit),
                display_unit: None,
                min: None,
                max: None,
                get: |$m: &UaavController| $place,
                set: Some(|$m: &mut UaavController, v: f64| {
                    $place = v;
                    $m.fresh = true;
                }),
            },
            depends_on: &[],
        }
    };
}

/// A Real output of the current sample.
macro_rules! output {
    ($name:literal, $unit:literal, $deps:expr, $desc:literal, |$m:ident| $value:expr) => {
        Variable {
            name: $name,
            description: $desc,
            causality: Causality::Output,
            variability: Variability::Continuous,
            initial: Some(Initial::Calculated),
            value: Value::Real {
                unit: Some($unit),
                display_unit: None,
                min: None,
                max: None,
                get: |$m: &UaavController| $value,
                set: None,
            },
            depends_on: $deps,
        }
    };
}

/// An Integer parameter holding an enumeration code.
macro_rules! code {
    ($name:literal, $max:expr, $desc:literal, $ty:ident, |$m:ident| $place:expr) => {
        Variable {
            name: $name,
            description: $desc,
            causality: Causality::Parameter,
            variability: Variability::Fixed,
            initial: None,
            value: Value::Integer {
                min: Some(0),
                max: Some($max),
                get: |$m: &UaavController| $place.code(),
                set: Some(|$m: &mut UaavController, v: i32| {
                    // The layer has checked v against min/max already.
                    if let Some(c) = $ty::from_code(v) {
                        $place = c;
                    }
                }),
            },
            depends_on: &[],
        }
    };
}

/// Builds [`VARIABLES`]: the interface of SPEC 5, the controller's own
/// parameters (`$own`) and the nominal model's vehicle parameters
/// ([`uaav::vehicle_parameters!`], prefixed `nominal.`).
macro_rules! declare_variables {
    ([$($own:tt),* $(,)?], [$($shared:tt),* $(,)?]) => {
        /// Every variable of UaavController, in value-reference order (vr = index + 1).
        pub static VARIABLES: &[Variable<UaavController>] = &[
            // --- control outputs (direct feedthrough) ---------------------
            output!("tau.X", "N", ALL_INPUTS, "Control surge force, body x (eq 21, 28)", |m| m.out.tau[0]),
            output!("tau.Y", "N", ALL_INPUTS, "Control sway force, body y", |m| m.out.tau[1]),
            output!("tau.Z", "N", ALL_INPUTS, "Control heave force, body z", |m| m.out.tau[2]),
            output!("tau.K", "N.m", STATE_INPUTS, "Control roll moment (roll/yaw PD regulator)", |m| m.out.tau[3]),
            output!("tau.M", "N.m", ALL_INPUTS, "Control pitch moment", |m| m.out.tau[4]),
            output!("tau.N", "N.m", STATE_INPUTS, "Control yaw moment (roll/yaw PD regulator)", |m| m.out.tau[5]),
            output!("disturbanceEstimate.X", "N", ALL_INPUTS, "Observer estimate of the surge disturbance force", |m| m.out.disturbance_estimate[0]),
            output!("disturbanceEstimate.Y", "N", ALL_INPUTS, "Observer estimate of the sway disturbance force", |m| m.out.disturbance_estimate[1]),
            output!("disturbanceEstimate.Z", "N", ALL_INPUTS, "Observer estimate of the heave disturbance force", |m| m.out.disturbance_estimate[2]),
            output!("disturbanceEstimate.M", "N.m", ALL_INPUTS, "Observer estimate of the pitch disturbance moment", |m| m.out.disturbance_estimate[3]),
            output!("reference.x", "m", ALL_INPUTS, "Desired north position x_d", |m| m.out.reference[0]),
            output!("reference.y", "m", ALL_INPUTS, "Desired east position y_d", |m| m.out.reference[1]),
            output!("reference.z", "m", ALL_INPUTS, "Desired down position z_d = -h_d (NED)", |m| m.out.reference[2]),
            output!("reference.theta", "rad", ALL_INPUTS, "Desired pitch angle theta_d", |m| m.out.reference[3]),
            output!("error.x", "m", ALL_INPUTS, "Tracking error e1 = x - x_d (eq 15)", |m| m.out.error[0]),
            output!("error.y", "m", ALL_INPUTS, "Tracking error y - y_d", |m| m.out.error[1]),
            output!("error.z", "m", ALL_INPUTS, "Tracking error z - z_d (NED)", |m| m.out.error[2]),
            output!("error.theta", "rad", ALL_INPUTS, "Tracking error theta - theta_d", |m| m.out.error[3]),
            output!("lyapunov", "1", ALL_INPUTS, "V2 = (e1'e1 + e2'e2)/2 (eq 19)", |m| m.out.lyapunov),
            // --- measured state (SPEC 5) ----------------------------------
            input!("eta.x", "m", "Measured north position (NED)", |m| m.measured[0]),
            input!("eta.y", "m", "Measured east position", |m| m.measured[1]),
            input!("eta.z", "m", "Measured down position (z > 0 under water)", |m| m.measured[2]),
            input!("eta.phi", "rad", "Measured roll angle (eq 2)", |m| m.measured[3]),
            input!("eta.theta", "rad", "Measured pitch angle", |m| m.measured[4]),
            input!("eta.psi", "rad", "Measured yaw angle", |m| m.measured[5]),
            input!("nu.u", "m/s", "Measured surge velocity", |m| m.measured[6]),
            input!("nu.v", "m/s", "Measured sway velocity", |m| m.measured[7]),
            input!("nu.w", "m/s", "Measured heave velocity", |m| m.measured[8]),
            input!("nu.p", "rad/s", "Measured roll rate", |m| m.measured[9]),
            input!("nu.q", "rad/s", "Measured pitch rate", |m| m.measured[10]),
            input!("nu.r", "rad/s", "Measured yaw rate", |m| m.measured[11]),
            // --- external reference (reference.mode = 1) ------------------
            input!("referenceInput.x", "m", "External x_d", |m| m.external.x1d[0]),
            input!("referenceInput.y", "m", "External y_d", |m| m.external.x1d[1]),
            input!("referenceInput.z", "m", "External z_d (NED)", |m| m.external.x1d[2]),
            input!("referenceInput.theta", "rad", "External theta_d", |m| m.external.x1d[3]),
            input!("referenceInput.dx", "m/s", "External dx_d/dt", |m| m.external.dx1d[0]),
            input!("referenceInput.dy", "m/s", "External dy_d/dt", |m| m.external.dx1d[1]),
            input!("referenceInput.dz", "m/s", "External dz_d/dt", |m| m.external.dx1d[2]),
            input!("referenceInput.dtheta", "rad/s", "External dtheta_d/dt", |m| m.external.dx1d[3]),
            input!("referenceInput.ddx", "m/s2", "External d2x_d/dt2", |m| m.external.ddx1d[0]),
            input!("referenceInput.ddy", "m/s2", "External d2y_d/dt2", |m| m.external.ddx1d[1]),
            input!("referenceInput.ddz", "m/s2", "External d2z_d/dt2", |m| m.external.ddx1d[2]),
            input!("referenceInput.ddtheta", "rad/s2", "External d2theta_d/dt2", |m| m.external.ddx1d[3]),
            // --- enumerations ---------------------------------------------
            code!("observer.order", 2, "Disturbance observer: 0 off, 1 the paper's first-order NDO (eq 23-27), 2 second-order (d, d-dot) observer", ObserverOrder, |m| m.params.observer.order),
            code!("observer.level", 1, "What the observer filters: 0 the disturbance acceleration (paper), 1 the generalized force (exact lag while the mass matrix changes)", EstimateLevel, |m| m.params.observer.level),
            code!("controller.alphaDotMode", 1, "alpha1-dot: 0 analytic (eq 21), 1 second-order command filter with compensated tracking error (eq 28)", AlphaDotMode, |m| m.params.alpha_dot),
            code!("reference.mode", 1, "Reference: 0 built-in eq 31, 1 the referenceInput.* inputs", ReferenceMode, |m| m.params.reference.mode),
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
                  unmanned aerial-aquatic vehicle (Cao et al., J. Mar. Sci. Eng. 2024, 12(1), 60)",
    version: env!("CARGO_PKG_VERSION"),
    author: "uaav-fmu",
    default_experiment: DefaultExperiment {
        start_time: 0.0,
        stop_time: 2.5,
        tolerance: None,
        step_size: 1e-3,
    },
    units: uaav::unit_definitions!(),
    log_categories: &[],
    variables: VARIABLES,
};
