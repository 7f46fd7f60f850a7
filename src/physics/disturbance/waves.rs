//! Linear deep-water (Airy) regular wave of eq 7-9, in the NED earth frame.
//!
//! With the phase θ = ωt − k x′, x′ = x cos β + y sin β (β the heading of
//! propagation from north towards east) and z the NED depth (positive down):
//!
//! - Φ = (ζ_a g/ω) e^{−kz} sin θ (eq 7), velocity potential, u = ∇Φ;
//! - ζ = −ζ_a cos θ (eq 8), elevation positive **up**: the free surface is at
//!   NED z = −ζ and a point is wetted when z > −ζ;
//! - p_dyn = −ρ ∂Φ/∂t = −ρ g ζ_a e^{−kz} cos θ = ρ g ζ e^{−kz} (eq 9);
//! - k = ω²/g (deep-water dispersion).
//!
//! Above the mean surface (z < 0, inside a crest) linear theory is not
//! defined; the kinematics are extrapolated at constant value, i.e. the depth
//! factor is e^{−k max(z, 0)}. This is continuous at z = 0, and it makes the
//! linear total pressure ρ g z + p_dyn vanish exactly on a crest's free
//! surface (−ρgζ + ρgζ = 0); under a trough the residual is O(k ζ_a²).
use nalgebra::{Complex, Vector3};
use serde::{Deserialize, Serialize};

/// Parameters of the regular wave.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct WaveParams {
    /// Switch: a disabled wave has zero amplitude (calm water).
    pub enabled: bool,
    /// ζ_a, m.
    pub amplitude: f64,
    /// ω_w, rad/s.
    pub omega: f64,
    /// β: direction of propagation from north (x) towards east (y), rad.
    pub heading: f64,
}

/// A regular wave ready to evaluate (k = ω²/g precomputed).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct AiryWave {
    /// ζ_a, m (0 for a disabled wave).
    pub amplitude: f64,
    /// ω, rad/s.
    pub omega: f64,
    /// k = ω²/g, rad/m.
    pub k: f64,
    /// cos β.
    pub cos_beta: f64,
    /// sin β.
    pub sin_beta: f64,
    /// g, m/s².
    pub g: f64,
}

impl AiryWave {
    /// A wave from its parameters, with k = ω²/g (deep-water dispersion, the
    /// paper's relation below eq 9); a disabled wave has zero amplitude. `g`
    /// must be positive.
    pub fn new(p: &WaveParams, g: f64) -> Self {
        AiryWave {
            amplitude: if p.enabled { p.amplitude } else { 0.0 },
            omega: p.omega,
            k: p.omega * p.omega / g,
            cos_beta: p.heading.cos(),
            sin_beta: p.heading.sin(),
            g,
        }
    }

    /// Calm water: zero amplitude (all loads vanish, the surface is z = 0).
    pub fn calm(g: f64) -> Self {
        AiryWave {
            amplitude: 0.0,
            omega: 0.0,
            k: 0.0,
            cos_beta: 1.0,
            sin_beta: 0.0,
            g,
        }
    }

    /// Wavelength 2π/k, m (infinite for ω = 0).
    pub fn wavelength(&self) -> f64 {
        2.0 * std::f64::consts::PI / self.k
    }

    /// Phase θ = ωt − k (x cos β + y sin β) of eq 7-9, rad.
    #[inline]
    pub fn phase(&self, x: f64, y: f64, t: f64) -> f64 {
        self.omega * t - self.k * (x * self.cos_beta + y * self.sin_beta)
    }

    /// Depth factor e^{−k max(z, 0)} of eq 7 and 9 at NED depth z, with the
    /// constant extrapolation above the mean surface (module doc).
    #[inline]
    pub fn depth_factor(&self, z: f64) -> f64 {
        (-self.k * z.max(0.0)).exp()
    }

    /// ζ(x, y, t) = −ζ_a cos(ωt − k x′) of eq 8, positive up, m. The free
    /// surface is at NED z = −ζ.
    pub fn elevation(&self, x: f64, y: f64, t: f64) -> f64 {
        -self.amplitude * self.phase(x, y, t).cos()
    }

