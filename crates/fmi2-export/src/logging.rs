//! Logging through the master's `fmi2CallbackLogger`.
//!
//! Policy (FMI 2.0 section 2.1.5 lets an FMU report errors whatever the
//! debug-logging setting): messages explaining an fmi2Error or fmi2Fatal
//! return are always sent, under `logStatusError` / `logStatusFatal`;
//! everything else (warnings, events, the model's own categories) only while
//! its category is switched on by fmi2Instantiate's `loggingOn` or
//! fmi2SetDebugLogging. With logging off nothing is formatted or allocated
//! except on the error paths.

use std::ffi::CString;
use std::fmt;

use fmi_sys::fmi2::{
    fmi2CallbackLogger, fmi2ComponentEnvironment, fmi2Status, fmi2Status_fmi2Error,
    fmi2Status_fmi2Fatal, fmi2Status_fmi2OK, fmi2Status_fmi2Warning,
};

use crate::model::Log;

/// The layer's standard log categories, `(name, description)`, declared in
/// `<LogCategories>` before the model's own.
pub const STANDARD_CATEGORIES: &[(&str, &str)] = &[
    (
        "logEvents",
        "State transitions of the instance and FMU state restores",
    ),
    (
        "logStatusWarning",
        "Messages explaining an fmi2Warning return",
    ),
    (
        "logStatusError",
        "Messages explaining an fmi2Error return (always sent)",
    ),
    (
        "logStatusFatal",
        "Messages explaining an fmi2Fatal return (always sent)",
    ),
    ("logAll", "Switches every category on or off"),
];

/// Index of `logEvents` in the category list.
pub(crate) const LOG_EVENTS: usize = 0;
/// Index of `logStatusWarning`.
pub(crate) const LOG_WARNING: usize = 1;
/// Index of `logStatusError`.
const LOG_ERROR: usize = 2;
/// Index of `logStatusFatal`.
const LOG_FATAL: usize = 3;
/// Index of `logAll`.
const LOG_ALL: usize = 4;

/// The master's logger callback and environment pointer.
#[derive(Clone, Copy)]
pub(crate) struct Callback {
    /// `functions->logger` (may be NULL: then nothing is ever sent).
    pub logger: fmi2CallbackLogger,
    /// `functions->componentEnvironment`, passed back unchanged.
    pub environment: fmi2ComponentEnvironment,
}

// SAFETY: the environment pointer is opaque to the FMU and only handed back
// to the master's own callback; FMI 2.0 allows an instance to be used from a
// thread other than the one that created it, so the master must accept its
// callback being called from the thread that calls the instance.
unsafe impl Send for Callback {}

impl Callback {
    /// Calls the logger with `"%s"` as the format and `message` as its single
    /// vararg, so a `%` in a message is never interpreted.
    pub(crate) fn send(
        &self,
        instance: &CString,
        status: fmi2Status,
        category: &CString,
        message: &str,
    ) {
        let Some(logger) = self.logger else { return };
        let text = c_string(message);
        // SAFETY: `logger` is the master's fmi2CallbackLogger; all string
        // arguments are NUL-terminated and outlive the call, and the format
        // "%s" consumes exactly the one `char*` vararg passed.
        unsafe {
            logger(
                self.environment,
                instance.as_ptr(),
                status,
                category.as_ptr(),
                c"%s".as_ptr(),
                text.as_ptr(),
            );
        }
    }
}

/// A C string from text, with any NUL replaced so nothing is lost.
pub(crate) fn c_string(text: &str) -> CString {
    CString::new(text.replace('\0', "\u{FFFD}")).unwrap_or_default()
}

/// The logging side of an instance: callback, instance name, categories and
/// which of them are on.
pub(crate) struct Logger {
    callback: Callback,
    instance_name: CString,
    /// Category names: the standard ones, then the model's.
    names: Vec<&'static str>,
    /// The same names as C strings for the callback.
    c_names: Vec<CString>,
    /// Whether each category is on.
    enabled: Vec<bool>,
}

impl Logger {
    /// A logger for one instance; `logging_on` switches every category on.
    pub(crate) fn new(
        callback: Callback,
        instance_name: &str,
        model_categories: &'static [(&'static str, &'static str)],
        logging_on: bool,
    ) -> Self {
        let names: Vec<&'static str> = STANDARD_CATEGORIES
            .iter()
            .chain(model_categories)
            .map(|(n, _)| *n)
            .collect();
        let c_names = names.iter().map(|n| c_string(n)).collect();
        let enabled = vec![logging_on; names.len()];
        Self {
            callback,
            instance_name: c_string(instance_name),
            names,
            c_names,
            enabled,
        }
    }

    fn index(&self, category: &str) -> Option<usize> {
        self.names.iter().position(|n| *n == category)
    }

    /// fmi2SetDebugLogging: `on` applies to the listed categories, or to all
    /// when the list is empty or contains `logAll`. Returns the names that
    /// are not categories of this FMU (the caller warns about them).
    pub(crate) fn set_debug_logging<'a>(
        &mut self,
        on: bool,
        categories: &[&'a str],
    ) -> Vec<&'a str> {
        let mut unknown = Vec::new();
        if categories.is_empty() {
            self.enabled.iter_mut().for_each(|e| *e = on);
        }
        for category in categories {
            match self.index(category) {
                Some(LOG_ALL) => self.enabled.iter_mut().for_each(|e| *e = on),
                Some(i) => self.enabled[i] = on,
                None => unknown.push(*category),
            }
        }
        unknown
    }

    /// Whether category `index` is on.
    pub(crate) fn is_on(&self, index: usize) -> bool {
        self.enabled[index]
    }

    fn send(&self, status: fmi2Status, index: usize, message: &str) {
        self.callback
            .send(&self.instance_name, status, &self.c_names[index], message);
    }

    /// Logs the reason of an fmi2Error (always sent).
    pub(crate) fn error(&self, args: fmt::Arguments<'_>) {
        self.send(fmi2Status_fmi2Error, LOG_ERROR, &args.to_string());
    }

    /// Logs the reason of an fmi2Fatal (always sent).
    pub(crate) fn fatal(&self, args: fmt::Arguments<'_>) {
        self.send(fmi2Status_fmi2Fatal, LOG_FATAL, &args.to_string());
    }

    /// Logs the reason of an fmi2Warning if `logStatusWarning` is on.
    pub(crate) fn warning(&self, args: fmt::Arguments<'_>) {
        if self.is_on(LOG_WARNING) {
            self.send(fmi2Status_fmi2Warning, LOG_WARNING, &args.to_string());
        }
    }

    /// Logs an event if `logEvents` is on; formats nothing otherwise.
    pub(crate) fn event(&self, args: fmt::Arguments<'_>) {
        if self.is_on(LOG_EVENTS) {
            self.send(fmi2Status_fmi2OK, LOG_EVENTS, &args.to_string());
        }
    }
}

impl Log for Logger {
    fn enabled(&self, category: &str) -> bool {
        self.index(category).is_some_and(|i| self.enabled[i])
    }

    fn log(&self, category: &str, message: &str) {
        if let Some(i) = self.index(category) {
            if self.enabled[i] {
                self.send(fmi2Status_fmi2OK, i, message);
            }
        }
    }
}
