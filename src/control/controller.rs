//! The sampled controller: reference, backstepping, observer, command filter
//! and the roll/yaw regulator put together (docs/design.md §4).
//!
//! Sampling contract (what a co-simulation wrapper or a caller does;
//! docs/controller.md section 4 derives it for both orders of exchange):
//! - [`Controller::output`] computes τ and the other outputs algebraically
//!   at time `t` from the inputs given and from the state committed at the
//!   previous sample. It does not change the controller, so calling it again
//!   with the same inputs gives the same τ.
//! - [`Controller::commit`] accepts the sample at `t`: it computes the same
//!   output and stores it, with the observer and command-filter states it
//!   implies. Call it once per communication point, at the start of the
//!   step that leaves it. It is [`Controller::evaluate`] (the checked
//!   evaluation, a [`Pending`] sample) then [`Controller::accept`]: a
//!   caller that read the outputs of the sample it is about to commit (an
//!   FMU: the outputs at a communication point, then fmi2DoStep) evaluates
//!   once and accepts what it read.
//! - The [`Sample`] argument says what the inputs are. [`Sample::Measured`]:
//!   a new measurement of the plant at `t`; the observer folds in the
//!   velocity increment since the committed sample, minus the acceleration
//!   that the τ the plant really held over that step explains (`applied`,
//!   as the plant reports it; `None` assumes the controller's own
//!   committed τ, which is what the plant holds under Gauss–Seidel
//!   exchange). [`Sample::Held`]: no new measurement (the outputs at
//!   t_k + h after a step, before the master sets new inputs): nothing is
//!   measured, and the law is evaluated at `t` for the state predicted from
//!   the committed sample ([`Committed::predict`]); the reference and the
//!   filters move on to `t`.
//!
//! Nothing allocates.
use nalgebra::{Matrix4, Vector4, Vector6};
use serde::{Deserialize, Serialize};

use super::backstepping::{
    alpha1_dot, control_law, lyapunov, tracking_error, virtual_control, wrap_angle,
};
use super::filter::{CommandFilterParams, CommandFilterState};
use super::model::{f1, Nominal4, NominalDynamics};
use super::nominal::NominalModel;
use super::observer::{measure, EstimateLevel, ObserverParams, ObserverState};
use super::reference::{Reference, ReferenceParams, ReferenceSample};
use crate::physics::params::{each, finite, non_negative, not_nan, positive};
use crate::physics::{ParamError, PlantParams, State};

/// How α̇₁ is obtained.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
pub enum AlphaDotMode {
    /// 0: analytic derivative of α₁ along the model (eq 21).
    #[default]
    Analytic,
    /// 1: second-order command filter with compensated tracking error (eq 28).
    CommandFilter,
}

impl AlphaDotMode {
    /// Integer code: 0 analytic, 1 command filter.
    pub fn code(self) -> i32 {
        match self {
            AlphaDotMode::Analytic => 0,
            AlphaDotMode::CommandFilter => 1,
        }
    }

    /// Inverse of [`AlphaDotMode::code`]; `None` for an unknown code.
    pub fn from_code(code: i32) -> Option<Self> {
        match code {
            0 => Some(AlphaDotMode::Analytic),
            1 => Some(AlphaDotMode::CommandFilter),
            _ => None,
        }
    }
}

/// Backstepping gains k₁, k₂ of eq 17 and 21, 1/s. Paper: k₁ = k₂ = 10.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Gains {
    /// k₁ of α₁ = f₁⁻¹(−k₁e₁ + ẋ₁d) (eq 17).
    pub k1: f64,
    /// k₂ of u (eq 21).
    pub k2: f64,
}

impl Default for Gains {
    fn default() -> Self {
        Gains { k1: 10.0, k2: 10.0 }
    }
}

/// Gains of the roll/yaw PD regulator [`roll_yaw_pd`] (documented extension;
/// the 4-DOF design of eq 14 assumes φ = ψ = 0).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RollYawParams {
    /// k_p,φ, N·m/rad.
    pub kp_phi: f64,
    /// k_d,φ, N·m·s/rad.
    pub kd_phi: f64,
    /// k_p,ψ, N·m/rad.
    pub kp_psi: f64,
    /// k_d,ψ, N·m·s/rad.
    pub kd_psi: f64,
}

