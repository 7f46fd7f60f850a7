//! Hydrodynamic and hydrostatic loads across the interface (SPEC 3.2):
//! strip-theory added mass, quadratic cross-flow and axial drag, wing lift and
//! drag, linear damping, and the restoring vector g(η) with the buoyancy of
//! the wetted volume. All are integrated over the hull slices and wing strips
//! of [`VehicleGeometry`] with the exact wetted fractions of
//! [`super::geometry`], in the density of the medium mix of each element, so
//! they are continuous in (z, θ, t) and equal their single-medium values when
//! λ is exactly 1 or 0.

use nalgebra::{Matrix3, Matrix6, Vector3, Vector6};
use std::f64::consts::PI;

use super::disturbance::waves::AiryWave;
use super::geometry::{
    disc_descent, slice_segment_moment, slice_wetted_fraction, strip_wetted_fraction,
    VehicleGeometry,
};
use super::params::{EnvironmentParams, VehicleParams};

/// Lift-curve slope of a finite wing from its aspect ratio (Helmbold-type
/// low-aspect-ratio correction): a = 2π AR/(AR + 2), per rad.
pub fn lift_curve_slope(aspect_ratio: f64) -> f64 {
    2.0 * PI * aspect_ratio / (aspect_ratio + 2.0)
}

/// Wing section force per unit span in the chord plane (body x, z), from the
/// local velocity of the wing relative to the fluid (v_x, v_z):
/// α = atan2(v_z, v_x), V = √(v_x² + v_z²),
/// C_L = a sinα cosα (smooth saturation, a = lift slope), C_D = C_D0 + C_L²/(π e AR) + C_D90 sin²α,
/// F = ½ ρ c V [C_L (v_z, −v_x) − C_D (v_x, v_z)]
/// (lift normal to the relative flow, drag against the motion).
#[allow(clippy::too_many_arguments)]
pub fn wing_section_force(
    v_x: f64,
    v_z: f64,
    rho: f64,
    chord: f64,
    lift_slope: f64,
    cd0: f64,
    cd90: f64,
    induced: f64,
) -> (f64, f64) {
    let v2 = v_x * v_x + v_z * v_z;
    if v2 < 1e-24 {
        return (0.0, 0.0);
    }
    let v = v2.sqrt();
    let sc = v_x * v_z / v2; // sinα cosα
    let s2 = v_z * v_z / v2; // sin²α
    let cl = lift_slope * sc;
    let cd = cd0 + induced * cl * cl + cd90 * s2;
    let k = 0.5 * rho * chord * v;
    (k * (cl * v_z - cd * v_x), k * (-cl * v_x - cd * v_z))
}

/// Quadratic drag of a velocity component pair (cross-flow on a cylinder of
/// diameter D per unit length): f = −½ ρ C_d D |v⊥| v⊥.
pub fn crossflow_drag(v_y: f64, v_z: f64, rho: f64, cd: f64, diameter: f64) -> (f64, f64) {
    let vn = (v_y * v_y + v_z * v_z).sqrt();
    let k = -0.5 * rho * cd * diameter * vn;
    (k * v_y, k * v_z)
}

/// Add the rank-one added-mass contribution m h hᵀ of a strip whose normal
/// velocity is h·ν (e.g. h = [0 0 1 y −x 0] for heave at point (x, y)).
pub fn add_rank_one(m_a: &mut Matrix6<f64>, m: f64, h: &Vector6<f64>) {
    *m_a += (h * h.transpose()) * m;
}

/// Generalized force [f; r × f] of a force f at body point r.
pub fn wrench(r: &Vector3<f64>, f: &Vector3<f64>) -> Vector6<f64> {
    let m = r.cross(f);
    Vector6::new(f.x, f.y, f.z, m.x, m.y, m.z)
}

/// Restoring vector of SPEC 3.1 (Fossen's g(η) with a wetted-volume buoyancy):
/// g(η) = −[f_g + f_b; r_g × f_g + ρ_w g S₁ × (−Rᵀ e₃)],
/// f_g = Rᵀ[0 0 W]ᵀ, f_b = −Rᵀ[0 0 B]ᵀ, W = m g, B = ρ_w g ∇λ, with S₁ the
/// first moment of the wetted volume about the body origin (B r_b = ρ_w g S₁),
/// `r_bn` = R of eq 2 (body → NED).
pub fn restoring(
    weight: f64,
    r_g: &Vector3<f64>,
    buoyancy: f64,
    first_moment: &Vector3<f64>,
    rho_g: f64,
    r_bn: &Matrix3<f64>,
) -> Vector6<f64> {
    let down = r_bn.transpose() * Vector3::z(); // NED down in body axes
    let f_g = down * weight;
    let f_b = -down * buoyancy;
    let m = r_g.cross(&f_g) + first_moment.cross(&(-down * rho_g));
    -Vector6::new(f_g.x + f_b.x, f_g.y + f_b.y, f_g.z + f_b.z, m.x, m.y, m.z)
}

