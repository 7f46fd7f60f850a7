//! The 4-DOF control model of eq 14 and the reduction that produces it from
//! the 6-DOF vehicle model.
//!
//! eq 14: ẋ₁ = f₁(x₁) x₂, ẋ₂ = f₂(x₁, x₂) + B u + d, y = x₁, with
//! x₁ = [x y z θ] (η indices 0, 1, 2, 4) and x₂ = [u v w q] (ν indices 0, 1,
//! 2, 4), under the paper's assumption φ = ψ = 0, p = r = 0.
//!
//! Reduction used here (documented in docs/controller.md):
//! - f₁(x₁) is J(η) of eq 2 at φ = ψ = 0, restricted to these rows and
//!   columns. With R = Rz(ψ)Rx(φ)Ry(θ) the linear block is Ry(θ) and the
//!   angular block gives θ̇ = q, so f₁ is orthogonal and f₁⁻¹ = f₁ᵀ.
//! - The 6-DOF kinetics M(η, t) ν̇ = τ + τ_dist + g(t, η, ν) (g = every
//!   force except the control and the disturbance: Coriolis, damping,
//!   restoring, lift) are evaluated at the projected state (φ = ψ = p = r = 0,
//!   x₁ and x₂ as measured). Rows X, Y, Z, M are kept and the ṗ, ṙ columns
//!   are dropped: M₄ ẋ₂ = u + d₄ + g₄, hence B = M₄⁻¹ and f₂ = B g₄. The
//!   dropped coupling M_{4,[p r]}[ṗ ṙ] is part of what the observer
//!   estimates when roll or yaw move.
use nalgebra::{Matrix4, Vector4};

/// f₁(θ) of eq 14: the kinematic transform J(η) of eq 2 at φ = ψ = 0,
/// restricted to x₁ = [x y z θ] and x₂ = [u v w q]:
///
/// ```text
///        [  cθ  0  sθ  0 ]
/// f₁  =  [   0  1   0  0 ]      ẋ = cθ u + sθ w,  ẏ = v,
///        [ −sθ  0  cθ  0 ]      ż = −sθ u + cθ w, θ̇ = q.
///        [   0  0   0  1 ]
/// ```
#[inline]
pub fn f1(theta: f64) -> Matrix4<f64> {
    let (s, c) = theta.sin_cos();
    #[rustfmt::skip]
    let m = Matrix4::new(
        c, 0.0, s, 0.0,
        0.0, 1.0, 0.0, 0.0,
        -s, 0.0, c, 0.0,
        0.0, 0.0, 0.0, 1.0,
    );
    m
}

/// ∂f₁/∂θ, so that ḟ₁ = q ∂f₁/∂θ (θ̇ = q in eq 14):
///
/// ```text
///            [ −sθ  0   cθ  0 ]
/// ∂f₁/∂θ  =  [   0  0    0  0 ]
///            [ −cθ  0  −sθ  0 ]
///            [   0  0    0  0 ]
/// ```
#[inline]
pub fn f1_dtheta(theta: f64) -> Matrix4<f64> {
    let (s, c) = theta.sin_cos();
    #[rustfmt::skip]
    let m = Matrix4::new(
        -s, 0.0, c, 0.0,
        0.0, 0.0, 0.0, 0.0,
        -c, 0.0, -s, 0.0,
        0.0, 0.0, 0.0, 0.0,
    );
    m
}

/// The model-dependent terms of eq 14 at one state: f₂, B and the 4×4 mass
/// submatrix M₄ = B⁻¹ (rigid body + added mass at the current pose).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Nominal4 {
    /// f₂(x₁, x₂) = B g₄ (eq 14), m/s², rad/s².
    pub f2: Vector4<f64>,
    /// B = M₄⁻¹ (eq 14).
    pub b: Matrix4<f64>,
    /// M₄, rows and columns [X Y Z M] of M_RB + M_A (eq 4 plus added mass).
    pub m4: Matrix4<f64>,
}

/// A model that provides the terms of eq 14. [`crate::control::NominalModel`]
/// implements it from the plant physics; tests may implement it with a simple
/// model. Implementations must not allocate.
pub trait NominalDynamics {
    /// f₂, B and M₄ of eq 14 at time `t` (s) and state x₁ = [x y z θ],
    /// x₂ = [u v w q], with φ = ψ = p = r = 0.
    fn terms(&self, t: f64, x1: &Vector4<f64>, x2: &Vector4<f64>) -> Nominal4;
}

/// Inverse of a mass submatrix: Cholesky (M₄ is symmetric positive definite
/// for a valid vehicle), falling back to LU; the identity if both fail (only
/// for an invalid model, which parameter validation rejects).
pub fn invert_mass(m4: &Matrix4<f64>) -> Matrix4<f64> {
    if let Some(ch) = m4.cholesky() {
        return ch.inverse();
    }
    m4.try_inverse().unwrap_or_else(Matrix4::identity)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn f1_is_orthogonal_and_its_derivative_is_right() {
        for k in 0..12 {
            let th = -1.5 + 0.27 * k as f64;
            let f = f1(th);
            assert!((f.transpose() * f - Matrix4::identity()).amax() < 1e-14);
            let eps = 1e-6;
            let d = (f1(th + eps) - f1(th - eps)) / (2.0 * eps);
            assert!((d - f1_dtheta(th)).amax() < 1e-9);
        }
    }
}
