//! Tests of the synthetic (eq 30), wind (eq 6) and Airy wave (eq 7-9) models.
use nalgebra::{Matrix3, Vector3, Vector6};
use std::f64::consts::PI;
use uaav::physics::disturbance::synthetic::eq30;
use uaav::physics::disturbance::waves::{AiryWave, WaveParams};
use uaav::physics::disturbance::wind::{self, WindParams};

const G: f64 = 9.81;
const RHO: f64 = 1025.0;

/// R = Rz(ψ) Rx(φ) Ry(θ), body → NED (paper eq 2).
fn r_bn(phi: f64, theta: f64, psi: f64) -> Matrix3<f64> {
    let (sf, cf) = phi.sin_cos();
    let (st, ct) = theta.sin_cos();
    let (sp, cp) = psi.sin_cos();
    let rz = Matrix3::new(cp, -sp, 0.0, sp, cp, 0.0, 0.0, 0.0, 1.0);
    let rx = Matrix3::new(1.0, 0.0, 0.0, 0.0, cf, -sf, 0.0, sf, cf);
    let ry = Matrix3::new(ct, 0.0, st, 0.0, 1.0, 0.0, -st, 0.0, ct);
    rz * rx * ry
}

#[test]
fn eq30_matches_formula() {
    for &t in &[0.0, 0.1, 0.25, 0.5, 0.9, 1.3, 1.8, 2.5] {
        for &s in &[1.0, 0.5, -2.0] {
            let d = eq30(t, s);
            let x = 5.0 * (2.0 * PI * t).sin() + 2.5 * (PI * t).cos();
            let y = 2.5 * (2.0 * PI * t).cos() + 0.5 * (PI * t).sin();
            let z = 0.04 * (3.0 * PI * t).sin() + 0.02 * (0.5 * PI * t).cos();
            let m = 1.5 * (PI * t).sin() + 0.25 * (0.5 * PI * t).cos();
            assert_eq!(
                d,
                Vector6::new(x * s, y * s, z * s, 0.0, m * s, 0.0),
                "t = {t}"
            );
        }
    }
    // Spot values: t = 0 gives [2.5, 2.5, 0.02, 0, 0.25, 0].
    let d0 = eq30(0.0, 1.0);
    assert_eq!(d0, Vector6::new(2.5, 2.5, 0.02, 0.0, 0.25, 0.0));
    // t = 0.25: X = 5 + 2.5 cos(π/4).
    assert!((eq30(0.25, 1.0)[0] - (5.0 + 2.5 * (PI / 4.0).cos())).abs() < 1e-12);
}

fn wind_params() -> WindParams {
    WindParams {
        enabled: true,
        velocity: Vector3::new(3.0, -2.0, 0.5),
        drag: Vector3::new(0.05, 0.4, 0.3),
        r_wp: Vector3::new(0.3, 0.02, -0.05),
    }
}

#[test]
fn wind_zero_relative_velocity_gives_zero() {
    let p = wind_params();
    let r = r_bn(0.1, 0.6, -0.3);
    // Pure translation with the wind: ν₁ = Rᵀ v_w, ν₂ = 0.
    let nu1 = r.transpose() * p.velocity;
    let nu = Vector6::new(nu1.x, nu1.y, nu1.z, 0.0, 0.0, 0.0);
    let f = wind::load(&p, &nu, &r, 1.0);
    assert!(f.norm() < 1e-12, "{f}");
    // With rotation, v_r at r_wp vanishes when ν₁ = Rᵀv_w − ν₂ × r_wp.
    let nu2 = Vector3::new(0.3, -0.7, 1.1);
    let nu1 = r.transpose() * p.velocity - nu2.cross(&p.r_wp);
    let nu = Vector6::new(nu1.x, nu1.y, nu1.z, nu2.x, nu2.y, nu2.z);
    assert!(wind::relative_velocity(&p, &nu, &r).norm() < 1e-12);
    assert!(wind::load(&p, &nu, &r, 1.0).norm() < 1e-12);
}

