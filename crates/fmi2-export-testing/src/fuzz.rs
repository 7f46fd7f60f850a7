//! A model-generic fuzzer of an FMU's C ABI (the FMU crates' `tests/fuzz.rs`
//! use it).
//!
//! Two fuzzers:
//!
//! - **Call sequences** ([`SequenceFuzzer`]): random sequences of raw calls
//!   of every fmi2 function, through an [`Fmi2Functions`] table, in any
//!   state, with unknown and mistyped value references, NULL arrays with
//!   non-zero counts, non-finite and extreme values, bad step sizes and
//!   communication points, FMU-state handles that are NULL, foreign (another
//!   instance's), or junk heap buffers. Each property is checked by its own
//!   `#[test]` in the crate (`fuzz.rs`), so a failing one does not hide the
//!   others.
//! - **Blobs** ([`BlobFuzzer`]): real serialized FMU states, mutated (bit
//!   flips, byte sets, f64 patches, truncation, extension, random bytes, the
//!   other FMU's blob), with and without a recomputed CRC.
//!
//! Budgets: [`budget`] reads `UAAV_FUZZ_CASES` (default: the bounded
//! budget of each test); the seed is fixed ([`DEFAULT_SEED`]) unless
//! `UAAV_FUZZ_SEED` or `PROPTEST_RNG_SEED` says otherwise. Every test prints
//! its counts to stdout (`cargo test ... -- --nocapture`).

use std::cell::RefCell;
use std::ffi::{c_char, CStr};
use std::fmt;
use std::path::PathBuf;
use std::ptr;
use std::time::{Duration, Instant};

use crate::driver::{FmuState, Instantiation, Slave};
use crate::{blob_of, Fmu};
use fmi2_export::fmi2::*;
use fmi2_export::{Causality, Fmi2Functions, Model, Value};
use proptest::prelude::*;
use proptest::test_runner::{Config, RngSeed, TestCaseError, TestError, TestRunner};

/// Whether the sequences use state handles that only a per-instance
/// registry survives: a *stale copy* of a handle freed by fmi2FreeFMUstate,
/// and a *forged* handle (a junk buffer starting with the first 16 bytes of
/// a live state). The layer looks every handle up in its registry by
/// address and reads nothing behind an unknown one, so both must be refused
/// with fmi2Error (an exporter that dereferences handles would read freed or
/// forged memory here).
pub const REGISTRY_IN_PLACE: bool = true;

/// Whether every property draws the long and huge step sizes
/// ([`LONG_STEP_SIZES`]). UaavPlant bounds the work of one fmi2DoStep
/// (fmi2Discard within about a second), so they are affordable everywhere;
/// the time-bound test ([`SequenceFuzzer::check_time_bounds`]) draws them in
/// any case.
pub const STEP_COST_LIMIT_IN_PLACE: bool = true;

/// Seed of the random sequences unless `UAAV_FUZZ_SEED` or
/// `PROPTEST_RNG_SEED` sets another.
pub const DEFAULT_SEED: u64 = 0x5EED_F11E;

/// Longest a single call may take.
pub fn call_bound() -> Duration {
    Duration::from_millis(2_000).mul_f64(slowdown())
}

/// Longest a whole sequence (calls + recovery scenario) may take.
pub fn sequence_bound() -> Duration {
    Duration::from_millis(10_000).mul_f64(slowdown())
}

/// `UAAV_FUZZ_SLOWDOWN`: factor on the time bounds (e.g. 50 under valgrind).
fn slowdown() -> f64 {
    std::env::var("UAAV_FUZZ_SLOWDOWN")
        .ok()
        .and_then(|s| s.parse::<f64>().ok())
        .filter(|k| *k >= 1.0)
        .unwrap_or(1.0)
}

/// The number of cases: `UAAV_FUZZ_CASES` if set, else `bounded`.
pub fn budget(bounded: u32) -> u32 {
    std::env::var("UAAV_FUZZ_CASES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(bounded)
}

/// The seed: `UAAV_FUZZ_SEED`, else `PROPTEST_RNG_SEED`, else [`DEFAULT_SEED`].
pub fn seed() -> u64 {
    ["UAAV_FUZZ_SEED", "PROPTEST_RNG_SEED"]
        .iter()
        .find_map(|k| std::env::var(k).ok().and_then(|s| s.parse().ok()))
        .unwrap_or(DEFAULT_SEED)
}

fn runner(cases: u32, shrink: bool) -> TestRunner {
    TestRunner::new(Config {
        cases,
        rng_seed: RngSeed::Fixed(seed()),
        failure_persistence: None,
        max_shrink_iters: if shrink { 512 } else { 0 },
        max_shrink_time: 30_000,
        ..Config::default()
    })
}

/// Runs `test` on `cases` values of `strategy` and panics with proptest's
/// minimal failing input (its `Debug`) and the failure message.
fn run_cases<S: Strategy>(
    what: &str,
    cases: u32,
    shrink: bool,
    strategy: S,
    test: impl Fn(S::Value) -> Result<(), TestCaseError>,
) where
    S::Value: fmt::Debug,
{
    match runner(cases, shrink).run(&strategy, test) {
        Ok(()) => {}
        Err(TestError::Fail(reason, minimal)) => {
            panic!(
                "{what}: property failed (seed {}; {})\n{reason}\ninput: {minimal:#?}",
                seed(),
                if shrink { "shrunk" } else { "not shrunk" }
            )
        }
        Err(TestError::Abort(reason)) => panic!("{what}: aborted: {reason}"),
    }
}

// ---------------------------------------------------------------------------
// What the harness knows about a model
// ---------------------------------------------------------------------------

/// The FMI type of a variable.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// Real.
    Real,
    /// Integer.
    Integer,
    /// Boolean.
    Boolean,
    /// String.
    String,
}

/// One variable: value reference, type, causality and start value.
#[derive(Debug, Clone)]
pub struct Var {
    /// Value reference.
    pub vr: u32,
    /// Name.
    pub name: &'static str,
    /// Type.
    pub kind: Kind,
    /// Causality.
    pub causality: Causality,
    /// Start value (Real and Integer; 0 otherwise).
    pub start: f64,
}

/// The variables of `M` (from `M::info().variables`) and its log categories.
#[derive(Debug, Clone)]
pub struct Vars {
    /// Every variable (vr = index + 1).
    pub all: Vec<Var>,
    /// Log category names (the model's and the layer's standard ones).
    pub categories: Vec<&'static str>,
}

impl Vars {
    /// Reads the declaration of `M`.
    pub fn of<M: Model>() -> Self {
        let model = M::default();
        let all = M::info()
            .variables
            .iter()
            .enumerate()
            .map(|(i, v)| {
                let (kind, start) = match &v.value {
                    Value::Real { get, .. } => (Kind::Real, get.read(&model)),
                    Value::Integer { get, .. } => (Kind::Integer, f64::from(get(&model))),
                    Value::Boolean { get, .. } => (Kind::Boolean, f64::from(u8::from(get(&model)))),
                    Value::String { .. } => (Kind::String, 0.0),
                };
                Var {
                    vr: i as u32 + 1,
                    name: v.name,
                    kind,
                    causality: v.causality,
                    start,
                }
            })
            .collect();
        let categories = M::info()
            .log_categories
            .iter()
            .chain(fmi2_export::logging::STANDARD_CATEGORIES)
            .map(|(n, _)| *n)
            .collect();
        Self { all, categories }
    }

    /// Value references of the variables of `kind`.
    pub fn of_kind(&self, kind: Kind) -> Vec<u32> {
        self.all
            .iter()
            .filter(|v| v.kind == kind)
            .map(|v| v.vr)
            .collect()
    }

    /// The largest value reference.
    pub fn max_vr(&self) -> u32 {
        self.all.len() as u32
    }

    fn var(&self, vr: u32) -> Option<&Var> {
        (vr as usize).checked_sub(1).and_then(|i| self.all.get(i))
    }
}

/// What a crate gives the harness about its FMU.
pub struct Fixture {
    /// The FMU's function table.
    pub functions: &'static Fmi2Functions,
    /// Its GUID.
    pub guid: String,
    /// Its variables.
    pub vars: Vars,
    /// Inputs set before every step of the recovery scenario (vr, value).
    pub scenario_inputs: Vec<(u32, f64)>,
}

impl Fixture {
    /// The fixture of `fmu`, with the inputs of its recovery scenario.
    pub fn new<M: Model>(fmu: &Fmu<M>, scenario_inputs: Vec<(u32, f64)>) -> Self {
        Self {
            functions: fmu.functions(),
            guid: fmu.guid(),
            vars: Vars::of::<M>(),
            scenario_inputs,
        }
    }

