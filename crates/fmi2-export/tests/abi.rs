//! Drives the test model through its real C ABI (the functions written by
//! `export_fmi2!`), via the driver and the conformance checker.

mod common;

use common::{vr, Spring};
use fmi2_export::fmi2::*;
use fmi2_export::{guid, Fmi2Functions};
use fmi2_export_testing::blob::crc32;
use fmi2_export_testing::conformance;
use fmi2_export_testing::driver::{FmuState, LogRecord, Slave};

fmi2_export::export_fmi2!(Spring);

const OK: fmi2Status = fmi2Status_fmi2OK;
const ERR: fmi2Status = fmi2Status_fmi2Error;
const FATAL: fmi2Status = fmi2Status_fmi2Fatal;
const H: f64 = 1e-3;

fn f() -> &'static Fmi2Functions {
    &FMI2_FUNCTIONS
}

fn slave(logging: bool) -> Slave<'static> {
    Slave::new(f(), "spring", &guid::<Spring>(), logging).expect("instantiate")
}

fn running() -> Slave<'static> {
    let mut s = slave(false);
    assert_eq!(s.initialize(0.0, None), OK);
    s
}

fn errors(messages: &[LogRecord]) -> Vec<String> {
    messages
        .iter()
        .filter(|m| m.status >= ERR)
        .map(|m| m.message.clone())
        .collect()
}

fn last_error(s: &Slave<'_>) -> String {
    errors(&s.messages()).last().cloned().unwrap_or_default()
}

/// Steps `n` times from `t`, with a force that varies per step; returns the trace of x.
fn run(s: &mut Slave<'_>, t0: f64, n: usize) -> Vec<u64> {
    let mut trace = Vec::new();
    for k in 0..n {
        let t = t0 + k as f64 * H;
        assert_eq!(s.set_real(&[vr::FORCE], &[(t * 7.0).sin()]), OK);
        assert_eq!(s.do_step(t, H), OK);
        let mut out = [0.0; 3];
        assert_eq!(s.get_real(&[vr::X, vr::V, vr::A], &mut out), OK);
        trace.extend(out.iter().map(|x| x.to_bits()));
    }
    trace
}

#[test]
fn conformance_call_sequence() {
    match conformance::check_call_sequence::<Spring>(f(), H) {
        Ok(n) => assert!(n > 150, "only {n} checks"),
        Err(failures) => panic!("{} failures:\n{}", failures.len(), failures.join("\n")),
    }
}

#[test]
fn illegal_call_is_logged_and_errors_the_instance() {
    let mut s = slave(false);
    assert_eq!(s.do_step(0.0, H), ERR);
    assert_eq!(
        last_error(&s),
        "fmi2DoStep: illegal call sequence in state Instantiated"
    );
    // The instance is now in Error: only inspection, restore, reset, free.
    assert_eq!(s.setup_experiment(0.0, None), ERR);
    assert!(last_error(&s).contains("in state Error"));
    assert_eq!(s.reset(), OK);
    assert_eq!(s.initialize(0.0, None), OK);
}

#[test]
fn simulation_values_and_feedthrough() {
    let mut s = running();
    assert_eq!(s.real(vr::X), 1.0);
    // a = (F - c v - k x)/m with F = 0: direct feedthrough after a set.
    assert_eq!(s.real(vr::A), -4.0);
    assert_eq!(s.set_real(&[vr::FORCE], &[10.0]), OK);
    assert_eq!(s.real(vr::A), 6.0);
    assert_eq!(s.do_step(0.0, H), OK);
    assert_eq!(s.real(vr::TIME), H);
    assert_eq!(s.integer(vr::STEPS), 1);
    let (st, label) = s.get_string(&[vr::LABEL]);
    assert_eq!((st, label), (OK, vec!["spring".to_string()]));
    let mut b = [7];
    assert_eq!(s.get_boolean(&[vr::HOLD], &mut b), OK);
    assert_eq!(b, [0]);
    assert_eq!(
        s.get_real_status(fmi2StatusKind_fmi2LastSuccessfulTime),
        (OK, H)
    );
}

#[test]
fn time_is_communication_point_plus_step_exactly() {
    let mut s = running();
    let mut t = 0.0;
    for _ in 0..1000 {
        assert_eq!(s.do_step(t, 0.1), OK);
        t += 0.1; // the master accumulates; the FMU takes its point + h
        assert_eq!(s.real(vr::TIME), t);
    }
}