impl Default for RollYawParams {
    /// Sized on the default vehicle (I_x = 0.25 kg·m²; I_z = 16.5 kg·m² dry,
    /// about 40 kg·m² with the added inertia in water): roll 20 rad/s with
    /// ζ = 1 in air, stiff enough to hold the roll that a sway force induces
    /// through m z_G (ṗ ≈ 0.2 rad/s² per 2.5 N of Y with k_p = 0); yaw
    /// 3–5 rad/s, ζ 0.4–0.6.
    fn default() -> Self {
        RollYawParams {
            kp_phi: 100.0,
            kd_phi: 10.0,
            kp_psi: 400.0,
            kd_psi: 100.0,
        }
    }
}

/// Roll/yaw PD of [`RollYawParams`] (documented extension):
///
/// [K N]ᵀ = −Aᵀ diag(k_p,φ, k_p,ψ) [φ ψ]ᵀ − diag(k_d,φ, k_d,ψ) [p r]ᵀ,
/// A = [[cθ, sθ], [−sθ/cφ, cθ/cφ]],
///
/// where A is the (φ, ψ) × (p, r) block of T(η) in eq 2, so that
/// [φ̇ ψ̇]ᵀ = A [p r]ᵀ + (terms in q). The transpose maps the angle error into
/// body axes: at θ = 40° the body roll and yaw rates both move φ and ψ, and
/// a PD that paired φ with p and ψ with r would fight itself. For constant θ,
/// ½ωᵀIω + ½eᵀK_p e is a Lyapunov function (its derivative −ωᵀK_dω).
#[inline]
pub fn roll_yaw_pd(g: &RollYawParams, x: &State) -> (f64, f64) {
    let (phi, psi) = (wrap_angle(x[3]), wrap_angle(x[5]));
    let (st, ct) = x[4].sin_cos();
    let cf = x[3].cos().max(1e-3);
    let (ep, er) = (g.kp_phi * phi, g.kp_psi * psi);
    // Aᵀ [ep er] with A = [[cθ, sθ], [−sθ/cφ, cθ/cφ]].
    let k = -(ct * ep - st / cf * er) - g.kd_phi * x[9];
    let n = -(st * ep + ct / cf * er) - g.kd_psi * x[11];
    (k, n)
}

/// Optional symmetric output limits |τ_i| ≤ max_i. Default off.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct OutputLimits {
    /// Switch.
    pub enabled: bool,
    /// Limits on [X Y Z K M N], N and N·m (used only when enabled).
    pub max: Vector6<f64>,
}

impl Default for OutputLimits {
    fn default() -> Self {
        OutputLimits {
            enabled: false,
            max: Vector6::new(2000.0, 2000.0, 2000.0, 200.0, 2000.0, 200.0),
        }
    }
}

/// Every parameter of the controller. `Default` is the paper's controller
/// (k₁ = k₂ = 10, c = 50, first-order NDO, analytic α̇₁, eq 31 with
/// θ_d = 0.698 rad) on a nominal model equal to the default plant.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
pub struct ControllerParams {
    /// k₁, k₂.
    pub gains: Gains,
    /// α̇₁ mode.
    pub alpha_dot: AlphaDotMode,
    /// Command filter, used in command-filter mode.
    pub filter: CommandFilterParams,
    /// Disturbance observer.
    pub observer: ObserverParams,
    /// Roll/yaw PD.
    pub roll_yaw: RollYawParams,
    /// Output limits.
    pub limits: OutputLimits,
    /// Reference.
    pub reference: ReferenceParams,
    /// Parameters of the nominal model (the plant's parameter set; its wind,
    /// waves and synthetic load are ignored: the nominal model is calm
    /// water). Validated by [`PlantParams::validate`]; its errors are named
    /// `nominal.` followed by the plant's field path
    /// (`nominal.vehicle.mass`).
    pub nominal: PlantParams,
}

