//! Hydrodynamic and hydrostatic loads across the interface (docs/design.md §3.2):
//! strip-theory added mass, quadratic cross-flow and axial drag, wing lift and
//! drag, linear damping, and the restoring vector g(η) with the buoyancy of
//! the wetted volume. All are integrated over the hull slices and wing strips
//! of [`VehicleGeometry`] with the exact wetted fractions of
//! [`super::geometry`], in the density of the medium mix of each element, so
//! they are continuous in (z, θ, t) and equal their single-medium values when
//! λ is exactly 1 or 0.

use nalgebra::{Complex, Matrix3, Matrix6, Vector3, Vector6};
use std::f64::consts::PI;

use super::disturbance::waves::{AiryWave, WaveLine};
use super::geometry::{
    disc_descent, segment_moment_integral, slice_segment_moment, slice_wetted_axial_centroid,
    slice_wetted_fraction, strip_wetted_centroid, strip_wetted_fraction, BoxSpread,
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
/// velocity is h·ν (e.g. h = [0 0 1 y −x 0] for heave at point (x, y)):
/// M_A ← M_A + m h hᵀ. Inlined: it runs for every wetted strip of every
/// right-hand side.
#[inline]
pub fn add_rank_one(m_a: &mut Matrix6<f64>, m: f64, h: &Vector6<f64>) {
    *m_a += (h * h.transpose()) * m;
}

/// Generalized force [f; r × f] of a force f at body point r.
pub fn wrench(r: &Vector3<f64>, f: &Vector3<f64>) -> Vector6<f64> {
    let m = r.cross(f);
    Vector6::new(f.x, f.y, f.z, m.x, m.y, m.z)
}

/// Restoring vector of docs/design.md §3.1 (Fossen's g(η) with a wetted-volume buoyancy):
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
    /// The wave's Froude–Krylov load as the volume integral of −∇p_dyn over
    /// the wetted volume (eq 9–11 closed at the waterline; see
    /// [`hydro_state`]), body axes about the body origin; zero in calm water.
    pub wave_load: Vector6<f64>,
    /// −Ṁ_A⁺ν: the momentum the body gives the water it entrains while an
    /// element's added mass grows (entry); zero for elements whose added mass
    /// shrinks (exit: that momentum is shed into the wake).
    pub entry_momentum: Vector6<f64>,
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

/// A point's depth below the local free surface and below the calm surface,
/// and what its rate needs.
#[derive(Debug, Clone, Copy)]
struct PointDepth {
    /// d = z + ζ(x, y, t): positive when wetted.
    d: f64,
    /// min(z, d): positive when below both the free and the calm surface
    /// (where the wave's pressure decays with depth).
    d_calm: f64,
    /// ∂ζ/∂t at the point.
    zeta_t: f64,
    /// ∇d in NED: (∂ζ/∂x, ∂ζ/∂y, 1).
    grad: Vector3<f64>,
}

impl PointDepth {
    /// ḋ for the point moving with NED velocity `v`: ∂ζ/∂t + ∇d·v.
    #[inline]
    fn rate(&self, v: &Vector3<f64>) -> f64 {
        self.zeta_t + self.grad.dot(v)
    }
}

/// [`PointDepth`] of NED point `p`: in calm water (`wave` None) d = z; in
/// a wave from the phase factor `e` = e^{iθ} at `p`
/// ([`AiryWave::surface_of`]; unused in calm water).
#[inline]
fn depth(wave: Option<&AiryWave>, p: &Vector3<f64>, e: Complex<f64>) -> PointDepth {
    let (zeta, zeta_t, gx, gy) = match wave {
        Some(w) => w.surface_of(e),
        None => (0.0, 0.0, 0.0, 0.0),
    };
    let d = p.z + zeta;
    PointDepth {
        d,
        d_calm: d.min(p.z),
        zeta_t,
        grad: Vector3::new(gx, gy, 1.0),
    }
}

/// The steepest depth increase across a disc or a strip cross-section from
/// the NED depth gradient `grad` (body → NED `r_bn`): its body y and z
/// components, i.e. (R₃₂, R₃₃) of [`disc_descent`] in calm water, tilted by
/// the wave's slope.
#[inline]
fn cross_gradient(r_bn: &Matrix3<f64>, grad: &Vector3<f64>) -> (f64, f64) {
    let b = r_bn.transpose() * grad;
    (b.y, b.z)
}

/// Pieces of a wing strip's chord in the wave-load integral.
const CHORD_SEGMENTS: usize = 4;

/// Time step of the central difference of an element's wetted fraction:
/// the fastest of the depth rates moves the surface by 1e-7 m over it.
#[inline]
fn rate_step(rates: &[f64]) -> f64 {
    let fastest = rates.iter().fold(0.0_f64, |m, r| m.max(r.abs()));
    1e-7 / fastest.max(1e-6)
}

/// A wetted part of an element, for the wave load: volume, centroid and
/// principal second moments about the centroid (∫δδᵀ dV = Σ sₘ eₘeₘᵀ), body
/// axes.
#[derive(Debug, Clone, Copy, PartialEq)]
struct WetPart {
    vol: f64,
    centroid: Vector3<f64>,
    second: [(f64, Vector3<f64>); 3],
}

/// Which components of −∇p_dyn (NED) a part carries: the horizontal ones act
/// on the whole wetted part, the vertical one (zero above the calm surface)
/// on the part below both surfaces.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Components {
    All,
    Horizontal,
    Vertical,
}

