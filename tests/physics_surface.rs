//! Physics at the free surface (docs/plant-model.md sections 3 and 4,
//! docs/disturbances.md "One wave load"):
//!
//! - the wave load counted once: buoyancy below the local surface plus the
//!   wave load (`disturbance.*`) is the volume integral of −∇p of the linear
//!   total pressure over the wetted volume, checked against an independent
//!   volume integral, the crest of a very long wave and the heave of a
//!   floating body in long waves;
//! - water entry and exit that create no energy: the momentum given to the
//!   entrained water on entry, none returned on exit.
//!
//! `cargo test --release --test physics_surface -- --nocapture --test-threads 1`
//! prints every figure the docs quote.
mod physics_common;
use nalgebra::{Matrix3, Vector3, Vector6};
use physics_common::inviscid;
use std::f64::consts::PI;
use std::sync::OnceLock;
use uaav::physics::disturbance::panel::{PanelMesh, SurfaceSpec};
use uaav::physics::disturbance::waves::AiryWave;
use uaav::physics::kinematics::rotation;
use uaav::physics::plant::Evaluation;
use uaav::physics::{Plant, PlantParams, State};

const ZERO: Vector6<f64> = Vector6::new(0.0, 0.0, 0.0, 0.0, 0.0, 0.0);

/// The default vehicle floating at rest in calm water with τ = 0: the state
/// after 80 s of open-loop bobbing from the default initial state (the spar
/// buoy of docs/plant-model.md), velocities zeroed.
fn floating_spar() -> State {
    static X: OnceLock<State> = OnceLock::new();
    *X.get_or_init(|| {
        let plant = Plant::new(PlantParams::default()).unwrap();
        let mut x = plant.initial_state();
        let h = 0.01;
        for k in 0..8000 {
            plant.integrate(k as f64 * h, h, &mut x, &ZERO).unwrap();
        }
        for i in 6..12 {
            x[i] = 0.0;
        }
        x
    })
}

/// Amplitude of the ω-component of y(t), least squares on sin, cos and a constant.
fn amplitude_at(t: &[f64], y: &[f64], omega: f64) -> f64 {
    let mut m = Matrix3::<f64>::zeros();
    let mut r = Vector3::zeros();
    for (&ti, &yi) in t.iter().zip(y) {
        let f = Vector3::new((omega * ti).sin(), (omega * ti).cos(), 1.0);
        m += f * f.transpose();
        r += f * yi;
    }
    let s = m.lu().solve(&r).unwrap();
    (s[0] * s[0] + s[1] * s[1]).sqrt()
}

/// The default plant without the eq 30 loads, with a head wave.
fn wave_params(omega: f64, amplitude: f64) -> PlantParams {
    let mut p = PlantParams::default();
    p.synthetic.enabled = false;
    p.waves.enabled = true;
    p.waves.omega = omega;
    p.waves.amplitude = amplitude;
    p
}

/// NED force of the generalized loads besides τ, inertia and damping
/// (−g(η) + τ_dist) of an evaluation at rest.
fn static_force_ned(e: &Evaluation, x: &State) -> Vector3<f64> {
    let r = rotation(x[3], x[4], x[5]);
    let f = e.disturbance - e.restoring;
    r * Vector3::new(f[0], f[1], f[2])
}

// ---------------------------------------------------------------------------
// One wave load.

/// Heave of the floating spar in a long head wave of amplitude ζ_a: the
/// amplitude of its depth over the last `fit` seconds of `duration`, over ζ_a.
fn heave_rao(omega: f64, amplitude: f64, duration: f64, fit: f64) -> f64 {
    let plant = Plant::new(wave_params(omega, amplitude)).unwrap();
    let mut x = floating_spar();
    let h = 0.01;
    let n = (duration / h).round() as usize;
    let (mut ts, mut zs) = (Vec::new(), Vec::new());
    for k in 0..n {
        let t = k as f64 * h;
        plant.integrate(t, h, &mut x, &ZERO).unwrap();
        if t + h >= duration - fit {
            ts.push(t + h);
            zs.push(x[2]);
        }
    }
    amplitude_at(&ts, &zs, omega) / amplitude
}

