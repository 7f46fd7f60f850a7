//! Backstepping algebra of eq 15–22 and eq 28, as pure functions of the
//! current sample.
//!
//! Step 1 (eq 15–17): e₁ = x₁ − x₁d, α₁ = f₁⁻¹(−k₁e₁ + ẋ₁d) (f₁⁻¹ = f₁ᵀ).
//! Step 2 (eq 19–21): e₂ = x₂ − α₁ and
//! u = B⁻¹(−k₂e₂ − f₂ − d̂_a + α̇₁ − f₁ᵀe₁).
//! Then ė₁ = −k₁e₁ + f₁e₂, ė₂ = −k₂e₂ − f₁ᵀe₁ + (d_a − d̂_a), and
//! V₂ = ½(e₁ᵀe₁ + e₂ᵀe₂) (eq 19) has V̇₂ = −k₁|e₁|² − k₂|e₂|² + e₂ᵀ(d_a − d̂_a)
//! (eq 22, 29). The coupling term must be −f₁ᵀe₁: it cancels e₁ᵀf₁e₂ of V̇₁
//! (eq 18). eq 21 prints +f₁e₁, a typo (docs/design.md §8.4).
use nalgebra::{Matrix4, Vector4};

use super::model::{f1, f1_dtheta};

/// Tracking error e₁ = x₁ − x₁d (eq 15); the pitch component is wrapped to
/// (−π, π].
#[inline]
pub fn tracking_error(x1: &Vector4<f64>, x1d: &Vector4<f64>) -> Vector4<f64> {
    let mut e = x1 - x1d;
    e[3] = wrap_angle(e[3]);
    e
}

/// An angle wrapped to (−π, π].
pub fn wrap_angle(a: f64) -> f64 {
    let two_pi = 2.0 * std::f64::consts::PI;
    let r = a - two_pi * ((a + std::f64::consts::PI) / two_pi).floor();
    if r <= -std::f64::consts::PI {
        r + two_pi
    } else {
        r
    }
}

/// Virtual control of eq 17: α₁ = f₁(θ)⁻¹(−k₁e₁ + ẋ₁d) = f₁ᵀ(−k₁e₁ + ẋ₁d).
#[inline]
pub fn virtual_control(
    k1: f64,
    theta: f64,
    e1: &Vector4<f64>,
    dx1d: &Vector4<f64>,
) -> Vector4<f64> {
    f1(theta).transpose() * (dx1d - e1 * k1)
}

/// Analytic α̇₁ (eq 21, with the ḟ₁ term that eq 21 omits):
/// α̇₁ = q (∂f₁/∂θ)ᵀ(−k₁e₁ + ẋ₁d) + f₁ᵀ(−k₁ė₁ + ẍ₁d), ė₁ = f₁x₂ − ẋ₁d
/// (θ̇ = q, the last component of x₂).
#[inline]
pub fn alpha1_dot(
    k1: f64,
    theta: f64,
    x2: &Vector4<f64>,
    e1: &Vector4<f64>,
    dx1d: &Vector4<f64>,
    ddx1d: &Vector4<f64>,
) -> Vector4<f64> {
    let f = f1(theta);
    let de1 = f * x2 - dx1d;
    let q = x2[3];
    f1_dtheta(theta).transpose() * (dx1d - e1 * k1) * q + f.transpose() * (ddx1d - de1 * k1)
}

/// Control law of eq 21 (analytic α̇₁, `coupling_error` = e₁) or eq 28
/// (command filter: α̇₁ → α̇₁^f, `coupling_error` = ṽ₁):
///
/// u = M₄(−k₂e₂ − f₂ − d̂_a + α̇₁ − s·f₁ᵀ e), s = `coupling_sign` (+1 is the
/// Lyapunov-consistent law of docs/design.md §8.4; −1 only to demonstrate the typo).
///
/// Returns the generalized force on [X Y Z M].
#[allow(clippy::too_many_arguments)]
#[inline]
pub fn control_law(
    m4: &Matrix4<f64>,
    f2: &Vector4<f64>,
    k2: f64,
    theta: f64,
    e2: &Vector4<f64>,
    alpha1_dot: &Vector4<f64>,
    d_a_hat: &Vector4<f64>,
    coupling_error: &Vector4<f64>,
    coupling_sign: f64,
) -> Vector4<f64> {
    let coupling = f1(theta).transpose() * coupling_error * coupling_sign;
    m4 * (alpha1_dot - e2 * k2 - f2 - d_a_hat - coupling)
}