    /// The blob of an instance that `configure` set up in Instantiated,
    /// then initialized and stepped `steps` times (1 ms) with the scenario
    /// inputs: a real state to mutate.
    pub fn stepped_blob(
        &self,
        steps: usize,
        configure: impl FnOnce(&mut Slave<'static>),
    ) -> Vec<u8> {
        let mut s = Slave::new(self.functions, "source", &self.guid, false).expect("instantiate");
        configure(&mut s);
        assert_eq!(s.initialize(0.0, None), fmi2Status_fmi2OK);
        let (vrs, x): (Vec<u32>, Vec<f64>) = self.scenario_inputs.iter().copied().unzip();
        for k in 0..steps {
            assert_eq!(s.set_real(&vrs, &x), fmi2Status_fmi2OK);
            assert_eq!(s.do_step(k as f64 * 1e-3, 1e-3), fmi2Status_fmi2OK);
        }
        blob_of(&mut s)
    }
}

// ---------------------------------------------------------------------------
// The recovery scenario
// ---------------------------------------------------------------------------

/// Steps of the fixed scenario.
pub const SCENARIO_STEPS: usize = 20;
/// Its communication step (s).
pub const SCENARIO_H: f64 = 1e-3;

/// The fixed scenario on an instance in Instantiated: setup, initialize,
/// [`SCENARIO_STEPS`] steps of [`SCENARIO_H`] with the fixture's inputs, then
/// every Real variable; the result is the bit patterns, or the first call
/// that did not return fmi2OK.
///
/// # Safety
/// `c` must be a live instance made by `fx.functions`, in Instantiated.
pub unsafe fn scenario(fx: &Fixture, c: fmi2Component) -> Result<Vec<u64>, String> {
    let f = fx.functions;
    let ok = |what: &str, s: fmi2Status| {
        if s == fmi2Status_fmi2OK {
            Ok(())
        } else {
            Err(format!("scenario: {what} returned {}", status_name(s)))
        }
    };
    // SAFETY: `c` is a live instance of `f`; the arrays have the stated lengths.
    unsafe {
        ok(
            "fmi2SetupExperiment",
            (f.setup_experiment.unwrap())(c, 0, 0.0, 0.0, 0, 0.0),
        )?;
        ok(
            "fmi2EnterInitializationMode",
            (f.enter_initialization_mode.unwrap())(c),
        )?;
        ok(
            "fmi2ExitInitializationMode",
            (f.exit_initialization_mode.unwrap())(c),
        )?;
        let (vrs, values): (Vec<u32>, Vec<f64>) = fx.scenario_inputs.iter().copied().unzip();
        for k in 0..SCENARIO_STEPS {
            let t = k as f64 * SCENARIO_H;
            ok(
                "fmi2SetReal",
                (f.set_real.unwrap())(c, vrs.as_ptr(), vrs.len(), values.as_ptr()),
            )?;
            ok(
                &format!("fmi2DoStep({t}, {SCENARIO_H})"),
                (f.do_step.unwrap())(c, t, SCENARIO_H, 0),
            )?;
        }
        let reals = fx.vars.of_kind(Kind::Real);
        let mut out = vec![0.0; reals.len()];
        ok(
            "fmi2GetReal",
            (f.get_real.unwrap())(c, reals.as_ptr(), reals.len(), out.as_mut_ptr()),
        )?;
        Ok(out.iter().map(|x| x.to_bits()).collect())
    }
}

/// The scenario on a fresh instance (the reference for recovery).
pub fn fresh_scenario(fx: &Fixture) -> Vec<u64> {
    let s = Slave::new(fx.functions, "reference", &fx.guid, false).expect("instantiate");
    // SAFETY: a live instance of `fx.functions`, just instantiated.
    unsafe { scenario(fx, s.component()) }.expect("the scenario runs on a fresh instance")
}

// ---------------------------------------------------------------------------
// Calls
// ---------------------------------------------------------------------------

/// A value reference as the fuzzer picks it.
#[derive(Debug, Clone, Copy)]
pub enum VrPick {
    /// The k-th variable of the requested type (modulo their number).
    OfType(usize),
    /// The k-th variable of any type (modulo their number).
    Any(usize),
    /// `time` (vr 0).
    Time,
    /// An arbitrary value reference (mostly unknown).
    Raw(u32),
}

/// A Real value as the fuzzer picks it, resolved against the variable.
#[derive(Debug, Clone, Copy)]
pub enum RealPick {
    /// The variable's start value.
    Start,
    /// Start value times a factor.
    Scaled(f64),
    /// A plain value.
    Plain(f64),
}

/// An Integer value.
pub type IntPick = i32;

/// A String argument of fmi2SetString.
#[derive(Debug, Clone)]
pub enum StrPick {
    /// Text.
    Text(String),
    /// A NULL pointer.
    Null,
    /// Bytes that are not UTF-8.
    NotUtf8,
}

/// Which pointers of a get/set call are NULL (with the non-zero count kept).
#[derive(Debug, Clone, Copy)]
pub struct Nulls {
    /// `vr` is NULL.
    pub vr: bool,
    /// `value` is NULL.
    pub value: bool,
}

/// An `fmi2FMUstate` argument.
#[derive(Debug, Clone, Copy)]
pub enum StateRef {
    /// The handle in slot k of the instance under test (may be NULL).
    Slot(usize),
    /// The state of the second instance.
    Foreign,
    /// NULL.
    Null,
    /// A heap buffer of junk bytes (>= 64, so the 16-byte header read of
    /// today's code is in bounds).
    Junk,
    /// A stale copy of a freed handle (only with [`REGISTRY_IN_PLACE`]).
    Stale,
    /// Junk behind a real state's header (only with [`REGISTRY_IN_PLACE`]).
    Forged,
}

/// The bytes given to fmi2DeSerializeFMUstate.
#[derive(Debug, Clone)]
pub enum BlobPick {
    /// The last blob serialized in this sequence (else empty).
    Last,
    /// The last blob with one byte flipped at (position mod length).
    LastFlipped(usize),
    /// The last blob truncated to (length mod its length).
    LastTruncated(usize),
    /// Random bytes.
    Junk(Vec<u8>),
    /// A NULL pointer with a non-zero size.
    Null(usize),
}

/// A status kind argument (valid ones and out-of-range values).
pub type KindPick = i32;

/// One call of the fuzzer.
#[derive(Debug, Clone)]
#[allow(missing_docs)] // each variant's comment describes its fields
pub enum Call {
    /// fmi2GetTypesPlatform and fmi2GetVersion.
    Versions,
    /// fmi2SetDebugLogging; `names` are category indices (`None`: an unknown
    /// name, `Some(usize::MAX)`: a NULL entry); `null_array` passes NULL.
    SetDebugLogging {
        on: bool,
        names: Vec<Option<usize>>,
        null_array: bool,
    },
    /// fmi2SetupExperiment.
    SetupExperiment {
        tol: Option<f64>,
        start: f64,
        stop: Option<f64>,
    },
    /// fmi2EnterInitializationMode.
    EnterInit,
    /// fmi2ExitInitializationMode.
    ExitInit,
    /// fmi2Terminate.
    Terminate,
    /// fmi2Reset.
    Reset,
    /// fmi2GetReal/Integer/Boolean/String.
    Get {
        kind: Kind,
        vrs: Vec<VrPick>,
        nulls: Nulls,
    },
    /// fmi2SetReal.
    SetReal {
        vrs: Vec<(VrPick, RealPick)>,
        nulls: Nulls,
    },
    /// fmi2SetInteger.
    SetInteger {
        vrs: Vec<(VrPick, IntPick)>,
        nulls: Nulls,
    },
    /// fmi2SetBoolean (raw fmi2Boolean values, not only 0/1).
    SetBoolean {
        vrs: Vec<(VrPick, i32)>,
        nulls: Nulls,
    },
    /// fmi2SetString.
    SetString {
        vrs: Vec<(VrPick, StrPick)>,
        nulls: Nulls,
    },
    /// fmi2GetFMUstate into slot k (NULL: a new state; else reused), or
    /// with a NULL `FMUstate*`.
    GetState { slot: usize, null_out: bool },
    /// fmi2SetFMUstate.
    SetState(StateRef),
    /// fmi2FreeFMUstate (`null_out`: a NULL `FMUstate*`).
    FreeState { state: StateRef, null_out: bool },
    /// fmi2SerializedFMUstateSize, then (if it succeeded and `write`)
    /// fmi2SerializeFMUstate with the size off by `size_delta`.
    Serialize {
        state: StateRef,
        null_size: bool,
        write: bool,
        size_delta: i8,
    },
    /// fmi2DeSerializeFMUstate into slot k.
    Deserialize { blob: BlobPick, slot: usize },
    /// fmi2GetDirectionalDerivative, fmi2SetRealInputDerivatives or
    /// fmi2GetRealOutputDerivatives (`which` 0..3) with `n` entries, NULL
    /// arrays if `null`.
    Derivatives { which: u8, n: usize, null: bool },
    /// fmi2DoStep from `t` with step `h`.
    DoStep { t: TimePick, h: f64, no_prior: bool },
    /// fmi2CancelStep.
    CancelStep,
    /// fmi2GetStatus/Real/Integer/Boolean/StringStatus (`which` 0..5).
    Status {
        which: u8,
        kind: KindPick,
        null_value: bool,
    },
    /// A function called with a NULL component (`which` selects it).
    NullComponent(u8),
    /// fmi2Instantiate with bad arguments (`how` selects which); a returned
    /// instance is freed at once.
    BadInstantiate(u8),
}

/// The communication point of fmi2DoStep.
#[derive(Debug, Clone, Copy)]
pub enum TimePick {
    /// Where the harness believes the instance stands.
    Current,
    /// That plus an offset.
    Offset(f64),
    /// An absolute value.
    At(f64),
}

/// Values that break arithmetic.
pub const SPECIAL_REALS: [f64; 12] = [
    f64::NAN,
    f64::INFINITY,
    f64::NEG_INFINITY,
    1e308,
    -1e308,
    5e-324,
    -5e-324,
    f64::MAX,
    f64::MIN,
    0.0,
    -0.0,
    1e20,
];

/// Step sizes: valid ones, and 0, negative, NaN, denormal and infinite.
pub const STEP_SIZES: [f64; 8] = [
    1e-3,
    1e-3,
    1e-2,
    0.0,
    -1e-3,
    f64::NAN,
    5e-324,
    f64::INFINITY,
];
/// Long and huge step sizes (see [`STEP_COST_LIMIT_IN_PLACE`]).
pub const LONG_STEP_SIZES: [f64; 2] = [1e4, 1e20];

fn vr_pick() -> impl Strategy<Value = VrPick> {
    prop_oneof![
        8 => (0usize..1000).prop_map(VrPick::OfType),
        3 => (0usize..1000).prop_map(VrPick::Any),
        1 => Just(VrPick::Time),
        2 => prop_oneof![any::<u32>(), Just(u32::MAX), 0u32..300].prop_map(VrPick::Raw),
    ]
}

fn vrs_of<T: fmt::Debug>(
    values: impl Strategy<Value = T>,
) -> impl Strategy<Value = Vec<(VrPick, T)>> {
    prop::collection::vec((vr_pick(), values), 0..6)
}

fn nulls() -> impl Strategy<Value = Nulls> {
    prop_oneof![
        10 => Just(Nulls { vr: false, value: false }),
        1 => Just(Nulls { vr: true, value: false }),
        1 => Just(Nulls { vr: false, value: true }),
    ]
}

fn real_pick() -> impl Strategy<Value = RealPick> {
    prop_oneof![
        4 => Just(RealPick::Start),
        3 => (0.5f64..2.0).prop_map(RealPick::Scaled),
        3 => (-10.0f64..10.0).prop_map(RealPick::Plain),
        1 => (-1e6f64..1e6).prop_map(RealPick::Plain),
        3 => prop::sample::select(SPECIAL_REALS.to_vec()).prop_map(RealPick::Plain),
    ]
}

fn int_pick() -> impl Strategy<Value = i32> {
    prop_oneof![
        4 => -2i32..5,
        1 => Just(i32::MIN),
        1 => Just(i32::MAX),
        1 => any::<i32>(),
    ]
}

fn str_pick() -> impl Strategy<Value = StrPick> {
    prop_oneof![
        4 => prop::sample::select(vec!["", "abc", "waves", "ü€", "a b\tc"]).prop_map(|s| StrPick::Text(s.into())),
        1 => Just(StrPick::Text("x".repeat(5000))),
        1 => Just(StrPick::Null),
        1 => Just(StrPick::NotUtf8),
    ]
}

fn state_ref() -> impl Strategy<Value = StateRef> {
    prop_oneof![
        8 => (0usize..3).prop_map(StateRef::Slot),
        2 => Just(StateRef::Foreign),
        1 => Just(StateRef::Null),
        2 => Just(StateRef::Junk),
        1 => Just(StateRef::Stale),
        1 => Just(StateRef::Forged),
    ]
}

fn blob_pick() -> impl Strategy<Value = BlobPick> {
    prop_oneof![
        4 => Just(BlobPick::Last),
        2 => any::<usize>().prop_map(BlobPick::LastFlipped),
        2 => any::<usize>().prop_map(BlobPick::LastTruncated),
        1 => prop::collection::vec(any::<u8>(), 0..200).prop_map(BlobPick::Junk),
        1 => (1usize..100).prop_map(BlobPick::Null),
    ]
}

fn time_pick() -> impl Strategy<Value = TimePick> {
    prop_oneof![
        12 => Just(TimePick::Current),
        1 => prop::sample::select(vec![1e-12, 1e-3, -1e-3, 1.0, 1e-300]).prop_map(TimePick::Offset),
        1 => prop::sample::select(vec![0.0, -1.0, f64::NAN, f64::INFINITY, 1e20, 5e-324]).prop_map(TimePick::At),
    ]
}

fn odd_real() -> impl Strategy<Value = f64> {
    prop_oneof![
        4 => Just(0.0),
        2 => -10.0f64..10.0,
        2 => prop::sample::select(SPECIAL_REALS.to_vec()),
    ]
}

/// One random call (weights favour the calls that move the state machine
/// and the step path, so sequences get past initialization).
pub fn call(long_steps: bool) -> impl Strategy<Value = Call> {
    let mut steps = STEP_SIZES.to_vec();
    if long_steps {
        steps.extend(LONG_STEP_SIZES);
    }
    let get = (
        prop::sample::select(vec![
            Kind::Real,
            Kind::Real,
            Kind::Integer,
            Kind::Boolean,
            Kind::String,
        ]),
        prop::collection::vec(vr_pick(), 0..8),
        nulls(),
    )
        .prop_map(|(kind, vrs, nulls)| Call::Get { kind, vrs, nulls });
    prop_oneof![
        1 => Just(Call::Versions),
        1 => (any::<bool>(), prop::collection::vec(prop_oneof![5 => (0usize..100).prop_map(Some), 1 => Just(None), 1 => Just(Some(usize::MAX))], 0..4), prop::bool::weighted(0.1))
            .prop_map(|(on, names, null_array)| Call::SetDebugLogging { on, names, null_array }),
        3 => (prop::option::weighted(0.5, prop_oneof![Just(1e-6), Just(f64::NAN), Just(-1.0), Just(0.0), Just(f64::INFINITY)]),
              prop_oneof![6 => Just(0.0), 1 => odd_real()],
              prop::option::weighted(0.4, prop_oneof![4 => Just(10.0), 1 => odd_real()]))
            .prop_map(|(tol, start, stop)| Call::SetupExperiment { tol, start, stop }),
        4 => Just(Call::EnterInit),
        4 => Just(Call::ExitInit),
        1 => Just(Call::Terminate),
        2 => Just(Call::Reset),
        8 => get,
        8 => (vrs_of(real_pick()), nulls()).prop_map(|(vrs, nulls)| Call::SetReal { vrs, nulls }),
        2 => (vrs_of(int_pick()), nulls()).prop_map(|(vrs, nulls)| Call::SetInteger { vrs, nulls }),
        2 => (vrs_of(prop_oneof![Just(0), Just(1), any::<i32>()]), nulls()).prop_map(|(vrs, nulls)| Call::SetBoolean { vrs, nulls }),
        1 => (vrs_of(str_pick()), nulls()).prop_map(|(vrs, nulls)| Call::SetString { vrs, nulls }),
        3 => ((0usize..3), prop::bool::weighted(0.05)).prop_map(|(slot, null_out)| Call::GetState { slot, null_out }),
        3 => state_ref().prop_map(Call::SetState),
        2 => (state_ref(), prop::bool::weighted(0.05)).prop_map(|(state, null_out)| Call::FreeState { state, null_out }),
        2 => (state_ref(), prop::bool::weighted(0.05), prop::bool::weighted(0.8), prop_oneof![6 => Just(0i8), 1 => any::<i8>()])
            .prop_map(|(state, null_size, write, size_delta)| Call::Serialize { state, null_size, write, size_delta }),
        2 => (blob_pick(), 0usize..3).prop_map(|(blob, slot)| Call::Deserialize { blob, slot }),
        1 => (0u8..3, 0usize..4, any::<bool>()).prop_map(|(which, n, null)| Call::Derivatives { which, n, null }),
        12 => (time_pick(), prop::sample::select(steps), any::<bool>())
            .prop_map(|(t, h, no_prior)| Call::DoStep { t, h, no_prior }),
        1 => Just(Call::CancelStep),
        2 => (0u8..5, prop_oneof![5 => 0i32..5, 1 => any::<i32>()], prop::bool::weighted(0.1))
            .prop_map(|(which, kind, null_value)| Call::Status { which, kind, null_value }),
        1 => (0u8..30).prop_map(Call::NullComponent),
        1 => (0u8..7).prop_map(Call::BadInstantiate),
    ]
}

/// How a sequence starts.
#[derive(Debug, Clone, Copy)]
pub enum Preamble {
    /// Straight after fmi2Instantiate.
    Instantiated,
    /// After setup and initialization (StepComplete at t = 0).
    Initialized,
    /// Initialized, then `n` valid steps of 1 ms.
    Stepped(u8),
}

/// One fuzz case: how the instance is made and started, then the calls.
#[derive(Debug, Clone)]
pub struct Sequence {
    /// `loggingOn` of fmi2Instantiate.
    pub logging_on: bool,
    /// How the sequence starts.
    pub preamble: Preamble,
    /// The calls.
    pub calls: Vec<Call>,
    /// Free the states still held before fmi2FreeInstance (else they are
    /// left to fmi2FreeInstance, which must free them).
    pub free_states: bool,
}

/// Random sequences of up to `max_calls` calls.
pub fn sequence(max_calls: usize, long_steps: bool) -> impl Strategy<Value = Sequence> {
    (
        prop::bool::weighted(0.3),
        prop_oneof![
            1 => Just(Preamble::Instantiated),
            1 => Just(Preamble::Initialized),
            2 => (1u8..30).prop_map(Preamble::Stepped),
        ],
        prop::collection::vec(call(long_steps), 1..=max_calls),
        any::<bool>(),
    )
        .prop_map(|(logging_on, preamble, calls, free_states)| Sequence {
            logging_on,
            preamble,
            calls,
            free_states,
        })
}

// ---------------------------------------------------------------------------
// Running a sequence
// ---------------------------------------------------------------------------

/// What one call returned.
#[derive(Debug, Clone)]
pub struct Record {
    /// The call (its `Debug`, with resolved details).
    pub call: String,
    /// Statuses of the fmi2 functions it made, in order.
    pub statuses: Vec<(&'static str, fmi2Status)>,
    /// Wall time of the slowest of them.
    pub slowest: Duration,
}

/// A property that did not hold.
#[derive(Debug, Clone, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Violation {
    /// A status outside 0..=4.
    InvalidStatus,
    /// A call exceeded [`call_bound`].
    SlowCall,
    /// The sequence exceeded [`sequence_bound`].
    SlowSequence,
    /// fmi2GetReal (or fmi2GetRealStatus) returned a non-finite value
    /// under fmi2OK/fmi2Warning.
    NonFinite,
    /// fmi2Error without a logged message.
    SilentError,
    /// fmi2Reset and the fixed scenario did not reproduce a fresh instance.
    Recovery,
}

/// The outcome of one sequence.
#[derive(Debug, Default)]
pub struct Outcome {
    /// One record per call, the preamble included.
    pub records: Vec<Record>,
    /// Violations with what happened.
    pub violations: Vec<(Violation, String)>,
    /// fmi2 functions called.
    pub calls: usize,
    /// Messages logged by the instances.
    pub messages: usize,
    /// Number of each status returned (OK..Fatal).
    pub statuses: [usize; 5],
}

impl Outcome {
    /// The trace of the calls, one per line.
    pub fn trace(&self) -> String {
        let mut s = String::new();
        for (k, r) in self.records.iter().enumerate() {
            let st: Vec<String> = r
                .statuses
                .iter()
                .map(|(f, x)| format!("{f}={}", status_name(*x)))
                .collect();
            s += &format!(
                "  {k:2}: {} -> [{}] {:?}\n",
                r.call,
                st.join(", "),
                r.slowest
            );
        }
        s
    }