    /// p_dyn = −ρ ∂Φ/∂t = −ρ g ζ_a e^{−k max(z,0)} cos(ωt − k x′) (eq 9) at NED
    /// point (x, y, z), Pa. Meaningful at wetted points (z > −ζ); constant
    /// extrapolation in z above the mean surface (module doc).
    pub fn dynamic_pressure(&self, x: f64, y: f64, z: f64, t: f64, rho: f64) -> f64 {
        -rho * self.g * self.amplitude * self.depth_factor(z) * self.phase(x, y, t).cos()
    }

    /// ∇p_dyn of eq 9 at NED point (x, y, z), Pa/m: with θ the phase and E the
    /// depth factor,
    /// ∂p/∂x = −ρ g ζ_a k E sin θ cos β, ∂p/∂y = −ρ g ζ_a k E sin θ sin β,
    /// ∂p/∂z = ρ g ζ_a k e^{−kz} cos θ below the mean surface (z > 0) and 0
    /// above it (the constant extrapolation of the module doc). The horizontal
    /// part is −ρ g ∇ζ times E.
    pub fn pressure_gradient(&self, x: f64, y: f64, z: f64, t: f64, rho: f64) -> Vector3<f64> {
        let (s, c) = self.phase(x, y, t).sin_cos();
        let e = self.depth_factor(z);
        let a = rho * self.g * self.amplitude * self.k;
        let h = -a * e * s;
        Vector3::new(
            h * self.cos_beta,
            h * self.sin_beta,
            if z > 0.0 { a * e * c } else { 0.0 },
        )
    }

    /// The dynamic pressure as a complex exponential, p_dyn = Re P with
    /// P = −ρ g ζ_a e^{−k max(z,0)} e^{iθ}, and the complex wave vector w with
    /// ∂P/∂x_j = w_j P: w = (−ik cos β, −ik sin β, −k) below the mean surface
    /// (z > 0) and (−ik cos β, −ik sin β, 0) above it. Every derivative of
    /// p_dyn follows: ∇p = Re(w P), ∂²p/∂x_i∂x_j = Re(w_i w_j P), …
    pub fn complex_pressure(
        &self,
        x: f64,
        y: f64,
        z: f64,
        t: f64,
        rho: f64,
    ) -> (Complex<f64>, [Complex<f64>; 3]) {
        let (s, c) = self.phase(x, y, t).sin_cos();
        let a = -rho * self.g * self.amplitude * self.depth_factor(z);
        let ik = Complex::new(0.0, -self.k);
        let w = [
            ik * self.cos_beta,
            ik * self.sin_beta,
            Complex::new(if z > 0.0 { -self.k } else { 0.0 }, 0.0),
        ];
        (Complex::new(a * c, a * s), w)
    }

    /// ζ, its local rate and its slope at (x, y, t): ζ = −ζ_a cos θ,
    /// ∂ζ/∂t = ζ_a ω sin θ, ∇ζ = −ζ_a k sin θ (cos β, sin β). Returns
    /// (ζ, ∂ζ/∂t, ∂ζ/∂x, ∂ζ/∂y); along a point moving with NED velocity v,
    /// dζ/dt = ∂ζ/∂t + ∇ζ·v.
    pub fn surface_at(&self, x: f64, y: f64, t: f64) -> (f64, f64, f64, f64) {
        let (s, c) = self.phase(x, y, t).sin_cos();
        let g = -self.amplitude * self.k * s;
        (
            -self.amplitude * c,
            self.amplitude * self.omega * s,
            g * self.cos_beta,
            g * self.sin_beta,
        )
    }

    /// Orbital velocity ∇Φ of eq 7 in NED, m/s:
    /// [−ζ_a ω E cos θ cos β, −ζ_a ω E cos θ sin β, −ζ_a ω E sin θ], E the
    /// depth factor (so the horizontal velocity is ω ζ E along the heading).
    pub fn orbital_velocity(&self, x: f64, y: f64, z: f64, t: f64) -> Vector3<f64> {
        let th = self.phase(x, y, t);
        let a = self.amplitude * self.omega * self.depth_factor(z);
        let c = th.cos();
        Vector3::new(
            -a * c * self.cos_beta,
            -a * c * self.sin_beta,
            -a * th.sin(),
        )
    }
}
