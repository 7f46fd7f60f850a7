//! The test harness of `fmi2-export` FMUs, kept out of the FMU binaries: a
//! dev-dependency of an FMU crate, never a normal dependency (so no FMU
//! links libloading, the C logger shim, proptest or this code).
//!
//! - [`driver`]: a small master that drives one instance through an
//!   [`Fmi2Functions`] table and records its log messages;
//! - [`conformance`]: a checker of the FMI 2.0 calling sequence against
//!   [`fmi2_export::state::TABLE`];
//! - [`load`]: a built FMU shared library as such a table;
//! - [`Fmu`]: value references, GUID and ready instances of one model, the
//!   preamble every FMU test file needs;
//! - [`fmu_tests!`]: the standard tests of an FMU crate in a few lines;
//! - [`fuzz`]: call-sequence and blob fuzzers of any FMU's C ABI;
//! - [`resources`]: many instances, flat memory, threads;
//! - [`parameters`]: validation errors name the declared variable at fault;
//! - [`blob`]: editing serialized FMU states as an attacker would.
//!
//! What may not live here: anything an FMU needs at run time (that is
//! `fmi2-export`), and anything about one particular model (that is the
//! FMU crate's own tests).
#![deny(unsafe_op_in_unsafe_fn)]
#![warn(missing_docs)]

pub mod blob;
pub mod conformance;
pub mod driver;
pub mod fuzz;
mod loader;
pub mod parameters;
pub mod resources;

use std::marker::PhantomData;

use driver::{FmuState, Slave};
use fmi2_export::fmi2::{fmi2Status, fmi2Status_fmi2Error, fmi2Status_fmi2OK};
use fmi2_export::Model;

pub use fmi2_export::Fmi2Functions;
pub use loader::{load, LoadError};

/// One model's FMU as its tests see it: the function table (usually the
/// crate's `FMI2_FUNCTIONS`) and the model's declaration.
///
/// ```ignore
/// const FMU: Fmu<UaavPlant> = Fmu::new(&FMI2_FUNCTIONS);
/// let mut s = FMU.started("a");
/// s.set_real(&[FMU.vr("tau.X")], &[300.0]);
/// ```
pub struct Fmu<M> {
    functions: &'static Fmi2Functions,
    model: PhantomData<fn() -> M>,
}

impl<M: Model> Fmu<M> {
    /// The FMU of model `M` whose fmi2 functions are `functions`.
    pub const fn new(functions: &'static Fmi2Functions) -> Self {
        Self {
            functions,
            model: PhantomData,
        }
    }

    /// The function table.
    pub fn functions(&self) -> &'static Fmi2Functions {
        self.functions
    }

    /// The value reference of variable `name`; panics naming it when the
    /// model has no such variable.
    pub fn vr(&self, name: &str) -> u32 {
        fmi2_export::value_reference::<M>(name).unwrap_or_else(|| panic!("no variable {name}"))
    }

    /// The value references of `names`, in order.
    pub fn vrs(&self, names: &[&str]) -> Vec<u32> {
        names.iter().map(|n| self.vr(n)).collect()
    }

    /// The model's GUID.
    pub fn guid(&self) -> String {
        fmi2_export::guid::<M>()
    }

    /// A new instance (logging off), in Instantiated.
    pub fn instance(&self, name: &str) -> Slave<'static> {
        Slave::new(self.functions, name, &self.guid(), false).expect("instantiate")
    }

    /// A new instance initialized at t = 0 (no stop time), in StepComplete.
    pub fn started(&self, name: &str) -> Slave<'static> {
        let mut s = self.instance(name);
        assert_eq!(
            s.initialize(0.0, None),
            fmi2Status_fmi2OK,
            "initialize {name}"
        );
        s
    }

    /// A new instance in InitializationMode after `configure`, then the
    /// status of fmi2ExitInitializationMode.
    pub fn initialized_with(
        &self,
        name: &str,
        configure: impl FnOnce(&mut Slave<'static>),
    ) -> (Slave<'static>, fmi2Status) {
        let mut s = self.instance(name);
        assert_eq!(s.setup_experiment(0.0, None), fmi2Status_fmi2OK);
        assert_eq!(s.enter_initialization_mode(), fmi2Status_fmi2OK);
        configure(&mut s);
        let status = s.exit_initialization_mode();
        (s, status)
    }
}

/// The last message `s` logged with status fmi2Error or worse (empty when
/// none); takes all recorded messages.
pub fn last_error(s: &mut Slave<'_>) -> String {
    s.take_messages()
        .into_iter()
        .filter(|m| m.status >= fmi2Status_fmi2Error)
        .map(|m| m.message)
        .next_back()
        .unwrap_or_default()
}

/// The serialized current state of `s` (get, serialize, free: each must be
/// fmi2OK).
pub fn blob_of(s: &mut Slave<'_>) -> Vec<u8> {
    let mut st = FmuState::null();
    assert_eq!(s.get_fmu_state(&mut st), fmi2Status_fmi2OK);
    let (status, blob) = s.serialize_fmu_state(&st);
    assert_eq!(status, fmi2Status_fmi2OK);
    assert_eq!(s.free_fmu_state(&mut st), fmi2Status_fmi2OK);
    blob
}

