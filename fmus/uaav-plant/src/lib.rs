//! `UaavPlant`: the 6-DOF aerial-aquatic vehicle of [`uaav::physics`] as an
//! FMI 2.0 Co-Simulation FMU (docs/design.md §3 and §5).
//!
//! This file is the FMU's only model-specific code: one declaration of the
//! variables ([`VARIABLES`]), which drives the value references, the
//! getters/setters, modelDescription.xml and documentation/index.html, and
//! the [`Model`] implementation that steps [`Plant`].

use fmi2_export::Initial::{Calculated, Exact};
use fmi2_export::{
    export_fmi2, Connection, DefaultExperiment, Documentation, Log, Model, ModelError, ModelInfo,
    Value, Variable,
};
use nalgebra::Vector6;
use serde::{Deserialize, Serialize};
use uaav::physics::integrator::PhysicsError;
use uaav::physics::params::{ParamError, PlantParams};
use uaav::physics::plant::{Diagnosis, Phase, Plant, State};

/// modelIdentifier: the name of the shared library inside the FMU.
pub const MODEL_IDENTIFIER: &str = uaav::interface::PLANT_MODEL;

/// The FMU's whole value: parameters, state, held inputs and the outputs.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct UaavPlant {
    /// Parameters as set by the master (start values: the default scenario).
    params: PlantParams,
    /// The model built from `params` at fmi2ExitInitializationMode: derived
    /// data (geometry, wave), not serialized; rebuilt from `params` after
    /// fmi2DeSerializeFMUstate when `initialized`.
    #[serde(skip)]
    plant: Option<Plant>,
    /// fmi2ExitInitializationMode has built `plant`.
    initialized: bool,
    /// x = [η; ν] at the current communication point.
    x: State,
    /// τ, the input, held over a step.
    tau: Vector6<f64>,
    /// The τ held over the step that ended at the current communication
    /// point (output `appliedTau.*`; zero before the first step).
    applied: Vector6<f64>,
    /// Outputs that are not part of x, at the current communication point.
    immersion: f64,
    phase: i32,
    disturbance: Vector6<f64>,
    wave_elevation: f64,
}

impl Default for UaavPlant {
    fn default() -> Self {
        let params = PlantParams::default();
        let mut x = State::zeros();
        x.fixed_rows_mut::<6>(0).copy_from(&params.initial.eta);
        x.fixed_rows_mut::<6>(6).copy_from(&params.initial.nu);
        Self {
            params,
            plant: None,
            initialized: false,
            x,
            tau: Vector6::zeros(),
            applied: Vector6::zeros(),
            immersion: f64::NAN,
            phase: 0,
            disturbance: Vector6::zeros(),
            wave_elevation: 0.0,
        }
    }
}

impl UaavPlant {
    /// Sets the outputs beyond x from an evaluation of `plant` at (t, x).
    fn diagnose(&mut self, plant: &Plant, t: f64) {
        let e = plant.evaluate(t, &self.x, &self.tau);
        self.set_diagnosis(&Diagnosis::from(&e));
    }

    /// Sets the outputs beyond x from the diagnosis `d` of the state.
    fn set_diagnosis(&mut self, d: &Diagnosis) {
        self.immersion = d.immersion;
        self.phase = d.phase as i32;
        self.disturbance = d.disturbance;
        self.wave_elevation = d.wave_elevation;
    }
}

/// A parameter error as a model error naming the FMI variable of the
/// field at fault ([`FIELD_NAMES`]). A field without a row (none that
/// [`PlantParams::validate`] reports: the tests check it) is still an
/// error, named by its field path.
fn model_error(e: ParamError) -> ModelError {
    match uaav::interface::declaration::fmi_name(FIELD_NAMES, &e.field) {
        Some(name) => ModelError::variable(name, e.message),
        None => ModelError::new(e.to_string()),
    }
}

