//! The step path's view of the variables: per value reference, its
//! accessors, its limits and the states in which it may be set, packed in
//! one table per instance.
//!
//! A declaration ([`Variable`]) carries what the XML and the documentation
//! need (names, description, units, dependencies): 136 bytes on a 64-bit
//! target, against 48 for an entry of the table (test
//! `an_entry_is_at_most_48_bytes_and_under_half_a_declaration`); a master
//! gets and sets dozens of values at every communication point. Reading them
//! through this table touches fewer, contiguous cache lines, and each check
//! is a comparison or a bit test. The declarations
//! stay the reference: the table is built from them ([`table`]), and a value
//! the table refuses is explained from them (`Instance::refusal`).

use std::ffi::CStr;

use crate::model::{Causality, Initial, Model, Value, Variability, Variable};
use crate::state::{Mask, State, ALL_STATES};

/// One variable as the step path sees it.
pub(crate) struct Access<M: 'static> {
    /// Type, accessors and limits.
    pub kind: Kind<M>,
    /// The states in which the variable may be set ([`settable_in`]).
    pub settable: Mask,
    /// A parameter: setting it at a communication point revalidates the model.
    pub parameter: bool,
}

/// Type, accessors and limits of one variable; an absent limit is the
/// type's extreme (−∞/∞, `i32::MIN`/`i32::MAX`), which no checked value
/// passes.
pub(crate) enum Kind<M: 'static> {
    /// `<Real>`.
    Real {
        get: fn(&M) -> f64,
        set: Option<fn(&mut M, f64)>,
        min: f64,
        max: f64,
    },
    /// `<Integer>`.
    Integer {
        get: fn(&M) -> i32,
        set: Option<fn(&mut M, i32)>,
        min: i32,
        max: i32,
    },
    /// `<Boolean>`.
    Boolean {
        get: fn(&M) -> bool,
        set: Option<fn(&mut M, bool)>,
    },
    /// `<String>`.
    String {
        get: fn(&M) -> &str,
        set: Option<fn(&mut M, &str)>,
    },
}

/// The table of `M`: entry `vr − 1` for value reference `vr` (0 is `time`,
/// which has no entry).
pub(crate) fn table<M: Model>() -> Box<[Access<M>]> {
    M::info().variables.iter().map(Access::of).collect()
}

impl<M: 'static> Access<M> {
    /// The entry of `v`.
    fn of(v: &Variable<M>) -> Self {
        let kind = match v.value {
            Value::Real {
                get, set, min, max, ..
            } => Kind::Real {
                get,
                set,
                min: min.unwrap_or(f64::NEG_INFINITY),
                max: max.unwrap_or(f64::INFINITY),
            },
            Value::Integer { get, set, min, max } => Kind::Integer {
                get,
                set,
                min: min.unwrap_or(i32::MIN),
                max: max.unwrap_or(i32::MAX),
            },
            Value::Boolean { get, set } => Kind::Boolean { get, set },
            Value::String { get, set } => Kind::String { get, set },
        };
        let settable = ALL_STATES
            .iter()
            .filter(|&&s| settable_in(v, s))
            .fold(0, |mask, s| mask | s.bit());
        Access {
            kind,
            settable,
            parameter: v.causality == Causality::Parameter,
        }
    }

    /// Whether `value` may be set to this variable in `state`: a value of
    /// its type, a setter, settable in `state`, a finite value within its
    /// limits, a String not NULL and UTF-8.
    #[inline(always)]
    pub fn accepts(&self, state: State, value: Incoming<'_>) -> bool {
        if self.settable & state.bit() == 0 {
            return false;
        }
        match (&self.kind, value) {
            (
                Kind::Real {
                    set: Some(_),
                    min,
                    max,
                    ..
                },
                Incoming::Real(x),
            ) => x.is_finite() && x >= *min && x <= *max,
            (
                Kind::Integer {
                    set: Some(_),
                    min,
                    max,
                    ..
                },
                Incoming::Integer(x),
            ) => x >= *min && x <= *max,
            (Kind::Boolean { set: Some(_), .. }, Incoming::Boolean(_)) => true,
            (Kind::String { set: Some(_), .. }, Incoming::String(Some(s))) => s.to_str().is_ok(),
            _ => false,
        }
    }

    /// Stores an accepted value ([`Access::accepts`]).
    #[inline(always)]
    pub fn apply(&self, model: &mut M, value: Incoming<'_>) {
        match (&self.kind, value) {
            (Kind::Real { set: Some(set), .. }, Incoming::Real(x)) => set(model, x),
            (Kind::Integer { set: Some(set), .. }, Incoming::Integer(x)) => set(model, x),
            (Kind::Boolean { set: Some(set), .. }, Incoming::Boolean(x)) => set(model, x),
            (Kind::String { set: Some(set), .. }, Incoming::String(Some(s))) => {
                set(model, s.to_str().unwrap_or_default())
            }
            _ => {}
        }
    }
}

/// A value arriving through fmi2SetXxx.
#[derive(Debug, Clone, Copy)]
pub(crate) enum Incoming<'a> {
    /// fmi2SetReal.
    Real(f64),
    /// fmi2SetInteger.
    Integer(i32),
    /// fmi2SetBoolean (any non-zero fmi2Boolean is true).
    Boolean(bool),
    /// fmi2SetString; `None` for a NULL pointer.
    String(Option<&'a CStr>),
}

impl Incoming<'_> {
    /// The FMI type name of the value.
    pub fn type_name(&self) -> &'static str {
        match self {
            Incoming::Real(_) => "Real",
            Incoming::Integer(_) => "Integer",
            Incoming::Boolean(_) => "Boolean",
            Incoming::String(_) => "String",
        }
    }
}

/// Whether `v` may be set in `state` (FMI 2.0 section 4.2.4, the
/// fmi2SetXxx footnotes of the state table), whatever the value.
pub(crate) fn settable_in<M>(v: &Variable<M>, state: State) -> bool {
    use State::{InitializationMode as Init, Instantiated, StepComplete};
    if v.variability == Variability::Constant {
        return false;
    }
    match v.causality {
        Causality::Output | Causality::CalculatedParameter => false,
        Causality::Parameter => match v.variability {
            Variability::Fixed => matches!(state, Instantiated | Init),
            Variability::Tunable => matches!(state, Instantiated | Init | StepComplete),
            _ => false,
        },
        Causality::Input => matches!(state, Instantiated | Init | StepComplete),
        Causality::Local => match state {
            Instantiated => matches!(
                v.effective_initial(),
                Some(Initial::Exact | Initial::Approx)
            ),
            Init => v.effective_initial() == Some(Initial::Exact),
            _ => false,
        },
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::spring::Spring;

    /// The point of the table: an entry is a fraction of a declaration, so
    /// a get or set of many values reads few cache lines.
    #[test]
    fn an_entry_is_at_most_48_bytes_and_under_half_a_declaration() {
        let (entry, declaration) = (
            std::mem::size_of::<Access<Spring>>(),
            std::mem::size_of::<Variable<Spring>>(),
        );
        println!("table entry {entry} B, declaration {declaration} B");
        assert!(entry <= 48, "{entry}");
        assert!(
            2 * entry <= declaration,
            "{entry} B against {declaration} B"
        );
    }
}
