//! Facts derived from a model's declaration: the GUID, the variable
//! lookup by value reference, and a consistency check of the declaration
//! against the FMI 2.0 rules.

use crate::logging::STANDARD_CATEGORIES;
use crate::model::{Causality, Initial, Model, RealGet, Value, Variability, Variable};

/// The GUID of `M`: a 128-bit FNV-1a hash of everything in the declaration
/// that defines the interface (identifier, and per variable its name, type,
/// causality, variability, initial, unit and limits), written as
/// `{8-4-4-4-12}` hex. Deterministic across builds and platforms; it is both
/// written into modelDescription.xml and checked by fmi2Instantiate.
pub fn guid<M: Model>() -> String {
    let info = M::info();
    let mut h = Fnv128::new();
    h.field(info.model_identifier);
    for v in info.variables {
        h.field(v.name);
        h.field(v.value.type_name());
        h.field(&format!(
            "{:?}/{:?}/{:?}",
            v.causality, v.variability, v.initial
        ));
        match &v.value {
            Value::Real {
                unit,
                display_unit,
                min,
                max,
                ..
            } => {
                h.field(&format!(
                    "{unit:?}/{display_unit:?}/{:?}/{:?}",
                    min.map(f64::to_bits),
                    max.map(f64::to_bits)
                ));
            }
            Value::Integer { min, max, .. } => h.field(&format!("{min:?}/{max:?}")),
            Value::Boolean { .. } | Value::String { .. } => {}
        }
    }
    let x = h.0;
    format!(
        "{{{:08x}-{:04x}-{:04x}-{:04x}-{:012x}}}",
        (x >> 96) as u32,
        (x >> 80) as u16,
        (x >> 64) as u16,
        (x >> 48) as u16,
        (x & 0xffff_ffff_ffff) as u64
    )
}

/// FNV-1a, 128 bits.
struct Fnv128(u128);

impl Fnv128 {
    const OFFSET: u128 = 0x6c62_272e_07bb_0142_62b8_2175_6295_c58d;
    const PRIME: u128 = 0x0000_0000_0100_0000_0000_0000_0000_013b;

    fn new() -> Self {
        Self(Self::OFFSET)
    }

    /// Hashes `s` followed by a separator byte that cannot occur in text.
    fn field(&mut self, s: &str) {
        for b in s.bytes().chain([0xff]) {
            self.0 ^= u128::from(b);
            self.0 = self.0.wrapping_mul(Self::PRIME);
        }
    }
}

/// The value reference of the variable named `name` (0 for `time`), for
/// masters and tests that address variables by name.
pub fn value_reference<M: Model>(name: &str) -> Option<u32> {
    if name == "time" {
        return Some(0);
    }
    M::info()
        .variables
        .iter()
        .position(|v| v.name == name)
        .map(|i| i as u32 + 1)
}

/// The variable with value reference `vr` (`vr` >= 1; 0 is `time`).
pub(crate) fn variable<M: Model>(vr: u32) -> Option<&'static Variable<M>> {
    let i = (vr as usize).checked_sub(1)?;
    M::info().variables.get(i)
}

/// Whether `(causality, variability, initial)` is one of FMI 2.0's legal
/// combinations (FMI 2.0.4 section 2.2.7, table of causality/variability and
/// the `initial` table that follows it). `initial` is the effective one.
fn legal(c: Causality, v: Variability, i: Option<Initial>) -> bool {
    use Causality as C;
    use Initial as I;
    use Variability as V;
    match (c, v) {
        (C::Parameter, V::Fixed | V::Tunable) => i == Some(I::Exact),
        (C::CalculatedParameter, V::Fixed | V::Tunable) => {
            matches!(i, Some(I::Calculated | I::Approx))
        }
        (C::Input, V::Discrete | V::Continuous) => i.is_none(),
        (C::Output, V::Constant) => i == Some(I::Exact),
        (C::Output, V::Discrete | V::Continuous) => i.is_some(),
        (C::Local, V::Constant) => i == Some(I::Exact),
        (C::Local, V::Fixed | V::Tunable) => matches!(i, Some(I::Calculated | I::Approx)),
        (C::Local, V::Discrete | V::Continuous) => i.is_some(),
        _ => false,
    }
}

