//! modelDescription.xml, generated from the declaration in the element and
//! attribute order of the FMI 2.0 XSD (`fmi2ModelDescription.xsd`).
//! Deterministic: no timestamp, numbers in Rust's shortest round-trip form.

use std::fmt::Write;

use crate::declaration::guid;
use crate::logging::STANDARD_CATEGORIES;
use crate::model::{Causality, Initial, Model, Value, Variability, Variable};

/// `generationTool` of every generated description.
pub const GENERATION_TOOL: &str = concat!("fmi2-export ", env!("CARGO_PKG_VERSION"));

/// Escapes text for an XML attribute value or element content.
pub fn escape(text: &str) -> String {
    let mut s = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => s.push_str("&amp;"),
            '<' => s.push_str("&lt;"),
            '>' => s.push_str("&gt;"),
            '"' => s.push_str("&quot;"),
            '\'' => s.push_str("&apos;"),
            '\n' => s.push_str("&#10;"),
            '\t' => s.push_str("&#9;"),
            '\r' => s.push_str("&#13;"),
            c => s.push(c),
        }
    }
    s
}

/// An `xs:double` in the shortest form that reads back to the same bits.
pub fn real(x: f64) -> String {
    format!("{x:?}")
}

fn causality(c: Causality) -> &'static str {
    match c {
        Causality::Parameter => "parameter",
        Causality::CalculatedParameter => "calculatedParameter",
        Causality::Input => "input",
        Causality::Output => "output",
        Causality::Local => "local",
    }
}

fn variability(v: Variability) -> &'static str {
    match v {
        Variability::Constant => "constant",
        Variability::Fixed => "fixed",
        Variability::Tunable => "tunable",
        Variability::Discrete => "discrete",
        Variability::Continuous => "continuous",
    }
}

fn initial(i: Initial) -> &'static str {
    match i {
        Initial::Exact => "exact",
        Initial::Approx => "approx",
        Initial::Calculated => "calculated",
    }
}

/// Names of the 8 SI base-unit exponents of `<BaseUnit>`.
const BASE_UNITS: [&str; 8] = ["kg", "m", "s", "A", "K", "mol", "cd", "rad"];

/// The 1-based `<ModelVariables>` index of model variable `i` (0-based):
/// `time` is index 1.
pub fn index_of(i: usize) -> usize {
    i + 2
}

/// The start value of `v` as XML text (from `M::default()`).
fn start<M>(v: &Variable<M>, model: &M) -> String {
    match &v.value {
        Value::Real { get, .. } => real(get.read(model)),
        Value::Integer { get, .. } => get(model).to_string(),
        Value::Boolean { get, .. } => get(model).to_string(),
        Value::String { get, .. } => escape(get(model)),
    }
}

