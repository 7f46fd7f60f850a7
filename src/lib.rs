//! Physics (and, later, control) of the unmanned aerial-aquatic vehicle of
//! Cao et al., "Trajectory-Following Control of an Unmanned Aerial-Aquatic
//! Vehicle under Complex Coupling Interferences", J. Mar. Sci. Eng. 2024,
//! 12(1), 60. Equation numbers "(eq N)" are the paper's.

pub mod control;
pub mod interface;
#[cfg(feature = "cli")]
pub mod master;
pub mod physics;
#[cfg(feature = "cli")]
pub mod report;
