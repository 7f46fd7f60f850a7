//! Parameters of the plant: vehicle, environment, disturbances, initial state
//! and numerics (docs/design.md §3, §6), and their validation. A rejected
//! value is named by its Rust field path ([`ParamError::field`]). The
//! defaults are the documented default vehicle and the default scenario of
//! docs/design.md §6; see docs/plant-model.md for the rationale of each
//! value.
//!
//! Some fields carry a camelCase serde name (`Ix`, `rhoWater`, ...): that
//! is their name in the serialized form, kept as it was so that the shape
//! of serialized parameters (and of every state that holds them) does not
//! change; validation does not use it.

use nalgebra::{Vector3, Vector6};
use serde::{Deserialize, Serialize};

use super::disturbance::waves::WaveParams;
use super::disturbance::wind::WindParams;

/// Geometry, mass properties and hydrodynamic coefficients of the vehicle.
///
/// The body origin lies on the hull axis at the longitudinal station of the
/// centre of gravity (paper section 4: l_u and l_d are measured from the
/// centre of mass), so the default `x_g` is 0. Inertia is about the body
/// origin, in body axes, with the sign convention of eq 4.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct VehicleParams {
    /// m, kg.
    pub mass: f64,
    /// I_x, kg·m².
    #[serde(rename = "Ix")]
    pub i_x: f64,
    /// I_y, kg·m².
    #[serde(rename = "Iy")]
    pub i_y: f64,
    /// I_z, kg·m².
    #[serde(rename = "Iz")]
    pub i_z: f64,
    /// I_xy product of inertia (enters eq 4 as −I_xy), kg·m².
    #[serde(rename = "Ixy")]
    pub i_xy: f64,
    /// I_xz, kg·m².
    #[serde(rename = "Ixz")]
    pub i_xz: f64,
    /// I_yz, kg·m².
    #[serde(rename = "Iyz")]
    pub i_yz: f64,
    /// x_G of r_g, m.
    #[serde(rename = "xG")]
    pub x_g: f64,
    /// y_G of r_g, m.
    #[serde(rename = "yG")]
    pub y_g: f64,
    /// z_G of r_g (positive: below the hull axis), m.
    #[serde(rename = "zG")]
    pub z_g: f64,
    /// Hull radius R, m.
    pub radius: f64,
    /// l_u: body origin to the nose end, m.
    #[serde(rename = "lu")]
    pub l_u: f64,
    /// l_d: body origin to the tail end, m.
    #[serde(rename = "ld")]
    pub l_d: f64,
    /// Wing span tip to tip, including the part inside the hull, m.
    /// A span not larger than 2R means no wings.
    #[serde(rename = "wingSpan")]
    pub wing_span: f64,
    /// Wing chord, m.
    #[serde(rename = "wingChord")]
    pub wing_chord: f64,
    /// Wing thickness, m.
    #[serde(rename = "wingThickness")]
    pub wing_thickness: f64,
    /// Body x of the wing mid-chord line, m.
    #[serde(rename = "wingX")]
    pub wing_x: f64,
    /// Body z of the wing mid-plane, m.
    #[serde(rename = "wingZ")]
    pub wing_z: f64,
    /// Surge added mass as a fraction of the displaced mass of the submerged
    /// hull, −X_u̇ = k_x ρ_w ∇_hull λ_hull.
    #[serde(rename = "addedMassSurge")]
    pub added_mass_surge: f64,
    /// Axial drag coefficient of the hull on its frontal area πR².
    #[serde(rename = "cdAxial")]
    pub cd_axial: f64,
    /// Cross-flow drag coefficient of the hull on its diameter 2R per unit length.
    #[serde(rename = "cdCrossflow")]
    pub cd_crossflow: f64,
    /// Wing zero-lift drag coefficient C_D0.
    #[serde(rename = "wingCd0")]
    pub wing_cd0: f64,
    /// Wing flat-plate drag at 90° angle of attack, added as C_D90 sin²α.
    #[serde(rename = "wingCd90")]
    pub wing_cd90: f64,
    /// Oswald efficiency e of the induced drag C_L²/(π e AR).
    #[serde(rename = "wingOswald")]
    pub wing_oswald: f64,
    /// Factor on the lift-curve slope a = 2π AR/(AR + 2); 0 switches lift off.
    #[serde(rename = "wingLiftScale")]
    pub wing_lift_scale: f64,
    /// Linear damping in water on [u v w p q r], N·s/m and N·m·s.
    #[serde(rename = "linearDampingWater")]
    pub linear_damping_water: [f64; 6],
    /// Linear damping in air on [u v w p q r];
    /// the model blends the two by λ.
    #[serde(rename = "linearDampingAir")]
    pub linear_damping_air: [f64; 6],
}