/// A model's experiment warning (`Model::experiment_warning`) makes
/// fmi2ExitInitializationMode fmi2Warning, its message sent under
/// `logStatusWarning` only while that category is on; the instance is
/// stepped as after fmi2OK.
#[test]
fn an_experiment_warning_is_fmi2warning_at_exit_initialization() {
    for logging in [true, false] {
        let mut s = slave(logging);
        assert_eq!(
            s.initialize(0.0, Some(2000.0)),
            fmi2_export::fmi2::fmi2Status_fmi2Warning
        );
        assert_eq!(s.do_step(0.0, H), OK);
        let warned = s.take_messages_in("logStatusWarning");
        if logging {
            assert_eq!(
                warned,
                ["fmi2ExitInitializationMode: stop time 2000 s is past the 1000 s this model is tested for"]
            );
        } else {
            assert!(warned.is_empty(), "{warned:?}");
        }
    }
    assert_eq!(slave(true).initialize(0.0, Some(1000.0)), OK);
}

#[test]
fn communication_point_step_size_and_stop_time_checks() {
    let mut s = slave(false);
    assert_eq!(s.initialize(0.0, Some(0.01)), OK);
    assert_eq!(s.do_step(0.0, H), OK);
    // Within the relative tolerance: accepted.
    assert_eq!(s.do_step(H + 1e-15, H), OK);
    let t = s.real(vr::TIME);
    for h in [0.0, -H, f64::NAN, f64::INFINITY] {
        let mut s = slave(false);
        assert_eq!(s.initialize(0.0, None), OK);
        assert_eq!(s.do_step(0.0, h), ERR, "h = {h}");
        assert!(
            last_error(&s).contains("communicationStepSize"),
            "{}",
            last_error(&s)
        );
    }
    let mut s2 = running();
    assert_eq!(s2.do_step(0.5, H), ERR);
    assert!(
        last_error(&s2).contains("currentCommunicationPoint 0.5"),
        "{}",
        last_error(&s2)
    );
    // Up to the stop time is fine, past it is refused.
    assert_eq!(s.do_step(t, 0.01 - t), OK);
    assert_eq!(s.do_step(0.01, H), ERR);
    assert!(
        last_error(&s).contains("stop time 0.01"),
        "{}",
        last_error(&s)
    );
}

#[test]
fn save_restore_reproduces_bit_for_bit() {
    let mut s = running();
    run(&mut s, 0.0, 50);
    let mut state = FmuState::null();
    assert_eq!(s.get_fmu_state(&mut state), OK);
    let first = run(&mut s, 50.0 * H, 100);
    assert_eq!(s.set_fmu_state(&state), OK);
    assert_eq!(s.real(vr::TIME), 50.0 * H);
    let second = run(&mut s, 50.0 * H, 100);
    assert_eq!(first, second);
    // The old communication point is where the restored state stands.
    assert_eq!(s.set_fmu_state(&state), OK);
    assert_eq!(s.do_step(150.0 * H, H), ERR);
    // Reuse of an existing state pointer (overwritten in place).
    let before = state.as_raw();
    assert_eq!(s.get_fmu_state(&mut state), OK);
    assert_eq!(state.as_raw(), before);
    // A state belongs to the instance that made it: another instance of the
    // same model refuses it (registry lookup, nothing behind it is read).
    let mut other = running();
    assert_eq!(other.set_fmu_state(&state), ERR);
    assert!(last_error(&other).contains("not a live state of this instance"));
    assert_eq!(s.free_fmu_state(&mut state), OK);
    assert!(state.is_null());
}

#[test]
fn serialized_state_continues_in_a_fresh_instance() {
    let mut a = running();
    run(&mut a, 0.0, 30);
    assert_eq!(a.set_real(&[vr::STIFFNESS], &[9.0]), OK);
    let mut st = FmuState::null();
    assert_eq!(a.get_fmu_state(&mut st), OK);
    let (status, blob) = a.serialize_fmu_state(&st);
    assert_eq!(status, OK);
    a.free_fmu_state(&mut st);
    let expected = run(&mut a, 30.0 * H, 70);

    let mut b = slave(false);
    let mut restored = FmuState::null();
    assert_eq!(b.de_serialize_fmu_state(&blob, &mut restored), OK);
    assert_eq!(b.set_fmu_state(&restored), OK);
    assert_eq!(run(&mut b, 30.0 * H, 70), expected);
    assert_eq!(b.free_fmu_state(&mut restored), OK);
}

