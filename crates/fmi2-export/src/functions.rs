//! [`Fmi2Functions`]: the table of an FMU's fmi2 entry points, either of
//! the FMU linked into this process (written by
//! [`export_fmi2!`](crate::export_fmi2)) or resolved from symbol addresses
//! ([`Fmi2Functions::from_symbols`]; `fmi2_export_testing::load` does it
//! for a shared library, so that no FMU links a dynamic loader).

use std::any::Any;
use std::ffi::c_void;
use std::sync::Arc;

use fmi_sys::fmi2::*;

/// Generates [`Fmi2Functions`] and its loader from one list of
/// `(field, C name, fmi-sys type)`.
macro_rules! table {
    ($($field:ident: $name:literal => $ty:ident,)*) => {
        /// Every function of the FMI 2.0 common and Co-Simulation API, typed
        /// with fmi-sys's `fmi2XxxTYPE` aliases, so a table built from an
        /// FMU's functions proves their signatures at compile time.
        #[derive(Clone)]
        pub struct Fmi2Functions {
            $(
                #[doc = concat!("`", $name, "`.")]
                pub $field: $ty,
            )*
            /// Keeps whatever holds the code (a loaded library) alive while
            /// the table lives (`None` for the FMU linked into this process).
            pub library: Option<Arc<dyn Any + Send + Sync>>,
        }

        impl Fmi2Functions {
            /// The table of the functions whose addresses `resolve` returns
            /// by C name (an error stops at the first unresolved one), with
            /// `owner` kept alive by the table.
            ///
            /// # Safety
            /// Each address is that of the function of that name with the
            /// FMI 2.0 signature (or null), valid while `owner` lives.
            pub unsafe fn from_symbols<E>(
                mut resolve: impl FnMut(&'static str) -> Result<*const c_void, E>,
                owner: Arc<dyn Any + Send + Sync>,
            ) -> Result<Self, E> {
                $(
                    let address = resolve($name)?;
                    // SAFETY: a null or valid address of a function with the
                    // signature `$ty` per the contract; `Option` of a function
                    // pointer has the layout of a nullable pointer.
                    let $field = unsafe { std::mem::transmute::<*const c_void, $ty>(address) };
                )*
                Ok(Self { $($field,)* library: Some(owner) })
            }

            /// The C names of all functions, in table order.
            pub const NAMES: &'static [&'static str] = &[$($name),*];
        }
    };
}

table! {
    get_types_platform: "fmi2GetTypesPlatform" => fmi2GetTypesPlatformTYPE,
    get_version: "fmi2GetVersion" => fmi2GetVersionTYPE,
    set_debug_logging: "fmi2SetDebugLogging" => fmi2SetDebugLoggingTYPE,
    instantiate: "fmi2Instantiate" => fmi2InstantiateTYPE,
    free_instance: "fmi2FreeInstance" => fmi2FreeInstanceTYPE,
    setup_experiment: "fmi2SetupExperiment" => fmi2SetupExperimentTYPE,
    enter_initialization_mode: "fmi2EnterInitializationMode" => fmi2EnterInitializationModeTYPE,
    exit_initialization_mode: "fmi2ExitInitializationMode" => fmi2ExitInitializationModeTYPE,
    terminate: "fmi2Terminate" => fmi2TerminateTYPE,
    reset: "fmi2Reset" => fmi2ResetTYPE,
    get_real: "fmi2GetReal" => fmi2GetRealTYPE,
    get_integer: "fmi2GetInteger" => fmi2GetIntegerTYPE,
    get_boolean: "fmi2GetBoolean" => fmi2GetBooleanTYPE,
    get_string: "fmi2GetString" => fmi2GetStringTYPE,
    set_real: "fmi2SetReal" => fmi2SetRealTYPE,
    set_integer: "fmi2SetInteger" => fmi2SetIntegerTYPE,
    set_boolean: "fmi2SetBoolean" => fmi2SetBooleanTYPE,
    set_string: "fmi2SetString" => fmi2SetStringTYPE,
    get_fmu_state: "fmi2GetFMUstate" => fmi2GetFMUstateTYPE,
    set_fmu_state: "fmi2SetFMUstate" => fmi2SetFMUstateTYPE,
    free_fmu_state: "fmi2FreeFMUstate" => fmi2FreeFMUstateTYPE,
    serialized_fmu_state_size: "fmi2SerializedFMUstateSize" => fmi2SerializedFMUstateSizeTYPE,
    serialize_fmu_state: "fmi2SerializeFMUstate" => fmi2SerializeFMUstateTYPE,
    de_serialize_fmu_state: "fmi2DeSerializeFMUstate" => fmi2DeSerializeFMUstateTYPE,
    get_directional_derivative: "fmi2GetDirectionalDerivative" => fmi2GetDirectionalDerivativeTYPE,
    set_real_input_derivatives: "fmi2SetRealInputDerivatives" => fmi2SetRealInputDerivativesTYPE,
    get_real_output_derivatives: "fmi2GetRealOutputDerivatives" => fmi2GetRealOutputDerivativesTYPE,
    do_step: "fmi2DoStep" => fmi2DoStepTYPE,
    cancel_step: "fmi2CancelStep" => fmi2CancelStepTYPE,
    get_status: "fmi2GetStatus" => fmi2GetStatusTYPE,
    get_real_status: "fmi2GetRealStatus" => fmi2GetRealStatusTYPE,
    get_integer_status: "fmi2GetIntegerStatus" => fmi2GetIntegerStatusTYPE,
    get_boolean_status: "fmi2GetBooleanStatus" => fmi2GetBooleanStatusTYPE,
    get_string_status: "fmi2GetStringStatus" => fmi2GetStringStatusTYPE,
}