impl Default for VehicleParams {
    fn default() -> Self {
        Self {
            mass: 32.5,
            i_x: 0.25,
            i_y: 16.4,
            i_z: 16.5,
            i_xy: 0.0,
            i_xz: 0.0,
            i_yz: 0.0,
            x_g: 0.0,
            y_g: 0.0,
            z_g: 0.02,
            radius: 0.06,
            l_u: 1.80,
            l_d: 0.68,
            wing_span: 1.2,
            wing_chord: 0.2,
            wing_thickness: 0.02,
            wing_x: 0.1,
            wing_z: 0.0,
            added_mass_surge: 0.04,
            cd_axial: 0.3,
            cd_crossflow: 1.1,
            wing_cd0: 0.02,
            wing_cd90: 1.2,
            wing_oswald: 0.8,
            wing_lift_scale: 1.0,
            linear_damping_water: [2.0, 10.0, 10.0, 0.5, 2.0, 2.0],
            linear_damping_air: [0.1, 0.5, 0.5, 0.05, 0.2, 0.2],
        }
    }
}

/// Fluid densities and gravity.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct EnvironmentParams {
    /// ρ_w, kg/m³.
    #[serde(rename = "rhoWater")]
    pub rho_water: f64,
    /// ρ_air, kg/m³.
    #[serde(rename = "rhoAir")]
    pub rho_air: f64,
    /// g, m/s².
    pub gravity: f64,
}

impl Default for EnvironmentParams {
    fn default() -> Self {
        Self {
            rho_water: 1025.0,
            rho_air: 1.225,
            gravity: 9.81,
        }
    }
}

/// The paper's synthetic disturbance (eq 30).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SyntheticParams {
    /// Switch.
    pub enabled: bool,
    /// Overall factor on eq 30.
    pub scale: f64,
}

impl Default for SyntheticParams {
    fn default() -> Self {
        Self {
            enabled: true,
            scale: 1.0,
        }
    }
}

/// Initial state: η(0) = [x y z φ θ ψ] (NED, eq 2 angles) and ν(0) = [u v w p q r].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct InitialState {
    /// η(0).
    pub eta: Vector6<f64>,
    /// ν(0).
    pub nu: Vector6<f64>,
}

impl Default for InitialState {
    /// docs/design.md §6: height −2 m (z = +2), θ = 0.698 rad, ν = [0.169 0 0.1333 0 0 0].
    fn default() -> Self {
        Self {
            eta: Vector6::new(0.0, 0.0, 2.0, 0.0, 0.698, 0.0),
            nu: Vector6::new(0.169, 0.0, 0.1333, 0.0, 0.0, 0.0),
        }
    }
}

/// Discretisation and integrator settings.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Numerics {
    /// Axial hull slices for immersion, added mass and drag.
    #[serde(rename = "hullSlices")]
    pub hull_slices: usize,
    /// Span strips per wing.
    #[serde(rename = "wingStrips")]
    pub wing_strips: usize,
    /// Relative tolerance of the Dormand-Prince error control.
    pub rtol: f64,
    /// Absolute tolerance, in state units (m, rad, m/s, rad/s).
    pub atol: f64,
    /// Largest internal step, s.
    #[serde(rename = "maxStep")]
    pub max_step: f64,
}

impl Default for Numerics {
    fn default() -> Self {
        Self {
            hull_slices: 40,
            wing_strips: 6,
            rtol: 1e-6,
            atol: 1e-8,
            max_step: 5e-3,
        }
    }
}

/// Everything the plant needs. `Default` is the default vehicle and the
/// default scenario of docs/design.md §6 (synthetic load on, scale 1; wind and waves off).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PlantParams {
    /// Vehicle.
    pub vehicle: VehicleParams,
    /// Environment.
    pub environment: EnvironmentParams,
    /// Wind of eq 6.
    pub wind: WindParams,
    /// Airy wave of eq 7-9.
    pub waves: WaveParams,
    /// Synthetic load of eq 30.
    pub synthetic: SyntheticParams,
    /// Initial state.
    pub initial: InitialState,
    /// Numerics.
    pub numerics: Numerics,
}

/// Default wind parameters: off; 5 m/s from the north if switched on.
fn default_wind() -> WindParams {
    WindParams {
        enabled: false,
        velocity: Vector3::new(-5.0, 0.0, 0.0),
        drag: Vector3::new(0.02, 0.6, 0.6),
        r_wp: Vector3::new(0.5, 0.0, 0.0),
    }
}

