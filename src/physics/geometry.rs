//! Vehicle geometry (paper section 4: a cylinder plus rectangular wings) and
//! the exact partial-immersion integrals used for λ, buoyancy, its centroid,
//! added mass and damping (SPEC 3.2).
//!
//! Hull slice. A slice of the hull between axial stations s_a and s_b is a
//! stack of discs of radius R. Under a locally plane free surface, the depth
//! (positive in water) of a disc point is d_c(s) + κ·η', with d_c(s) the depth
//! of the disc centre, η' ∈ [−R, R] the coordinate across the disc along the
//! steepest descent, and κ = √(R₃₂² + R₃₃²) (R of eq 2, third row): the
//! wetted part of the disc is a circular segment whose area fraction is
//! f(u) = (acos(−u) + u√(1−u²))/π with u = d_c/(κR), clipped to [0, 1].
//! The depth of the disc centre is linear along the slice (exact in calm
//! water, a chord interpolation of the wave surface otherwise), so the slice's
//! wetted volume is πR² ∫ f ds, integrated in closed form with the
//! antiderivative F of f. Written in depth units, G(d; ρ) = ρ F(d/ρ) with
//! ρ = κR tends to max(d, 0) when the hull is vertical (ρ → 0), so the same
//! formula covers a horizontal disc slice that is partly wet along its length:
//! no jump when the slices become horizontal discs.
//!
//! Wing strip. A rectangular box (chord c × thickness t × strip width Δy).
//! Along the chord the depth is linear; across thickness and width the box
//! spreads its depth over ±ρ_s with ρ_s = ½(|R₃₃| t + |R₃₂| Δy). The wetted
//! fraction of a chord station is a linear ramp over that band, integrated
//! along the chord in closed form. It is exactly 0 (1) when the highest
//! (lowest) point of the box is above (below) the surface.

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

use super::params::PlantParams;

/// Below this |Δu| the slice mean is the value at the slice midpoint
/// (error ≤ |Δu|^1.5, below the round-off of the closed form there).
const FLAT_SLICE_DU: f64 = 1e-6;

/// Wetted area fraction of a circle whose centre is at depth u radii-of-depth
/// (u = d_c/(κR)): f(u) = (acos(−u) + u√(1−u²))/π for |u| < 1, 0 below, 1 above.
pub fn segment_fraction(u: f64) -> f64 {
    if u <= -1.0 {
        0.0
    } else if u >= 1.0 {
        1.0
    } else {
        ((-u).acos() + u * (1.0 - u * u).sqrt()) / PI
    }
}

/// F(u) = ∫₋₁ᵘ f(t) dt = (u acos(−u) + √(1−u²) − (1−u²)^{3/2}/3)/π for |u| < 1,
/// 0 for u ≤ −1 and u for u ≥ 1 (so F(1) = 1).
pub fn segment_fraction_integral(u: f64) -> f64 {
    if u <= -1.0 {
        0.0
    } else if u >= 1.0 {
        u
    } else {
        let w = 1.0 - u * u;
        let sw = w.sqrt();
        (u * (-u).acos() + sw - w * sw / 3.0) / PI
    }
}

/// G(d; ρ) = ρ F(d/ρ): wetted-length integral in depth units; G(d; 0) = max(d, 0).
/// Returns d exactly when d ≥ ρ and 0 when d ≤ −ρ.
pub fn submerged_ramp_integral(d: f64, rho: f64) -> f64 {
    if d >= rho {
        d
    } else if d <= -rho {
        0.0
    } else {
        rho * segment_fraction_integral(d / rho)
    }
}

/// Mean wetted fraction of a hull slice whose disc-centre depth goes linearly
/// from `d_a` to `d_b`, disc depth half-range `rho` = κR:
/// (G(d_b) − G(d_a))/(d_b − d_a), or f at the midpoint for a level slice.
/// Exactly 1 (0) when the whole slice is below (above) the surface.
pub fn slice_wetted_fraction(d_a: f64, d_b: f64, rho: f64) -> f64 {
    let dd = d_b - d_a;
    if rho > 0.0 && dd.abs() <= FLAT_SLICE_DU * rho {
        return segment_fraction(0.5 * (d_a + d_b) / rho);
    }
    if dd == 0.0 {
        // rho == 0 and level: a horizontal disc at one depth.
        let d = d_a;
        return if d > 0.0 {
            1.0
        } else if d < 0.0 {
            0.0
        } else {
            0.5
        };
    }
    let g = (submerged_ramp_integral(d_b, rho) - submerged_ramp_integral(d_a, rho)) / dd;
    g.clamp(0.0, 1.0)
}

/// H(u) = ∫₋₁ᵘ (1−t²)^{3/2} dt = (u(5 − 2u²)√(1−u²) + 3 asin u)/8 + 3π/16,
/// constant outside [−1, 1] (0 below, 3π/8 above).
pub fn segment_moment_integral(u: f64) -> f64 {
    if u <= -1.0 {
        0.0
    } else if u >= 1.0 {
        3.0 * PI / 8.0
    } else {
        let sw = (1.0 - u * u).sqrt();
        (u * (5.0 - 2.0 * u * u) * sw + 3.0 * u.asin()) / 8.0 + 3.0 * PI / 16.0
    }
}