impl Model for UaavPlant {
    fn info() -> &'static ModelInfo<Self> {
        &INFO
    }

    fn validate(&self) -> Result<(), ModelError> {
        self.params.validate().map_err(model_error)
    }

    fn initialize(&mut self, start_time: f64, log: &dyn Log) -> Result<(), ModelError> {
        let plant = Plant::new(self.params.clone()).map_err(model_error)?;
        self.x = plant.initial_state();
        self.diagnose(&plant, start_time);
        if log.enabled("logEvents") {
            log.log(
                "logEvents",
                &format!(
                    "initialized at t = {start_time}: immersion {:.4}, phase {}",
                    self.immersion, self.phase
                ),
            );
        }
        self.plant = Some(plant);
        self.initialized = true;
        Ok(())
    }

    fn do_step(&mut self, t: f64, h: f64, log: &dyn Log) -> Result<(), ModelError> {
        // The plant is borrowed, not moved out and back (it is about 1 KB).
        let plant = self
            .plant
            .as_ref()
            .ok_or_else(|| ModelError::new("fmi2DoStep before initialization"))?;
        let before = self.phase;
        // The outputs at t + h come with the step (its last right-hand
        // side is evaluated there).
        let result = plant.integrate_diagnosed(t, h, &mut self.x, &self.tau);
        let diagnosis = match result {
            Ok((_, d)) => Some(d),
            // The work limit: x stands at `reached`; the outputs follow it.
            Err(PhysicsError::StepLimit { t: reached }) if reached > t => Some(Diagnosis::from(
                &plant.evaluate(reached, &self.x, &self.tau),
            )),
            Err(_) => None,
        };
        if let Some(d) = diagnosis {
            self.applied = self.tau;
            self.set_diagnosis(&d);
        }
        match result {
            Err(PhysicsError::StepLimit { t: reached }) if reached > t => {
                let limit = self.plant.as_ref().map_or(0, Plant::max_internal_steps);
                return Err(ModelError::stopped(
                    reached,
                    format!(
                        "the step reached its work limit ({limit} internal steps at this \
                         resolution); take shorter communication steps"
                    ),
                ));
            }
            Err(e) => {
                return Err(ModelError::new(format!(
                    "integration from t = {t} over h = {h} failed: {e}"
                )))
            }
            Ok(_) => {}
        }
        if self.phase != before && log.enabled("logEvents") {
            log.log(
                "logEvents",
                &format!("t = {}: phase {before} -> {}", t + h, self.phase),
            );
        }
        Ok(())
    }

    /// The state, the held τ and every output beyond x are finite.
    fn check(&self) -> Result<(), ModelError> {
        let finite = |v: &[f64]| v.iter().all(|x| x.is_finite());
        if !finite(self.x.as_slice()) {
            return Err(ModelError::new("the state [eta; nu] is not finite"));
        }
        if !(finite(self.disturbance.as_slice())
            && self.immersion.is_finite()
            && self.wave_elevation.is_finite())
        {
            return Err(ModelError::new(
                "the disturbance, immersion or wave elevation is not finite",
            ));
        }
        Ok(())
    }

    /// Rebuilds the plant (geometry, wave) from the decoded parameters.
    fn after_deserialize(&mut self) -> Result<(), ModelError> {
        self.plant = if self.initialized {
            Some(Plant::new(self.params.clone()).map_err(model_error)?)
        } else {
            None
        };
        Ok(())
    }

    fn update_outputs(&mut self, t: f64) {
        // Before initialization the outputs follow the initial-condition
        // parameters (a master may read them in InitializationMode).
        if self.plant.is_none() {
            self.x
                .fixed_rows_mut::<6>(0)
                .copy_from(&self.params.initial.eta);
            self.x
                .fixed_rows_mut::<6>(6)
                .copy_from(&self.params.initial.nu);
            if let Ok(plant) = Plant::new(self.params.clone()) {
                self.diagnose(&plant, t);
            }
        }
    }

    fn parameters_changed(&mut self, t: f64) {
        // Tunable parameters (synthetic load, wind) changed at the
        // communication point t: rebuild the model from the new values and
        // re-evaluate the outputs beyond x (disturbance.*) at t.
        let Some(mut plant) = self.plant.take() else {
            return;
        };
        if plant.params() != &self.params {
            if let Ok(p) = Plant::new(self.params.clone()) {
                plant = p;
            }
        }
        self.diagnose(&plant, t);
        self.plant = Some(plant);
    }
}

