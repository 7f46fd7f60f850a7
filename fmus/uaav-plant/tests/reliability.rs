//! UaavPlant as a hostile caller would drive it, through its C ABI: bounded
//! resolutions, parameters that give no finite result, tampered blobs (CRC
//! recomputed), foreign and stale FMU-state handles, a step too long for the
//! work limit (fmi2Discard and the status queries), an undefined tolerance,
//! a time that cannot resolve the step (docs/RELIABILITY.md).

use fmi2_export::fmi2::{
    fmi2StatusKind_fmi2DoStepStatus as DO_STEP_STATUS,
    fmi2StatusKind_fmi2LastSuccessfulTime as LAST_SUCCESSFUL_TIME,
    fmi2StatusKind_fmi2Terminated as TERMINATED, fmi2Status_fmi2Discard as DISCARD,
    fmi2Status_fmi2Error as ERROR, fmi2Status_fmi2OK as OK,
};
use fmi2_export_testing::driver::{FmuState, Slave};
use fmi2_export_testing::{blob_of, last_error, Fmu};
use uaav::interface::STATE;
use uaav_plant::{UaavPlant, FMI2_FUNCTIONS};

use fmi2_export_testing::blob;

const H: f64 = 1e-3;

const FMU: Fmu<UaavPlant> = Fmu::new(&FMI2_FUNCTIONS);

fn vr(name: &str) -> u32 {
    FMU.vr(name)
}

fn slave(name: &str) -> Slave<'static> {
    FMU.instance(name)
}

/// An instance in InitializationMode after `configure`, then initialized.
fn initialized_with(
    configure: impl FnOnce(&mut Slave<'static>),
) -> (Slave<'static>, fmi2_export::fmi2::fmi2Status) {
    FMU.initialized_with("p", configure)
}

/// Waves on, hull slices and wing strips at their declared maximum (4096).
fn largest_resolution_with_waves(s: &mut Slave<'static>) {
    assert_eq!(s.set_boolean(&[vr("waves.enabled")], &[1]), OK);
    assert_eq!(
        s.set_integer(
            &[vr("numerics.hullSlices"), vr("numerics.wingStrips")],
            &[4096, 4096]
        ),
        OK
    );
}

fn all_reals(s: &mut Slave<'_>) -> (fmi2_export::fmi2::fmi2Status, Vec<f64>) {
    let vrs: Vec<u32> = STATE.iter().map(|n| vr(n)).collect();
    let mut out = vec![0.0; vrs.len()];
    let status = s.get_real(&vrs, &mut out);
    (status, out)
}

/// README "Reliability": every resolution at its declared maximum (4096
/// hull slices and wing strips) with the wave load on initializes, steps and
/// keeps a small blob; the per-evaluation cost is bounded by the per-axis
/// bounds (the panel mesh is not part of the plant).
#[test]
fn the_largest_resolutions_with_waves_stay_bounded() {
    let (mut s, status) = initialized_with(largest_resolution_with_waves);
    assert_eq!(status, OK);
    assert_eq!(s.do_step(0.0, H), OK);
    let (status, x) = all_reals(&mut s);
    assert_eq!(status, OK);
    assert!(x.iter().all(|v| v.is_finite()));
    let blob = blob_of(&mut s);
    assert!(blob.len() <= 4096, "blob of {} bytes", blob.len());
}

/// README "Reliability": the blob holds only the state (the geometry and the
/// wave are rebuilt after fmi2DeSerializeFMUstate): at most 4 KB with waves
/// on, and the restored instance continues bit for bit.
#[test]
fn blobs_hold_the_state_only_and_continue_bit_for_bit() {
    for waves in [0, 1] {
        let (mut a, status) = initialized_with(|s| {
            assert_eq!(s.set_boolean(&[vr("waves.enabled")], &[waves]), OK);
        });
        assert_eq!(status, OK);
        for k in 0..20 {
            assert_eq!(a.do_step(k as f64 * H, H), OK);
        }
        let blob = blob_of(&mut a);
        assert!(blob.len() <= 4096, "waves {waves}: {} bytes", blob.len());
        let (mut b, _) = initialized_with(|_| {});
        let mut st = FmuState::null();
        assert_eq!(b.de_serialize_fmu_state(&blob, &mut st), OK);
        assert_eq!(b.set_fmu_state(&st), OK);
        for k in 20..40 {
            let t = k as f64 * H;
            assert_eq!(a.do_step(t, H), OK);
            assert_eq!(b.do_step(t, H), OK);
        }
        let (xa, xb) = (all_reals(&mut a).1, all_reals(&mut b).1);
        let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&xa), bits(&xb), "waves {waves}");
    }
}

