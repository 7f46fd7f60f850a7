//! One FMU instance and the FMI-generic work of every function, in safe
//! Rust. The C-ABI layer ([`crate::abi`]) turns pointers into slices and
//! calls `Instance::call`, which applies the state table, catches panics
//! and keeps the worst status.

use std::ffi::CString;
use std::panic::{catch_unwind, AssertUnwindSafe};

use fmi_sys::fmi2::{
    fmi2FMUstate, fmi2Status, fmi2StatusKind, fmi2StatusKind_fmi2DoStepStatus,
    fmi2StatusKind_fmi2LastSuccessfulTime, fmi2StatusKind_fmi2Terminated, fmi2Status_fmi2Discard,
    fmi2Status_fmi2Error, fmi2Status_fmi2Fatal, fmi2Status_fmi2OK, fmi2Status_fmi2Warning,
};

pub(crate) use crate::access::Incoming;
use crate::access::{self, entry, Access, Fault, Kind};
use crate::declaration;
use crate::logging::{Callback, Logger};
use crate::model::{Causality, Model, Value, Variable};
use crate::plan::Plans;
use crate::snapshot::{self, Snapshot};
use crate::state::{Function, State};

/// `fmi2OK`.
pub(crate) const OK: fmi2Status = fmi2Status_fmi2OK;
/// `fmi2Warning`.
pub(crate) const WARNING: fmi2Status = fmi2Status_fmi2Warning;
/// `fmi2Discard`.
pub(crate) const DISCARD: fmi2Status = fmi2Status_fmi2Discard;
/// `fmi2Error`.
pub(crate) const ERROR: fmi2Status = fmi2Status_fmi2Error;
/// `fmi2Fatal`.
pub(crate) const FATAL: fmi2Status = fmi2Status_fmi2Fatal;

/// Relative tolerance of the communication-point and stop-time checks,
/// applied to `max(|t|, 1 s)`.
pub const TIME_RTOL: f64 = 1e-9;

/// Largest relative error of a step's length that the time's resolution may
/// cause: fmi2DoStep refuses a step `h` from `t` when `(t + h) − t` differs
/// from `h` by more than this fraction of `h` (at t = 1e20 s no step below
/// about 1.6e4 s can be represented).
pub const STEP_RESOLUTION: f64 = 1e-6;

/// The result of the work of one function: a status below fmi2Error, or the
/// reason of an fmi2Error (logged by `Instance::call`).
pub(crate) type Outcome = Result<fmi2Status, String>;

