//! The step path's view of the variables: per value reference, its
//! accessors, its limits and the states in which it may be set, packed in
//! one table per instance.
//!
//! A declaration ([`Variable`]) carries what the XML and the documentation
//! need (names, description, units, dependencies): 160 bytes on a 64-bit
//! target, against 56 for an entry of the table (test
//! `an_entry_is_at_most_56_bytes_and_under_half_a_declaration`); a master
//! gets and sets dozens of values at every communication point. Reading them
//! through this table touches fewer, contiguous cache lines, and each check
//! is a comparison or a bit test. The declarations
//! stay the reference: the table is built from them ([`table`]), and a value
//! the table refuses is explained from them (`Instance::refusal`).

use std::ffi::CStr;

use crate::model::{Causality, Initial, Model, RealGet, RealSet, Value, Variability, Variable};
use crate::plan::Segment;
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
        get: Get<M>,
        set: Option<Set<M>>,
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

/// How a Real is read ([`RealGet`] with the length of its run).
pub(crate) enum Get<M: 'static> {
    /// One call of a getter.
    Value(fn(&M) -> f64),
    /// Element `index` of the slice `slice` returns; the value references
    /// `vr..vr + run` are the elements `index..index + run` of the same
    /// slice (`run` ≥ 1: this entry and the ones after it), so a get of
    /// consecutive value references reads them with one call.
    Element {
        slice: fn(&M) -> &[f64],
        index: u32,
        run: u16,
    },
}

/// How a Real is stored ([`RealSet`] with the length of its run).
pub(crate) enum Set<M: 'static> {
    /// One call of a setter.
    Value(fn(&mut M, f64)),
    /// Element `index` of a block `set` stores into; the value references
    /// `vr..vr + run` are its elements `index..index + run`, and each of
    /// them is set under the same rules as this one (the same states,
    /// limits and causality), so that a set checks a run's values against
    /// one entry.
    Element {
        set: fn(&mut M, usize, &[f64]),
        index: u32,
        run: u16,
    },
}

/// How many of `vrs[k..]` a run of `run` entries starting at `vrs[k]`
/// covers: the value references `vrs[k]`, `vrs[k] + 1`, … in a row, at
/// most `run` (at least 1).
pub(crate) fn covered(vrs: &[u32], k: usize, run: u16) -> usize {
    let first = vrs[k];
    let limit = (run as usize).min(vrs.len() - k);
    let mut n = 1;
    while n < limit && vrs[k + n] == first.wrapping_add(n as u32) {
        n += 1;
    }
    n
}

/// The table's entry of `vr` (entry `vr − 1`; none for `time` and for an
/// unknown value reference).
#[inline(always)]
pub(crate) fn entry<M>(table: &[Access<M>], vr: u32) -> Option<&Access<M>> {
    table.get((vr as usize).wrapping_sub(1))
}

/// The length of the segment of a list of Reals to set that starts at
/// `vrs[k]` (a [`crate::plan`] cut): the part of a run of a block setter
/// that the list takes in a row, else 1.
pub(crate) fn set_run<M>(table: &[Access<M>], vrs: &[u32], k: usize) -> usize {
    match entry(table, vrs[k]) {
        Some(Access {
            kind:
                Kind::Real {
                    set: Some(Set::Element { run, .. }),
                    ..
                },
            ..
        }) => covered(vrs, k, *run),
        _ => 1,
    }
}

/// As [`set_run`], for a list of Reals to get (runs of one slice accessor).
pub(crate) fn get_run<M>(table: &[Access<M>], vrs: &[u32], k: usize) -> usize {
    match entry(table, vrs[k]) {
        Some(Access {
            kind:
                Kind::Real {
                    get: Get::Element { run, .. },
                    ..
                },
            ..
        }) => covered(vrs, k, *run),
        _ => 1,
    }
}

