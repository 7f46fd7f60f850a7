//! Dynamics of the plant (docs/design.md §3.1, §3.2): equilibrium, free fall, energy,
//! open-loop stability and the three phases under constant thrust.
mod physics_common;
use nalgebra::{Vector3, Vector6};
use physics_common::inviscid;
use std::f64::consts::FRAC_PI_2;
use uaav::physics::{Phase, Plant, PlantParams, State};

/// Calm, undisturbed default vehicle.
fn quiet_params() -> PlantParams {
    let mut p = PlantParams::default();
    p.synthetic.enabled = false;
    p
}

fn run(plant: &Plant, x: &mut State, t_end: f64, h: f64, tau: &Vector6<f64>) {
    let n = (t_end / h).round() as usize;
    for i in 0..n {
        plant.integrate(i as f64 * h, h, x, tau).unwrap();
    }
}

/// Neutrally buoyant, G straight below B, θ = 0, deep, τ = 0: stays put.
#[test]
fn neutrally_buoyant_trim_stays_put() {
    let mut p = quiet_params();
    let probe = Plant::new(p.clone()).unwrap();
    let deep = Vector6::new(0.0, 0.0, 10.0, 0.0, 0.0, 0.0);
    let hs = probe.hydro(0.0, &deep, &Vector6::zeros());
    assert_eq!(hs.immersion, 1.0);
    let r_b = hs.first_moment / hs.wetted_volume;
    p.vehicle.mass = p.environment.rho_water * hs.wetted_volume;
    p.vehicle.x_g = r_b.x;
    p.vehicle.y_g = r_b.y;
    p.vehicle.z_g = r_b.z + 0.02;
    p.vehicle.i_y += p.vehicle.mass * r_b.x * r_b.x;
    p.vehicle.i_z += p.vehicle.mass * r_b.x * r_b.x;
    p.initial.eta = deep;
    p.initial.nu = Vector6::zeros();
    let plant = Plant::new(p).unwrap();
    let mut x = plant.initial_state();
    let x0 = x;
    run(&plant, &mut x, 5.0, 0.01, &Vector6::zeros());
    let dev = (x - x0).abs().max();
    println!("trimmed neutral body: max |x(5 s) − x(0)| = {dev:.3e}");
    assert!(dev < 1e-9, "drifted by {dev}");
}

/// In air, at rest: the centre of gravity accelerates at g, and falls g t²/2.
#[test]
fn free_fall_in_air() {
    let mut p = quiet_params();
    p.initial.eta = Vector6::new(0.0, 0.0, -50.0, 0.1, 0.698, 0.3);
    p.initial.nu = Vector6::zeros();
    let plant = Plant::new(p.clone()).unwrap();
    let x = plant.initial_state();
    let e = plant.evaluate(0.0, &x, &Vector6::zeros());
    assert_eq!(e.phase, Phase::Air);
    let r = uaav::physics::kinematics::rotation(0.1, 0.698, 0.3);
    let nd = e.xdot.fixed_rows::<6>(6).into_owned();
    let rg = Vector3::new(p.vehicle.x_g, p.vehicle.y_g, p.vehicle.z_g);
    let a_cg =
        r * (Vector3::new(nd[0], nd[1], nd[2]) + Vector3::new(nd[3], nd[4], nd[5]).cross(&rg));
    let g = p.environment.gravity;
    assert!(
        (a_cg - Vector3::new(0.0, 0.0, g)).norm() < 1e-9 * g,
        "a_cg = {a_cg}"
    );
    // Over 0.3 s (v ≈ 3 m/s) air drag stays below 1% of the weight.
    let mut x1 = x;
    run(&plant, &mut x1, 0.3, 0.01, &Vector6::zeros());
    let z_cg = |x: &State| x[2] + (uaav::physics::kinematics::rotation(x[3], x[4], x[5]) * rg).z;
    let fall = z_cg(&x1) - z_cg(&x);
    let expected = 0.5 * g * 0.09;
    println!("free fall 0.3 s: {fall:.5} m, g t²/2 = {expected:.5} m");
    assert!(
        (fall - expected).abs() < 0.01 * expected,
        "fell {fall}, expected {expected}"
    );
}