/// A slot for a value leaving through fmi2GetXxx.
pub(crate) enum Outgoing<'a> {
    /// fmi2GetReal.
    Real(&'a mut [f64]),
    /// fmi2GetInteger.
    Integer(&'a mut [i32]),
    /// fmi2GetBoolean.
    Boolean(&'a mut [i32]),
    /// fmi2GetString: the values go to the instance's string buffer.
    String,
}

/// One instance of the model `M`.
pub struct Instance<M: Model> {
    pub(crate) log: Logger,
    pub(crate) state: State,
    model: M,
    /// Current communication point.
    time: f64,
    start_time: f64,
    stop_time: Option<f64>,
    /// Something changed since the last [`Model::update_outputs`].
    dirty: bool,
    guid: String,
    /// Status of the last fmi2DoStep (fmi2OK or fmi2Discard), for fmi2GetStatus.
    last_step: fmi2Status,
    /// The FMU states this instance handed out and has not freed: an
    /// `fmi2FMUstate` is the address of one of these boxes, looked up here
    /// before it is used, and all are freed with the instance.
    states: Vec<Box<Snapshot<M>>>,
    /// Strings returned by the last fmi2GetString, valid until the next call.
    pub(crate) strings: Vec<CString>,
    /// The variables as gets and sets read them, by vr − 1 ([`access`]).
    access: Box<[Access<M>]>,
    /// The lists fmi2GetReal was called with, cut into runs ([`crate::plan`]).
    get_plans: Plans,
    /// The same for fmi2SetReal (a run to set also shares its rules).
    set_plans: Plans,
}

/// How an instance is created (the checked arguments of fmi2Instantiate).
pub(crate) struct Setup<'a> {
    pub callback: Callback,
    pub instance_name: &'a str,
    pub guid: &'a str,
    pub co_simulation: bool,
    pub logging_on: bool,
}

/// The model before a set in `state` that retunes a parameter at a
/// communication point (`retune`), to restore if the new values fail
/// validation (a free function: `set_real` holds a borrow of the plans).
fn backup_for<M: Model>(model: &M, state: State, retune: bool) -> Option<Box<M>> {
    (retune && state == State::StepComplete).then(|| backup(model))
}

/// A copy of `model` on the heap (a retune's backup: out of line and off
/// the stack, which the step path then does not have to reserve).
#[cold]
#[inline(never)]
fn backup<M: Model>(model: &M) -> Box<M> {
    Box::new(model.clone())
}

/// An error message, formatted out of line: the branch that makes it is
/// then known to be cold and laid out away from the step path.
#[cold]
#[inline(never)]
fn cold_message(args: std::fmt::Arguments<'_>) -> String {
    args.to_string()
}

fn describe<M>(v: &Variable<M>, vr: u32) -> String {
    format!("variable `{}` (vr {vr})", v.name)
}

impl<M: Model> Instance<M> {
    /// fmi2Instantiate after the pointer checks: checks the FMU type, the
    /// GUID and the declaration. On failure the reason has been logged.
    pub(crate) fn new(setup: Setup<'_>) -> Option<Box<Self>> {
        let info = M::info();
        let log = Logger::new(
            setup.callback,
            setup.instance_name,
            info.log_categories,
            setup.logging_on,
        );
        let guid = declaration::guid::<M>();
        let refuse = |why: String| {
            log.error(format_args!("fmi2Instantiate: {why}"));
            None
        };
        if !setup.co_simulation {
            return refuse(format!(
                "{} supports Co-Simulation only (fmuType must be fmi2CoSimulation)",
                info.model_identifier
            ));
        }
        if setup.guid != guid {
            return refuse(format!(
                "GUID {} does not match this FMU's GUID {guid}",
                setup.guid
            ));
        }
        if let Err(e) = declaration::check_declaration::<M>() {
            return refuse(e.to_string());
        }
        log.event(format_args!(
            "fmi2Instantiate: instance `{}` created",
            setup.instance_name
        ));
        let start_time = info.default_experiment.start_time;
        Some(Box::new(Self {
            log,
            state: State::Instantiated,
            model: M::default(),
            time: start_time,
            start_time,
            stop_time: None,
            dirty: true,
            guid,
            last_step: OK,
            states: Vec::new(),
            strings: Vec::new(),
            access: access::table::<M>(),
            get_plans: Plans::new(info.variables.len() + 1),
            set_plans: Plans::new(info.variables.len() + 1),
        }))
    }

    /// Runs the work of `function`: state check against the table, the work
    /// under `catch_unwind`, then the worst status decides the next state
    /// (fmi2Error: [`State::Error`]; fmi2Fatal or a panic: [`State::Fatal`]).
    pub(crate) fn call(
        &mut self,
        function: Function,
        work: impl FnOnce(&mut Self) -> Outcome,
    ) -> fmi2Status {
        if !function.allowed_in(self.state) {
            return self.illegal(function);
        }
        // The failures are out of line: what every call runs stays short.
        let status = match catch_unwind(AssertUnwindSafe(|| work(self))) {
            Ok(Ok(status)) => status,
            Ok(Err(reason)) => return self.failed(function, &reason),
            Err(panic) => return self.panicked(function, panic.as_ref()),
        };
        if status == FATAL {
            self.state = State::Fatal;
        } else if status == ERROR {
            self.state = State::Error;
        }
        status
    }

    /// A call the state table does not allow in this state: logged,
    /// fmi2Error (the state becomes Error, unless it is Fatal).
    #[cold]
    #[inline(never)]
    fn illegal(&mut self, function: Function) -> fmi2Status {
        self.log.error(format_args!(
            "{}: illegal call sequence in state {}",
            function.name(),
            self.state
        ));
        if self.state != State::Fatal {
            self.state = State::Error;
        }
        ERROR
    }

    /// The work of `function` failed for `reason`: logged, fmi2Error.
    #[cold]
    #[inline(never)]
    fn failed(&mut self, function: Function, reason: &str) -> fmi2Status {
        self.log
            .error(format_args!("{}: {reason}", function.name()));
        self.state = State::Error;
        ERROR
    }

    /// The model panicked in the work of `function`: logged, fmi2Fatal.
    #[cold]
    #[inline(never)]
    fn panicked(&mut self, function: Function, panic: &(dyn std::any::Any + Send)) -> fmi2Status {
        let what = panic_message(panic);
        self.log.fatal(format_args!(
            "{}: the model panicked ({what}); the instance is unusable",
            function.name()
        ));
        self.state = State::Fatal;
        FATAL
    }

    /// fmi2SetDebugLogging with the category names already decoded.
    pub(crate) fn set_debug_logging(&mut self, on: bool, categories: &[&str]) -> Outcome {
        let unknown = self.log.set_debug_logging(on, categories);
        if unknown.is_empty() {
            return Ok(OK);
        }
        self.log.warning(format_args!(
            "fmi2SetDebugLogging: unknown log categories ignored: {}",
            unknown.join(", ")
        ));
        Ok(WARNING)
    }

    /// fmi2SetupExperiment (a defined tolerance must be positive and
    /// finite; this layer's models do not use it).
    pub(crate) fn setup_experiment(
        &mut self,
        tolerance: Option<f64>,
        start: f64,
        stop: Option<f64>,
    ) -> Outcome {
        if let Some(tol) = tolerance {
            if !(tol.is_finite() && tol > 0.0) {
                return Err(format!("tolerance {tol} is not positive and finite"));
            }
        }
        if !start.is_finite() {
            return Err(format!("startTime {start} is not finite"));
        }
        if let Some(stop) = stop {
            if !(stop.is_finite() && stop >= start) {
                return Err(format!(
                    "stopTime {stop} is not finite or before startTime {start}"
                ));
            }
        }
        self.start_time = start;
        self.stop_time = stop;
        self.time = start;
        Ok(OK)
    }

    /// fmi2EnterInitializationMode.
    pub(crate) fn enter_initialization_mode(&mut self) -> Outcome {
        self.state = State::InitializationMode;
        self.log.event(format_args!(
            "entered InitializationMode at t = {}",
            self.time
        ));
        Ok(OK)
    }

    /// fmi2ExitInitializationMode: validate, initialize, check the model and
    /// every Real value (a parameter set that gives NaN outputs is refused
    /// here, naming the output), go to StepComplete.
    pub(crate) fn exit_initialization_mode(&mut self) -> Outcome {
        self.model.validate().map_err(|e| e.to_string())?;
        self.model
            .initialize(self.start_time, &self.log)
            .map_err(|e| e.to_string())?;
        self.model.check().map_err(|e| e.to_string())?;
        self.time = self.start_time;
        self.model.update_outputs(self.time);
        self.dirty = false;
        if let Some(bad) = non_finite_real(&self.model) {
            return Err(format!(
                "the parameters give {bad} at t = {}; no finite result",
                self.time
            ));
        }
        self.state = State::StepComplete;
        self.log.event(format_args!(
            "initialized; StepComplete at t = {}",
            self.time
        ));
        match self
            .model
            .experiment_warning(self.start_time, self.stop_time)
        {
            Some(message) => {
                self.log
                    .warning(format_args!("fmi2ExitInitializationMode: {message}"));
                Ok(WARNING)
            }
            None => Ok(OK),
        }
    }

    /// fmi2Terminate.
    pub(crate) fn terminate(&mut self) -> Outcome {
        self.state = State::Terminated;
        self.log
            .event(format_args!("terminated at t = {}", self.time));
        Ok(OK)
    }

    /// fmi2Reset: back to the state after fmi2Instantiate (logging settings are kept).
    pub(crate) fn reset(&mut self) -> Outcome {
        let start = M::info().default_experiment.start_time;
        self.model = M::default();
        self.time = start;
        self.start_time = start;
        self.stop_time = None;
        self.dirty = true;
        self.last_step = OK;
        self.strings.clear();
        self.state = State::Instantiated;
        self.log.event(format_args!("reset to Instantiated"));
        Ok(OK)
    }

    /// Whether `v` may be set in the current state ([`access::settable_in`]).
    fn settable(&self, v: &Variable<M>) -> bool {
        access::settable_in(v, self.state)
    }

    /// Checks one value to set; returns its entry of the table. The value
    /// is accepted when [`Access::accepts`] says so (no formatting, no
    /// string comparison: the step path); otherwise [`Instance::refusal`]
    /// finds the reason in the declaration.
    #[inline(always)]
    fn check_set(&self, vr: u32, value: Incoming<'_>) -> Result<&Access<M>, String> {
        match self.access.get((vr as usize).wrapping_sub(1)) {
            Some(a) if a.accepts(self.state, value) => Ok(a),
            _ => Err(self.refusal(vr, value)),
        }
    }

    /// Why `value` cannot be set to `vr` (the first check it fails, in the
    /// order: `time`, unknown reference, type, state, setter, range).
    #[cold]
    #[inline(never)]
    fn refusal(&self, vr: u32, value: Incoming<'_>) -> String {
        match self.explain_set(vr, value) {
            Err(reason) => reason,
            Ok(v) => format!("{} was refused for no known reason", describe(v, vr)),
        }
    }

    /// The checks of a set, one by one, each with its message.
    fn explain_set(&self, vr: u32, value: Incoming<'_>) -> Result<&'static Variable<M>, String> {
        if vr == 0 {
            return Err("`time` (vr 0) is the independent variable and cannot be set".into());
        }
        let v = declaration::variable::<M>(vr)
            .ok_or_else(|| format!("unknown value reference {vr}"))?;
        // Formatted only on the error paths: the step path must not allocate.
        let this = || describe(v, vr);
        if v.value.type_name() != value.type_name() {
            return Err(format!(
                "{} is of type {}, not {}",
                this(),
                v.value.type_name(),
                value.type_name()
            ));
        }
        if !self.settable(v) {
            return Err(format!(
                "{} (causality {:?}, variability {:?}) cannot be set in state {}",
                this(),
                v.causality,
                v.variability,
                self.state
            ));
        }
        if !v.value.has_setter() {
            return Err(format!("{} has no setter", this()));
        }
        match (&v.value, value) {
            (Value::Real { min, max, .. }, Incoming::Real(x)) => {
                if !x.is_finite() {
                    return Err(format!(
                        "{}: {x} is not a finite number; value not applied",
                        this()
                    ));
                }
                if min.is_some_and(|lo| x < lo) || max.is_some_and(|hi| x > hi) {
                    return Err(format!(
                        "{}: {x} is outside [{}, {}]; value not applied",
                        this(),
                        bound(*min, "-inf"),
                        bound(*max, "inf")
                    ));
                }
            }
            (Value::Integer { min, max, .. }, Incoming::Integer(x))
                if min.is_some_and(|lo| x < lo) || max.is_some_and(|hi| x > hi) =>
            {
                return Err(format!(
                    "{}: {x} is outside [{}, {}]; value not applied",
                    this(),
                    bound(*min, "-inf"),
                    bound(*max, "inf")
                ));
            }
            (Value::String { .. }, Incoming::String(s)) => match s {
                None => return Err(format!("{}: the value is a NULL pointer", this())),
                Some(s) if s.to_str().is_err() => {
                    return Err(format!("{}: the value is not UTF-8", this()))
                }
                Some(_) => {}
            },
            _ => {}
        }
        Ok(v)
    }

    /// fmi2SetXxx: checks every value first (nothing is applied if one is
    /// refused), applies them, and after a tunable parameter changed at a
    /// communication point validates the model, restoring the old values if
    /// validation fails.
    pub(crate) fn set<'v>(
        &mut self,
        vrs: &[u32],
        value: impl Fn(usize) -> Incoming<'v>,
    ) -> Outcome {
        let mut retune = false;
        for (k, &vr) in vrs.iter().enumerate() {
            retune |= self.check_set(vr, value(k))?.parameter;
        }
        let backup = backup_for(&self.model, self.state, retune);
        for (k, &vr) in vrs.iter().enumerate() {
            if let Some(a) = self.access.get((vr as usize).wrapping_sub(1)) {
                a.apply(&mut self.model, value(k));
            }
        }
        self.applied(backup)
    }

    /// fmi2SetReal: [`Instance::set`] for Real values, which checks a run
    /// of consecutive value references declared as consecutive elements of
    /// one block ([`crate::RealSet::Element`]) against its first entry, in
    /// one pass over its values, and stores it with one call of the block's
    /// setter. The runs of a list are found once ([`crate::plan`]).
    pub(crate) fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Outcome {
        debug_assert_eq!(vrs.len(), values.len());
        let table = &self.access;
        let segments = self
            .set_plans
            .segments(vrs, &|k| access::set_run(table, vrs, k));
        let retune = match access::check_reals(table, self.state.bit(), vrs, values, segments) {
            Ok(retune) => retune,
            Err(k) => return Err(self.refusal(vrs[k], Incoming::Real(values[k]))),
        };
        let backup = backup_for(&self.model, self.state, retune);
        access::store_reals(table, &mut self.model, vrs, values, segments);
        self.applied(backup)
    }

    /// After a set: the outputs are stale; a retuned model (`backup` is
    /// its previous self) is validated, and restored if it fails.
    fn applied(&mut self, backup: Option<Box<M>>) -> Outcome {
        self.dirty = true;
        match backup {
            Some(backup) => self.retuned(backup),
            None => Ok(OK),
        }
    }

    /// A set that retuned a parameter: the model validated, restored to
    /// `backup` if it fails, else told its parameters changed.
    #[cold]
    #[inline(never)]
    #[expect(
        clippy::boxed_local,
        reason = "the backup is a whole model: it stays on the heap until it is restored"
    )]
    fn retuned(&mut self, backup: Box<M>) -> Outcome {
        if let Err(e) = self.model.validate() {
            self.model = *backup;
            return Err(format!("{e}; the previous parameter values are kept"));
        }
        self.model.parameters_changed(self.time);
        Ok(OK)
    }

    /// fmi2GetXxx: updates direct-feedthrough outputs if anything changed,
    /// then reads every value (`time` is vr 0).
    pub(crate) fn get(&mut self, vrs: &[u32], out: Outgoing<'_>) -> Outcome {
        if self.dirty && !vrs.is_empty() {
            self.model.update_outputs(self.time);
            self.dirty = false;
        }
        // One loop per type: the type is matched once per call; a value
        // costs a look-up in the table and its getter (Reals: a segment of
        // the list's plan, one accessor call for a run).
        let table = &self.access;
        let kind_of = |vr: u32| entry(table, vr).map(|a| &a.kind);
        match out {
            Outgoing::Real(o) => {
                debug_assert_eq!(o.len(), vrs.len());
                let segments = self
                    .get_plans
                    .segments(vrs, &|k| access::get_run(table, vrs, k));
                if let Err(fault) =
                    access::read_reals(table, &self.model, self.time, vrs, o, segments)
                {
                    return Err(match fault {
                        Fault::NonFinite(vr, x) => self.non_finite(vr, x),
                        Fault::Short(vr) => self.short_slice(vr),
                        Fault::NotReal(vr) => self.get_refusal(vr, "Real"),
                    });
                }
            }
            Outgoing::Integer(o) => {
                debug_assert_eq!(o.len(), vrs.len());
                for (slot, &vr) in o.iter_mut().zip(vrs) {
                    *slot = match kind_of(vr) {
                        Some(Kind::Integer { get, .. }) => get(&self.model),
                        _ => return Err(self.get_refusal(vr, "Integer")),
                    };
                }
            }
            Outgoing::Boolean(o) => {
                debug_assert_eq!(o.len(), vrs.len());
                for (slot, &vr) in o.iter_mut().zip(vrs) {
                    *slot = match kind_of(vr) {
                        Some(Kind::Boolean { get, .. }) => i32::from(get(&self.model)),
                        _ => return Err(self.get_refusal(vr, "Boolean")),
                    };
                }
            }
            Outgoing::String => {
                self.strings.clear();
                for &vr in vrs {
                    let Some(Kind::String { get, .. }) = kind_of(vr) else {
                        return Err(self.get_refusal(vr, "String"));
                    };
                    let s = CString::new(get(&self.model))
                        .map_err(|_| format!("{}: the value contains NUL", self.describe_vr(vr)))?;
                    self.strings.push(s);
                }
            }
        }
        Ok(OK)
    }

    /// `variable `NAME` (vr N)` for the message of a refused get.
    fn describe_vr(&self, vr: u32) -> String {
        declaration::variable::<M>(vr).map_or_else(|| format!("vr {vr}"), |v| describe(v, vr))
    }

    /// Why `vr` cannot be read as a `wanted` (Real, Integer, ...).
    #[cold]
    #[inline(never)]
    fn get_refusal(&self, vr: u32, wanted: &str) -> String {
        match declaration::variable::<M>(vr) {
            _ if vr == 0 => format!("`time` (vr 0) is of type Real, not {wanted}"),
            None => format!("unknown value reference {vr}"),
            Some(v) => format!(
                "{} is of type {}, not {wanted}",
                describe(v, vr),
                v.value.type_name()
            ),
        }
    }

    /// The message for an element accessor whose slice is shorter than its
    /// declaration (a model whose array changed length).
    #[cold]
    #[inline(never)]
    fn short_slice(&self, vr: u32) -> String {
        format!(
            "{}: the model's array holds fewer elements than declared",
            self.describe_vr(vr)
        )
    }

    /// The message for a non-finite value about to be returned.
    #[cold]
    #[inline(never)]
    fn non_finite(&self, vr: u32, x: f64) -> String {
        let what = declaration::variable::<M>(vr)
            .map_or_else(|| "`time` (vr 0)".to_string(), |v| describe(v, vr));
        format!(
            "{what} is {x} at t = {}: a non-finite value is never returned",
            self.time
        )
    }

    /// fmi2DoStep: checks the communication point, step size and stop time,
    /// then advances the model from where the instance stands (the time its
    /// outputs belong to, which `t` matches within [`TIME_RTOL`]) to exactly
    /// the master's `t + h`: the instance never drifts from the master's
    /// grid, and a sample taken at the step's start is the one whose outputs
    /// the master read. A step the time cannot resolve ([`STEP_RESOLUTION`])
    /// is refused. A model that stops early ([`crate::ModelError::stopped`])
    /// makes the step fmi2Discard: the instance stands at the time reached
    /// (fmi2LastSuccessfulTime) in StepFailed. After a completed step
    /// [`Model::check`] must pass, else fmi2Error.
    pub(crate) fn do_step(&mut self, t: f64, h: f64) -> Outcome {
        if !(h.is_finite() && h > 0.0) {
            return Err(cold_message(format_args!(
                "communicationStepSize {h} is not positive and finite"
            )));
        }
        if !t.is_finite() || (t - self.time).abs() > TIME_RTOL * self.time.abs().max(1.0) {
            return Err(cold_message(format_args!(
                "currentCommunicationPoint {t} is not where the instance stands (t = {})",
                self.time
            )));
        }
        let end = t + h;
        if let Some(stop) = self.stop_time {
            if end > stop + TIME_RTOL * stop.abs().max(1.0) {
                return Err(cold_message(format_args!(
                    "a step of {h} from {t} would pass the stop time {stop}"
                )));
            }
        }
        let start = self.time;
        if !end.is_finite() || ((end - t) - h).abs() > STEP_RESOLUTION * h || end <= start {
            return Err(cold_message(format_args!(
                "a step of {h} from {t} cannot be represented: the time's resolution there \
                 is {:e} s",
                ulp(t)
            )));
        }
        if M::OUTPUTS_BEFORE_STEP && self.dirty {
            self.model.update_outputs(start);
        }
        self.dirty = true;
        match self.model.do_step(start, end - start, &self.log) {
            Ok(()) => {}
            Err(e) => match e.stopped_at {
                Some(at) if at > start && at < end => {
                    self.time = at;
                    self.last_step = DISCARD;
                    self.state = State::StepFailed;
                    self.log.warning(format_args!(
                        "fmi2DoStep: the step from {start} to {end} stopped at t = {at}: {}; \
                         fmi2LastSuccessfulTime is {at}",
                        e.message
                    ));
                    return Ok(DISCARD);
                }
                _ => return Err(cold_message(format_args!("at t = {start}: {e}"))),
            },
        }
        self.model.check().map_err(|e| {
            cold_message(format_args!(
                "the step from {start} to {end} gave an invalid state: {e}"
            ))
        })?;
        self.time = end;
        self.last_step = OK;
        Ok(OK)
    }

    /// fmi2GetStatus (only `fmi2DoStepStatus` is defined: steps are
    /// synchronous, so it is the status of the last step, fmi2OK or
    /// fmi2Discard).
    pub(crate) fn get_status(&self, kind: fmi2StatusKind, value: &mut fmi2Status) -> Outcome {
        if kind == fmi2StatusKind_fmi2DoStepStatus {
            *value = self.last_step;
            return Ok(OK);
        }
        Ok(self.undefined_status("fmi2GetStatus", kind))
    }

    /// fmi2GetRealStatus (`fmi2LastSuccessfulTime`: the time the instance
    /// stands at, after a completed step its end, after fmi2Discard the time
    /// the model reached).
    pub(crate) fn get_real_status(&self, kind: fmi2StatusKind, value: &mut f64) -> Outcome {
        if kind == fmi2StatusKind_fmi2LastSuccessfulTime {
            *value = self.time;
            return Ok(OK);
        }
        Ok(self.undefined_status("fmi2GetRealStatus", kind))
    }

    /// fmi2GetBooleanStatus (`fmi2Terminated`: this layer's models never ask
    /// to end the run; after fmi2Discard the master may restore an FMU state
    /// and retry with smaller steps).
    pub(crate) fn get_boolean_status(&self, kind: fmi2StatusKind, value: &mut i32) -> Outcome {
        if kind == fmi2StatusKind_fmi2Terminated {
            *value = 0;
            return Ok(OK);
        }
        Ok(self.undefined_status("fmi2GetBooleanStatus", kind))
    }

    /// A status kind that is not defined for the function: fmi2Discard.
    pub(crate) fn undefined_status(&self, function: &str, kind: fmi2StatusKind) -> fmi2Status {
        self.log.warning(format_args!(
            "{function}: status kind {kind} is not provided (no asynchronous steps)"
        ));
        DISCARD
    }

    /// A snapshot of everything.
    fn snapshot(&self) -> Snapshot<M> {
        Snapshot {
            model: self.model.clone(),
            time: self.time,
            start_time: self.start_time,
            stop_time: self.stop_time,
            state: self.state,
        }
    }

    /// The registry slot of the handle `h`: one of this instance's live FMU
    /// states, compared by address (nothing behind `h` is read).
    fn slot(&self, h: fmi2FMUstate) -> Result<usize, String> {
        if h.is_null() {
            return Err("FMUstate is a NULL pointer".into());
        }
        self.states
            .iter()
            .position(|b| std::ptr::eq(&**b as *const Snapshot<M>, h.cast()))
            .ok_or_else(|| {
                "FMUstate is not a live state of this instance (freed, of another instance, \
                 or not an FMU state)"
                    .to_string()
            })
    }

    /// Puts `snapshot` in the registry: into the state `previous` if it is
    /// one of ours (FMI lets the FMU overwrite a state it returned before),
    /// else (NULL) in a new slot. Returns the handle.
    fn keep(
        &mut self,
        previous: fmi2FMUstate,
        snapshot: Snapshot<M>,
    ) -> Result<fmi2FMUstate, String> {
        if previous.is_null() {
            self.states.push(Box::new(snapshot));
        } else {
            let k = self.slot(previous)?;
            *self.states[k] = snapshot;
            let last = self.states.len() - 1;
            self.states.swap(k, last);
        }
        let b = self.states.last().expect("just stored");
        Ok((&**b as *const Snapshot<M>).cast_mut().cast())
    }

    /// fmi2GetFMUstate: a snapshot of everything, stored in `previous` or a
    /// new slot.
    pub(crate) fn get_fmu_state(&mut self, previous: fmi2FMUstate) -> Result<fmi2FMUstate, String> {
        let snapshot = self.snapshot();
        self.keep(previous, snapshot)
    }

    /// fmi2SetFMUstate: continue from the state `h` (the state machine state
    /// included).
    pub(crate) fn set_fmu_state(&mut self, h: fmi2FMUstate) -> Outcome {
        let k = self.slot(h)?;
        let s = &self.states[k];
        if !restorable(s.state) {
            return Err(format!(
                "the FMU state was taken in state {}, which cannot be restored",
                s.state
            ));
        }
        self.model.clone_from(&s.model);
        self.time = s.time;
        self.start_time = s.start_time;
        self.stop_time = s.stop_time;
        self.state = s.state;
        self.last_step = if s.state == State::StepFailed {
            DISCARD
        } else {
            OK
        };
        self.dirty = true;
        self.log.event(format_args!(
            "FMU state restored: {} at t = {}",
            self.state, self.time
        ));
        Ok(OK)
    }

    /// fmi2FreeFMUstate of a non-NULL handle.
    pub(crate) fn free_fmu_state(&mut self, h: fmi2FMUstate) -> Outcome {
        let k = self.slot(h)?;
        drop(self.states.swap_remove(k));
        Ok(OK)
    }

    /// fmi2SerializeFMUstate / fmi2SerializedFMUstateSize: the blob of the
    /// state `h`, which must pass the checks a blob gets when it is read.
    pub(crate) fn serialize(&self, h: fmi2FMUstate) -> Result<Vec<u8>, String> {
        let s = &self.states[self.slot(h)?];
        check_snapshot(s).map_err(|e| format!("the FMU state cannot be serialized: {e}"))?;
        snapshot::serialize(s, M::info().model_identifier, &self.guid).map_err(|e| e.to_string())
    }

    /// fmi2DeSerializeFMUstate: checks and decodes a blob, holds what it
    /// says to the rules of a state this FMU could have made
    /// ([`check_snapshot`]), lets the model rebuild what serde skipped and
    /// check itself, and stores it in `previous` or a new slot.
    pub(crate) fn deserialize(
        &mut self,
        blob: &[u8],
        previous: fmi2FMUstate,
    ) -> Result<fmi2FMUstate, String> {
        let mut s = snapshot::deserialize::<M>(blob, M::info().model_identifier, &self.guid)
            .map_err(|e| e.to_string())?;
        let refuse = |e: String| format!("the serialized state is refused: {e}");
        check_snapshot(&s).map_err(refuse)?;
        s.model
            .after_deserialize()
            .map_err(|e| refuse(e.to_string()))?;
        if initialized(s.state) {
            s.model.check().map_err(|e| refuse(e.to_string()))?;
        }
        self.keep(previous, s)
    }

    /// Number of live FMU states of this instance.
    pub fn fmu_states(&self) -> usize {
        self.states.len()
    }

    /// Logs the reason of an unsupported optional function and fails.
    pub(crate) fn unsupported(&self, what: &str) -> Outcome {
        Err(format!("not supported by this FMU ({what})"))
    }
}

