//! A table-driven check of the FMI 2.0 calling sequence that runs on any
//! FMU's C ABI (an [`Fmi2Functions`] table, linked or loaded) made with
//! this layer for a model `M`.
//!
//! For every reachable state (Instantiated, InitializationMode,
//! StepComplete, Terminated, Error) and every function, a fresh instance is
//! driven into the state and the function is called once with valid
//! arguments: where [`state::TABLE`](fmi2_export::state::TABLE) allows the call it
//! must return a status below fmi2Error, elsewhere exactly fmi2Error with a
//! logged message. The optional functions this layer does not provide
//! (directional and input/output derivatives, cancelling a step that is
//! never pending) must return fmi2Error everywhere. Also checked: the
//! instance-free functions, fmi2Instantiate's refusals, and that a NULL
//! component is refused by every function.
//!
//! The fmi2GetXxx/fmi2SetXxx probes use real value references of `M` and
//! one-element arrays (see [`ProbeVariables`]): a get reads an output (or
//! `time`), a set writes a parameter or input its start value, chosen per
//! state so that the variable's causality and variability allow the set
//! there (the footnotes of the FMI 2.0 section 4.2.4 table). So "allowed"
//! means the call really succeeds on a variable, and "refused" means the
//! state, not the variable, refused it. `state::TABLE` itself is compared
//! with the standard by `tests/state_table.rs`.

use std::ptr;

use fmi_sys::fmi2::*;

use crate::driver::{FmuState, Instantiation, Slave};
use fmi2_export::state::{Function, State, TABLE};
use fmi2_export::Fmi2Functions;
use fmi2_export::{Causality, Initial, Model, Value, Variability, Variable};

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

/// The states in which the standard's table allows fmi2SetXxx, in the
/// order of the per-state choices of [`ProbeVariables`].
const SET_STATES: [State; 3] = [
    State::Instantiated,
    State::InitializationMode,
    State::StepComplete,
];

/// A value reference with the value a set probe writes.
#[derive(Debug, Clone, PartialEq)]
pub struct SetProbe<T> {
    /// The variable's value reference.
    pub vr: u32,
    /// The variable's name (for messages).
    pub name: &'static str,
    /// Its start value (the getter applied to `M::default()`), moved inside
    /// `min`/`max` if it is outside.
    pub value: T,
}