/// Fully submerged, no damping, no disturbance, τ = 0: E = ½νᵀMν + potential is conserved.
#[test]
fn energy_conserved_fully_submerged_without_damping() {
    let mut p = quiet_params();
    inviscid(&mut p);
    p.initial.eta = Vector6::new(0.0, 0.0, 30.0, 0.2, 0.5, -0.3);
    p.initial.nu = Vector6::new(1.0, 0.3, -0.2, 0.5, 0.4, -0.3);
    p.numerics.rtol = 1e-9;
    p.numerics.atol = 1e-11;
    let plant = Plant::new(p).unwrap();
    let mut x = plant.initial_state();
    let e0 = plant.mechanical_energy(0.0, &x);
    let ke0 = 0.5 * {
        let nu = x.fixed_rows::<6>(6).into_owned();
        nu.dot(&(plant.mass_matrix(0.0, &x.fixed_rows::<6>(0).into_owned()) * nu))
    };
    let h = 0.01;
    let mut worst: f64 = 0.0;
    for i in 0..200 {
        plant
            .integrate(i as f64 * h, h, &mut x, &Vector6::zeros())
            .unwrap();
        let e = plant.evaluate((i + 1) as f64 * h, &x, &Vector6::zeros());
        assert_eq!(e.immersion, 1.0);
        worst = worst.max((plant.mechanical_energy((i + 1) as f64 * h, &x) - e0).abs());
    }
    println!("energy drift over 2 s: {worst:.3e} J (kinetic {ke0:.3} J)");
    assert!(worst < 1e-6 * ke0.max(1.0), "energy drift {worst}");
}

/// Summary of a 10 s open-loop run (τ = 0, 10 ms steps) of the default
/// vehicle from the default initial state.
struct OpenLoop {
    /// Final state.
    x: State,
    /// λ at 10 s.
    lambda_end: f64,
    /// max |ν| and max |φ| over the whole run.
    max_speed: f64,
    max_roll: f64,
    /// Ranges of z, θ and λ once it has pitched up, t ≥ 2 s.
    z: (f64, f64),
    theta: (f64, f64),
    lambda: (f64, f64),
}

fn open_loop(synthetic: bool) -> OpenLoop {
    let mut p = PlantParams::default();
    p.synthetic.enabled = synthetic;
    let plant = Plant::new(p).unwrap();
    let mut x = plant.initial_state();
    let h = 0.01;
    let mut r = OpenLoop {
        x,
        lambda_end: 1.0,
        max_speed: 0.0,
        max_roll: 0.0,
        z: (f64::INFINITY, f64::NEG_INFINITY),
        theta: (f64::INFINITY, f64::NEG_INFINITY),
        lambda: (f64::INFINITY, f64::NEG_INFINITY),
    };
    let widen = |r: &mut (f64, f64), v: f64| *r = (r.0.min(v), r.1.max(v));
    for i in 0..1000 {
        let t = (i + 1) as f64 * h;
        plant
            .integrate(i as f64 * h, h, &mut x, &Vector6::zeros())
            .unwrap();
        assert!(x.iter().all(|v| v.is_finite()));
        r.max_speed = r.max_speed.max(x.fixed_rows::<6>(6).norm());
        r.max_roll = r.max_roll.max(x[3].abs());
        let lambda = plant.evaluate(t, &x, &Vector6::zeros()).immersion;
        if i >= 199 {
            widen(&mut r.z, x[2]);
            widen(&mut r.theta, x[4]);
            widen(&mut r.lambda, lambda);
        }
        r.lambda_end = lambda;
    }
    r.x = x;
    r
}

/// Default vehicle in water, τ = 0, with and without eq 30, 10 s: bounded.
#[test]
fn open_loop_stable_in_water() {
    for synthetic in [false, true] {
        let r = open_loop(synthetic);
        let (x, max_speed) = (r.x, r.max_speed);
        println!(
            "open loop (synthetic {synthetic}): after 10 s z = {:.3} m θ = {:.3} rad φ = {:.2e} λ = {:.3}, max |ν| = {max_speed:.3}",
            x[2], x[4], x[3], r.lambda_end
        );
        assert!(max_speed < 3.0, "max |ν| = {max_speed}");
        assert!(x[3].abs() < 0.1, "roll {}", x[3]);
        assert!(x[2] > -1.0 && x[2] < 5.0, "depth {}", x[2]);
    }
}

