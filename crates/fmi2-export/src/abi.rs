//! The C-ABI layer: one generic function per fmi2 function. The
//! [`export_fmi2!`](crate::export_fmi2) macro writes `extern "C"` forwarders
//! to these. Here and only here raw pointers are turned into references and
//! slices; every entry runs under `catch_unwind` (in `Instance::call`, or
//! locally where no instance exists yet), so no panic crosses the boundary.
//!
//! # Safety
//!
//! Every function is `unsafe`: the caller (the master) must pass pointers as
//! the FMI 2.0 standard prescribes (a component from this FMU's
//! fmi2Instantiate, arrays of the stated length, NUL-terminated strings).
//! NULL pointers are detected and refused with fmi2Error.

use std::ffi::{c_char, CStr};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::ptr;

use fmi_sys::fmi2::{
    fmi2Boolean, fmi2Byte, fmi2CallbackFunctions, fmi2Component, fmi2FMUstate, fmi2Integer,
    fmi2Real, fmi2Status, fmi2StatusKind, fmi2String, fmi2Type, fmi2Type_fmi2CoSimulation,
    fmi2ValueReference,
};

use crate::instance::{Incoming, Instance, Outcome, Outgoing, Setup, ERROR, OK};
use crate::logging::Callback;
use crate::model::Model;
use crate::state::Function;

/// Runs `work` on the instance behind `c`, or returns fmi2Error for NULL.
///
/// # Safety
/// `c` is NULL or a component returned by `instantiate::<M>` and not yet freed,
/// not used concurrently by another thread (FMI 2.0 forbids that).
unsafe fn with<M: Model>(
    c: fmi2Component,
    f: Function,
    work: impl FnOnce(&mut Instance<M>) -> Outcome,
) -> fmi2Status {
    if c.is_null() {
        return ERROR;
    }
    // SAFETY: by this function's contract `c` came from `Box::into_raw` of an
    // `Instance<M>` in `instantiate` and is exclusively ours for the call.
    let instance = unsafe { &mut *c.cast::<Instance<M>>() };
    instance.call(f, work)
}

/// Refuses NULL for `what` when `n` > 0 (FMI allows NULL arrays of length 0).
fn non_null<T>(p: *const T, n: usize, what: &str) -> Result<(), String> {
    if n > 0 && p.is_null() {
        Err(format!("{what} is a NULL pointer"))
    } else {
        Ok(())
    }
}

/// A slice from a C array, empty for `n == 0`.
///
/// # Safety
/// `p` points to `n` valid `T` (checked non-NULL when `n > 0`).
unsafe fn slice<'a, T>(p: *const T, n: usize) -> &'a [T] {
    if n == 0 {
        &[]
    } else {
        // SAFETY: the caller guarantees `n` readable elements at `p`.
        unsafe { std::slice::from_raw_parts(p, n) }
    }
}

/// A mutable slice from a C array, empty for `n == 0`.
///
/// # Safety
/// `p` points to `n` writable `T` (checked non-NULL when `n > 0`).
unsafe fn slice_mut<'a, T>(p: *mut T, n: usize) -> &'a mut [T] {
    if n == 0 {
        &mut []
    } else {
        // SAFETY: the caller guarantees `n` writable elements at `p`.
        unsafe { std::slice::from_raw_parts_mut(p, n) }
    }
}

/// A C string as `&str`, or `None` for NULL or non-UTF-8.
///
/// # Safety
/// `s` is NULL or a NUL-terminated string valid for `'a`.
unsafe fn text<'a>(s: *const c_char) -> Option<&'a str> {
    if s.is_null() {
        return None;
    }
    // SAFETY: non-NULL and NUL-terminated by the caller's contract.
    unsafe { CStr::from_ptr(s) }.to_str().ok()
}

/// `fmi2GetTypesPlatform`.
pub fn get_types_platform() -> *const c_char {
    fmi_sys::fmi2::fmi2TypesPlatform.as_ptr().cast()
}

/// `fmi2GetVersion`.
pub fn get_version() -> *const c_char {
    fmi_sys::fmi2::fmi2Version.as_ptr().cast()
}

