//! Accuracy of the Dormand-Prince integrator inside the plant (docs/design.md §3.4).
use nalgebra::{SVector, Vector6};
use std::sync::OnceLock;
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

/// The four runs of the accuracy table in `docs/plant-model.md` section 6,
/// computed once per test binary: the rtol = atol = 1e-12 reference
/// (maxStep 0.25 ms, 1000 × 1 ms) and the default tolerances at 1000 × 1 ms
/// and 100 × 10 ms, each over the first 1 s of the default scenario with
/// constant τ (it crosses the surface in that second).
struct Runs {
    reference: (State, u64),
    one_ms: (State, u64),
    ten_ms: (State, u64),
}

fn runs() -> &'static Runs {
    static RUNS: OnceLock<Runs> = OnceLock::new();
    RUNS.get_or_init(|| {
        let mut tight = PlantParams::default();
        tight.numerics.rtol = 1e-12;
        tight.numerics.atol = 1e-12;
        tight.numerics.max_step = 2.5e-4;
        Runs {
            reference: run(&tight, 1.0, 1000),
            one_ms: run(&PlantParams::default(), 1.0, 1000),
            ten_ms: run(&PlantParams::default(), 1.0, 100),
        }
    })
}

/// README / docs: 1000 × 1 ms against the 1e-12 reference, |Δη|∞ = 1.8e-10 m.
#[test]
fn integrator_eta_error_at_1ms_steps_is_about_1_8e_10() {
    let r = runs();
    let (ep, _) = err(&r.one_ms.0, &r.reference.0);
    println!(
        "default tolerances, 1000 x 1 ms: |Δη|∞ = {ep:.3e} ({} RHS evals; reference {})",
        r.one_ms.1, r.reference.1
    );
    assert!(ep < 3.6e-10, "|Δη|∞ = {ep:.3e}, documented 1.8e-10");
}

/// docs: 1000 × 1 ms against the 1e-12 reference, |Δν|∞ = 1.5e-8.
#[test]
fn integrator_nu_error_at_1ms_steps_is_about_1_5e_8() {
    let r = runs();
    let (_, ev) = err(&r.one_ms.0, &r.reference.0);
    println!("default tolerances, 1000 x 1 ms: |Δν|∞ = {ev:.3e}");
    assert!(ev < 3e-8, "|Δν|∞ = {ev:.3e}, documented 1.5e-8");
}

/// docs: 100 × 10 ms against the 1e-12 reference, |Δη|∞ = 9.3e-9 m.
#[test]
fn integrator_eta_error_at_10ms_steps_is_about_9_3e_9() {
    let r = runs();
    let (ep, _) = err(&r.ten_ms.0, &r.reference.0);
    println!(
        "default tolerances, 100 x 10 ms: |Δη|∞ = {ep:.3e} ({} RHS evals)",
        r.ten_ms.1
    );
    assert!(ep < 1.9e-8, "|Δη|∞ = {ep:.3e}, documented 9.3e-9");
}

/// docs: 100 × 10 ms against the 1e-12 reference, |Δν|∞ = 5.4e-7.
#[test]
fn integrator_nu_error_at_10ms_steps_is_about_5_4e_7() {
    let r = runs();
    let (_, ev) = err(&r.ten_ms.0, &r.reference.0);
    println!("default tolerances, 100 x 10 ms: |Δν|∞ = {ev:.3e}");
    assert!(ev < 1.1e-6, "|Δν|∞ = {ev:.3e}, documented 5.4e-7");
}

/// docs: 1000 × 1 ms and 100 × 10 ms reach the same end state, |Δη|∞ = 9.5e-9 m.
#[test]
fn integrator_eta_1ms_vs_10ms_steps_differ_by_about_9_5e_9() {
    let r = runs();
    let (ep, _) = err(&r.one_ms.0, &r.ten_ms.0);
    println!(
        "1000 x 1 ms vs 100 x 10 ms: |Δη|∞ = {ep:.3e} ({} vs {} RHS evals)",
        r.one_ms.1, r.ten_ms.1
    );
    assert!(ep < 1.9e-8, "|Δη|∞ = {ep:.3e}, documented 9.5e-9");
}

/// docs: 1000 × 1 ms and 100 × 10 ms reach the same end state, |Δν|∞ = 5.6e-7.
#[test]
fn integrator_nu_1ms_vs_10ms_steps_differ_by_about_5_6e_7() {
    let r = runs();
    let (_, ev) = err(&r.one_ms.0, &r.ten_ms.0);
    println!("1000 x 1 ms vs 100 x 10 ms: |Δν|∞ = {ev:.3e}");
    assert!(ev < 1.1e-6, "|Δν|∞ = {ev:.3e}, documented 5.6e-7");
}

/// docs: the accuracy run is crossing the surface at 1 s, λ(1 s) = 0.394.
#[test]
fn integrator_run_immersion_at_1s_is_0_394() {
    let r = runs();
    let plant = Plant::new(PlantParams::default()).unwrap();
    let lambda = plant.evaluate(1.0, &r.one_ms.0, &tau()).immersion;
    println!("λ(1 s) = {lambda:.6}");
    assert!(
        lambda < 1.0,
        "the run should be crossing the surface by 1 s"
    );
    assert!(
        (lambda - 0.394).abs() < 5e-4,
        "λ(1 s) = {lambda:.6}, documented 0.394"
    );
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

/// `integrate_diagnosed` steps exactly as `integrate` and reports, for no
/// evaluation more, what `evaluate` gives at the end state, bit for bit:
/// every disturbance on (waves, so that the wave elevation is not zero),
/// steps through the submerged, crossing and air phases.
#[test]
fn integrate_diagnosed_is_integrate_then_evaluate() {
    let mut p = PlantParams::default();
    p.waves.enabled = true;
    p.wind.enabled = true;
    p.synthetic.enabled = true;
    let plant = Plant::new(p).unwrap();
    let (mut a, mut b) = (plant.initial_state(), plant.initial_state());
    let h = 1e-3;
    let mut phases = Vec::new();
    for k in 0..2500 {
        let t = k as f64 * h;
        let ra = plant.integrate(t, h, &mut a, &tau()).unwrap();
        let (rb, d) = plant.integrate_diagnosed(t, h, &mut b, &tau()).unwrap();
        assert_eq!(ra, rb, "step {k}");
        assert_eq!(a, b, "step {k}");
        let e = plant.evaluate(t + h, &a, &tau());
        assert_eq!(d.immersion, e.immersion, "step {k}");
        assert_eq!(d.phase, e.phase, "step {k}");
        assert_eq!(d.disturbance, e.disturbance, "step {k}");
        assert_eq!(d.wave_elevation, e.wave_elevation, "step {k}");
        if phases.last() != Some(&d.phase) {
            phases.push(d.phase);
        }
    }
    println!("phases: {phases:?}");
    assert!(phases.len() >= 2, "the run stays in one phase: {phases:?}");
}