/// The quasi-static heave RAO of the floating spar from the plant's own
/// coefficients: the heave excitation of a small wave (ζ_a = 5 mm: the
/// spar's freeboard is about 5 cm, a held spar would be submerged by a
/// 0.1 m crest) on the body held at its pose (amplitude of the vertical
/// force over a period) over ζ_a times the stiffness C₃₃ = −∂F_z/∂z, divided
/// by 1 − ω²M₃₃/C₃₃ (M₃₃ the NED heave mass). Returns (RAO, excitation
/// ratio, ω_n).
fn predicted_heave_rao(omega: f64) -> (f64, f64, f64) {
    let amplitude = 0.005;
    let x0 = floating_spar();
    let calm = Plant::new(wave_params(omega, 0.0)).unwrap();
    let wavy = Plant::new(wave_params(omega, amplitude)).unwrap();
    let dz = 1e-4;
    let (mut up, mut down) = (x0, x0);
    up[2] -= dz;
    down[2] += dz;
    let fz = |x: &State| static_force_ned(&calm.evaluate(0.0, x, &ZERO), x).z;
    let c33 = -(fz(&down) - fz(&up)) / (2.0 * dz);
    let e0 = calm.evaluate(0.0, &x0, &ZERO);
    let r = rotation(x0[3], x0[4], x0[5]);
    let b = r.transpose() * Vector3::z();
    let m33 = (b.transpose() * e0.mass_matrix.fixed_view::<3, 3>(0, 0) * b)[0];
    let period = 2.0 * PI / omega;
    let (mut ts, mut fs) = (Vec::new(), Vec::new());
    for k in 0..400 {
        let t = period * k as f64 / 400.0;
        ts.push(t);
        fs.push(static_force_ned(&wavy.evaluate(t, &x0, &ZERO), &x0).z - fz(&x0));
    }
    let excitation = amplitude_at(&ts, &fs, omega) / (c33 * amplitude);
    let omega_n = (c33 / m33).sqrt();
    (
        excitation / (1.0 - (omega / omega_n).powi(2)),
        excitation,
        omega_n,
    )
}

/// docs/plant-model.md: in a long head wave (ζ_a = 0.1 m) the floating spar
/// heaves with the surface. Measured RAO 1.0008 at ω = 0.2 rad/s and 1.0046 at
/// 0.4 rad/s (before the wave load was counted once: 1.849 and 1.856), the
/// plant's own quasi-static prediction 1.0005 and 1.0027 (Froude–Krylov
/// excitation 0.9886 and 0.9552 of ρgA_wp ζ_a: the pressure decays over the
/// draft; ω_n = 1.837 rad/s). Asserted: within 0.5% of that prediction,
/// within 5% of the undecayed 1/(1 − (ω/ω_n)²) (1.012, 1.050), → 1 as ω → 0
/// (within 1% at 0.2 rad/s), and ω_n = 1.84 rad/s.
#[test]
fn long_wave_heave_follows_the_surface() {
    for (omega, fit_to_one) in [(0.2, 0.01), (0.4, 0.05)] {
        let rao = heave_rao(omega, 0.1, 240.0, 120.0);
        let (predicted, excitation, omega_n) = predicted_heave_rao(omega);
        let undecayed = 1.0 / (1.0 - (omega / omega_n).powi(2));
        println!(
            "heave RAO at omega = {omega} rad/s: {rao:.4}; predicted {predicted:.4} (excitation {excitation:.4}, omega_n {omega_n:.3} rad/s; undecayed quasi-static {undecayed:.4})"
        );
        assert!(
            (rao / predicted - 1.0).abs() < 0.005,
            "{rao} vs {predicted}"
        );
        assert!((rao / undecayed - 1.0).abs() < 0.05, "{rao} vs {undecayed}");
        assert!((rao - 1.0).abs() < fit_to_one, "{rao}");
        assert!((omega_n - 1.84).abs() < 0.02, "{omega_n}");
    }
}

