//! UaavPlant through its own C ABI (the `fmi2*` functions this crate
//! exports), driven with fmi2-export's driver: the FMI behaviour of docs/design.md §5.

use fmi2_export::fmi2::{fmi2Status_fmi2Error as ERROR, fmi2Status_fmi2OK as OK};
use fmi2_export_testing::driver::{FmuState, Slave};
use fmi2_export_testing::Fmu;
use uaav::interface::{APPLIED_TAU, STATE, TAU};
use uaav_plant::{UaavPlant, FMI2_FUNCTIONS};

const H: f64 = 1e-3;
const FMU: Fmu<UaavPlant> = Fmu::new(&FMI2_FUNCTIONS);

fn state_vrs() -> Vec<u32> {
    STATE.iter().map(|n| FMU.vr(n)).collect()
}

fn read_state(s: &mut Slave<'_>) -> Vec<f64> {
    let vrs = state_vrs();
    let mut out = vec![0.0; vrs.len()];
    assert_eq!(s.get_real(&vrs, &mut out), OK);
    out
}

/// Steps `n` times from `t0` with a thrust that varies per step, returning
/// the bit patterns of the state after each step.
fn run(s: &mut Slave<'_>, t0: f64, n: usize) -> Vec<Vec<u64>> {
    let tau = [FMU.vr("tau.X"), FMU.vr("tau.M")];
    (0..n)
        .map(|k| {
            let t = t0 + k as f64 * H;
            assert_eq!(s.set_real(&tau, &[300.0 + 50.0 * (7.0 * t).sin(), 2.0]), OK);
            assert_eq!(s.do_step(t, H), OK, "step at {t}");
            read_state(s).iter().map(|v| v.to_bits()).collect()
        })
        .collect()
}

fmi2_export_testing::fmu_tests! {
    model: UaavPlant,
    functions: FMI2_FUNCTIONS,
    library: "uaav_plant",
    step: H,
    min_checks: 100,
    model_description: "../../modelDescription/UaavPlant.xml",
    regenerate: "cargo run --release -p fmu-build",
}

#[path = "../../shared/metadata_tests.rs"]
mod metadata_tests;

#[test]
fn model_description_names_version_copyright_and_licence() {
    metadata_tests::check_model_description_metadata(
        &uaav_plant::model_description_xml(),
        &uaav_plant::LICENSE_FILES,
    );
}

#[test]
fn documentation_lists_the_closed_loop_connections() {
    let connections = uaav_plant::closed_loop_connections();
    fmi2_export::check_connections::<UaavPlant>(&connections).expect("connections");
    metadata_tests::check_documented_connections(
        &uaav_plant::documentation_html(),
        uaav_plant::MODEL_IDENTIFIER,
        &connections,
        TAU.len(),
    );
}

#[test]
fn saving_and_restoring_the_state_reproduces_a_run_bit_for_bit() {
    let mut s = FMU.started("restore");
    run(&mut s, 0.0, 200);
    let mut saved = FmuState::null();
    assert_eq!(s.get_fmu_state(&mut saved), OK);
    let first = run(&mut s, 0.2, 300);
    assert_eq!(s.set_fmu_state(&saved), OK);
    let second = run(&mut s, 0.2, 300);
    assert_eq!(first, second);
    assert_eq!(s.free_fmu_state(&mut saved), OK);
}

#[test]
fn a_serialized_state_continues_identically_in_a_fresh_instance() {
    let mut a = FMU.started("a");
    run(&mut a, 0.0, 500);
    let mut st = FmuState::null();
    assert_eq!(a.get_fmu_state(&mut st), OK);
    let (status, blob) = a.serialize_fmu_state(&st);
    assert_eq!(status, OK);
    assert_eq!(a.free_fmu_state(&mut st), OK);
    let expected = run(&mut a, 0.5, 500);

    let mut b = FMU.instance("b");
    assert_eq!(b.initialize(0.0, None), OK);
    let mut restored = FmuState::null();
    assert_eq!(b.de_serialize_fmu_state(&blob, &mut restored), OK);
    assert_eq!(b.set_fmu_state(&restored), OK);
    assert_eq!(b.free_fmu_state(&mut restored), OK);
    assert_eq!(run(&mut b, 0.5, 500), expected);
}

