//! Tests of the panel mesh and the Froude-Krylov load (eq 10, 11).
//!
//! Print the tables with
//! `cargo test --release --test disturbance_panel -- --nocapture --test-threads=1`;
//! the cost measurement is `fk_cost` (ignored by default, run in release with
//! `-- --ignored --nocapture fk_cost`).
use nalgebra::{Complex, Matrix3, Vector3, Vector6};
use std::f64::consts::PI;
use std::sync::OnceLock;
use uaav::physics::disturbance::panel::{
    PanelMesh, SurfaceSpec, RECOMMENDED_N_AROUND, RECOMMENDED_N_AXIAL, RECOMMENDED_N_SPAN,
};
use uaav::physics::disturbance::waves::{AiryWave, WaveParams};

const G: f64 = 9.81;
const RHO: f64 = 1025.0;

/// Default geometry (placeholders of the plant's parameter table).
fn spec(n_axial: usize, n_around: usize, n_span: usize) -> SurfaceSpec {
    SurfaceSpec {
        radius: 0.06,
        l_u: 1.80,
        l_d: 0.68,
        wing_span: 1.2,
        wing_chord: 0.2,
        wing_thickness: 0.02,
        wing_x: 0.1,
        wing_z: 0.0,
        n_axial,
        n_around,
        n_span,
    }
}

fn recommended() -> SurfaceSpec {
    spec(
        RECOMMENDED_N_AXIAL,
        RECOMMENDED_N_AROUND,
        RECOMMENDED_N_SPAN,
    )
}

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

fn analytic_area(s: &SurfaceSpec) -> f64 {
    let r = s.radius;
    let hull = 2.0 * PI * r * (s.l_u + s.l_d) + 2.0 * PI * r * r;
    let h = 0.5 * s.wing_span - r;
    let (c, t) = (s.wing_chord, s.wing_thickness);
    hull + 2.0 * 2.0 * (c * t + c * h + t * h)
}

#[test]
fn mesh_is_closed_and_area_converges() {
    println!(
        "{:>8} {:>8} {:>6} {:>7} {:>12} {:>12} {:>12} {:>10}",
        "n_axial", "n_around", "n_span", "panels", "|Σ n dS|", "|Σ r×n dS|", "area", "area err"
    );
    let exact = analytic_area(&spec(1, 3, 1));
    let mut prev_err = f64::INFINITY;
    for &(na, nr, ns) in &[
        (4, 3, 1),
        (6, 8, 2),
        (12, 16, 4),
        (24, 32, 8),
        (48, 64, 16),
        (96, 128, 32),
    ] {
        let s = spec(na, nr, ns);
        let m = PanelMesh::new(&s);
        assert_eq!(m.len(), m.areas.len());
        assert_eq!(m.len(), m.normals.len());
        assert_eq!(m.len(), m.centroids.len());
        let mut sn = Vector3::zeros();
        let mut srn = Vector3::zeros();
        for i in 0..m.len() {
            assert!(m.areas[i] >= 0.0);
            assert!((m.normals[i].norm() - 1.0).abs() < 1e-12);
            sn += m.normals[i] * m.areas[i];
            srn += m.centroids[i].cross(&m.normals[i]) * m.areas[i];
        }
        let area = m.total_area();
        let err = (area - exact).abs() / exact;
        println!(
            "{na:>8} {nr:>8} {ns:>6} {:>7} {:>12.3e} {:>12.3e} {:>12.6} {:>10.2e}",
            m.len(),
            sn.norm(),
            srn.norm(),
            area,
            err
        );
        assert!(sn.norm() < 1e-13 * area.max(1.0), "Σ n dS = {sn}");
        assert!(srn.norm() < 1e-13 * area.max(1.0), "Σ r×n dS = {srn}");
        assert!(err < prev_err);
        prev_err = err;
        // Outward orientation: the divergence theorem gives a positive volume
        // equal to the (equal-area) polygonal prism, πR²L, plus the two wing boxes.
        let poly = PI * s.radius * s.radius * (s.l_u + s.l_d);
        let boxes = 2.0 * s.wing_chord * s.wing_thickness * (0.5 * s.wing_span - s.radius);
        assert!(
            (m.enclosed_volume() - poly - boxes).abs() < 1e-12,
            "volume {}",
            m.enclosed_volume()
        );
    }
    // Equal-area polygon: relative perimeter error ~ (π²/6)/n² (1e-4 at n = 128).
    assert!(prev_err < 1e-4, "area error {prev_err}");
}

