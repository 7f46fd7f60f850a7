//! Trajectory-tracking control of the UAAV (docs/design.md §4): the reference of
//! eq 31, the 4-DOF model of eq 14 built from the plant physics, backstepping
//! (eq 15–22) with analytic or command-filtered α̇₁ (eq 28), the nonlinear
//! disturbance observer (eq 23–27, p = c·x₂, filtering at force level by
//! default), sampled and warm-started, and a roll/yaw PD regulator. See docs/controller.md.
#![deny(missing_docs)]
//!
//! What lives here is the control law and its sampling contract
//! ([`Controller`]), on plain Rust parameter structs. Nothing here knows FMI
//! (no FMI types, no FMI variable names: a rejected parameter is named by
//! its Rust field path, see [`ParamError`](crate::physics::ParamError)),
//! does I/O or runs a co-simulation master; the `UaavController` FMU wraps
//! it, with the FMI names of [`crate::interface`].
//!
//! - [`reference`](mod@reference): eq 31 (heights → NED) or an external reference.
//! - [`model`]: f₁ of eq 14, the [`NominalDynamics`] trait (f₂, B, M₄).
//! - [`nominal`]: [`NominalModel`], the plant physics in calm water.
//! - [`backstepping`]: e₁, α₁, α̇₁, u, V₂ (eq 15–22, 28).
//! - [`observer`]: the sampled first- and second-order observers.
//! - [`filter`]: the second-order command filter and ξ (eq 28).
//! - [`controller`]: [`Controller`], its parameters and outputs.

pub mod backstepping;
pub mod controller;
pub mod filter;
pub mod model;
pub mod nominal;
pub mod observer;
pub mod reference;

pub use controller::{
    AlphaDotMode, Committed, ControlError, ControlOutput, Controller, ControllerParams, Gains,
    OutputLimits, Pending, RollYawParams, Sample,
};
pub use filter::{CommandFilterParams, CommandFilterState};
pub use model::{f1, Nominal4, NominalDynamics};
pub use nominal::NominalModel;
pub use observer::{EstimateLevel, ObserverOrder, ObserverParams, ObserverState};
pub use reference::{Reference, ReferenceMode, ReferenceParams, ReferenceSample};
