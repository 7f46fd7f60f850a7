//! Wind load of eq 6: quadratic drag of the relative air velocity at the
//! centre of wind pressure, per body axis, on the emerged part of the vehicle.
use nalgebra::{Matrix3, Vector3, Vector6};
use serde::{Deserialize, Serialize};

/// Parameters of the wind model (eq 6).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct WindParams {
    /// Switch: a disabled wind gives a zero load.
    pub enabled: bool,
    /// Wind velocity v_w in the earth (NED) frame, m/s (the velocity of the
    /// air, i.e. the direction the wind blows towards).
    pub velocity: Vector3<f64>,
    /// C_d,wind per body axis, N·s²/m².
    pub drag: Vector3<f64>,
    /// Centre of wind pressure r_wp in body axes from the body origin, m.
    pub r_wp: Vector3<f64>,
}

/// Relative velocity of the vehicle with respect to the air at the centre of
/// wind pressure, in body axes (eq 6): v_r = (ν₁ + ν₂ × r_wp) − Rᵀ v_w, with
/// ν₁ = [u v w], ν₂ = [p q r] and R = `r_bn` (body → NED, eq 2).
pub fn relative_velocity(p: &WindParams, nu: &Vector6<f64>, r_bn: &Matrix3<f64>) -> Vector3<f64> {
    let nu1 = Vector3::new(nu[0], nu[1], nu[2]);
    let nu2 = Vector3::new(nu[3], nu[4], nu[5]);
    nu1 + nu2.cross(&p.r_wp) - r_bn.transpose() * p.velocity
}

/// eq 6 scaled by the emerged fraction `emerged` (clamped to [0, 1]):
///
/// f = −sign(v_r) ⊙ C_d,wind ⊙ v_r² = −C_d,wind ⊙ v_r ⊙ |v_r| (per body axis),
/// τ = r_wp × f, returned as [f; τ] = [X Y Z K M N] in body axes about the
/// body origin, times `emerged`. `nu` is [u v w p q r]; `r_bn` rotates body
/// vectors into NED (R of eq 2); v_r is [`relative_velocity`]. Zero when the
/// wind is disabled.
pub fn load(p: &WindParams, nu: &Vector6<f64>, r_bn: &Matrix3<f64>, emerged: f64) -> Vector6<f64> {
    if !p.enabled {
        return Vector6::zeros();
    }
    let s = emerged.clamp(0.0, 1.0);
    let vr = relative_velocity(p, nu, r_bn);
    let f = -p.drag.component_mul(&vr.component_mul(&vr.abs())) * s;
    let m = p.r_wp.cross(&f);
    Vector6::new(f.x, f.y, f.z, m.x, m.y, m.z)
}
