//! Dynamics of the plant (SPEC 3.1, 3.2): equilibrium, free fall, energy,
//! open-loop stability and the three phases under constant thrust.
use nalgebra::{Vector3, Vector6};
use uaav::physics::{Phase, Plant, PlantParams, State};

/// Calm, undisturbed default vehicle.
fn quiet_params() -> PlantParams {
    let mut p = PlantParams::default();
    p.synthetic.enabled = false;
    p
}

/// Damping, lift and drag switched off.
fn inviscid(p: &mut PlantParams) {
    let v = &mut p.vehicle;
    v.cd_axial = 0.0;
    v.cd_crossflow = 0.0;
    v.wing_cd0 = 0.0;
    v.wing_cd90 = 0.0;
    v.wing_lift_scale = 0.0;
    v.linear_damping_water = [0.0; 6];
    v.linear_damping_air = [0.0; 6];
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

/// Default vehicle in water, τ = 0, with and without eq 30, 10 s: bounded.
#[test]
fn open_loop_stable_in_water() {
    for synthetic in [false, true] {
        let mut p = PlantParams::default();
        p.synthetic.enabled = synthetic;
        let plant = Plant::new(p).unwrap();
        let mut x = plant.initial_state();
        let h = 0.01;
        let mut max_speed: f64 = 0.0;
        for i in 0..1000 {
            plant
                .integrate(i as f64 * h, h, &mut x, &Vector6::zeros())
                .unwrap();
            assert!(x.iter().all(|v| v.is_finite()));
            max_speed = max_speed.max(x.fixed_rows::<6>(6).norm());
        }
        let e = plant.evaluate(10.0, &x, &Vector6::zeros());
        println!(
            "open loop (synthetic {synthetic}): after 10 s z = {:.3} m θ = {:.3} rad φ = {:.2e} λ = {:.3}, max |ν| = {max_speed:.3}",
            x[2], x[4], x[3], e.immersion
        );
        assert!(max_speed < 3.0, "max |ν| = {max_speed}");
        assert!(x[3].abs() < 0.1, "roll {}", x[3]);
        assert!(x[2] > -1.0 && x[2] < 5.0, "depth {}", x[2]);
    }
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
/// positive definite.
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
        let nu_dot = e.xdot.fixed_rows::<6>(6).into_owned();
        let res = m * nu_dot - (tau + e.disturbance + f);
        assert!(res.abs().max() < 1e-9, "residual {res} at z={z}");
        println!("z = {z}: phase {} λ = {:.3}", e.phase as i32, e.immersion);
    }
}