/// docs/disturbances.md: the crest of a very long wave (ω = 0.05 rad/s,
/// λ ≈ 25 km, ζ_a = 0.01 m) on the floating spar held in place adds
/// ρ g ζ A_wp of vertical force: measured −1.1373 N against −1.1381 N
/// (0.07%; the buoyancy change alone is the −1.1381 N, the wave load
/// +0.0008 N), asserted to 1%. Before: buoyancy change and wave load
/// −1.1381 N and −1.1373 N, twice the force.
#[test]
fn crest_of_a_very_long_wave_adds_rho_g_zeta_a_wp() {
    let x0 = floating_spar();
    let amplitude = 0.01;
    let (pc, pw) = (
        Plant::new(wave_params(0.05, 0.0)).unwrap(),
        Plant::new(wave_params(0.05, amplitude)).unwrap(),
    );
    let wave = AiryWave::new(&pw.params().waves, pw.params().environment.gravity);
    // Crest at the body: ζ = −ζ_a cos(ωt − k x) = ζ_a at ωt − k x = π.
    let t = (PI + wave.k * x0[0]) / wave.omega;
    let (ec, ew) = (pc.evaluate(t, &x0, &ZERO), pw.evaluate(t, &x0, &ZERO));
    let df = static_force_ned(&ew, &x0) - static_force_ned(&ec, &x0);
    let e = &pc.params().environment;
    let v = &pc.params().vehicle;
    let r = rotation(x0[3], x0[4], x0[5]);
    let a_wp = PI * v.radius * v.radius / (r * Vector3::x()).z.abs();
    let expected = -e.rho_water * e.gravity * amplitude * a_wp;
    let wave_z = (r * Vector3::new(ew.disturbance[0], ew.disturbance[1], ew.disturbance[2])).z;
    println!(
        "crest: buoyancy change {:.4} N, wave load {wave_z:.4} N, total {:.4} N; rho g zeta A_wp = {expected:.4} N (A_wp {a_wp:.5} m2)",
        -(ew.buoyancy - ec.buoyancy),
        df.z,
    );
    assert!(
        (df.z / expected - 1.0).abs() < 0.01,
        "{} vs {expected}",
        df.z
    );
}

/// The surface-piercing pose of docs/disturbances.md.
fn docs_pose() -> (PlantParams, State, f64) {
    let mut p = wave_params(3.0, 0.1);
    p.waves.heading = 0.5;
    let mut x = State::zeros();
    x[0] = 0.1;
    x[1] = -0.05;
    x[2] = 0.2;
    x[3] = 0.05;
    x[4] = 0.698;
    x[5] = 0.2;
    (p, x, 0.37)
}

/// −∫∇p_dyn dV and −∫ r × ∇p_dyn dV (body axes about the origin) over the
/// part of the exact vehicle geometry (cylinder and two boxes) below the
/// local wave surface, by the midpoint rule on a grid of `n` cells along the
/// hull (and proportionally elsewhere). Independent of the plant's slices,
/// strips and their closed forms; converged to about 1e-5 at n = 1200.
fn brute_force_wave_load(p: &PlantParams, x: &State, t: f64, n: usize) -> (Vector6<f64>, f64) {
    let v = &p.vehicle;
    let wave = AiryWave::new(&p.waves, p.environment.gravity);
    let rho = p.environment.rho_water;
    let r_bn = rotation(x[3], x[4], x[5]);
    let pos = Vector3::new(x[0], x[1], x[2]);
    let mut out = Vector6::zeros();
    let mut wet = 0.0;
    let mut add = |b: Vector3<f64>, dv: f64| {
        let q = pos + r_bn * b;
        if q.z + wave.elevation(q.x, q.y, t) <= 0.0 {
            return;
        }
        wet += dv;
        let f = r_bn.transpose() * (-wave.pressure_gradient(q.x, q.y, q.z, t, rho)) * dv;
        let m = b.cross(&f);
        out += Vector6::new(f.x, f.y, f.z, m.x, m.y, m.z);
    };
    let length = v.l_u + v.l_d;
    let (n_s, n_r, n_phi) = (n, n / 30, n / 8);
    let (ds, dr, dphi) = (
        length / n_s as f64,
        v.radius / n_r as f64,
        2.0 * PI / n_phi as f64,
    );
    for i in 0..n_s {
        let s = -v.l_d + (i as f64 + 0.5) * ds;
        for j in 0..n_r {
            let r = (j as f64 + 0.5) * dr;
            for k in 0..n_phi {
                let a = (k as f64 + 0.5) * dphi;
                add(
                    Vector3::new(s, r * a.cos(), r * a.sin()),
                    r * dr * dphi * ds,
                );
            }
        }
    }
    let half = 0.5 * v.wing_span - v.radius;
    let (n_c, n_y, n_t) = (n / 12, n / 6, 8);
    let (dc, dy, dt) = (
        v.wing_chord / n_c as f64,
        half / n_y as f64,
        v.wing_thickness / n_t as f64,
    );
    for side in [1.0, -1.0] {
        for i in 0..n_c {
            let bx = v.wing_x - 0.5 * v.wing_chord + (i as f64 + 0.5) * dc;
            for j in 0..n_y {
                let by = side * (v.radius + (j as f64 + 0.5) * dy);
                for k in 0..n_t {
                    let bz = v.wing_z - 0.5 * v.wing_thickness + (k as f64 + 0.5) * dt;
                    add(Vector3::new(bx, by, bz), dc * dy * dt);
                }
            }
        }
    }
    (out, wet)
}

