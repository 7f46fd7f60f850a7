//! UaavController through its own C ABI: the FMI contract of docs/design.md §4 and §5
//! (direct feedthrough, sampling, state, validation).

use fmi2_export::fmi2::{fmi2Status_fmi2Error as ERROR, fmi2Status_fmi2OK as OK};
use fmi2_export_testing::driver::{FmuState, Slave};
use fmi2_export_testing::Fmu;
use nalgebra::Vector6;
use uaav::control::{Controller, ControllerParams, Reference, ReferenceSample, Sample};
use uaav::interface::{APPLIED_TAU, STATE, TAU};
use uaav::physics::plant::{Plant, State};
use uaav::physics::PlantParams;
use uaav_controller::{UaavController, FMI2_FUNCTIONS};

const H: f64 = 1e-3;
const FMU: Fmu<UaavController> = Fmu::new(&FMI2_FUNCTIONS);

fn tau(s: &mut Slave<'_>) -> [f64; 6] {
    let mut out = [0.0; 6];
    assert_eq!(s.get_real(&FMU.vrs(&TAU), &mut out), OK);
    out
}

/// The default plant's initial state, slightly perturbed per `k`.
fn measured(k: usize) -> State {
    let plant = Plant::new(PlantParams::default()).expect("plant");
    let mut x = plant.initial_state();
    x[0] += 1e-3 * k as f64;
    x[8] += 2e-3 * (k as f64).sin();
    x
}

fmi2_export_testing::fmu_tests! {
    model: UaavController,
    functions: FMI2_FUNCTIONS,
    library: "uaav_controller",
    step: H,
    min_checks: 100,
    model_description: "../../modelDescription/UaavController.xml",
    regenerate: "cargo run --release -p fmu-build",
}

#[path = "../../shared/metadata_tests.rs"]
mod metadata_tests;

#[test]
fn model_description_names_version_copyright_and_licence() {
    metadata_tests::check_model_description_metadata(
        &uaav_controller::model_description_xml(),
        &uaav_controller::LICENSE_FILES,
    );
}

#[test]
fn documentation_lists_the_closed_loop_connections() {
    let connections = uaav_controller::closed_loop_connections();
    fmi2_export::check_connections::<UaavController>(&connections).expect("connections");
    metadata_tests::check_documented_connections(
        &uaav_controller::documentation_html(),
        uaav_controller::MODEL_IDENTIFIER,
        &connections,
        STATE.len() + APPLIED_TAU.len(),
    );
}

/// After the master sets the state and applied-τ inputs, tau.* is the
/// library's control for exactly those inputs (no delay); fmi2DoStep
/// commits that sample, and the outputs read next, before any input is
/// set, are the library's outputs at t + h for the inputs held.
#[test]
fn tau_is_the_control_for_the_inputs_just_set_and_moves_on_after_a_step() {
    let mut s = FMU.started("feedthrough");
    let mut lib = Controller::new(ControllerParams::default()).expect("controller");
    let ext = ReferenceSample::default();
    // The FMU's time after a step is the communication point plus h, so
    // the outputs between steps are evaluated at that accumulated time.
    let mut t = 0.0;
    let mut applied = Vector6::zeros();
    for k in 0..50 {
        let x = measured(k);
        assert_eq!(s.set_real(&FMU.vrs(&STATE), x.as_slice()), OK);
        assert_eq!(s.set_real(&FMU.vrs(&APPLIED_TAU), applied.as_slice()), OK);
        let sample = Sample::Measured {
            applied: Some(applied),
        };
        let expected = lib.output(t, &x, &ext, sample).tau;
        assert_eq!(tau(&mut s).as_slice(), expected.as_slice(), "t = {t}");
        assert_eq!(s.do_step(t, H), OK);
        let committed = lib.commit(t, &x, &ext, sample).expect("commit").tau;
        assert_eq!(committed, expected);
        let held = lib.output(t + H, &x, &ext, Sample::Held).tau;
        assert_eq!(
            tau(&mut s).as_slice(),
            held.as_slice(),
            "held inputs at t = {}",
            t + H
        );
        // The plant of this test holds 90% of the control (a saturating actuator).
        applied = committed * 0.9;
        t += H;
    }
}

