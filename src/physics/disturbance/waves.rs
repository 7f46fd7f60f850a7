//! Linear deep-water Airy wave, eq 7-9. SKELETON: bodies to be written.
use serde::{Deserialize, Serialize};

/// Parameters of the regular wave.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct WaveParams {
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
    pub amplitude: f64,
    pub omega: f64,
    pub k: f64,
    pub cos_beta: f64,
    pub sin_beta: f64,
    pub g: f64,
}

impl AiryWave {
    /// A wave from its parameters; a disabled wave has zero amplitude.
    pub fn new(p: &WaveParams, g: f64) -> Self {
        let _ = (p, g);
        unimplemented!("AiryWave::new")
    }
    /// ζ(x, y, t) of eq 8, positive up, m.
    pub fn elevation(&self, x: f64, y: f64, t: f64) -> f64 {
        let _ = (x, y, t);
        unimplemented!("AiryWave::elevation")
    }
    /// p_dyn = −ρ ∂Φ/∂t (eq 9) at NED point (x, y, z), Pa.
    pub fn dynamic_pressure(&self, x: f64, y: f64, z: f64, t: f64, rho: f64) -> f64 {
        let _ = (x, y, z, t, rho);
        unimplemented!("AiryWave::dynamic_pressure")
    }
}