#[test]
fn corrupted_truncated_and_foreign_blobs_are_refused() {
    let mut a = running();
    run(&mut a, 0.0, 3);
    let mut st = FmuState::null();
    a.get_fmu_state(&mut st);
    let (_, blob) = a.serialize_fmu_state(&st);
    a.free_fmu_state(&mut st);

    let try_blob = |bytes: &[u8]| {
        let mut b = slave(false);
        let mut out = FmuState::null();
        let status = b.de_serialize_fmu_state(bytes, &mut out);
        assert!(out.is_null());
        (status, last_error(&b))
    };
    let mut corrupted = blob.clone();
    let mid = corrupted.len() / 2;
    corrupted[mid] ^= 0x10;
    let (st, why) = try_blob(&corrupted);
    assert_eq!(st, ERR);
    assert!(why.contains("CRC mismatch"), "{why}");

    let (st, why) = try_blob(&blob[..blob.len() - 5]);
    assert_eq!(st, ERR);
    assert!(why.contains("truncated"), "{why}");

    let mut magic = blob.clone();
    magic[0] = b'X';
    assert!(try_blob(&magic).1.contains("wrong magic"));

    let mut version = blob.clone();
    version[8] = 9;
    assert!(try_blob(&version).1.contains("format version 9"));

    // A blob of another model: same layout, another identifier (CRC valid).
    let id_at = 8 + 4 + 2;
    let mut foreign = blob[..blob.len() - 4].to_vec();
    foreign[id_at..id_at + 6].copy_from_slice(b"Sprong");
    let crc = crc32(&foreign);
    foreign.extend_from_slice(&crc.to_le_bytes());
    let (st, why) = try_blob(&foreign);
    assert_eq!(st, ERR);
    assert!(why.contains("belongs to model `Sprong`"), "{why}");

    // A pointer that is not an FMU state of this instance.
    let mut b = running();
    let mut junk = [0u64; 8];
    // SAFETY: the FMU compares the address with its registry and reads nothing.
    let junk = unsafe { FmuState::from_raw(junk.as_mut_ptr().cast()) };
    assert_eq!(b.set_fmu_state(&junk), ERR);
    assert!(last_error(&b).contains("not a live state of this instance"));
}

#[test]
fn instances_are_independent() {
    let mut a = running();
    let mut b = running();
    assert_eq!(a.set_real(&[vr::FORCE], &[5.0]), OK);
    assert_eq!(a.do_step(0.0, H), OK);
    assert_eq!(b.real(vr::TIME), 0.0);
    assert_eq!(b.real(vr::FORCE), 0.0);
    assert_eq!(b.integer(vr::STEPS), 0);
    assert_eq!(a.integer(vr::STEPS), 1);
}

#[test]
fn parallel_threads_match_serial() {
    let serial: Vec<Vec<u64>> = (0..4).map(|_| run(&mut running(), 0.0, 300)).collect();
    let parallel: Vec<Vec<u64>> = std::thread::scope(|scope| {
        let handles: Vec<_> = (0..4)
            .map(|_| scope.spawn(|| run(&mut running(), 0.0, 300)))
            .collect();
        handles
            .into_iter()
            .map(|h| h.join().expect("thread"))
            .collect()
    });
    assert_eq!(serial, parallel);
    // An instance created on one thread and stepped on another.
    let mut s = running();
    let moved = std::thread::spawn(move || run(&mut s, 0.0, 300))
        .join()
        .expect("thread");
    assert_eq!(moved, serial[0]);
}

#[test]
fn logging_only_when_enabled_with_the_right_category() {
    let mut quiet = running();
    run(&mut quiet, 0.0, 3);
    assert!(quiet.messages().is_empty(), "{:?}", quiet.messages());

    let mut s = running();
    assert_eq!(s.set_debug_logging(true, &["logSteps"]), OK);
    run(&mut s, 0.0, 2);
    let m = s.take_messages();
    assert_eq!(m.len(), 2, "{m:?}");
    assert!(m
        .iter()
        .all(|r| r.category == "logSteps" && r.status == OK && r.instance == "spring"));
    // '%' in a message reaches the master unformatted.
    assert_eq!(m[0].message, "step 1 from t = 0 (100% done)");

    assert_eq!(s.set_debug_logging(false, &[]), OK);
    run(&mut s, 2.0 * H, 1);
    assert!(s.take_messages().is_empty());

    // Events go to logEvents; loggingOn at instantiation switches all on.
    let mut all = slave(true);
    all.initialize(0.0, None);
    let m = all.take_messages();
    assert!(m.iter().any(|r| r.category == "logEvents"), "{m:?}");

    // Unknown category: fmi2Warning (logged once warnings are on).
    assert_eq!(
        all.set_debug_logging(true, &["noSuchCategory"]),
        fmi2Status_fmi2Warning
    );
    assert!(all
        .take_messages()
        .iter()
        .any(|r| r.category == "logStatusWarning" && r.message.contains("noSuchCategory")));

    // Errors are always logged, under logStatusError.
    let mut e = running();
    e.do_step(0.0, -1.0);
    let m = e.messages();
    assert_eq!(m.len(), 1);
    assert_eq!(
        (m[0].category.as_str(), m[0].status),
        ("logStatusError", ERR)
    );
}