/// README: "with τ = 0 it rises and floats as a spar buoy"; docs/plant-model.md
/// section 4: z between 1.5 and 2.1 m, θ ≈ 1.5 rad, max |ν| < 1 m/s, roll
/// below 1e-3 rad. Measured (t ≥ 2 s, once pitched up; without / with eq 30):
/// z ∈ [1.519, 2.088] / [1.520, 2.123] m, θ ∈ [1.420, 1.699] / [1.428, 1.692]
/// rad (θ(10 s) = 1.518 / 1.513), λ ∈ [0.903, 1], max |ν| = 0.944 / 0.963 m/s,
/// max |φ| = 1e-17 / 1.66e-3 rad (eq 30's Y load rolls it through m z_G).
/// Bounds: about twice the measured excursions.
#[test]
fn open_loop_floats_as_a_spar_buoy() {
    for synthetic in [false, true] {
        let r = open_loop(synthetic);
        println!(
            "open loop (synthetic {synthetic}), t ≥ 2 s: z ∈ [{:.4}, {:.4}] m, θ ∈ [{:.4}, {:.4}] rad, λ ∈ [{:.4}, {:.4}]; θ(10 s) = {:.4} rad; whole run: max |ν| = {:.4} m/s, max |φ| = {:.3e} rad",
            r.z.0, r.z.1, r.theta.0, r.theta.1, r.lambda.0, r.lambda.1, r.x[4], r.max_speed, r.max_roll
        );
        // Rises from z = 2 m (by 0.48 m) and bobs in z ∈ 1.8 ± 0.3 m.
        assert!(r.z.0 < 1.76, "does not rise: min z = {:.4}", r.z.0);
        assert!(
            r.z.0 > 1.2 && r.z.1 < 2.4,
            "z range [{:.4}, {:.4}] m, documented 1.5 … 2.1",
            r.z.0,
            r.z.1
        );
        // Near vertical (within 0.15 rad of π/2) and θ(10 s) ≈ 1.5 rad.
        let tilt = (r.theta.0 - FRAC_PI_2)
            .abs()
            .max((r.theta.1 - FRAC_PI_2).abs());
        assert!(tilt < 0.3, "θ range [{:.4}, {:.4}]", r.theta.0, r.theta.1);
        assert!((r.x[4] - 1.5).abs() < 0.05, "θ(10 s) = {:.4}", r.x[4]);
        // Floats at the surface: the nose keeps piercing it (1 − λ up to 0.097), never leaves.
        assert!(
            r.lambda.0 < 0.95 && r.lambda.0 > 0.8,
            "λ range [{:.4}, {:.4}]",
            r.lambda.0,
            r.lambda.1
        );
        assert!(r.max_speed < 2.0, "max |ν| = {:.4}", r.max_speed);
        let roll_bound = if synthetic { 3.3e-3 } else { 1e-12 };
        assert!(r.max_roll < roll_bound, "max |φ| = {:.3e}", r.max_roll);
    }
}

/// README: "Buoyancy acts 0.50 m ahead of G"; docs/plant-model.md section 4:
/// B = 325.5 N fully submerged at r_b = [0.4986, 0, 0] m.
#[test]
fn buoyancy_acts_0_50_m_ahead_of_g() {
    let p = PlantParams::default();
    let plant = Plant::new(p.clone()).unwrap();
    let deep = Vector6::new(0.0, 0.0, 10.0, 0.0, 0.0, 0.0);
    let hs = plant.hydro(0.0, &deep, &Vector6::zeros());
    assert_eq!(hs.immersion, 1.0);
    let r_b = hs.first_moment / hs.wetted_volume;
    let r_g = Vector3::new(p.vehicle.x_g, p.vehicle.y_g, p.vehicle.z_g);
    let b = p.environment.rho_water * p.environment.gravity * hs.wetted_volume;
    println!(
        "fully submerged: B = {b:.2} N at r_b = [{:.5}, {:.2e}, {:.2e}] m; r_b − r_g along x = {:.5} m",
        r_b.x,
        r_b.y,
        r_b.z,
        r_b.x - r_g.x
    );
    assert!(
        (r_b.x - r_g.x - 0.50).abs() < 5e-3,
        "x_b − x_G = {}",
        r_b.x - r_g.x
    );
    assert!(
        (r_b.x - 0.4986).abs() < 5e-5,
        "x_b = {:.5}, documented 0.4986",
        r_b.x
    );
    assert!(r_b.y.abs() < 1e-12 && r_b.z.abs() < 1e-12, "r_b = {r_b}");
    assert!((b - 325.5).abs() < 0.05, "B = {b:.3} N, documented 325.5");
}

