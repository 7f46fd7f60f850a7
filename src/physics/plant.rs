//! The plant: state, right-hand side and step (docs/design.md §3.1, §3.4).
//!
//! η̇ = J(η)ν (eq 1, 2);
//! (M_RB + M_A(η, t)) ν̇ = τ + τ_dist − C_RB(ν)ν − C_A(ν)ν − D(ν)ν − g(η, t) − Ṁ_A⁺ν.
//!
//! - M_RB, C_RB: eq 4, 5 (5 with the typo of docs/design.md §8.2 corrected).
//! - M_A: strip theory over the wetted hull slices and wing strips
//!   ([`super::hydro::hydro_state`]); C_A(ν) = m2c(M_A, ν) (Kirchhoff form).
//! - Ṁ_A⁺ν: the rate-of-added-mass term of the elements whose added mass
//!   grows (entry: the body gives the water it entrains its momentum, an
//!   inelastic exchange that conserves (M_RB + M_A)ν and dissipates
//!   ½νᵀṀ_A⁺ν). Elements whose added mass shrinks (exit) get no term: their
//!   fluid's momentum is shed into the wake rather than given back, which
//!   −Ṁ_A ν would do with a spurious push out of the water. Exact for a fully
//!   submerged or fully emerged body (Ṁ_A = 0 there). docs/plant-model.md.
//! - D(ν)ν: hull drag, wing lift and drag, linear damping (hydro.rs).
//! - g(η, t): weight at r_g and buoyancy ρ_w g ∇λ at the centroid of the part
//!   below the local (wave) surface: the volume integral of −∇(ρ_w g z)
//!   over that part.
//! - τ_dist (the `disturbance` output): the sum of the enabled synthetic load
//!   (eq 30 × scale), wind (eq 6 × emerged fraction 1 − λ) and the wave load:
//!   the volume integral of −∇p_dyn (eq 9) over the same wetted part, i.e.
//!   the Froude–Krylov load of eq 10, 11 over the wetted surface closed at
//!   the waterline. Buoyancy plus wave load is the linear total-pressure
//!   load; the wave's change of the wetted volume is in g, its dynamic
//!   pressure in τ_dist, each counted once. Body axes, about the body origin.

use nalgebra::{Matrix3, Matrix6, SVector, Vector3, Vector6};
use serde::{Deserialize, Serialize};

use super::disturbance::synthetic::eq30;
use super::disturbance::waves::AiryWave;
use super::disturbance::wind;
use super::geometry::VehicleGeometry;
use super::hydro::{hydro_state, restoring, HydroContext, HydroState};
use super::integrator::{dopri5, Tolerances};
pub use super::integrator::{PhysicsError, StepReport};
use super::kinematics::{eta_dot, rotation};
use super::params::{ParamError, PlantParams};
use super::rigid_body::{c_rb, coriolis_vector, m_rb, r_g};

/// The 12-state [η; ν] = [x y z φ θ ψ u v w p q r].
pub type State = SVector<f64, 12>;

/// Medium phase of paper section 5.1, from λ.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[repr(i32)]
pub enum Phase {
    /// λ = 1: hull and wings fully under the (local) surface.
    Submerged = 1,
    /// 0 < λ < 1.
    Crossing = 2,
    /// λ = 0: nothing wetted.
    Air = 3,
}

impl Phase {
    /// Phase of an immersion ratio: 1 if λ = 1, 3 if λ = 0, 2 otherwise.
    pub fn from_immersion(lambda: f64) -> Self {
        if lambda >= 1.0 {
            Self::Submerged
        } else if lambda <= 0.0 {
            Self::Air
        } else {
            Self::Crossing
        }
    }
}