#[test]
fn wetted_area_follows_the_surface() {
    let s = recommended();
    let m = PanelMesh::new(&s);
    let calm = AiryWave::calm(G);
    let level = Matrix3::identity();
    // Level body with its axis (and wings) on the calm surface: exactly half wetted.
    let half = m.wetted_area(&calm, &Vector3::zeros(), &level, 0.0);
    assert!(
        (half - 0.5 * m.total_area()).abs() < 1e-12,
        "{half} vs {}",
        0.5 * m.total_area()
    );
    assert_eq!(
        m.wetted_area(&calm, &Vector3::new(0.0, 0.0, -1.0), &level, 0.0),
        0.0
    );
    assert!(
        (m.wetted_area(&calm, &Vector3::new(0.0, 0.0, 1.0), &level, 0.0) - m.total_area()).abs()
            < 1e-12
    );
    // A long wave: under a crest (ζ > 0) more of the body is wetted than under a trough.
    let w = wave(0.03, 1.0, 0.0);
    let t_crest = PI / w.omega; // ζ(0, 0, t) = -ζ_a cos(ωt) = +ζ_a
    let crest = m.wetted_area(&w, &Vector3::zeros(), &level, t_crest);
    let trough = m.wetted_area(&w, &Vector3::zeros(), &level, 0.0);
    assert!(
        crest > half + 0.1 * half && trough < half - 0.1 * half,
        "crest {crest}, half {half}, trough {trough}"
    );
}

#[test]
fn hydrostatic_is_archimedes_in_calm_water() {
    let m = PanelMesh::new(&recommended());
    let calm = AiryWave::calm(G);
    let v = m.enclosed_volume();
    for &(phi, th, psi) in &[(0.0, 0.0, 0.0), (0.1, 0.698, -0.4), (-0.3, 1.4, 2.0)] {
        let r = r_bn(phi, th, psi);
        let f = m.hydrostatic(&calm, &Vector3::new(0.3, -0.2, 4.0), &r, 0.0, RHO, G);
        let expect = r.transpose() * Vector3::new(0.0, 0.0, -RHO * G * v);
        assert!(
            (Vector3::new(f[0], f[1], f[2]) - expect).norm() < 1e-9 * expect.norm(),
            "{f}"
        );
    }
    // Level body half immersed: buoyancy of half the volume.
    let f = m.hydrostatic(&calm, &Vector3::zeros(), &Matrix3::identity(), 0.0, RHO, G);
    assert!((f[2] + 0.5 * RHO * G * v).abs() < 1e-9 * RHO * G * v, "{f}");
}

// ---- closed form: fully submerged horizontal cylinder ------------------------

/// Modified Bessel function I_n(x) by its power series (|x| small here).
fn bessel_i(n: i32, x: f64) -> f64 {
    let mut sum = 0.0;
    let mut term = (0.5 * x).powi(n) / (1..=n).map(|i| i as f64).product::<f64>();
    for m in 0..60 {
        sum += term;
        let m = m as f64;
        term *= 0.25 * x * x / ((m + 1.0) * (m + 1.0 + n as f64));
    }
    sum
}