/// `fmi2Instantiate`. Returns NULL (with a logged reason when a logger is
/// available) for a NULL or empty instance name, NULL callbacks, a type
/// other than Co-Simulation, a wrong GUID or an invalid declaration.
/// `fmuResourceLocation` may be NULL (this layer does not use resources).
///
/// # Safety
/// See the module documentation.
pub unsafe fn instantiate<M: Model>(
    instance_name: fmi2String,
    fmu_type: fmi2Type,
    guid: fmi2String,
    _resource_location: fmi2String,
    functions: *const fmi2CallbackFunctions,
    _visible: fmi2Boolean,
    logging_on: fmi2Boolean,
) -> fmi2Component {
    let made = catch_unwind(AssertUnwindSafe(|| {
        if functions.is_null() {
            return None;
        }
        // SAFETY: non-NULL, and the master passes a valid fmi2CallbackFunctions.
        let functions = unsafe { &*functions };
        let callback = Callback {
            logger: functions.logger,
            environment: functions.componentEnvironment,
        };
        // SAFETY: NULL or NUL-terminated strings from the master.
        let (name, guid) = unsafe { (text(instance_name), text(guid)) };
        let name = name.filter(|n| !n.is_empty());
        let log = |why: &str| {
            let logger = crate::logging::Logger::new(callback, name.unwrap_or("?"), &[], false);
            logger.error(format_args!("fmi2Instantiate: {why}"));
        };
        let Some(name) = name else {
            log("instanceName is NULL, empty or not UTF-8");
            return None;
        };
        let Some(guid) = guid else {
            log("fmuGUID is NULL or not UTF-8");
            return None;
        };
        Instance::<M>::new(Setup {
            callback,
            instance_name: name,
            guid,
            co_simulation: fmu_type == fmi2Type_fmi2CoSimulation,
            logging_on: logging_on != 0,
        })
    }));
    match made {
        Ok(Some(instance)) => Box::into_raw(instance).cast(),
        _ => ptr::null_mut(),
    }
}

/// `fmi2FreeInstance`. Frees even in a state the table does not allow
/// (Fatal): there is no status to report and leaking helps nobody; the
/// illegal call is logged.
///
/// # Safety
/// See the module documentation; `c` is not used afterwards.
pub unsafe fn free_instance<M: Model>(c: fmi2Component) {
    if c.is_null() {
        return;
    }
    // SAFETY: `c` came from `Box::into_raw` in `instantiate::<M>` and the
    // master hands it back exactly once.
    let instance = unsafe { Box::from_raw(c.cast::<Instance<M>>()) };
    let _ = catch_unwind(AssertUnwindSafe(move || {
        if !Function::FreeInstance.allowed_in(instance.state) {
            instance.log.error(format_args!(
                "fmi2FreeInstance: illegal call sequence in state {} (freed anyway)",
                instance.state
            ));
        }
        drop(instance);
    }));
}

/// `fmi2SetDebugLogging`.
///
/// # Safety
/// See the module documentation.
pub unsafe fn set_debug_logging<M: Model>(
    c: fmi2Component,
    on: fmi2Boolean,
    n: usize,
    categories: *const fmi2String,
) -> fmi2Status {
    // SAFETY: `c` per the module contract.
    unsafe {
        with::<M>(c, Function::SetDebugLogging, |i| {
            non_null(categories, n, "categories[]")?;
            // SAFETY: `n` category pointers at `categories`.
            let raw = slice(categories, n);
            let mut names = Vec::with_capacity(n);
            for &p in raw {
                // SAFETY: each entry is a NUL-terminated string or NULL.
                names.push(text(p).ok_or("a category is NULL or not UTF-8")?);
            }
            i.set_debug_logging(on != 0, &names)
        })
    }
}

/// `fmi2SetupExperiment` (a defined tolerance is checked, then not used).
///
/// # Safety
/// See the module documentation.
pub unsafe fn setup_experiment<M: Model>(
    c: fmi2Component,
    tolerance_defined: fmi2Boolean,
    tolerance: fmi2Real,
    start_time: fmi2Real,
    stop_time_defined: fmi2Boolean,
    stop_time: fmi2Real,
) -> fmi2Status {
    let tolerance = (tolerance_defined != 0).then_some(tolerance);
    let stop = (stop_time_defined != 0).then_some(stop_time);
    // SAFETY: `c` per the module contract.
    unsafe {
        with::<M>(c, Function::SetupExperiment, |i| {
            i.setup_experiment(tolerance, start_time, stop)
        })
    }
}