/// A call that sets one value on a slave.
type Setter = Box<dyn Fn(&mut Slave<'static>) -> fmi2Status>;

#[test]
fn causality_and_variability_rules() {
    // Instantiated: fixed and tunable parameters and inputs.
    let mut s = slave(false);
    assert_eq!(
        s.set_real(&[vr::MASS, vr::STIFFNESS, vr::FORCE], &[2.0, 8.0, 1.0]),
        OK
    );
    assert_eq!(s.set_string(&[vr::LABEL], &["other"]), OK);
    assert_eq!(s.setup_experiment(0.0, None), OK);
    assert_eq!(s.enter_initialization_mode(), OK);
    assert_eq!(s.set_integer(&[vr::SUBSTEPS], &[20]), OK);
    assert_eq!(s.exit_initialization_mode(), OK);
    assert_eq!(s.real(vr::A), (1.0 - 8.0) / 2.0);
    assert_eq!(s.get_string(&[vr::LABEL]).1, vec!["other".to_string()]);
    // StepComplete: tunable and inputs yes, fixed no.
    assert_eq!(s.set_real(&[vr::DAMPING], &[1.0]), OK);
    assert_eq!(s.set_boolean(&[vr::HOLD], &[1]), OK);
    assert_eq!(s.set_real(&[vr::MASS], &[3.0]), ERR);
    assert!(
        last_error(&s).contains("`mass` (vr 1)") && last_error(&s).contains("StepComplete"),
        "{}",
        last_error(&s)
    );

    let cases: [(&str, Setter, &str); 5] = [
        (
            "output",
            Box::new(|s| s.set_real(&[vr::X], &[0.0])),
            "`x` (vr 6)",
        ),
        (
            "local",
            Box::new(|s| s.set_real(&[vr::ENERGY], &[0.0])),
            "`energy` (vr 14)",
        ),
        (
            "integer output",
            Box::new(|s| s.set_integer(&[vr::STEPS], &[3])),
            "`steps` (vr 10)",
        ),
        (
            "time",
            Box::new(|s| s.set_real(&[vr::TIME], &[3.0])),
            "`time` (vr 0)",
        ),
        (
            "fixed string",
            Box::new(|s| s.set_string(&[vr::LABEL], &["x"])),
            "`label` (vr 12)",
        ),
    ];
    for (what, set, name) in cases {
        let mut s = running();
        assert_eq!(set(&mut s), ERR, "{what}");
        assert!(last_error(&s).contains(name), "{what}: {}", last_error(&s));
    }
}

#[test]
fn tunable_parameter_revalidated_and_restored_on_failure() {
    let mut s = running();
    // k/m > 1e6 passes min/max but fails Model::validate.
    assert_eq!(s.set_real(&[vr::STIFFNESS], &[2e6]), ERR);
    let why = last_error(&s);
    assert!(
        why.contains("stiffness") && why.contains("previous parameter values are kept"),
        "{why}"
    );
    let mut st = FmuState::null();
    assert_eq!(s.get_fmu_state(&mut st), OK); // still inspectable in Error
    assert_eq!(s.real(vr::STIFFNESS), 4.0);
    s.free_fmu_state(&mut st);
}

#[test]
fn unknown_vr_and_wrong_type() {
    let mut s = running();
    let mut x = [0.0];
    assert_eq!(s.get_real(&[99], &mut x), ERR);
    assert!(last_error(&s).contains("unknown value reference 99"));
    let mut s = running();
    assert_eq!(s.get_real(&[vr::STEPS], &mut x), ERR);
    assert!(
        last_error(&s).contains("`steps` (vr 10) is of type Integer, not Real"),
        "{}",
        last_error(&s)
    );
    let mut s = running();
    assert_eq!(s.set_integer(&[vr::FORCE], &[1]), ERR);
    assert!(last_error(&s).contains("`force` (vr 5) is of type Real, not Integer"));
    let mut s = running();
    let mut n = [0];
    assert_eq!(s.get_integer(&[vr::TIME], &mut n), ERR);
    assert!(last_error(&s).contains("`time`"));
}

#[test]
fn limits_and_non_finite_values_are_refused_unapplied() {
    for (vrs, values, name) in [
        (vr::MASS, f64::NAN, "`mass`"),
        (vr::MASS, -1.0, "`mass`"),
        (vr::FORCE, f64::INFINITY, "`force`"),
        (vr::FORCE, 2e6, "`force`"),
    ] {
        let mut s = slave(false);
        assert_eq!(s.set_real(&[vr::DAMPING, vrs], &[2.0, values]), ERR);
        assert!(
            last_error(&s).contains(name) && last_error(&s).contains("not applied"),
            "{}",
            last_error(&s)
        );
        // Nothing of the call was applied (checked through an FMU state copy).
        assert_eq!(s.reset(), OK);
    }
    let mut s = slave(false);
    assert_eq!(s.set_real(&[vr::DAMPING, vr::MASS], &[2.0, 0.0]), ERR);
    s.setup_experiment(0.0, None);
    let mut st = FmuState::null();
    s.get_fmu_state(&mut st);
    let (_, blob) = s.serialize_fmu_state(&st);
    s.free_fmu_state(&mut st);
    let mut fresh = slave(false);
    let mut restored = FmuState::null();
    assert_eq!(fresh.de_serialize_fmu_state(&blob, &mut restored), OK);
    assert_eq!(fresh.set_fmu_state(&restored), OK);
    assert_eq!(
        fresh.real(vr::DAMPING),
        0.4,
        "first value of a refused call must not be applied"
    );
    assert_eq!(fresh.real(vr::MASS), 1.0);
    fresh.free_fmu_state(&mut restored);

    let mut s = slave(false);
    assert_eq!(s.set_integer(&[vr::SUBSTEPS], &[0]), ERR);
    assert!(last_error(&s).contains("`substeps`"));
}

#[test]
fn model_step_error_and_panic() {
    let mut s = running();
    assert_eq!(s.set_integer(&[vr::FAULT], &[1]), OK);
    assert_eq!(s.do_step(0.0, H), ERR);
    assert!(last_error(&s).contains("faultMode: injected step error"));

    let mut s = running();
    assert_eq!(s.set_integer(&[vr::FAULT], &[2]), OK);
    assert_eq!(s.do_step(0.0, H), FATAL);
    let m = s.messages();
    let fatal = m.iter().find(|r| r.status == FATAL).expect("fatal logged");
    assert_eq!(fatal.category, "logStatusFatal");
    assert!(
        fatal.message.contains("injected panic"),
        "{}",
        fatal.message
    );
    // Nothing more works.
    let mut x = [0.0];
    assert_eq!(s.get_real(&[vr::X], &mut x), ERR);
    assert_eq!(s.reset(), ERR);
    assert_eq!(s.do_step(0.0, H), ERR);
}

#[test]
fn instantiate_checks() {
    let g = guid::<Spring>();
    let refused = Slave::new(f(), "x", "{00000000-0000-0000-0000-000000000000}", false)
        .err()
        .expect("refused");
    assert!(refused[0].message.contains("does not match"), "{refused:?}");
    assert_eq!(refused[0].category, "logStatusError");
    assert!(Slave::new(f(), "", &g, false).is_err());
    assert!(g.starts_with('{') && g.len() == 38, "{g}");
    assert_eq!(g, guid::<Spring>());
}

#[test]
fn loaded_shared_library_passes_the_checks() {
    // The example `spring_fmu` is the same model built as a cdylib; cargo
    // builds examples together with the tests.
    let exe = std::env::current_exe().expect("exe");
    let lib = exe
        .parent()
        .and_then(|d| d.parent())
        .map(|d| d.join("examples/libspring_fmu.so"));
    let Some(lib) = lib.filter(|l| l.exists()) else {
        println!("skipped: examples/libspring_fmu.so not built");
        return;
    };
    // SAFETY: the library is this crate's example FMU.
    let loaded = unsafe { fmi2_export_testing::load(&lib) }.expect("load");
    conformance::check_call_sequence::<Spring>(&loaded, H).expect("conformance of the .so");
    let mut s = Slave::new(&loaded, "so", &guid::<Spring>(), false).expect("instantiate");
    assert_eq!(s.initialize(0.0, None), OK);
    let from_so = run(&mut s, 0.0, 100);
    assert_eq!(from_so, run(&mut running(), 0.0, 100));
    // Only fmi2* symbols are exported.
    if let Some(names) = fmi2_export_testing::exported_symbols(&lib) {
        assert_eq!(names.len(), Fmi2Functions::NAMES.len(), "{names:?}");
        assert!(names.iter().all(|n| n.starts_with("fmi2")), "{names:?}");
    }
}