/// FK force and pitch moment on the exact cylinder (radius r, x ∈ [x_c−l_d,
/// x_c+l_u], axis along north, depth z_c) in a head wave (β = 0), by Gauss:
/// f = −∫∇p dV, τ = −∫ r′ × ∇p dV, with p = Re[P e^{−kz−ikx}],
/// P = −ρ g ζ_a e^{iωt}. Cross-section: ∫∫ e^{−kz′} dA = 2πR I₁(kR)/k,
/// ∫∫ z′ e^{−kz′} dA = −2πR² I₂(kR)/k.
fn cylinder_closed_form(
    w: &AiryWave,
    r: f64,
    l_u: f64,
    l_d: f64,
    x_c: f64,
    z_c: f64,
    t: f64,
) -> Vector6<f64> {
    let k = w.k;
    let i = Complex::new(0.0, 1.0);
    let p = Complex::from_polar(-RHO * G * w.amplitude, w.omega * t);
    let ez = (-k * z_c).exp();
    let ex = (-i * k * x_c).exp();
    let disk0 = 2.0 * PI * r * bessel_i(1, k * r) / k;
    let disk1 = -2.0 * PI * r * r * bessel_i(2, k * r) / k;
    // ∫ e^{−iks} ds and ∫ s e^{−iks} ds over s ∈ [−l_d, l_u].
    let f0 = |s: f64| (-i * k * s).exp() / (-i * k);
    let f1 = |s: f64| (-i * k * s).exp() * (i * s / k + 1.0 / (k * k));
    let ax0 = f0(l_u) - f0(-l_d);
    let ax1 = f1(l_u) - f1(-l_d);
    // ∇p = Re[P (−ik, 0, −k) e^{...}]
    let vol0 = p * ez * ex * ax0 * disk0; // ∫ P e^{...} dV
    let fx = -(vol0 * (-i * k)).re;
    let fz = -(vol0 * (-k)).re;
    // τ_y = −∫ (z′ ∂p/∂x − x′ ∂p/∂z) dV
    let int_z = p * ez * ex * ax0 * disk1;
    let int_x = p * ez * ex * ax1 * disk0;
    let my = -((int_z * (-i * k)).re - (int_x * (-k)).re);
    Vector6::new(fx, 0.0, fz, 0.0, my, 0.0)
}

/// The closed-form case of `docs/disturbances.md` (fully submerged hull-only
/// cylinder in a short head wave) at the table's five meshes, computed once
/// per test binary: (closed form, [(n_axial, n_around, FK load)]).
type ClosedFormLevels = (Vector6<f64>, Vec<(usize, usize, Vector6<f64>)>);

fn closed_form_levels() -> &'static ClosedFormLevels {
    static LEVELS: OnceLock<ClosedFormLevels> = OnceLock::new();
    LEVELS.get_or_init(|| {
        // Short wave (λ = 1.71 m < hull length 2.48 m, kR = 0.22): strong axial
        // and cross-section variation of the pressure.
        let w = wave(0.1, 6.0, 0.0);
        let (x_c, z_c, t) = (0.37, 0.5, 0.3);
        let exact = cylinder_closed_form(&w, 0.06, 1.80, 0.68, x_c, z_c, t);
        let levels = [(16, 8), (32, 16), (64, 32), (128, 64), (256, 128)]
            .iter()
            .map(|&(na, nr)| {
                let mut s = spec(na, nr, 1);
                s.wing_span = 0.0; // hull only
                let f = PanelMesh::new(&s).froude_krylov(
                    &w,
                    &Vector3::new(x_c, 0.0, z_c),
                    &Matrix3::identity(),
                    t,
                    RHO,
                );
                (na, nr, f)
            })
            .collect();
        (exact, levels)
    })
}

/// Relative error of component `j` (0 = X, 2 = Z, 4 = M) of the closed-form
/// case at the mesh (na, nr).
fn closed_form_error(na: usize, nr: usize, j: usize) -> f64 {
    let (exact, levels) = closed_form_levels();
    let f = levels
        .iter()
        .find(|l| l.0 == na && l.1 == nr)
        .expect("mesh in the table")
        .2;
    let e = (f[j] - exact[j]).abs() / exact[j].abs();
    println!(
        "closed form, {na}/{nr} mesh, component {}: {:.6} vs {:.6}, relative error {e:.3e}",
        ["X", "Y", "Z", "K", "M", "N"][j],
        f[j],
        exact[j]
    );
    e
}

