//! The wave load as it was before the recurrences (commit e47efe0), kept verbatim as a
//! test-only reference: [`hydro_state`] here is the implementation that
//! [`super::hydro_state`] replaced, evaluating every station, centroid and
//! chord piece afresh with [`AiryWave::surface_at`] and
//! [`AiryWave::complex_pressure`], and every wetted part with the closed
//! forms of [`super::super::geometry`]. The equivalence tests of
//! `super::tests` compare the two.

use nalgebra::{Matrix3, Matrix6, Vector3, Vector6};
use std::f64::consts::PI;

use super::super::disturbance::waves::AiryWave;
use super::super::geometry::{
    disc_descent, segment_moment_integral, slice_segment_moment, slice_wetted_axial_centroid,
    slice_wetted_fraction, strip_wetted_centroid, strip_wetted_fraction, BoxSpread,
};
use super::{
    add_rank_one, crossflow_drag, lift_curve_slope, wing_section_force, wrench, HydroContext,
    HydroState,
};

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

/// [`PointDepth`] of NED point `p` at `t`.
#[inline]
fn depth(ctx: &HydroContext<'_>, p: &Vector3<f64>, t: f64) -> PointDepth {
    let (zeta, zeta_t, gx, gy) = match ctx.wave {
        Some(w) => w.surface_at(p.x, p.y, t),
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

/// −∫ ∇p_dyn dV and −∫ r × ∇p_dyn dV over a wetted part, body axes about the
/// body origin, to second order in the part's size: with G = −∇p_dyn taken
/// at the centroid c and its derivatives from the complex form
/// ([`AiryWave::complex_pressure`]: ∂ⱼG = −Re(wⱼ w P)),
/// ∫G dV = V G + ½ Σ sₘ ∂²_{eₘ}G and ∫ r × G dV = c × ∫G dV + Σ sₘ eₘ × ∂_{eₘ}G
/// (exact for a quadratic field; p_dyn is harmonic below the mean surface,
/// so for a disc the cross-section terms reduce to the axial derivative).
fn wave_part(
    wave: &AiryWave,
    pos: &Vector3<f64>,
    r_bn: &Matrix3<f64>,
    t: f64,
    rho: f64,
    part: &WetPart,
    which: Components,
) -> Vector6<f64> {
    if part.vol <= 0.0 {
        return Vector6::zeros();
    }
    let q = pos + r_bn * part.centroid;
    let (p, w) = wave.complex_pressure(q.x, q.y, q.z, t, rho);
    let mask = |v: Vector3<f64>| match which {
        Components::All => v,
        Components::Horizontal => Vector3::new(v.x, v.y, 0.0),
        Components::Vertical => Vector3::new(0.0, 0.0, v.z),
    };
    // −Re(c w P) for a complex factor c.
    let field = |c: nalgebra::Complex<f64>| {
        let cp = c * p;
        Vector3::new(-(w[0] * cp).re, -(w[1] * cp).re, -(w[2] * cp).re)
    };
    let mut force = mask(field(nalgebra::Complex::new(part.vol, 0.0)));
    let mut extra = Vector3::zeros();
    // Below the mean surface p_dyn is harmonic: Σₘ (eₘ·w)² = w·w = 0 and
    // Σₘ eₘ × ∂_{eₘ}G = 0 over the orthonormal eₘ, so a common part of the
    // three moments drops out (one direction fewer; none left for the
    // isotropic cross-section of a whole disc).
    let shift = if w[2].re != 0.0 {
        part.second[2].0
    } else {
        0.0
    };
    for (sm, em) in part.second {
        let sm = sm - shift;
        if sm == 0.0 {
            continue;
        }
        let e = r_bn * em;
        let ew = w[0] * e.x + w[1] * e.y + w[2] * e.z;
        force += mask(field(ew * ew * (0.5 * sm)));
        extra += e.cross(&mask(field(ew * sm)));
    }
    let f = r_bn.transpose() * force;
    let m = part.centroid.cross(&f) + r_bn.transpose() * extra;
    Vector6::new(f.x, f.y, f.z, m.x, m.y, m.z)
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
/// below both surfaces.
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
    let mut wave_load = Vector6::zeros();
    let mut entry = Vector6::zeros();

    // Hull slices.
    let station = |s: f64| depth(ctx, &(pos + axis * s), t);
    let station_rate = |s: f64, d: &PointDepth| d.rate(&velocity(&Vector3::new(s, 0.0, 0.0)));
    let mut s_prev = g.stations[0];
    let mut d_prev = station(s_prev);
    for &s_next in &g.stations[1..] {
        let d_next = station(s_next);
        let ds = s_next - s_prev;
        let s = 0.5 * (s_prev + s_next);
        // The local surface's tilt across the disc: the attitude's, and in a
        // wave also the surface slope (mean of the slice's two ends).
        let (descent_w, rho_w_disc) = if ctx.wave.is_some() {
            let (gy, gz) = cross_gradient(r_bn, &((d_prev.grad + d_next.grad) * 0.5));
            let (dsc, kap) = disc_descent(gy, gz);
            (dsc, kap * radius)
        } else {
            (descent, rho_disc)
        };
        let f = slice_wetted_fraction(d_prev.d, d_next.d, rho_w_disc);
        let e = slice_wetted_fraction(-d_prev.d, -d_next.d, rho_w_disc);
        let vol = area * ds;
        v_wet += vol * f;
        v_dry += vol * e;
        if f > 0.0 {
            let m1 = slice_segment_moment(d_prev.d, d_next.d, rho_w_disc, radius);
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
            if let Some(wave) = ctx.wave {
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
                let (da, db) = (d_prev.d_calm, d_next.d_calm);
                let same = da == d_prev.d && db == d_next.d;
                let fc = if same {
                    f
                } else {
                    slice_wetted_fraction(da, db, rho_disc)
                };
                if same || (f >= 1.0 && fc >= 1.0) {
                    // One region for every component (wetted only below the
                    // calm surface, or wholly below both surfaces).
                    wave_load += wave_part(wave, pos, r_bn, t, rho_w, &wet, Components::All);
                } else {
                    wave_load += wave_part(wave, pos, r_bn, t, rho_w, &wet, Components::Horizontal);
                    if fc > 0.0 {
                        let m1c = slice_segment_moment(da, db, rho_disc, radius);
                        let calm =
                            slice_part(s_prev, ds, radius, &descent, (da, db), rho_disc, fc, m1c);
                        wave_load +=
                            wave_part(wave, pos, r_bn, t, rho_w, &calm, Components::Vertical);
                    }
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

    // Wing strips.
    if !g.strips.is_empty() {
        let c = g.wing_chord;
        let th = g.wing_thickness;
        let a = v.wing_lift_scale * lift_curve_slope(g.aspect_ratio);
        let induced = 1.0 / (PI * v.wing_oswald * g.aspect_ratio);
        let (r32, r33) = (r_bn[(2, 1)], r_bn[(2, 2)]);
        let (r32_rate, r33_rate) = (r3_rate[1], r3_rate[2]);
        for strip in &g.strips {
            let le = Vector3::new(g.wing_x + 0.5 * c, strip.y, g.wing_z);
            let te = Vector3::new(g.wing_x - 0.5 * c, strip.y, g.wing_z);
            let d_le = depth(ctx, &(pos + r_bn * le), t);
            let d_te = depth(ctx, &(pos + r_bn * te), t);
            let (b32, b33) = if ctx.wave.is_some() {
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
                if let (Some(wave), true) = (ctx.wave, whole) {
                    // Wholly wetted below the calm surface: the box itself,
                    // with its second moments.
                    let part = WetPart {
                        vol,
                        centroid: r,
                        second: [
                            (vol * c * c / 12.0, Vector3::x()),
                            (vol * strip.dy * strip.dy / 12.0, Vector3::y()),
                            (vol * th * th / 12.0, Vector3::z()),
                        ],
                    };
                    wave_load += wave_part(wave, pos, r_bn, t, rho_w, &part, Components::All);
                } else if let Some(wave) = ctx.wave {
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
                        if d_te.d_calm == d_te.d && d_le.d_calm == d_le.d {
                            wave_load +=
                                wave_part(wave, pos, r_bn, t, rho_w, &wet, Components::All);
                        } else {
                            let calm = seg(d_te.d_calm, d_le.d_calm, &spread_calm);
                            wave_load +=
                                wave_part(wave, pos, r_bn, t, rho_w, &wet, Components::Horizontal);
                            wave_load +=
                                wave_part(wave, pos, r_bn, t, rho_w, &calm, Components::Vertical);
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