#[test]
fn wind_quadratic_sign_moment_emerged_disabled() {
    let p = wind_params();
    let r = r_bn(0.05, 0.7, 0.2);
    let nu = Vector6::new(1.0, 0.3, -0.4, 0.2, -0.1, 0.3);
    let f1 = wind::load(&p, &nu, &r, 1.0);
    let vr = wind::relative_velocity(&p, &nu, &r);
    // Explicit formula of eq 6.
    for i in 0..3 {
        let expect = -vr[i].signum() * p.drag[i] * vr[i] * vr[i];
        assert!((f1[i] - expect).abs() < 1e-12);
        // Sign opposes v_r.
        assert!(f1[i] * vr[i] <= 0.0);
    }
    // Moment = r_wp × f.
    let f = Vector3::new(f1[0], f1[1], f1[2]);
    let m = p.r_wp.cross(&f);
    assert!((Vector3::new(f1[3], f1[4], f1[5]) - m).norm() < 1e-12);
    // Quadratic scaling: doubling both body and wind velocities quadruples the load.
    let mut p2 = p;
    p2.velocity *= 2.0;
    let f2 = wind::load(&p2, &(nu * 2.0), &r, 1.0);
    assert!((f2 - f1 * 4.0).norm() < 1e-12 * f1.norm().max(1.0));
    // Emerged fraction scales linearly; clamped to [0, 1].
    assert!((wind::load(&p, &nu, &r, 0.3) - f1 * 0.3).norm() < 1e-12);
    assert_eq!(wind::load(&p, &nu, &r, 0.0), Vector6::zeros());
    assert_eq!(wind::load(&p, &nu, &r, 1.5), f1);
    // Disabled.
    let mut off = p;
    off.enabled = false;
    assert_eq!(wind::load(&off, &nu, &r, 1.0), Vector6::zeros());
}

#[test]
fn wind_head_wind_gives_drag_backwards() {
    // Vehicle level, flying north at 5 m/s into a 5 m/s wind from the north
    // (air moving south): v_r = 10 m/s forward, X = -C 100.
    let p = WindParams {
        enabled: true,
        velocity: Vector3::new(-5.0, 0.0, 0.0),
        drag: Vector3::new(0.1, 0.1, 0.1),
        r_wp: Vector3::zeros(),
    };
    let f = wind::load(
        &p,
        &Vector6::new(5.0, 0.0, 0.0, 0.0, 0.0, 0.0),
        &Matrix3::identity(),
        1.0,
    );
    assert!(
        (f[0] + 10.0).abs() < 1e-12 && f.rows(1, 5).norm() == 0.0,
        "{f}"
    );
}

fn wave(amp: f64, omega: f64, heading: f64) -> AiryWave {
    AiryWave::new(
        &WaveParams {
            enabled: true,
            amplitude: amp,
            omega,
            heading,
        },
        G,
    )
}

#[test]
fn wave_dispersion_and_disabled() {
    let w = wave(0.2, 2.5, 0.3);
    assert!((w.k - 2.5 * 2.5 / G).abs() < 1e-15);
    assert!((w.wavelength() - 2.0 * PI * G / (2.5 * 2.5)).abs() < 1e-12);
    let off = AiryWave::new(
        &WaveParams {
            enabled: false,
            amplitude: 0.2,
            omega: 2.5,
            heading: 0.3,
        },
        G,
    );
    assert_eq!(off.amplitude, 0.0);
    for &(x, y, z, t) in &[
        (0.0, 0.0, 0.0, 0.0),
        (1.0, 2.0, 0.5, 0.7),
        (-3.0, 1.0, -0.1, 2.0),
    ] {
        assert_eq!(off.elevation(x, y, t), 0.0);
        assert_eq!(off.dynamic_pressure(x, y, z, t, RHO), 0.0);
    }
}

#[test]
fn wave_elevation_and_pressure_formulas() {
    let (a, om, beta) = (0.15, 3.0, 0.7);
    let w = wave(a, om, beta);
    let k = om * om / G;
    for &(x, y, z, t) in &[
        (0.0, 0.0, 0.0, 0.0),
        (1.3, -0.4, 0.8, 0.37),
        (-2.0, 5.0, 2.5, 1.9),
        (0.2, 0.1, 0.05, 2.4),
    ] {
        let th = om * t - k * (x * beta.cos() + y * beta.sin());
        assert!((w.elevation(x, y, t) - (-a * th.cos())).abs() < 1e-12);
        let p = -RHO * G * a * (-k * z).exp() * th.cos();
        assert!((w.dynamic_pressure(x, y, z, t, RHO) - p).abs() < 1e-9);
        // p_dyn = ρ g ζ e^{-kz}: high pressure under a crest.
        assert!(
            (w.dynamic_pressure(x, y, z, t, RHO) - RHO * G * w.elevation(x, y, t) * (-k * z).exp())
                .abs()
                < 1e-9
        );
        // p_dyn = -ρ ∂Φ/∂t with Φ of eq 7 (central difference).
        let phi = |tt: f64| {
            a * G / om * (-k * z).exp() * (om * tt - k * (x * beta.cos() + y * beta.sin())).sin()
        };
        let h = 1e-5;
        let dphidt = (phi(t + h) - phi(t - h)) / (2.0 * h);
        assert!((w.dynamic_pressure(x, y, z, t, RHO) + RHO * dphidt).abs() < 1e-5 * RHO * G * a);
        // Orbital velocity is ∇Φ.
        let phix = |xx: f64, yy: f64, zz: f64| {
            a * G / om * (-k * zz).exp() * (om * t - k * (xx * beta.cos() + yy * beta.sin())).sin()
        };
        let grad = Vector3::new(
            (phix(x + h, y, z) - phix(x - h, y, z)) / (2.0 * h),
            (phix(x, y + h, z) - phix(x, y - h, z)) / (2.0 * h),
            (phix(x, y, z + h) - phix(x, y, z - h)) / (2.0 * h),
        );
        assert!(
            (w.orbital_velocity(x, y, z, t) - grad).norm() < 1e-6,
            "{} vs {grad}",
            w.orbital_velocity(x, y, z, t)
        );
    }
    // Kinematic surface condition: ∂ζ/∂t = upward velocity = -w_NED at z = 0.
    let (x, y, t, h) = (0.4, -1.1, 0.8, 1e-6);
    let dzeta = (w.elevation(x, y, t + h) - w.elevation(x, y, t - h)) / (2.0 * h);
    assert!((dzeta + w.orbital_velocity(x, y, 0.0, t).z).abs() < 1e-6);
}