/// The check of fmi2SetReal: every value of `vrs` (cut into `segments` by
/// [`set_run`]) accepted in the state of bit `state` — a run against its
/// first entry, whose rules its entries share, in one pass over its
/// values. `Ok(retune)`: whether a parameter is among them; `Err(k)`: the
/// value at position `k` is the first refused.
#[inline(always)]
pub(crate) fn check_reals<M>(
    table: &[Access<M>],
    state: Mask,
    vrs: &[u32],
    values: &[f64],
    segments: &[Segment],
) -> Result<bool, usize> {
    let mut retune = false;
    for &segment in segments {
        let k = segment.at as usize;
        match entry(table, vrs[k]) {
            Some(
                a @ Access {
                    kind: Kind::Real { min, max, .. },
                    ..
                },
            ) if segment.len > 1 => {
                let r = segment.range();
                if a.settable & state == 0 || !all_within(&values[r.clone()], *min, *max) {
                    // The first value of the run its own entry refuses.
                    let refused = r.clone().find(|&j| {
                        !entry(table, vrs[j]).is_some_and(|a| a.accepts_real(state, values[j]))
                    });
                    return Err(refused.unwrap_or(k));
                }
                retune |= a.parameter;
            }
            Some(a) if a.accepts_real(state, values[k]) => retune |= a.parameter,
            _ => return Err(k),
        }
    }
    Ok(retune)
}

/// The store of fmi2SetReal, after [`check_reals`] accepted every value:
/// one call of a setter per segment.
#[inline(always)]
pub(crate) fn store_reals<M>(
    table: &[Access<M>],
    model: &mut M,
    vrs: &[u32],
    values: &[f64],
    segments: &[Segment],
) {
    for &segment in segments {
        let k = segment.at as usize;
        if let Some(Access {
            kind: Kind::Real { set: Some(set), .. },
            ..
        }) = entry(table, vrs[k])
        {
            match *set {
                Set::Value(set) => set(model, values[k]),
                Set::Element { set, index, .. } => {
                    set(model, index as usize, &values[segment.range()]);
                }
            }
        }
    }
}

/// Why [`read_reals`] stopped (the instance words it from the
/// declarations).
#[derive(Debug, Clone, Copy)]
pub(crate) enum Fault {
    /// The value of `vr` is not finite.
    NonFinite(u32, f64),
    /// `vr` starts a run its array is now too short for.
    Short(u32),
    /// `vr` is not a Real (or not known).
    NotReal(u32),
}

/// The read of fmi2GetReal: `vrs` (cut into `segments` by [`get_run`])
/// into `out`, `time` for vr 0. A run is one call of its slice accessor,
/// its values checked finite as they are copied.
#[inline(always)]
pub(crate) fn read_reals<M>(
    table: &[Access<M>],
    model: &M,
    time: f64,
    vrs: &[u32],
    out: &mut [f64],
    segments: &[Segment],
) -> Result<(), Fault> {
    for &segment in segments {
        let k = segment.at as usize;
        let vr = vrs[k];
        match entry(table, vr).map(|a| &a.kind) {
            Some(Kind::Real {
                get: Get::Value(get),
                ..
            }) => {
                let x = get(model);
                if !x.is_finite() {
                    return Err(Fault::NonFinite(vr, x));
                }
                out[k] = x;
            }
            Some(Kind::Real {
                get: Get::Element { slice, index, .. },
                ..
            }) => {
                let r = segment.range();
                let from = *index as usize;
                let Some(src) = slice(model).get(from..from + r.len()) else {
                    return Err(Fault::Short(vr));
                };
                if !copy_finite(&mut out[r], src) {
                    let (j, &x) = src
                        .iter()
                        .enumerate()
                        .find(|(_, x)| !x.is_finite())
                        .expect("copy_finite found one");
                    return Err(Fault::NonFinite(vr.wrapping_add(j as u32), x));
                }
            }
            _ if vr == 0 && time.is_finite() => out[k] = time,
            _ if vr == 0 => return Err(Fault::NonFinite(0, time)),
            _ => return Err(Fault::NotReal(vr)),
        }
    }
    Ok(())
}

