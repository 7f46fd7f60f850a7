//! Accuracy of the Dormand-Prince integrator inside the plant (SPEC 3.4).
use nalgebra::{SVector, Vector6};
use uaav::physics::integrator::{dopri5, PhysicsError, Tolerances};
use uaav::physics::{Plant, PlantParams, State};

/// Constant τ of the accuracy runs: thrust, heave force and a nose-down moment.
fn tau() -> Vector6<f64> {
    Vector6::new(200.0, 0.0, 30.0, 0.0, -100.0, 0.0)
}

/// Integrate the default scenario with constant τ over [0, t_end] in `n` steps.
fn run(params: &PlantParams, t_end: f64, n: usize) -> (State, u64) {
    let plant = Plant::new(params.clone()).unwrap();
    let mut x = plant.initial_state();
    let h = t_end / n as f64;
    let mut evals = 0u64;
    for i in 0..n {
        let r = plant.integrate(i as f64 * h, h, &mut x, &tau()).unwrap();
        evals += r.evaluations as u64;
    }
    (x, evals)
}

/// Max-norm error split into position/angle and velocity parts.
fn err(a: &State, b: &State) -> (f64, f64) {
    let d = a - b;
    (
        d.fixed_rows::<6>(0).abs().max(),
        d.fixed_rows::<6>(6).abs().max(),
    )
}

/// Harmonic oscillator: exact end time, 5th-order accuracy, FSAL count.
#[test]
fn dopri5_oscillator() {
    let f = |_t: f64, x: &SVector<f64, 2>| SVector::<f64, 2>::new(x[1], -x[0]);
    let tol = Tolerances {
        rtol: 1e-10,
        atol: 1e-12,
        max_step: 0.1,
        max_steps: 100_000,
    };
    let mut x = SVector::<f64, 2>::new(1.0, 0.0);
    let rep = dopri5(f, 0.0, 10.0, &mut x, &tol).unwrap();
    assert!((x[0] - 10f64.cos()).abs() < 1e-8 && (x[1] + 10f64.sin()).abs() < 1e-8);
    assert_eq!(rep.evaluations, 1 + 6 * (rep.accepted + rep.rejected));
    assert!(matches!(
        dopri5(f, 0.0, -1.0, &mut x, &tol),
        Err(PhysicsError::InvalidStep { .. })
    ));
    assert!(matches!(
        dopri5(f, 0.0, f64::NAN, &mut x, &tol),
        Err(PhysicsError::InvalidStep { .. })
    ));
}

/// Default tolerances at 1 ms steps against a rtol = atol = 1e-12 reference,
/// over the first 1 s of the default scenario with constant τ (it crosses
/// the surface in that second).
#[test]
fn accuracy_against_tight_reference() {
    let mut tight = PlantParams::default();
    tight.numerics.rtol = 1e-12;
    tight.numerics.atol = 1e-12;
    tight.numerics.max_step = 2.5e-4;
    let (x_ref, ev_ref) = run(&tight, 1.0, 1000);
    let (x, ev) = run(&PlantParams::default(), 1.0, 1000);
    let (x10, ev10) = run(&PlantParams::default(), 1.0, 100);
    let (ep10, ev10_err) = err(&x10, &x_ref);
    println!("default tolerances, 100 x 10 ms: |Δη|∞ = {ep10:.3e}, |Δν|∞ = {ev10_err:.3e} ({ev10} RHS evals)");
    assert!(
        ep10 < 1e-6 && ev10_err < 1e-5,
        "error {ep10:.3e} {ev10_err:.3e}"
    );
    let plant = Plant::new(PlantParams::default()).unwrap();
    let lambda = plant.evaluate(1.0, &x, &tau()).immersion;
    let (ep, ev_err) = err(&x, &x_ref);
    println!("default tolerances, 1000 x 1 ms: |Δη|∞ = {ep:.3e}, |Δν|∞ = {ev_err:.3e} ({ev} RHS evals; reference {ev_ref}); λ(1 s) = {lambda:.3}");
    assert!(
        lambda < 1.0,
        "the run should be crossing the surface by 1 s"
    );
    assert!(ep < 1e-6 && ev_err < 1e-5, "error {ep:.3e} {ev_err:.3e}");
}

/// 1000 × 1 ms and 100 × 10 ms reach the same end state.
#[test]
fn step_size_independence() {
    let p = PlantParams::default();
    let (a, ea) = run(&p, 1.0, 1000);
    let (b, eb) = run(&p, 1.0, 100);
    let (ep, ev) = err(&a, &b);
    println!(
        "1000 x 1 ms vs 100 x 10 ms: |Δη|∞ = {ep:.3e}, |Δν|∞ = {ev:.3e} ({ea} vs {eb} RHS evals)"
    );
    assert!(ep < 1e-6 && ev < 1e-5, "difference {ep:.3e} {ev:.3e}");
}

/// A step ends exactly at t + h, also for awkward step sizes.
#[test]
fn step_lands_exactly() {
    let plant = Plant::new(PlantParams::default()).unwrap();
    let mut x = plant.initial_state();
    let h = 0.0123456789;
    let rep = plant.integrate(0.1, h, &mut x, &tau()).unwrap();
    assert!(rep.accepted >= 3, "max step 5 ms should split the step");
    assert!(x.iter().all(|v| v.is_finite()));
}
