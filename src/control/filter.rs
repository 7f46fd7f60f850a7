//! Second-order command filter with compensated tracking error (paper eq 28;
//! Farrell, Polycarpou, Sharma, Dong, "Command filtered backstepping", IEEE
//! TAC 54(6), 2009).
//!
//! Per channel the filter is α̈^f = ω_n²(α₁ − α^f) − 2ζω_n α̇^f, giving α^f and
//! its derivative α̇^f without differentiating α₁. The compensating signal
//! ξ̇ = −k₁ξ + f₁(x₁)(α^f − α₁) removes the filtering error from e₁:
//! ṽ₁ = e₁ − ξ. With e₂ = x₂ − α^f and u of eq 28, the closed loop gives
//! ṽ̇₁ = −k₁ṽ₁ + f₁e₂ and ė₂ = −k₂e₂ − f₁ᵀṽ₁ + (d_a − d̂_a), so
//! V = ½(ṽ₁ᵀṽ₁ + e₂ᵀe₂) has V̇ = −k₁|ṽ₁|² − k₂|e₂|² + e₂ᵀ(d_a − d̂_a).
//!
//! In the sampled loop α₁ is held over each step (zero-order hold) and the
//! filter is propagated exactly over the step; ξ is propagated with the
//! exact exponential factor and the step mean of α^f.
use nalgebra::{Matrix2, Vector2, Vector4};
use serde::{Deserialize, Serialize};

use super::model::f1;

/// Command-filter parameters.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CommandFilterParams {
    /// Natural frequency ω_n, rad/s.
    pub omega: f64,
    /// Damping ratio ζ.
    pub zeta: f64,
}

impl Default for CommandFilterParams {
    fn default() -> Self {
        CommandFilterParams {
            omega: 200.0,
            zeta: 1.0,
        }
    }
}

/// State of the command filter and of the compensating signal.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
pub struct CommandFilterState {
    /// α₁^f, the filtered virtual control.
    pub alpha_f: Vector4<f64>,
    /// α̇₁^f.
    pub alpha_f_dot: Vector4<f64>,
    /// ξ, the compensating signal of ṽ₁ = e₁ − ξ.
    pub xi: Vector4<f64>,
}

impl CommandFilterState {
    /// The filter at rest on `alpha1` (α^f = α₁, α̇^f = 0, ξ = 0).
    pub fn at_rest(alpha1: &Vector4<f64>) -> Self {
        CommandFilterState {
            alpha_f: *alpha1,
            alpha_f_dot: Vector4::zeros(),
            xi: Vector4::zeros(),
        }
    }
}

/// e^{A h} for A = [[0, 1], [−ω², −2ζω]], closed form for every ζ ≥ 0:
/// e^{Ah} = e^{σh}[C(h) I + S(h)(A − σI)], σ = −ζω, with C = cosh(δh),
/// S = sinh(δh)/δ, δ² = ω²(ζ² − 1) (cos and sin for δ² < 0; the series
/// limit C = 1, S = h when δh is tiny).
pub fn transition(omega: f64, zeta: f64, h: f64) -> Matrix2<f64> {
    let sigma = -zeta * omega;
    let d2 = omega * omega * (zeta * zeta - 1.0);
    let x2 = d2 * h * h;
    let (c, s) = if x2.abs() < 1e-8 {
        (1.0 + 0.5 * x2, h * (1.0 + x2 / 6.0))
    } else if d2 > 0.0 {
        let d = d2.sqrt();
        ((d * h).cosh(), (d * h).sinh() / d)
    } else {
        let d = (-d2).sqrt();
        ((d * h).cos(), (d * h).sin() / d)
    };
    let a = Matrix2::new(0.0, 1.0, -omega * omega, -2.0 * zeta * omega);
    ((Matrix2::identity() * c) + (a - Matrix2::identity() * sigma) * s) * (sigma * h).exp()
}

impl CommandFilterParams {
    /// Propagate the filter and ξ over a step of length `h` with α₁ and θ
    /// held at their values at the start of the step (module doc). `k1` is the
    /// backstepping gain of ξ̇ = −k₁ξ + f₁(α^f − α₁).
    pub fn propagate(
        &self,
        s: &CommandFilterState,
        alpha1: &Vector4<f64>,
        theta: f64,
        k1: f64,
        h: f64,
    ) -> CommandFilterState {
        let phi = transition(self.omega, self.zeta, h);
        let mut out = *s;
        for i in 0..4 {
            let x0 = Vector2::new(s.alpha_f[i] - alpha1[i], s.alpha_f_dot[i]);
            let x1 = phi * x0;
            out.alpha_f[i] = alpha1[i] + x1[0];
            out.alpha_f_dot[i] = x1[1];
        }
        let mean_gap = (s.alpha_f + out.alpha_f) * 0.5 - alpha1;
        let decay = (-k1 * h).exp();
        let gain = -(-k1 * h).exp_m1() / k1;
        out.xi = s.xi * decay + f1(theta) * mean_gap * gain;
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn euler_transition(omega: f64, zeta: f64, h: f64) -> Matrix2<f64> {
        let a = Matrix2::new(0.0, 1.0, -omega * omega, -2.0 * zeta * omega);
        let n = 100_000;
        let dt = h / n as f64;
        let mut m = Matrix2::identity();
        let step = Matrix2::identity()
            + a * dt
            + a * a * (dt * dt / 2.0)
            + a * a * a * (dt * dt * dt / 6.0);
        for _ in 0..n {
            m = step * m;
        }
        m
    }

    #[test]
    fn transition_matches_series_for_all_damping() {
        for &zeta in &[0.0, 0.5, 0.7, 1.0, 1.0 + 1e-9, 1.5] {
            let p = transition(100.0, zeta, 0.01);
            let q = euler_transition(100.0, zeta, 0.01);
            assert!((p - q).amax() < 1e-9, "zeta {zeta}: {p} vs {q}");
        }
    }

    #[test]
    fn filter_tracks_a_ramp_with_the_right_derivative() {
        let p = CommandFilterParams::default();
        let h = 1e-3;
        let mut s = CommandFilterState::at_rest(&Vector4::zeros());
        for k in 0..2000 {
            let t = k as f64 * h;
            let a1 = Vector4::repeat(2.0 * t);
            s = p.propagate(&s, &a1, 0.0, 10.0, h);
        }
        // Derivative of a ramp of slope 2 after 2 s (≫ 1/ω). The held input is
        // a staircase, so at the sample instants α̇^f oscillates by O(ωh)
        // relative around the slope.
        assert!(
            (s.alpha_f_dot[0] - 2.0).abs() < 0.01,
            "{}",
            s.alpha_f_dot[0]
        );
        // At t = 2 s, α^f lags the ramp 2t by 2ζ/ω + h/2 in time (ramp lag of
        // the filter plus the half step of the hold).
        let lag = (2.0 * 2.0 - s.alpha_f[0]) / 2.0;
        assert!(
            (lag - (2.0 * p.zeta / p.omega + 0.0005)).abs() < 1e-3,
            "lag {lag}"
        );
    }
}