impl ControllerParams {
    /// Check every field: positive finite gains (k₂ > ½ so that
    /// K̃ = min(2k₁, 2k₂ − 1) of eq 29 is positive), c > 0, filter ω_n > 0 and
    /// ζ > 0, non-negative PD gains, positive limits when enabled (not NaN
    /// when disabled), a finite θ_d, and the nominal plant parameters. The
    /// error names the first value refused by its field path
    /// ([`ParamError`]): `gains.k2`, `limits.max[4]`, `nominal.vehicle.mass`.
    pub fn validate(&self) -> Result<(), ParamError> {
        positive("gains.k1", self.gains.k1)?;
        positive("gains.k2", self.gains.k2)?;
        if self.gains.k2 <= 0.5 {
            return Err(ParamError::new(
                "gains.k2",
                format!(
                    "must be > 0.5 (K̃ = min(2k1, 2k2 - 1) of eq 29 must be positive), got {}",
                    self.gains.k2
                ),
            ));
        }
        positive("observer.c", self.observer.c)?;
        positive("filter.omega", self.filter.omega)?;
        positive("filter.zeta", self.filter.zeta)?;
        non_negative("roll_yaw.kp_phi", self.roll_yaw.kp_phi)?;
        non_negative("roll_yaw.kd_phi", self.roll_yaw.kd_phi)?;
        non_negative("roll_yaw.kp_psi", self.roll_yaw.kp_psi)?;
        non_negative("roll_yaw.kd_psi", self.roll_yaw.kd_psi)?;
        // Limits switched off are not used; only a NaN among them is refused.
        let limit = if self.limits.enabled {
            positive
        } else {
            not_nan
        };
        each(limit, "limits.max", self.limits.max.as_slice())?;
        finite("reference.theta_d", self.reference.theta_d)?;
        self.nominal.validate().map_err(|e| e.within("nominal"))
    }
}

/// What the controller outputs at one sample.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
pub struct ControlOutput {
    /// τ = [X Y Z K M N], body frame, N and N·m: [X Y Z M] from eq 21/28,
    /// K and N from the roll/yaw PD, then the optional limits.
    pub tau: Vector6<f64>,
    /// d̂ on [X Y Z M], N and N·m: M₄ d̂_a with the acceleration-level
    /// observer (eq 23 with p = c·x₂, docs/design.md §8.5), the filtered force itself
    /// with the force-level one.
    pub disturbance_estimate: Vector4<f64>,
    /// x₁d = [x_d y_d z_d θ_d] (NED z).
    pub reference: Vector4<f64>,
    /// e₁ = x₁ − x₁d (eq 15).
    pub error: Vector4<f64>,
    /// V₂ = ½(e₁ᵀe₁ + e₂ᵀe₂) (eq 19); with the command filter
    /// ½(ṽ₁ᵀṽ₁ + e₂ᵀe₂), e₂ = x₂ − α₁^f (the function that decreases).
    pub lyapunov: f64,
}

/// Why a sample was refused.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ControlError {
    /// The sample time is before the committed one.
    TimeBeforeCommitted {
        /// Requested time, s.
        t: f64,
        /// Time of the committed sample, s.
        committed: f64,
    },
    /// The time, the measured state or the external reference is not finite.
    NotFinite,
    /// The sample's result (control, observer or filter state) is not
    /// finite, e.g. for a step too short or gains too large for f64; the
    /// sample is not committed.
    NonFiniteResult {
        /// Sample time, s.
        t: f64,
    },
    /// [`Controller::accept`] of a [`Pending`] sample evaluated before the
    /// controller last changed.
    Stale {
        /// Sample time, s.
        t: f64,
    },
}

/// A sample evaluated and checked by [`Controller::evaluate`] and not yet
/// accepted: its output, and what [`Controller::accept`] commits if the
/// controller has not changed since.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pending {
    committed: Committed,
    /// [`Controller`]'s `generation` at the evaluation.
    generation: u64,
}

impl Pending {
    /// The output of the sample.
    pub fn output(&self) -> &ControlOutput {
        &self.committed.output
    }

    /// The sample time, s.
    pub fn t(&self) -> f64 {
        self.committed.t
    }
}

impl std::fmt::Display for ControlError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            ControlError::TimeBeforeCommitted { t, committed } => {
                write!(
                    f,
                    "sample at t = {t} s is before the committed sample at {committed} s"
                )
            }
            ControlError::NotFinite => write!(f, "time, measured state or reference is not finite"),
            ControlError::NonFiniteResult { t } => write!(
                f,
                "the sample at t = {t} s gives a non-finite control or observer state \
                 (a step too short, or parameters too large for double precision)"
            ),
            ControlError::Stale { t } => write!(
                f,
                "the sample at t = {t} s was evaluated before the controller last changed \
                 (a commit or reset since): evaluate it again"
            ),
        }
    }
}