#[test]
fn fk_matches_closed_form_for_submerged_cylinder() {
    let (exact, levels) = closed_form_levels();
    println!(
        "closed form: X = {:.6} N, Z = {:.6} N, M = {:.6} N·m",
        exact[0], exact[2], exact[4]
    );
    println!(
        "{:>8} {:>8} {:>12} {:>12} {:>12} {:>10} {:>10} {:>10}",
        "n_axial", "n_around", "X", "Z", "M", "err X", "err Z", "err M"
    );
    for &(na, nr, f) in levels {
        let e = |j: usize| (f[j] - exact[j]).abs() / exact[j].abs();
        println!(
            "{na:>8} {nr:>8} {:>12.6} {:>12.6} {:>12.6} {:>10.2e} {:>10.2e} {:>10.2e}",
            f[0],
            f[2],
            f[4],
            e(0),
            e(2),
            e(4)
        );
    }
    let last = levels.last().unwrap().2;
    // Y, K, N vanish by symmetry up to the triangulation's diagonal choice.
    for j in [1, 3, 5] {
        assert!(
            last[j].abs() < 1e-3 * last.norm(),
            "component {j} = {}",
            last[j]
        );
    }
    for j in [0, 2, 4] {
        let e = (last[j] - exact[j]).abs() / exact[j].abs();
        assert!(
            e < 5e-4,
            "component {j}: {} vs {} (rel {e:.2e})",
            last[j],
            exact[j]
        );
    }
}

/// docs/disturbances.md: closed form, finest mesh 256/128, error X 6.6e-6.
#[test]
fn fk_closed_form_finest_mesh_error_x_is_about_6_6e_6() {
    let e = closed_form_error(256, 128, 0);
    assert!(e < 1.3e-5, "relative error {e:.3e}, documented 6.6e-6");
}

/// docs/disturbances.md: closed form, finest mesh 256/128, error Z 1.0e-4.
#[test]
fn fk_closed_form_finest_mesh_error_z_is_about_1_0e_4() {
    let e = closed_form_error(256, 128, 2);
    assert!(e < 2e-4, "relative error {e:.3e}, documented 1.0e-4");
}

/// docs/disturbances.md: closed form, finest mesh 256/128, error M 1.1e-4.
#[test]
fn fk_closed_form_finest_mesh_error_m_is_about_1_1e_4() {
    let e = closed_form_error(256, 128, 4);
    assert!(e < 2.2e-4, "relative error {e:.3e}, documented 1.1e-4");
}

/// docs/disturbances.md: closed form, the default hull mesh 32/16, error X 3.9e-4.
#[test]
fn fk_closed_form_32_16_mesh_error_x_is_about_3_9e_4() {
    let e = closed_form_error(32, 16, 0);
    assert!(e < 8e-4, "relative error {e:.3e}, documented 3.9e-4");
}

/// docs/disturbances.md: closed form, the default hull mesh 32/16, error Z 6.6e-3.
#[test]
fn fk_closed_form_32_16_mesh_error_z_is_about_6_6e_3() {
    let e = closed_form_error(32, 16, 2);
    assert!(e < 1.3e-2, "relative error {e:.3e}, documented 6.6e-3");
}

/// docs/disturbances.md: closed form, the default hull mesh 32/16, error M 6.7e-3.
#[test]
fn fk_closed_form_32_16_mesh_error_m_is_about_6_7e_3() {
    let e = closed_form_error(32, 16, 4);
    assert!(e < 1.3e-2, "relative error {e:.3e}, documented 6.7e-3");
}

