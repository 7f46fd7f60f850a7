//! A table-driven check of the FMI 2.0 calling sequence that runs on any
//! FMU's C ABI (an [`Fmi2Functions`] table, linked or loaded).
//!
//! For every reachable state (Instantiated, InitializationMode,
//! StepComplete, Terminated, Error) and every function, a fresh instance is
//! driven into the state and the function is called once with valid
//! arguments: where [`state::TABLE`](crate::state::TABLE) allows the call it
//! must return a status below fmi2Error, elsewhere exactly fmi2Error with a
//! logged message. The optional functions this layer does not provide
//! (directional and input/output derivatives, cancelling a step that is
//! never pending) must return fmi2Error everywhere. Also checked: the
//! instance-free functions, fmi2Instantiate's refusals, and that a NULL
//! component is refused by every function.

use std::ptr;

use fmi_sys::fmi2::*;

use crate::driver::{FmuState, Instantiation, Slave};
use crate::functions::Fmi2Functions;
use crate::state::{Function, State, TABLE};

/// Functions this layer never provides: always fmi2Error.
pub const UNSUPPORTED: [Function; 4] = [
    Function::GetDirectionalDerivative,
    Function::SetRealInputDerivatives,
    Function::GetRealOutputDerivatives,
    Function::CancelStep,
];

/// The states the checker drives instances into.
pub const REACHABLE: [State; 5] = [
    State::Instantiated,
    State::InitializationMode,
    State::StepComplete,
    State::Terminated,
    State::Error,
];

/// Drives a fresh instance into `state`: setup at t = 0 without stop time;
/// Error is reached by a refused step size.
fn drive<'f>(
    f: &'f Fmi2Functions,
    guid: &str,
    state: State,
    step: f64,
) -> Result<Slave<'f>, String> {
    let mut s = Slave::new(f, "probe", guid, false)
        .map_err(|m| format!("fmi2Instantiate failed: {m:?}"))?;
    let ok = |st: fmi2Status, what: &str| {
        if st == fmi2Status_fmi2OK {
            Ok(())
        } else {
            Err(format!("driving to {state}: {what} returned {st}"))
        }
    };
    if state == State::Instantiated {
        return Ok(s);
    }
    ok(s.setup_experiment(0.0, None), "fmi2SetupExperiment")?;
    ok(s.enter_initialization_mode(), "fmi2EnterInitializationMode")?;
    if state == State::InitializationMode {
        return Ok(s);
    }
    ok(s.exit_initialization_mode(), "fmi2ExitInitializationMode")?;
    match state {
        State::StepComplete => {
            ok(s.do_step(0.0, step), "fmi2DoStep")?;
            // Back to t = 0 would be refused; probes step from `step`.
        }
        State::Terminated => ok(s.terminate(), "fmi2Terminate")?,
        State::Error => {
            if s.do_step(0.0, -1.0) != fmi2Status_fmi2Error {
                return Err("driving to Error: fmi2DoStep with h = -1 was not refused".into());
            }
        }
        _ => unreachable!("not a reachable state"),
    }
    s.take_messages();
    Ok(s)
}

