//! UaavController as a hostile caller would drive it, through its C ABI:
//! steps too short for double precision, in-range parameters and inputs
//! whose results overflow, tampered blobs (CRC recomputed), foreign state
//! handles, a time that cannot resolve the step (docs/RELIABILITY.md). The
//! promise checked everywhere: no NaN or infinity leaves under fmi2OK.

use fmi2_export::fmi2::{
    fmi2Status_fmi2Error as ERROR, fmi2Status_fmi2OK as OK, fmi2Status_fmi2Warning as WARNING,
};
use fmi2_export::ModelInfo;
use fmi2_export_testing::driver::{FmuState, Slave};
use fmi2_export_testing::{blob_of, last_error, Fmu};
use uaav_controller::{UaavController, FMI2_FUNCTIONS};

use fmi2_export_testing::blob;

const H: f64 = 1e-3;

const FMU: Fmu<UaavController> = Fmu::new(&FMI2_FUNCTIONS);

fn vr(name: &str) -> u32 {
    FMU.vr(name)
}

fn info() -> &'static ModelInfo<UaavController> {
    <UaavController as fmi2_export::Model>::info()
}

fn slave(name: &str) -> Slave<'static> {
    FMU.instance(name)
}

fn initialized_with(
    configure: impl FnOnce(&mut Slave<'static>),
) -> (Slave<'static>, fmi2_export::fmi2::fmi2Status) {
    FMU.initialized_with("c", configure)
}

/// Every Real variable's value reference (outputs, inputs, parameters).
fn real_vrs() -> Vec<u32> {
    info()
        .variables
        .iter()
        .enumerate()
        .filter(|(_, v)| v.value.type_name() == "Real")
        .map(|(i, _)| i as u32 + 1)
        .collect()
}

/// Reads every Real; under fmi2OK each must be finite. Returns the status.
fn read_all_finite_or_error(s: &mut Slave<'_>, what: &str) -> fmi2_export::fmi2::fmi2Status {
    let vrs = real_vrs();
    let mut out = vec![0.0; vrs.len()];
    let status = s.get_real(&vrs, &mut out);
    if status == OK {
        assert!(
            out.iter().all(|v| v.is_finite()),
            "{what}: NaN under fmi2OK"
        );
    } else {
        assert_eq!(status, ERROR, "{what}");
        assert!(!last_error(s).is_empty(), "{what}: no logged reason");
    }
    status
}

/// A step of 5e-324 s (the smallest positive double): the observer's
/// difference quotient overflows; the sample is refused (fmi2Error), and no
/// later read returns NaN under fmi2OK, not even after new inputs.
#[test]
fn a_subnormal_step_never_yields_nan_under_ok() {
    let (mut s, status) = initialized_with(|_| {});
    assert_eq!(status, OK);
    assert_eq!(s.do_step(0.0, H), OK);
    let step = s.do_step(H, 5e-324);
    assert!(step == OK || step == ERROR, "status {step}");
    read_all_finite_or_error(&mut s, "after the step");
    let set = s.set_real(&[vr("eta.x")], &[0.01]);
    if set == OK {
        read_all_finite_or_error(&mut s, "after fmi2SetReal");
    }
}

/// Parameters inside their declared ranges (a radius of 5e-324 m, a gain
/// of 1e300) give no finite control: fmi2ExitInitializationMode refuses
/// them with a logged reason instead of leaving with NaN outputs.
#[test]
fn parameters_without_a_finite_result_are_refused_at_initialization() {
    for (name, value) in [("nominal.vehicle.radius", 5e-324), ("controller.k1", 1e300)] {
        let (mut s, status) = initialized_with(|s| {
            assert_eq!(s.set_real(&[vr(name)], &[value]), OK, "{name}");
        });
        assert_eq!(status, ERROR, "{name} = {value}");
        assert!(!last_error(&mut s).is_empty(), "{name}: no reason");
    }
}

/// A finite input of 1e308 m makes the control overflow: the read that
/// would return it is fmi2Error, never fmi2OK with NaN.
#[test]
fn a_huge_finite_input_never_yields_nan_under_ok() {
    let (mut s, status) = initialized_with(|_| {});
    assert_eq!(status, OK);
    assert_eq!(s.set_real(&[vr("eta.x")], &[1e308]), OK);
    assert_eq!(read_all_finite_or_error(&mut s, "input 1e308"), ERROR);
    // The Error state is recoverable by fmi2Reset.
    assert_eq!(s.reset(), OK);
    assert_eq!(s.initialize(0.0, None), OK);
    assert_eq!(s.do_step(0.0, H), OK);
    assert_eq!(read_all_finite_or_error(&mut s, "after reset"), OK);
}

/// A blob edited with the CRC made right again: a NaN observer or filter
/// number, a NaN time or a wrong layout identity is refused; the unedited
/// blob is accepted.
#[test]
fn tampered_blobs_with_a_valid_crc_are_refused() {
    let (mut a, _) = initialized_with(|_| {});
    for k in 0..10 {
        let t = k as f64 * H;
        assert_eq!(a.set_real(&[vr("eta.z")], &[2.0 - 0.1 * t]), OK);
        assert_eq!(a.do_step(t, H), OK);
    }
    let time = a.real(0);
    let tau_z = a.real(vr("tau.Z"));
    let blob = blob_of(&mut a);
    let mut cases = Vec::new();
    let tau_at = blob::find_f64(&blob, tau_z);
    assert!(!tau_at.is_empty(), "tau.Z not found in the payload");
    for &at in &tau_at {
        cases.push(("NaN tau", blob::put_f64(&blob, at, f64::NAN), "non-finite"));
    }
    for &at in &blob::find_f64(&blob, time) {
        cases.push(("NaN time", blob::put_f64(&blob, at, f64::NAN), ""));
    }
    let mut layout = blob.clone();
    layout[blob::layout_offset(&blob) + 3] ^= 0x80;
    cases.push(("layout identity", blob::with_crc(layout), "layout"));
    for (what, bad, reason) in &cases {
        let (mut b, _) = initialized_with(|_| {});
        let mut st = FmuState::null();
        assert_eq!(b.de_serialize_fmu_state(bad, &mut st), ERROR, "{what}");
        let why = last_error(&mut b);
        assert!(why.contains(reason), "{what}: {why}");
    }
    let (mut b, _) = initialized_with(|_| {});
    let mut st = FmuState::null();
    assert_eq!(b.de_serialize_fmu_state(&blob, &mut st), OK);
    assert_eq!(b.set_fmu_state(&st), OK);
    assert_eq!(read_all_finite_or_error(&mut b, "restored"), OK);
}

/// States handed out by another instance are refused; fmi2FreeInstance
/// releases the states the master never freed (the resource test counts
/// the memory).
#[test]
fn another_instances_state_is_refused() {
    let (mut a, _) = initialized_with(|_| {});
    let (mut b, _) = initialized_with(|_| {});
    let mut st = FmuState::null();
    assert_eq!(a.get_fmu_state(&mut st), OK);
    assert_eq!(b.set_fmu_state(&st), ERROR);
    assert!(last_error(&mut b).contains("not a live state of this instance"));
    let mut more = FmuState::null();
    assert_eq!(a.get_fmu_state(&mut more), OK);
    // `a` is dropped with both states live: fmi2FreeInstance frees them.
}

/// At t = 1e20 s a step of 1 ms cannot be represented: refused, with the
/// resolution named; a step the spacing of doubles there represents exactly
/// (2^20 s) is taken. (Initialization there is fmi2Warning: the built-in
/// reference is fitted on [0, 2.5] s only.)
#[test]
fn a_step_the_time_cannot_resolve_is_refused() {
    let mut s = slave("far");
    assert_eq!(s.initialize(1e20, None), WARNING);
    assert_eq!(s.do_step(1e20, 1e-3), ERROR);
    assert!(last_error(&mut s).contains("resolution"));
    let mut s = slave("far");
    assert_eq!(s.initialize(1e20, None), WARNING);
    assert_eq!(s.do_step(1e20, 1048576.0), OK);
    assert_eq!(s.real(0), 1e20 + 1048576.0);
}