    /// The violations of kind `v`.
    pub fn of(&self, v: &Violation) -> Vec<&str> {
        self.violations
            .iter()
            .filter(|(k, _)| k == v)
            .map(|(_, s)| s.as_str())
            .collect()
    }
}

/// The name of a status (or the raw number).
pub fn status_name(s: fmi2Status) -> String {
    match s as i64 {
        0 => "OK".into(),
        1 => "Warning".into(),
        2 => "Discard".into(),
        3 => "Error".into(),
        4 => "Fatal".into(),
        n => format!("INVALID({n})"),
    }
}

/// An FMU-state handle held by the harness, and which instance made it.
#[derive(Clone, Copy)]
struct Held {
    ptr: fmi2FMUstate,
    /// 0: the instance under test, 1: the second instance.
    owner: usize,
}

/// The state of one running sequence.
struct Run<'a> {
    fx: &'a Fixture,
    /// The instance under test and the second instance (foreign states).
    slaves: [Slave<'static>; 2],
    /// Slots of the instance under test; `foreign` is the second one's.
    slots: [Held; 3],
    foreign: Held,
    /// Copies of freed handles (used only with [`REGISTRY_IN_PLACE`]).
    stale: Vec<fmi2FMUstate>,
    /// Junk buffers passed as handles (kept alive until the end).
    // Boxed: a handle must keep its address while the Vec grows.
    #[allow(clippy::vec_box)]
    junk: Vec<Box<[u64; 16]>>,
    last_blob: Vec<u8>,
    /// Where the harness believes the instance under test stands.
    time: f64,
    fatal: bool,
    out: Outcome,
    /// Messages seen so far on each slave.
    seen_messages: [usize; 2],
    record: Record,
    rng: u64,
}

/// Runs one sequence on a new instance, then the recovery check, then frees
/// everything.
pub fn run_sequence(fx: &Fixture, seq: &Sequence, reference: &[u64]) -> Outcome {
    let started = Instant::now();
    let make = |name: &str, logging: bool| {
        Slave::new(fx.functions, name, &fx.guid, logging).expect("instantiate")
    };
    let mut second = make("second", false);
    assert_eq!(second.initialize(0.0, None), fmi2Status_fmi2OK);
    let mut foreign = FmuState::null();
    assert_eq!(second.get_fmu_state(&mut foreign), fmi2Status_fmi2OK);
    let none = Held {
        ptr: ptr::null_mut(),
        owner: 0,
    };
    let mut run = Run {
        fx,
        slaves: [make("fuzzed", seq.logging_on), second],
        slots: [none; 3],
        foreign: Held {
            ptr: foreign.as_raw(),
            owner: 1,
        },
        stale: Vec::new(),
        junk: Vec::new(),
        last_blob: Vec::new(),
        time: 0.0,
        fatal: false,
        out: Outcome::default(),
        seen_messages: [0, 0],
        record: Record {
            call: String::new(),
            statuses: Vec::new(),
            slowest: Duration::ZERO,
        },
        rng: 0x9E37_79B9_7F4A_7C15 ^ seq.calls.len() as u64,
    };
    let preamble = match seq.preamble {
        Preamble::Instantiated => vec![],
        Preamble::Initialized => vec![
            Call::SetupExperiment {
                tol: None,
                start: 0.0,
                stop: None,
            },
            Call::EnterInit,
            Call::ExitInit,
        ],
        Preamble::Stepped(n) => {
            let mut v = vec![
                Call::SetupExperiment {
                    tol: None,
                    start: 0.0,
                    stop: None,
                },
                Call::EnterInit,
                Call::ExitInit,
            ];
            v.extend((0..n).map(|_| Call::DoStep {
                t: TimePick::Current,
                h: 1e-3,
                no_prior: false,
            }));
            v
        }
    };
    for c in preamble.iter().chain(&seq.calls) {
        run.call(c);
    }
    run.recover(reference);
    run.finish(seq.free_states);
    let elapsed = started.elapsed();
    if elapsed > sequence_bound() {
        run.out.violations.push((
            Violation::SlowSequence,
            format!("the sequence took {elapsed:?}"),
        ));
    }
    run.out
}

impl Run<'_> {
    fn next_rand(&mut self) -> u64 {
        // xorshift64*: junk bytes that depend only on the sequence.
        self.rng ^= self.rng >> 12;
        self.rng ^= self.rng << 25;
        self.rng ^= self.rng >> 27;
        self.rng.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }

