//! Export a Rust model as an FMI 2.0 Co-Simulation FMU through the C ABI.
//!
//! A model author writes the physics and one declaration ([`model`]): a
//! type implementing [`Model`] whose [`ModelInfo`] lists the variables with
//! their accessors. Everything FMI-generic is derived from it, once:
//!
//! - the C functions: [`export_fmi2!`] writes all fmi2 functions of the
//!   common and Co-Simulation API as thin forwarders to [`abi`];
//! - the calling-sequence rules: one table of allowed states per function
//!   ([`state::TABLE`]), checked on every call;
//! - value references (`time` is 0, variable *i* is *i* + 1), the
//!   causality/variability rules of fmi2SetXxx, limits, direct feedthrough;
//! - FMU state get/set/serialize ([`snapshot`]);
//! - modelDescription.xml ([`model_description_xml`]), the GUID
//!   ([`guid`]) and documentation/index.html ([`documentation_html`];
//!   [`documentation_page`] adds the licence texts, project, platforms and
//!   the connections of the system the model is made for);
//! - a build-script helper that exports only the `fmi2*` symbols ([`build`]).
//!
//! Behaviour worth knowing (see the modules for the details):
//! - Any fmi2Error puts the instance in the Error state (FMI 2.0 section
//!   2.1.3); after fmi2Fatal (a panic in the model) nothing but
//!   fmi2FreeInstance works.
//! - Errors are always logged; other messages only when their category is on
//!   ([`logging`]).
//! - Errors of [`Model::do_step`] are fmi2Error; a model that stops a step
//!   early at a consistent time ([`ModelError::stopped`], e.g. a work limit)
//!   makes it fmi2Discard: StepFailed, with fmi2LastSuccessfulTime telling
//!   where it stands.
//! - fmi2GetXxx and fmi2SetXxx read a compact table of the variables built
//!   once per instance from the declarations (accessors, limits, the states
//!   in which each may be set), not the declarations themselves; a value it
//!   refuses is explained from the declaration, which stays the reference
//!   (a test checks that both accept exactly the same values).
//! - No NaN or infinity leaves an instance under fmi2OK: fmi2GetReal refuses
//!   a non-finite value (fmi2Error naming the variable), and
//!   fmi2ExitInitializationMode and fmi2DoStep run [`Model::check`].
//! - FMU states live in a registry per instance: a handle is looked up there
//!   (by address, nothing behind it is read), and fmi2FreeInstance frees every
//!   state the master did not. A serialized state is checked after decoding
//!   against the rules of a state the FMU could have made ([`snapshot`]).
//!
//! What may not live here: anything about one particular model (that is the
//! FMU crate's), test-harness code (`fmi2-export-testing`, a dev-dependency,
//! so that no FMU binary carries it), and packaging (`fmi2-package`).
#![deny(unsafe_op_in_unsafe_fn)]
#![warn(missing_docs)]

pub mod abi;
mod access;
/// The build-script helper, [`fmi2_export_build`]'s: an FMU crate names
/// `fmi2-export-build` as its build-dependency rather than this crate, so
/// that the host builds no FMI headers for its build script.
pub mod build {
    pub use fmi2_export_build::export_only_fmi2_symbols;
}
pub mod declaration;
pub mod doc;
pub mod functions;
pub mod instance;
pub mod logging;
pub mod model;
mod plan;
pub mod snapshot;
pub mod state;
pub mod xml;

pub use declaration::{check_declaration, guid, value_reference, DeclarationError};
pub use doc::{
    check_connections, documentation_html, documentation_page, Connection, ConnectionError,
    Documentation,
};
pub use fmi_sys::fmi2;
pub use functions::Fmi2Functions;
pub use model::{
    Causality, DefaultExperiment, Initial, Log, Model, ModelError, ModelInfo, RealGet, RealSet,
    UnitDefinition, Value, Variability, Variable,
};
pub use snapshot::SnapshotError;
pub use xml::model_description_xml;

/// The example of README.md, compiled and run as a doctest.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
pub struct ReadmeExample;