#[test]
fn corrupted_truncated_and_empty_blobs_are_refused() {
    let mut a = FMU.started("blob");
    run(&mut a, 0.0, 10);
    let mut st = FmuState::null();
    assert_eq!(a.get_fmu_state(&mut st), OK);
    let (_, blob) = a.serialize_fmu_state(&st);
    a.free_fmu_state(&mut st);
    let mut flipped = blob.clone();
    let mid = flipped.len() / 2;
    flipped[mid] ^= 0x40;
    for (what, bad) in [
        ("flipped byte", flipped),
        ("truncated", blob[..blob.len() - 9].to_vec()),
        ("empty", Vec::new()),
    ] {
        let mut fresh = FMU.started("victim");
        let mut out = FmuState::null();
        assert_eq!(
            fresh.de_serialize_fmu_state(&bad, &mut out),
            ERROR,
            "{what}"
        );
        assert!(
            !fresh.take_messages().is_empty(),
            "{what}: no logged reason"
        );
    }
}

#[test]
fn two_instances_in_one_process_are_independent() {
    let mut a = FMU.started("a");
    let mut b = FMU.started("b");
    let reference = run(&mut FMU.started("ref"), 0.0, 300);
    // Interleave: b gets another thrust in between, a must not notice.
    let mut got = Vec::new();
    let tau = [FMU.vr("tau.X"), FMU.vr("tau.M")];
    for k in 0..300 {
        let t = k as f64 * H;
        assert_eq!(b.set_real(&tau, &[-100.0, 0.0]), OK);
        assert_eq!(b.do_step(t, H), OK);
        got.extend(run_one(&mut a, t));
    }
    assert_eq!(got, reference);
    assert_ne!(read_state(&mut a), read_state(&mut b));
}

fn run_one(s: &mut Slave<'_>, t: f64) -> Vec<Vec<u64>> {
    let tau = [FMU.vr("tau.X"), FMU.vr("tau.M")];
    assert_eq!(s.set_real(&tau, &[300.0 + 50.0 * (7.0 * t).sin(), 2.0]), OK);
    assert_eq!(s.do_step(t, H), OK);
    vec![read_state(s).iter().map(|v| v.to_bits()).collect()]
}

#[test]
fn instances_on_parallel_threads_match_serial_runs() {
    let serial = run(&mut FMU.started("serial"), 0.0, 400);
    let handles: Vec<_> = (0..4)
        .map(|i| std::thread::spawn(move || run(&mut FMU.started(&format!("thread{i}")), 0.0, 400)))
        .collect();
    for h in handles {
        assert_eq!(h.join().expect("thread"), serial);
    }
}