/// The shared library `lib<name>.so` that cargo built for the package of
/// the running test (next to the test executable or one directory up), if
/// there is one.
pub fn built_library(name: &str) -> Option<std::path::PathBuf> {
    let exe = std::env::current_exe().ok()?;
    let file = format!(
        "{}{name}{}",
        std::env::consts::DLL_PREFIX,
        std::env::consts::DLL_SUFFIX
    );
    exe.ancestors()
        .skip(1)
        .take(2)
        .map(|d| d.join(&file))
        .find(|p| p.exists())
}

/// The names of the dynamic symbols `library` defines (`nm -D
/// --defined-only`), or `None` when `nm` is not available.
pub fn exported_symbols(library: &std::path::Path) -> Option<Vec<String>> {
    let out = std::process::Command::new("nm")
        .args(["-D", "--defined-only"])
        .arg(library)
        .output()
        .ok()?;
    let text = String::from_utf8_lossy(&out.stdout);
    Some(
        text.lines()
            .filter_map(|l| l.split_whitespace().nth(2))
            .map(str::to_owned)
            .collect(),
    )
}

/// Checks that `library` is an FMU binary of model `M`: it loads, passes
/// [`conformance::check_call_sequence`] with at least `min_checks` checks,
/// and exports exactly the fmi2 functions (where `nm` is available).
pub fn check_built_library<M: fmi2_export::Model>(
    library: &std::path::Path,
    step: f64,
    min_checks: usize,
) {
    // SAFETY: the library is the FMU the calling crate builds.
    let loaded = unsafe { load(library) }.unwrap_or_else(|e| panic!("{e}"));
    check_conformance::<M>(&loaded, step, min_checks);
    if let Some(names) = exported_symbols(library) {
        assert_eq!(names.len(), Fmi2Functions::NAMES.len(), "{names:?}");
        assert!(names.iter().all(|n| n.starts_with("fmi2")), "{names:?}");
    }
}

/// [`conformance::check_call_sequence`] of `M` through `functions`, with
/// every failure in the panic message and at least `min_checks` checks run.
pub fn check_conformance<M: fmi2_export::Model>(
    functions: &Fmi2Functions,
    step: f64,
    min_checks: usize,
) {
    let passed = conformance::check_call_sequence::<M>(functions, step)
        .unwrap_or_else(|failures| panic!("{} failures:\n{}", failures.len(), failures.join("\n")));
    assert!(passed > min_checks, "only {passed} checks ran");
}

/// The standard tests of an FMU crate, as `#[test]` functions:
///
/// - `declaration_is_consistent`: [`fmi2_export::check_declaration`];
/// - `call_sequence_follows_the_fmi2_state_machine`: the conformance
///   checker through the linked table (more than `min_checks` checks);
/// - `built_library_loads_conforms_and_exports_only_fmi2`: the same checks
///   through the built shared library `lib<library>.so` (skipped when cargo
///   did not build it), and that it exports exactly the fmi2 functions;
/// - with `model_description`: `kept_model_description_is_up_to_date`, the
///   kept XML file (a path relative to the crate) equals
///   [`fmi2_export::model_description_xml`], else it names `regenerate`.
///
/// ```ignore
/// fmi2_export_testing::fmu_tests! {
///     model: uaav_plant::UaavPlant,
///     functions: uaav_plant::FMI2_FUNCTIONS,
///     library: "uaav_plant",
///     step: 1e-3,
///     min_checks: 100,
///     model_description: "../../modelDescription/UaavPlant.xml",
///     regenerate: "cargo run --release -p fmu-build",
/// }
/// ```
#[macro_export]
macro_rules! fmu_tests {
    (
        model: $model:ty,
        functions: $functions:expr,
        library: $library:literal,
        step: $step:expr,
        min_checks: $min:expr
        $(, model_description: $xml:literal, regenerate: $regenerate:literal)? $(,)?
    ) => {
        #[test]
        fn declaration_is_consistent() {
            $crate::__fmi2_export::check_declaration::<$model>().expect("declaration");
        }

        #[test]
        fn call_sequence_follows_the_fmi2_state_machine() {
            $crate::check_conformance::<$model>(&$functions, $step, $min);
        }

        #[test]
        fn built_library_loads_conforms_and_exports_only_fmi2() {
            match $crate::built_library($library) {
                Some(lib) => $crate::check_built_library::<$model>(&lib, $step, $min),
                None => println!("skipped: lib{} not built", $library),
            }
        }

        $(
            #[test]
            fn kept_model_description_is_up_to_date() {
                let path = concat!(env!("CARGO_MANIFEST_DIR"), "/", $xml);
                let kept = std::fs::read_to_string(path)
                    .unwrap_or_else(|e| panic!("{}: {e}", $xml));
                assert!(
                    kept == $crate::__fmi2_export::model_description_xml::<$model>(),
                    "{} is stale: run `{}`",
                    $xml.trim_start_matches("../"),
                    $regenerate
                );
            }
        )?
    };
}