#[test]
fn wave_pressure_decays_with_depth() {
    let w = wave(0.1, 4.0, 0.0);
    let (x, y, t) = (0.3, 0.0, 0.0); // a phase with cos θ ≠ 0
    let p0 = w.dynamic_pressure(x, y, 0.0, t, RHO);
    assert!(p0.abs() > 1.0);
    let mut prev = p0.abs();
    for i in 1..20 {
        let z = 0.1 * i as f64;
        let p = w.dynamic_pressure(x, y, z, t, RHO);
        assert!(p.abs() < prev);
        assert!((p / p0 - (-w.k * z).exp()).abs() < 1e-12);
        prev = p.abs();
    }
}

#[test]
fn wave_heading_rotates_propagation() {
    for &beta in &[0.0, 0.5, PI / 2.0, 2.0, -1.0] {
        let w = wave(0.1, 2.0, beta);
        let e = (beta.cos(), beta.sin());
        let c = w.omega / w.k; // phase speed
        let (x, y, t, dt) = (0.7, -0.2, 0.3, 0.4);
        // A crest moves with the phase speed along (cos β, sin β).
        let z1 = w.elevation(x, y, t);
        let z2 = w.elevation(x + c * dt * e.0, y + c * dt * e.1, t + dt);
        assert!((z1 - z2).abs() < 1e-12, "beta {beta}");
        // Constant along the crest line, perpendicular to the heading.
        let z3 = w.elevation(x - 3.0 * e.1, y + 3.0 * e.0, t);
        assert!((z1 - z3).abs() < 1e-12);
    }
    // β = 90°: the wave depends on y (east) only.
    let w = wave(0.1, 2.0, PI / 2.0);
    assert!((w.elevation(0.0, 1.0, 0.0) - w.elevation(5.0, 1.0, 0.0)).abs() < 1e-12);
    assert!((w.elevation(0.0, 1.0, 0.0) - w.elevation(0.0, 0.0, 0.0)).abs() > 1e-3);
}

#[test]
fn wave_pressure_continuous_at_mean_surface() {
    let w = wave(0.2, 3.0, 0.4);
    let (x, y, t) = (0.1, 0.2, 0.0);
    let p0 = w.dynamic_pressure(x, y, 0.0, t, RHO);
    for &eps in &[1e-3, 1e-6, 1e-9] {
        let above = w.dynamic_pressure(x, y, -eps, t, RHO);
        let below = w.dynamic_pressure(x, y, eps, t, RHO);
        assert!((above - p0).abs() <= 1e-12 * p0.abs().max(1.0));
        assert!((below - p0).abs() <= w.k * eps * p0.abs() * 1.01 + 1e-12);
    }
    // Constant extrapolation inside a crest: total linear pressure ρ g z + p_dyn
    // is zero on the free surface z = -ζ where ζ > 0.
    let t_crest = (0..100)
        .map(|i| i as f64 * 0.02)
        .find(|&t| w.elevation(x, y, t) > 0.15)
        .unwrap();
    let zeta = w.elevation(x, y, t_crest);
    let total = RHO * G * (-zeta) + w.dynamic_pressure(x, y, -zeta, t_crest, RHO);
    assert!(total.abs() < 1e-9, "{total}");
}

/// README: "The Z load of eq 30 peaks at 0.06 N" (over the default run,
/// t ∈ [0, 2.5] s, sampled every 0.1 ms).
#[test]
fn eq30_z_load_peaks_at_0_06_n() {
    let n = 25_000;
    let (t_peak, z_peak) = (0..=n)
        .map(|i| {
            let t = 2.5 * i as f64 / n as f64;
            (t, eq30(t, 1.0)[2].abs())
        })
        .fold((0.0, 0.0), |a, b| if b.1 > a.1 { b } else { a });
    println!("max |Z| of eq 30 over [0, 2.5] s: {z_peak:.6} N at t = {t_peak:.4} s");
    assert!(
        (0.058..=0.061).contains(&z_peak),
        "max |Z| = {z_peak:.6} N, documented 0.06 N"
    );
}