export_fmi2!(UaavPlant);

/// modelDescription.xml of this FMU.
pub fn model_description_xml() -> String {
    fmi2_export::model_description_xml::<UaavPlant>()
}

/// modelIdentifier of the controller the closed loop wires this plant to
/// (`fmus/uaav-controller`).
pub const CONTROLLER: &str = uaav::interface::CONTROLLER_MODEL;

/// The licence texts fmu-build packs into the FMU, relative to
/// `documentation/` (the files the `license` attribute names).
pub const LICENSE_FILES: [&str; 2] = uaav::interface::package::LICENSE_FILES;

/// The connections of the closed loop ([`uaav::interface::closed_loop_wiring`])
/// between this plant and [`CONTROLLER`], as the documentation lists them.
pub fn closed_loop_connections() -> Vec<Connection<'static>> {
    uaav::interface::closed_loop_wiring()
        .map(Connection::from)
        .collect()
}

/// documentation/index.html of this FMU: the model, its licence and
/// platforms, its connections in the closed loop and every variable.
pub fn documentation_html() -> String {
    fmi2_export::documentation_page::<UaavPlant>(&Documentation {
        model_html: include_str!("documentation.html"),
        project_html: uaav::interface::package::PROJECT_HTML,
        license_files: &LICENSE_FILES,
        platforms_html: uaav::interface::package::PLATFORMS_HTML,
        connections: &closed_loop_connections(),
    })
}

// ---------------------------------------------------------------------------
// The declaration.

/// The declaration's constructors, with the model type fixed.
type Var = Variable<UaavPlant>;

// The arrays whose elements are variables: one accessor per array, so that
// a get or set of its elements in a row is one call
// (`fmi2_export::Value::real_element`).

/// The state x = [η; ν] (outputs eta.*, nu.*).
fn state(m: &UaavPlant) -> &[f64] {
    m.x.as_slice()
}
/// The applied disturbance (outputs disturbance.*).
fn disturbance(m: &UaavPlant) -> &[f64] {
    m.disturbance.as_slice()
}
/// The τ held over the last step (outputs appliedTau.*).
fn applied(m: &UaavPlant) -> &[f64] {
    m.applied.as_slice()
}
/// The control input τ (inputs tau.*).
fn tau(m: &UaavPlant) -> &[f64] {
    m.tau.as_slice()
}
/// Stores inputs tau.* from element `first` on.
fn set_tau(m: &mut UaavPlant, first: usize, values: &[f64]) {
    m.tau.as_mut_slice()[first..first + values.len()].copy_from_slice(values);
}