/// Whether every value of `xs` is finite and within [`min`, `max`]: in
/// one pass with no early exit, which the compiler vectorises. A value is
/// finite and within exactly when it is within [max(min, −MAX), min(max,
/// MAX)] (MAX the largest finite `f64`): two comparisons, both false for
/// NaN.
#[inline(always)]
fn all_within(xs: &[f64], min: f64, max: f64) -> bool {
    let (lo, hi) = (min.max(-f64::MAX), max.min(f64::MAX));
    xs.iter().fold(true, |ok, &x| ok & (x >= lo) & (x <= hi))
}

/// Copies `src` into `dst` (of the same length); whether every value is
/// finite. One pass with no early exit, as [`all_within`].
#[inline(always)]
fn copy_finite(dst: &mut [f64], src: &[f64]) -> bool {
    debug_assert_eq!(dst.len(), src.len());
    let mut finite = true;
    for (slot, &x) in dst.iter_mut().zip(src) {
        *slot = x;
        finite &= x.abs() <= f64::MAX;
    }
    finite
}

/// The table of `M`: entry `vr − 1` for value reference `vr` (0 is `time`,
/// which has no entry).
pub(crate) fn table<M: Model>() -> Box<[Access<M>]> {
    let variables = M::info().variables;
    let mut table: Box<[Access<M>]> = variables.iter().map(Access::of).collect();
    // Runs, from the last entry back: an element continues the run of the
    // next entry when that one is the next element of the same function
    // (and, for a setter, is set under the same rules).
    for i in (0..table.len().saturating_sub(1)).rev() {
        let (head, tail) = table.split_at_mut(i + 1);
        let (this, next) = (&mut head[i], &tail[0]);
        let same_rules = this.settable == next.settable && this.parameter == next.parameter;
        let Kind::Real {
            get, set, min, max, ..
        } = &mut this.kind
        else {
            continue;
        };
        let Kind::Real {
            get: next_get,
            set: next_set,
            min: next_min,
            max: next_max,
        } = &next.kind
        else {
            continue;
        };
        if let (
            Get::Element { slice, index, run },
            Get::Element {
                slice: s,
                index: j,
                run: r,
            },
        ) = (get, next_get)
        {
            if std::ptr::fn_addr_eq(*slice, *s) && j.checked_sub(*index) == Some(1) {
                *run = r.saturating_add(1);
            }
        }
        let same_limits =
            min.to_bits() == next_min.to_bits() && max.to_bits() == next_max.to_bits();
        if let (
            Some(Set::Element { set: f, index, run }),
            Some(Set::Element {
                set: g,
                index: j,
                run: r,
            }),
        ) = (set, next_set)
        {
            if std::ptr::fn_addr_eq(*f, *g)
                && j.checked_sub(*index) == Some(1)
                && same_rules
                && same_limits
            {
                *run = r.saturating_add(1);
            }
        }
    }
    table
}