    fn c(&self) -> fmi2Component {
        self.slaves[0].component()
    }

    /// Times one raw fmi2 call of the instance under test and checks its status.
    fn timed(&mut self, name: &'static str, call: impl FnOnce() -> fmi2Status) -> fmi2Status {
        self.timed_on(0, name, call)
    }

    fn timed_on(
        &mut self,
        who: usize,
        name: &'static str,
        call: impl FnOnce() -> fmi2Status,
    ) -> fmi2Status {
        let t0 = Instant::now();
        let s = call();
        let dt = t0.elapsed();
        self.out.calls += 1;
        self.record.slowest = self.record.slowest.max(dt);
        self.record.statuses.push((name, s));
        if dt > call_bound() {
            self.out.violations.push((
                Violation::SlowCall,
                format!("{name} took {dt:?} ({})", self.record.call),
            ));
        }
        match usize::try_from(s as i64) {
            Ok(i) if i < 5 => self.out.statuses[i] += 1,
            _ => self.out.violations.push((
                Violation::InvalidStatus,
                format!("{name} returned {}", s as i64),
            )),
        }
        if s == fmi2Status_fmi2Fatal && who == 0 {
            self.fatal = true;
        }
        let now = self.slaves[who].messages().len();
        let new = now - self.seen_messages[who];
        self.seen_messages[who] = now;
        self.out.messages += new;
        if s == fmi2Status_fmi2Error && new == 0 {
            self.out.violations.push((
                Violation::SilentError,
                format!(
                    "{name} returned fmi2Error and logged nothing ({})",
                    self.record.call
                ),
            ));
        }
        s
    }

    fn finite(&mut self, what: &str, s: fmi2Status, values: &[f64], vrs: &[u32]) {
        if s == fmi2Status_fmi2OK || s == fmi2Status_fmi2Warning {
            for (v, vr) in values.iter().zip(vrs) {
                if !v.is_finite() {
                    let name = self.fx.vars.var(*vr).map_or("time", |v| v.name);
                    self.out.violations.push((
                        Violation::NonFinite,
                        format!(
                            "{what} returned {v} for `{name}` (vr {vr}) under {} ({})",
                            status_name(s),
                            self.record.call
                        ),
                    ));
                }
            }
        }
    }

    fn resolve_vr(&self, kind: Option<Kind>, p: VrPick) -> u32 {
        let vars = &self.fx.vars;
        match p {
            VrPick::OfType(k) => {
                let of = kind.map(|t| vars.of_kind(t)).unwrap_or_default();
                if of.is_empty() {
                    vars.all[k % vars.all.len()].vr
                } else {
                    of[k % of.len()]
                }
            }
            VrPick::Any(k) => vars.all[k % vars.all.len()].vr,
            VrPick::Time => 0,
            VrPick::Raw(v) => v,
        }
    }

    fn resolve_real(&self, vr: u32, p: RealPick) -> f64 {
        let start = self.fx.vars.var(vr).map_or(0.0, |v| v.start);
        match p {
            RealPick::Start => start,
            RealPick::Scaled(k) => start * k,
            RealPick::Plain(x) => x,
        }
    }

    /// The raw `fmi2FMUstate` for `r` (None: the probe is disabled today).
    fn state(&mut self, r: StateRef) -> Option<fmi2FMUstate> {
        Some(match r {
            StateRef::Slot(k) => self.slots[k].ptr,
            StateRef::Foreign => self.foreign.ptr,
            StateRef::Null => ptr::null_mut(),
            StateRef::Junk => {
                let mut b = Box::new([0u64; 16]);
                for w in b.iter_mut() {
                    *w = self.next_rand();
                }
                let p: *mut [u64; 16] = &mut *b;
                self.junk.push(b);
                p.cast()
            }
            StateRef::Stale => {
                if !REGISTRY_IN_PLACE || self.stale.is_empty() {
                    return None;
                }
                let i = self.next_rand() as usize % self.stale.len();
                self.stale[i]
            }
            StateRef::Forged => {
                let real = self
                    .slots
                    .iter()
                    .chain([&self.foreign])
                    .find(|h| !h.ptr.is_null())?
                    .ptr;
                if !REGISTRY_IN_PLACE {
                    return None;
                }
                let mut b = Box::new([0u64; 16]);
                for w in b.iter_mut() {
                    *w = self.next_rand();
                }
                // SAFETY: a live state of this FMU is a heap value of more
                // than 16 bytes; only its first two words are copied.
                unsafe { ptr::copy_nonoverlapping(real.cast::<u64>(), b.as_mut_ptr(), 2) };
                let p: *mut [u64; 16] = &mut *b;
                self.junk.push(b);
                p.cast()
            }
        })
    }

    /// The slot behind `r`, when `r` names a held handle.
    fn slot_of(&mut self, r: StateRef) -> Option<&mut Held> {
        match r {
            StateRef::Slot(k) => Some(&mut self.slots[k]),
            StateRef::Foreign => Some(&mut self.foreign),
            _ => None,
        }
    }

    fn call(&mut self, c: &Call) {
        self.record = Record {
            call: format!("{c:?}"),
            statuses: Vec::new(),
            slowest: Duration::ZERO,
        };
        self.call_inner(c);
        self.out.records.push(self.record.clone());
    }

