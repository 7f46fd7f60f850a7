//! A small master for tests: [`Slave`] drives one instance through an
//! [`Fmi2Functions`] table (linked or loaded), with a logger that records
//! every message. Slice-based, so a test can call the step path without
//! allocating.

use std::ffi::{c_char, c_void, CStr, CString};
use std::ptr;
use std::sync::Mutex;

use fmi_sys::fmi2::*;

use fmi2_export::Fmi2Functions;

/// One message received by the logger callback.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct LogRecord {
    /// `instanceName` as passed.
    pub instance: String,
    /// `status` as passed.
    pub status: fmi2Status,
    /// `category` as passed.
    pub category: String,
    /// The formatted message.
    pub message: String,
}

unsafe extern "C" {
    /// The variadic logger of `csrc/capture_logger.c`.
    fn rfmi_capture_logger(
        env: fmi2ComponentEnvironment,
        instance: fmi2String,
        status: fmi2Status,
        category: fmi2String,
        format: fmi2String,
        ...
    );
}

/// What `componentEnvironment` points to: the sink the C shim calls (must
/// stay the first field) and the recorded messages.
#[repr(C)]
struct Capture {
    sink:
        unsafe extern "C" fn(*mut c_void, *const c_char, fmi2Status, *const c_char, *const c_char),
    records: Mutex<Vec<LogRecord>>,
}

/// A C string argument as Rust text ("" for NULL).
///
/// # Safety
/// `s` is NULL or NUL-terminated.
unsafe fn lossy(s: *const c_char) -> String {
    if s.is_null() {
        String::new()
    } else {
        // SAFETY: non-NULL and NUL-terminated per the contract.
        unsafe { CStr::from_ptr(s) }.to_string_lossy().into_owned()
    }
}

/// Records one message; called by the C shim.
unsafe extern "C" fn sink(
    env: *mut c_void,
    instance: *const c_char,
    status: fmi2Status,
    category: *const c_char,
    message: *const c_char,
) {
    let _ = std::panic::catch_unwind(|| {
        // SAFETY: `env` is the `Capture` of the slave that passed it as
        // componentEnvironment (alive while its instance lives), and the
        // strings are NUL-terminated per the fmi2CallbackLogger contract.
        let (capture, record) = unsafe {
            (
                &*env.cast::<Capture>(),
                LogRecord {
                    instance: lossy(instance),
                    status,
                    category: lossy(category),
                    message: lossy(message),
                },
            )
        };
        if let Ok(mut records) = capture.records.lock() {
            records.push(record);
        }
    });
}

/// An `fmi2FMUstate` handed out by an FMU (or NULL). Only the FMU makes
/// non-NULL ones, so the safe methods of [`Slave`] cannot pass a wild pointer.
#[derive(Debug, PartialEq, Eq)]
pub struct FmuState(fmi2FMUstate);

impl FmuState {
    /// No state: fmi2GetFMUstate and fmi2DeSerializeFMUstate allocate one.
    pub fn null() -> Self {
        Self(ptr::null_mut())
    }

    /// Wraps a raw pointer, e.g. to test how an FMU treats a foreign one.
    ///
    /// # Safety
    /// Passing it to the FMU must be acceptable to the caller: the FMU reads
    /// the first 16 bytes behind a non-NULL pointer to recognise it.
    pub unsafe fn from_raw(state: fmi2FMUstate) -> Self {
        Self(state)
    }

    /// The raw pointer.
    pub fn as_raw(&self) -> fmi2FMUstate {
        self.0
    }

    /// Whether no state is held.
    pub fn is_null(&self) -> bool {
        self.0.is_null()
    }
}

/// How to call fmi2Instantiate (for tests of its argument checks).
#[derive(Debug, Clone)]
pub struct Instantiation<'a> {
    /// `instanceName` (`None`: NULL).
    pub name: Option<&'a str>,
    /// `fmuType`.
    pub fmu_type: fmi2Type,
    /// `fmuGUID` (`None`: NULL).
    pub guid: Option<&'a str>,
    /// `fmuResourceLocation` (`None`: NULL).
    pub resource_location: Option<&'a str>,
    /// Pass `functions` = NULL.
    pub null_callbacks: bool,
    /// Pass a NULL `logger` in the callbacks.
    pub null_logger: bool,
    /// `loggingOn`.
    pub logging_on: bool,
}

impl<'a> Instantiation<'a> {
    /// A correct Co-Simulation instantiation with a resource location.
    pub fn new(name: &'a str, guid: &'a str, logging_on: bool) -> Self {
        Self {
            name: Some(name),
            fmu_type: fmi2Type_fmi2CoSimulation,
            guid: Some(guid),
            resource_location: Some("file:///nonexistent/resources"),
            null_callbacks: false,
            null_logger: false,
            logging_on,
        }
    }
}