impl std::error::Error for ControlError {}

/// What the inputs given at a sample are (module doc, docs/controller.md
/// section 4).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Sample {
    /// A new measurement of the plant state at `t`. `applied` is the τ
    /// = [X Y Z K M N] that the plant held over the step that ended at `t`
    /// (as the plant reports it); `None` takes the controller's own
    /// committed τ, which the plant holds under Gauss–Seidel exchange
    /// ([`Sample::GAUSS_SEIDEL`]).
    Measured {
        /// τ held by the plant over the step that ended at `t`, if known.
        applied: Option<Vector6<f64>>,
    },
    /// No new measurement: the inputs are still those of the committed
    /// sample. The outputs are evaluated at `t` for the state predicted
    /// from it ([`Committed::predict`]; roll and yaw as given), with the
    /// reference, the command filter and the order-2 observer's
    /// extrapolation moved on to `t`, and nothing folded into the observer.
    Held,
}

impl Sample {
    /// A new measurement with the Gauss–Seidel assumption: the plant held
    /// the controller's own committed τ over the last step.
    pub const GAUSS_SEIDEL: Sample = Sample::Measured { applied: None };
}

/// The controller's memory between samples: everything the next sample's
/// observer measurement, state prediction and command-filter propagation
/// need.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Committed {
    /// Time of the committed sample, s.
    pub t: f64,
    /// Whether the sample was a new measurement ([`Sample::Measured`]).
    /// Only then is it the start of the next observer measurement; after a
    /// [`Sample::Held`] commit the next measured sample has no step to
    /// measure over and only starts a new one.
    pub measured: bool,
    /// x₁ = [x y z θ] the control law used: measured, or predicted for a
    /// held sample.
    pub x1: Vector4<f64>,
    /// x₂ = [u v w q], likewise.
    pub x2: Vector4<f64>,
    /// f₂ at (x₁, x₂) (eq 14).
    pub f2: Vector4<f64>,
    /// B = M₄⁻¹ at x₁.
    pub b: Matrix4<f64>,
    /// M₄ at x₁ (force-level observer).
    pub m4: Matrix4<f64>,
    /// d̂_a, the disturbance acceleration estimate the law used.
    pub d_a_hat: Vector4<f64>,
    /// α₁ at `t` (held over the next step by the command filter).
    pub alpha1: Vector4<f64>,
    /// Observer state after the measurement at `t`.
    pub observer: ObserverState,
    /// Command filter and ξ at `t`.
    pub filter: CommandFilterState,
    /// The output at `t` (its τ is the control the controller holds over
    /// the next step, and the Gauss–Seidel assumption of [`Sample`]).
    pub output: ControlOutput,
}

impl Committed {
    /// Whether every number of the sample is finite (what is committed must
    /// be, so that no later output inherits a NaN).
    pub fn is_finite(&self) -> bool {
        let o = &self.output;
        let f = &self.filter;
        let ob = &self.observer;
        [
            self.x1.as_slice(),
            self.x2.as_slice(),
            self.f2.as_slice(),
            self.b.as_slice(),
            self.m4.as_slice(),
            self.d_a_hat.as_slice(),
            self.alpha1.as_slice(),
            ob.d.as_slice(),
            ob.d_rate.as_slice(),
            f.alpha_f.as_slice(),
            f.alpha_f_dot.as_slice(),
            f.xi.as_slice(),
            o.tau.as_slice(),
            o.disturbance_estimate.as_slice(),
            o.reference.as_slice(),
            o.error.as_slice(),
        ]
        .iter()
        .all(|v| v.iter().all(|x| x.is_finite()))
            && [self.t, ob.t_meas, o.lyapunov]
                .iter()
                .all(|x| x.is_finite())
    }