/// Whether an FMU state taken in `state` can be restored: not the states an
/// instance is never left in at a call's end, nor Fatal.
fn restorable(state: State) -> bool {
    !matches!(
        state,
        State::StartAndEnd | State::StepInProgress | State::StepCanceled | State::Fatal
    )
}

/// Whether the model of a snapshot in `state` went through
/// fmi2ExitInitializationMode (Error: it may have; it is held to the rules).
fn initialized(state: State) -> bool {
    !matches!(state, State::Instantiated | State::InitializationMode)
}

/// The first Real variable of `model` whose value is not finite, described.
fn non_finite_real<M: Model>(model: &M) -> Option<String> {
    M::info()
        .variables
        .iter()
        .enumerate()
        .find_map(|(i, v)| match &v.value {
            Value::Real { get, .. } if !get.read(model).is_finite() => Some(format!(
                "{} = {}",
                describe(v, i as u32 + 1),
                get.read(model)
            )),
            _ => None,
        })
}

/// The rules a snapshot must satisfy to be serialized or accepted from a
/// blob: a restorable state, finite times in order, every input and
/// parameter as fmi2SetXxx would accept it (finite, within min/max), and
/// once initialized every variable within its declared bounds, the
/// parameters valid as a whole ([`Model::validate`]) and every number of the
/// model finite.
fn check_snapshot<M: Model>(s: &Snapshot<M>) -> Result<(), String> {
    if !restorable(s.state) {
        return Err(format!("it was taken in state {}", s.state));
    }
    if !(s.time.is_finite() && s.start_time.is_finite()) {
        return Err(format!(
            "its time {} or start time {} is not finite",
            s.time, s.start_time
        ));
    }
    let slack = |t: f64| TIME_RTOL * t.abs().max(1.0);
    if s.time < s.start_time - slack(s.start_time) {
        return Err(format!(
            "its time {} is before its start time {}",
            s.time, s.start_time
        ));
    }
    if let Some(stop) = s.stop_time {
        if !(stop.is_finite() && stop >= s.start_time && s.time <= stop + slack(stop)) {
            return Err(format!(
                "its stop time {stop} is not finite or not after its start {} and time {}",
                s.start_time, s.time
            ));
        }
    }
    let initialized = initialized(s.state);
    for (i, v) in M::info().variables.iter().enumerate() {
        // Outputs and locals have their values (and bounds) only once
        // initialized; inputs and parameters always.
        if !(initialized || matches!(v.causality, Causality::Input | Causality::Parameter)) {
            continue;
        }
        let this = || describe(v, i as u32 + 1);
        match &v.value {
            Value::Real { get, min, max, .. } => {
                let x = get.read(&s.model);
                if !x.is_finite() {
                    return Err(format!("it holds a non-finite number: {} = {x}", this()));
                }
                if min.is_some_and(|lo| x < lo) || max.is_some_and(|hi| x > hi) {
                    return Err(format!(
                        "{} = {x} is outside [{}, {}]",
                        this(),
                        bound(*min, "-inf"),
                        bound(*max, "inf")
                    ));
                }
            }
            Value::Integer { get, min, max, .. } => {
                let x = get(&s.model);
                if min.is_some_and(|lo| x < lo) || max.is_some_and(|hi| x > hi) {
                    return Err(format!(
                        "{} = {x} is outside [{}, {}]",
                        this(),
                        bound(*min, "-inf"),
                        bound(*max, "inf")
                    ));
                }
            }
            Value::Boolean { .. } | Value::String { .. } => {}
        }
    }
    if initialized {
        s.model.validate().map_err(|e| e.to_string())?;
        if let Some(path) = snapshot::first_non_finite(&s.model) {
            return Err(format!("it holds a non-finite number: model.{path}"));
        }
    }
    Ok(())
}