/// The load of −∇p_dyn on a wetted part of volume `vol` whose centroid q
/// has the complex pressure `p` and wave vector `w`
/// ([`AiryWave::complex_pressure`]: ∂ⱼG = −Re(wⱼ w P) for G = −∇p_dyn), to
/// second order in the part's size, from its principal second moments
/// ∫δδᵀ dV = Σ sₘ eₘeₘᵀ (`moments`, NED unit eₘ): with
/// S = Σ sₘ eₘeₘᵀ,
/// ∫G dV = M(−Re((V + ½ wᵀSw) w P)) and
/// ∫ (r − q) × G dV = −Re((S w) × (M w) P), M the mask of `which`
/// (exact for a quadratic field). Returns the two, NED. Below the mean
/// surface p_dyn is harmonic: Σₘ (eₘ·w)² = w·w = 0 and Σₘ eₘ × ∂_{eₘ}G = 0
/// over the orthonormal eₘ, so the last moment is subtracted from all three
/// (one direction fewer; none left for the isotropic cross-section of a
/// whole disc).
#[inline]
fn wave_field(
    p: Complex<f64>,
    w: &[Complex<f64>; 3],
    vol: f64,
    moments: &[(f64, Vector3<f64>); 3],
    which: Components,
) -> (Vector3<f64>, Vector3<f64>) {
    let mask = |v: Vector3<f64>| match which {
        Components::All => v,
        Components::Horizontal => Vector3::new(v.x, v.y, 0.0),
        Components::Vertical => Vector3::new(0.0, 0.0, v.z),
    };
    // −Re(c w P) for a complex factor c.
    let field = |c: Complex<f64>| {
        let cp = c * p;
        Vector3::new(-(w[0] * cp).re, -(w[1] * cp).re, -(w[2] * cp).re)
    };
    let mut coef = Complex::new(vol, 0.0);
    let mut extra = Vector3::zeros();
    let shift = if w[2].re != 0.0 { moments[2].0 } else { 0.0 };
    for &(sm, e) in moments {
        let sm = sm - shift;
        if sm == 0.0 {
            continue;
        }
        let ew = w[0] * e.x + w[1] * e.y + w[2] * e.z;
        coef += ew * ew * (0.5 * sm);
        extra += e.cross(&mask(field(ew * sm)));
    }
    (mask(field(coef)), extra)
}

/// −∫ ∇p_dyn dV and −∫ (r − pos) × ∇p_dyn dV over a wetted part given in
/// body axes (centroid and second moments), NED, about the body origin
/// `pos`: [`wave_field`] at the centroid q = pos + R c, with
/// −∫ (r − pos) × ∇p_dyn dV = R c × ∫G dV + ∫ (r − q) × G dV.
fn wave_part(
    wave: &AiryWave,
    pos: &Vector3<f64>,
    r_bn: &Matrix3<f64>,
    t: f64,
    rho: f64,
    part: &WetPart,
    which: Components,
) -> (Vector3<f64>, Vector3<f64>) {
    if part.vol <= 0.0 {
        return (Vector3::zeros(), Vector3::zeros());
    }
    let rc = r_bn * part.centroid;
    let q = pos + rc;
    let (p, w) = wave.complex_pressure(q.x, q.y, q.z, t, rho);
    let moments = part.second.map(|(sm, em)| (sm, r_bn * em));
    let (f, extra) = wave_field(p, &w, part.vol, &moments, which);
    (f, rc.cross(&f) + extra)
}

/// The wetted part of a hull slice [s_a, s_a + Δs] whose disc-centre depth
/// goes from `d_a` to `d_b` (`rho` = κR, ĝ = `descent`), with wetted fraction
/// `f` and mean segment moment `m1` ([`slice_segment_moment`]): volume
/// πR²Δs f; centroid at the wetted part's axial centroid
/// ([`slice_wetted_axial_centroid`]) offset by m₁/(πR² f) along ĝ; second
/// moments of the circular segment at the mid-slice depth (along ĝ and
/// across it), scaled to the slice's wetted volume, and Δs²/12 along the axis.
#[allow(clippy::too_many_arguments)]
fn slice_part(
    s_a: f64,
    ds: f64,
    radius: f64,
    descent: &Vector3<f64>,
    (d_a, d_b): (f64, f64),
    rho: f64,
    f: f64,
    m1: f64,
) -> WetPart {
    let area = PI * radius * radius;
    let vol = area * ds * f;
    let u_ax = slice_wetted_axial_centroid(d_a, d_b, rho);
    let centroid = Vector3::new(s_a + u_ax * ds, 0.0, 0.0) + descent * (m1 / (area * f));
    let r4 = radius.powi(4);
    let (s_gg, s_xx, along) = if descent.norm_squared() > 0.0 {
        let u = (0.5 * (d_a + d_b) / rho).clamp(-1.0, 1.0);
        let sw = (1.0 - u * u).sqrt();
        let a_seg = radius * radius * ((-u).acos() + u * sw);
        if a_seg > 1e-12 * radius * radius {
            let m_seg = 2.0 / 3.0 * radius.powi(3) * sw * sw * sw;
            let i_gg = 2.0 * r4 * (PI / 16.0 + u.asin() / 8.0 - u * sw * (1.0 - 2.0 * u * u) / 8.0);
            let i_xx = 2.0 / 3.0 * r4 * (3.0 * PI / 8.0 - segment_moment_integral(-u));
            let eta = m_seg / a_seg;
            (
                vol * (i_gg / a_seg - eta * eta),
                vol * i_xx / a_seg,
                vol * ds * ds / 12.0,
            )
        } else {
            (0.0, 0.0, vol * ds * ds / 12.0)
        }
    } else {
        // A vertical hull: whole discs over the wetted length f Δs.
        let q = radius * radius / 4.0;
        (vol * q, vol * q, vol * (f * ds).powi(2) / 12.0)
    };
    let g = if descent.norm_squared() > 0.0 {
        *descent
    } else {
        Vector3::y()
    };
    let x = Vector3::x();
    WetPart {
        vol,
        centroid,
        second: [(along, x), (s_gg, g), (s_xx, x.cross(&g))],
    }
}