/// Whether `name` is a legal name under `variableNamingConvention="structured"`
/// (dot-separated identifiers, each optionally with `[i,j]` indices; quoted
/// names are not supported by this layer).
pub fn is_structured_name(name: &str) -> bool {
    !name.is_empty()
        && name.split('.').all(|part| {
            let (ident, index) = match part.find('[') {
                Some(k) => (&part[..k], Some(&part[k..])),
                None => (part, None),
            };
            let mut chars = ident.chars();
            let head_ok = chars
                .next()
                .is_some_and(|c| c == '_' || c.is_ascii_alphabetic());
            let tail_ok = chars.all(|c| c == '_' || c.is_ascii_alphanumeric());
            let index_ok = index.is_none_or(|ix| {
                ix.len() > 2
                    && ix.ends_with(']')
                    && ix[1..ix.len() - 1]
                        .split(',')
                        .all(|n| !n.is_empty() && n.bytes().all(|b| b.is_ascii_digit()))
            });
            head_ok && tail_ok && index_ok
        })
}

/// What is wrong with a model's declaration ([`check_declaration`]): every
/// problem found, each a sentence naming the variable, unit or attribute.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("the model declaration is invalid: {}", .problems.join("; "))]
pub struct DeclarationError {
    /// The problems, in declaration order.
    pub problems: Vec<String>,
}