/// Mean, over a hull slice, of the first moment of the wetted circular
/// segment about the disc centre, along the steepest-descent direction in the
/// disc: m₁ = (2/3)R³(1−u²)^{3/2} per unit length (m³), averaged exactly along
/// the slice with H. Tends to 0 like ρ as the hull becomes vertical.
pub fn slice_segment_moment(d_a: f64, d_b: f64, rho: f64, radius: f64) -> f64 {
    if rho <= 1e-12 * radius {
        return 0.0;
    }
    let (ua, ub) = (d_a / rho, d_b / rho);
    let du = ub - ua;
    let c = 2.0 / 3.0 * radius.powi(3);
    if du.abs() <= FLAT_SLICE_DU {
        let u = 0.5 * (ua + ub);
        if u.abs() >= 1.0 {
            return 0.0;
        }
        let w = 1.0 - u * u;
        return c * w * w.sqrt();
    }
    c * (segment_moment_integral(ub) - segment_moment_integral(ua)) / du
}

/// Ramp wetted fraction of a thin box station whose depth band is d ± ρ:
/// r(d) = clamp((d + ρ)/(2ρ), 0, 1); integral R(d) = 0 (d ≤ −ρ),
/// (d + ρ)²/(4ρ) (|d| < ρ), d (d ≥ ρ).
pub fn ramp_integral(d: f64, rho: f64) -> f64 {
    if d >= rho {
        d
    } else if d <= -rho {
        0.0
    } else {
        (d + rho) * (d + rho) / (4.0 * rho)
    }
}

/// Mean ramp fraction along a wing chord whose depth goes linearly from `d_a`
/// to `d_b` with band half-width `rho`: (R(d_b) − R(d_a))/(d_b − d_a).
pub fn strip_wetted_fraction(d_a: f64, d_b: f64, rho: f64) -> f64 {
    let dd = d_b - d_a;
    if dd.abs() <= 1e-7 * rho || dd == 0.0 {
        let d = 0.5 * (d_a + d_b);
        if rho > 0.0 {
            return ((d + rho) / (2.0 * rho)).clamp(0.0, 1.0);
        }
        return if d > 0.0 {
            1.0
        } else if d < 0.0 {
            0.0
        } else {
            0.5
        };
    }
    ((ramp_integral(d_b, rho) - ramp_integral(d_a, rho)) / dd).clamp(0.0, 1.0)
}

/// One span strip of a wing.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct WingStrip {
    /// Body y of the strip centre, m.
    pub y: f64,
    /// Strip width, m.
    pub dy: f64,
}

/// Precomputed hull stations and wing strips.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct VehicleGeometry {
    /// Hull radius R, m.
    pub radius: f64,
    /// Axial stations from −l_d to +l_u (n_slices + 1 values), m.
    pub stations: Vec<f64>,
    /// Strips of both wings (outside the hull, |y| from R to span/2).
    pub strips: Vec<WingStrip>,
    /// Wing chord c, m.
    pub wing_chord: f64,
    /// Wing thickness t, m.
    pub wing_thickness: f64,
    /// Body x of the wing mid-chord line, m.
    pub wing_x: f64,
    /// Body z of the wing mid-plane, m.
    pub wing_z: f64,
    /// Hull volume πR²(l_u + l_d), m³.
    pub hull_volume: f64,
    /// Wing volume c·t·(span − 2R) (the part outside the hull), m³.
    pub wing_volume: f64,
    /// Total displaced volume ∇ = hull + wings, m³.
    pub volume: f64,
    /// Aspect ratio AR = span²/(span·chord) = span/chord of the wing pair.
    pub aspect_ratio: f64,
}

impl VehicleGeometry {
    /// Stations and strips from the vehicle parameters and resolutions.
    pub fn new(p: &PlantParams) -> Self {
        let v = &p.vehicle;
        let n = p.numerics.hull_slices;
        let length = v.l_u + v.l_d;
        let stations = (0..=n)
            .map(|i| -v.l_d + length * i as f64 / n as f64)
            .collect();
        let half = 0.5 * v.wing_span;
        let mut strips = Vec::new();
        let has_wings = half > v.radius && v.wing_chord > 0.0 && v.wing_thickness > 0.0;
        if has_wings {
            let m = p.numerics.wing_strips;
            let dy = (half - v.radius) / m as f64;
            for side in [1.0, -1.0] {
                for j in 0..m {
                    let y = v.radius + (j as f64 + 0.5) * dy;
                    strips.push(WingStrip { y: side * y, dy });
                }
            }
        }
        let hull_volume = PI * v.radius * v.radius * length;
        let wing_volume = if has_wings {
            v.wing_chord * v.wing_thickness * (v.wing_span - 2.0 * v.radius)
        } else {
            0.0
        };
        Self {
            radius: v.radius,
            stations,
            strips,
            wing_chord: v.wing_chord,
            wing_thickness: v.wing_thickness,
            wing_x: v.wing_x,
            wing_z: v.wing_z,
            hull_volume,
            wing_volume,
            volume: hull_volume + wing_volume,
            aspect_ratio: if has_wings {
                v.wing_span / v.wing_chord
            } else {
                0.0
            },
        }
    }
}

/// Unit direction, in body axes, of steepest depth increase across a hull
/// disc, and κ (its un-normalised length): (0, R₃₂, R₃₃)/κ,
/// κ = √(R₃₂² + R₃₃²). Zero vector when the hull is vertical.
pub fn disc_descent(r32: f64, r33: f64) -> (Vector3<f64>, f64) {
    let kappa = (r32 * r32 + r33 * r33).sqrt();
    if kappa > 1e-300 {
        (Vector3::new(0.0, r32 / kappa, r33 / kappa), kappa)
    } else {
        (Vector3::zeros(), 0.0)
    }
}