/// Right-hand side and diagnostics at one (t, x, τ).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Evaluation {
    /// ẋ = [J(η)ν; M⁻¹(τ + τ_dist + F)].
    pub xdot: State,
    /// λ = submerged volume / total volume.
    pub immersion: f64,
    /// Phase from λ.
    pub phase: Phase,
    /// τ_dist: synthetic (eq 30) + wind (eq 6 × (1 − λ)) + the wave load (eq 10, 11 closed at the
    /// waterline: −∫∇p_dyn dV over the wetted volume), body axes, N and N·m.
    pub disturbance: Vector6<f64>,
    /// ζ at the body origin (positive up), m; 0 in calm water.
    pub wave_elevation: f64,
    /// M = M_RB + M_A(η, t).
    pub mass_matrix: Matrix6<f64>,
    /// M_A(η, t).
    pub added_mass: Matrix6<f64>,
    /// F = −C_RB(ν)ν − C_A(ν)ν − D(ν)ν − g(η) − Ṁ_A⁺ν: the generalized force besides τ and τ_dist.
    pub generalized_forces: Vector6<f64>,
    /// g(η, t), the restoring vector (weight and buoyancy), as it enters the left-hand side.
    pub restoring: Vector6<f64>,
    /// −D(ν)ν (drag, wing lift and drag, linear damping).
    pub damping: Vector6<f64>,
    /// −Ṁ_A⁺ν, the momentum given to the water entrained on entry (part of
    /// `generalized_forces`).
    pub entry_momentum: Vector6<f64>,
    /// Buoyancy B = ρ_w g ∇ λ, N.
    pub buoyancy: f64,
    /// Centre of buoyancy r_b in body axes (S₁/(∇λ)); zero when λ = 0.
    pub center_of_buoyancy: Vector3<f64>,
}

/// What an evaluation says of the state beyond ẋ that a plant reports as
/// outputs (the FMU's `immersion`, `phase`, `disturbance.*`,
/// `waveElevation`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Diagnosis {
    /// λ, as [`Evaluation::immersion`].
    pub immersion: f64,
    /// Phase from λ.
    pub phase: Phase,
    /// τ_dist, as [`Evaluation::disturbance`].
    pub disturbance: Vector6<f64>,
    /// ζ at the body origin, as [`Evaluation::wave_elevation`].
    pub wave_elevation: f64,
}

impl From<&Evaluation> for Diagnosis {
    fn from(e: &Evaluation) -> Self {
        Diagnosis {
            immersion: e.immersion,
            phase: e.phase,
            disturbance: e.disturbance,
            wave_elevation: e.wave_elevation,
        }
    }
}

/// Cost of the parts of one evaluation that do not depend on the
/// resolution, in slice units ([`Plant::evaluation_cost`]).
pub const FIXED_EVALUATION_COST: f64 = 16.0;
/// Cost of one slice or strip with the wave load on, relative to calm water
/// at the same pose: measured by `cargo bench --bench plant` (last table) at
/// 1.9 (submerged), 2.9 (piercing the surface), 4.7 (a level hull on the
/// surface, every slice cut) and 1.7 (in air) at the default resolution,
/// 2.4 submerged at 4096 slices and strips (7.5, 6.1, 6.3, 2.9 and 5.3
/// before the wave's recurrences, when this was 12); about
/// twice the piercing pose's, above the level hull's.
pub const WAVE_CELL_COST: f64 = 6.0;
/// Work one [`Plant::integrate`] call may do, in slice units: a few tenths
/// of a second on a 2-core x86-64 machine of 2026 (docs/RELIABILITY.md),
/// i.e. 36,000 internal steps (180 s of simulated time at the default
/// `maxStep`) for the default resolution in calm water.
pub const WORK_LIMIT: f64 = 1.5e7;

/// The plant model: parameters and the precomputed geometry.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Plant {
    params: PlantParams,
    geometry: VehicleGeometry,
    m_rb: Matrix6<f64>,
    wave: Option<AiryWave>,
}

impl Plant {
    /// Validate `params` and precompute the geometry (and, with waves on, the
    /// Airy wave).
    pub fn new(params: PlantParams) -> Result<Self, ParamError> {
        params.validate()?;
        let geometry = VehicleGeometry::new(&params);
        let m_rb = m_rb(&params.vehicle);
        let wave = params
            .waves
            .enabled
            .then(|| AiryWave::new(&params.waves, params.environment.gravity));
        Ok(Self {
            params,
            geometry,
            m_rb,
            wave,
        })
    }