/// Checks the declaration of `M` against FMI 2.0 and this layer's rules and
/// returns every problem found: names (unique, structured, not `time`),
/// legal causality/variability/initial, non-Real variables not continuous,
/// units and display units declared, limits ordered, start values (of
/// `M::default()`) finite and within limits, setters present exactly where
/// the environment may set, `depends_on` only on outputs and naming inputs,
/// log categories unique, the version an `xs:normalizedString` (no tab or
/// line break). fmi2Instantiate refuses a model whose check
/// fails; the packaging tool should run it first.
pub fn check_declaration<M: Model>() -> Result<(), DeclarationError> {
    let info = M::info();
    let model = M::default();
    let mut problems = Vec::new();
    let mut p = |s: String| problems.push(s);

    if !is_c_identifier(info.model_identifier) {
        p(format!(
            "modelIdentifier `{}` is not a C identifier",
            info.model_identifier
        ));
    }
    if info.version.contains(['\t', '\n', '\r']) {
        p(format!(
            "version `{}` contains a tab or line break (an xs:normalizedString cannot)",
            info.version.escape_debug()
        ));
    }
    let units: Vec<_> = info.units.iter().map(|u| u.name).collect();
    for (i, u) in units.iter().enumerate() {
        if units[..i].contains(u) {
            p(format!("unit `{u}` is declared twice"));
        }
    }
    let mut categories: Vec<&str> = STANDARD_CATEGORIES.iter().map(|c| c.0).collect();
    for (c, _) in info.log_categories {
        if categories.contains(c) {
            p(format!(
                "log category `{c}` is declared twice or clashes with a standard one"
            ));
        }
        categories.push(c);
    }
    let de = info.default_experiment;
    if !(de.start_time.is_finite() && de.stop_time > de.start_time && de.step_size > 0.0) {
        p("DefaultExperiment needs finite start < stop and a positive step size".into());
    }

    for (i, v) in info.variables.iter().enumerate() {
        let n = v.name;
        if n == "time" || info.variables[..i].iter().any(|w| w.name == n) {
            p(format!(
                "variable name `{n}` is not unique (`time` is declared by the layer)"
            ));
        }
        if !is_structured_name(n) {
            p(format!("`{n}` is not a legal structured variable name"));
        }
        if !legal(v.causality, v.variability, v.effective_initial()) {
            p(format!(
                "`{n}`: causality {:?}, variability {:?}, initial {:?} is not a legal FMI 2.0 combination",
                v.causality,
                v.variability,
                v.initial
            ));
        }
        if !matches!(v.value, Value::Real { .. }) && v.variability == Variability::Continuous {
            p(format!(
                "`{n}`: a {} variable cannot be continuous",
                v.value.type_name()
            ));
        }
        if !v.depends_on.is_empty() && v.causality != Causality::Output {
            p(format!("`{n}`: only outputs may declare depends_on"));
        }
        for d in v.depends_on {
            match info.variables.iter().find(|w| w.name == *d) {
                Some(w) if w.causality == Causality::Input => {}
                Some(_) => p(format!("`{n}` depends on `{d}`, which is not an input")),
                None => p(format!("`{n}` depends on unknown variable `{d}`")),
            }
        }
        let settable = matches!(v.causality, Causality::Parameter | Causality::Input)
            || (v.causality == Causality::Local
                && v.variability != Variability::Constant
                && matches!(
                    v.effective_initial(),
                    Some(Initial::Exact | Initial::Approx)
                ));
        let has_setter = v.value.has_setter();
        if settable && !has_setter && v.causality != Causality::Local {
            p(format!("`{n}` is a {:?} but has no setter", v.causality));
        }
        if !settable && has_setter {
            p(format!(
                "`{n}` can never be set by the environment but has a setter"
            ));
        }
        match &v.value {
            Value::Real {
                unit,
                display_unit,
                min,
                max,
                get,
                ..
            } => {
                if let Some(u) = unit {
                    match info.units.iter().find(|d| d.name == *u) {
                        None if *u != "s" => {
                            p(format!("`{n}`: unit `{u}` is not in ModelInfo::units"))
                        }
                        None => {}
                        Some(d) => {
                            if let Some(du) = display_unit {
                                if !d.display.iter().any(|x| x.0 == *du) {
                                    p(format!(
                                        "`{n}`: display unit `{du}` is not declared for unit `{u}`"
                                    ));
                                }
                            }
                        }
                    }
                } else if display_unit.is_some() {
                    p(format!("`{n}`: a display unit needs a unit"));
                }
                if min.is_some_and(|x| !x.is_finite()) || max.is_some_and(|x| !x.is_finite()) {
                    p(format!("`{n}`: min/max must be finite"));
                }
                if let (Some(lo), Some(hi)) = (min, max) {
                    if lo > hi {
                        p(format!("`{n}`: min {lo} > max {hi}"));
                    }
                }
                if let RealGet::Element(slice, index) = get {
                    let len = slice(&model).len();
                    if *index >= len {
                        p(format!(
                            "`{n}`: element {index} of an array of {len} (its getter's slice)"
                        ));
                        continue;
                    }
                }
                let s = get.read(&model);
                if v.has_start()
                    && (!s.is_finite()
                        || min.is_some_and(|lo| s < lo)
                        || max.is_some_and(|hi| s > hi))
                {
                    p(format!(
                        "`{n}`: start value {s} is not finite or outside [min, max]"
                    ));
                }
            }
            Value::Integer { min, max, get, .. } => {
                if let (Some(lo), Some(hi)) = (min, max) {
                    if lo > hi {
                        p(format!("`{n}`: min {lo} > max {hi}"));
                    }
                }
                let s = get(&model);
                if v.has_start() && (min.is_some_and(|lo| s < lo) || max.is_some_and(|hi| s > hi)) {
                    p(format!("`{n}`: start value {s} is outside [min, max]"));
                }
            }
            Value::Boolean { .. } => {}
            Value::String { get, .. } => {
                if get(&model).contains('\0') {
                    p(format!("`{n}`: start value contains NUL"));
                }
            }
        }
    }
    if problems.is_empty() {
        Ok(())
    } else {
        Err(DeclarationError { problems })
    }
}

fn is_c_identifier(s: &str) -> bool {
    let mut c = s.chars();
    c.next()
        .is_some_and(|h| h == '_' || h.is_ascii_alphabetic())
        && c.all(|t| t == '_' || t.is_ascii_alphanumeric())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn structured_names() {
        for ok in ["x", "eta.x", "a_b.c1", "tau.X", "q[1]", "a[1,2].b"] {
            assert!(is_structured_name(ok), "{ok}");
        }
        for bad in ["", "1x", "a..b", "a.", "a b", "a[]", "a[x]", "\u{e9}"] {
            assert!(!is_structured_name(bad), "{bad}");
        }
    }

    #[test]
    fn legal_combinations() {
        assert!(legal(
            Causality::Parameter,
            Variability::Fixed,
            Some(Initial::Exact)
        ));
        assert!(!legal(
            Causality::Parameter,
            Variability::Continuous,
            Some(Initial::Exact)
        ));
        assert!(legal(Causality::Input, Variability::Continuous, None));
        assert!(!legal(
            Causality::Input,
            Variability::Continuous,
            Some(Initial::Exact)
        ));
        assert!(legal(
            Causality::Output,
            Variability::Discrete,
            Some(Initial::Calculated)
        ));
    }
}