/// Relative differences of the force and of the moment vectors.
fn relative(a: &Vector6<f64>, b: &Vector6<f64>) -> (f64, f64) {
    let f = (a.fixed_rows::<3>(0) - b.fixed_rows::<3>(0)).norm() / b.fixed_rows::<3>(0).norm();
    let m = (a.fixed_rows::<3>(3) - b.fixed_rows::<3>(3)).norm() / b.fixed_rows::<3>(3).norm();
    (f, m)
}

/// docs/disturbances.md: at the surface-piercing pose (hull and one wing
/// crossing the surface), the plant's wave load at the default 40 slices /
/// 6 strips equals the independent volume integral to 1.3e-5 (force) and
/// 3.5e-4 (moment) relative, asserted at twice (the 1e-3 with room):
/// (9.658, 2.474, 2.076) N, (−0.1248, 0.6227, −0.3091) N·m. Before: the
/// open-surface Froude–Krylov load, (0.93, 2.82, 11.10) N. The wetted volume
/// agrees to 1e-5 relative (the box strips are exact).
#[test]
fn docs_pose_wave_load_matches_an_independent_volume_integral() {
    let (p, x, t) = docs_pose();
    let plant = Plant::new(p.clone()).unwrap();
    let e = plant.evaluate(t, &x, &ZERO);
    let (bf, wet) = brute_force_wave_load(&p, &x, t, 1200);
    let (rf, rm) = relative(&e.disturbance, &bf);
    let env = &p.environment;
    let plant_wet = e.buoyancy / (env.rho_water * env.gravity);
    println!(
        "docs pose: plant {:.5?}, volume integral {:.5?}; relative difference force {rf:.2e}, moment {rm:.2e}; wetted volume {plant_wet:.6e} vs {wet:.6e} m3",
        e.disturbance.as_slice(),
        bf.as_slice()
    );
    assert!(rf < 2.6e-5, "force {rf}");
    assert!(rm < 7e-4, "moment {rm}");
    assert!((plant_wet / wet - 1.0).abs() < 2e-5, "{plant_wet} vs {wet}");
}

/// docs/disturbances.md, convergence of the wave load with the slices and
/// strips at the docs pose against the volume integral: relative force /
/// moment error 5.5e-5 / 6.6e-4 at 20/3, 1.3e-5 / 3.5e-4 at 40/6 (default),
/// 1.1e-5 / 2.3e-4 at 80/12; asserted: each level within twice, and the
/// fully submerged hull (z = 2 m) within 1e-6 at 40 slices (second-order
/// corrections of a whole slice make it exact to the field's cubic terms).
#[test]
fn wave_load_converges_with_slices_and_strips() {
    let (p0, x0, t) = docs_pose();
    let (bf, _) = brute_force_wave_load(&p0, &x0, t, 1200);
    for (ns, nw, bound) in [
        (20, 3, (1.1e-4, 1.3e-3)),
        (40, 6, (2.6e-5, 7e-4)),
        (80, 12, (2.2e-5, 4.6e-4)),
    ] {
        let mut p = p0.clone();
        p.numerics.hull_slices = ns;
        p.numerics.wing_strips = nw;
        let e = Plant::new(p).unwrap().evaluate(t, &x0, &ZERO);
        let (rf, rm) = relative(&e.disturbance, &bf);
        println!("{ns} slices / {nw} strips: force {rf:.2e}, moment {rm:.2e}");
        assert!(rf < bound.0 && rm < bound.1, "{ns}/{nw}: {rf} {rm}");
    }
    let mut x = x0;
    x[2] = 2.0;
    let mut p = p0.clone();
    p.vehicle.wing_span = 2.0 * p.vehicle.radius;
    let e = Plant::new(p.clone()).unwrap().evaluate(t, &x, &ZERO);
    let (bf, _) = brute_force_wave_load(&p, &x, t, 1200);
    let (rf, rm) = relative(&e.disturbance, &bf);
    println!("submerged hull: force {rf:.2e}, moment {rm:.2e}");
    assert!(rf < 1e-5 && rm < 1e-5, "{rf} {rm}");
}