/// One FMU instance driven through a function table.
pub struct Slave<'f> {
    f: &'f Fmi2Functions,
    c: fmi2Component,
    // Both boxes must outlive the instance: the FMU keeps pointers to them.
    capture: Box<Capture>,
    _callbacks: Box<fmi2CallbackFunctions>,
}

// SAFETY: FMI 2.0 lets an instance move between threads as long as it is
// not called concurrently; every method takes `&mut self`, and the capture
// is behind a Mutex.
unsafe impl Send for Slave<'_> {}

/// Unwraps a table entry (every entry is `Some` in tables of this crate).
macro_rules! call {
    ($self:ident . $field:ident ( $($arg:expr),* )) => {{
        let f = $self.f.$field.expect(concat!(stringify!($field), " is missing from the table"));
        // SAFETY: the table holds this FMU's function with the fmi-sys
        // signature; the arguments follow the FMI 2.0 contract (valid
        // component, arrays of the stated lengths, NUL-terminated strings).
        unsafe { f($($arg),*) }
    }};
}

impl<'f> Slave<'f> {
    /// fmi2Instantiate with the given arguments; on NULL, the messages logged.
    pub fn instantiate(
        f: &'f Fmi2Functions,
        how: &Instantiation<'_>,
    ) -> Result<Self, Vec<LogRecord>> {
        let capture = Box::new(Capture {
            sink,
            records: Mutex::new(Vec::new()),
        });
        let logger: fmi2CallbackLogger = if how.null_logger {
            None
        } else {
            Some(rfmi_capture_logger)
        };
        let callbacks = Box::new(fmi2CallbackFunctions {
            logger,
            allocateMemory: None,
            freeMemory: None,
            stepFinished: None,
            componentEnvironment: ptr::from_ref::<Capture>(&capture).cast_mut().cast(),
        });
        let c_string =
            |s: Option<&str>| s.map(|s| CString::new(s).expect("no NUL in test strings"));
        let (name, guid, resources) = (
            c_string(how.name),
            c_string(how.guid),
            c_string(how.resource_location),
        );
        let as_ptr = |s: &Option<CString>| s.as_ref().map_or(ptr::null(), |s| s.as_ptr());
        let functions: *const fmi2CallbackFunctions = if how.null_callbacks {
            ptr::null()
        } else {
            ptr::from_ref(&*callbacks)
        };
        let instantiate = f
            .instantiate
            .expect("instantiate is missing from the table");
        // SAFETY: valid strings or NULL, and callbacks that outlive the
        // instance (both boxes move into the Slave).
        let c = unsafe {
            instantiate(
                as_ptr(&name),
                how.fmu_type,
                as_ptr(&guid),
                as_ptr(&resources),
                functions,
                0,
                i32::from(how.logging_on),
            )
        };
        if c.is_null() {
            return Err(capture
                .records
                .lock()
                .map(|r| r.clone())
                .unwrap_or_default());
        }
        Ok(Self {
            f,
            c,
            capture,
            _callbacks: callbacks,
        })
    }

    /// A correct instantiation named `name`.
    pub fn new(
        f: &'f Fmi2Functions,
        name: &str,
        guid: &str,
        logging_on: bool,
    ) -> Result<Self, Vec<LogRecord>> {
        Self::instantiate(f, &Instantiation::new(name, guid, logging_on))
    }

    /// The raw component, for calls this driver does not wrap.
    pub fn component(&self) -> fmi2Component {
        self.c
    }