#[test]
fn invalid_parameters_are_refused_with_the_variable_named() {
    for (name, value) in [
        ("vehicle.mass", -1.0),
        ("vehicle.radius", 0.0),
        ("vehicle.Iy", f64::NAN),
    ] {
        let mut s = FMU.instance("bad");
        let set = s.set_real(&[FMU.vr(name)], &[value]);
        let refused_at_set = set == ERROR;
        if !refused_at_set {
            // Passed the declared range (e.g. radius 0 is >= min 0): the
            // model's validation must refuse it at initialization.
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
}

#[test]
fn do_step_refuses_a_wrong_communication_point_and_bad_step_sizes() {
    let mut s = FMU.started("time");
    assert_eq!(s.do_step(0.0, H), OK);
    assert_eq!(s.do_step(0.5, H), ERROR);
    let mut s = FMU.started("time");
    assert_eq!(s.do_step(0.0, 0.0), ERROR);
    let mut s = FMU.started("time");
    assert_eq!(s.do_step(0.0, f64::NAN), ERROR);
    let mut s = FMU.instance("stop");
    assert_eq!(s.initialize(0.0, Some(0.01)), OK);
    assert_eq!(s.do_step(0.0, 0.005), OK);
    assert_eq!(
        s.do_step(0.005, 0.01),
        ERROR,
        "step past the stop time accepted"
    );
}

#[test]
fn outputs_are_the_initial_state_in_initialization_mode() {
    let mut s = FMU.instance("init");
    assert_eq!(s.set_real(&[FMU.vr("initial.eta.z")], &[3.5]), OK);
    assert_eq!(s.setup_experiment(0.0, None), OK);
    assert_eq!(s.enter_initialization_mode(), OK);
    assert_eq!(s.real(FMU.vr("eta.z")), 3.5);
    assert_eq!(s.real(FMU.vr("height")), -3.5);
    assert_eq!(s.integer(FMU.vr("phase")), 1);
    assert_eq!(s.exit_initialization_mode(), OK);
    assert_eq!(s.real(FMU.vr("eta.theta")), 0.698);
}

#[test]
fn a_step_of_10_ms_ends_where_ten_steps_of_1_ms_end() {
    let mut a = FMU.started("fine");
    let mut b = FMU.started("coarse");
    let tau = [FMU.vr("tau.X")];
    assert_eq!(a.set_real(&tau, &[400.0]), OK);
    assert_eq!(b.set_real(&tau, &[400.0]), OK);
    for k in 0..1000 {
        assert_eq!(a.do_step(k as f64 * H, H), OK);
    }
    for k in 0..100 {
        assert_eq!(b.do_step(k as f64 * 10.0 * H, 10.0 * H), OK);
    }
    let (xa, xb) = (read_state(&mut a), read_state(&mut b));
    for (i, (p, q)) in xa.iter().zip(&xb).enumerate() {
        assert!(
            (p - q).abs() < 1e-5 * (1.0 + p.abs()),
            "{}: {p} vs {q}",
            STATE[i]
        );
    }
}

/// `appliedTau.*` is the τ held over the step that ended at the current
/// communication point: zero (its start value) before the first step, not
/// the input set for the next step, and exactly the input of the step just
/// taken afterwards.
#[test]
fn applied_tau_is_the_tau_held_over_the_last_step() {
    let tau_vrs: Vec<u32> = TAU.iter().map(|n| FMU.vr(n)).collect();
    let applied_vrs: Vec<u32> = APPLIED_TAU.iter().map(|n| FMU.vr(n)).collect();
    let read = |s: &mut Slave<'_>| {
        let mut out = [0.0; 6];
        assert_eq!(s.get_real(&applied_vrs, &mut out), OK);
        out
    };
    let mut s = FMU.started("applied");
    assert_eq!(read(&mut s), [0.0; 6]);
    let mut t = 0.0;
    let mut held = [0.0; 6];
    for k in 0..5 {
        let tau = [100.0 + k as f64, -2.0, 30.0, 0.5, -10.0 * k as f64, 0.25];
        assert_eq!(s.set_real(&tau_vrs, &tau), OK);
        // Setting the input for the next step does not change the report
        // of the last one.
        assert_eq!(read(&mut s), held, "before step {k}");
        assert_eq!(s.do_step(t, H), OK);
        assert_eq!(read(&mut s), tau, "after step {k}");
        held = tau;
        t += H;
    }
}

/// A tunable parameter changed at a communication point re-evaluates the
/// outputs there: `disturbance.X` follows `synthetic.scale` at once.
#[test]
fn a_tunable_parameter_change_updates_the_disturbance_output_at_once() {
    let mut s = FMU.started("retune");
    assert_eq!(s.do_step(0.0, 0.1), OK);
    let d = s.real(FMU.vr("disturbance.X"));
    // eq 30 at t = 0.1: X = 5 sin(0.2π) + 2.5 cos(0.1π).
    let pi = std::f64::consts::PI;
    let expected = 5.0 * (0.2 * pi).sin() + 2.5 * (0.1 * pi).cos();
    assert!((d - expected).abs() < 1e-12, "{d} vs {expected}");
    assert_eq!(s.set_real(&[FMU.vr("synthetic.scale")], &[2.0]), OK);
    let doubled = s.real(FMU.vr("disturbance.X"));
    assert!((doubled - 2.0 * expected).abs() < 1e-12, "{doubled}");
    assert_eq!(s.set_boolean(&[FMU.vr("synthetic.enabled")], &[0]), OK);
    assert_eq!(s.real(FMU.vr("disturbance.X")), 0.0);
}