/// Fully submerged, the wetted surface is closed: the plant's volume
/// integral must equal eq 10, 11 as the surface integral over the panel
/// mesh (a different discretization of the same Gauss identity). At the
/// docs pose lowered to 2 m the mesh converges to it at second order:
/// relative force / moment differences 2.3e-4 / 3.8e-4 at 96/48/24 panels,
/// 5.7e-5 / 9.5e-5 at 192/96/48, 1.4e-5 / 2.4e-5 at 384/192/96. Asserted:
/// twice the first, and a ratio above 3 per doubling.
#[test]
fn submerged_wave_load_equals_the_panel_surface_integral() {
    let (p, mut x, t) = docs_pose();
    x[2] = 2.0;
    let plant = Plant::new(p.clone()).unwrap();
    let e = plant.evaluate(t, &x, &ZERO);
    let v = &p.vehicle;
    let wave = AiryWave::new(&p.waves, p.environment.gravity);
    let r = rotation(x[3], x[4], x[5]);
    let pos = Vector3::new(x[0], x[1], x[2]);
    let mut previous: Option<(f64, f64)> = None;
    for n in [48usize, 96, 192] {
        let mesh = PanelMesh::new(&SurfaceSpec {
            radius: v.radius,
            l_u: v.l_u,
            l_d: v.l_d,
            wing_span: v.wing_span,
            wing_chord: v.wing_chord,
            wing_thickness: v.wing_thickness,
            wing_x: v.wing_x,
            wing_z: v.wing_z,
            n_axial: 2 * n,
            n_around: n,
            n_span: n / 2,
        });
        let panels = mesh.froude_krylov(&wave, &pos, &r, t, p.environment.rho_water);
        let (rf, rm) = relative(&panels, &e.disturbance);
        println!(
            "submerged, {}/{n}/{} panels: {:.5?} against the volume integral {:.5?}: {rf:.1e}, {rm:.1e}",
            2 * n,
            n / 2,
            panels.as_slice(),
            e.disturbance.as_slice()
        );
        match previous {
            None => assert!(rf < 4.6e-4 && rm < 7.6e-4, "{rf} {rm}"),
            Some((pf, pm)) => assert!(pf / rf > 3.0 && pm / rm > 3.0, "{pf}/{rf}, {pm}/{rm}"),
        }
        previous = Some((rf, rm));
    }
}

// ---------------------------------------------------------------------------
// Water entry and exit.

/// A level vehicle, symmetric about its mid-length (l_u = l_d, wings and G
/// at mid-length, z_G = 0), without drag, lift and linear damping: only
/// weight, buoyancy, added mass and the entry term act.
fn symmetric_undamped() -> Plant {
    let mut p = PlantParams::default();
    p.synthetic.enabled = false;
    let v = &mut p.vehicle;
    let length = v.l_u + v.l_d;
    v.l_u = 0.5 * length;
    v.l_d = 0.5 * length;
    v.wing_x = 0.0;
    v.z_g = 0.0;
    inviscid(&mut p);
    Plant::new(p).unwrap()
}

/// What a crossing of the surface did: kinetic energy ½νᵀMν and NED heave
/// velocity where it began and ended, the work of weight and buoyancy and
/// their impulse (NED z) in between, and the heave mass at both ends.
struct Crossing {
    ke: (f64, f64),
    w: (f64, f64),
    work: f64,
    impulse: f64,
    mass: (f64, f64),
}

/// Integrates from `x` until `done(evaluation)`, from the first point where
/// `started` holds: the [`Crossing`] between the two.
fn cross(
    plant: &Plant,
    mut x: State,
    started: impl Fn(&Evaluation) -> bool,
    done: impl Fn(&Evaluation) -> bool,
) -> Crossing {
    let h = 1e-4;
    let kinetic = |e: &Evaluation, x: &State| {
        let nu = x.fixed_rows::<6>(6).into_owned();
        0.5 * nu.dot(&(e.mass_matrix * nu))
    };
    let mut t = 0.0;
    let mut first: Option<(f64, f64, f64)> = None;
    let (mut work, mut impulse) = (0.0, 0.0);
    for _ in 0..400_000 {
        let e0 = plant.evaluate(t, &x, &ZERO);
        if first.is_none() && started(&e0) {
            first = Some((kinetic(&e0, &x), x[8], e0.mass_matrix[(2, 2)]));
        }
        let nu0 = x.fixed_rows::<6>(6).into_owned();
        plant.integrate(t, h, &mut x, &ZERO).unwrap();
        t += h;
        let e1 = plant.evaluate(t, &x, &ZERO);
        let nu1 = x.fixed_rows::<6>(6).into_owned();
        if first.is_some() {
            work += 0.5 * h * (nu0.dot(&(-e0.restoring)) + nu1.dot(&(-e1.restoring)));
            impulse += 0.5 * h * (-e0.restoring[2] - e1.restoring[2]);
        }
        if let (Some((ke0, w0, m0)), true) = (first, done(&e1)) {
            return Crossing {
                ke: (ke0, kinetic(&e1, &x)),
                w: (w0, x[8]),
                work,
                impulse,
                mass: (m0, e1.mass_matrix[(2, 2)]),
            };
        }
    }
    panic!("the crossing did not end");
}