/// modelDescription.xml of `M`. Run [`crate::check_declaration`] first: the
/// generator trusts the declaration.
pub fn model_description_xml<M: Model>() -> String {
    let info = M::info();
    let model = M::default();
    let mut x = String::new();
    let w = &mut x;
    let _ = writeln!(w, r#"<?xml version="1.0" encoding="UTF-8"?>"#);
    let _ = write!(
        w,
        r#"<fmiModelDescription fmiVersion="2.0" modelName="{}" guid="{}" description="{}""#,
        escape(info.model_name),
        guid::<M>(),
        escape(info.description)
    );
    // The optional attributes in the XSD's order; an empty one is omitted.
    for (name, value) in [
        ("author", info.author),
        ("version", info.version),
        ("copyright", info.copyright),
        ("license", info.license),
    ] {
        if !value.is_empty() {
            let _ = write!(w, r#" {name}="{}""#, escape(value));
        }
    }
    let _ = writeln!(
        w,
        r#" generationTool="{}" variableNamingConvention="structured" numberOfEventIndicators="0">"#,
        escape(GENERATION_TOOL)
    );

    let _ = writeln!(
        w,
        r#"  <CoSimulation modelIdentifier="{}" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>"#,
        escape(info.model_identifier)
    );

    // UnitDefinitions: the model's units, plus `s` for `time` if missing.
    let _ = writeln!(w, "  <UnitDefinitions>");
    let needs_s = !info.units.iter().any(|u| u.name == "s");
    let seconds = crate::model::UnitDefinition {
        name: "s",
        base: [0, 0, 1, 0, 0, 0, 0, 0],
        display: &[],
    };
    for u in info.units.iter().chain(needs_s.then_some(&seconds)) {
        let _ = writeln!(w, r#"    <Unit name="{}">"#, escape(u.name));
        let _ = write!(w, "      <BaseUnit");
        for (name, e) in BASE_UNITS.iter().zip(u.base) {
            if e != 0 {
                let _ = write!(w, r#" {name}="{e}""#);
            }
        }
        let _ = writeln!(w, "/>");
        for (name, factor, offset) in u.display {
            let _ = write!(
                w,
                r#"      <DisplayUnit name="{}" factor="{}""#,
                escape(name),
                real(*factor)
            );
            if *offset != 0.0 {
                let _ = write!(w, r#" offset="{}""#, real(*offset));
            }
            let _ = writeln!(w, "/>");
        }
        let _ = writeln!(w, "    </Unit>");
    }
    let _ = writeln!(w, "  </UnitDefinitions>");

    let _ = writeln!(w, "  <LogCategories>");
    for (name, description) in STANDARD_CATEGORIES.iter().chain(info.log_categories) {
        let _ = writeln!(
            w,
            r#"    <Category name="{}" description="{}"/>"#,
            escape(name),
            escape(description)
        );
    }
    let _ = writeln!(w, "  </LogCategories>");

    let de = info.default_experiment;
    let _ = write!(
        w,
        r#"  <DefaultExperiment startTime="{}" stopTime="{}""#,
        real(de.start_time),
        real(de.stop_time)
    );
    if let Some(tol) = de.tolerance {
        let _ = write!(w, r#" tolerance="{}""#, real(tol));
    }
    let _ = writeln!(w, r#" stepSize="{}"/>"#, real(de.step_size));

    let _ = writeln!(w, "  <ModelVariables>");
    let _ = writeln!(w, "    <!-- index 1 -->");
    let _ = writeln!(
        w,
        r#"    <ScalarVariable name="time" valueReference="0" description="Simulation time" causality="independent" variability="continuous">"#
    );
    let _ = writeln!(w, r#"      <Real unit="s"/>"#);
    let _ = writeln!(w, "    </ScalarVariable>");
    for (i, v) in info.variables.iter().enumerate() {
        let _ = writeln!(w, "    <!-- index {} -->", index_of(i));
        let _ = write!(
            w,
            r#"    <ScalarVariable name="{}" valueReference="{}""#,
            escape(v.name),
            i + 1
        );
        if !v.description.is_empty() {
            let _ = write!(w, r#" description="{}""#, escape(v.description));
        }
        let _ = write!(
            w,
            r#" causality="{}" variability="{}""#,
            causality(v.causality),
            variability(v.variability)
        );
        if let Some(init) = v.initial {
            let _ = write!(w, r#" initial="{}""#, initial(init));
        }
        let _ = writeln!(w, ">");
        let _ = write!(w, "      <{}", v.value.type_name());
        match &v.value {
            Value::Real {
                unit,
                display_unit,
                min,
                max,
                ..
            } => {
                if let Some(u) = unit {
                    let _ = write!(w, r#" unit="{}""#, escape(u));
                }
                if let Some(d) = display_unit {
                    let _ = write!(w, r#" displayUnit="{}""#, escape(d));
                }
                if let Some(m) = min {
                    let _ = write!(w, r#" min="{}""#, real(*m));
                }
                if let Some(m) = max {
                    let _ = write!(w, r#" max="{}""#, real(*m));
                }
            }
            Value::Integer { min, max, .. } => {
                if let Some(m) = min {
                    let _ = write!(w, r#" min="{m}""#);
                }
                if let Some(m) = max {
                    let _ = write!(w, r#" max="{m}""#);
                }
            }
            Value::Boolean { .. } | Value::String { .. } => {}
        }
        if v.has_start() {
            let _ = write!(w, r#" start="{}""#, start(v, &model));
        }
        let _ = writeln!(w, "/>");
        let _ = writeln!(w, "    </ScalarVariable>");
    }
    let _ = writeln!(w, "  </ModelVariables>");

    let _ = writeln!(w, "  <ModelStructure>");
    let outputs: Vec<(usize, &Variable<M>)> = info
        .variables
        .iter()
        .enumerate()
        .filter(|(_, v)| v.causality == Causality::Output)
        .collect();
    if !outputs.is_empty() {
        let _ = writeln!(w, "    <Outputs>");
        for (i, v) in &outputs {
            let mut deps: Vec<usize> = v
                .depends_on
                .iter()
                .filter_map(|d| info.variables.iter().position(|u| u.name == *d))
                .map(index_of)
                .collect();
            deps.sort_unstable();
            deps.dedup();
            let deps: Vec<String> = deps.iter().map(|d| d.to_string()).collect();
            let _ = writeln!(
                w,
                r#"      <Unknown index="{}" dependencies="{}"/>"#,
                index_of(*i),
                deps.join(" ")
            );
        }
        let _ = writeln!(w, "    </Outputs>");
    }
    // InitialUnknowns: outputs with initial approx/calculated and every
    // calculated parameter, by index; dependencies omitted (= all knowns).
    let initial_unknowns: Vec<usize> = info
        .variables
        .iter()
        .enumerate()
        .filter(|(_, v)| {
            (v.causality == Causality::Output
                && matches!(
                    v.effective_initial(),
                    Some(Initial::Approx | Initial::Calculated)
                ))
                || v.causality == Causality::CalculatedParameter
        })
        .map(|(i, _)| index_of(i))
        .collect();
    if !initial_unknowns.is_empty() {
        let _ = writeln!(w, "    <InitialUnknowns>");
        for i in initial_unknowns {
            let _ = writeln!(w, r#"      <Unknown index="{i}"/>"#);
        }
        let _ = writeln!(w, "    </InitialUnknowns>");
    }
    let _ = writeln!(w, "  </ModelStructure>");
    let _ = writeln!(w, "</fmiModelDescription>");
    x
}
