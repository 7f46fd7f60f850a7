//! UaavController through its own C ABI: the FMI contract of SPEC 4 and 5
//! (direct feedthrough, sampling, state, validation).

use fmi2_export::driver::{FmuState, Slave};
use fmi2_export::fmi2::{fmi2Status_fmi2Error as ERROR, fmi2Status_fmi2OK as OK};
use uaav::control::{Controller, ControllerParams, ReferenceSample};
use uaav::interface::{STATE, TAU};
use uaav::physics::plant::{Plant, State};
use uaav::physics::PlantParams;
use uaav_controller::{UaavController, FMI2_FUNCTIONS};

const H: f64 = 1e-3;

fn vr(name: &str) -> u32 {
    fmi2_export::value_reference::<UaavController>(name)
        .unwrap_or_else(|| panic!("no variable {name}"))
}

fn vrs(names: &[&str]) -> Vec<u32> {
    names.iter().map(|n| vr(n)).collect()
}

fn guid() -> String {
    fmi2_export::guid::<UaavController>()
}

fn started(name: &str) -> Slave<'static> {
    let mut s = Slave::new(&FMI2_FUNCTIONS, name, &guid(), false).expect("instantiate");
    assert_eq!(s.initialize(0.0, None), OK);
    s
}

fn tau(s: &mut Slave<'_>) -> [f64; 6] {
    let mut out = [0.0; 6];
    assert_eq!(s.get_real(&vrs(&TAU), &mut out), OK);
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

#[test]
fn declaration_is_consistent() {
    fmi2_export::check_declaration::<UaavController>().expect("declaration");
}

#[test]
fn kept_model_description_is_up_to_date() {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../modelDescription/UaavController.xml"
    );
    let kept = std::fs::read_to_string(path).expect("modelDescription/UaavController.xml exists");
    assert!(
        kept == uaav_controller::model_description_xml(),
        "modelDescription/UaavController.xml is stale: run `cargo run --release -p fmu-build`"
    );
}

#[test]
fn call_sequence_follows_the_fmi2_state_machine() {
    let passed = fmi2_export::conformance::check_call_sequence(&FMI2_FUNCTIONS, &guid(), H)
        .unwrap_or_else(|failures| panic!("{} failures:\n{}", failures.len(), failures.join("\n")));
    assert!(passed > 100, "only {passed} checks ran");
}

/// After the master sets the state inputs, tau.* is the library's control
/// for exactly those inputs (no delay), and fmi2DoStep holds it.
#[test]
fn tau_is_the_control_for_the_inputs_just_set() {
    let mut s = started("feedthrough");
    let mut lib = Controller::new(ControllerParams::default()).expect("controller");
    let ext = ReferenceSample::default();
    // The FMU's time after a step is the communication point plus h, so
    // the outputs between steps are evaluated at that accumulated time.
    let mut t = 0.0;
    for k in 0..50 {
        let x = measured(k);
        assert_eq!(s.set_real(&vrs(&STATE), x.as_slice()), OK);
        let expected = lib.output(t, &x, &ext).tau;
        assert_eq!(tau(&mut s).as_slice(), expected.as_slice(), "t = {t}");
        // Committing gives the same τ, and the outputs stay until new inputs.
        assert_eq!(s.do_step(t, H), OK);
        let committed = lib.commit(t, &x, &ext).expect("commit").tau;
        assert_eq!(committed, expected);
        assert_eq!(
            tau(&mut s).as_slice(),
            committed.as_slice(),
            "stale inputs at t = {}",
            t + H
        );
        t += H;
    }
}

#[test]
fn state_save_restore_and_serialization_reproduce_the_outputs() {
    let mut a = started("a");
    let drive = |s: &mut Slave<'_>, from: usize, n: usize| -> Vec<[f64; 6]> {
        (from..from + n)
            .map(|k| {
                let t = k as f64 * H;
                assert_eq!(s.set_real(&vrs(&STATE), measured(k).as_slice()), OK);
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

    let mut b = started("b");
    let mut restored = FmuState::null();
    assert_eq!(b.de_serialize_fmu_state(&blob, &mut restored), OK);
    assert_eq!(b.set_fmu_state(&restored), OK);
    assert_eq!(b.free_fmu_state(&mut restored), OK);
    assert_eq!(drive(&mut b, 100, 100), first);

    let mut bad = blob.clone();
    bad[blob.len() / 3] ^= 1;
    let mut out = FmuState::null();
    assert_eq!(started("c").de_serialize_fmu_state(&bad, &mut out), ERROR);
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
        let mut s = Slave::new(&FMI2_FUNCTIONS, "bad", &guid(), false).expect("instantiate");
        if s.set_real(&[vr(name)], &[value]) != ERROR {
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
    let mut s = Slave::new(&FMI2_FUNCTIONS, "bad", &guid(), false).expect("instantiate");
    assert_eq!(s.set_integer(&[vr("observer.order")], &[3]), ERROR);
    assert!(s
        .take_messages()
        .iter()
        .any(|m| m.message.contains("observer.order")));
}

#[test]
fn observer_order_and_external_reference_are_selected_by_parameters() {
    let mut s = Slave::new(&FMI2_FUNCTIONS, "ext", &guid(), false).expect("instantiate");
    assert_eq!(
        s.set_integer(&[vr("reference.mode"), vr("observer.order")], &[1, 2]),
        OK
    );
    assert_eq!(s.initialize(0.0, None), OK);
    let refs = vrs(&[
        "referenceInput.x",
        "referenceInput.z",
        "referenceInput.theta",
    ]);
    assert_eq!(s.set_real(&refs, &[1.5, 3.0, 0.3]), OK);
    assert_eq!(s.set_real(&vrs(&STATE), measured(0).as_slice()), OK);
    assert_eq!(s.real(vr("reference.x")), 1.5);
    assert_eq!(s.real(vr("reference.z")), 3.0);
    assert_eq!(s.real(vr("reference.theta")), 0.3);
    let e = s.real(vr("error.x"));
    assert_eq!(e, measured(0)[0] - 1.5);
}