    /// The parameters this plant was built from.
    pub fn params(&self) -> &PlantParams {
        &self.params
    }

    /// The precomputed hull slices and wing strips.
    pub fn geometry(&self) -> &VehicleGeometry {
        &self.geometry
    }

    /// M_RB of eq 4.
    pub fn rigid_body_mass(&self) -> Matrix6<f64> {
        self.m_rb
    }

    /// x(0) = [initial.eta; initial.nu].
    pub fn initial_state(&self) -> State {
        let mut x = State::zeros();
        x.fixed_rows_mut::<6>(0).copy_from(&self.params.initial.eta);
        x.fixed_rows_mut::<6>(6).copy_from(&self.params.initial.nu);
        x
    }

    fn context(&self) -> HydroContext<'_> {
        HydroContext {
            geometry: &self.geometry,
            vehicle: &self.params.vehicle,
            environment: &self.params.environment,
            wave: self.wave.as_ref(),
        }
    }

    /// Immersion-dependent quantities (λ, M_A, S₁, −Dν) at pose `eta`, velocity `nu`, time `t`.
    pub fn hydro(&self, t: f64, eta: &Vector6<f64>, nu: &Vector6<f64>) -> HydroState {
        let r = rotation(eta[3], eta[4], eta[5]);
        let pos = Vector3::new(eta[0], eta[1], eta[2]);
        hydro_state(&self.context(), t, &pos, &r, nu)
    }

    /// g(η, t) of a given hydro state (weight at r_g, buoyancy ρ_w g ∇λ at the wetted centroid).
    fn restoring_of(&self, hs: &HydroState, r: &Matrix3<f64>) -> Vector6<f64> {
        let v = &self.params.vehicle;
        let e = &self.params.environment;
        restoring(
            v.mass * e.gravity,
            &r_g(v),
            e.rho_water * e.gravity * hs.wetted_volume,
            &hs.first_moment,
            e.rho_water * e.gravity,
            r,
        )
    }

    /// M(η, t) = M_RB + M_A(η, t) (eq 4 plus strip-theory added mass).
    pub fn mass_matrix(&self, t: f64, eta: &Vector6<f64>) -> Matrix6<f64> {
        self.m_rb + self.hydro(t, eta, &Vector6::zeros()).added_mass
    }

    /// F(x, t) = −C_RB(ν)ν − C_A(ν)ν − D(ν)ν − g(η, t) − Ṁ_A⁺ν (D includes wing
    /// lift), so that M(η, t) ν̇ = τ + τ_dist + F.
    pub fn generalized_forces(&self, t: f64, x: &State) -> Vector6<f64> {
        self.terms(t, x).forces
    }

    /// M(η, t) = M_RB + M_A(η, t) and F(x, t) (as [`Plant::generalized_forces`])
    /// from one hydrodynamic evaluation: the two sides of M ν̇ = τ + τ_dist + F
    /// but τ_dist, bit for bit the `mass_matrix` and `generalized_forces` of
    /// [`Plant::evaluate`], without solving for ν̇ (what a model-based
    /// controller needs of the plant).
    pub fn mass_and_forces(&self, t: f64, x: &State) -> (Matrix6<f64>, Vector6<f64>) {
        let terms = self.terms(t, x);
        (self.m_rb + terms.hs.added_mass, terms.forces)
    }

    /// The hydro state at (t, x) and F(x, t) with what it is built of,
    /// shared by [`Plant::evaluate`], [`Plant::mass_and_forces`] and
    /// [`Plant::generalized_forces`] (inlined into each).
    #[inline(always)]
    fn terms(&self, t: f64, x: &State) -> Terms {
        let (eta, nu) = split(x);
        let r = rotation(eta[3], eta[4], eta[5]);
        let pos = Vector3::new(eta[0], eta[1], eta[2]);
        let hs = hydro_state(&self.context(), t, &pos, &r, &nu);
        let restoring = self.restoring_of(&hs, &r);
        let crb = c_rb(&self.params.vehicle, &nu) * nu;
        let ca = coriolis_vector(&hs.added_mass, &nu);
        let forces = -crb - ca + hs.damping + hs.entry_momentum - restoring;
        Terms {
            eta,
            nu,
            r,
            hs,
            restoring,
            forces,
        }
    }

    /// τ_dist at (t, x) of a hydro state (see the module doc for its content).
    fn disturbance_of(
        &self,
        t: f64,
        r: &Matrix3<f64>,
        nu: &Vector6<f64>,
        hs: &HydroState,
    ) -> Vector6<f64> {
        let p = &self.params;
        let mut d = hs.wave_load;
        if p.synthetic.enabled {
            d += eq30(t, p.synthetic.scale);
        }
        if p.wind.enabled {
            d += wind::load(&p.wind, nu, r, 1.0 - hs.immersion);
        }
        d
    }

    /// Full right-hand side and diagnostics at (t, x) with control τ.
    pub fn evaluate(&self, t: f64, x: &State, tau: &Vector6<f64>) -> Evaluation {
        let Terms {
            eta,
            nu,
            r,
            hs,
            restoring,
            forces,
        } = self.terms(t, x);
        let dist = self.disturbance_of(t, &r, &nu, &hs);
        let m = self.m_rb + hs.added_mass;
        let rhs = tau + dist + forces;
        let nu_dot = match m.cholesky() {
            Some(ch) => ch.solve(&rhs),
            None => m
                .lu()
                .solve(&rhs)
                .unwrap_or_else(|| Vector6::repeat(f64::NAN)),
        };
        let etad = eta_dot(&eta, &nu);
        let mut xdot = State::zeros();
        xdot.fixed_rows_mut::<6>(0).copy_from(&etad);
        xdot.fixed_rows_mut::<6>(6).copy_from(&nu_dot);
        let rho_g = self.params.environment.rho_water * self.params.environment.gravity;
        let buoyancy = rho_g * hs.wetted_volume;
        let center_of_buoyancy = if hs.wetted_volume > 0.0 {
            hs.first_moment / hs.wetted_volume
        } else {
            Vector3::zeros()
        };
        let wave_elevation = self
            .wave
            .as_ref()
            .map_or(0.0, |w| w.elevation(eta[0], eta[1], t));
        Evaluation {
            xdot,
            immersion: hs.immersion,
            phase: Phase::from_immersion(hs.immersion),
            disturbance: dist,
            wave_elevation,
            mass_matrix: m,
            added_mass: hs.added_mass,
            generalized_forces: forces,
            restoring,
            damping: hs.damping,
            entry_momentum: hs.entry_momentum,
            buoyancy,
            center_of_buoyancy,
        }
    }

    /// ẋ only (the integrator's right-hand side).
    pub fn rhs(&self, t: f64, x: &State, tau: &Vector6<f64>) -> State {
        self.evaluate(t, x, tau).xdot
    }

    /// The relative cost of one right-hand-side evaluation, in units of one
    /// hull slice or wing strip in calm water: a fixed part (rigid body,
    /// wind, synthetic load) plus every slice and strip, each
    /// [`WAVE_CELL_COST`] times dearer with the wave load on.
    pub fn evaluation_cost(&self) -> f64 {
        let n = &self.params.numerics;
        let cells = (n.hull_slices + 2 * n.wing_strips) as f64;
        let per_cell = if self.wave.is_some() {
            WAVE_CELL_COST
        } else {
            1.0
        };
        FIXED_EVALUATION_COST + cells * per_cell
    }

    /// The most internal steps one [`Plant::integrate`] call may take:
    /// [`WORK_LIMIT`] over the cost of a step's six evaluations, so that a
    /// call is bounded in time whatever the resolution, and at least 64.
    pub fn max_internal_steps(&self) -> u32 {
        let steps = WORK_LIMIT / (6.0 * self.evaluation_cost());
        steps.clamp(64.0, 1e7) as u32
    }

    /// The integrator's tolerances and step limits from `numerics`.
    fn tolerances(&self) -> Tolerances {
        let n = &self.params.numerics;
        Tolerances {
            rtol: n.rtol,
            atol: n.atol,
            max_step: n.max_step,
            max_steps: self.max_internal_steps(),
        }
    }

    /// Integrate from `t` to exactly `t + h` with τ held, Dormand-Prince 5(4)
    /// with the tolerances of `numerics`; no heap allocation. At most
    /// [`Plant::max_internal_steps`] internal steps: beyond that the call
    /// ends with [`PhysicsError::StepLimit`] and `x` at the time reached. On
    /// any other error `x` is left unchanged.
    pub fn integrate(
        &self,
        t: f64,
        h: f64,
        x: &mut State,
        tau: &Vector6<f64>,
    ) -> Result<StepReport, PhysicsError> {
        let tol = self.tolerances();
        dopri5(|tt, xx| self.rhs(tt, xx, tau), t, h, x, &tol)
    }

    /// [`Plant::integrate`], returning also the [`Diagnosis`] of the end
    /// state (t + h, the new `x`), bit for bit what [`Plant::evaluate`] gives
    /// there, at no extra cost: the integrator evaluates its last right-hand
    /// side at that point (the first stage of a next step, FSAL), where
    /// `integrate` and then `evaluate` cost one evaluation more. Errors as
    /// [`Plant::integrate`]; after [`PhysicsError::StepLimit`] `x` stands at
    /// the time reached, which has no diagnosis here (evaluate it there).
    pub fn integrate_diagnosed(
        &self,
        t: f64,
        h: f64,
        x: &mut State,
        tau: &Vector6<f64>,
    ) -> Result<(StepReport, Diagnosis), PhysicsError> {
        let tol = self.tolerances();
        let mut last = None;
        let report = dopri5(
            |tt, xx| {
                let e = self.evaluate(tt, xx, tau);
                last = Some(Diagnosis::from(&e));
                e.xdot
            },
            t,
            h,
            x,
            &tol,
        )?;
        // dopri5 returns Ok right after accepting a step whose last stage
        // it evaluated at (t + h, the new x); it always evaluates, so the
        // fallback is never taken.
        let diagnosis = last.unwrap_or_else(|| Diagnosis::from(&self.evaluate(t + h, x, tau)));
        Ok((report, diagnosis))
    }

    /// Mechanical energy E = ½ νᵀ(M_RB + M_A)ν − W z_cg + B z_cb, with z_cg and
    /// z_cb the NED depths of the centres of gravity and buoyancy (B z_cb =
    /// ρ_w g (z ∇λ + (R S₁)_z)). It is the potential of g(η) only while λ is
    /// constant (fully submerged or in air), where E is conserved without
    /// damping, disturbance and τ.
    pub fn mechanical_energy(&self, t: f64, x: &State) -> f64 {
        let (eta, nu) = split(x);
        let r = rotation(eta[3], eta[4], eta[5]);
        let pos = Vector3::new(eta[0], eta[1], eta[2]);
        let hs = hydro_state(&self.context(), t, &pos, &r, &nu);
        let m = self.m_rb + hs.added_mass;
        let kinetic = 0.5 * nu.dot(&(m * nu));
        let v = &self.params.vehicle;
        let e = &self.params.environment;
        let z_cg = pos.z + (r * r_g(v)).z;
        let moment_z = pos.z * hs.wetted_volume + (r * hs.first_moment).z;
        kinetic - v.mass * e.gravity * z_cg + e.rho_water * e.gravity * moment_z
    }
}

/// What [`Plant::terms`] computes once for the rest of an evaluation.
struct Terms {
    eta: Vector6<f64>,
    nu: Vector6<f64>,
    /// R(φ, θ, ψ), body to NED.
    r: Matrix3<f64>,
    hs: HydroState,
    /// g(η, t).
    restoring: Vector6<f64>,
    /// F(x, t).
    forces: Vector6<f64>,
}

/// Split x into (η, ν).
pub fn split(x: &State) -> (Vector6<f64>, Vector6<f64>) {
    (
        x.fixed_rows::<6>(0).into_owned(),
        x.fixed_rows::<6>(6).into_owned(),
    )
}