/// Lyapunov function of eq 19: V₂ = ½(e₁ᵀe₁ + e₂ᵀe₂) (with the command
/// filter, e₁ → ṽ₁ and e₂ = x₂ − α₁^f).
#[inline]
pub fn lyapunov(e1: &Vector4<f64>, e2: &Vector4<f64>) -> f64 {
    0.5 * (e1.norm_squared() + e2.norm_squared())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A 4-DOF test model: constant mass matrix, linear damping, a
    /// pose-dependent force, ẋ₂ = M⁻¹(u − D x₂ + g(x₁)).
    struct Toy {
        m: Matrix4<f64>,
        dmp: Matrix4<f64>,
    }

    impl Toy {
        fn new() -> Self {
            #[rustfmt::skip]
            let m = Matrix4::new(
                40.0, 0.0, 0.3, 0.0,
                0.0, 45.0, 0.0, 0.0,
                0.3, 0.0, 50.0, -1.0,
                0.0, 0.0, -1.0, 20.0,
            );
            Toy {
                m,
                dmp: Matrix4::from_diagonal(&Vector4::new(2.0, 10.0, 10.0, 3.0)),
            }
        }
        fn g(&self, x1: &Vector4<f64>, x2: &Vector4<f64>) -> Vector4<f64> {
            Vector4::new(
                -50.0 * x1[3].sin(),
                0.0,
                80.0 * x1[3].cos(),
                -3.0 * x1[3].sin(),
            ) - self.dmp * x2
        }
    }

    /// Continuous closed loop (RK4, control evaluated inside every stage, so
    /// no sampling): V₂ must follow V̇₂ = −k₁|e₁|² − k₂|e₂|² exactly.
    fn closed_loop(sign: f64) -> (Vec<f64>, Vec<f64>) {
        let toy = Toy::new();
        let minv = toy.m.try_inverse().unwrap();
        let (k1, k2) = (10.0, 10.0);
        let rhs = |t: f64, s: &[Vector4<f64>; 2]| -> ([Vector4<f64>; 2], f64, f64) {
            let (x1, x2) = (s[0], s[1]);
            let r = crate::control::reference::Reference::eq31(t, 0.6);
            let e1 = tracking_error(&x1, &r.x1d);
            let a1 = virtual_control(k1, x1[3], &e1, &r.dx1d);
            let e2 = x2 - a1;
            let ad = alpha1_dot(k1, x1[3], &x2, &e1, &r.dx1d, &r.ddx1d);
            let f2 = minv * toy.g(&x1, &x2);
            let u = control_law(
                &toy.m,
                &f2,
                k2,
                x1[3],
                &e2,
                &ad,
                &Vector4::zeros(),
                &e1,
                sign,
            );
            let dx1 = f1(x1[3]) * x2;
            let dx2 = f2 + minv * u;
            let vdot_theory = -k1 * e1.norm_squared() - k2 * e2.norm_squared();
            ([dx1, dx2], lyapunov(&e1, &e2), vdot_theory)
        };
        let mut s = [
            Vector4::new(0.0, 0.1, 2.0, 0.698),
            Vector4::new(0.169, 0.0, 0.1333, 0.0),
        ];
        let h = 1e-4;
        let (mut v, mut vd) = (Vec::new(), Vec::new());
        for k in 0..20000 {
            let t = k as f64 * h;
            let (k1s, v0, vd0) = rhs(t, &s);
            v.push(v0);
            vd.push(vd0);
            let s2 = [s[0] + k1s[0] * (h / 2.0), s[1] + k1s[1] * (h / 2.0)];
            let (k2s, _, _) = rhs(t + h / 2.0, &s2);
            let s3 = [s[0] + k2s[0] * (h / 2.0), s[1] + k2s[1] * (h / 2.0)];
            let (k3s, _, _) = rhs(t + h / 2.0, &s3);
            let s4 = [s[0] + k3s[0] * h, s[1] + k3s[1] * h];
            let (k4s, _, _) = rhs(t + h, &s4);
            for i in 0..2 {
                s[i] += (k1s[i] + k2s[i] * 2.0 + k3s[i] * 2.0 + k4s[i]) * (h / 6.0);
            }
        }
        (v, vd)
    }

    #[test]
    fn lyapunov_derivative_matches_eq22() {
        let (v, vd) = closed_loop(1.0);
        let h = 1e-4;
        for k in 1..v.len() - 1 {
            let num = (v[k + 1] - v[k - 1]) / (2.0 * h);
            assert!(
                (num - vd[k]).abs() < 1e-5 * (1.0 + vd[k].abs()),
                "k {k}: {num} vs {}",
                vd[k]
            );
        }
    }

    #[test]
    fn flipped_coupling_breaks_eq22() {
        let (v, vd) = closed_loop(-1.0);
        let h = 1e-4;
        let worst = (1..v.len() - 1)
            .map(|k| ((v[k + 1] - v[k - 1]) / (2.0 * h) - vd[k]).abs() / (1e-9 + vd[k].abs()))
            .fold(0.0, f64::max);
        assert!(
            worst > 0.05,
            "flipped law still satisfies eq 22 (worst relative gap {worst})"
        );
    }

    #[test]
    fn wrap_angle_range() {
        for k in -20..20 {
            let a = 0.77 * k as f64;
            let w = wrap_angle(a);
            assert!(w > -std::f64::consts::PI && w <= std::f64::consts::PI);
            assert!(
                ((a - w) / (2.0 * std::f64::consts::PI)).fract().abs() < 1e-9
                    || ((a - w) / (2.0 * std::f64::consts::PI)).fract().abs() > 1.0 - 1e-9
            );
        }
    }
}