/// Writes the FMI 2.0 Co-Simulation C API of a model.
///
/// `export_fmi2!(MyModel);` at the root of an FMU crate (a `cdylib`) writes
/// every fmi2 function as `#[no_mangle] pub unsafe extern "C"`, checks each
/// signature against fmi-sys's `fmi2XxxTYPE`, and adds
/// `pub static FMI2_FUNCTIONS: Fmi2Functions`, the table of those functions.
///
/// `export_fmi2!(MyModel, static NAME);` writes the same functions without
/// `#[no_mangle]` (so several models can live in one binary, e.g. a test)
/// and only the table `pub static NAME: Fmi2Functions`.
#[macro_export]
macro_rules! export_fmi2 {
    ($model:ty) => {
        $crate::__fmi2_forwarders!($model, [#[no_mangle]]);
        /// The fmi2 functions of this FMU, for driving its C ABI from Rust.
        pub static FMI2_FUNCTIONS: $crate::Fmi2Functions = $crate::__fmi2_table!();
    };
    ($model:ty, static $name:ident) => {
        /// The fmi2 functions of one exported model (not `#[no_mangle]`).
        pub static $name: $crate::Fmi2Functions = {
            $crate::__fmi2_forwarders!($model, []);
            $crate::__fmi2_table!()
        };
    };
}

/// The table of the forwarders written by [`__fmi2_forwarders!`].
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi2_table {
    () => {
        $crate::Fmi2Functions {
            get_types_platform: Some(fmi2GetTypesPlatform),
            get_version: Some(fmi2GetVersion),
            set_debug_logging: Some(fmi2SetDebugLogging),
            instantiate: Some(fmi2Instantiate),
            free_instance: Some(fmi2FreeInstance),
            setup_experiment: Some(fmi2SetupExperiment),
            enter_initialization_mode: Some(fmi2EnterInitializationMode),
            exit_initialization_mode: Some(fmi2ExitInitializationMode),
            terminate: Some(fmi2Terminate),
            reset: Some(fmi2Reset),
            get_real: Some(fmi2GetReal),
            get_integer: Some(fmi2GetInteger),
            get_boolean: Some(fmi2GetBoolean),
            get_string: Some(fmi2GetString),
            set_real: Some(fmi2SetReal),
            set_integer: Some(fmi2SetInteger),
            set_boolean: Some(fmi2SetBoolean),
            set_string: Some(fmi2SetString),
            get_fmu_state: Some(fmi2GetFMUstate),
            set_fmu_state: Some(fmi2SetFMUstate),
            free_fmu_state: Some(fmi2FreeFMUstate),
            serialized_fmu_state_size: Some(fmi2SerializedFMUstateSize),
            serialize_fmu_state: Some(fmi2SerializeFMUstate),
            de_serialize_fmu_state: Some(fmi2DeSerializeFMUstate),
            get_directional_derivative: Some(fmi2GetDirectionalDerivative),
            set_real_input_derivatives: Some(fmi2SetRealInputDerivatives),
            get_real_output_derivatives: Some(fmi2GetRealOutputDerivatives),
            do_step: Some(fmi2DoStep),
            cancel_step: Some(fmi2CancelStep),
            get_status: Some(fmi2GetStatus),
            get_real_status: Some(fmi2GetRealStatus),
            get_integer_status: Some(fmi2GetIntegerStatus),
            get_boolean_status: Some(fmi2GetBooleanStatus),
            get_string_status: Some(fmi2GetStringStatus),
            library: None,
        }
    };
}

/// Writes one forwarder per fmi2 function, each with the attributes given
/// (`#[no_mangle]` or none) and a compile-time signature check.
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi2_forwarders {
    ($model:ty, [$(#[$attr:meta])*]) => {
        $crate::__fmi2_forwarders!(@fn [$(#[$attr])*] fmi2GetTypesPlatformTYPE
            fn fmi2GetTypesPlatform() -> *const ::std::ffi::c_char {
                $crate::abi::get_types_platform()
            });
        $crate::__fmi2_forwarders!(@fn [$(#[$attr])*] fmi2GetVersionTYPE
            fn fmi2GetVersion() -> *const ::std::ffi::c_char {
                $crate::abi::get_version()
            });
        $crate::__fmi2_forwarders!(@fn [$(#[$attr])*] fmi2SetDebugLoggingTYPE
            fn fmi2SetDebugLogging(c: $crate::fmi2::fmi2Component, on: $crate::fmi2::fmi2Boolean, n: usize,
                categories: *const $crate::fmi2::fmi2String) -> $crate::fmi2::fmi2Status {
                $crate::abi::set_debug_logging::<$model>(c, on, n, categories)
            });
        $crate::__fmi2_forwarders!(@fn [$(#[$attr])*] fmi2InstantiateTYPE
            fn fmi2Instantiate(name: $crate::fmi2::fmi2String, kind: $crate::fmi2::fmi2Type,
                guid: $crate::fmi2::fmi2String, resources: $crate::fmi2::fmi2String,
                functions: *const $crate::fmi2::fmi2CallbackFunctions, visible: $crate::fmi2::fmi2Boolean,
                logging_on: $crate::fmi2::fmi2Boolean) -> $crate::fmi2::fmi2Component {
                $crate::abi::instantiate::<$model>(name, kind, guid, resources, functions, visible, logging_on)
            });
        $crate::__fmi2_forwarders!(@fn [$(#[$attr])*] fmi2FreeInstanceTYPE
            fn fmi2FreeInstance(c: $crate::fmi2::fmi2Component) {
                $crate::abi::free_instance::<$model>(c)
            });
        $crate::__fmi2_forwarders!(@fn [$(#[$attr])*] fmi2SetupExperimentTYPE
            fn fmi2SetupExperiment(c: $crate::fmi2::fmi2Component, tolerance_defined: $crate::fmi2::fmi2Boolean,
                tolerance: f64, start: f64, stop_defined: $crate::fmi2::fmi2Boolean, stop: f64)
                -> $crate::fmi2::fmi2Status {
                $crate::abi::setup_experiment::<$model>(c, tolerance_defined, tolerance, start, stop_defined, stop)
            });
        $crate::__fmi2_forwarders!(@fn [$(#[$attr])*] fmi2EnterInitializationModeTYPE
            fn fmi2EnterInitializationMode(c: $crate::fmi2::fmi2Component) -> $crate::fmi2::fmi2Status {
                $crate::abi::enter_initialization_mode::<$model>(c)
            });
        $crate::__fmi2_forwarders!(@fn [$(#[$attr])*] fmi2ExitInitializationModeTYPE
            fn fmi2ExitInitializationMode(c: $crate::fmi2::fmi2Component) -> $crate::fmi2::fmi2Status {
                $crate::abi::exit_initialization_mode::<$model>(c)
            });
        $crate::__fmi2_forwarders!(@fn [$(#[$attr])*] fmi2TerminateTYPE
            fn fmi2Terminate(c: $crate::fmi2::fmi2Component) -> $crate::fmi2::fmi2Status {
                $crate::abi::terminate::<$model>(c)
            });
        $crate::__fmi2_forwarders!(@fn [$(#[$attr])*] fmi2ResetTYPE
            fn fmi2Reset(c: $crate::fmi2::fmi2Component) -> $crate::fmi2::fmi2Status {
                $crate::abi::reset::<$model>(c)
            });
        $crate::__fmi2_forwarders!(@fn [$(#[$attr])*] fmi2GetRealTYPE
            fn fmi2GetReal(c: $crate::fmi2::fmi2Component, vr: *const u32, n: usize, v: *mut f64)
                -> $crate::fmi2::fmi2Status {
                $crate::abi::get_real::<$model>(c, vr, n, v)
            });
        $crate::__fmi2_forwarders!(@fn [$(#[$attr])*] fmi2GetIntegerTYPE
            fn fmi2GetInteger(c: $crate::fmi2::fmi2Component, vr: *const u32, n: usize, v: *mut i32)
                -> $crate::fmi2::fmi2Status {
                $crate::abi::get_integer::<$model>(c, vr, n, v)
            });
        $crate::__fmi2_forwarders!(@fn [$(#[$attr])*] fmi2GetBooleanTYPE
            fn fmi2GetBoolean(c: $crate::fmi2::fmi2Component, vr: *const u32, n: usize, v: *mut i32)
                -> $crate::fmi2::fmi2Status {
                $crate::abi::get_boolean::<$model>(c, vr, n, v)
            });
        $crate::__fmi2_forwarders!(@fn [$(#[$attr])*] fmi2GetStringTYPE
            fn fmi2GetString(c: $crate::fmi2::fmi2Component, vr: *const u32, n: usize,
                v: *mut $crate::fmi2::fmi2String) -> $crate::fmi2::fmi2Status {
                $crate::abi::get_string::<$model>(c, vr, n, v)
            });
        $crate::__fmi2_forwarders!(@fn [$(#[$attr])*] fmi2SetRealTYPE
            fn fmi2SetReal(c: $crate::fmi2::fmi2Component, vr: *const u32, n: usize, v: *const f64)
                -> $crate::fmi2::fmi2Status {
                $crate::abi::set_real::<$model>(c, vr, n, v)
            });
        $crate::__fmi2_forwarders!(@fn [$(#[$attr])*] fmi2SetIntegerTYPE
            fn fmi2SetInteger(c: $crate::fmi2::fmi2Component, vr: *const u32, n: usize, v: *const i32)
                -> $crate::fmi2::fmi2Status {
                $crate::abi::set_integer::<$model>(c, vr, n, v)
            });
        $crate::__fmi2_forwarders!(@fn [$(#[$attr])*] fmi2SetBooleanTYPE
            fn fmi2SetBoolean(c: $crate::fmi2::fmi2Component, vr: *const u32, n: usize, v: *const i32)
                -> $crate::fmi2::fmi2Status {
                $crate::abi::set_boolean::<$model>(c, vr, n, v)
            });
        $crate::__fmi2_forwarders!(@fn [$(#[$attr])*] fmi2SetStringTYPE
            fn fmi2SetString(c: $crate::fmi2::fmi2Component, vr: *const u32, n: usize,
                v: *const $crate::fmi2::fmi2String) -> $crate::fmi2::fmi2Status {
                $crate::abi::set_string::<$model>(c, vr, n, v)
            });
        $crate::__fmi2_forwarders!(@fn [$(#[$attr])*] fmi2GetFMUstateTYPE
            fn fmi2GetFMUstate(c: $crate::fmi2::fmi2Component, s: *mut $crate::fmi2::fmi2FMUstate)
                -> $crate::fmi2::fmi2Status {
                $crate::abi::get_fmu_state::<$model>(c, s)
            });
        $crate::__fmi2_forwarders!(@fn [$(#[$attr])*] fmi2SetFMUstateTYPE
            fn fmi2SetFMUstate(c: $crate::fmi2::fmi2Component, s: $crate::fmi2::fmi2FMUstate)
                -> $crate::fmi2::fmi2Status {
                $crate::abi::set_fmu_state::<$model>(c, s)
            });
        $crate::__fmi2_forwarders!(@fn [$(#[$attr])*] fmi2FreeFMUstateTYPE
            fn fmi2FreeFMUstate(c: $crate::fmi2::fmi2Component, s: *mut $crate::fmi2::fmi2FMUstate)
                -> $crate::fmi2::fmi2Status {
                $crate::abi::free_fmu_state::<$model>(c, s)
            });
        $crate::__fmi2_forwarders!(@fn [$(#[$attr])*] fmi2SerializedFMUstateSizeTYPE
            fn fmi2SerializedFMUstateSize(c: $crate::fmi2::fmi2Component, s: $crate::fmi2::fmi2FMUstate,
                size: *mut usize) -> $crate::fmi2::fmi2Status {
                $crate::abi::serialized_fmu_state_size::<$model>(c, s, size)
            });
        $crate::__fmi2_forwarders!(@fn [$(#[$attr])*] fmi2SerializeFMUstateTYPE
            fn fmi2SerializeFMUstate(c: $crate::fmi2::fmi2Component, s: $crate::fmi2::fmi2FMUstate,
                bytes: *mut $crate::fmi2::fmi2Byte, size: usize) -> $crate::fmi2::fmi2Status {
                $crate::abi::serialize_fmu_state::<$model>(c, s, bytes, size)
            });
        $crate::__fmi2_forwarders!(@fn [$(#[$attr])*] fmi2DeSerializeFMUstateTYPE
            fn fmi2DeSerializeFMUstate(c: $crate::fmi2::fmi2Component, bytes: *const $crate::fmi2::fmi2Byte,
                size: usize, s: *mut $crate::fmi2::fmi2FMUstate) -> $crate::fmi2::fmi2Status {
                $crate::abi::de_serialize_fmu_state::<$model>(c, bytes, size, s)
            });
        $crate::__fmi2_forwarders!(@fn [$(#[$attr])*] fmi2GetDirectionalDerivativeTYPE
            fn fmi2GetDirectionalDerivative(c: $crate::fmi2::fmi2Component, _u: *const u32, _nu: usize,
                _k: *const u32, _nk: usize, _dk: *const f64, _du: *mut f64) -> $crate::fmi2::fmi2Status {
                $crate::abi::get_directional_derivative::<$model>(c)
            });
        $crate::__fmi2_forwarders!(@fn [$(#[$attr])*] fmi2SetRealInputDerivativesTYPE
            fn fmi2SetRealInputDerivatives(c: $crate::fmi2::fmi2Component, _vr: *const u32, _n: usize,
                _order: *const i32, _v: *const f64) -> $crate::fmi2::fmi2Status {
                $crate::abi::set_real_input_derivatives::<$model>(c)
            });
        $crate::__fmi2_forwarders!(@fn [$(#[$attr])*] fmi2GetRealOutputDerivativesTYPE
            fn fmi2GetRealOutputDerivatives(c: $crate::fmi2::fmi2Component, _vr: *const u32, _n: usize,
                _order: *const i32, _v: *mut f64) -> $crate::fmi2::fmi2Status {
                $crate::abi::get_real_output_derivatives::<$model>(c)
            });
        $crate::__fmi2_forwarders!(@fn [$(#[$attr])*] fmi2DoStepTYPE
            fn fmi2DoStep(c: $crate::fmi2::fmi2Component, t: f64, h: f64,
                no_set_prior: $crate::fmi2::fmi2Boolean) -> $crate::fmi2::fmi2Status {
                $crate::abi::do_step::<$model>(c, t, h, no_set_prior)
            });
        $crate::__fmi2_forwarders!(@fn [$(#[$attr])*] fmi2CancelStepTYPE
            fn fmi2CancelStep(c: $crate::fmi2::fmi2Component) -> $crate::fmi2::fmi2Status {
                $crate::abi::cancel_step::<$model>(c)
            });
        $crate::__fmi2_forwarders!(@fn [$(#[$attr])*] fmi2GetStatusTYPE
            fn fmi2GetStatus(c: $crate::fmi2::fmi2Component, k: $crate::fmi2::fmi2StatusKind,
                v: *mut $crate::fmi2::fmi2Status) -> $crate::fmi2::fmi2Status {
                $crate::abi::get_status::<$model>(c, k, v)
            });
        $crate::__fmi2_forwarders!(@fn [$(#[$attr])*] fmi2GetRealStatusTYPE
            fn fmi2GetRealStatus(c: $crate::fmi2::fmi2Component, k: $crate::fmi2::fmi2StatusKind, v: *mut f64)
                -> $crate::fmi2::fmi2Status {
                $crate::abi::get_real_status::<$model>(c, k, v)
            });
        $crate::__fmi2_forwarders!(@fn [$(#[$attr])*] fmi2GetIntegerStatusTYPE
            fn fmi2GetIntegerStatus(c: $crate::fmi2::fmi2Component, k: $crate::fmi2::fmi2StatusKind, v: *mut i32)
                -> $crate::fmi2::fmi2Status {
                $crate::abi::get_integer_status::<$model>(c, k, v)
            });
        $crate::__fmi2_forwarders!(@fn [$(#[$attr])*] fmi2GetBooleanStatusTYPE
            fn fmi2GetBooleanStatus(c: $crate::fmi2::fmi2Component, k: $crate::fmi2::fmi2StatusKind, v: *mut i32)
                -> $crate::fmi2::fmi2Status {
                $crate::abi::get_boolean_status::<$model>(c, k, v)
            });
        $crate::__fmi2_forwarders!(@fn [$(#[$attr])*] fmi2GetStringStatusTYPE
            fn fmi2GetStringStatus(c: $crate::fmi2::fmi2Component, k: $crate::fmi2::fmi2StatusKind,
                v: *mut $crate::fmi2::fmi2String) -> $crate::fmi2::fmi2Status {
                $crate::abi::get_string_status::<$model>(c, k, v)
            });
    };
    (@fn [$(#[$attr:meta])*] $ty:ident fn $name:ident($($arg:ident: $argty:ty),*) $(-> $ret:ty)? $body:block) => {
        #[doc = concat!("`", stringify!($name), "`: forwards to `fmi2_export::abi`.")]
        ///
        /// # Safety
        /// The caller follows the FMI 2.0 calling contract for this function.
        $(#[$attr])*
        #[allow(non_snake_case, unused_unsafe, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn $name($($arg: $argty),*) $(-> $ret)? {
            // SAFETY: the arguments come from the master under the FMI 2.0
            // contract, which is the contract of the forwarded function.
            unsafe { $body }
        }
        const _: $crate::fmi2::$ty = Some($name);
    };
}

// The unit tests' model: the integration tests' damped spring, which names
// this crate `fmi2_export`.
#[cfg(test)]
extern crate self as fmi2_export;
#[cfg(test)]
#[path = "../tests/common/mod.rs"]
mod spring;