/// `fmi2EnterInitializationMode`.
///
/// # Safety
/// See the module documentation.
pub unsafe fn enter_initialization_mode<M: Model>(c: fmi2Component) -> fmi2Status {
    // SAFETY: `c` per the module contract.
    unsafe {
        with::<M>(c, Function::EnterInitializationMode, |i| {
            i.enter_initialization_mode()
        })
    }
}

/// `fmi2ExitInitializationMode`.
///
/// # Safety
/// See the module documentation.
pub unsafe fn exit_initialization_mode<M: Model>(c: fmi2Component) -> fmi2Status {
    // SAFETY: `c` per the module contract.
    unsafe {
        with::<M>(c, Function::ExitInitializationMode, |i| {
            i.exit_initialization_mode()
        })
    }
}

/// `fmi2Terminate`.
///
/// # Safety
/// See the module documentation.
pub unsafe fn terminate<M: Model>(c: fmi2Component) -> fmi2Status {
    // SAFETY: `c` per the module contract.
    unsafe { with::<M>(c, Function::Terminate, |i| i.terminate()) }
}

/// `fmi2Reset`.
///
/// # Safety
/// See the module documentation.
pub unsafe fn reset<M: Model>(c: fmi2Component) -> fmi2Status {
    // SAFETY: `c` per the module contract.
    unsafe { with::<M>(c, Function::Reset, |i| i.reset()) }
}

/// Shared body of the four value getters: NULL checks, then the read into
/// the slot `out` makes (called only after the checks).
///
/// # Safety
/// `vr` holds `nvr` references; `value` is the caller's output array.
unsafe fn get<'a, M: Model>(
    c: fmi2Component,
    f: Function,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const (),
    out: impl FnOnce() -> Outgoing<'a>,
) -> fmi2Status {
    // SAFETY: `c` per the module contract.
    unsafe {
        with::<M>(c, f, |i| {
            non_null(vr, nvr, "vr[]")?;
            non_null(value, nvr, "value[]")?;
            // SAFETY: `nvr` references at `vr`, checked non-NULL.
            i.get(slice(vr, nvr), out())
        })
    }
}

/// `fmi2GetReal`.
///
/// # Safety
/// See the module documentation.
pub unsafe fn get_real<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Real,
) -> fmi2Status {
    // SAFETY: `value` has `nvr` writable slots (checked non-NULL before use).
    unsafe {
        get::<M>(c, Function::GetReal, vr, nvr, value.cast(), || {
            Outgoing::Real(slice_mut(value, nvr))
        })
    }
}

/// `fmi2GetInteger`.
///
/// # Safety
/// See the module documentation.
pub unsafe fn get_integer<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Integer,
) -> fmi2Status {
    // SAFETY: `value` has `nvr` writable slots (checked non-NULL before use).
    unsafe {
        get::<M>(c, Function::GetInteger, vr, nvr, value.cast(), || {
            Outgoing::Integer(slice_mut(value, nvr))
        })
    }
}

/// `fmi2GetBoolean`.
///
/// # Safety
/// See the module documentation.
pub unsafe fn get_boolean<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    // SAFETY: `value` has `nvr` writable slots (checked non-NULL before use).
    unsafe {
        get::<M>(c, Function::GetBoolean, vr, nvr, value.cast(), || {
            Outgoing::Boolean(slice_mut(value, nvr))
        })
    }
}

/// `fmi2GetString`: the returned pointers stay valid until the next
/// fmi2GetString on this instance (or its reset/free).
///
/// # Safety
/// See the module documentation.
pub unsafe fn get_string<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2String,
) -> fmi2Status {
    // SAFETY: `c` per the module contract.
    unsafe {
        with::<M>(c, Function::GetString, |i| {
            non_null(vr, nvr, "vr[]")?;
            non_null(value, nvr, "value[]")?;
            // SAFETY: `nvr` references at `vr`, checked non-NULL.
            let status = i.get(slice(vr, nvr), Outgoing::String)?;
            // SAFETY: `nvr` writable slots at `value`, checked non-NULL.
            let out = slice_mut(value, nvr);
            for (o, s) in out.iter_mut().zip(&i.strings) {
                *o = s.as_ptr();
            }
            Ok(status)
        })
    }
}

