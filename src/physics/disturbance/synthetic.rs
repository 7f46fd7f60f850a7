//! Synthetic disturbance of eq 30: the "combined wind and wave loads" that the
//! paper's figures 4-8 use, as prescribed functions of time.
use nalgebra::Vector6;
use std::f64::consts::PI;

/// eq 30 at time `t` (s), every component multiplied by `scale`, as the body
/// generalized force [X Y Z K M N] (N, N·m):
///
/// - X = 5 sin(2πt) + 2.5 cos(πt)
/// - Y = 2.5 cos(2πt) + 0.5 sin(πt)
/// - Z = 0.04 sin(3πt) + 0.02 cos(0.5πt)
/// - K = 0
/// - M = 1.5 sin(πt) + 0.25 cos(0.5πt)  (the paper's τ_disturb^theta)
/// - N = 0
pub fn eq30(t: f64, scale: f64) -> Vector6<f64> {
    let x = 5.0 * (2.0 * PI * t).sin() + 2.5 * (PI * t).cos();
    let y = 2.5 * (2.0 * PI * t).cos() + 0.5 * (PI * t).sin();
    let z = 0.04 * (3.0 * PI * t).sin() + 0.02 * (0.5 * PI * t).cos();
    let m = 1.5 * (PI * t).sin() + 0.25 * (0.5 * PI * t).cos();
    Vector6::new(x, y, z, 0.0, m, 0.0) * scale
}