impl<M: 'static> Access<M> {
    /// The entry of `v`.
    fn of(v: &Variable<M>) -> Self {
        let kind = match v.value {
            Value::Real {
                ref get,
                ref set,
                min,
                max,
                ..
            } => Kind::Real {
                get: match *get {
                    RealGet::Value(get) => Get::Value(get),
                    RealGet::Element(slice, index) => Get::Element {
                        slice,
                        index: element(index),
                        run: 1,
                    },
                },
                set: set.as_ref().map(|set| match *set {
                    RealSet::Value(set) => Set::Value(set),
                    RealSet::Element(set, index) => Set::Element {
                        set,
                        index: element(index),
                        run: 1,
                    },
                }),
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
        if let Incoming::Real(x) = value {
            return self.accepts_real(state.bit(), x);
        }
        if self.settable & state.bit() == 0 {
            return false;
        }
        match (&self.kind, value) {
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

    /// [`Access::accepts`] for a Real `x` in the state of bit `state`
    /// ([`State::bit`]).
    #[inline(always)]
    pub fn accepts_real(&self, state: Mask, x: f64) -> bool {
        self.settable & state != 0
            && matches!(
                self.kind,
                Kind::Real { set: Some(_), min, max, .. } if x.is_finite() && x >= min && x <= max
            )
    }

    /// Stores an accepted value ([`Access::accepts`]).
    #[inline(always)]
    pub fn apply(&self, model: &mut M, value: Incoming<'_>) {
        match (&self.kind, value) {
            (Kind::Real { set: Some(set), .. }, Incoming::Real(x)) => match *set {
                Set::Value(set) => set(model, x),
                Set::Element { set, index, .. } => {
                    set(model, index as usize, std::slice::from_ref(&x))
                }
            },
            (Kind::Integer { set: Some(set), .. }, Incoming::Integer(x)) => set(model, x),
            (Kind::Boolean { set: Some(set), .. }, Incoming::Boolean(x)) => set(model, x),
            (Kind::String { set: Some(set), .. }, Incoming::String(Some(s))) => {
                set(model, s.to_str().unwrap_or_default())
            }
            _ => {}
        }
    }
}

/// An element index as the table keeps it ([`crate::check_declaration`]
/// refuses an index beyond the slice, so one past `u32::MAX` never occurs).
fn element(index: usize) -> u32 {
    u32::try_from(index).unwrap_or(u32::MAX)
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
    fn an_entry_is_at_most_56_bytes_and_under_half_a_declaration() {
        let (entry, declaration) = (
            std::mem::size_of::<Access<Spring>>(),
            std::mem::size_of::<Variable<Spring>>(),
        );
        println!("table entry {entry} B, declaration {declaration} B");
        assert!(entry <= 56, "{entry}");
        assert!(
            2 * entry <= declaration,
            "{entry} B against {declaration} B"
        );
    }

    /// The two-comparison form agrees with "finite and min ≤ x ≤ max" on
    /// the values at and around the bounds, the infinities and NaN, for
    /// finite and infinite bounds, a value at any position of a run.
    #[test]
    fn all_within_is_finite_and_between_the_bounds() {
        let probes = [
            f64::NAN,
            f64::NEG_INFINITY,
            -f64::MAX,
            -1.0,
            -0.0,
            0.0,
            0.5,
            1.0,
            f64::MAX,
            f64::INFINITY,
        ];
        let bounds = [
            (f64::NEG_INFINITY, f64::INFINITY),
            (-1.0, 1.0),
            (0.0, 0.0),
            (f64::NEG_INFINITY, 0.5),
            (-f64::MAX, f64::MAX),
        ];
        for (min, max) in bounds {
            for x in probes {
                let expected = x.is_finite() && x >= min && x <= max;
                for at in 0..3 {
                    let mut run = [0.0; 3];
                    if min > 0.0 || max < 0.0 {
                        run = [min; 3];
                    }
                    run[at] = x;
                    assert_eq!(
                        all_within(&run, min, max),
                        expected,
                        "{x} in [{min}, {max}]"
                    );
                }
            }
        }
        assert!(all_within(&[], 0.0, 0.0));
    }

    /// copy_finite copies every value, and reports a non-finite one
    /// wherever it is.
    #[test]
    fn copy_finite_copies_the_run_and_flags_a_non_finite_value() {
        let src = [1.0, -2.5, 3.0, 1e300];
        let mut dst = [0.0; 4];
        assert!(copy_finite(&mut dst, &src));
        assert_eq!(dst, src);
        for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            for at in 0..src.len() {
                let mut s = src;
                s[at] = bad;
                assert!(!copy_finite(&mut dst, &s), "{bad} at {at}");
            }
        }
        assert!(copy_finite(&mut [], &[]));
    }
}