/// Shared body of the four setters.
///
/// # Safety
/// `vr` and `value` hold `nvr` elements.
unsafe fn set<M: Model, T: Copy>(
    c: fmi2Component,
    f: Function,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const T,
    convert: impl Fn(T) -> Incoming<'static>,
) -> fmi2Status {
    // SAFETY: `c` per the module contract.
    unsafe {
        with::<M>(c, f, |i| {
            non_null(vr, nvr, "vr[]")?;
            non_null(value, nvr, "value[]")?;
            // SAFETY: `nvr` elements at both, checked non-NULL.
            let (vrs, values) = (slice(vr, nvr), slice(value, nvr));
            i.set(vrs, |k| convert(values[k]))
        })
    }
}

/// `fmi2SetReal`.
///
/// # Safety
/// See the module documentation.
pub unsafe fn set_real<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Real,
) -> fmi2Status {
    // SAFETY: `c` per the module contract.
    unsafe {
        with::<M>(c, Function::SetReal, |i| {
            non_null(vr, nvr, "vr[]")?;
            non_null(value, nvr, "value[]")?;
            // SAFETY: `nvr` elements at both, checked non-NULL.
            i.set_real(slice(vr, nvr), slice(value, nvr))
        })
    }
}

/// `fmi2SetInteger`.
///
/// # Safety
/// See the module documentation.
pub unsafe fn set_integer<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Integer,
) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe { set::<M, _>(c, Function::SetInteger, vr, nvr, value, Incoming::Integer) }
}

/// `fmi2SetBoolean` (any non-zero value is true).
///
/// # Safety
/// See the module documentation.
pub unsafe fn set_boolean<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Boolean,
) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        set::<M, _>(c, Function::SetBoolean, vr, nvr, value, |b| {
            Incoming::Boolean(b != 0)
        })
    }
}

/// `fmi2SetString`.
///
/// # Safety
/// See the module documentation; each string is NULL (refused) or
/// NUL-terminated and valid for the duration of the call.
pub unsafe fn set_string<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2String,
) -> fmi2Status {
    // SAFETY: forwarded contract; the `'static` lifetime of the borrowed
    // strings is confined to this call (setters copy what they keep).
    unsafe {
        set::<M, _>(c, Function::SetString, vr, nvr, value, |s: fmi2String| {
            Incoming::String((!s.is_null()).then(|| CStr::from_ptr(s)))
        })
    }
}

/// `fmi2GetFMUstate`: a new state, or the one `*FMUstate` holds if it is a
/// live state of this instance (overwritten). Handles are checked against
/// the instance's registry, never dereferenced.
///
/// # Safety
/// See the module documentation.
pub unsafe fn get_fmu_state<M: Model>(c: fmi2Component, state: *mut fmi2FMUstate) -> fmi2Status {
    // SAFETY: `c` per the module contract.
    unsafe {
        with::<M>(c, Function::GetFMUstate, |i| {
            non_null(state, 1, "FMUstate")?;
            // SAFETY: `state` checked non-NULL; it is the master's variable.
            *state = i.get_fmu_state(*state)?;
            Ok(OK)
        })
    }
}

/// `fmi2SetFMUstate`.
///
/// # Safety
/// See the module documentation.
pub unsafe fn set_fmu_state<M: Model>(c: fmi2Component, state: fmi2FMUstate) -> fmi2Status {
    // SAFETY: `c` per the module contract.
    unsafe { with::<M>(c, Function::SetFMUstate, |i| i.set_fmu_state(state)) }
}