    /// The table this slave is driven through.
    pub fn functions(&self) -> &'f Fmi2Functions {
        self.f
    }

    /// A copy of every message logged so far.
    pub fn messages(&self) -> Vec<LogRecord> {
        self.capture
            .records
            .lock()
            .map(|r| r.clone())
            .unwrap_or_default()
    }

    /// Removes and returns the messages logged so far.
    pub fn take_messages(&mut self) -> Vec<LogRecord> {
        self.capture
            .records
            .lock()
            .map(|mut r| std::mem::take(&mut *r))
            .unwrap_or_default()
    }

    /// Removes the messages logged so far and returns the texts of those
    /// under `category`, in order.
    pub fn take_messages_in(&mut self, category: &str) -> Vec<String> {
        self.take_messages()
            .into_iter()
            .filter(|m| m.category == category)
            .map(|m| m.message)
            .collect()
    }

    /// fmi2SetDebugLogging.
    pub fn set_debug_logging(&mut self, on: bool, categories: &[&str]) -> fmi2Status {
        let owned: Vec<CString> = categories
            .iter()
            .map(|c| CString::new(*c).expect("no NUL"))
            .collect();
        let ptrs: Vec<fmi2String> = owned.iter().map(|c| c.as_ptr()).collect();
        call!(self.set_debug_logging(self.c, i32::from(on), ptrs.len(), ptrs.as_ptr()))
    }

    /// fmi2SetupExperiment without tolerance.
    pub fn setup_experiment(&mut self, start: f64, stop: Option<f64>) -> fmi2Status {
        call!(self.setup_experiment(
            self.c,
            0,
            0.0,
            start,
            i32::from(stop.is_some()),
            stop.unwrap_or(0.0)
        ))
    }

    /// fmi2EnterInitializationMode.
    pub fn enter_initialization_mode(&mut self) -> fmi2Status {
        call!(self.enter_initialization_mode(self.c))
    }

    /// fmi2ExitInitializationMode.
    pub fn exit_initialization_mode(&mut self) -> fmi2Status {
        call!(self.exit_initialization_mode(self.c))
    }

    /// SetupExperiment(start, stop), Enter- and ExitInitializationMode;
    /// returns the worst status.
    pub fn initialize(&mut self, start: f64, stop: Option<f64>) -> fmi2Status {
        let a = self.setup_experiment(start, stop);
        let b = self.enter_initialization_mode();
        let c = self.exit_initialization_mode();
        a.max(b).max(c)
    }

    /// fmi2Terminate.
    pub fn terminate(&mut self) -> fmi2Status {
        call!(self.terminate(self.c))
    }

    /// fmi2Reset.
    pub fn reset(&mut self) -> fmi2Status {
        call!(self.reset(self.c))
    }

    /// fmi2DoStep.
    pub fn do_step(&mut self, t: f64, h: f64) -> fmi2Status {
        call!(self.do_step(self.c, t, h, 0))
    }

    /// fmi2CancelStep.
    pub fn cancel_step(&mut self) -> fmi2Status {
        call!(self.cancel_step(self.c))
    }

    /// fmi2GetReal into `out` (same length as `vrs`).
    pub fn get_real(&mut self, vrs: &[u32], out: &mut [f64]) -> fmi2Status {
        assert_eq!(vrs.len(), out.len());
        call!(self.get_real(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()))
    }

    /// fmi2SetReal.
    pub fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> fmi2Status {
        assert_eq!(vrs.len(), values.len());
        call!(self.set_real(self.c, vrs.as_ptr(), vrs.len(), values.as_ptr()))
    }

    /// fmi2GetInteger.
    pub fn get_integer(&mut self, vrs: &[u32], out: &mut [i32]) -> fmi2Status {
        assert_eq!(vrs.len(), out.len());
        call!(self.get_integer(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()))
    }

    /// fmi2SetInteger.
    pub fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> fmi2Status {
        assert_eq!(vrs.len(), values.len());
        call!(self.set_integer(self.c, vrs.as_ptr(), vrs.len(), values.as_ptr()))
    }

    /// fmi2GetBoolean (fmi2Boolean values).
    pub fn get_boolean(&mut self, vrs: &[u32], out: &mut [fmi2Boolean]) -> fmi2Status {
        assert_eq!(vrs.len(), out.len());
        call!(self.get_boolean(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()))
    }

    /// fmi2SetBoolean (fmi2Boolean values).
    pub fn set_boolean(&mut self, vrs: &[u32], values: &[fmi2Boolean]) -> fmi2Status {
        assert_eq!(vrs.len(), values.len());
        call!(self.set_boolean(self.c, vrs.as_ptr(), vrs.len(), values.as_ptr()))
    }

    /// fmi2GetString, copied out.
    pub fn get_string(&mut self, vrs: &[u32]) -> (fmi2Status, Vec<String>) {
        let mut out = vec![ptr::null(); vrs.len()];
        let status = call!(self.get_string(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()));
        let texts = if status < fmi2Status_fmi2Error {
            // SAFETY: on success each pointer is a NUL-terminated string valid
            // until the next call on this instance.
            out.iter().map(|&p| unsafe { lossy(p) }).collect()
        } else {
            Vec::new()
        };
        (status, texts)
    }

    /// fmi2SetString.
    pub fn set_string(&mut self, vrs: &[u32], values: &[&str]) -> fmi2Status {
        assert_eq!(vrs.len(), values.len());
        let owned: Vec<CString> = values
            .iter()
            .map(|c| CString::new(*c).expect("no NUL"))
            .collect();
        let ptrs: Vec<fmi2String> = owned.iter().map(|c| c.as_ptr()).collect();
        call!(self.set_string(self.c, vrs.as_ptr(), vrs.len(), ptrs.as_ptr()))
    }

    /// One Real value, asserting success.
    pub fn real(&mut self, vr: u32) -> f64 {
        let mut x = [f64::NAN];
        assert_eq!(
            self.get_real(&[vr], &mut x),
            fmi2Status_fmi2OK,
            "fmi2GetReal({vr})"
        );
        x[0]
    }

    /// One Integer value, asserting success.
    pub fn integer(&mut self, vr: u32) -> i32 {
        let mut x = [0];
        assert_eq!(
            self.get_integer(&[vr], &mut x),
            fmi2Status_fmi2OK,
            "fmi2GetInteger({vr})"
        );
        x[0]
    }

    /// fmi2GetFMUstate into `state` (NULL for a new one, or one to reuse).
    pub fn get_fmu_state(&mut self, state: &mut FmuState) -> fmi2Status {
        call!(self.get_fmu_state(self.c, &mut state.0))
    }

    /// fmi2SetFMUstate.
    pub fn set_fmu_state(&mut self, state: &FmuState) -> fmi2Status {
        call!(self.set_fmu_state(self.c, state.0))
    }

    /// fmi2FreeFMUstate (sets `*state` to NULL on success).
    pub fn free_fmu_state(&mut self, state: &mut FmuState) -> fmi2Status {
        call!(self.free_fmu_state(self.c, &mut state.0))
    }

    /// fmi2SerializedFMUstateSize then fmi2SerializeFMUstate.
    pub fn serialize_fmu_state(&mut self, state: &FmuState) -> (fmi2Status, Vec<u8>) {
        let mut size = 0usize;
        let status = call!(self.serialized_fmu_state_size(self.c, state.0, &mut size));
        if status >= fmi2Status_fmi2Error {
            return (status, Vec::new());
        }
        let mut bytes = vec![0u8; size];
        let status =
            call!(self.serialize_fmu_state(self.c, state.0, bytes.as_mut_ptr().cast(), size));
        (status, bytes)
    }

    /// fmi2DeSerializeFMUstate into `state` (NULL for a new one).
    pub fn de_serialize_fmu_state(&mut self, bytes: &[u8], state: &mut FmuState) -> fmi2Status {
        call!(self.de_serialize_fmu_state(self.c, bytes.as_ptr().cast(), bytes.len(), &mut state.0))
    }

    /// fmi2GetStatus.
    pub fn get_status(&mut self, kind: fmi2StatusKind) -> (fmi2Status, fmi2Status) {
        let mut v = fmi2Status_fmi2Fatal;
        let s = call!(self.get_status(self.c, kind, &mut v));
        (s, v)
    }

    /// fmi2GetRealStatus.
    pub fn get_real_status(&mut self, kind: fmi2StatusKind) -> (fmi2Status, f64) {
        let mut v = f64::NAN;
        let s = call!(self.get_real_status(self.c, kind, &mut v));
        (s, v)
    }

    /// fmi2GetIntegerStatus.
    pub fn get_integer_status(&mut self, kind: fmi2StatusKind) -> (fmi2Status, i32) {
        let mut v = 0;
        let s = call!(self.get_integer_status(self.c, kind, &mut v));
        (s, v)
    }

    /// fmi2GetBooleanStatus.
    pub fn get_boolean_status(&mut self, kind: fmi2StatusKind) -> (fmi2Status, fmi2Boolean) {
        let mut v = 0;
        let s = call!(self.get_boolean_status(self.c, kind, &mut v));
        (s, v)
    }

    /// fmi2GetStringStatus (status only).
    pub fn get_string_status(&mut self, kind: fmi2StatusKind) -> fmi2Status {
        let mut v: fmi2String = ptr::null();
        call!(self.get_string_status(self.c, kind, &mut v))
    }

    /// fmi2GetDirectionalDerivative with no unknowns and knowns.
    pub fn get_directional_derivative_empty(&mut self) -> fmi2Status {
        call!(self.get_directional_derivative(
            self.c,
            ptr::null(),
            0,
            ptr::null(),
            0,
            ptr::null(),
            ptr::null_mut()
        ))
    }

    /// fmi2SetRealInputDerivatives with no values.
    pub fn set_real_input_derivatives_empty(&mut self) -> fmi2Status {
        call!(self.set_real_input_derivatives(self.c, ptr::null(), 0, ptr::null(), ptr::null()))
    }

    /// fmi2GetRealOutputDerivatives with no values.
    pub fn get_real_output_derivatives_empty(&mut self) -> fmi2Status {
        call!(self.get_real_output_derivatives(
            self.c,
            ptr::null(),
            0,
            ptr::null(),
            ptr::null_mut()
        ))
    }
}

impl Drop for Slave<'_> {
    fn drop(&mut self) {
        call!(self.free_instance(self.c));
    }
}