/// Default wave parameters: off; 0.1 m amplitude, ω = 2 rad/s, head sea if switched on.
fn default_waves() -> WaveParams {
    WaveParams {
        enabled: false,
        amplitude: 0.1,
        omega: 2.0,
        heading: 0.0,
    }
}

impl Default for PlantParams {
    fn default() -> Self {
        Self {
            vehicle: VehicleParams::default(),
            environment: EnvironmentParams::default(),
            wind: default_wind(),
            waves: default_waves(),
            synthetic: SyntheticParams::default(),
            initial: InitialState::default(),
            numerics: Numerics::default(),
        }
    }
}

/// A rejected parameter.
///
/// `field` is the path of the rejected value from the struct whose
/// `validate` reported it, spelt as the Rust expression that reaches it
/// from that struct without the leading `self.`: field names joined by
/// `.`, an element of an array or vector as `[i]`, no whitespace. [`PlantParams::validate`] reports e.g.
/// `vehicle.i_x`, `environment.rho_water`, `numerics.hull_slices`,
/// `vehicle.linear_damping_water[2]`, `initial.eta[3]`. A `validate` that
/// checks a nested struct with that struct's own `validate` puts the name
/// of the field that holds it in front ([`ParamError::within`]):
/// `ControllerParams::validate` reports `gains.k1`, `limits.max[4]` and,
/// for its nominal plant, `nominal.vehicle.mass`. A check that involves
/// several fields names the one it is stated on (the mass matrix M_RB of
/// eq 4: `vehicle.i_x`). A wrapper that exposes the fields under names of
/// its own maps the path to them.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ParamError {
    /// Field path, e.g. `vehicle.mass`, `numerics.hull_slices`,
    /// `wind.velocity[0]`.
    pub field: String,
    /// Why it was rejected.
    pub message: String,
}

impl ParamError {
    /// The value at `field` (a path as described on [`ParamError`]) is
    /// rejected for `message`.
    pub fn new(field: impl Into<String>, message: impl Into<String>) -> Self {
        ParamError {
            field: field.into(),
            message: message.into(),
        }
    }

    /// The same error seen from the struct that holds the validated one in
    /// its field `parent`: `vehicle.mass` within `nominal` is
    /// `nominal.vehicle.mass`.
    pub fn within(mut self, parent: &str) -> Self {
        self.field.insert(0, '.');
        self.field.insert_str(0, parent);
        self
    }
}

impl std::fmt::Display for ParamError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "invalid parameter {}: {}", self.field, self.message)
    }
}

impl std::error::Error for ParamError {}

/// Largest slice/strip/panel count accepted (keeps one evaluation bounded).
pub const MAX_RESOLUTION: usize = 4096;

// The checks of one value, shared by every `validate` of the crate. Each
// names the value by the path `field` it is given.

/// `v` is finite.
pub(crate) fn finite(field: &str, v: f64) -> Result<(), ParamError> {
    if v.is_finite() {
        Ok(())
    } else {
        Err(ParamError::new(field, format!("must be finite, got {v}")))
    }
}

/// `v` is finite and > 0.
pub(crate) fn positive(field: &str, v: f64) -> Result<(), ParamError> {
    finite(field, v)?;
    if v > 0.0 {
        Ok(())
    } else {
        Err(ParamError::new(field, format!("must be > 0, got {v}")))
    }
}

/// `v` is finite and >= 0.
pub(crate) fn non_negative(field: &str, v: f64) -> Result<(), ParamError> {
    finite(field, v)?;
    if v >= 0.0 {
        Ok(())
    } else {
        Err(ParamError::new(field, format!("must be >= 0, got {v}")))
    }
}

/// `v` is not NaN (infinities pass).
pub(crate) fn not_nan(field: &str, v: f64) -> Result<(), ParamError> {
    if v.is_nan() {
        Err(ParamError::new(field, "must not be NaN"))
    } else {
        Ok(())
    }
}

/// `n` is a resolution: `min` <= n <= [`MAX_RESOLUTION`].
pub(crate) fn count(field: &str, n: usize, min: usize) -> Result<(), ParamError> {
    if (min..=MAX_RESOLUTION).contains(&n) {
        Ok(())
    } else {
        Err(ParamError::new(
            field,
            format!("must be in [{min}, {MAX_RESOLUTION}], got {n}"),
        ))
    }
}

