//! The FMI side that both FMUs share: everything here is about FMI names,
//! nothing about how the vehicle moves or is controlled.
//!
//! - The interface contract between the plant and the controller
//!   (docs/design.md §5): the variable names a third-party plant or
//!   controller must offer to be wired in ([`STATE`], [`TAU`],
//!   [`APPLIED_TAU`], [`closed_loop_connections`]), the model identifiers
//!   and what both documentation pages say about the package.
//! - [`declaration`]: the physics ↔ FMI mapping, i.e. the vehicle
//!   parameters of [`crate::physics`] as FMI variables and the table from a
//!   Rust field path (what a [`ParamError`](crate::physics::ParamError)
//!   names) to the FMI variable name.
//!
//! [`crate::physics`] and [`crate::control`] do not depend on this module.

pub mod declaration;

/// Plant outputs = controller inputs: η then ν, as FMI variable names.
pub const STATE: [&str; 12] = [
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
];

/// Controller outputs = plant inputs: τ = [X Y Z K M N].
pub const TAU: [&str; 6] = ["tau.X", "tau.Y", "tau.Z", "tau.K", "tau.M", "tau.N"];

/// Plant outputs = controller inputs: the τ the plant held over the step
/// that ended at the communication point, [X Y Z K M N]. The controller's
/// observer needs it to know which τ acted over the step it measures: its
/// own latest output under Gauss–Seidel exchange, the one before under
/// parallel (Jacobi) exchange, a saturated or filtered one for a plant
/// with actuator dynamics.
pub const APPLIED_TAU: [&str; 6] = [
    "appliedTau.X",
    "appliedTau.Y",
    "appliedTau.Z",
    "appliedTau.K",
    "appliedTau.M",
    "appliedTau.N",
];

/// `(from component, from variable, to component, to variable)` of every
/// connection of the closed loop: the plant's state and applied τ into the
/// controller inputs of the same names, the controller's τ into the plant.
pub fn closed_loop_connections(
    plant: &'static str,
    controller: &'static str,
) -> impl Iterator<Item = (&'static str, &'static str, &'static str, &'static str)> {
    STATE
        .iter()
        .chain(APPLIED_TAU.iter())
        .map(move |v| (plant, *v, controller, *v))
        .chain(TAU.iter().map(move |v| (controller, *v, plant, *v)))
}

/// True for a connection the closed loop can do without: the plant's
/// `appliedTau.*` into the controller's (without them the controller
/// measures each step with its own latest τ, which is what the plant held
/// under Gauss–Seidel exchange, but not under parallel exchange or for a
/// plant whose actuators saturate).
pub fn optional_connection(from: &str, to: &str) -> bool {
    APPLIED_TAU.contains(&from) && from == to
}

/// modelIdentifier of the plant FMU (`fmus/uaav-plant`).
pub const PLANT_MODEL: &str = "UaavPlant";
/// modelIdentifier of the controller FMU (`fmus/uaav-controller`).
pub const CONTROLLER_MODEL: &str = "UaavController";

/// The closed loop between the two FMUs as (from model, output, to model,
/// input, optional) rows: [`closed_loop_connections`] of [`PLANT_MODEL`]
/// and [`CONTROLLER_MODEL`], each marked by [`optional_connection`] (what
/// each FMU's documentation page lists).
pub fn closed_loop_wiring(
) -> impl Iterator<Item = (&'static str, &'static str, &'static str, &'static str, bool)> {
    closed_loop_connections(PLANT_MODEL, CONTROLLER_MODEL)
        .map(|(a, o, b, i)| (a, o, b, i, optional_connection(o, i)))
}

/// What both FMUs' documentation pages say about the package: the licence
/// texts fmu-build packs into the FMU (relative to `documentation/`, the
/// files the `license` attribute names), where the FMU comes from, and the
/// platforms of its binaries. fmu-build links the shipped libraries against
/// glibc 2.17 (cargo-zigbuild, target `x86_64-unknown-linux-gnu.2.17`), so
/// the newest glibc symbol version they need is at most 2.17 (`objdump -T
/// target/x86_64-unknown-linux-gnu/dist/libuaav_plant.so | grep -o
/// 'GLIBC_[0-9.]*' | sort -V | tail -1`, the same for the controller);
/// tests/fmpy/test_documentation.py checks the packed libraries against it.
pub mod package {
    /// The licence texts, relative to `documentation/`.
    pub const LICENSE_FILES: [&str; 2] = ["licenses/LICENSE-MIT", "licenses/LICENSE-APACHE"];
    /// Where the FMU comes from (there is no public address yet), as HTML.
    pub const PROJECT_HTML: &str = "the uaav-fmu repository: start at its \
        <code>README.md</code>; its <code>CHANGELOG.md</code> lists the versions";
    /// The platforms of the binaries, as HTML.
    pub const PLATFORMS_HTML: &str = "<code>linux64</code> only: x86-64 Linux with glibc \
        2.17 or newer (RHEL/CentOS 7 and later, Rocky/Alma Linux 8+, Ubuntu 14.04+, \
        Debian 8+, SLES 12+); no sources, no other platform";
}