    fn call_inner(&mut self, c: &Call) {
        let f: &'static Fmi2Functions = self.fx.functions;
        let comp = self.c();
        // SAFETY (every unsafe block below): `comp` is a live instance of
        // `f`; every non-NULL array has the count passed with it; NULL is
        // passed only where the harness means to test its refusal; state
        // handles are live handles of this FMU, NULL, or junk buffers of 128
        // bytes (stale and forged ones only with REGISTRY_IN_PLACE).
        match c {
            Call::Versions => {
                let (a, b) = unsafe {
                    (
                        (f.get_types_platform.unwrap())(),
                        (f.get_version.unwrap())(),
                    )
                };
                self.out.calls += 2;
                let text = |p: *const c_char| {
                    (!p.is_null())
                        .then(|| unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned())
                };
                assert_eq!(text(a).as_deref(), Some("default"), "fmi2GetTypesPlatform");
                assert_eq!(text(b).as_deref(), Some("2.0"), "fmi2GetVersion");
            }
            Call::SetDebugLogging {
                on,
                names,
                null_array,
            } => {
                let cats = &self.fx.vars.categories;
                let owned: Vec<Option<std::ffi::CString>> = names
                    .iter()
                    .map(|n| match n {
                        Some(usize::MAX) => None,
                        Some(k) => Some(std::ffi::CString::new(cats[k % cats.len()]).unwrap()),
                        None => Some(c"noSuchCategory".to_owned()),
                    })
                    .collect();
                let ptrs: Vec<fmi2String> = owned
                    .iter()
                    .map(|o| o.as_ref().map_or(ptr::null(), |s| s.as_ptr()))
                    .collect();
                let n = if *null_array {
                    ptrs.len().max(1)
                } else {
                    ptrs.len()
                };
                let p = if *null_array {
                    ptr::null()
                } else {
                    ptrs.as_ptr()
                };
                self.timed("fmi2SetDebugLogging", || unsafe {
                    (f.set_debug_logging.unwrap())(comp, i32::from(*on), n, p)
                });
            }
            Call::SetupExperiment { tol, start, stop } => {
                let s = self.timed("fmi2SetupExperiment", || unsafe {
                    (f.setup_experiment.unwrap())(
                        comp,
                        i32::from(tol.is_some()),
                        tol.unwrap_or(0.0),
                        *start,
                        i32::from(stop.is_some()),
                        stop.unwrap_or(0.0),
                    )
                });
                if s <= fmi2Status_fmi2Warning {
                    self.time = *start;
                }
            }
            Call::EnterInit => {
                self.timed("fmi2EnterInitializationMode", || unsafe {
                    (f.enter_initialization_mode.unwrap())(comp)
                });
            }
            Call::ExitInit => {
                self.timed("fmi2ExitInitializationMode", || unsafe {
                    (f.exit_initialization_mode.unwrap())(comp)
                });
            }
            Call::Terminate => {
                self.timed("fmi2Terminate", || unsafe { (f.terminate.unwrap())(comp) });
            }
            Call::Reset => {
                let s = self.timed("fmi2Reset", || unsafe { (f.reset.unwrap())(comp) });
                if s <= fmi2Status_fmi2Warning {
                    self.time = 0.0;
                }
            }
            Call::Get { kind, vrs, nulls } => {
                let vrs: Vec<u32> = vrs
                    .iter()
                    .map(|p| self.resolve_vr(Some(*kind), *p))
                    .collect();
                let n = vrs.len();
                let vp = if nulls.vr && n > 0 {
                    ptr::null()
                } else {
                    vrs.as_ptr()
                };
                match kind {
                    Kind::Real => {
                        let mut out = vec![0.0f64; n];
                        let op = if nulls.value && n > 0 {
                            ptr::null_mut()
                        } else {
                            out.as_mut_ptr()
                        };
                        let s = self.timed("fmi2GetReal", || unsafe {
                            (f.get_real.unwrap())(comp, vp, n, op)
                        });
                        self.finite("fmi2GetReal", s, &out, &vrs);
                    }
                    Kind::Integer | Kind::Boolean => {
                        let mut out = vec![0i32; n];
                        let op = if nulls.value && n > 0 {
                            ptr::null_mut()
                        } else {
                            out.as_mut_ptr()
                        };
                        if *kind == Kind::Integer {
                            self.timed("fmi2GetInteger", || unsafe {
                                (f.get_integer.unwrap())(comp, vp, n, op)
                            });
                        } else {
                            self.timed("fmi2GetBoolean", || unsafe {
                                (f.get_boolean.unwrap())(comp, vp, n, op)
                            });
                        }
                    }
                    Kind::String => {
                        let mut out = vec![ptr::null::<c_char>(); n];
                        let op = if nulls.value && n > 0 {
                            ptr::null_mut()
                        } else {
                            out.as_mut_ptr()
                        };
                        let s = self.timed("fmi2GetString", || unsafe {
                            (f.get_string.unwrap())(comp, vp, n, op)
                        });
                        if s <= fmi2Status_fmi2Warning && !nulls.value {
                            assert!(
                                out.iter().all(|p| !p.is_null()),
                                "fmi2GetString returned NULL under {}",
                                status_name(s)
                            );
                        }
                    }
                }
            }
            Call::SetReal { vrs, nulls } => {
                let (vrs, vals): (Vec<u32>, Vec<f64>) = vrs
                    .iter()
                    .map(|(p, x)| {
                        let vr = self.resolve_vr(Some(Kind::Real), *p);
                        (vr, self.resolve_real(vr, *x))
                    })
                    .unzip();
                self.record.call += &format!(" = {vals:?} at {vrs:?}");
                let (vp, xp) = null_pair(nulls, &vrs, &vals);
                self.timed("fmi2SetReal", || unsafe {
                    (f.set_real.unwrap())(comp, vp, vrs.len(), xp)
                });
            }
            Call::SetInteger { vrs, nulls } | Call::SetBoolean { vrs, nulls } => {
                let integer = matches!(c, Call::SetInteger { .. });
                let kind = if integer {
                    Kind::Integer
                } else {
                    Kind::Boolean
                };
                let (vrs, vals): (Vec<u32>, Vec<i32>) = vrs
                    .iter()
                    .map(|(p, x)| (self.resolve_vr(Some(kind), *p), *x))
                    .unzip();
                let (vp, xp) = null_pair(nulls, &vrs, &vals);
                if integer {
                    self.timed("fmi2SetInteger", || unsafe {
                        (f.set_integer.unwrap())(comp, vp, vrs.len(), xp)
                    });
                } else {
                    self.timed("fmi2SetBoolean", || unsafe {
                        (f.set_boolean.unwrap())(comp, vp, vrs.len(), xp)
                    });
                }
            }
            Call::SetString { vrs, nulls } => {
                let owned: Vec<(u32, Option<Vec<u8>>)> = vrs
                    .iter()
                    .map(|(p, s)| {
                        let bytes = match s {
                            StrPick::Text(t) => Some([t.as_bytes(), &[0]].concat()),
                            StrPick::Null => None,
                            StrPick::NotUtf8 => Some(vec![0xff, 0xfe, b'a', 0]),
                        };
                        (self.resolve_vr(Some(Kind::String), *p), bytes)
                    })
                    .collect();
                let vrs: Vec<u32> = owned.iter().map(|(v, _)| *v).collect();
                let ptrs: Vec<fmi2String> = owned
                    .iter()
                    .map(|(_, b)| b.as_ref().map_or(ptr::null(), |b| b.as_ptr().cast()))
                    .collect();
                let (vp, xp) = null_pair(nulls, &vrs, &ptrs);
                self.timed("fmi2SetString", || unsafe {
                    (f.set_string.unwrap())(comp, vp, vrs.len(), xp)
                });
            }
            Call::GetState { slot, null_out } => {
                let out: *mut fmi2FMUstate = if *null_out {
                    ptr::null_mut()
                } else {
                    &mut self.slots[*slot].ptr
                };
                let before = self.slots[*slot].ptr;
                self.timed("fmi2GetFMUstate", || unsafe {
                    (f.get_fmu_state.unwrap())(comp, out)
                });
                let held = &mut self.slots[*slot];
                if held.ptr != before {
                    held.owner = 0;
                }
            }
            Call::SetState(r) => {
                let Some(p) = self.state(*r) else {
                    self.record.call += " (probe off)";
                    return;
                };
                let s = self.timed("fmi2SetFMUstate", || unsafe {
                    (f.set_fmu_state.unwrap())(comp, p)
                });
                if s <= fmi2Status_fmi2Warning {
                    self.time = self.read_time();
                }
            }
            Call::FreeState { state, null_out } => {
                if *null_out {
                    self.timed("fmi2FreeFMUstate", || unsafe {
                        (f.free_fmu_state.unwrap())(comp, ptr::null_mut())
                    });
                    return;
                }
                let slot_ptr: Option<*mut fmi2FMUstate> =
                    self.slot_of(*state).map(|h| &mut h.ptr as *mut _);
                let (mut temp, target) = match slot_ptr {
                    Some(p) => (ptr::null_mut(), p),
                    None => match self.state(*state) {
                        Some(p) => (p, ptr::null_mut()),
                        None => {
                            self.record.call += " (probe off)";
                            return;
                        }
                    },
                };
                let target = if target.is_null() {
                    &mut temp as *mut fmi2FMUstate
                } else {
                    target
                };
                // SAFETY: `target` points to a live slot or to `temp`.
                let before = unsafe { *target };
                let s = self.timed("fmi2FreeFMUstate", || unsafe {
                    (f.free_fmu_state.unwrap())(comp, target)
                });
                let after = unsafe { *target };
                if s <= fmi2Status_fmi2Warning && !before.is_null() {
                    assert!(
                        after.is_null(),
                        "fmi2FreeFMUstate returned {} and left the handle non-NULL",
                        status_name(s)
                    );
                    self.stale.push(before);
                }
            }
            Call::Serialize {
                state,
                null_size,
                write,
                size_delta,
            } => {
                let Some(p) = self.state(*state) else {
                    self.record.call += " (probe off)";
                    return;
                };
                let mut size = 0usize;
                let sp: *mut usize = if *null_size {
                    ptr::null_mut()
                } else {
                    &mut size
                };
                let s = self.timed("fmi2SerializedFMUstateSize", || unsafe {
                    (f.serialized_fmu_state_size.unwrap())(comp, p, sp)
                });
                if s > fmi2Status_fmi2Warning || !*write || *null_size {
                    return;
                }
                if size > 1 << 24 {
                    panic!("fmi2SerializedFMUstateSize returned {size} bytes");
                }
                // The buffer always has room for the size the FMU asked for;
                // a smaller `size` argument tests the length check.
                let mut buf = vec![0u8; size.saturating_add(130)];
                let given =
                    (size as i64 + i64::from(*size_delta)).clamp(0, size as i64 + 128) as usize;
                let s = self.timed("fmi2SerializeFMUstate", || unsafe {
                    (f.serialize_fmu_state.unwrap())(comp, p, buf.as_mut_ptr().cast(), given)
                });
                if s <= fmi2Status_fmi2Warning {
                    buf.truncate(given);
                    self.last_blob = buf;
                }
            }
            Call::Deserialize { blob, slot } => {
                let last = &self.last_blob;
                let bytes: Option<Vec<u8>> = match blob {
                    BlobPick::Last => Some(last.clone()),
                    BlobPick::LastFlipped(i) => {
                        let mut b = last.clone();
                        if !b.is_empty() {
                            let n = b.len();
                            b[i % n] ^= 1 << (i % 8);
                        }
                        Some(b)
                    }
                    BlobPick::LastTruncated(n) => Some(last[..n % last.len().max(1)].to_vec()),
                    BlobPick::Junk(b) => Some(b.clone()),
                    BlobPick::Null(_) => None,
                };
                let (p, n) = match (&bytes, blob) {
                    (Some(b), _) => (b.as_ptr(), b.len()),
                    (None, BlobPick::Null(n)) => (ptr::null(), *n),
                    (None, _) => unreachable!(),
                };
                let out: *mut fmi2FMUstate = &mut self.slots[*slot].ptr;
                let before = self.slots[*slot].ptr;
                self.timed("fmi2DeSerializeFMUstate", || unsafe {
                    (f.de_serialize_fmu_state.unwrap())(comp, p.cast(), n, out)
                });
                let held = &mut self.slots[*slot];
                if held.ptr != before {
                    held.owner = 0;
                }
            }
            Call::Derivatives { which, n, null } => {
                let n = *n;
                let vrs = vec![1u32; n];
                let mut vals = vec![0.0f64; n];
                let ints = vec![1i32; n];
                let (vp, xp, ip) = if *null {
                    (ptr::null(), ptr::null_mut(), ptr::null())
                } else {
                    (vrs.as_ptr(), vals.as_mut_ptr(), ints.as_ptr())
                };
                match which {
                    0 => {
                        let dv = vals.clone();
                        let dp = if *null { ptr::null() } else { dv.as_ptr() };
                        self.timed("fmi2GetDirectionalDerivative", || unsafe {
                            (f.get_directional_derivative.unwrap())(comp, vp, n, vp, n, dp, xp)
                        })
                    }
                    1 => self.timed("fmi2SetRealInputDerivatives", || unsafe {
                        (f.set_real_input_derivatives.unwrap())(comp, vp, n, ip, xp.cast_const())
                    }),
                    _ => self.timed("fmi2GetRealOutputDerivatives", || unsafe {
                        (f.get_real_output_derivatives.unwrap())(comp, vp, n, ip, xp)
                    }),
                };
            }
            Call::DoStep { t, h, no_prior } => {
                let t = match t {
                    TimePick::Current => self.time,
                    TimePick::Offset(d) => self.time + d,
                    TimePick::At(x) => *x,
                };
                self.record.call += &format!(" t = {t:e}");
                let s = self.timed("fmi2DoStep", || unsafe {
                    (f.do_step.unwrap())(comp, t, *h, i32::from(*no_prior))
                });
                if s <= fmi2Status_fmi2Warning {
                    self.time = t + h;
                } else if s == fmi2Status_fmi2Discard {
                    // FMI 2.0: after fmi2Discard the master asks where the
                    // slave stands; the answer must be a finite time.
                    let mut last = f64::NAN;
                    let st = self.timed("fmi2GetRealStatus", || unsafe {
                        (f.get_real_status.unwrap())(
                            comp,
                            fmi2StatusKind_fmi2LastSuccessfulTime,
                            &mut last,
                        )
                    });
                    self.finite("fmi2GetRealStatus(LastSuccessfulTime)", st, &[last], &[0]);
                }
            }
            Call::CancelStep => {
                self.timed("fmi2CancelStep", || unsafe {
                    (f.cancel_step.unwrap())(comp)
                });
            }
            Call::Status {
                which,
                kind,
                null_value,
            } => {
                let kind = *kind as fmi2StatusKind;
                let nv = *null_value;
                match which {
                    0 => {
                        let mut v: fmi2Status = fmi2Status_fmi2OK;
                        let p = if nv {
                            ptr::null_mut()
                        } else {
                            &mut v as *mut _
                        };
                        let s = self.timed("fmi2GetStatus", || unsafe {
                            (f.get_status.unwrap())(comp, kind, p)
                        });
                        if s == fmi2Status_fmi2OK && !(0..=4).contains(&(v as i64)) {
                            self.out.violations.push((
                                Violation::InvalidStatus,
                                format!("fmi2GetStatus reported {}", v as i64),
                            ));
                        }
                    }
                    1 => {
                        let mut v = 0.0f64;
                        let p = if nv {
                            ptr::null_mut()
                        } else {
                            &mut v as *mut _
                        };
                        let s = self.timed("fmi2GetRealStatus", || unsafe {
                            (f.get_real_status.unwrap())(comp, kind, p)
                        });
                        if !nv {
                            self.finite("fmi2GetRealStatus", s, &[v], &[0]);
                        }
                    }
                    2 => {
                        let mut v = 0i32;
                        let p = if nv {
                            ptr::null_mut()
                        } else {
                            &mut v as *mut _
                        };
                        self.timed("fmi2GetIntegerStatus", || unsafe {
                            (f.get_integer_status.unwrap())(comp, kind, p)
                        });
                    }
                    3 => {
                        let mut v = 0i32;
                        let p = if nv {
                            ptr::null_mut()
                        } else {
                            &mut v as *mut _
                        };
                        self.timed("fmi2GetBooleanStatus", || unsafe {
                            (f.get_boolean_status.unwrap())(comp, kind, p)
                        });
                    }
                    _ => {
                        let mut v: fmi2String = ptr::null();
                        let p = if nv {
                            ptr::null_mut()
                        } else {
                            &mut v as *mut _
                        };
                        self.timed("fmi2GetStringStatus", || unsafe {
                            (f.get_string_status.unwrap())(comp, kind, p)
                        });
                    }
                }
            }
            Call::NullComponent(which) => self.null_component(*which),
            Call::BadInstantiate(how) => self.bad_instantiate(*how),
        }
    }