/// Parameters inside their declared ranges whose results overflow: the
/// instance does not leave InitializationMode with fmi2OK and NaN outputs;
/// the error names the output.
#[test]
fn parameters_without_a_finite_result_are_refused_at_initialization() {
    let (mut s, status) = initialized_with(|s| {
        assert_eq!(s.set_real(&[vr("vehicle.radius")], &[1e300]), OK);
    });
    assert_eq!(status, ERROR);
    let why = last_error(&mut s);
    assert!(
        why.contains("not finite") || why.contains("NaN") || why.contains("inf"),
        "{why}"
    );
    // After the error no Real leaves the instance as NaN under fmi2OK.
    let mut out = [0.0];
    let st = s.get_real(&[vr("immersion")], &mut out);
    assert!(st == ERROR || out[0].is_finite());
}

/// A blob edited with the CRC made right again is held to what the FMU
/// could have written: a NaN state, a NaN time, an out-of-range parameter,
/// a wrong layout identity are refused, with the reason logged; an
/// unedited blob is accepted.
#[test]
fn tampered_blobs_with_a_valid_crc_are_refused() {
    let (mut a, _) = initialized_with(|_| {});
    for k in 0..10 {
        assert_eq!(a.do_step(k as f64 * H, H), OK);
    }
    let time = a.real(0);
    let height = a.real(vr("eta.z"));
    let mass = a.real(vr("vehicle.mass"));
    let blob = blob_of(&mut a);

    let mut cases: Vec<(&str, Vec<u8>, &str)> = Vec::new();
    let z_at = blob::find_f64(&blob, height);
    assert!(!z_at.is_empty(), "eta.z not found in the payload");
    for &at in &z_at {
        cases.push((
            "NaN state",
            blob::put_f64(&blob, at, f64::NAN),
            "non-finite",
        ));
        cases.push((
            "infinite state",
            blob::put_f64(&blob, at, f64::INFINITY),
            "non-finite",
        ));
    }
    let t_at = blob::find_f64(&blob, time);
    assert!(!t_at.is_empty());
    for &at in &t_at {
        cases.push(("NaN time", blob::put_f64(&blob, at, f64::NAN), ""));
    }
    for &at in &blob::find_f64(&blob, mass) {
        cases.push((
            "negative mass",
            blob::put_f64(&blob, at, -32.5),
            "vehicle.mass",
        ));
    }
    let mut layout = blob.clone();
    layout[blob::layout_offset(&blob)] ^= 1;
    cases.push(("layout identity", blob::with_crc(layout), "layout"));

    for (what, bad, reason) in &cases {
        let (mut b, _) = initialized_with(|_| {});
        let mut st = FmuState::null();
        assert_eq!(b.de_serialize_fmu_state(bad, &mut st), ERROR, "{what}");
        assert!(st.is_null(), "{what}");
        let why = last_error(&mut b);
        assert!(why.contains(reason), "{what}: {why}");
        // Recovery: reset, then the unedited blob is accepted.
        assert_eq!(b.reset(), OK);
        let mut good = FmuState::null();
        assert_eq!(b.de_serialize_fmu_state(&blob, &mut good), OK, "{what}");
        assert_eq!(b.free_fmu_state(&mut good), OK);
    }
}

/// FMU-state handles are looked up in the instance's registry: another
/// instance's state, a freed one and a pointer to other memory are refused
/// without being read.
#[test]
fn foreign_stale_and_junk_state_handles_are_refused() {
    let (mut a, _) = initialized_with(|_| {});
    let (mut b, _) = initialized_with(|_| {});
    let mut st = FmuState::null();
    assert_eq!(a.get_fmu_state(&mut st), OK);
    assert_eq!(b.set_fmu_state(&st), ERROR);
    assert!(last_error(&mut b).contains("not a live state of this instance"));
    assert_eq!(b.reset(), OK);
    // A stale copy of a freed handle.
    // SAFETY: only the address is passed; the FMU compares it with its registry.
    let stale = unsafe { FmuState::from_raw(st.as_raw()) };
    assert_eq!(a.free_fmu_state(&mut st), OK);
    assert_eq!(a.set_fmu_state(&stale), ERROR);
    assert!(last_error(&mut a).contains("not a live state"));
    // Memory that is no FMU state at all.
    let (mut c, _) = initialized_with(|_| {});
    let mut junk = vec![0xA5u8; 8];
    // SAFETY: as above; nothing behind the address is read.
    let junk = unsafe { FmuState::from_raw(junk.as_mut_ptr().cast()) };
    assert_eq!(c.set_fmu_state(&junk), ERROR);
    let (status, _) = c.serialize_fmu_state(&junk);
    assert_eq!(status, ERROR);
}