/// fmi2DoStep commits the inputs held at the step, whatever came between
/// the sets and the step: no get (a Jacobi master), a get then an input
/// set after it, a get of the last inputs (Gauss–Seidel), a state set
/// twice around a get. After each step the held outputs, τ and d̂, are
/// the library's for the sample committed with the last inputs set.
#[test]
fn a_step_commits_the_inputs_last_set_whatever_was_read_between() {
    let mut s = FMU.started("commit");
    let mut lib = Controller::new(ControllerParams::default()).expect("controller");
    let ext = ReferenceSample::default();
    let estimate: Vec<u32> = ["X", "Y", "Z", "M"]
        .iter()
        .map(|c| FMU.vr(&format!("disturbanceEstimate.{c}")))
        .collect();
    let mut t = 0.0;
    let mut applied = Vector6::zeros();
    for k in 0..40 {
        let x = measured(k);
        let set = |s: &mut Slave<'_>, x: &State, applied: &Vector6<f64>| {
            assert_eq!(s.set_real(&FMU.vrs(&STATE), x.as_slice()), OK);
            assert_eq!(s.set_real(&FMU.vrs(&APPLIED_TAU), applied.as_slice()), OK);
        };
        let (x, applied_now) = match k % 4 {
            0 => {
                set(&mut s, &x, &applied);
                (x, applied)
            }
            1 => {
                set(&mut s, &x, &applied);
                let _ = tau(&mut s);
                let later = applied * 0.5;
                assert_eq!(s.set_real(&FMU.vrs(&APPLIED_TAU), later.as_slice()), OK);
                (x, later)
            }
            2 => {
                set(&mut s, &x, &applied);
                let _ = tau(&mut s);
                (x, applied)
            }
            _ => {
                let _ = tau(&mut s);
                set(&mut s, &measured(k + 100), &applied);
                let _ = tau(&mut s);
                assert_eq!(s.set_real(&FMU.vrs(&STATE), x.as_slice()), OK);
                (x, applied)
            }
        };
        assert_eq!(s.do_step(t, H), OK, "step {k}");
        let sample = Sample::Measured {
            applied: Some(applied_now),
        };
        let committed = lib.commit(t, &x, &ext, sample).expect("commit");
        let held = lib.output(t + H, &x, &ext, Sample::Held);
        assert_eq!(tau(&mut s).as_slice(), held.tau.as_slice(), "step {k}");
        let mut d = [0.0; 4];
        assert_eq!(s.get_real(&estimate, &mut d), OK);
        assert_eq!(
            d.as_slice(),
            held.disturbance_estimate.as_slice(),
            "step {k}"
        );
        applied = committed.tau * 0.9;
        t += H;
    }
}

/// FMI 2.0 CS time semantics: one fmi2DoStep(0, 0.05) and no input set in
/// between, and the controller's reference is eq 31 at t = 0.05 (and the
/// error is the held state against it).
#[test]
fn outputs_after_one_step_belong_to_its_end() {
    let mut s = FMU.started("semantics");
    let x = measured(0);
    assert_eq!(s.set_real(&FMU.vrs(&STATE), x.as_slice()), OK);
    let z0 = s.real(FMU.vr("reference.z"));
    assert_eq!(s.do_step(0.0, 0.05), OK);
    let expected = Reference::eq31(0.05, ControllerParams::default().reference.theta_d).x1d;
    let z = s.real(FMU.vr("reference.z"));
    assert_eq!(z, expected[2], "reference.z after the step");
    assert_ne!(z, z0);
    assert_eq!(s.real(FMU.vr("reference.x")), expected[0]);
    assert_eq!(s.real(FMU.vr("reference.theta")), expected[3]);
    let mut lib = Controller::new(ControllerParams::default()).expect("controller");
    let ext = ReferenceSample::default();
    lib.commit(0.0, &x, &ext, Sample::GAUSS_SEIDEL)
        .expect("commit");
    let held = lib.output(0.05, &x, &ext, Sample::Held);
    assert_eq!(s.real(FMU.vr("error.z")), held.error[2]);
    assert_eq!(tau(&mut s).as_slice(), held.tau.as_slice());
}