    /// `time` (vr 0) as the instance reports it, NaN if it cannot.
    fn read_time(&mut self) -> f64 {
        let f = self.fx.functions;
        let comp = self.c();
        let mut t = [f64::NAN];
        let s = self.timed("fmi2GetReal(time)", || unsafe {
            (f.get_real.unwrap())(comp, [0u32].as_ptr(), 1, t.as_mut_ptr())
        });
        self.finite("fmi2GetReal(time)", s, &t, &[0]);
        t[0]
    }

    /// One function with a NULL component: fmi2Error (nothing to log to).
    fn null_component(&mut self, which: u8) {
        let f = self.fx.functions;
        let c: fmi2Component = ptr::null_mut();
        let vr = [1u32];
        let mut x = [0.0f64];
        let mut i = [0i32];
        let mut st: fmi2FMUstate = ptr::null_mut();
        let mut size = 0usize;
        let mut status = fmi2Status_fmi2OK;
        // SAFETY: NULL component; all other pointers are valid.
        let s = unsafe {
            match which % 16 {
                0 => (f.setup_experiment.unwrap())(c, 0, 0.0, 0.0, 0, 0.0),
                1 => (f.enter_initialization_mode.unwrap())(c),
                2 => (f.exit_initialization_mode.unwrap())(c),
                3 => (f.terminate.unwrap())(c),
                4 => (f.reset.unwrap())(c),
                5 => (f.get_real.unwrap())(c, vr.as_ptr(), 1, x.as_mut_ptr()),
                6 => (f.set_real.unwrap())(c, vr.as_ptr(), 1, x.as_ptr()),
                7 => (f.get_integer.unwrap())(c, vr.as_ptr(), 1, i.as_mut_ptr()),
                8 => (f.do_step.unwrap())(c, 0.0, 1e-3, 0),
                9 => (f.get_fmu_state.unwrap())(c, &mut st),
                10 => (f.set_fmu_state.unwrap())(c, ptr::null_mut()),
                11 => (f.free_fmu_state.unwrap())(c, &mut st),
                12 => (f.serialized_fmu_state_size.unwrap())(c, ptr::null_mut(), &mut size),
                13 => (f.get_status.unwrap())(c, 0, &mut status),
                14 => (f.set_debug_logging.unwrap())(c, 1, 0, ptr::null()),
                _ => {
                    (f.free_instance.unwrap())(c);
                    fmi2Status_fmi2Error
                }
            }
        };
        self.out.calls += 1;
        self.record.statuses.push(("(NULL component)", s));
        if s != fmi2Status_fmi2Error {
            self.out.violations.push((
                Violation::InvalidStatus,
                format!(
                    "a NULL component returned {}, not fmi2Error",
                    status_name(s)
                ),
            ));
        }
        if !st.is_null() {
            panic!("fmi2GetFMUstate with a NULL component made a state");
        }
    }

    /// fmi2Instantiate with one bad argument; a non-NULL instance is freed.
    fn bad_instantiate(&mut self, how: u8) {
        let guid = self.fx.guid.clone();
        let mut i = Instantiation::new("odd", &guid, how.is_multiple_of(2));
        match how {
            0 => i.name = None,
            1 => i.name = Some(""),
            2 => i.guid = Some("{00000000-0000-0000-0000-000000000000}"),
            3 => i.guid = None,
            4 => i.fmu_type = fmi2Type_fmi2ModelExchange,
            5 => i.null_callbacks = true,
            _ => {
                // Legal: no logger and no resource location.
                i.null_logger = true;
                i.resource_location = None;
            }
        }
        self.out.calls += 1;
        let made = Slave::instantiate(self.fx.functions, &i);
        if how < 6 {
            assert!(
                made.is_err(),
                "fmi2Instantiate accepted bad arguments ({how}: {i:?})"
            );
        }
        // A made instance is freed by its Drop.
        drop(made);
    }

    /// fmi2Reset (unless Fatal), then the fixed scenario, compared with a
    /// fresh instance's.
    fn recover(&mut self, reference: &[u64]) {
        self.record = Record {
            call: "recovery: fmi2Reset + scenario".into(),
            statuses: Vec::new(),
            slowest: Duration::ZERO,
        };
        if self.fatal {
            self.out.records.push(self.record.clone());
            return;
        }
        let f = self.fx.functions;
        let comp = self.c();
        let s = self.timed("fmi2Reset", || unsafe { (f.reset.unwrap())(comp) });
        let result = if s == fmi2Status_fmi2OK {
            let t0 = Instant::now();
            // SAFETY: `comp` is the live instance of this run, just reset
            // to Instantiated.
            let r = unsafe { scenario(self.fx, comp) };
            let dt = t0.elapsed();
            if dt > call_bound() {
                self.out.violations.push((
                    Violation::SlowCall,
                    format!("the recovery scenario took {dt:?}"),
                ));
            }
            r
        } else {
            Err(format!("fmi2Reset returned {}", status_name(s)))
        };
        match result {
            Ok(bits) if bits == reference => {}
            Ok(bits) => {
                let differ: Vec<&str> = self
                    .fx
                    .vars
                    .of_kind(Kind::Real)
                    .iter()
                    .zip(bits.iter().zip(reference))
                    .filter(|(_, (a, b))| a != b)
                    .map(|(vr, _)| self.fx.vars.var(*vr).map_or("?", |v| v.name))
                    .collect();
                self.out.violations.push((
                    Violation::Recovery,
                    format!(
                        "after fmi2Reset the scenario differs from a fresh instance in {differ:?}"
                    ),
                ));
            }
            Err(e) => self.out.violations.push((Violation::Recovery, e)),
        }
        self.out.records.push(self.record.clone());
    }