/// docs/disturbances.md: the beam wave matches its mean-value closed form
/// "to 7 digits" (Y = −21.337938 N, Z = 10.647642 N).
#[test]
fn fk_beam_wave_matches_mean_value_to_7_digits() {
    // β = 90°: p ∝ e^{−kz} cos(ωt − ky) is harmonic in the cross-section, so
    // −∫∇p dV = −πR² L ∇p(axis) exactly (mean-value property).
    let w = wave(0.1, 6.0, PI / 2.0);
    let (pos, t) = (Vector3::new(0.2, 0.15, 0.4), 0.8);
    let th = w.phase(pos.x, pos.y, t);
    let p0 = -RHO * G * w.amplitude * (-w.k * pos.z).exp();
    let grad = Vector3::new(0.0, p0 * th.sin() * w.k, -w.k * p0 * th.cos());
    let vol = PI * 0.06 * 0.06 * 2.48;
    let exact = -grad * vol;
    let mut s = spec(32, 128, 1);
    s.wing_span = 0.0;
    let f = PanelMesh::new(&s).froude_krylov(&w, &pos, &Matrix3::identity(), t, RHO);
    let (ey, ez) = (
        (f[1] - exact.y).abs() / exact.y.abs(),
        (f[2] - exact.z).abs() / exact.z.abs(),
    );
    println!(
        "beam wave: Y = {:.6} (exact {:.6}), Z = {:.6} (exact {:.6}); relative errors {ey:.2e}, {ez:.2e}",
        f[1], exact.y, f[2], exact.z
    );
    assert!(ey < 1e-6, "Y relative error {ey:.2e}");
    assert!(ez < 1e-6, "Z relative error {ez:.2e}");
}

// ---- convergence and continuity with the default geometry --------------------

/// A pose crossing the surface: pitched nose-up 40°, slightly rolled and
/// yawed, origin 0.2 m deep, in an oblique wave.
fn crossing_case() -> (AiryWave, Vector3<f64>, Matrix3<f64>, f64) {
    (
        wave(0.1, 3.0, 0.5),
        Vector3::new(0.1, -0.05, 0.2),
        r_bn(0.05, 0.698, 0.2),
        0.37,
    )
}

/// Mesh levels of the convergence table of `docs/disturbances.md`.
const LEVELS: [(usize, usize, usize); 7] = [
    (12, 6, 3),
    (24, 12, 6),
    (32, 16, 8),
    (48, 24, 12),
    (96, 48, 24),
    (192, 96, 48),
    (384, 192, 96),
];

/// (panel count, FK load) at each of [`LEVELS`] for the crossing case,
/// computed once per test binary.
fn convergence_levels() -> &'static Vec<(usize, Vector6<f64>)> {
    static RES: OnceLock<Vec<(usize, Vector6<f64>)>> = OnceLock::new();
    RES.get_or_init(|| {
        let (w, pos, r, t) = crossing_case();
        LEVELS
            .iter()
            .map(|&(na, nr, ns)| {
                let m = PanelMesh::new(&spec(na, nr, ns));
                (m.len(), m.froude_krylov(&w, &pos, &r, t, RHO))
            })
            .collect()
    })
}

/// Relative difference of the force and of the moment vectors.
fn rel(a: &Vector6<f64>, b: &Vector6<f64>) -> (f64, f64) {
    (
        (a.fixed_rows::<3>(0) - b.fixed_rows::<3>(0)).norm() / a.fixed_rows::<3>(0).norm(),
        (a.fixed_rows::<3>(3) - b.fixed_rows::<3>(3)).norm() / a.fixed_rows::<3>(3).norm(),
    )
}

/// The recommended 32/16/8 mesh against the finest level (dF fin, dM fin).
fn recommended_vs_finest() -> (f64, f64) {
    let res = convergence_levels();
    let l = LEVELS
        .iter()
        .position(|&l| {
            l == (
                RECOMMENDED_N_AXIAL,
                RECOMMENDED_N_AROUND,
                RECOMMENDED_N_SPAN,
            )
        })
        .expect("recommended level in the table");
    let d = rel(&res[l].1, &res.last().unwrap().1);
    println!(
        "recommended {RECOMMENDED_N_AXIAL}/{RECOMMENDED_N_AROUND}/{RECOMMENDED_N_SPAN} vs finest: force {:.3e}, moment {:.3e}",
        d.0, d.1
    );
    d
}