/// Without `appliedTau.*` the observer takes the controller's own τ (the
/// Gauss–Seidel assumption) and says so once under `logExchange`; setting
/// only some channels falls back for the others; setting all of them to
/// the controller's own τ is the Gauss–Seidel result exactly.
#[test]
fn applied_tau_fallback_is_gauss_seidel_and_logged_once() {
    let run = |applied: Option<(&[&str], f64)>| {
        let mut s =
            Slave::new(&FMI2_FUNCTIONS, "fallback", &FMU.guid(), true).expect("instantiate");
        assert_eq!(s.initialize(0.0, None), OK);
        let mut out = Vec::new();
        let mut last = [0.0; 6];
        for k in 0..20 {
            let t = k as f64 * H;
            assert_eq!(s.set_real(&FMU.vrs(&STATE), measured(k).as_slice()), OK);
            if let Some((names, factor)) = applied {
                let idx: Vec<usize> = names
                    .iter()
                    .map(|n| APPLIED_TAU.iter().position(|a| a == n).unwrap())
                    .collect();
                let v: Vec<f64> = idx.iter().map(|&i| factor * last[i]).collect();
                assert_eq!(s.set_real(&FMU.vrs(names), &v), OK);
            }
            last = tau(&mut s);
            out.push(last);
            assert_eq!(s.do_step(t, H), OK);
        }
        (out, s.take_messages_in("logExchange"))
    };
    let (gs, logged) = run(None);
    assert_eq!(logged.len(), 1, "{logged:?}");
    assert!(logged[0].contains("Gauss-Seidel") && logged[0].contains("appliedTau.X"));
    let (own, logged) = run(Some((&APPLIED_TAU, 1.0)));
    assert!(logged.is_empty(), "{logged:?}");
    assert_eq!(
        own, gs,
        "appliedTau = own tau must be the Gauss-Seidel loop"
    );
    let (scaled, _) = run(Some((&APPLIED_TAU, 0.5)));
    assert_ne!(scaled, gs, "appliedTau is not used");
    let (partial, logged) = run(Some((
        &["appliedTau.X", "appliedTau.Y", "appliedTau.Z"],
        1.0,
    )));
    assert_eq!(partial, gs);
    assert_eq!(logged.len(), 1, "{logged:?}");
    assert!(logged[0].contains("appliedTau.M") && !logged[0].contains("appliedTau.X"));
}

#[test]
fn state_save_restore_and_serialization_reproduce_the_outputs() {
    let mut a = FMU.started("a");
    let drive = |s: &mut Slave<'_>, from: usize, n: usize| -> Vec<[f64; 6]> {
        (from..from + n)
            .map(|k| {
                let t = k as f64 * H;
                assert_eq!(s.set_real(&FMU.vrs(&STATE), measured(k).as_slice()), OK);
                let applied = [1.0 + k as f64, 0.0, -20.0, 0.0, 3.0, 0.0];
                assert_eq!(s.set_real(&FMU.vrs(&APPLIED_TAU), &applied), OK);
                let out = tau(s);
                assert_eq!(s.do_step(t, H), OK);
                out
            })
            .collect()
    };
    drive(&mut a, 0, 100);
    let mut st = FmuState::null();
    assert_eq!(a.get_fmu_state(&mut st), OK);
    let (status, blob) = a.serialize_fmu_state(&st);
    assert_eq!(status, OK);
    let first = drive(&mut a, 100, 100);
    assert_eq!(a.set_fmu_state(&st), OK);
    assert_eq!(drive(&mut a, 100, 100), first);
    assert_eq!(a.free_fmu_state(&mut st), OK);

    let mut b = FMU.started("b");
    let mut restored = FmuState::null();
    assert_eq!(b.de_serialize_fmu_state(&blob, &mut restored), OK);
    assert_eq!(b.set_fmu_state(&restored), OK);
    assert_eq!(b.free_fmu_state(&mut restored), OK);
    assert_eq!(drive(&mut b, 100, 100), first);

    let mut bad = blob.clone();
    bad[blob.len() / 3] ^= 1;
    let mut out = FmuState::null();
    assert_eq!(
        FMU.started("c").de_serialize_fmu_state(&bad, &mut out),
        ERROR
    );
}