    /// The state predicted at `t` from this sample (docs/controller.md
    /// section 4, "Held outputs"): over Δ = t − t_c with the τ held and the
    /// estimated disturbance, x̂₂ = x₂ + Δ(f₂ + B u + d̂_a) and
    /// x̂₁ = x₁ + Δ f₁(θ̄) ½(x₂ + x̂₂), θ̄ = θ + ¼Δ(q + q̂) the mid-step pitch.
    /// Local error O(Δ²) in x₂, O(Δ³) in x₁.
    pub fn predict(&self, t: f64) -> (Vector4<f64>, Vector4<f64>) {
        let dt = t - self.t;
        let u = tau4(&self.output.tau);
        let x2 = self.x2 + (self.f2 + self.b * u + self.d_a_hat) * dt;
        let mean = (self.x2 + x2) * 0.5;
        let theta_mid = self.x1[3] + 0.5 * dt * mean[3];
        let x1 = self.x1 + f1(theta_mid) * mean * dt;
        (x1, x2)
    }
}

/// The backstepping trajectory-tracking controller with disturbance observer
/// (eq 14–31), generic over its nominal model (default: the plant physics in
/// calm water, [`NominalModel`]).
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Controller<N = NominalModel> {
    params: ControllerParams,
    model: N,
    reference: Reference,
    committed: Option<Committed>,
    /// +1: the Lyapunov-consistent coupling −f₁ᵀe₁ (docs/design.md §8.4). −1 only through
    /// [`Controller::flip_coupling_sign_for_test`].
    coupling_sign: f64,
    /// Held samples are evaluated for the predicted state (always, but for
    /// [`Controller::hold_stale_state_for_test`]).
    predict_held: bool,
    /// Raised by everything that changes what an evaluation depends on
    /// besides its inputs (a commit, a reset, the test switches): a
    /// [`Pending`] sample of another generation is stale. Not part of the
    /// state (a deserialized controller has no pending samples).
    #[serde(skip)]
    generation: u64,
}

impl Controller<NominalModel> {
    /// A controller whose nominal model is built from `params.nominal` (calm
    /// water). Fails on invalid parameters, naming the field.
    pub fn new(params: ControllerParams) -> Result<Self, ParamError> {
        params.validate()?;
        let model = NominalModel::new(&params.nominal).map_err(|e| e.within("nominal"))?;
        Ok(Self::assemble(params, model))
    }
}

/// [X Y Z M] of τ = [X Y Z K M N]: the channels of the 4-DOF model.
fn tau4(tau: &Vector6<f64>) -> Vector4<f64> {
    Vector4::new(tau[0], tau[1], tau[2], tau[4])
}

impl<N: NominalDynamics> Controller<N> {
    /// A controller on a caller-supplied nominal model (`params.nominal` is
    /// still validated but not used to build the model).
    pub fn with_model(params: ControllerParams, model: N) -> Result<Self, ParamError> {
        params.validate()?;
        Ok(Self::assemble(params, model))
    }

    fn assemble(params: ControllerParams, model: N) -> Self {
        let reference = Reference::new(params.reference);
        Controller {
            params,
            model,
            reference,
            committed: None,
            coupling_sign: 1.0,
            predict_held: true,
            generation: 0,
        }
    }

    /// The parameters.
    pub fn params(&self) -> &ControllerParams {
        &self.params
    }

    /// The nominal model.
    pub fn model(&self) -> &N {
        &self.model
    }

    /// The last committed sample, if any (its `output.tau` is the control
    /// the controller computed for it).
    pub fn committed(&self) -> Option<&Committed> {
        self.committed.as_ref()
    }

    /// Forget every sample: the next one outputs d̂ = 0 and starts the
    /// command filter at rest; the one after it warm-starts the observer
    /// from its first measurement ([`super::observer`], "Warm start").
    pub fn reset(&mut self) {
        self.committed = None;
        self.generation += 1;
    }

    /// Replace the sign of the coupling term by the +f₁ᵀe₁ of the paper's
    /// eq 21 typo (docs/design.md §8.4). Only for the test that shows that this law
    /// violates the Lyapunov decrease; never use it otherwise.
    #[doc(hidden)]
    pub fn flip_coupling_sign_for_test(&mut self) {
        self.coupling_sign = -self.coupling_sign;
        self.generation += 1;
    }

    /// Evaluate [`Sample::Held`] samples for the state as given instead of
    /// the state predicted from the committed sample. Only for the test that
    /// measures what the prediction is for (docs/controller.md section 4);
    /// never use it otherwise.
    #[doc(hidden)]
    pub fn hold_stale_state_for_test(&mut self) {
        self.predict_held = false;
        self.generation += 1;
    }