/// The two finest levels (192/96/48 and 384/192/96) against each other.
fn two_finest() -> (f64, f64) {
    let res = convergence_levels();
    let n = res.len();
    let d = rel(&res[n - 1].1, &res[n - 2].1);
    println!("two finest levels: force {:.3e}, moment {:.3e}", d.0, d.1);
    d
}

#[test]
fn fk_converges_with_refinement() {
    let res = convergence_levels();
    let fin = res.last().unwrap().1;
    println!(
        "{:>7} {:>8} {:>6} {:>7} {:>9} {:>9} {:>9} {:>9} {:>9} {:>9} {:>9} {:>9} {:>9} {:>9}",
        "n_axial",
        "n_around",
        "n_span",
        "panels",
        "X",
        "Y",
        "Z",
        "K",
        "M",
        "N",
        "dF prev",
        "dM prev",
        "dF fin",
        "dM fin"
    );
    let mut last = (1.0, 1.0);
    for (l, &(na, nr, ns)) in LEVELS.iter().enumerate() {
        let (n, f) = &res[l];
        let (df, dm) = if l > 0 {
            rel(f, &res[l - 1].1)
        } else {
            (f64::NAN, f64::NAN)
        };
        let (ef, em) = rel(f, &fin);
        println!(
            "{na:>7} {nr:>8} {ns:>6} {n:>7} {:>9.5} {:>9.5} {:>9.5} {:>9.5} {:>9.5} {:>9.5} {df:>9.2e} {dm:>9.2e} {ef:>9.2e} {em:>9.2e}",
            f[0], f[1], f[2], f[3], f[4], f[5]
        );
        if (na, nr, ns)
            == (
                RECOMMENDED_N_AXIAL,
                RECOMMENDED_N_AROUND,
                RECOMMENDED_N_SPAN,
            )
        {
            assert!(
                ef < 5e-3 && em < 5e-3,
                "recommended resolution off the finest by {ef:.2e}, {em:.2e}"
            );
        }
        last = (df, dm);
    }
    // Second-order convergence; the two finest levels agree to < 0.1 %.
    assert!(
        last.0 < 1e-3 && last.1 < 1e-3,
        "relative change between the two finest levels: {last:?}"
    );
}

/// README (`numerics.{panelAxial,panelAround,panelSpan}` = 32, 16, 8):
/// "Froude–Krylov mesh within 1e-3 of the converged load"; the force is
/// 7.5e-4 off the finest level.
#[test]
fn fk_default_mesh_force_within_1e_3_of_converged() {
    let (ef, _) = recommended_vs_finest();
    assert!(ef < 1e-3, "force {ef:.3e} off the finest level");
}

/// README (`numerics.{panelAxial,panelAround,panelSpan}`): the moment is
/// 9.7e-4 off the finest level, under 1e-3 but by only 3%, so the bound
/// asserted is 2e-3 (about 2x).
#[test]
fn fk_default_mesh_moment_is_about_9_7e_4_off_converged() {
    let (_, em) = recommended_vs_finest();
    assert!(em < 2e-3, "moment {em:.3e} off the finest level");
}

/// docs/disturbances.md: the two finest levels differ by 1.6e-5 in force.
#[test]
fn fk_two_finest_levels_force_differ_by_about_1_6e_5() {
    let (df, _) = two_finest();
    assert!(df < 3.5e-5, "force change {df:.3e}, documented 1.6e-5");
}

/// docs/disturbances.md: the two finest levels differ by 2.3e-5 in moment.
#[test]
fn fk_two_finest_levels_moment_differ_by_about_2_3e_5() {
    let (_, dm) = two_finest();
    assert!(dm < 5e-5, "moment change {dm:.3e}, documented 2.3e-5");
}