#[doc(hidden)]
pub use fmi2_export as __fmi2_export;

/// The resource tests of an FMU crate, as `#[test]` functions, for the
/// [`resources::Setup`] that `$setup` evaluates to:
///
/// - `a_thousand_instances_alive_at_once`: 1,000 instances alive at once all
///   step (each like an instance alone) and are all freed;
/// - `instantiate_free_cycles_keep_rss_flat`: 20,000
///   instantiate/initialize/step/free cycles keep RSS flat after a warm-up
///   of 1,000;
/// - `states_left_to_free_instance_keep_rss_flat`: the same cycles, each
///   taking 1–3 FMU states it never frees (fmi2FreeInstance must);
/// - `threads_match_a_serial_run`: 8 threads, each with its own instance,
///   give the serial run's outputs bit for bit.
#[macro_export]
macro_rules! resource_tests {
    ($setup:expr) => {
        #[test]
        fn a_thousand_instances_alive_at_once() {
            $crate::resources::many_instances(&$setup, 1000, 5);
        }

        #[test]
        fn instantiate_free_cycles_keep_rss_flat() {
            $crate::resources::flat_rss(&$setup, "cycles", 20_000, 1_000, 3, false);
        }

        #[test]
        fn states_left_to_free_instance_keep_rss_flat() {
            $crate::resources::flat_rss(
                &$setup,
                "cycles with unfreed states",
                20_000,
                1_000,
                3,
                true,
            );
        }

        #[test]
        fn threads_match_a_serial_run() {
            $crate::resources::threads_match_serial(&$setup, 8, 300);
        }
    };
}

/// The fuzz tests of an FMU crate, one `#[test]` per property so that each
/// failing property shows on its own; labels start with `$label`:
///
/// - `sequences_return_valid_statuses`: every call of a random sequence
///   returns one of the five fmi2Status values (and the process survives);
/// - `sequences_finish_within_the_time_bounds`: no call takes longer than
///   [`fuzz::call_bound`], no sequence longer than [`fuzz::sequence_bound`];
/// - `sequences_never_return_non_finite_values_under_ok`: fmi2GetReal (and
///   fmi2GetRealStatus) never return NaN or ±Inf under fmi2OK/fmi2Warning;
/// - `sequences_log_a_reason_for_every_error`: every fmi2Error comes with a
///   logged message;
/// - `sequences_recover_with_reset`: after any sequence, fmi2Reset (unless
///   Fatal) and a fixed scenario reproduce a fresh instance bit for bit;
/// - `mutated_blobs_are_refused`: mutated blobs whose CRC is not recomputed
///   are all refused with fmi2Error, and fmi2Reset then recovers;
/// - `crc_fixed_blobs_never_give_non_finite_values`: mutated blobs with a
///   recomputed CRC are refused or restore a state from which steps never
///   give a non-finite value under fmi2OK.
///
/// `$sequences` and `$blobs` are expressions giving a
/// [`fuzz::SequenceFuzzer`] and a [`fuzz::BlobFuzzer`]; the budgets are
/// the bounded defaults ([`fuzz::budget`] lets `UAAV_FUZZ_CASES` override).
#[macro_export]
macro_rules! fuzz_tests {
    (
        label: $label:literal,
        sequences: $sequences:expr, $n_sequences:expr,
        blobs: $blobs:expr, $n_blobs:expr $(,)?
    ) => {
        #[test]
        fn sequences_return_valid_statuses() {
            $sequences.check(
                concat!($label, " sequences: valid statuses"),
                $crate::fuzz::Violation::InvalidStatus,
                $n_sequences,
            );
        }

        #[test]
        fn sequences_finish_within_the_time_bounds() {
            $sequences.check_time_bounds(concat!($label, " sequences: time bounds"), $n_sequences);
        }

        #[test]
        fn sequences_never_return_non_finite_values_under_ok() {
            $sequences.check(
                concat!($label, " sequences: finite values"),
                $crate::fuzz::Violation::NonFinite,
                $n_sequences,
            );
        }

        #[test]
        fn sequences_log_a_reason_for_every_error() {
            $sequences.check(
                concat!($label, " sequences: errors logged"),
                $crate::fuzz::Violation::SilentError,
                $n_sequences,
            );
        }

        #[test]
        fn sequences_recover_with_reset() {
            $sequences.check(
                concat!($label, " sequences: recovery by fmi2Reset"),
                $crate::fuzz::Violation::Recovery,
                $n_sequences,
            );
        }

        #[test]
        fn mutated_blobs_are_refused() {
            $blobs.check_refused(concat!($label, " blobs: refused without CRC fix"), $n_blobs);
        }

        #[test]
        fn crc_fixed_blobs_never_give_non_finite_values() {
            $blobs.check_accepted_are_finite(concat!($label, " blobs: CRC recomputed"), $n_blobs);
        }
    };
}
