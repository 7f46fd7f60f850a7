//! Helpers shared by the physics tests: a small deterministic PRNG, the
//! paper's reference trajectory (eq 31) and an inviscid vehicle.
#![allow(dead_code)]

use uaav::physics::PlantParams;

/// Damping, lift and drag switched off: only weight, buoyancy, added mass
/// (and the entry term) act.
pub fn inviscid(p: &mut PlantParams) {
    let v = &mut p.vehicle;
    v.cd_axial = 0.0;
    v.cd_crossflow = 0.0;
    v.wing_cd0 = 0.0;
    v.wing_cd90 = 0.0;
    v.wing_lift_scale = 0.0;
    v.linear_damping_water = [0.0; 6];
    v.linear_damping_air = [0.0; 6];
}

/// xorshift64* generator, deterministic, for random-input property tests.
pub struct Rng(u64);

impl Rng {
    /// Seeded generator (seed 0 is mapped to a fixed non-zero value).
    pub fn new(seed: u64) -> Self {
        Self(if seed == 0 {
            0x9E37_79B9_7F4A_7C15
        } else {
            seed
        })
    }
    /// Uniform in [0, 1).
    pub fn uniform(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        let v = self.0.wrapping_mul(0x2545_F491_4F6C_DD1D);
        (v >> 11) as f64 / (1u64 << 53) as f64
    }
    /// Uniform in [lo, hi).
    pub fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.uniform()
    }
}

/// x_d(t) of eq 31, m.
pub fn x_d(t: f64) -> f64 {
    2.264 * (1.259 * t - 0.3385).sin() + 1.98 * (1.34 * t + 2.755).sin()
}

/// h_d(t) of eq 31 (the paper's z: a height, positive up), m.
pub fn h_d(t: f64) -> f64 {
    5.964 * (1.993 * t - 2.33).sin()
        + 47.18 * (3.116 * t - 0.02317).sin()
        + 43.15 * (3.188 * t + 3.064).sin()
        + 0.0819 * (7.647 * t + 2.479).sin()
}