fn max_jump(m: &PanelMesh, n: usize) -> (f64, f64) {
    let (w, pos, r, t) = crossing_case();
    let (z0, z1) = (-1.5, 1.6);
    let mut prev: Option<Vector6<f64>> = None;
    let (mut jump, mut fmax) = (0.0_f64, 0.0_f64);
    for i in 0..=n {
        let z = z0 + (z1 - z0) * i as f64 / n as f64;
        let f = m.froude_krylov(&w, &Vector3::new(pos.x, pos.y, z), &r, t, RHO);
        if let Some(p) = prev {
            jump = jump.max((f - p).fixed_rows::<3>(0).norm());
        }
        fmax = fmax.max(f.fixed_rows::<3>(0).norm());
        prev = Some(f);
    }
    (jump, fmax)
}

#[test]
fn fk_continuous_through_the_surface() {
    // Lower the pitched body through the wave surface from fully in air to
    // fully submerged; the largest step-to-step change of the force must be
    // bounded by (slope × Δz): halving Δz halves it (a jump would not).
    // The slope itself is physical and steep: the 20 mm thick wing-edge
    // faces (0.02 m² each, ~1 kPa at the surface) wet over ~15 mm of depth.
    let m = PanelMesh::new(&recommended());
    let mut prev: Option<f64> = None;
    for n in [1000, 2000, 4000] {
        let (j, fmax) = max_jump(&m, n);
        let dz = 3.1 / n as f64;
        let ratio = prev.map_or(f64::NAN, |p| j / p);
        println!("Δz = {dz:.3e} m: max |ΔF| = {j:.4e} N, max|ΔF|/Δz = {:.1} N/m, ratio to previous {ratio:.3}; max |F| = {fmax:.3} N", j / dz);
        assert!(fmax > 1.0);
        if let Some(p) = prev {
            assert!(j / p < 0.6, "max jump does not halve with Δz: {} -> {j}", p);
        }
        prev = Some(j);
    }
}

#[test]
fn fk_zero_in_air_and_in_calm_water() {
    let m = PanelMesh::new(&recommended());
    let (w, _, r, t) = crossing_case();
    assert_eq!(
        m.froude_krylov(&w, &Vector3::new(0.0, 0.0, -3.0), &r, t, RHO),
        Vector6::zeros()
    );
    let calm = AiryWave::calm(G);
    assert_eq!(
        m.froude_krylov(&calm, &Vector3::new(0.0, 0.0, 1.0), &r, t, RHO),
        Vector6::zeros()
    );
}

#[test]
#[ignore = "timing; run in release: cargo test --release --test disturbance_panel -- --ignored --nocapture fk_cost"]
fn fk_cost() {
    let (w, pos, r, t) = crossing_case();
    let sub = Vector3::new(pos.x, pos.y, 2.0);
    println!(
        "{:>7} {:>8} {:>6} {:>7} {:>8} {:>14} {:>14}",
        "n_axial", "n_around", "n_span", "panels", "vertices", "ns/eval cross", "ns/eval subm."
    );
    for &(na, nr, ns) in &[
        (24, 12, 6),
        (40, 16, 6),
        (
            RECOMMENDED_N_AXIAL,
            RECOMMENDED_N_AROUND,
            RECOMMENDED_N_SPAN,
        ),
        (48, 24, 12),
        (96, 48, 24),
    ] {
        let m = PanelMesh::new(&spec(na, nr, ns));
        let time = |p: &Vector3<f64>| {
            let n = 4000;
            let mut acc = Vector6::zeros();
            let t0 = std::time::Instant::now();
            for i in 0..n {
                acc += m.froude_krylov(&w, p, &r, t + 1e-4 * i as f64, RHO);
            }
            let dt = t0.elapsed().as_nanos() as f64 / n as f64;
            std::hint::black_box(acc);
            dt
        };
        let c = time(&pos);
        let s = time(&sub);
        println!(
            "{na:>7} {nr:>8} {ns:>6} {:>7} {:>8} {c:>14.0} {s:>14.0}",
            m.len(),
            m.vertex_count()
        );
    }
}