/// Integrate immersion, buoyancy moment, added mass, damping, the wave load
/// and the entry momentum over the hull slices and wing strips at position
/// `pos` (NED), attitude `r_bn` (body → NED, eq 2), body velocity `nu`,
/// time `t`. No heap allocation.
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
///
/// Wave load (docs/disturbances.md, "One wave load"): the buoyancy ρ_w g ∇λ
/// is the volume integral of −∇(ρ_w g z) over the volume below the local
/// surface, so the wave's share of the pressure load is the volume integral
/// of −∇p_dyn over that same volume, −∫ ∇p_dyn dV and −∫ r × ∇p_dyn dV
/// (equal, by Gauss, to eq 10, 11 over the wetted surface closed at the
/// waterline). Per element, ∇p_dyn is taken at the centroid of the wetted
/// part (exact for a linear field; error (kR)²/8 and (kΔs)²/24), its
/// vertical component, which vanishes above the calm surface, over the part
/// below both surfaces. Evaluation: e^{iθ} at the equally spaced hull
/// stations and strip mid-chords, and P = −ρ_w g ζ_a e^{iθ − kz} at the
/// centroids of wholly wetted slices and strips below the mean surface, by
/// the recurrence of [`WaveLine`] (a complex multiply per element in place
/// of sin_cos and exp); a wholly wetted slice is a whole disc (centroid on
/// the axis at mid-slice, second moments R²/4 across and Δs²/12 along, none
/// of the circular-segment closed forms); the load is summed in NED about
/// the body origin and turned to body axes once.
///
/// Entry momentum: −Σ (ṁ)⁺ h (h·ν) over the elements' added-mass terms,
/// ṁ the rate of an element's added mass (its wetted fraction differentiated
/// along the motion of the body and the surface). An element whose added
/// mass grows accelerates the fluid it entrains from rest, an inelastic
/// exchange: with it the momentum (M_RB + M_A)ν is conserved through an
/// entry and ½νᵀṀ⁺ν is dissipated; an element whose added mass shrinks
/// leaves its fluid's momentum in the wake (no term).
pub fn hydro_state(
    ctx: &HydroContext<'_>,
    t: f64,
    pos: &Vector3<f64>,
    r_bn: &Matrix3<f64>,
    nu: &Vector6<f64>,
) -> HydroState {
    if ctx.wave.is_some() {
        hydro_state_in::<true>(ctx, t, pos, r_bn, nu)
    } else {
        hydro_state_in::<false>(ctx, t, pos, r_bn, nu)
    }
}