    /// Frees held states (if `free_states`) and both instances.
    fn finish(&mut self, free_states: bool) {
        if free_states {
            let f = self.fx.functions;
            let mut held: Vec<Held> = self.slots.to_vec();
            held.push(self.foreign);
            for h in held.iter_mut().filter(|h| !h.ptr.is_null()) {
                let comp = self.slaves[h.owner].component();
                // SAFETY: a live handle made by instance `owner`.
                let s = unsafe { (f.free_fmu_state.unwrap())(comp, &mut h.ptr) };
                self.out.calls += 1;
                if !(0..=4).contains(&(s as i64)) {
                    self.out.violations.push((
                        Violation::InvalidStatus,
                        format!("fmi2FreeFMUstate returned {}", s as i64),
                    ));
                }
            }
        }
        // The slaves are freed (fmi2FreeInstance) when `self` drops, before
        // the junk buffers (fields drop in declaration order).
    }
}

fn null_pair<T>(n: &Nulls, vrs: &[u32], vals: &[T]) -> (*const u32, *const T) {
    let k = vrs.len();
    (
        if n.vr && k > 0 {
            ptr::null()
        } else {
            vrs.as_ptr()
        },
        if n.value && k > 0 {
            ptr::null()
        } else {
            vals.as_ptr()
        },
    )
}

// ---------------------------------------------------------------------------
// The sequence fuzzer's tests
// ---------------------------------------------------------------------------

/// Counts printed by a fuzz test.
#[derive(Debug, Default)]
pub struct Counts {
    /// Cases run (shrinking included).
    pub cases: usize,
    /// fmi2 calls made.
    pub calls: usize,
    /// Messages logged.
    pub messages: usize,
    /// Statuses returned.
    pub statuses: [usize; 5],
}

/// The call-sequence fuzzer of one FMU.
pub struct SequenceFuzzer {
    /// The FMU.
    pub fx: Fixture,
    /// Longest sequence.
    pub max_calls: usize,
}

impl SequenceFuzzer {
    /// Runs `cases` random sequences and fails on the first whose outcome
    /// has a violation of kind `property` (shrunk to a minimal sequence,
    /// printed with its trace).
    pub fn check(&self, label: &str, property: Violation, bounded_cases: u32) {
        self.run(
            label,
            &[property],
            STEP_COST_LIMIT_IN_PLACE,
            true,
            bounded_cases,
        );
    }

    /// The time bounds: no call over [`call_bound`], no sequence over
    /// [`sequence_bound`], long steps always drawn. Not shrunk (each try of
    /// a slow case costs its slowness); the trace shows the slow call.
    pub fn check_time_bounds(&self, label: &str, bounded_cases: u32) {
        self.run(
            label,
            &[Violation::SlowCall, Violation::SlowSequence],
            true,
            false,
            bounded_cases,
        );
    }

    fn run(
        &self,
        label: &str,
        properties: &[Violation],
        long_steps: bool,
        shrink: bool,
        bounded_cases: u32,
    ) {
        let cases = budget(bounded_cases);
        let reference = fresh_scenario(&self.fx);
        let counts = RefCell::new(Counts::default());
        let t0 = Instant::now();
        let result = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
            run_cases(
                label,
                cases,
                shrink,
                sequence(self.max_calls, long_steps),
                |seq| {
                    let out = run_sequence(&self.fx, &seq, &reference);
                    let mut c = counts.borrow_mut();
                    c.cases += 1;
                    c.calls += out.calls;
                    c.messages += out.messages;
                    for (a, b) in c.statuses.iter_mut().zip(out.statuses) {
                        *a += b;
                    }
                    let bad: Vec<String> = properties
                        .iter()
                        .flat_map(|p| out.of(p).into_iter().map(move |s| format!("{p:?}: {s}")))
                        .collect();
                    if bad.is_empty() {
                        Ok(())
                    } else {
                        Err(TestCaseError::fail(format!(
                            "{}\ntrace:\n{}",
                            bad.join("\n"),
                            out.trace()
                        )))
                    }
                },
            )
        }));
        let c = counts.into_inner();
        println!(
            "{label}: {cases} sequences requested, {} run (with shrinking), {} calls, {} messages, statuses OK/Warning/Discard/Error/Fatal = {:?}, {:.1} s, seed {}",
            c.cases,
            c.calls,
            c.messages,
            c.statuses,
            t0.elapsed().as_secs_f64(),
            seed()
        );
        if let Err(p) = result {
            std::panic::resume_unwind(p);
        }
    }
}

// ---------------------------------------------------------------------------
// The blob fuzzer
// ---------------------------------------------------------------------------

/// One change to a blob.
#[derive(Debug, Clone)]
#[allow(missing_docs)] // each variant's comment describes its fields
pub enum Mutation {
    /// Flip bit `bit` of byte (`at` mod length).
    FlipBit { at: usize, bit: u8 },
    /// Set byte (`at` mod length) to `value`.
    SetByte { at: usize, value: u8 },
    /// Overwrite the k-th (mod their number) 8-byte window of the source
    /// that holds a plausible f64 (0 or 1e-9 < |x| < 1e9: the snapshot's
    /// states, time and parameters) with `value`.
    PutF64 { at: usize, value: f64 },
    /// Keep (`len` mod length) bytes.
    Truncate { len: usize },
    /// Append bytes.
    Extend(Vec<u8>),
    /// Replace the blob by random bytes.
    Random(Vec<u8>),
    /// Replace the blob by the other FMU's blob.
    Foreign,
}

/// A mutated blob: which source, which changes, and whether the CRC is
/// recomputed afterwards.
#[derive(Debug, Clone)]
pub struct BlobCase {
    /// Index of the source blob.
    pub source: usize,
    /// The changes, in order.
    pub mutations: Vec<Mutation>,
    /// Recompute the trailing CRC-32 after the changes.
    pub fix_crc: bool,
}

fn mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        4 => (any::<usize>(), 0u8..8).prop_map(|(at, bit)| Mutation::FlipBit { at, bit }),
        2 => (any::<usize>(), any::<u8>()).prop_map(|(at, value)| Mutation::SetByte { at, value }),
        4 => (any::<usize>(), prop_oneof![prop::sample::select(SPECIAL_REALS.to_vec()), any::<f64>()]).prop_map(|(at, value)| Mutation::PutF64 { at, value }),
        1 => any::<usize>().prop_map(|len| Mutation::Truncate { len }),
        1 => prop::collection::vec(any::<u8>(), 1..64).prop_map(Mutation::Extend),
        1 => prop::collection::vec(any::<u8>(), 0..512).prop_map(Mutation::Random),
        1 => Just(Mutation::Foreign),
    ]
}

/// Blob cases over `sources` source blobs.
pub fn blob_case(sources: usize, fix_crc: bool) -> impl Strategy<Value = BlobCase> {
    (0..sources, prop::collection::vec(mutation(), 1..4)).prop_map(move |(source, mutations)| {
        BlobCase {
            source,
            mutations,
            fix_crc,
        }
    })
}

/// Offsets of the 8-byte windows of `blob` that decode to a plausible f64.
pub fn f64_offsets(blob: &[u8]) -> Vec<usize> {
    (0..blob.len().saturating_sub(12))
        .filter(|&i| {
            let x = f64::from_le_bytes(blob[i..i + 8].try_into().expect("8 bytes"));
            x == 0.0 || (x.abs() > 1e-9 && x.abs() < 1e9)
        })
        .collect()
}

/// Applies `case` to `blob` (`foreign`: the other FMU's blob).
pub fn mutate(blob: &[u8], foreign: &[u8], case: &BlobCase) -> Vec<u8> {
    let offsets = f64_offsets(blob);
    let mut b = blob.to_vec();
    for m in &case.mutations {
        match m {
            Mutation::FlipBit { at, bit } if !b.is_empty() => {
                let n = b.len();
                b[at % n] ^= 1 << bit;
            }
            Mutation::SetByte { at, value } if !b.is_empty() => {
                let n = b.len();
                b[at % n] = *value;
            }
            Mutation::PutF64 { at, value } if !offsets.is_empty() => {
                let i = offsets[at % offsets.len()];
                if i + 8 <= b.len() {
                    b[i..i + 8].copy_from_slice(&value.to_le_bytes());
                }
            }
            Mutation::Truncate { len } => {
                let n = len % b.len().max(1);
                b.truncate(n);
            }
            Mutation::Extend(x) => b.extend_from_slice(x),
            Mutation::Random(x) => b = x.clone(),
            Mutation::Foreign => b = foreign.to_vec(),
            _ => {}
        }
    }
    if case.fix_crc && b.len() >= 4 {
        let n = b.len() - 4;
        let crc = crate::blob::crc32(&b[..n]);
        b[n..].copy_from_slice(&crc.to_le_bytes());
    }
    b
}

/// The blob fuzzer of one FMU.
pub struct BlobFuzzer {
    /// The FMU.
    pub fx: Fixture,
    /// Real blobs of this FMU: (what, bytes).
    pub sources: Vec<(String, Vec<u8>)>,
    /// The other FMU's blob and where it came from.
    pub foreign: (String, Vec<u8>),
}

/// Counts of the blob fuzzer.
#[derive(Debug, Default)]
struct BlobCounts {
    blobs: usize,
    unchanged: usize,
    accepted: usize,
    refused: usize,
    set_refused: usize,
    steps: usize,
}

impl BlobFuzzer {
    fn report(&self, label: &str, cases: u32, c: &BlobCounts, t0: Instant) {
        println!(
            "{label}: {cases} blobs requested, {} tried (with shrinking), {} unchanged by the mutations (skipped), {} refused by fmi2DeSerializeFMUstate, {} accepted ({} then refused by fmi2SetFMUstate), {} steps after acceptance, {:.1} s, seed {}, sources {:?}, foreign blob {}",
            c.blobs,
            c.unchanged,
            c.refused,
            c.accepted,
            c.set_refused,
            c.steps,
            t0.elapsed().as_secs_f64(),
            seed(),
            self.sources.iter().map(|(n, b)| format!("{n} ({} bytes)", b.len())).collect::<Vec<_>>(),
            self.foreign.0,
        );
    }

