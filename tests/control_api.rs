//! The controller's sampled interface, parameters and state handling (docs/design.md §4):
//! direct feedthrough without side effects, commit semantics, validation naming
//! the Rust field path, clone/serde, external reference, output limits.
use nalgebra::Vector6;
use serde::{de::DeserializeOwned, Serialize};
use uaav::control::{
    ControlError, Controller, ControllerParams, ObserverOrder, Reference, ReferenceMode,
    ReferenceSample, Sample,
};
use uaav::physics::{Plant, PlantParams, State};

/// A new measurement under the Gauss–Seidel assumption.
const GS: Sample = Sample::GAUSS_SEIDEL;

fn default_state() -> State {
    Plant::new(PlantParams::default()).unwrap().initial_state()
}

/// Advance a plant one step with τ held.
fn step(plant: &Plant, t: f64, x: &mut State, tau: &Vector6<f64>) {
    plant.integrate(t, 1e-3, x, tau).unwrap();
}

/// A commit right after the outputs of the same sample were read (what the
/// FMU does: fmi2GetReal, then fmi2DoStep) gives, bit for bit, what a commit
/// alone gives; so does one after the outputs of other inputs, of a held
/// sample, or of a changed external reference were read.
#[test]
fn a_commit_after_reading_its_outputs_is_a_commit_alone() {
    let plant = Plant::new(PlantParams::default()).unwrap();
    let orders = [
        ObserverOrder::Off,
        ObserverOrder::First,
        ObserverOrder::Second,
    ];
    for (order, mode) in orders
        .into_iter()
        .flat_map(|o| [(o, ReferenceMode::BuiltIn), (o, ReferenceMode::External)])
    {
        let mut cp = ControllerParams::default();
        cp.observer.order = order;
        cp.reference.mode = mode;
        let mut read_first = Controller::new(cp.clone()).unwrap();
        let mut alone = Controller::new(cp).unwrap();
        // The built-in reference at t = 0, held: a sensible external one.
        let ext = Reference::new(ControllerParams::default().reference)
            .sample(0.0, &ReferenceSample::default());
        let mut x = plant.initial_state();
        for k in 0..300 {
            let t = k as f64 * 1e-3;
            match k % 4 {
                0 => {
                    let _ = read_first.output(t, &x, &ext, GS);
                }
                1 => {
                    let mut xp = x;
                    xp[2] += 1e-3;
                    let _ = read_first.output(t, &xp, &ext, GS);
                }
                2 => {
                    let _ = read_first.output(t, &x, &ext, Sample::Held);
                }
                _ => {
                    let mut other = ext;
                    other.x1d[0] += 1.0;
                    let _ = read_first.output(t, &x, &other, GS);
                }
            }
            let a = read_first.commit(t, &x, &ext, GS).unwrap();
            let b = alone.commit(t, &x, &ext, GS).unwrap();
            let bits = |o: &uaav::control::ControlOutput| -> Vec<u64> {
                o.tau
                    .iter()
                    .chain(o.disturbance_estimate.iter())
                    .map(|v| v.to_bits())
                    .collect()
            };
            assert_eq!(bits(&a), bits(&b), "{order:?}, {mode:?}, step {k}");
            assert_eq!(
                read_first.committed(),
                alone.committed(),
                "{order:?}, {mode:?}, step {k}"
            );
            step(&plant, t, &mut x, &a.tau);
        }
    }
}