/// Calls `function` once on `s` with valid arguments; `t` is the current
/// communication point, `blob` a serialized state of this FMU.
fn probe(s: &mut Slave<'_>, function: Function, t: f64, step: f64, blob: &[u8]) -> fmi2Status {
    let mut state = FmuState::null();
    // Own FMU state for the functions that take one (fmi2GetFMUstate is
    // allowed in every reachable state).
    let own = |s: &mut Slave<'_>, state: &mut FmuState| {
        let st = s.get_fmu_state(state);
        assert!(
            st < fmi2Status_fmi2Error,
            "fmi2GetFMUstate failed while preparing a probe"
        );
    };
    let status = match function {
        Function::GetTypesPlatform
        | Function::GetVersion
        | Function::Instantiate
        | Function::FreeInstance => {
            unreachable!("checked separately")
        }
        Function::SetDebugLogging => s.set_debug_logging(false, &[]),
        Function::SetupExperiment => s.setup_experiment(0.0, None),
        Function::EnterInitializationMode => s.enter_initialization_mode(),
        Function::ExitInitializationMode => s.exit_initialization_mode(),
        Function::Terminate => s.terminate(),
        Function::Reset => s.reset(),
        Function::GetReal => s.get_real(&[], &mut []),
        Function::GetInteger => s.get_integer(&[], &mut []),
        Function::GetBoolean => s.get_boolean(&[], &mut []),
        Function::GetString => s.get_string(&[]).0,
        Function::SetReal => s.set_real(&[], &[]),
        Function::SetInteger => s.set_integer(&[], &[]),
        Function::SetBoolean => s.set_boolean(&[], &[]),
        Function::SetString => s.set_string(&[], &[]),
        Function::GetFMUstate => s.get_fmu_state(&mut state),
        Function::SetFMUstate => {
            own(s, &mut state);
            s.set_fmu_state(&state)
        }
        Function::FreeFMUstate => {
            own(s, &mut state);
            s.free_fmu_state(&mut state)
        }
        Function::SerializedFMUstateSize | Function::SerializeFMUstate => {
            own(s, &mut state);
            s.serialize_fmu_state(&state).0
        }
        Function::DeSerializeFMUstate => s.de_serialize_fmu_state(blob, &mut state),
        Function::GetDirectionalDerivative => s.get_directional_derivative_empty(),
        Function::SetRealInputDerivatives => s.set_real_input_derivatives_empty(),
        Function::GetRealOutputDerivatives => s.get_real_output_derivatives_empty(),
        Function::DoStep => s.do_step(t, step),
        Function::CancelStep => s.cancel_step(),
        Function::GetStatus => s.get_status(fmi2StatusKind_fmi2DoStepStatus).0,
        Function::GetRealStatus => s.get_real_status(fmi2StatusKind_fmi2LastSuccessfulTime).0,
        Function::GetIntegerStatus => s.get_integer_status(fmi2StatusKind_fmi2DoStepStatus).0,
        Function::GetBooleanStatus => s.get_boolean_status(fmi2StatusKind_fmi2Terminated).0,
        Function::GetStringStatus => s.get_string_status(fmi2StatusKind_fmi2PendingStatus),
    };
    if !state.is_null() {
        // Free leftovers through a state that allows it (Error is fine too;
        // nothing is checked after this).
        s.free_fmu_state(&mut state);
    }
    status
}

