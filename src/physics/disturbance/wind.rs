//! Wind load of eq 6. SKELETON: bodies to be written.
use nalgebra::{Matrix3, Vector3, Vector6};
use serde::{Deserialize, Serialize};

/// Parameters of the wind model (eq 6).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct WindParams {
    pub enabled: bool,
    /// Wind velocity in the earth (NED) frame, m/s.
    pub velocity: Vector3<f64>,
    /// C_d,wind per body axis, N·s²/m².
    pub drag: Vector3<f64>,
    /// Centre of wind pressure r_wp in body axes from the body origin, m.
    pub r_wp: Vector3<f64>,
}

/// eq 6 scaled by the emerged fraction `emerged` ∈ [0, 1]. `nu` is [u v w p q r],
/// `r_bn` rotates body vectors into NED (R of eq 2).
pub fn load(p: &WindParams, nu: &Vector6<f64>, r_bn: &Matrix3<f64>, emerged: f64) -> Vector6<f64> {
    let _ = (p, nu, r_bn, emerged);
    unimplemented!("disturbance::wind::load")
}