/// Everything that depends on the wetted geometry at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HydroState {
    /// λ = ∇_wet/∇ ∈ [0, 1]; exactly 1 or 0 in the single-medium limits.
    pub immersion: f64,
    /// Wetted volume ∇λ, m³.
    pub wetted_volume: f64,
    /// First moment S₁ of the wetted volume about the body origin, body axes, m⁴.
    pub first_moment: Vector3<f64>,
    /// M_A, strip theory over the wetted slices and strips (symmetric PSD).
    pub added_mass: Matrix6<f64>,
    /// −D(ν)ν: quadratic hull drag, wing lift and drag and linear damping, body axes.
    pub damping: Vector6<f64>,
}

/// Inputs of [`hydro_state`] that do not change during a run.
#[derive(Debug, Clone, Copy)]
pub struct HydroContext<'a> {
    /// Hull slices and wing strips.
    pub geometry: &'a VehicleGeometry,
    /// Coefficients (drag, lift, added-mass surge fraction, linear damping).
    pub vehicle: &'a VehicleParams,
    /// Densities.
    pub environment: &'a EnvironmentParams,
    /// The wave that shapes the free surface, or `None` for calm water (z = 0).
    pub wave: Option<&'a AiryWave>,
}

impl HydroContext<'_> {
    /// Depth below the local free surface of NED point p: d = p_z + ζ(p_x, p_y, t).
    #[inline]
    fn depth(&self, p: &Vector3<f64>, t: f64) -> f64 {
        match self.wave {
            Some(w) => p.z + w.elevation(p.x, p.y, t),
            None => p.z,
        }
    }
}