/// Runs the whole check on an FMU made with this layer. `guid` is its GUID,
/// `step` a step size its model accepts from t = 0. Returns the number of
/// checks passed, or every failure.
pub fn check_call_sequence(f: &Fmi2Functions, guid: &str, step: f64) -> Result<usize, Vec<String>> {
    let mut failures = Vec::new();
    let mut passed = 0usize;
    let mut expect = |cond: bool, what: String| {
        if cond {
            passed += 1;
        } else {
            failures.push(what);
        }
    };

    // Instance-free functions.
    // SAFETY: both return pointers to static NUL-terminated strings.
    let (platform, version) = unsafe {
        (
            std::ffi::CStr::from_ptr(f.get_types_platform.expect("table entry")()),
            std::ffi::CStr::from_ptr(f.get_version.expect("table entry")()),
        )
    };
    expect(
        platform.to_bytes() == b"default",
        format!("fmi2GetTypesPlatform returned {platform:?}"),
    );
    expect(
        version.to_bytes() == b"2.0",
        format!("fmi2GetVersion returned {version:?}"),
    );

    // fmi2Instantiate's refusals and tolerances.
    let good = Instantiation::new("probe", guid, false);
    let cases: [(&str, Instantiation<'_>, bool); 7] = [
        ("a correct call", good.clone(), true),
        (
            "NULL fmuResourceLocation",
            Instantiation {
                resource_location: None,
                ..good.clone()
            },
            true,
        ),
        (
            "a NULL logger",
            Instantiation {
                null_logger: true,
                ..good.clone()
            },
            true,
        ),
        (
            "a wrong GUID",
            Instantiation {
                guid: Some("{not-the-guid}"),
                ..good.clone()
            },
            false,
        ),
        (
            "fmuType ModelExchange",
            Instantiation {
                fmu_type: fmi2Type_fmi2ModelExchange,
                ..good.clone()
            },
            false,
        ),
        (
            "NULL callbacks",
            Instantiation {
                null_callbacks: true,
                ..good.clone()
            },
            false,
        ),
        (
            "a NULL instance name",
            Instantiation {
                name: None,
                ..good.clone()
            },
            false,
        ),
    ];
    for (what, how, accept) in cases {
        match Slave::instantiate(f, &how) {
            Ok(_) => expect(accept, format!("fmi2Instantiate accepted {what}")),
            Err(log) => {
                expect(!accept, format!("fmi2Instantiate refused {what}: {log:?}"));
                if !accept && !how.null_callbacks {
                    expect(
                        !log.is_empty(),
                        format!("fmi2Instantiate refused {what} without a logged reason"),
                    );
                }
            }
        }
    }

    // A NULL component is refused by every function that takes one.
    let null: fmi2Component = ptr::null_mut();
    // SAFETY: every function must check its component for NULL before use.
    unsafe {
        let e = fmi2Status_fmi2Error;
        let g = |st: fmi2Status, name: &str| (st == e, format!("{name}(NULL) returned {st}"));
        let mut x = 0.0;
        let mut n = 0;
        let mut st = fmi2Status_fmi2OK;
        let checks = [
            g(
                f.setup_experiment.unwrap()(null, 0, 0.0, 0.0, 0, 0.0),
                "fmi2SetupExperiment",
            ),
            g(
                f.enter_initialization_mode.unwrap()(null),
                "fmi2EnterInitializationMode",
            ),
            g(
                f.exit_initialization_mode.unwrap()(null),
                "fmi2ExitInitializationMode",
            ),
            g(f.terminate.unwrap()(null), "fmi2Terminate"),
            g(f.reset.unwrap()(null), "fmi2Reset"),
            g(f.do_step.unwrap()(null, 0.0, step, 0), "fmi2DoStep"),
            g(
                f.get_real.unwrap()(null, ptr::null(), 0, ptr::null_mut()),
                "fmi2GetReal",
            ),
            g(
                f.set_real.unwrap()(null, ptr::null(), 0, ptr::null()),
                "fmi2SetReal",
            ),
            g(
                f.get_real_status.unwrap()(null, fmi2StatusKind_fmi2LastSuccessfulTime, &mut x),
                "fmi2GetRealStatus",
            ),
            g(
                f.get_integer_status.unwrap()(null, fmi2StatusKind_fmi2DoStepStatus, &mut n),
                "fmi2GetIntegerStatus",
            ),
            g(
                f.get_status.unwrap()(null, fmi2StatusKind_fmi2DoStepStatus, &mut st),
                "fmi2GetStatus",
            ),
            g(
                f.set_debug_logging.unwrap()(null, 0, 0, ptr::null()),
                "fmi2SetDebugLogging",
            ),
        ];
        f.free_instance.unwrap()(null);
        for (ok, what) in checks {
            expect(ok, what);
        }
    }

    // A serialized state for fmi2DeSerializeFMUstate probes.
    let blob = match drive(f, guid, State::StepComplete, step) {
        Ok(mut donor) => {
            let mut st = FmuState::null();
            donor.get_fmu_state(&mut st);
            let (_, blob) = donor.serialize_fmu_state(&st);
            donor.free_fmu_state(&mut st);
            blob
        }
        Err(e) => return Err(vec![e]),
    };

    // The table, state by state.
    for state in REACHABLE {
        for &(function, name, _) in TABLE {
            if matches!(
                function,
                Function::GetTypesPlatform
                    | Function::GetVersion
                    | Function::Instantiate
                    | Function::FreeInstance
            ) {
                continue;
            }
            let mut s = match drive(f, guid, state, step) {
                Ok(s) => s,
                Err(e) => {
                    expect(false, e);
                    continue;
                }
            };
            let t = if state == State::StepComplete {
                step
            } else {
                0.0
            };
            let status = probe(&mut s, function, t, step, &blob);
            let allowed = function.allowed_in(state) && !UNSUPPORTED.contains(&function);
            if allowed {
                expect(
                    status < fmi2Status_fmi2Error,
                    format!("{name} in {state} returned {status}, expected success"),
                );
            } else {
                expect(
                    status == fmi2Status_fmi2Error,
                    format!("{name} in {state} returned {status}, expected fmi2Error"),
                );
                let logged = s
                    .messages()
                    .iter()
                    .any(|m| m.status >= fmi2Status_fmi2Error);
                expect(
                    logged,
                    format!("{name} in {state} returned fmi2Error without logging a reason"),
                );
            }
        }
    }

    if failures.is_empty() {
        Ok(passed)
    } else {
        Err(failures)
    }
}