/// Evaluate then accept is a commit: the same output and committed sample,
/// bit for bit, over a closed loop of each observer order; the pending
/// sample's output is `output`'s. Evaluating changes nothing, and a
/// pending sample evaluated before a commit or a reset is refused as stale,
/// leaving the controller as it was.
#[test]
fn evaluate_then_accept_is_a_commit_and_a_stale_sample_is_refused() {
    let plant = Plant::new(PlantParams::default()).unwrap();
    for order in [
        ObserverOrder::Off,
        ObserverOrder::First,
        ObserverOrder::Second,
    ] {
        let mut cp = ControllerParams::default();
        cp.observer.order = order;
        let mut two_part = Controller::new(cp.clone()).unwrap();
        let mut alone = Controller::new(cp).unwrap();
        let ext = ReferenceSample::default();
        let mut x = plant.initial_state();
        for k in 0..200 {
            let t = k as f64 * 1e-3;
            let sample = if k % 3 == 2 { Sample::Held } else { GS };
            let before = two_part.committed().copied();
            let pending = two_part.evaluate(t, &x, &ext, sample).unwrap();
            assert_eq!(two_part.committed().copied(), before, "evaluate changed it");
            assert_eq!(*pending.output(), two_part.output(t, &x, &ext, sample));
            assert_eq!(pending.t(), t);
            let a = two_part.accept(&pending).unwrap();
            let b = alone.commit(t, &x, &ext, sample).unwrap();
            assert_eq!(a, b, "{order:?}, step {k}");
            assert_eq!(
                two_part.committed(),
                alone.committed(),
                "{order:?}, step {k}"
            );
            // The same pending sample again: the commit made it stale.
            let err = two_part.accept(&pending).unwrap_err();
            assert!(
                matches!(err, ControlError::Stale { t: at } if at == t),
                "{err}"
            );
            assert_eq!(two_part.committed(), alone.committed());
            step(&plant, t, &mut x, &a.tau);
        }
        let pending = two_part.evaluate(0.3, &x, &ext, GS).unwrap();
        two_part.reset();
        assert!(matches!(
            two_part.accept(&pending),
            Err(ControlError::Stale { .. })
        ));
        assert_eq!(two_part.committed(), None);
        // evaluate refuses what commit refuses.
        let mut bad = x;
        bad[3] = f64::NAN;
        assert_eq!(
            two_part.evaluate(0.3, &bad, &ext, GS).unwrap_err(),
            ControlError::NotFinite
        );
    }
}

#[test]
fn output_is_pure_and_commit_advances_once() {
    let plant = Plant::new(PlantParams::default()).unwrap();
    let mut cp = ControllerParams::default();
    cp.observer.order = ObserverOrder::Second;
    let mut ctrl = Controller::new(cp).unwrap();
    let ext = ReferenceSample::default();
    let mut x = plant.initial_state();
    let mut t = 0.0;
    for k in 0..50 {
        let a = ctrl.output(t, &x, &ext, GS);
        let b = ctrl.output(t, &x, &ext, GS);
        assert_eq!(a, b, "output() changed the controller at step {k}");
        // A perturbed input, as after another fmi2SetReal, then the real one again.
        let mut xp = x;
        xp[8] += 0.3;
        let _ = ctrl.output(t, &xp, &ext, GS);
        let c = ctrl.commit(t, &x, &ext, GS).unwrap();
        assert_eq!(a, c, "commit() returned another output than output()");
        // After the commit, recomputing at the committed time gives the same output.
        assert_eq!(ctrl.output(t, &x, &ext, GS), c);
        step(&plant, t, &mut x, &c.tau);
        t = (k + 1) as f64 * 1e-3;
    }
}

#[test]
fn commit_refuses_time_reversal_and_non_finite_inputs() {
    let mut ctrl = Controller::new(ControllerParams::default()).unwrap();
    let ext = ReferenceSample::default();
    let x = default_state();
    ctrl.commit(0.1, &x, &ext, GS).unwrap();
    let before = ctrl.committed().copied();
    assert!(ctrl.commit(0.05, &x, &ext, GS).is_err());
    let mut bad = x;
    bad[4] = f64::NAN;
    assert!(ctrl.commit(0.2, &bad, &ext, GS).is_err());
    assert!(ctrl.commit(f64::INFINITY, &x, &ext, GS).is_err());
    assert_eq!(
        ctrl.committed().copied(),
        before,
        "a refused sample changed the state"
    );
}