    /// Every mutated blob whose CRC is not recomputed is refused with
    /// fmi2Error, and the instance then recovers with fmi2Reset (the fixed
    /// scenario reproduces a fresh instance).
    pub fn check_refused(&self, label: &str, bounded_cases: u32) {
        let cases = budget(bounded_cases);
        let reference = fresh_scenario(&self.fx);
        let counts = RefCell::new(BlobCounts::default());
        let t0 = Instant::now();
        let result = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
            run_cases(
                label,
                cases,
                true,
                blob_case(self.sources.len(), false),
                |case| {
                    let original = &self.sources[case.source].1;
                    let blob = mutate(original, &self.foreign.1, &case);
                    let mut c = counts.borrow_mut();
                    c.blobs += 1;
                    if &blob == original {
                        c.unchanged += 1;
                        return Ok(());
                    }
                    let mut s = Slave::new(self.fx.functions, "blob", &self.fx.guid, false)
                        .expect("instantiate");
                    assert_eq!(s.initialize(0.0, None), fmi2Status_fmi2OK);
                    let mut st = FmuState::null();
                    let status = s.de_serialize_fmu_state(&blob, &mut st);
                    if status != fmi2Status_fmi2Error {
                        c.accepted += 1;
                        if !st.is_null() {
                            s.free_fmu_state(&mut st);
                        }
                        return Err(TestCaseError::fail(format!(
                            "a mutated blob ({} of {} bytes) without a recomputed CRC returned {}",
                            blob.len(),
                            original.len(),
                            status_name(status)
                        )));
                    }
                    c.refused += 1;
                    if !st.is_null() {
                        return Err(TestCaseError::fail(
                            "fmi2DeSerializeFMUstate returned fmi2Error and a state",
                        ));
                    }
                    if s.messages()
                        .iter()
                        .all(|m| m.status != fmi2Status_fmi2Error)
                    {
                        return Err(TestCaseError::fail("the refusal logged no reason"));
                    }
                    let r = s.reset();
                    if r != fmi2Status_fmi2OK {
                        return Err(TestCaseError::fail(format!(
                            "fmi2Reset after the refusal returned {}",
                            status_name(r)
                        )));
                    }
                    // SAFETY: the live instance `s`, reset to Instantiated.
                    match unsafe { scenario(&self.fx, s.component()) } {
                    Ok(bits) if bits == reference => Ok(()),
                    Ok(_) => Err(TestCaseError::fail("after the refusal and fmi2Reset the scenario differs from a fresh instance")),
                    Err(e) => Err(TestCaseError::fail(format!("after the refusal and fmi2Reset: {e}"))),
                }
                },
            )
        }));
        self.report(label, cases, &counts.into_inner(), t0);
        if let Err(p) = result {
            std::panic::resume_unwind(p);
        }
    }

    /// A mutated blob with a recomputed CRC is refused, or accepted; if
    /// accepted and fmi2SetFMUstate accepts it too, no fmi2GetReal under
    /// fmi2OK/fmi2Warning returns a non-finite value during ten steps of
    /// 1 ms from the restored time, and every call ends within the bound.
    /// Not shrunk: an accepted state can make a step take tens of seconds
    /// today, and each shrinking try would pay it again; the failing case
    /// has at most three mutations and is printed.
    pub fn check_accepted_are_finite(&self, label: &str, bounded_cases: u32) {
        let cases = budget(bounded_cases);
        let counts = RefCell::new(BlobCounts::default());
        let reals = self.fx.vars.of_kind(Kind::Real);
        let t0 = Instant::now();
        let result = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
            run_cases(
                label,
                cases,
                false,
                blob_case(self.sources.len(), true),
                |case| {
                    let original = &self.sources[case.source].1;
                    let blob = mutate(original, &self.foreign.1, &case);
                    let mut c = counts.borrow_mut();
                    c.blobs += 1;
                    if &blob == original {
                        c.unchanged += 1;
                        return Ok(());
                    }
                    let mut s = Slave::new(self.fx.functions, "blob", &self.fx.guid, false)
                        .expect("instantiate");
                    assert_eq!(s.initialize(0.0, None), fmi2Status_fmi2OK);
                    let mut st = FmuState::null();
                    let timed = |what: &str,
                                 f: &mut dyn FnMut() -> fmi2Status|
                     -> Result<fmi2Status, TestCaseError> {
                        let t = Instant::now();
                        let r = f();
                        let dt = t.elapsed();
                        if dt > call_bound() {
                            return Err(TestCaseError::fail(format!("{what} took {dt:?}")));
                        }
                        if !(0..=4).contains(&(r as i64)) {
                            return Err(TestCaseError::fail(format!(
                                "{what} returned {}",
                                r as i64
                            )));
                        }
                        Ok(r)
                    };
                    let status = timed("fmi2DeSerializeFMUstate", &mut || {
                        s.de_serialize_fmu_state(&blob, &mut st)
                    })?;
                    if status > fmi2Status_fmi2Warning {
                        c.refused += 1;
                        return Ok(());
                    }
                    c.accepted += 1;
                    let set = timed("fmi2SetFMUstate", &mut || s.set_fmu_state(&st))?;
                    let mut fst = st;
                    s.free_fmu_state(&mut fst);
                    if set > fmi2Status_fmi2Warning {
                        c.set_refused += 1;
                        return Ok(());
                    }
                    let mut values = vec![0.0; reals.len()];
                    let mut check_values =
                        |s: &mut Slave<'_>, when: &str| -> Result<(), TestCaseError> {
                            let g = s.get_real(&reals, &mut values);
                            if g <= fmi2Status_fmi2Warning {
                                for (v, vr) in values.iter().zip(&reals) {
                                    if !v.is_finite() {
                                        let name = self.fx.vars.var(*vr).map_or("?", |v| v.name);
                                        return Err(TestCaseError::fail(format!(
                                        "{when}: fmi2GetReal returned {v} for `{name}` under {}",
                                        status_name(g)
                                    )));
                                    }
                                }
                            }
                            Ok(())
                        };
                    check_values(&mut s, "after fmi2SetFMUstate")?;
                    let mut t = [f64::NAN];
                    if s.get_real(&[0], &mut t) > fmi2Status_fmi2Warning || !t[0].is_finite() {
                        return Ok(());
                    }
                    let (vrs, inputs): (Vec<u32>, Vec<f64>) =
                        self.fx.scenario_inputs.iter().copied().unzip();
                    let mut now = t[0];
                    for _ in 0..10 {
                        s.set_real(&vrs, &inputs);
                        let r = timed("fmi2DoStep", &mut || s.do_step(now, SCENARIO_H))?;
                        c.steps += 1;
                        if r > fmi2Status_fmi2Warning {
                            break;
                        }
                        now += SCENARIO_H;
                        check_values(&mut s, &format!("after fmi2DoStep to t = {now}"))?;
                    }
                    Ok(())
                },
            )
        }));
        self.report(label, cases, &counts.into_inner(), t0);
        if let Err(p) = result {
            std::panic::resume_unwind(p);
        }
    }
}

/// The directory of the test binary's profile (`target/<profile>`), where
/// cargo puts the FMU crates' cdylibs.
pub fn profile_dir() -> Option<PathBuf> {
    let exe = std::env::current_exe().ok()?;
    // target/<profile>/deps/<test binary>
    Some(exe.parent()?.parent()?.to_path_buf())
}

/// The GUID in a kept modelDescription.xml file.
pub fn kept_guid(path: &str) -> Option<String> {
    let xml = std::fs::read_to_string(path).ok()?;
    let at = xml.find(" guid=\"")? + 7;
    Some(xml[at..].split('"').next()?.to_string())
}

/// The other FMU's blob: from its cdylib built in the same profile
/// directory (`lib<library>.so`, loaded with [`crate::load`]),
/// instantiated with the GUID of its kept modelDescription.xml (`kept_xml`) and stepped
/// `steps` times. The two FMU crates cannot be linked into one test binary
/// (both export the `fmi2*` symbols), and the cdylib of the other crate is
/// built by `cargo test --workspace` but not by `cargo test -p <this
/// crate>`, so when it is missing or stale (its GUID differs) the foreign
/// blob is synthesized instead: `own` with the model identifier and GUID
/// replaced by the other model's and the CRC recomputed (a blob a real
/// foreign FMU would write, as far as the layer's checks go).
pub fn foreign_blob(
    library: &str,
    identifier: &str,
    kept_xml: &str,
    own: &[u8],
    own_identifier: &str,
    steps: usize,
) -> (String, Vec<u8>) {
    let guid = kept_guid(kept_xml).expect("the other FMU's kept modelDescription.xml has a GUID");
    if let Some(dir) = profile_dir() {
        let path = dir.join(format!("lib{library}.so"));
        if path.exists() {
            // SAFETY: a cdylib of this workspace exporting the FMI 2.0 API.
            if let Ok(table) = unsafe { crate::load(&path) } {
                // The instance is freed before the table (and its library) is dropped.
                let blob = Slave::new(&table, "foreign", &guid, false)
                    .ok()
                    .map(|mut s| {
                        assert_eq!(s.initialize(0.0, None), fmi2Status_fmi2OK);
                        for k in 0..steps {
                            assert_eq!(s.do_step(k as f64 * 1e-3, 1e-3), fmi2Status_fmi2OK);
                        }
                        blob_of(&mut s)
                    });
                if let Some(blob) = blob {
                    return (format!("{} ({identifier})", path.display()), blob);
                }
            }
        }
    }
    (
        format!("synthesized ({identifier} header on a {own_identifier} payload)"),
        synthesize_foreign(own, identifier, &guid),
    )
}

/// `own` with the model identifier and GUID of the header replaced and the
/// CRC recomputed (layout: crates/fmi2-export/src/snapshot.rs).
pub fn synthesize_foreign(own: &[u8], identifier: &str, guid: &str) -> Vec<u8> {
    let mut at = 12; // magic + version
    let text = |at: &mut usize| {
        let n = u16::from_le_bytes([own[*at], own[*at + 1]]) as usize;
        *at += 2 + n;
    };
    text(&mut at);
    text(&mut at);
    let rest = &own[at..own.len() - 4];
    let mut b = own[..12].to_vec();
    for s in [identifier, guid] {
        b.extend_from_slice(&(s.len() as u16).to_le_bytes());
        b.extend_from_slice(s.as_bytes());
    }
    b.extend_from_slice(rest);
    let crc = crate::blob::crc32(&b);
    b.extend_from_slice(&crc.to_le_bytes());
    b
}
