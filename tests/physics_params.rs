//! Parameter validation (docs/design.md §5: invalid values rejected with the field
//! name, here the Rust field path of `ParamError::field`) and serde round trip.
use uaav::physics::{Plant, PlantParams};

#[test]
fn default_validates() {
    let p = PlantParams::default();
    p.validate().unwrap();
    assert!(p.synthetic.enabled && p.synthetic.scale == 1.0);
    assert!(!p.wind.enabled && !p.waves.enabled);
    assert_eq!(p.initial.eta[2], 2.0);
    assert_eq!(p.initial.eta[4], 0.698);
    assert_eq!(p.initial.nu[0], 0.169);
    assert_eq!(p.initial.nu[2], 0.1333);
    Plant::new(p).unwrap();
}

fn rejected(f: impl FnOnce(&mut PlantParams)) -> String {
    let mut p = PlantParams::default();
    f(&mut p);
    let e = p.validate().expect_err("should be rejected");
    assert!(!e.message.is_empty());
    assert_eq!(Plant::new(p).unwrap_err().field, e.field);
    e.field
}

#[test]
fn invalid_values_rejected_with_field_name() {
    assert_eq!(rejected(|p| p.vehicle.mass = -1.0), "vehicle.mass");
    assert_eq!(rejected(|p| p.vehicle.mass = f64::NAN), "vehicle.mass");
    assert_eq!(rejected(|p| p.vehicle.radius = 0.0), "vehicle.radius");
    assert_eq!(rejected(|p| p.vehicle.l_u = f64::NAN), "vehicle.l_u");
    assert_eq!(rejected(|p| p.vehicle.i_y = f64::INFINITY), "vehicle.i_y");
    assert_eq!(rejected(|p| p.vehicle.z_g = f64::NAN), "vehicle.z_g");
    assert_eq!(
        rejected(|p| p.vehicle.cd_crossflow = -0.1),
        "vehicle.cd_crossflow"
    );
    assert_eq!(
        rejected(|p| p.vehicle.linear_damping_water[2] = -1.0),
        "vehicle.linear_damping_water[2]"
    );
    assert_eq!(
        rejected(|p| p.environment.rho_water = 0.0),
        "environment.rho_water"
    );
    assert_eq!(
        rejected(|p| p.environment.gravity = f64::NAN),
        "environment.gravity"
    );
    assert_eq!(
        rejected(|p| p.numerics.hull_slices = 0),
        "numerics.hull_slices"
    );
    assert_eq!(rejected(|p| p.numerics.rtol = 0.0), "numerics.rtol");
    assert_eq!(rejected(|p| p.initial.eta[4] = f64::NAN), "initial.eta[4]");
    assert_eq!(rejected(|p| p.initial.nu[0] = f64::NAN), "initial.nu[0]");
    assert_eq!(
        rejected(|p| p.synthetic.scale = f64::NAN),
        "synthetic.scale"
    );
    assert_eq!(rejected(|p| p.waves.omega = -1.0), "waves.omega");
    assert_eq!(
        rejected(|p| p.wind.velocity.x = f64::NAN),
        "wind.velocity[0]"
    );
    // Products of inertia that make M_RB indefinite.
    assert_eq!(rejected(|p| p.vehicle.i_xy = 10.0), "vehicle.i_x");
}

#[test]
fn serde_round_trip() {
    let mut p = PlantParams::default();
    p.waves.enabled = true;
    let bytes = bincode::serialize(&p).unwrap();
    let q: PlantParams = bincode::deserialize(&bytes).unwrap();
    assert_eq!(p, q);
    let plant = Plant::new(p).unwrap();
    let bytes = bincode::serialize(&plant).unwrap();
    let back: Plant = bincode::deserialize(&bytes).unwrap();
    let x = plant.initial_state();
    let tau = nalgebra::Vector6::new(1.0, 2.0, 3.0, 0.1, 0.2, 0.3);
    assert_eq!(
        plant.evaluate(0.3, &x, &tau).xdot,
        back.evaluate(0.3, &x, &tau).xdot
    );
}

/// README (`vehicle.mass` = 32.5 kg): "2% below ρ_w∇ = 33.18 kg".
#[test]
fn displaced_mass_rho_w_volume_is_33_18_kg() {
    let p = PlantParams::default();
    let plant = Plant::new(p.clone()).unwrap();
    let volume = plant.geometry().volume;
    let displaced = p.environment.rho_water * volume;
    let below = 1.0 - p.vehicle.mass / displaced;
    println!(
        "∇ = {volume:.6} m³, ρ_w∇ = {displaced:.4} kg; m = {} kg is {:.2}% below",
        p.vehicle.mass,
        100.0 * below
    );
    assert!((volume - 0.032368).abs() < 5e-7, "∇ = {volume}");
    assert!((displaced - 33.18).abs() < 0.01, "ρ_w∇ = {displaced:.4} kg");
    assert!((below - 0.02).abs() < 0.005, "{:.2}% below", 100.0 * below);
}

/// README (`vehicle.mass`): "slightly positive buoyancy (6.7 N)". Measured
/// (ρ_w∇ − m) g = 6.64 N, which rounds to 6.6 N, not 6.7 N.
#[test]
fn buoyancy_surplus_fully_submerged_is_6_64_n() {
    let p = PlantParams::default();
    let plant = Plant::new(p.clone()).unwrap();
    let g = p.environment.gravity;
    let surplus = (p.environment.rho_water * plant.geometry().volume - p.vehicle.mass) * g;
    println!("(ρ_w∇ − m) g = {surplus:.4} N (README: 6.7 N)");
    assert!(surplus > 0.0, "not positively buoyant: {surplus}");
    assert!(
        (surplus - 6.64).abs() < 0.01,
        "(ρ_w∇ − m) g = {surplus:.4} N"
    );
}