    /// The control and the other outputs at time `t` for the state
    /// `measured` (12-vector [x y z φ θ ψ u v w p q r]), the external
    /// reference `external` (ignored with the built-in reference) and what
    /// `sample` says of them. Pure: see the module doc. A `t` at or before
    /// the committed sample measures nothing and uses the committed
    /// observer and filter states as they are.
    pub fn output(
        &self,
        t: f64,
        measured: &State,
        external: &ReferenceSample,
        sample: Sample,
    ) -> ControlOutput {
        self.compute(t, measured, external, sample).output
    }

    /// Accept the sample at `t` (module doc) and return its output. Refuses
    /// a time before the committed sample and non-finite inputs (state,
    /// reference, applied τ), leaving the controller as it was. A second
    /// commit at the same `t` replaces the output but does not measure
    /// again. [`Controller::evaluate`] then [`Controller::accept`].
    pub fn commit(
        &mut self,
        t: f64,
        measured: &State,
        external: &ReferenceSample,
        sample: Sample,
    ) -> Result<ControlOutput, ControlError> {
        let pending = self.evaluate(t, measured, external, sample)?;
        self.accept(&pending)
    }

    /// The sample [`Controller::commit`] would accept, evaluated and
    /// checked (the same refusals) but not accepted: the controller does
    /// not change. Its [`Pending::output`] is [`Controller::output`]'s.
    pub fn evaluate(
        &self,
        t: f64,
        measured: &State,
        external: &ReferenceSample,
        sample: Sample,
    ) -> Result<Pending, ControlError> {
        let applied = match &sample {
            Sample::Measured { applied: Some(a) } => a.as_slice(),
            _ => &[],
        };
        if !t.is_finite()
            || measured
                .iter()
                .chain(external.x1d.iter())
                .chain(external.dx1d.iter())
                .chain(external.ddx1d.iter())
                .chain(applied)
                .any(|v| !v.is_finite())
        {
            return Err(ControlError::NotFinite);
        }
        if let Some(c) = &self.committed {
            if t < c.t {
                return Err(ControlError::TimeBeforeCommitted { t, committed: c.t });
            }
        }
        let c = self.compute(t, measured, external, sample);
        if !c.is_finite() {
            return Err(ControlError::NonFiniteResult { t });
        }
        Ok(Pending {
            committed: c,
            generation: self.generation,
        })
    }

    /// Accept a sample [`Controller::evaluate`] gave, and return its
    /// output: what [`Controller::commit`] of the same inputs does, without
    /// computing it again. Refuses ([`ControlError::Stale`]) a sample
    /// evaluated before the controller last changed (a commit or a reset
    /// since), leaving the controller as it was. A sample belongs to the
    /// controller that evaluated it: one evaluated by a clone that has
    /// since made as many changes is not told apart.
    pub fn accept(&mut self, pending: &Pending) -> Result<ControlOutput, ControlError> {
        if pending.generation != self.generation {
            return Err(ControlError::Stale { t: pending.t() });
        }
        self.committed = Some(pending.committed);
        self.generation += 1;
        Ok(pending.committed.output)
    }

    /// The observer's measurement over the step from the committed sample
    /// `c` to `t` (x₂ and the nominal terms `nom` at `t`), with `u` the τ
    /// the plant held over it: d_meas of [`measure`] with a = f₂ + B u at
    /// both ends, weighted by the step's mean M₄ at force level.
    fn measurement(
        &self,
        c: &Committed,
        t: f64,
        x2: &Vector4<f64>,
        nom: &Nominal4,
        u: &Vector4<f64>,
    ) -> Vector4<f64> {
        let a_start = c.f2 + c.b * u;
        let a_end = nom.f2 + nom.b * u;
        let d_meas = measure(t - c.t, &c.x2, x2, &a_start, &a_end);
        match self.params.observer.level {
            EstimateLevel::Acceleration => d_meas,
            EstimateLevel::Force => (c.m4 + nom.m4) * d_meas * 0.5,
        }
    }