/// docs/plant-model.md: the level symmetric vehicle dropped from 0.3 m above
/// the calm surface meets the water at 2.17 m/s (76.5 J); fully submerged it
/// moves at 0.853 m/s (35.0 J) while weight and buoyancy did 18.7 J: 60.3 J
/// dissipated in the entrained water, none created (before: 2.367 m/s and
/// 269.0 J, 173.8 J created). Asserted: kinetic energy after ≤ before + work
/// (within 1% of the energy before), and the heave momentum
/// (m + a₃₃)w equals m w₀ plus the impulse of weight and buoyancy to 1%
/// (the entry term conserves it exactly).
#[test]
fn water_entry_creates_no_energy_and_conserves_momentum() {
    let plant = symmetric_undamped();
    let mut x = State::zeros();
    x[2] = -0.3;
    let c = cross(&plant, x, |e| e.immersion > 0.0, |e| e.immersion >= 1.0);
    let created = c.ke.1 - c.ke.0 - c.work;
    let w_momentum = (c.mass.0 * c.w.0 + c.impulse) / c.mass.1;
    println!(
        "entry: contact w = {:.4} m/s, KE {:.2} J; submerged w = {:.4} m/s, KE {:.2} J, heave mass {:.1} -> {:.1} kg; work {:.2} J; created {created:.2} J; momentum value {w_momentum:.4} m/s",
        c.w.0, c.ke.0, c.w.1, c.ke.1, c.mass.0, c.mass.1, c.work
    );
    assert!((c.w.0 - 2.17).abs() < 0.01, "{}", c.w.0);
    assert!(created <= 0.01 * c.ke.0, "{created} J created");
    assert!(
        (c.w.1 / w_momentum - 1.0).abs() < 0.01,
        "{} vs {w_momentum}",
        c.w.1
    );
}

/// docs/plant-model.md: the same vehicle leaving the water upwards at
/// 3 m/s from 0.2 m below the surface creates no energy either: the added
/// mass it loses carries its share of kinetic energy into the wake.
/// Asserted: kinetic energy after ≤ before + work (1% of before).
#[test]
fn water_exit_creates_no_energy() {
    let plant = symmetric_undamped();
    let mut x = State::zeros();
    x[2] = 0.2;
    x[8] = -3.0;
    let c = cross(&plant, x, |e| e.immersion < 1.0, |e| e.immersion <= 0.0);
    let created = c.ke.1 - c.ke.0 - c.work;
    println!(
        "exit: w {:.4} -> {:.4} m/s, KE {:.2} -> {:.2} J, heave mass {:.1} -> {:.1} kg; work {:.2} J; created {created:.2} J",
        c.w.0, c.w.1, c.ke.0, c.ke.1, c.mass.0, c.mass.1, c.work
    );
    assert!(created <= 0.01 * c.ke.0, "{created} J created");
    assert!(
        created < -0.1 * c.ke.0,
        "the shed added mass takes energy: {created}"
    );
}

/// The entry term acts only while an element's added mass grows: in the
/// default scenario (an exit) it stays below 1 N and 1 N·m, against
/// kilonewtons of control, so the paper's numbers are unchanged.
#[test]
fn default_exit_has_next_to_no_entry_term() {
    let plant = Plant::new(PlantParams::default()).unwrap();
    let mut x = plant.initial_state();
    // The reference pose's vertical climb: the nominal trajectory of eq 31
    // is tracked to millimetres, so a constant upward surge shows the same
    // kind of exit.
    let tau = Vector6::new(700.0, 0.0, 0.0, 0.0, 0.0, 0.0);
    let h = 1e-3;
    let mut worst: f64 = 0.0;
    for k in 0..2500 {
        let t = k as f64 * h;
        let e = plant.evaluate(t, &x, &tau);
        worst = worst.max(e.entry_momentum.amax());
        plant.integrate(t, h, &mut x, &tau).unwrap();
    }
    println!("exit under 700 N of surge: max |entry term| {worst:.3e}");
    assert!(worst < 1.0, "{worst}");
}