/// The spacing of f64 values at `t` (the time's resolution there).
fn ulp(t: f64) -> f64 {
    let a = t.abs();
    if a.is_finite() {
        f64::from_bits(a.to_bits() + 1) - a
    } else {
        f64::INFINITY
    }
}

/// A declared bound as text, `open` when there is none.
fn bound<T: std::fmt::Display>(x: Option<T>, open: &str) -> String {
    x.map_or_else(|| open.to_string(), |x| x.to_string())
}

/// The text of a panic payload.
fn panic_message(payload: &(dyn std::any::Any + Send)) -> String {
    payload
        .downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| payload.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "non-text panic payload".into())
}

#[cfg(test)]
#[path = "instance/element_tests.rs"]
mod element_tests;

#[cfg(test)]
mod tests {
    use std::ffi::CStr;

    use super::*;
    use crate::spring::Spring;
    use crate::state::ALL_STATES;

    fn instance() -> Box<Instance<Spring>> {
        Instance::new(Setup {
            callback: Callback {
                logger: None,
                environment: std::ptr::null_mut(),
            },
            instance_name: "accepts",
            guid: &declaration::guid::<Spring>(),
            co_simulation: true,
            logging_on: false,
        })
        .expect("the spring instantiates")
    }

    /// The step path's check (the table) accepts exactly the values the
    /// declaration's checks find no fault in: every value reference (and
    /// two past the last), every state, values of every type inside, at and
    /// outside the limits, non-finite, NULL and non-UTF-8.
    #[test]
    fn accepts_is_exactly_what_refusal_finds_no_fault_in() {
        use Incoming::{Boolean, Integer, Real, String};
        let mut i = instance();
        let text = CString::new("spring 2").expect("no NUL");
        let not_utf8: &CStr = c"\xff";
        let values = [
            Real(0.0),
            Real(1.5),
            Real(-1e300),
            Real(1e300),
            Real(f64::NAN),
            Real(f64::INFINITY),
            Real(f64::NEG_INFINITY),
            Integer(0),
            Integer(2),
            Integer(3),
            Integer(-1),
            Integer(i32::MIN),
            Integer(i32::MAX),
            Boolean(true),
            Boolean(false),
            String(None),
            String(Some(&text)),
            String(Some(not_utf8)),
        ];
        let n = Spring::info().variables.len() as u32;
        let (mut accepted, mut refused) = (0, 0);
        for state in ALL_STATES {
            i.state = state;
            for vr in 0..=n + 2 {
                for &v in &values {
                    let fast = i.check_set(vr, v).is_ok();
                    let slow = i.explain_set(vr, v).map(|v| v.name);
                    assert_eq!(fast, slow.is_ok(), "vr {vr} in {state}, {v:?}: {slow:?}");
                    if fast {
                        accepted += 1;
                    } else {
                        refused += 1;
                    }
                }
            }
        }
        assert!(
            accepted >= 40 && refused >= 1000,
            "{accepted} accepted, {refused} refused"
        );
    }