#[test]
fn clone_continues_identically() {
    fn assert_serde<T: Serialize + DeserializeOwned + Clone>() {}
    assert_serde::<Controller>();
    assert_serde::<ControllerParams>();

    let plant = Plant::new(PlantParams::default()).unwrap();
    let cp = ControllerParams {
        alpha_dot: uaav::control::AlphaDotMode::CommandFilter,
        ..Default::default()
    };
    let mut a = Controller::new(cp).unwrap();
    let ext = ReferenceSample::default();
    let mut x = plant.initial_state();
    for k in 0..30 {
        let t = k as f64 * 1e-3;
        let o = a.commit(t, &x, &ext, GS).unwrap();
        step(&plant, t, &mut x, &o.tau);
    }
    let mut b = a.clone();
    let mut xb = x;
    for k in 30..60 {
        let t = k as f64 * 1e-3;
        let oa = a.commit(t, &x, &ext, GS).unwrap();
        let ob = b.commit(t, &xb, &ext, GS).unwrap();
        assert_eq!(oa, ob);
        step(&plant, t, &mut x, &oa.tau);
        step(&plant, t, &mut xb, &ob.tau);
    }
}

#[test]
fn validation_names_the_field() {
    type Mutation = Box<dyn Fn(&mut ControllerParams)>;
    let cases: Vec<(&str, Mutation)> = vec![
        ("gains.k1", Box::new(|p| p.gains.k1 = -1.0)),
        ("gains.k2", Box::new(|p| p.gains.k2 = 0.4)),
        ("gains.k2", Box::new(|p| p.gains.k2 = f64::NAN)),
        ("observer.c", Box::new(|p| p.observer.c = 0.0)),
        ("filter.omega", Box::new(|p| p.filter.omega = f64::INFINITY)),
        ("filter.zeta", Box::new(|p| p.filter.zeta = -0.5)),
        ("roll_yaw.kp_phi", Box::new(|p| p.roll_yaw.kp_phi = -1.0)),
        (
            "roll_yaw.kd_psi",
            Box::new(|p| p.roll_yaw.kd_psi = f64::NAN),
        ),
        (
            "limits.max[4]",
            Box::new(|p| {
                p.limits.enabled = true;
                p.limits.max[4] = 0.0
            }),
        ),
        (
            "reference.theta_d",
            Box::new(|p| p.reference.theta_d = f64::NAN),
        ),
        (
            "nominal.vehicle.mass",
            Box::new(|p| p.nominal.vehicle.mass = -3.0),
        ),
    ];
    for (field, f) in cases {
        let mut p = ControllerParams::default();
        f(&mut p);
        let e = p.validate().expect_err(field);
        assert_eq!(e.field, field, "{e}");
        assert!(Controller::new(p).is_err());
    }
    assert!(ControllerParams::default().validate().is_ok());
    assert_eq!(ObserverOrder::from_code(3), None);
    assert_eq!(ObserverOrder::from_code(2), Some(ObserverOrder::Second));
}

#[test]
fn external_reference_equal_to_eq31_gives_the_same_control() {
    let plant = Plant::new(PlantParams::default()).unwrap();
    let mut cp = ControllerParams::default();
    let mut builtin = Controller::new(cp.clone()).unwrap();
    cp.reference.mode = ReferenceMode::External;
    let mut external = Controller::new(cp).unwrap();
    let mut x = plant.initial_state();
    for k in 0..40 {
        let t = k as f64 * 1e-3;
        let ext = Reference::eq31(t, 0.698);
        let a = builtin
            .commit(t, &x, &ReferenceSample::default(), GS)
            .unwrap();
        let b = external.commit(t, &x, &ext, GS).unwrap();
        assert_eq!(a, b);
        step(&plant, t, &mut x, &a.tau);
    }
}

#[test]
fn output_limits_clamp_every_channel() {
    let mut cp = ControllerParams::default();
    cp.limits.enabled = true;
    cp.limits.max = Vector6::new(50.0, 50.0, 50.0, 1.0, 20.0, 1.0);
    let ctrl = Controller::new(cp.clone()).unwrap();
    let mut x = default_state();
    x[3] = 0.3; // roll, so that K is large
    x[5] = -0.3;
    let o = ctrl.output(0.0, &x, &ReferenceSample::default(), GS);
    for i in 0..6 {
        assert!(
            o.tau[i].abs() <= cp.limits.max[i] + 1e-12,
            "channel {i}: {}",
            o.tau[i]
        );
    }
    // At t = 0 the unlimited law asks for hundreds of newtons in heave.
    assert_eq!(o.tau[2].abs(), 50.0);
}