/// A communication step far beyond the work limit ends with fmi2Discard in
/// bounded time; the status queries say how far it got, the outputs belong
/// there, and the master can terminate or reset and run again.
#[test]
fn a_step_beyond_the_work_limit_is_discarded_and_reports_its_time() {
    let (mut s, _) = initialized_with(|_| {});
    let t0 = std::time::Instant::now();
    assert_eq!(s.do_step(0.0, 1e4), DISCARD);
    let took = t0.elapsed().as_secs_f64();
    let (st, reached) = s.get_real_status(LAST_SUCCESSFUL_TIME);
    assert_eq!(st, OK);
    assert!(reached > 0.0 && reached < 1e4, "reached {reached}");
    assert_eq!(s.real(0), reached);
    let (st, terminated) = s.get_boolean_status(TERMINATED);
    assert_eq!((st, terminated), (OK, 0));
    let (st, step_status) = s.get_status(DO_STEP_STATUS);
    assert_eq!((st, step_status), (OK, DISCARD));
    let (st, x) = all_reals(&mut s);
    assert_eq!(st, OK);
    assert!(x.iter().all(|v| v.is_finite()));
    // StepFailed: no further step, but terminate and reset work.
    assert_eq!(s.do_step(reached, H), ERROR);
    println!("fmi2DoStep(0, 1e4): fmi2Discard after {took:.2} s at t = {reached}");
    // The bound the work limit promises (about 1 s), with room for a slow machine.
    assert!(took < 10.0, "took {took} s");
    assert_eq!(s.reset(), OK);
    assert_eq!(s.initialize(0.0, None), OK);
    assert_eq!(s.do_step(0.0, H), OK);
}

/// The work limit scales with the cost of an evaluation: at the largest
/// resolution with waves the same step is discarded as soon.
#[test]
fn the_work_limit_bounds_a_step_at_the_largest_resolution() {
    let (mut s, status) = initialized_with(largest_resolution_with_waves);
    assert_eq!(status, OK);
    let t0 = std::time::Instant::now();
    assert_eq!(s.do_step(0.0, 1e4), DISCARD);
    let took = t0.elapsed().as_secs_f64();
    let (_, reached) = s.get_real_status(LAST_SUCCESSFUL_TIME);
    println!("largest resolution, waves: fmi2Discard after {took:.2} s at t = {reached}");
    assert!(took < 10.0, "took {took} s");
}

/// fmi2SetupExperiment refuses a defined tolerance that is NaN, infinite or
/// not positive; an undefined one is ignored whatever its value.
#[test]
fn an_undefined_tolerance_is_ignored_and_a_bad_one_refused() {
    for (defined, tol, expected) in [
        (1, f64::NAN, ERROR),
        (1, f64::INFINITY, ERROR),
        (1, 0.0, ERROR),
        (1, -1e-6, ERROR),
        (1, 1e-6, OK),
        (0, f64::NAN, OK),
    ] {
        let s = slave("tol");
        let setup = FMI2_FUNCTIONS
            .setup_experiment
            .expect("fmi2SetupExperiment");
        // SAFETY: a live component of this FMU, plain values.
        let status = unsafe { setup(s.component(), defined, tol, 0.0, 0, 0.0) };
        assert_eq!(status, expected, "defined {defined}, tolerance {tol}");
    }
}

/// At t = 1e20 s a step of 1 ms cannot be represented: it is refused, not
/// accepted with a time that does not move; at t = 1e6 s it is fine.
#[test]
fn a_step_the_time_cannot_resolve_is_refused() {
    let mut s = slave("far");
    assert_eq!(s.initialize(1e20, None), OK);
    assert_eq!(s.do_step(1e20, 1e-3), ERROR);
    let why = last_error(&mut s);
    assert!(why.contains("resolution"), "{why}");
    let mut s = slave("late");
    assert_eq!(s.initialize(1e6, None), OK);
    assert_eq!(s.do_step(1e6, 1e-3), OK);
    assert_eq!(s.real(0), 1e6 + 1e-3);
}