/// Builds [`VARIABLES`]: the interface of docs/design.md §5, then the shared vehicle
/// parameters ([`uaav::vehicle_parameters!`]) and the plant's own (`$own`);
/// and from the same entries [`FIELD_NAMES`].
macro_rules! declare_variables {
    ([$($own:tt),* $(,)?], [$($shared:tt),* $(,)?]) => {
        /// The FMI name of every parameter declared from a list, by its
        /// field path in [`PlantParams`] (what [`ParamError::field`] names).
        static FIELD_NAMES: &[(&str, &str)] = &[
            $(uaav::parameter_field!("", "", $shared),)*
            $(uaav::parameter_field!("", "", $own),)*
        ];

        /// Every variable of UaavPlant, in value-reference order (vr = index + 1).
        pub static VARIABLES: &[Variable<UaavPlant>] = &[
        // --- interface of docs/design.md §5: outputs -------------------------------------
        Var::output("eta.x", "North position of the body origin (NED)", Value::real_element(state, None, 0)).unit("m").initial(Calculated),
        Var::output("eta.y", "East position of the body origin (NED)", Value::real_element(state, None, 1)).unit("m").initial(Calculated),
        Var::output("eta.z", "Down position of the body origin (NED, z > 0 is under water)", Value::real_element(state, None, 2)).unit("m").initial(Calculated),
        Var::output("eta.phi", "Roll angle (rotation order of eq 2: R = Rz(psi) Rx(phi) Ry(theta))", Value::real_element(state, None, 3)).unit("rad").initial(Calculated),
        Var::output("eta.theta", "Pitch angle, positive nose up (eq 2)", Value::real_element(state, None, 4)).unit("rad").initial(Calculated),
        Var::output("eta.psi", "Yaw angle (eq 2)", Value::real_element(state, None, 5)).unit("rad").initial(Calculated),
        Var::output("nu.u", "Surge velocity, body x", Value::real_element(state, None, 6)).unit("m/s").initial(Calculated),
        Var::output("nu.v", "Sway velocity, body y", Value::real_element(state, None, 7)).unit("m/s").initial(Calculated),
        Var::output("nu.w", "Heave velocity, body z", Value::real_element(state, None, 8)).unit("m/s").initial(Calculated),
        Var::output("nu.p", "Roll rate", Value::real_element(state, None, 9)).unit("rad/s").initial(Calculated),
        Var::output("nu.q", "Pitch rate", Value::real_element(state, None, 10)).unit("rad/s").initial(Calculated),
        Var::output("nu.r", "Yaw rate", Value::real_element(state, None, 11)).unit("rad/s").initial(Calculated),
        Var::output("height", "Height of the body origin above the calm surface, -eta.z (the paper's z)", Value::real(|m| -m.x[2], None)).unit("m").initial(Calculated),
        Var::output("immersion", "Immersion ratio lambda: submerged volume / total volume (hull and wings)", Value::real(|m| m.immersion, None)).unit("1").initial(Calculated),
        Var::output("phase", "Medium phase (paper 5.1): 1 fully submerged, 2 crossing the surface, 3 fully in air", Value::integer(|m| m.phase, None))
            .integer_bounds(Some(Phase::Submerged as i32), Some(Phase::Air as i32)).initial(Calculated),
        Var::output("disturbance.X", "Applied disturbance, surge force: synthetic (eq 30) + wind (eq 6) + wave load (Froude-Krylov, eq 10, over the wetted surface closed at the waterline)", Value::real_element(disturbance, None, 0)).unit("N").initial(Calculated),
        Var::output("disturbance.Y", "Applied disturbance, sway force", Value::real_element(disturbance, None, 1)).unit("N").initial(Calculated),
        Var::output("disturbance.Z", "Applied disturbance, heave force", Value::real_element(disturbance, None, 2)).unit("N").initial(Calculated),
        Var::output("disturbance.K", "Applied disturbance, roll moment about the body origin", Value::real_element(disturbance, None, 3)).unit("N.m").initial(Calculated),
        Var::output("disturbance.M", "Applied disturbance, pitch moment about the body origin (eq 11 for waves)", Value::real_element(disturbance, None, 4)).unit("N.m").initial(Calculated),
        Var::output("disturbance.N", "Applied disturbance, yaw moment about the body origin", Value::real_element(disturbance, None, 5)).unit("N.m").initial(Calculated),
        Var::output("waveElevation", "Free-surface elevation at the body origin, positive up (eq 8)", Value::real(|m| m.wave_elevation, None)).unit("m").initial(Calculated),
        Var::output("appliedTau.X", "Control surge force the plant held over the step that ended here (start value before the first step)", Value::real_element(applied, None, 0)).unit("N").initial(Exact),
        Var::output("appliedTau.Y", "Control sway force held over the last step", Value::real_element(applied, None, 1)).unit("N").initial(Exact),
        Var::output("appliedTau.Z", "Control heave force held over the last step", Value::real_element(applied, None, 2)).unit("N").initial(Exact),
        Var::output("appliedTau.K", "Control roll moment held over the last step", Value::real_element(applied, None, 3)).unit("N.m").initial(Exact),
        Var::output("appliedTau.M", "Control pitch moment held over the last step", Value::real_element(applied, None, 4)).unit("N.m").initial(Exact),
        Var::output("appliedTau.N", "Control yaw moment held over the last step", Value::real_element(applied, None, 5)).unit("N.m").initial(Exact),
        // --- interface of docs/design.md §5: inputs --------------------------------------
        Var::input("tau.X", "Control surge force, body x", Value::real_element(tau, Some(set_tau), 0)).unit("N"),
        Var::input("tau.Y", "Control sway force, body y", Value::real_element(tau, Some(set_tau), 1)).unit("N"),
        Var::input("tau.Z", "Control heave force, body z", Value::real_element(tau, Some(set_tau), 2)).unit("N"),
        Var::input("tau.K", "Control roll moment", Value::real_element(tau, Some(set_tau), 3)).unit("N.m"),
        Var::input("tau.M", "Control pitch moment", Value::real_element(tau, Some(set_tau), 4)).unit("N.m"),
        Var::input("tau.N", "Control yaw moment", Value::real_element(tau, Some(set_tau), 5)).unit("N.m"),
            $(uaav::parameter_variable!(UaavPlant, [params], "", $shared),)*
            $(uaav::parameter_variable!(UaavPlant, [params], "", $own),)*
        ];
    };
}