/// [`hydro_state`] with the wave of `ctx` (`WAVE`) or in calm water (the
/// calm-water instance carries none of the wave's code).
fn hydro_state_in<const WAVE: bool>(
    ctx: &HydroContext<'_>,
    t: f64,
    pos: &Vector3<f64>,
    r_bn: &Matrix3<f64>,
    nu: &Vector6<f64>,
) -> HydroState {
    let wave_of = if WAVE { ctx.wave } else { None };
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
    // d/dt of the third row of R (Ṙ = R S(ω)): ṙ₃ = r₃ × ω.
    let r3 = r_bn.row(2).transpose();
    let r3_rate = r3.cross(&omega);
    let rho_disc_rate = if kappa > 1e-300 {
        radius * (r3[1] * r3_rate[1] + r3[2] * r3_rate[2]) / kappa
    } else {
        0.0
    };
    // NED velocity of body point b.
    let velocity = |b: &Vector3<f64>| r_bn * (nu1 + omega.cross(b));

    let mut v_wet = 0.0;
    let mut v_dry = 0.0;
    let mut s1 = Vector3::zeros();
    let mut m_a = Matrix6::zeros();
    let mut damp = Vector6::zeros();
    let mut entry = Vector6::zeros();
    // The wave load, NED, about the body origin (rotated to body axes once,
    // at the end).
    let mut wave_force = Vector3::zeros();
    let mut wave_moment = Vector3::zeros();
    // P = amp e^{iθ − k max(z, 0)} ([`AiryWave::complex_pressure`]), and w
    // below the mean surface.
    let amp = wave_of.map_or(0.0, |w| -rho_w * w.g * w.amplitude);
    let below = ctx
        .wave
        .map_or([Complex::new(0.0, 0.0); 3], |w| w.wave_vector(true));
    let (col1, col2) = (r_bn.column(1).into_owned(), r_bn.column(2).into_owned());
    // Whole discs below the mean surface: (a·w)² and Σ cP, Σ cP s, Σ sP.
    let disc_aw = below[0] * axis.x + below[1] * axis.y + below[2] * axis.z;
    let disc_aw2 = disc_aw * disc_aw;
    let mut discs = [Complex::new(0.0, 0.0); 3];

    // Hull slices. In a wave, e^{iθ} at the stations and e^{iθ − kz} at the
    // slice midpoints (the centroids of whole wetted discs) by recurrence
    // along the axis ([`WaveLine`]: the stations are equally spaced).
    let mut stations_wave = wave_of.map(|w| WaveLine::new(w, *pos, axis, t, false));
    let mut mids_wave = wave_of.map(|w| WaveLine::new(w, *pos, axis, t, true));
    let mut station = |s: f64| {
        let e = match (wave_of, stations_wave.as_mut()) {
            (Some(w), Some(line)) => line.at(w, s),
            _ => Complex::new(0.0, 0.0),
        };
        depth(wave_of, &(pos + axis * s), e)
    };
    let station_rate = |s: f64, d: &PointDepth| d.rate(&velocity(&Vector3::new(s, 0.0, 0.0)));
    let mut s_prev = g.stations[0];
    let mut d_prev = station(s_prev);
    for &s_next in &g.stations[1..] {
        let d_next = station(s_next);
        let ds = s_next - s_prev;
        let s = 0.5 * (s_prev + s_next);
        // The local surface's tilt across the disc: the attitude's, and in a
        // wave also the surface slope (mean of the slice's two ends).
        // In a wave, a slice whose both ends lie deeper than R |∇d| (≥ κR,
        // κ ≤ |Rᵀ∇d| = |∇d|) is wholly wet: f = 1, e = 0 and m̄₁ = 0 exactly
        // as the closed forms give them, whatever the tilt.
        let mut deep = false;
        let (descent_w, rho_w_disc) = if wave_of.is_some() {
            let grad = (d_prev.grad + d_next.grad) * 0.5;
            let d_min = d_prev.d.min(d_next.d);
            deep =
                d_min > 0.0 && d_min * d_min > radius * radius * grad.norm_squared() * (1.0 + 1e-9);
            if deep {
                (descent, rho_disc) // (unused: m̄₁ = 0, f = 1)
            } else {
                let (gy, gz) = cross_gradient(r_bn, &grad);
                let (dsc, kap) = disc_descent(gy, gz);
                (dsc, kap * radius)
            }
        } else {
            (descent, rho_disc)
        };
        let (f, e) = if deep {
            (1.0, 0.0)
        } else {
            (
                slice_wetted_fraction(d_prev.d, d_next.d, rho_w_disc),
                slice_wetted_fraction(-d_prev.d, -d_next.d, rho_w_disc),
            )
        };
        let vol = area * ds;
        v_wet += vol * f;
        v_dry += vol * e;
        if f > 0.0 {
            let m1 = if deep {
                0.0
            } else {
                slice_segment_moment(d_prev.d, d_next.d, rho_w_disc, radius)
            };
            let moment = Vector3::new(vol * f * s, 0.0, 0.0) + descent_w * (m1 * ds);
            s1 += moment;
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
            if let Some(wave) = wave_of {
                let (da, db) = (d_prev.d_calm, d_next.d_calm);
                let same = da == d_prev.d && db == d_next.d;
                let fc = if same {
                    f
                } else if da.min(db) > rho_disc {
                    1.0 // (as the closed form gives it: wholly below)
                } else {
                    slice_wetted_fraction(da, db, rho_disc)
                };
                // One region for every component when the slice is wetted
                // only below the calm surface or wholly below both surfaces;
                // otherwise the horizontal components on the wetted part
                // and the vertical one on the part below both surfaces.
                let all = same || (f >= 1.0 && fc >= 1.0);
                let which = if all {
                    Components::All
                } else {
                    Components::Horizontal
                };
                let q = pos + axis * s;
                let (fw, mw) = if f >= 1.0 && all && q.z > 0.0 {
                    // A whole disc slice below the mean surface, every
                    // component: of [`wave_field`] only the axial moment
                    // s = vol (Δs²/12 − R²/4) is left (the cross-section's
                    // R²/4 is the shift), so ∫G dV = −Re(c P w) with
                    // c = vol + ½ s (a·w)² and ∫ (r − q) × G dV =
                    // −s Re(P (a·w) a × w): accumulated as the complex sums
                    // Σ cP, Σ cP s_mid and Σ sP (`discs`), turned into
                    // vectors once.
                    let p = mids_wave.as_mut().expect("a wave").at(wave, s) * amp;
                    let sm = vol * (ds * ds / 12.0 - radius * radius / 4.0);
                    let cp = (disc_aw2 * (0.5 * sm) + vol) * p;
                    discs[0] += cp;
                    discs[1] += cp * s;
                    discs[2] += p * sm;
                    (Vector3::zeros(), Vector3::zeros())
                } else if f >= 1.0 {
                    // A whole disc slice: centroid on the axis at mid-slice,
                    // second moments vol Δs²/12 along the axis and vol R²/4
                    // across it (isotropic: any orthonormal pair across, the
                    // body y and z axes), as [`slice_part`] gives for f = 1.
                    let (p, w) = match mids_wave.as_mut() {
                        Some(line) if q.z > 0.0 => (line.at(wave, s) * amp, below),
                        _ => wave.complex_pressure(q.x, q.y, q.z, t, rho_w),
                    };
                    let across = vol * radius * radius / 4.0;
                    let moments = [(vol * ds * ds / 12.0, axis), (across, col1), (across, col2)];
                    let (fw, extra) = wave_field(p, &w, vol, &moments, which);
                    (fw, (axis * s).cross(&fw) + extra)
                } else {
                    let wet = slice_part(
                        s_prev,
                        ds,
                        radius,
                        &descent_w,
                        (d_prev.d, d_next.d),
                        rho_w_disc,
                        f,
                        m1,
                    );
                    wave_part(wave, pos, r_bn, t, rho_w, &wet, which)
                };
                wave_force += fw;
                wave_moment += mw;
                if !all && fc > 0.0 {
                    let m1c = slice_segment_moment(da, db, rho_disc, radius);
                    let calm =
                        slice_part(s_prev, ds, radius, &descent, (da, db), rho_disc, fc, m1c);
                    let (fw, mw) =
                        wave_part(wave, pos, r_bn, t, rho_w, &calm, Components::Vertical);
                    wave_force += fw;
                    wave_moment += mw;
                }
            }
        }
        if f < 1.0 && d_prev.d.max(d_next.d) > -rho_w_disc - 1e-6 {
            // Rate of the wetted fraction along the motion, central difference
            // (the disc's tilt changes with the attitude; the slow change of
            // the wave's slope is left out).
            let (ra, rb) = (station_rate(s_prev, &d_prev), station_rate(s_next, &d_next));
            if ra.max(rb) > -rho_disc_rate.abs() {
                // (Otherwise every point of the slice rises: it cannot wet more.)
                let dt = rate_step(&[ra, rb, rho_disc_rate]);
                let at = |k: f64| {
                    slice_wetted_fraction(
                        d_prev.d + k * dt * ra,
                        d_next.d + k * dt * rb,
                        (rho_w_disc + k * dt * rho_disc_rate).max(0.0),
                    )
                };
                let f_rate = (at(1.0) - at(-1.0)) / (2.0 * dt);
                if f_rate > 0.0 {
                    // (ṁ)⁺ along the slice's added-mass directions (the terms of
                    // m_a above with mc → ρ_w vol ḟ).
                    let md = rho_w * vol * f_rate;
                    let s2 = s * s + ds * ds / 12.0;
                    let (hy, hz) = (nu[1] + s * nu[5], nu[2] - s * nu[4]);
                    entry[0] -= v.added_mass_surge * md * nu[0];
                    entry[1] -= md * hy;
                    entry[2] -= md * hz;
                    entry[4] -= md * (s2 * nu[4] - s * nu[2]);
                    entry[5] -= md * (s2 * nu[5] + s * nu[1]);
                }
            }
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

    if wave_of.is_some() {
        // −Re(Z w) for a complex sum Z.
        let field = |z: Complex<f64>| {
            Vector3::new(-(below[0] * z).re, -(below[1] * z).re, -(below[2] * z).re)
        };
        let axw = Vector3::new(
            below[2] * axis.y - below[1] * axis.z,
            below[0] * axis.z - below[2] * axis.x,
            below[1] * axis.x - below[0] * axis.y,
        );
        wave_force += field(discs[0]);
        wave_moment += axis.cross(&field(discs[1]))
            - Vector3::new(
                (discs[2] * disc_aw * axw.x).re,
                (discs[2] * disc_aw * axw.y).re,
                (discs[2] * disc_aw * axw.z).re,
            );
    }

    // Wing strips.
    if !g.strips.is_empty() {
        let c = g.wing_chord;
        let th = g.wing_thickness;
        let a = v.wing_lift_scale * lift_curve_slope(g.aspect_ratio);
        let induced = 1.0 / (PI * v.wing_oswald * g.aspect_ratio);
        let (r32, r33) = (r_bn[(2, 1)], r_bn[(2, 2)]);
        let (r32_rate, r33_rate) = (r3_rate[1], r3_rate[2]);
        // In a wave, e^{iθ} at the mid-chord points of the strips and
        // e^{iθ − kz} at the centroids of whole strips (the same points) by
        // recurrence along the span ([`WaveLine`]), and at the leading and
        // trailing edges e^{iθ} e^{±i a c/2}, a = −k (R₁₁ cos β + R₂₁ sin β)
        // the phase rate along the body x axis.
        let span_rc = if wave_of.is_some() {
            r_bn * Vector3::new(g.wing_x, 0.0, g.wing_z)
        } else {
            Vector3::zeros()
        };
        let span_base = pos + span_rc;
        let mut span_wave = ctx
            .wave
            .map(|w| WaveLine::new(w, span_base, col1, t, false));
        let mut span_decay = wave_of.map(|w| WaveLine::new(w, span_base, col1, t, true));
        let half_chord = axis * (0.5 * c);
        let chord_rot = wave_of.map_or(Complex::new(1.0, 0.0), |w| {
            let (sn, cs) = (-w.k * (axis.x * w.cos_beta + axis.y * w.sin_beta) * 0.5 * c).sin_cos();
            Complex::new(cs, sn)
        });
        for strip in &g.strips {
            let le = Vector3::new(g.wing_x + 0.5 * c, strip.y, g.wing_z);
            let te = Vector3::new(g.wing_x - 0.5 * c, strip.y, g.wing_z);
            let (d_le, d_te) = match (wave_of, span_wave.as_mut()) {
                (Some(w), Some(line)) => {
                    let e = line.at(w, strip.y);
                    let q = span_base + col1 * strip.y;
                    (
                        depth(wave_of, &(q + half_chord), e * chord_rot),
                        depth(wave_of, &(q - half_chord), e * chord_rot.conj()),
                    )
                }
                _ => {
                    let zero = Complex::new(0.0, 0.0);
                    (
                        depth(wave_of, &(pos + r_bn * le), zero),
                        depth(wave_of, &(pos + r_bn * te), zero),
                    )
                }
            };
            let (b32, b33) = if wave_of.is_some() {
                cross_gradient(r_bn, &((d_le.grad + d_te.grad) * 0.5))
            } else {
                (r32, r33)
            };
            let spread = BoxSpread::new(b33, th, b32, strip.dy);
            let spread_calm = BoxSpread::new(r33, th, r32, strip.dy);
            let f = strip_wetted_fraction(d_te.d, d_le.d, &spread);
            let e = strip_wetted_fraction(-d_te.d, -d_le.d, &spread);
            let vol = c * th * strip.dy;
            let r = Vector3::new(g.wing_x, strip.y, g.wing_z);
            v_wet += vol * f;
            v_dry += vol * e;
            let h = Vector6::new(0.0, 0.0, 1.0, strip.y, -g.wing_x, 0.0);
            let m_strip = rho_w * PI * 0.25 * c * c * strip.dy;
            if f > 0.0 {
                s1 += r * (vol * f);
                add_rank_one(&mut m_a, m_strip * f, &h);
                let whole = f >= 1.0
                    && ((d_te.d_calm == d_te.d && d_le.d_calm == d_le.d)
                        || strip_wetted_fraction(d_te.d_calm, d_le.d_calm, &spread_calm) >= 1.0);
                if let (Some(wave), true) = (wave_of, whole) {
                    // Wholly wetted below the calm surface: the box itself,
                    // with its second moments along the body axes.
                    let rc = span_rc + col1 * strip.y;
                    let q = pos + rc;
                    let (p, w) = match span_decay.as_mut() {
                        Some(line) if q.z > 0.0 => (line.at(wave, strip.y) * amp, below),
                        _ => wave.complex_pressure(q.x, q.y, q.z, t, rho_w),
                    };
                    let moments = [
                        (vol * c * c / 12.0, axis),
                        (vol * strip.dy * strip.dy / 12.0, col1),
                        (vol * th * th / 12.0, col2),
                    ];
                    let (fw, extra) = wave_field(p, &w, vol, &moments, Components::All);
                    wave_force += fw;
                    wave_moment += rc.cross(&fw) + extra;
                } else if let Some(wave) = wave_of {
                    // The chord in CHORD_SEGMENTS pieces (the depth is linear
                    // along it), each with its own wetted part and centroid:
                    // the pressure gradient varies along the chord (k c).
                    let n = CHORD_SEGMENTS as f64;
                    let lerp = |a: f64, b: f64, u: f64| a + (b - a) * u;
                    for j in 0..CHORD_SEGMENTS {
                        let (u0, u1) = (j as f64 / n, (j + 1) as f64 / n);
                        let seg = |d0: f64, d1: f64, spread: &BoxSpread| {
                            let (fs, xs) =
                                strip_wetted_centroid(lerp(d0, d1, u0), lerp(d0, d1, u1), spread);
                            let v = vol / n * fs;
                            WetPart {
                                vol: v,
                                centroid: te + (le - te) * lerp(u0, u1, xs),
                                second: [
                                    (v * (c * fs / n).powi(2) / 12.0, Vector3::x()),
                                    (v * strip.dy * strip.dy / 12.0, Vector3::y()),
                                    (v * th * th / 12.0, Vector3::z()),
                                ],
                            }
                        };
                        let wet = seg(d_te.d, d_le.d, &spread);
                        if wet.vol <= 0.0 {
                            continue;
                        }
                        let mut add = |part: &WetPart, which: Components| {
                            let (fw, mw) = wave_part(wave, pos, r_bn, t, rho_w, part, which);
                            wave_force += fw;
                            wave_moment += mw;
                        };
                        if d_te.d_calm == d_te.d && d_le.d_calm == d_le.d {
                            add(&wet, Components::All);
                        } else {
                            let calm = seg(d_te.d_calm, d_le.d_calm, &spread_calm);
                            add(&wet, Components::Horizontal);
                            add(&calm, Components::Vertical);
                        }
                    }
                }
            }
            if f < 1.0 && d_te.d.max(d_le.d) > -spread.half_range() - 1e-6 {
                // The cross-section's spread changes with the attitude (the
                // slow change of the wave's slope is left out).
                let spread_rate = 0.5 * (r33_rate.abs() * th + r32_rate.abs() * strip.dy);
                let (r_te, r_le) = (d_te.rate(&velocity(&te)), d_le.rate(&velocity(&le)));
                if r_te.max(r_le) > -spread_rate {
                    let dt = rate_step(&[r_te, r_le, spread_rate]);
                    let at = |k: f64| {
                        let sp = BoxSpread::new(
                            b33 + k * dt * r33_rate,
                            th,
                            b32 + k * dt * r32_rate,
                            strip.dy,
                        );
                        strip_wetted_fraction(d_te.d + k * dt * r_te, d_le.d + k * dt * r_le, &sp)
                    };
                    let f_rate = (at(1.0) - at(-1.0)) / (2.0 * dt);
                    if f_rate > 0.0 {
                        entry -= h * (m_strip * f_rate * h.dot(nu));
                    }
                }
            }
            let rho = rho_w * f + rho_a * e;
            let vl = nu1 + omega.cross(&r);
            let (fx, fz) =
                wing_section_force(vl.x, vl.z, rho, c, a, v.wing_cd0, v.wing_cd90, induced);
            damp += wrench(&r, &Vector3::new(fx * strip.dy, 0.0, fz * strip.dy));
        }
    }

    let (wf, wm) = (
        r_bn.transpose() * wave_force,
        r_bn.transpose() * wave_moment,
    );
    let wave_load = Vector6::new(wf.x, wf.y, wf.z, wm.x, wm.y, wm.z);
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
        wave_load,
        entry_momentum: entry,
    }
}

#[cfg(test)]
mod reference;

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::FRAC_PI_2;

    /// A deterministic uniform sampler (64-bit LCG) in [lo, hi).
    struct Lcg(u64);
    impl Lcg {
        fn next(&mut self, lo: f64, hi: f64) -> f64 {
            self.0 = self
                .0
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            lo + (hi - lo) * ((self.0 >> 11) as f64 / (1u64 << 53) as f64)
        }
    }

    /// The fields of a [`HydroState`] compared by the equivalence test: wave
    /// load force and moment, entry momentum, added mass, damping, first
    /// moment, immersion.
    fn fields(h: &HydroState) -> [Vec<f64>; 7] {
        [
            h.wave_load.as_slice()[..3].to_vec(),
            h.wave_load.as_slice()[3..].to_vec(),
            h.entry_momentum.as_slice().to_vec(),
            h.added_mass.as_slice().to_vec(),
            h.damping.as_slice().to_vec(),
            h.first_moment.as_slice().to_vec(),
            vec![h.immersion],
        ]
    }

    /// Names of [`fields`].
    const FIELDS: [&str; 7] = [
        "wave force",
        "wave moment",
        "entry momentum",
        "added mass",
        "damping",
        "first moment",
        "immersion",
    ];

    /// The bound of each field of [`fields`] over its scale ([`scales`]):
    /// 1e-10, and 1e-8 for the entry momentum, whose central difference of
    /// wetted fractions over a time step that moves the surface by 1e-7 m
    /// turns a depth rounding of ~1e-15 m into ~1e-8 of the rate.
    const TIGHT: [f64; 7] = [1e-10, 1e-10, 1e-8, 1e-10, 1e-10, 1e-10, 1e-10];

    /// The largest |aᵢ − bᵢ| of each field.
    fn field_differences(a: &[Vec<f64>; 7], b: &[Vec<f64>; 7]) -> [f64; 7] {
        std::array::from_fn(|i| {
            a[i].iter()
                .zip(&b[i])
                .fold(0.0_f64, |m, (x, y)| m.max((x - y).abs()))
        })
    }

    /// The scale of each field of [`fields`] at one sample: the wave load of
    /// the whole volume at the surface, ρ_w g ζ_a k ∇, with its second-order
    /// terms (1 + (k L)²), and that times L for the moment; ρ_w ∇ |ν|²/R (an
    /// element's added mass changing over a depth R at the speed |ν|, times
    /// |ν|) for the entry momentum; ρ_w ∇ (1 + L²) for the added mass; the
    /// quadratic drag of the hull and wings at |ν| and the linear damping
    /// for −D(ν)ν; ∇ L for S₁; 1 for λ.
    fn scales(ctx: &HydroContext<'_>, nu: &Vector6<f64>) -> [f64; 7] {
        let g = ctx.geometry;
        let wave = ctx.wave.expect("a wave");
        let rho = ctx.environment.rho_water;
        let length = ctx.vehicle.l_u + ctx.vehicle.l_d;
        let speed = nu.norm().max(1e-3);
        let force =
            rho * wave.g * wave.amplitude * wave.k * g.volume * (1.0 + (wave.k * length).powi(2));
        let linear = ctx
            .vehicle
            .linear_damping_water
            .iter()
            .fold(0.0_f64, |m, d| m.max(d.abs()));
        [
            force,
            force * length,
            rho * g.volume * speed * speed / g.radius,
            rho * g.volume * (1.0 + length * length),
            rho * (g.radius * length + g.wing_chord * 1.2) * speed * speed + linear * speed,
            g.volume * length,
            1.0,
        ]
    }

    /// In calm water [`hydro_state`] is the reference bit for bit (the wave
    /// load is zero, nothing else changed), over the pose families of the
    /// equivalence test at three resolutions.
    #[test]
    fn calm_water_hydro_state_is_the_reference_bit_for_bit() {
        let mut rng = Lcg(0x0ca1_3000_5eed_0001);
        for (slices, strips) in [(40, 6), (7, 3), (80, 12)] {
            let mut p = crate::physics::PlantParams::default();
            p.numerics.hull_slices = slices;
            p.numerics.wing_strips = strips;
            let geometry = VehicleGeometry::new(&p);
            let ctx = HydroContext {
                geometry: &geometry,
                vehicle: &p.vehicle,
                environment: &p.environment,
                wave: None,
            };
            for (_, z, pitch, roll) in FAMILIES {
                for _ in 0..40 {
                    let pos = Vector3::new(rng.next(-20.0, 20.0), 0.0, rng.next(z.0, z.1));
                    let r_bn = crate::physics::kinematics::rotation(
                        rng.next(roll.0, roll.1),
                        rng.next(pitch.0, pitch.1),
                        rng.next(-3.1, 3.1),
                    );
                    let nu = Vector6::from_fn(|_, _| rng.next(-2.0, 2.0));
                    let t = rng.next(0.0, 60.0);
                    let new = hydro_state(&ctx, t, &pos, &r_bn, &nu);
                    assert_eq!(new, reference::hydro_state(&ctx, t, &pos, &r_bn, &nu));
                    assert_eq!(new.wave_load, Vector6::zeros());
                }
            }
        }
    }

    /// A range [lo, hi) of the sampler.
    type Range = (f64, f64);

    /// Poses of the sampled equivalence test: (name, depth range of the body
    /// origin, pitch range, roll range), yaw anywhere.
    const FAMILIES: [(&str, Range, Range, Range); 6] = [
        ("submerged", (1.6, 4.0), (-1.2, 1.2), (-3.1, 3.1)),
        ("crossing", (-0.7, 0.7), (-1.4, 1.4), (-0.9, 0.9)),
        (
            "near level, wings cut",
            (-0.12, 0.12),
            (-0.08, 0.08),
            (-0.3, 0.3),
        ),
        ("near vertical", (-1.0, 1.2), (1.45, FRAC_PI_2), (-0.5, 0.5)),
        (
            "nose down near vertical",
            (-1.8, 0.4),
            (-FRAC_PI_2, -1.45),
            (-0.5, 0.5),
        ),
        ("in air", (-5.0, -2.6), (-1.0, 1.0), (-0.5, 0.5)),
    ];

    /// Waves of the equivalence test: (ζ_a, ω, β). The default wave
    /// (kR = 0.024), the docs' piercing-pose wave, and steep short waves
    /// with kR = 0.39 and 0.88 (λ = 0.96 m and 0.43 m, steepness k ζ_a 0.33
    /// and 0.44), head, beam and oblique.
    const WAVES: [(f64, f64, f64); 6] = [
        (0.1, 2.0, 0.0),
        (0.1, 3.0, 0.5),
        (0.05, 8.0, FRAC_PI_2),
        (0.05, 8.0, -2.3),
        (0.03, 12.0, 0.9),
        (0.4, 0.7, 3.0),
    ];

    /// The wave load (and every other field of [`HydroState`]) of
    /// [`hydro_state`] equals the implementation before the recurrences
    /// ([`reference::hydro_state`]) over 3 resolutions × 6 waves × 6 pose
    /// families × 40 samples (poses, velocities, times t ∈ [0, 60] s).
    ///
    /// Bound, per field: [`TIGHT`] of its scale ([`scales`]), or, where the
    /// reference itself is ill-conditioned, 4 times its own spread when its
    /// phase is moved by 64 ε (1 + |θ|) (t → t ± δt: the size of the
    /// recurrence's error, [`WaveLine`], and of the reference's own rounding
    /// of θ) or an Euler angle by 64 ε (which moves the end depths of a
    /// slice apart by a few ulps, as the recurrence's rounding does). That
    /// happens where a slice lies nearly level across the
    /// surface: its wetted fraction and axial centroid are differences of
    /// closed forms over the end depths d_a, d_b that amplify a depth change
    /// δd by κR/|d_b − d_a| and (κR/|d_b − d_a|)² (the fully wetted slice's
    /// axial centroid, ½ here, comes out of the same closed form there).
    #[test]
    fn hydro_state_equals_the_reference_over_sampled_poses_and_waves() {
        let mut rng = Lcg(0x5eed_1234_abcd_0042);
        let mut worst = [0.0_f64; 7];
        let mut worst_allowed = [0.0_f64; 7];
        let mut worst_tight = [0.0_f64; 7];
        let mut noisy = [0_usize; 7];
        let mut samples = 0;
        let mut wet_wave = 0;
        for (slices, strips) in [(40, 6), (7, 3), (80, 12)] {
            for (amplitude, omega, heading) in WAVES {
                let mut p = crate::physics::PlantParams::default();
                p.numerics.hull_slices = slices;
                p.numerics.wing_strips = strips;
                p.waves.enabled = true;
                p.waves.amplitude = amplitude;
                p.waves.omega = omega;
                p.waves.heading = heading;
                let geometry = VehicleGeometry::new(&p);
                let wave = AiryWave::new(&p.waves, p.environment.gravity);
                let ctx = HydroContext {
                    geometry: &geometry,
                    vehicle: &p.vehicle,
                    environment: &p.environment,
                    wave: Some(&wave),
                };
                for (family, z, pitch, roll) in FAMILIES {
                    for _ in 0..40 {
                        let pos = Vector3::new(
                            rng.next(-20.0, 20.0),
                            rng.next(-20.0, 20.0),
                            rng.next(z.0, z.1),
                        );
                        let angles = (
                            rng.next(roll.0, roll.1),
                            rng.next(pitch.0, pitch.1),
                            rng.next(-3.1, 3.1),
                        );
                        let r_bn =
                            crate::physics::kinematics::rotation(angles.0, angles.1, angles.2);
                        let nu = Vector6::from_fn(|i, _| {
                            if i < 3 {
                                rng.next(-3.0, 3.0)
                            } else {
                                rng.next(-2.0, 2.0)
                            }
                        });
                        let t = rng.next(0.0, 60.0);
                        let old = reference::hydro_state(&ctx, t, &pos, &r_bn, &nu);
                        let new = fields(&hydro_state(&ctx, t, &pos, &r_bn, &nu));
                        samples += 1;
                        if old.wave_load.norm() > 0.0 {
                            wet_wave += 1;
                        }
                        let old = fields(&old);
                        let theta = wave.omega * t + wave.k * pos.xy().norm();
                        let dt = 64.0 * f64::EPSILON * (1.0 + theta) / wave.omega;
                        let da = 64.0 * f64::EPSILON;
                        let mut spread = [0.0_f64; 7];
                        for (tp, a) in [
                            (t - dt, angles),
                            (t + dt, angles),
                            (t, (angles.0 + da, angles.1, angles.2)),
                            (t, (angles.0, angles.1 + da, angles.2)),
                            (t, (angles.0, angles.1 - da, angles.2)),
                            (t, (angles.0, angles.1, angles.2 + da)),
                        ] {
                            let r = crate::physics::kinematics::rotation(a.0, a.1, a.2);
                            let moved = fields(&reference::hydro_state(&ctx, tp, &pos, &r, &nu));
                            let d = field_differences(&moved, &old);
                            for i in 0..7 {
                                spread[i] = spread[i].max(d[i]);
                            }
                        }
                        let diff = field_differences(&new, &old);
                        let scale = scales(&ctx, &nu);
                        for i in 0..7 {
                            let tight = TIGHT[i] * scale[i];
                            let allowed = tight.max(4.0 * spread[i]);
                            if allowed > tight {
                                noisy[i] += 1;
                            } else {
                                worst_tight[i] = worst_tight[i].max(diff[i] / scale[i]);
                            }
                            worst[i] = worst[i].max(diff[i] / scale[i]);
                            worst_allowed[i] = worst_allowed[i].max(diff[i] / allowed);
                            assert!(
                                diff[i] <= allowed,
                                "{}: {:e} > {allowed:e} (scale {:e}; {family}, {slices}/{strips}, \
                                 wave {amplitude} {omega} {heading}, pos {pos:?}, \
                                 (φ, θ, ψ) {angles:?}, t {t}, nu {nu:?})",
                                FIELDS[i],
                                diff[i],
                                scale[i]
                            );
                        }
                    }
                }
            }
        }
        for i in 0..7 {
            println!(
                "{:<15} worst difference / scale {:.2e} ({:.2e} where the reference's spread is \
                 below the tight bound), / bound {:.2e}; spread above the tight bound in {} samples",
                FIELDS[i], worst[i], worst_tight[i], worst_allowed[i], noisy[i]
            );
        }
        println!("{samples} samples, {wet_wave} with a wave load");
        assert!(wet_wave > samples / 2);
    }

    /// add_rank_one adds (h hᵀ) m bit for bit, symmetric, onto what is there.
    #[test]
    fn add_rank_one_adds_m_h_h_transpose_bit_for_bit() {
        let h = Vector6::new(0.0, 0.3, 1.0, -0.17, -1.25, 0.0);
        let start = Matrix6::from_fn(|i, j| (i * j + i + j) as f64 * 0.01);
        let mut m_a = start;
        add_rank_one(&mut m_a, 0.7, &h);
        assert_eq!(m_a, start + (h * h.transpose()) * 0.7);
        let d = m_a - start;
        assert_eq!(d, d.transpose());
        assert_eq!(d[(2, 4)], (1.0 * -1.25) * 0.7);
    }

    /// README (rationale of the wing lift scale): lift slope 2πAR/(AR+2) = 4.71 /rad at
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