/// The variables the fmi2GetXxx/fmi2SetXxx probes use for one model, picked
/// from `M::info().variables` by [`ProbeVariables::pick`].
///
/// Gets: an output of the type if the model has one, else any variable of
/// the type; for Real, `time` (vr 0) when there is no Real output. Sets, one
/// choice per state the table allows them in ([`State::Instantiated`],
/// [`State::InitializationMode`], [`State::StepComplete`]), among parameters
/// and inputs with a setter whose causality and variability allow the set
/// in that state (FMI 2.0 section 4.2.4, footnotes 1, 3 and 6 of the
/// table): in Instantiated a non-constant variable with `initial` exact or
/// approx (a parameter), else an input; in InitializationMode an input,
/// else a non-constant variable with `initial` exact; in StepComplete an
/// input, else a tunable parameter. In the states where the table forbids
/// the set, the first of these choices is used, so the refusal can only
/// come from the state.
///
/// A typed probe falls back to an empty array only where no variable fits:
/// the model has no variable of that type (every get and set of the type),
/// or none of its variables of that type may be set in that state (e.g.
/// only a fixed String parameter, which StepComplete does not allow).
#[derive(Debug, Clone, PartialEq)]
pub struct ProbeVariables {
    /// fmi2GetReal.
    pub get_real: (u32, &'static str),
    /// fmi2GetInteger.
    pub get_integer: Option<(u32, &'static str)>,
    /// fmi2GetBoolean.
    pub get_boolean: Option<(u32, &'static str)>,
    /// fmi2GetString.
    pub get_string: Option<(u32, &'static str)>,
    /// fmi2SetReal per state of Instantiated, InitializationMode, StepComplete.
    pub set_real: [Option<SetProbe<f64>>; 3],
    /// fmi2SetInteger, likewise.
    pub set_integer: [Option<SetProbe<i32>>; 3],
    /// fmi2SetBoolean, likewise.
    pub set_boolean: [Option<SetProbe<bool>>; 3],
    /// fmi2SetString, likewise.
    pub set_string: [Option<SetProbe<String>>; 3],
}

/// Whether the standard lets the environment set `v` in `state` (one of
/// [`SET_STATES`]), for the parameters and inputs the probes use.
fn settable_in<M>(v: &Variable<M>, state: State) -> bool {
    if v.variability == Variability::Constant || !v.value.has_setter() {
        return false;
    }
    let exact = v.effective_initial() == Some(Initial::Exact);
    match (v.causality, state) {
        (Causality::Input, _) => true,
        (Causality::Parameter, State::Instantiated) => {
            matches!(
                v.effective_initial(),
                Some(Initial::Exact | Initial::Approx)
            )
        }
        (Causality::Parameter, State::InitializationMode) => exact,
        (Causality::Parameter, State::StepComplete) => v.variability == Variability::Tunable,
        _ => false,
    }
}

/// The preferred variable of `vars` that `pick` accepts and that may be set
/// in `state`: parameters first in Instantiated, inputs first elsewhere.
fn choose<M, T>(
    vars: &'static [Variable<M>],
    state: State,
    pick: impl Fn(&Variable<M>) -> Option<T>,
) -> Option<SetProbe<T>> {
    let first = if state == State::Instantiated {
        Causality::Parameter
    } else {
        Causality::Input
    };
    let candidates = || {
        vars.iter()
            .enumerate()
            .filter(|(_, v)| settable_in(*v, state))
            .filter_map(|(i, v)| {
                pick(v).map(|value| {
                    (
                        v.causality,
                        SetProbe {
                            vr: i as u32 + 1,
                            name: v.name,
                            value,
                        },
                    )
                })
            })
    };
    candidates()
        .find(|(c, _)| *c == first)
        .or_else(|| candidates().next())
        .map(|(_, p)| p)
}

/// A variable of `vars` that `is_type` accepts for a get: an output if there
/// is one.
fn readable<M>(
    vars: &'static [Variable<M>],
    is_type: impl Fn(&Value<M>) -> bool,
) -> Option<(u32, &'static str)> {
    let of_type = || {
        vars.iter()
            .enumerate()
            .filter(|(_, v)| is_type(&v.value))
            .map(|(i, v)| (v.causality, (i as u32 + 1, v.name)))
    };
    of_type()
        .find(|(c, _)| *c == Causality::Output)
        .or_else(|| of_type().next())
        .map(|(_, p)| p)
}

impl ProbeVariables {
    /// Picks the probe variables of `M` (see the type's documentation).
    pub fn pick<M: Model>() -> Self {
        let vars = M::info().variables;
        let start = M::default();
        Self {
            get_real: vars
                .iter()
                .position(|v| {
                    v.causality == Causality::Output && matches!(v.value, Value::Real { .. })
                })
                .map_or((0, "time"), |i| (i as u32 + 1, vars[i].name)),
            get_integer: readable(vars, |v| matches!(v, Value::Integer { .. })),
            get_boolean: readable(vars, |v| matches!(v, Value::Boolean { .. })),
            get_string: readable(vars, |v| matches!(v, Value::String { .. })),
            set_real: SET_STATES.map(|state| {
                choose(vars, state, |v| match &v.value {
                    Value::Real { min, max, get, .. } => {
                        let x = get.read(&start);
                        let x = if x.is_finite() { x } else { 0.0 };
                        Some(x.max(min.unwrap_or(f64::MIN)).min(max.unwrap_or(f64::MAX)))
                    }
                    _ => None,
                })
            }),
            set_integer: SET_STATES.map(|state| {
                choose(vars, state, |v| match &v.value {
                    Value::Integer { min, max, get, .. } => Some(
                        get(&start)
                            .max(min.unwrap_or(i32::MIN))
                            .min(max.unwrap_or(i32::MAX)),
                    ),
                    _ => None,
                })
            }),
            set_boolean: SET_STATES.map(|state| {
                choose(vars, state, |v| match &v.value {
                    Value::Boolean { get, .. } => Some(get(&start)),
                    _ => None,
                })
            }),
            set_string: SET_STATES.map(|state| {
                choose(vars, state, |v| match &v.value {
                    Value::String { get, .. } => Some(get(&start).to_owned()),
                    _ => None,
                })
            }),
        }
    }
}

/// The set probe for `state`: its own choice where the table allows the
/// set, else the first choice of any state.
fn for_state<T>(choices: &[Option<SetProbe<T>>; 3], state: State) -> Option<&SetProbe<T>> {
    match SET_STATES.iter().position(|s| *s == state) {
        Some(k) => choices[k].as_ref(),
        None => choices.iter().flatten().next(),
    }
}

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

/// Calls `function` once on `s`, which is in state `at`, with valid arguments;
/// `t` is the current communication point, `blob` a serialized state of
/// this FMU, `vars` the model's probe variables.
fn probe(
    s: &mut Slave<'_>,
    function: Function,
    at: State,
    t: f64,
    step: f64,
    blob: &[u8],
    vars: &ProbeVariables,
) -> fmi2Status {
    let one = |p: Option<(u32, &'static str)>| p.map(|(vr, _)| vr).into_iter().collect::<Vec<_>>();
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
        Function::GetReal => s.get_real(&[vars.get_real.0], &mut [0.0]),
        Function::GetInteger => {
            let vrs = one(vars.get_integer);
            s.get_integer(&vrs, &mut vec![0; vrs.len()])
        }
        Function::GetBoolean => {
            let vrs = one(vars.get_boolean);
            s.get_boolean(&vrs, &mut vec![0; vrs.len()])
        }
        Function::GetString => s.get_string(&one(vars.get_string)).0,
        Function::SetReal => match for_state(&vars.set_real, at) {
            Some(p) => s.set_real(&[p.vr], &[p.value]),
            None => s.set_real(&[], &[]),
        },
        Function::SetInteger => match for_state(&vars.set_integer, at) {
            Some(p) => s.set_integer(&[p.vr], &[p.value]),
            None => s.set_integer(&[], &[]),
        },
        Function::SetBoolean => match for_state(&vars.set_boolean, at) {
            Some(p) => s.set_boolean(&[p.vr], &[fmi2Boolean::from(p.value)]),
            None => s.set_boolean(&[], &[]),
        },
        Function::SetString => match for_state(&vars.set_string, at) {
            Some(p) => s.set_string(&[p.vr], &[p.value.as_str()]),
            None => s.set_string(&[], &[]),
        },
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

/// Runs the whole check on `f`, the C ABI of an FMU made with this layer
/// for the model `M` (its GUID is [`fmi2_export::guid::<M>()`](fmi2_export::guid), its
/// probe variables [`ProbeVariables::pick::<M>()`](ProbeVariables::pick)).
/// `step` is a step size the model accepts from t = 0. Returns the number of
/// checks passed, or every failure.
pub fn check_call_sequence<M: Model>(f: &Fmi2Functions, step: f64) -> Result<usize, Vec<String>> {
    let guid = fmi2_export::guid::<M>();
    let guid = guid.as_str();
    let vars = ProbeVariables::pick::<M>();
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
            let status = probe(&mut s, function, state, t, step, &blob, &vars);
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