uaav::vehicle_parameters!(declare_variables!([
        // --- synthetic load (eq 30) -------------------------------------------
        (switch, "synthetic.enabled", Tunable, "Apply the synthetic disturbance of eq 30", [synthetic.enabled]),
        (real, "synthetic.scale", Tunable, "1", None, None, "Overall factor on the eq 30 loads", [synthetic.scale]),
        // --- wind (eq 6) --------------------------------------------------------
        (switch, "wind.enabled", Tunable, "Apply the wind load of eq 6 (on the emerged fraction)", [wind.enabled]),
        (real, "wind.velocity.x", Tunable, "m/s", None, None, "Wind velocity v_w, north component (earth frame)", [wind.velocity[0]]),
        (real, "wind.velocity.y", Tunable, "m/s", None, None, "Wind velocity v_w, east component", [wind.velocity[1]]),
        (real, "wind.velocity.z", Tunable, "m/s", None, None, "Wind velocity v_w, down component", [wind.velocity[2]]),
        (real, "wind.drag.x", Tunable, "N.s2/m2", Some(0.0), None, "Wind drag coefficient C_d,wind along body x", [wind.drag[0]]),
        (real, "wind.drag.y", Tunable, "N.s2/m2", Some(0.0), None, "Wind drag coefficient along body y", [wind.drag[1]]),
        (real, "wind.drag.z", Tunable, "N.s2/m2", Some(0.0), None, "Wind drag coefficient along body z", [wind.drag[2]]),
        (real, "wind.rWp.x", Tunable, "m", None, None, "Centre of wind pressure r_wp, body x", [wind.r_wp[0]]),
        (real, "wind.rWp.y", Tunable, "m", None, None, "Centre of wind pressure r_wp, body y", [wind.r_wp[1]]),
        (real, "wind.rWp.z", Tunable, "m", None, None, "Centre of wind pressure r_wp, body z", [wind.r_wp[2]]),
        // --- waves (eq 7-11) -------------------------------------------------------
        (switch, "waves.enabled", Fixed, "Apply the regular Airy wave (Froude-Krylov load of eq 10, 11; the wetted volume follows the elevation)", [waves.enabled]),
        (real, "waves.amplitude", Fixed, "m", Some(0.0), None, "Wave amplitude zeta_a (eq 7, 8)", [waves.amplitude]),
        (real, "waves.omega", Fixed, "rad/s", Some(0.0), None, "Wave circular frequency omega_w; k = omega^2/g (deep water)", [waves.omega]),
        (real, "waves.heading", Fixed, "rad", None, None, "Propagation direction beta, from north towards east", [waves.heading]),
        // --- initial state (docs/design.md §6) -----------------------------------------------
        (real, "initial.eta.x", Fixed, "m", None, None, "Initial north position", [initial.eta[0]]),
        (real, "initial.eta.y", Fixed, "m", None, None, "Initial east position", [initial.eta[1]]),
        (real, "initial.eta.z", Fixed, "m", None, None, "Initial down position (+2: 2 m under water)", [initial.eta[2]]),
        (real, "initial.eta.phi", Fixed, "rad", Some(-1.5), Some(1.5), "Initial roll angle (|phi| < 90 deg, where T of eq 2 is regular)", [initial.eta[3]]),
        (real, "initial.eta.theta", Fixed, "rad", None, None, "Initial pitch angle", [initial.eta[4]]),
        (real, "initial.eta.psi", Fixed, "rad", None, None, "Initial yaw angle", [initial.eta[5]]),
        (real, "initial.nu.u", Fixed, "m/s", None, None, "Initial surge velocity", [initial.nu[0]]),
        (real, "initial.nu.v", Fixed, "m/s", None, None, "Initial sway velocity", [initial.nu[1]]),
        (real, "initial.nu.w", Fixed, "m/s", None, None, "Initial heave velocity", [initial.nu[2]]),
        (real, "initial.nu.p", Fixed, "rad/s", None, None, "Initial roll rate", [initial.nu[3]]),
        (real, "initial.nu.q", Fixed, "rad/s", None, None, "Initial pitch rate", [initial.nu[4]]),
        (real, "initial.nu.r", Fixed, "rad/s", None, None, "Initial yaw rate", [initial.nu[5]]),
        // --- numerics ----------------------------------------------------------
        (real, "numerics.rtol", Fixed, "1", Some(0.0), None, "Relative tolerance of the Dormand-Prince 5(4) integrator", [numerics.rtol]),
        (real, "numerics.atol", Fixed, "1", Some(0.0), None, "Absolute tolerance of the integrator, in state units", [numerics.atol]),
        (real, "numerics.maxStep", Fixed, "s", Some(0.0), None, "Largest internal integration step", [numerics.max_step]),
]));