#[test]
fn invalid_parameters_are_refused_with_the_variable_named() {
    for (name, value) in [
        ("observer.c", 0.0),
        ("controller.k2", 0.2),
        ("nominal.vehicle.mass", f64::NAN),
        ("nominal.vehicle.radius", 0.0),
        ("filter.zeta", -1.0),
    ] {
        let mut s = FMU.instance("bad");
        if s.set_real(&[FMU.vr(name)], &[value]) != ERROR {
            assert_eq!(s.setup_experiment(0.0, None), OK);
            assert_eq!(s.enter_initialization_mode(), OK);
            assert_eq!(
                s.exit_initialization_mode(),
                ERROR,
                "{name} = {value} accepted"
            );
        }
        let log = s.take_messages();
        assert!(
            log.iter().any(|m| m.message.contains(name)),
            "{name}: no message names it: {log:?}"
        );
    }
    let mut s = FMU.instance("bad");
    assert_eq!(s.set_integer(&[FMU.vr("observer.order")], &[3]), ERROR);
    assert!(s
        .take_messages()
        .iter()
        .any(|m| m.message.contains("observer.order")));
}

#[test]
fn observer_order_and_external_reference_are_selected_by_parameters() {
    let mut s = FMU.instance("ext");
    assert_eq!(
        s.set_integer(
            &[FMU.vr("reference.mode"), FMU.vr("observer.order")],
            &[1, 2]
        ),
        OK
    );
    assert_eq!(s.initialize(0.0, None), OK);
    let refs = FMU.vrs(&[
        "referenceInput.x",
        "referenceInput.z",
        "referenceInput.theta",
    ]);
    assert_eq!(s.set_real(&refs, &[1.5, 3.0, 0.3]), OK);
    assert_eq!(s.set_real(&FMU.vrs(&STATE), measured(0).as_slice()), OK);
    assert_eq!(s.real(FMU.vr("reference.x")), 1.5);
    assert_eq!(s.real(FMU.vr("reference.z")), 3.0);
    assert_eq!(s.real(FMU.vr("reference.theta")), 0.3);
    let e = s.real(FMU.vr("error.x"));
    assert_eq!(e, measured(0)[0] - 1.5);
}

/// A stop time past the built-in reference's range makes
/// fmi2ExitInitializationMode return fmi2Warning, its message under
/// `logStatusWarning` (sent only while that category is on); the run goes
/// on. Within the range, or with the external reference, it is fmi2OK.
#[test]
fn a_stop_time_past_the_built_in_reference_is_a_warning() {
    let exit = |stop: f64, mode: i32, logging: bool| {
        let mut s = FMU.instance("range");
        if logging {
            assert_eq!(s.set_debug_logging(true, &["logStatusWarning"]), OK);
        }
        assert_eq!(s.set_integer(&[FMU.vr("reference.mode")], &[mode]), OK);
        assert_eq!(s.setup_experiment(0.0, Some(stop)), OK);
        assert_eq!(s.enter_initialization_mode(), OK);
        let status = s.exit_initialization_mode();
        assert_eq!(s.set_real(&FMU.vrs(&STATE), measured(0).as_slice()), OK);
        assert_eq!(s.do_step(0.0, H), OK, "the run goes on");
        (status, s.take_messages_in("logStatusWarning"))
    };
    let (status, warnings) = exit(3.0, 0, true);
    assert_eq!(status, fmi2_export::fmi2::fmi2Status_fmi2Warning);
    assert_eq!(warnings.len(), 1, "{warnings:?}");
    assert!(
        warnings[0].contains("fmi2ExitInitializationMode")
            && warnings[0].contains("t = 0 s to 2.5 s")
            && warnings[0].contains("reference.mode = 1"),
        "{warnings:?}"
    );
    let (status, warnings) = exit(3.0, 0, false);
    assert_eq!(status, fmi2_export::fmi2::fmi2Status_fmi2Warning);
    assert!(warnings.is_empty(), "logged while off: {warnings:?}");
    assert_eq!(exit(2.5, 0, true), (OK, vec![]));
    assert_eq!(exit(10.0, 1, true), (OK, vec![]));
}