/// `fmi2FreeFMUstate` (a NULL `*FMUstate` is a no-op; `*FMUstate` is set to
/// NULL once freed).
///
/// # Safety
/// See the module documentation.
pub unsafe fn free_fmu_state<M: Model>(c: fmi2Component, state: *mut fmi2FMUstate) -> fmi2Status {
    // SAFETY: `c` per the module contract.
    unsafe {
        with::<M>(c, Function::FreeFMUstate, |i| {
            non_null(state, 1, "FMUstate")?;
            // SAFETY: `state` checked non-NULL.
            let s = *state;
            if s.is_null() {
                return Ok(OK);
            }
            i.free_fmu_state(s)?;
            // SAFETY: as above.
            *state = ptr::null_mut();
            Ok(OK)
        })
    }
}

/// `fmi2SerializedFMUstateSize`.
///
/// # Safety
/// See the module documentation.
pub unsafe fn serialized_fmu_state_size<M: Model>(
    c: fmi2Component,
    state: fmi2FMUstate,
    size: *mut usize,
) -> fmi2Status {
    // SAFETY: `c` per the module contract.
    unsafe {
        with::<M>(c, Function::SerializedFMUstateSize, |i| {
            non_null(size, 1, "size")?;
            // SAFETY: `size` checked non-NULL.
            *size = i.serialize(state)?.len();
            Ok(OK)
        })
    }
}

/// `fmi2SerializeFMUstate`: `size` must be what fmi2SerializedFMUstateSize returned.
///
/// # Safety
/// See the module documentation; `bytes` has `size` writable bytes.
pub unsafe fn serialize_fmu_state<M: Model>(
    c: fmi2Component,
    state: fmi2FMUstate,
    bytes: *mut fmi2Byte,
    size: usize,
) -> fmi2Status {
    // SAFETY: `c` per the module contract.
    unsafe {
        with::<M>(c, Function::SerializeFMUstate, |i| {
            non_null(bytes, 1, "serializedState")?;
            let blob = i.serialize(state)?;
            if blob.len() != size {
                return Err(format!(
                    "size is {size}, the serialized state has {} bytes",
                    blob.len()
                ));
            }
            // SAFETY: `size` writable bytes at `bytes`, checked non-NULL.
            slice_mut(bytes.cast::<u8>(), size).copy_from_slice(&blob);
            Ok(OK)
        })
    }
}

/// `fmi2DeSerializeFMUstate`: refuses foreign, corrupted, truncated and
/// implausible blobs (see `Instance::deserialize`).
///
/// # Safety
/// See the module documentation; `bytes` has `size` readable bytes.
pub unsafe fn de_serialize_fmu_state<M: Model>(
    c: fmi2Component,
    bytes: *const fmi2Byte,
    size: usize,
    state: *mut fmi2FMUstate,
) -> fmi2Status {
    // SAFETY: `c` per the module contract.
    unsafe {
        with::<M>(c, Function::DeSerializeFMUstate, |i| {
            non_null(bytes, 1, "serializedState")?;
            non_null(state, 1, "FMUstate")?;
            // SAFETY: `size` readable bytes at `bytes`, checked non-NULL.
            let blob = slice(bytes.cast::<u8>(), size);
            // SAFETY: `state` checked non-NULL; it is the master's variable.
            *state = i.deserialize(blob, *state)?;
            Ok(OK)
        })
    }
}

/// `fmi2GetDirectionalDerivative`: not provided (fmi2Error, logged).
///
/// # Safety
/// See the module documentation.
pub unsafe fn get_directional_derivative<M: Model>(c: fmi2Component) -> fmi2Status {
    // SAFETY: `c` per the module contract.
    unsafe {
        with::<M>(c, Function::GetDirectionalDerivative, |i| {
            i.unsupported("providesDirectionalDerivative=\"false\"")
        })
    }
}

/// `fmi2SetRealInputDerivatives`: not provided (fmi2Error, logged).
///
/// # Safety
/// See the module documentation.
pub unsafe fn set_real_input_derivatives<M: Model>(c: fmi2Component) -> fmi2Status {
    // SAFETY: `c` per the module contract.
    unsafe {
        with::<M>(c, Function::SetRealInputDerivatives, |i| {
            i.unsupported("canInterpolateInputs=\"false\"")
        })
    }
}