static INFO: ModelInfo<UaavPlant> = ModelInfo {
    model_identifier: MODEL_IDENTIFIER,
    model_name: "UaavPlant",
    description:
        "6-DOF unmanned aerial-aquatic vehicle crossing the water surface, with wind, wave and \
                  synthetic disturbance loads (Cao et al., J. Mar. Sci. Eng. 2024, 12(1), 60, \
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
    log_categories: &[],
    variables: VARIABLES,
};

#[cfg(test)]
mod tests {
    use super::*;
    use fmi2_export_testing::parameters::{
        check_each_invalid_parameter_is_named, check_field_table, refused,
    };

    #[test]
    fn every_parameter_has_one_row_of_the_field_table() {
        check_field_table::<UaavPlant>(FIELD_NAMES, &[]);
        // The paths are spelt as ParamError spells them, indices included.
        assert!(FIELD_NAMES.contains(&(
            "vehicle.linear_damping_water[2]",
            "vehicle.linearDampingWater.w"
        )));
        assert!(FIELD_NAMES.contains(&("initial.eta[3]", "initial.eta.phi")));
    }

    /// Each Real or Integer parameter made invalid on its own (bypassing
    /// the layer's range check) is refused naming that very variable: the
    /// field path validation reports for it has its row in the table.
    #[test]
    fn a_parameter_made_invalid_is_refused_under_its_own_name() {
        let checked = check_each_invalid_parameter_is_named::<UaavPlant>(FIELD_NAMES);
        assert!(checked >= 40, "only {checked} parameters checked");
    }

    /// The checks that are not about a single value name the field they
    /// are stated on.
    #[test]
    fn checks_of_several_values_name_a_declared_variable() {
        type Mutation = fn(&mut PlantParams);
        let cases: [(&str, Mutation); 3] = [
            // M_RB of eq 4 not positive definite.
            ("vehicle.Ix", |p| p.vehicle.i_xy = 10.0),
            // Roll at 90°, where T of eq 2 is singular.
            ("initial.eta.phi", |p| {
                p.initial.eta[3] = std::f64::consts::FRAC_PI_2
            }),
            // A wing (span > 2R) of zero chord.
            ("vehicle.wingChord", |p| p.vehicle.wing_chord = 0.0),
        ];
        for (name, f) in cases {
            let mut m = UaavPlant::default();
            f(&mut m.params);
            assert_eq!(refused(&m), name);
        }
    }
}