    /// fmi2SetReal's own path (`set_real`) does what the generic `set` does
    /// with the same values: the outcome, the message of a refusal, the
    /// parameters and input afterwards and the outputs' staleness; for
    /// short and long calls, a refused value anywhere in
    /// the call (nothing applied), and parameters retuned at a
    /// communication point, valid and not (the old values kept).
    #[test]
    fn set_real_does_what_set_does() {
        // Value references of the spring: mass 1, stiffness 2, damping 3,
        // x0 4, force 5, x 6 (an output).
        let many: Vec<u32> = vec![5; 40];
        let ramp: Vec<f64> = (0..many.len()).map(|k| k as f64).collect();
        let mut bad_late = ramp.clone();
        *bad_late.last_mut().expect("not empty") = 2e6;
        let cases: [(State, &[u32], &[f64]); 9] = [
            (State::Instantiated, &[1, 5], &[2.0, 3.0]),
            (State::Instantiated, &[5, 6], &[1.0, 1.0]),
            (State::Instantiated, &[5, 1], &[1.0, 2e7]),
            (State::Instantiated, &[5], &[f64::NAN]),
            (State::Instantiated, &many, &ramp),
            (State::Instantiated, &many, &bad_late),
            (State::StepComplete, &[2, 5], &[50.0, 4.0]),
            (State::StepComplete, &[5, 2], &[4.0, 1e9]),
            (State::StepComplete, &[1], &[2.0]),
        ];
        let fields = |i: &Instance<Spring>| {
            let m = &i.model;
            ([m.mass, m.stiffness, m.damping, m.x0, m.force], i.dirty)
        };
        for (state, vrs, values) in cases {
            let (mut fast, mut slow) = (instance(), instance());
            for i in [&mut fast, &mut slow] {
                i.state = state;
                i.dirty = false;
            }
            let a = fast.set_real(vrs, values);
            let b = slow.set(vrs, |k| Incoming::Real(values[k]));
            let what = format!("{} values in {state}: {b:?}", vrs.len());
            assert_eq!(a, b, "{what}");
            assert_eq!(fields(&fast), fields(&slow), "{what}");
        }
    }
}
