//! Plant physics: the 6-DOF rigid body crossing the air-water interface, and
//! its disturbance loads (docs/design.md §3).
//!
//! What lives here is the model and only the model: parameters as plain
//! Rust structs, the equations of the paper and the integrator. Nothing
//! here knows FMI (no FMI types, no FMI variable names: a rejected
//! parameter is named by its Rust field path, see [`ParamError`]), does
//! I/O or runs a co-simulation master. The FMU crates wrap it, with the
//! FMI names and the field-path mapping of [`crate::interface`].
//!
//! - [`kinematics`]: J(η) of eq 1, 2 (order Rz·Rx·Ry).
//! - [`rigid_body`]: M_RB, C_RB of eq 4, 5; the Kirchhoff `m2c` form.
//! - [`geometry`]: hull slices and wing strips, exact wetted fractions.
//! - [`hydro`]: added mass, damping, wing lift/drag, restoring g(η).
//! - [`params`]: [`PlantParams`] and its validation.
//! - [`integrator`]: Dormand-Prince 5(4), allocation-free.
//! - [`plant`]: [`Plant`], the right-hand side and the step.
//! - [`disturbance`]: synthetic (eq 30), wind (eq 6), waves (eq 7-11).

pub mod disturbance;
pub mod geometry;
pub mod hydro;
pub mod integrator;
pub mod kinematics;
pub mod params;
pub mod plant;
pub mod rigid_body;

pub use integrator::{PhysicsError, StepReport};
pub use params::{
    EnvironmentParams, InitialState, Numerics, ParamError, PlantParams, SyntheticParams,
    VehicleParams,
};
pub use plant::{Diagnosis, Evaluation, Phase, Plant, State};