/// `check` on every element of the array or vector at `field`; the first
/// one refused is named `field[i]`.
pub(crate) fn each(
    check: fn(&str, f64) -> Result<(), ParamError>,
    field: &str,
    values: &[f64],
) -> Result<(), ParamError> {
    for (i, &v) in values.iter().enumerate() {
        check(field, v).map_err(|e| ParamError::new(format!("{field}[{i}]"), e.message))?;
    }
    Ok(())
}

impl PlantParams {
    /// Check every field: finite numbers, positive masses, lengths, densities
    /// and tolerances, a positive definite M_RB (eq 4), |φ(0)| < 90° (where T of
    /// eq 2 is regular), resolutions within [1, MAX_RESOLUTION]. The error
    /// names the first value refused by its field path ([`ParamError`]).
    pub fn validate(&self) -> Result<(), ParamError> {
        let v = &self.vehicle;
        positive("vehicle.mass", v.mass)?;
        positive("vehicle.i_x", v.i_x)?;
        positive("vehicle.i_y", v.i_y)?;
        positive("vehicle.i_z", v.i_z)?;
        finite("vehicle.i_xy", v.i_xy)?;
        finite("vehicle.i_xz", v.i_xz)?;
        finite("vehicle.i_yz", v.i_yz)?;
        finite("vehicle.x_g", v.x_g)?;
        finite("vehicle.y_g", v.y_g)?;
        finite("vehicle.z_g", v.z_g)?;
        positive("vehicle.radius", v.radius)?;
        positive("vehicle.l_u", v.l_u)?;
        positive("vehicle.l_d", v.l_d)?;
        non_negative("vehicle.wing_span", v.wing_span)?;
        if v.wing_span > 2.0 * v.radius {
            positive("vehicle.wing_chord", v.wing_chord)?;
            positive("vehicle.wing_thickness", v.wing_thickness)?;
        } else {
            non_negative("vehicle.wing_chord", v.wing_chord)?;
            non_negative("vehicle.wing_thickness", v.wing_thickness)?;
        }
        finite("vehicle.wing_x", v.wing_x)?;
        finite("vehicle.wing_z", v.wing_z)?;
        non_negative("vehicle.added_mass_surge", v.added_mass_surge)?;
        non_negative("vehicle.cd_axial", v.cd_axial)?;
        non_negative("vehicle.cd_crossflow", v.cd_crossflow)?;
        non_negative("vehicle.wing_cd0", v.wing_cd0)?;
        non_negative("vehicle.wing_cd90", v.wing_cd90)?;
        positive("vehicle.wing_oswald", v.wing_oswald)?;
        non_negative("vehicle.wing_lift_scale", v.wing_lift_scale)?;
        each(
            non_negative,
            "vehicle.linear_damping_water",
            &v.linear_damping_water,
        )?;
        each(
            non_negative,
            "vehicle.linear_damping_air",
            &v.linear_damping_air,
        )?;
        let m_rb = super::rigid_body::m_rb(v);
        if m_rb.cholesky().is_none() {
            return Err(ParamError::new(
                "vehicle.i_x",
                "rigid-body mass matrix M_RB (eq 4) is not positive definite: check inertia, products of inertia and r_g",
            ));
        }

        let e = &self.environment;
        positive("environment.rho_water", e.rho_water)?;
        non_negative("environment.rho_air", e.rho_air)?;
        positive("environment.gravity", e.gravity)?;

        let w = &self.wind;
        each(finite, "wind.velocity", w.velocity.as_slice())?;
        each(non_negative, "wind.drag", w.drag.as_slice())?;
        each(finite, "wind.r_wp", w.r_wp.as_slice())?;

        let wv = &self.waves;
        non_negative("waves.amplitude", wv.amplitude)?;
        positive("waves.omega", wv.omega)?;
        finite("waves.heading", wv.heading)?;

        finite("synthetic.scale", self.synthetic.scale)?;

        each(finite, "initial.eta", self.initial.eta.as_slice())?;
        each(finite, "initial.nu", self.initial.nu.as_slice())?;
        if self.initial.eta[3].cos().abs() < 1e-6 {
            return Err(ParamError::new(
                "initial.eta[3]",
                "roll angle at ±90° is the singularity of T(η) in eq 2",
            ));
        }

        let n = &self.numerics;
        count("numerics.hull_slices", n.hull_slices, 1)?;
        count("numerics.wing_strips", n.wing_strips, 1)?;
        positive("numerics.rtol", n.rtol)?;
        positive("numerics.atol", n.atol)?;
        positive("numerics.max_step", n.max_step)?;
        Ok(())
    }
}