    /// The whole computation of one sample, without side effects.
    fn compute(&self, t: f64, x: &State, external: &ReferenceSample, sample: Sample) -> Committed {
        let p = &self.params;
        let (k1, k2) = (p.gains.k1, p.gains.k2);
        // The committed sample this one follows, if it is earlier.
        let prev = self.committed.as_ref().filter(|c| t > c.t);
        // The state the law uses: the measured one, or for a held sample
        // the state predicted from the committed one (roll and yaw, outside
        // the 4-DOF model, held).
        let mut x = *x;
        let (x1, x2) = match (sample, prev) {
            (Sample::Held, Some(c)) if self.predict_held => {
                let (x1, x2) = c.predict(t);
                for (i, j) in [(0, 0), (1, 1), (2, 2), (3, 4)] {
                    x[j] = x1[i];
                    x[6 + j] = x2[i];
                }
                (x1, x2)
            }
            _ => (
                Vector4::new(x[0], x[1], x[2], x[4]),
                Vector4::new(x[6], x[7], x[8], x[10]),
            ),
        };
        let theta = x1[3];
        let nom = self.model.terms(t, &x1, &x2);

        // Reference, step 1 (eq 15-17).
        let r = self.reference.sample(t, external);
        let e1 = tracking_error(&x1, &r.x1d);
        let alpha1 = virtual_control(k1, theta, &e1, &r.dx1d);

        // Observer: fold in the step since the committed sample, if this
        // sample is a new measurement and the committed one was too.
        let observer = match (prev, self.committed.as_ref()) {
            (Some(c), _) => match sample {
                Sample::Measured { applied } if c.measured => {
                    let u = tau4(&applied.unwrap_or(c.output.tau));
                    let d_meas = self.measurement(c, t, &x2, &nom, &u);
                    p.observer.update(&c.observer, t, t - c.t, &d_meas)
                }
                _ => c.observer,
            },
            (None, Some(c)) => c.observer,
            (None, None) => ObserverState::zero(t),
        };
        let (d_a_hat, d_hat) = match p.observer.level {
            EstimateLevel::Acceleration => {
                let da = p.observer.estimate(&observer, t);
                (da, nom.m4 * da)
            }
            EstimateLevel::Force => {
                let d = p.observer.estimate(&observer, t);
                (nom.b * d, d)
            }
        };

        // Command filter and ξ at t.
        let filter = match (prev, self.committed.as_ref()) {
            (Some(c), _) => p
                .filter
                .propagate(&c.filter, &c.alpha1, c.x1[3], k1, t - c.t),
            (None, Some(c)) => c.filter,
            (None, None) => CommandFilterState::at_rest(&alpha1),
        };

        // Step 2 (eq 19-21 or eq 28).
        let (e2, a1dot, coupling_err, v) = match p.alpha_dot {
            AlphaDotMode::Analytic => {
                let e2 = x2 - alpha1;
                let ad = alpha1_dot(k1, theta, &x2, &e1, &r.dx1d, &r.ddx1d);
                (e2, ad, e1, lyapunov(&e1, &e2))
            }
            AlphaDotMode::CommandFilter => {
                let e2 = x2 - filter.alpha_f;
                let v1 = e1 - filter.xi;
                (e2, filter.alpha_f_dot, v1, lyapunov(&v1, &e2))
            }
        };
        let u4 = control_law(
            &nom.m4,
            &nom.f2,
            k2,
            theta,
            &e2,
            &a1dot,
            &d_a_hat,
            &coupling_err,
            self.coupling_sign,
        );

        // Roll/yaw PD (extension) and limits.
        let (k_roll, n_yaw) = roll_yaw_pd(&p.roll_yaw, &x);
        let mut tau = Vector6::new(u4[0], u4[1], u4[2], k_roll, u4[3], n_yaw);
        if p.limits.enabled {
            for i in 0..6 {
                tau[i] = tau[i].clamp(-p.limits.max[i], p.limits.max[i]);
            }
        }

        Committed {
            t,
            measured: matches!(sample, Sample::Measured { .. }),
            x1,
            x2,
            f2: nom.f2,
            b: nom.b,
            m4: nom.m4,
            d_a_hat,
            alpha1,
            observer,
            filter,
            output: ControlOutput {
                tau,
                disturbance_estimate: d_hat,
                reference: r.x1d,
                error: e1,
                lyapunov: v,
            },
        }
    }
}