/// Integrate immersion, buoyancy moment, added mass and damping over the
/// hull slices and wing strips at position `pos` (NED), attitude `r_bn`
/// (body → NED, eq 2), body velocity `nu`, time `t`. No heap allocation.
///
/// Per hull slice of length Δs at station s (axis point r = [s 0 0]), with
/// wetted fraction f and ρ_mix = ρ_w f + ρ_air (1 − f):
/// - volume πR²Δs f, first moment πR²Δs f r + Δs m̄₁ ĝ (segment offset);
/// - added mass m_c = ρ_w πR² Δs f along h_y = [0 1 0 0 0 s] and
///   h_z = [0 0 1 0 −s 0] (with ∫s² exact over the slice), surge
///   k_x ρ_w πR² Δs f;
/// - cross-flow drag −½ρ_mix C_dc 2R Δs |v⊥| v⊥ with v⊥ = (v + r s, w − q s),
///   axial drag −½ρ_mix C_dx πR² (Δs/L) |u| u.
///
/// Per wing strip (chord c, thickness t, width Δy at (x_w, y, z_w)):
/// - volume c t Δy f, added mass ρ_w π c²/4 Δy f along [0 0 1 y −x_w 0];
/// - lift/drag of [`wing_section_force`] × Δy in ρ_mix.
///
/// Linear damping: −(λ d_water + (1 − λ) d_air) ⊙ ν.
pub fn hydro_state(
    ctx: &HydroContext<'_>,
    t: f64,
    pos: &Vector3<f64>,
    r_bn: &Matrix3<f64>,
    nu: &Vector6<f64>,
) -> HydroState {
    let g = ctx.geometry;
    let v = ctx.vehicle;
    let rho_w = ctx.environment.rho_water;
    let rho_a = ctx.environment.rho_air;
    let radius = g.radius;
    let area = PI * radius * radius;
    let length = v.l_u + v.l_d;
    let axis = r_bn.column(0).into_owned();
    let (descent, kappa) = disc_descent(r_bn[(2, 1)], r_bn[(2, 2)]);
    let rho_disc = kappa * radius;
    let nu1 = Vector3::new(nu[0], nu[1], nu[2]);
    let omega = Vector3::new(nu[3], nu[4], nu[5]);

    let mut v_wet = 0.0;
    let mut v_dry = 0.0;
    let mut s1 = Vector3::zeros();
    let mut m_a = Matrix6::zeros();
    let mut damp = Vector6::zeros();

    // Hull slices.
    let mut s_prev = g.stations[0];
    let mut d_prev = ctx.depth(&(pos + axis * s_prev), t);
    for &s_next in &g.stations[1..] {
        let d_next = ctx.depth(&(pos + axis * s_next), t);
        let ds = s_next - s_prev;
        let s = 0.5 * (s_prev + s_next);
        let f = slice_wetted_fraction(d_prev, d_next, rho_disc);
        let e = slice_wetted_fraction(-d_prev, -d_next, rho_disc);
        let vol = area * ds;
        v_wet += vol * f;
        v_dry += vol * e;
        if f > 0.0 {
            let m1 = slice_segment_moment(d_prev, d_next, rho_disc, radius);
            s1 += Vector3::new(vol * f * s, 0.0, 0.0) + descent * (m1 * ds);
            let mc = rho_w * vol * f;
            let s2 = s * s + ds * ds / 12.0;
            m_a[(0, 0)] += v.added_mass_surge * mc;
            m_a[(1, 1)] += mc;
            m_a[(2, 2)] += mc;
            m_a[(1, 5)] += mc * s;
            m_a[(5, 1)] += mc * s;
            m_a[(2, 4)] -= mc * s;
            m_a[(4, 2)] -= mc * s;
            m_a[(4, 4)] += mc * s2;
            m_a[(5, 5)] += mc * s2;
        }
        let rho = rho_w * f + rho_a * e;
        let vy = nu[1] + nu[5] * s;
        let vz = nu[2] - nu[4] * s;
        let (fy, fz) = crossflow_drag(vy, vz, rho, v.cd_crossflow, 2.0 * radius);
        let fx = -0.5 * rho * v.cd_axial * area * (ds / length) * nu[0].abs() * nu[0];
        let (fy, fz) = (fy * ds, fz * ds);
        damp += Vector6::new(fx, fy, fz, 0.0, -s * fz, s * fy);
        s_prev = s_next;
        d_prev = d_next;
    }

    // Wing strips.
    if !g.strips.is_empty() {
        let c = g.wing_chord;
        let th = g.wing_thickness;
        let a = v.wing_lift_scale * lift_curve_slope(g.aspect_ratio);
        let induced = 1.0 / (PI * v.wing_oswald * g.aspect_ratio);
        let r32 = r_bn[(2, 1)].abs();
        let r33 = r_bn[(2, 2)].abs();
        for strip in &g.strips {
            let le = Vector3::new(g.wing_x + 0.5 * c, strip.y, g.wing_z);
            let te = Vector3::new(g.wing_x - 0.5 * c, strip.y, g.wing_z);
            let d_le = ctx.depth(&(pos + r_bn * le), t);
            let d_te = ctx.depth(&(pos + r_bn * te), t);
            let band = 0.5 * (r33 * th + r32 * strip.dy);
            let f = strip_wetted_fraction(d_te, d_le, band);
            let e = strip_wetted_fraction(-d_te, -d_le, band);
            let vol = c * th * strip.dy;
            let r = Vector3::new(g.wing_x, strip.y, g.wing_z);
            v_wet += vol * f;
            v_dry += vol * e;
            if f > 0.0 {
                s1 += r * (vol * f);
                let mw = rho_w * PI * 0.25 * c * c * strip.dy * f;
                let h = Vector6::new(0.0, 0.0, 1.0, strip.y, -g.wing_x, 0.0);
                add_rank_one(&mut m_a, mw, &h);
            }
            let rho = rho_w * f + rho_a * e;
            let vl = nu1 + omega.cross(&r);
            let (fx, fz) =
                wing_section_force(vl.x, vl.z, rho, c, a, v.wing_cd0, v.wing_cd90, induced);
            damp += wrench(&r, &Vector3::new(fx * strip.dy, 0.0, fz * strip.dy));
        }
    }

    let total = v_wet + v_dry;
    let immersion = if v_dry == 0.0 {
        1.0
    } else if v_wet == 0.0 {
        0.0
    } else {
        (v_wet / total).clamp(0.0, 1.0)
    };
    for i in 0..6 {
        let d = immersion * v.linear_damping_water[i] + (1.0 - immersion) * v.linear_damping_air[i];
        damp[i] -= d * nu[i];
    }
    HydroState {
        immersion,
        wetted_volume: g.volume * immersion,
        first_moment: s1,
        added_mass: m_a,
        damping: damp,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// README (`vehicle.wingLiftScale`): lift slope 2πAR/(AR+2) = 4.71 /rad at
    /// the default aspect ratio 6 (span 1.2 m / chord 0.2 m); exactly 3π/2.
    #[test]
    fn lift_curve_slope_at_aspect_ratio_6_is_4_71_per_rad() {
        let a = lift_curve_slope(6.0);
        println!("lift slope at AR = 6: {a:.6} /rad");
        assert!((a - 4.71).abs() < 5e-3, "a = {a}");
        assert!((a - 1.5 * PI).abs() < 1e-14, "a = {a}");
        // Limits of the formula: 0 for AR → 0, 2π for AR → ∞.
        assert_eq!(lift_curve_slope(0.0), 0.0);
        assert!((lift_curve_slope(1e12) - 2.0 * PI).abs() < 1e-10);
        // The default geometry has aspect ratio 6.
        let p = crate::physics::PlantParams::default();
        let g = VehicleGeometry::new(&p);
        assert!(
            (g.aspect_ratio - 6.0).abs() < 1e-12,
            "AR = {}",
            g.aspect_ratio
        );
    }
}
