//! Plant physics: the 6-DOF rigid body crossing the air-water interface, and
//! its disturbance loads (SPEC section 3).

pub mod disturbance;