/// `fmi2GetRealOutputDerivatives`: not provided (fmi2Error, logged).
///
/// # Safety
/// See the module documentation.
pub unsafe fn get_real_output_derivatives<M: Model>(c: fmi2Component) -> fmi2Status {
    // SAFETY: `c` per the module contract.
    unsafe {
        with::<M>(c, Function::GetRealOutputDerivatives, |i| {
            i.unsupported("maxOutputDerivativeOrder=\"0\"")
        })
    }
}

/// `fmi2DoStep` (`noSetFMUStatePriorToCurrentPoint` needs no action).
///
/// # Safety
/// See the module documentation.
pub unsafe fn do_step<M: Model>(
    c: fmi2Component,
    t: fmi2Real,
    h: fmi2Real,
    _no_set_prior: fmi2Boolean,
) -> fmi2Status {
    // SAFETY: `c` per the module contract.
    unsafe { with::<M>(c, Function::DoStep, |i| i.do_step(t, h)) }
}

/// `fmi2CancelStep`: steps are synchronous, so there is never a pending step
/// (the table allows it only in StepInProgress; elsewhere fmi2Error, logged).
///
/// # Safety
/// See the module documentation.
pub unsafe fn cancel_step<M: Model>(c: fmi2Component) -> fmi2Status {
    // SAFETY: `c` per the module contract.
    unsafe {
        with::<M>(c, Function::CancelStep, |i| {
            i.unsupported("no asynchronous step is pending")
        })
    }
}

/// `fmi2GetStatus`.
///
/// # Safety
/// See the module documentation.
pub unsafe fn get_status<M: Model>(
    c: fmi2Component,
    kind: fmi2StatusKind,
    value: *mut fmi2Status,
) -> fmi2Status {
    // SAFETY: `c` per the module contract.
    unsafe {
        with::<M>(c, Function::GetStatus, |i| {
            non_null(value, 1, "value")?;
            // SAFETY: checked non-NULL.
            i.get_status(kind, &mut *value)
        })
    }
}

/// `fmi2GetRealStatus`.
///
/// # Safety
/// See the module documentation.
pub unsafe fn get_real_status<M: Model>(
    c: fmi2Component,
    kind: fmi2StatusKind,
    value: *mut fmi2Real,
) -> fmi2Status {
    // SAFETY: `c` per the module contract.
    unsafe {
        with::<M>(c, Function::GetRealStatus, |i| {
            non_null(value, 1, "value")?;
            // SAFETY: checked non-NULL.
            i.get_real_status(kind, &mut *value)
        })
    }
}

/// `fmi2GetIntegerStatus`: no integer status kind is defined (fmi2Discard).
///
/// # Safety
/// See the module documentation.
pub unsafe fn get_integer_status<M: Model>(
    c: fmi2Component,
    kind: fmi2StatusKind,
    value: *mut fmi2Integer,
) -> fmi2Status {
    // SAFETY: `c` per the module contract.
    unsafe {
        with::<M>(c, Function::GetIntegerStatus, |i| {
            non_null(value, 1, "value")?;
            Ok(i.undefined_status("fmi2GetIntegerStatus", kind))
        })
    }
}

/// `fmi2GetBooleanStatus`.
///
/// # Safety
/// See the module documentation.
pub unsafe fn get_boolean_status<M: Model>(
    c: fmi2Component,
    kind: fmi2StatusKind,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    // SAFETY: `c` per the module contract.
    unsafe {
        with::<M>(c, Function::GetBooleanStatus, |i| {
            non_null(value, 1, "value")?;
            // SAFETY: checked non-NULL.
            i.get_boolean_status(kind, &mut *value)
        })
    }
}

/// `fmi2GetStringStatus`: only `fmi2PendingStatus` is string-valued, and no
/// step is ever pending (fmi2Discard, `*value` = "").
///
/// # Safety
/// See the module documentation.
pub unsafe fn get_string_status<M: Model>(
    c: fmi2Component,
    kind: fmi2StatusKind,
    value: *mut fmi2String,
) -> fmi2Status {
    // SAFETY: `c` per the module contract.
    unsafe {
        with::<M>(c, Function::GetStringStatus, |i| {
            non_null(value, 1, "value")?;
            // SAFETY: checked non-NULL.
            *value = c"".as_ptr();
            Ok(i.undefined_status("fmi2GetStringStatus", kind))
        })
    }
}
