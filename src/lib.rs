//! The unmanned aerial-aquatic vehicle of Cao et al., "Trajectory-Following
//! Control of an Unmanned Aerial-Aquatic Vehicle under Complex Coupling
//! Interferences", J. Mar. Sci. Eng. 2024, 12(1), 60, for FMI co-simulation.
//! Equation numbers "(eq N)" are the paper's.
//!
//! - [`physics`]: the 6-DOF plant and its disturbances (the `UaavPlant` FMU);
//! - [`control`]: backstepping and disturbance observers (`UaavController`);
//! - [`interface`]: the FMI side both FMUs share: the variable names that
//!   wire the two (docs/design.md §5) and the physics ↔ FMI mapping of the
//!   parameters;
//! - with the `cli` feature: [`master`] (co-simulation of an SSP package),
//!   [`report`] (metrics and figures), [`paper`] (the main job) and
//!   [`bench`] (what the FMUs cost beyond their physics).
//!
//! What may not live here: FMI export code (that is `fmi2-export` and the
//! FMU crates under `fmus/`), and, without the `cli` feature, anything that
//! does I/O or pulls a dependency the FMUs do not need: the FMU crates
//! depend on this crate with `default-features = false`.

#[cfg(feature = "cli")]
pub mod bench;
pub mod control;
pub mod interface;
#[cfg(feature = "cli")]
pub mod master;
#[cfg(feature = "cli")]
pub mod paper;
pub mod physics;
#[cfg(feature = "cli")]
pub mod report;
#[cfg(feature = "cli")]
pub mod swap;