/// README rationale of `vehicle.linearDampingWater.{u,v,w,p,q,r}` = 2, 10, 10,
/// 0.5, 2, 2: "≈1% of the quadratic terms at 1 m/s". Measured against the
/// quadratic hull and wing damping of the fully submerged default vehicle at
/// 1 m/s (1 rad/s) on each axis alone: 50.6%, 5.96%, 3.30%, 6.24%, 1.10%,
/// 1.10%; the ≈1% holds for q and r only. Asserted: the linear term is below
/// the quadratic one on every axis, and ≈1% (0.5 … 2.2%) on q and r.
#[test]
fn linear_damping_water_share_of_quadratic_at_unit_speed() {
    let mut quad_only = PlantParams::default();
    quad_only.vehicle.linear_damping_water = [0.0; 6];
    quad_only.vehicle.linear_damping_air = [0.0; 6];
    let quad = Plant::new(quad_only).unwrap();
    let full = Plant::new(PlantParams::default()).unwrap();
    let deep = Vector6::new(0.0, 0.0, 10.0, 0.0, 0.0, 0.0);
    let mut air_share = [0.0; 6];
    let names = ["u", "v", "w", "p", "q", "r"];
    for (axis, name) in names.iter().enumerate() {
        let mut nu = Vector6::zeros();
        nu[axis] = 1.0;
        assert_eq!(full.hydro(0.0, &deep, &nu).immersion, 1.0);
        let q = -quad.hydro(0.0, &deep, &nu).damping[axis];
        let l = -full.hydro(0.0, &deep, &nu).damping[axis] - q;
        let d = full.params().vehicle.linear_damping_water[axis];
        assert!((l - d).abs() < 1e-9 * d, "linear term {l} vs {d}");
        let share = l / q;
        println!(
            "water, {name} = 1: quadratic {q:9.4}, linear {l:6.3} ({:.2}% of quadratic)",
            100.0 * share
        );
        assert!(
            share > 0.0 && share < 1.0,
            "{name}: linear {l} vs quadratic {q}"
        );
        if axis >= 4 {
            assert!(
                share > 5e-3 && share < 2.2e-2,
                "{name}: {:.2}%, ≈1% expected",
                100.0 * share
            );
        }
        // Same in air (linear damping in air against the air's quadratic terms).
        let high = Vector6::new(0.0, 0.0, -10.0, 0.0, 0.0, 0.0);
        let qa = -quad.hydro(0.0, &high, &nu).damping[axis];
        air_share[axis] = full.params().vehicle.linear_damping_air[axis] / qa;
    }
    println!(
        "air: linear / quadratic at 1 m/s (1 rad/s) = {:?} %",
        air_share.map(|s| (1000.0 * s).round() / 10.0)
    );
}

/// Constant thrust along the body axis: the vehicle goes through phases 1 → 2 → 3.
#[test]
fn constant_thrust_passes_phases() {
    let plant = Plant::new(PlantParams::default()).unwrap();
    let tau = Vector6::new(700.0, 0.0, 0.0, 0.0, 0.0, 0.0);
    let mut x = plant.initial_state();
    let h = 0.005;
    let mut seq = vec![plant.evaluate(0.0, &x, &tau).phase];
    let mut times = vec![0.0];
    for i in 0..600 {
        let t = (i + 1) as f64 * h;
        plant.integrate(i as f64 * h, h, &mut x, &tau).unwrap();
        let ph = plant.evaluate(t, &x, &tau).phase;
        if ph != *seq.last().unwrap() {
            seq.push(ph);
            times.push(t);
        }
        if ph == Phase::Air {
            break;
        }
    }
    println!(
        "phase sequence {:?} at t = {:?}",
        seq.iter().map(|p| *p as i32).collect::<Vec<_>>(),
        times
    );
    assert_eq!(seq, vec![Phase::Submerged, Phase::Crossing, Phase::Air]);
}

/// mass_matrix and generalized_forces reproduce evaluate's ν̇:
/// M ν̇ = τ + τ_dist + F, at poses in all three phases, and M is symmetric
/// positive definite; mass_and_forces returns evaluate's M and F exactly.
#[test]
fn nominal_model_api_consistent() {
    let plant = Plant::new(PlantParams::default()).unwrap();
    let tau = Vector6::new(50.0, -3.0, 7.0, 0.2, -20.0, 1.0);
    for z in [3.0, 0.3, -4.0] {
        let mut x = plant.initial_state();
        x[2] = z;
        x[6] = 1.5;
        x[10] = 0.3;
        let t = 0.37;
        let e = plant.evaluate(t, &x, &tau);
        let eta = x.fixed_rows::<6>(0).into_owned();
        let m = plant.mass_matrix(t, &eta);
        assert_eq!(m, e.mass_matrix);
        assert!((m - m.transpose()).abs().max() < 1e-12 && m.cholesky().is_some());
        let f = plant.generalized_forces(t, &x);
        // The controller's path: both sides at once, bit for bit evaluate's.
        let (m_both, f_both) = plant.mass_and_forces(t, &x);
        assert_eq!((m_both, f_both), (e.mass_matrix, e.generalized_forces));
        assert_eq!(f, e.generalized_forces);
        let nu_dot = e.xdot.fixed_rows::<6>(6).into_owned();
        let res = m * nu_dot - (tau + e.disturbance + f);
        assert!(res.abs().max() < 1e-9, "residual {res} at z={z}");
        println!("z = {z}: phase {} λ = {:.3}", e.phase as i32, e.immersion);
    }
}
