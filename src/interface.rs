//! The FMI interface contract between the plant and the controller (SPEC 5):
//! the names a third-party plant or controller must offer to be wired in.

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

/// `(from component, from variable, to component, to variable)` of every
/// connection of the closed loop: the plant's state into the controller of
/// the same names, the controller's τ into the plant.
pub fn closed_loop_connections(
    plant: &'static str,
    controller: &'static str,
) -> impl Iterator<Item = (&'static str, &'static str, &'static str, &'static str)> {
    STATE
        .iter()
        .map(move |v| (plant, *v, controller, *v))
        .chain(TAU.iter().map(move |v| (controller, *v, plant, *v)))
}
