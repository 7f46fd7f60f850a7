//! What the master needs from an FMU's `modelDescription.xml` (FMI 2.0):
//! identity, the Co-Simulation interface, the default experiment, the
//! scalar variables and the output dependencies of `<ModelStructure>`
//! (direct feedthrough).
//!
//! This is the master's one reader of modelDescription.xml: `uaav run`
//! ([`super::fmu`]), the SSP writer ([`super::ssp::write`](mod@super::ssp::write)) and `uaav swap`
//! all read an FMU's description through [`read_model_description`] /
//! [`ModelDescription::parse`]. The `fmi` crate parses the file again when
//! it instantiates an FMU ([`super::fmu::Slave::load`]); that parse is the
//! library's own, and no field of it is read here or anywhere in the
//! master. Ours is the one kept because the importer's schema types
//! (fmi-schema 0.8) have no `unit`, `min` or `max` on a `<Real>` variable
//! (`uaav swap` compares units) and hold `start` as a number, where ours
//! keeps it as written.
//!
//! The FMI enums are the export layer's ([`Causality`], [`Variability`] from
//! `fmi2_export`), so that what an FMU of this project declares and what the
//! master reads are one type. Nothing here loads a binary or knows SSP.

use std::collections::HashMap;
use std::fmt;
use std::io::{Cursor, Read};

use zip::ZipArchive;

/// FMI 2.0 base type of a scalar variable.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum VarType {
    /// `<Real>`: f64.
    Real,
    /// `<Integer>` (and `<Enumeration>`): i32.
    Integer,
    /// `<Boolean>`.
    Boolean,
    /// `<String>`.
    String,
}

impl fmt::Display for VarType {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            VarType::Real => "Real",
            VarType::Integer => "Integer",
            VarType::Boolean => "Boolean",
            VarType::String => "String",
        })
    }
}

pub use fmi2_export::{Causality, Variability};

/// One `<ScalarVariable>`.
#[derive(Debug, Clone, PartialEq)]
pub struct ScalarVariable {
    /// Structured name, e.g. `eta.x`.
    pub name: String,
    /// Value reference.
    pub value_reference: u32,
    /// Causality (`local` when absent); `None` for `independent`, the
    /// causality of the time variable, which the export layer's
    /// [`Causality`] leaves out because a model never declares it.
    pub causality: Option<Causality>,
    /// Variability (`continuous` when absent).
    pub variability: Variability,
    /// Base type.
    pub var_type: VarType,
    /// `unit` of a Real, if declared.
    pub unit: Option<String>,
    /// `start` attribute as written, if any.
    pub start: Option<String>,
}

/// The parts of `modelDescription.xml` the master uses.
#[derive(Debug, Clone, PartialEq)]
pub struct ModelDescription {
    /// `fmiVersion` (the master accepts `2.0`).
    pub fmi_version: String,
    /// `modelName`.
    pub model_name: String,
    /// `guid`.
    pub guid: String,
    /// `CoSimulation/@modelIdentifier`; `None` if the FMU is Model Exchange only.
    pub cs_model_identifier: Option<String>,
    /// `CoSimulation/@canHandleVariableCommunicationStepSize`.
    pub can_handle_variable_step: bool,
    /// `DefaultExperiment/@stepSize`.
    pub default_step: Option<f64>,
    /// `DefaultExperiment/@startTime`.
    pub default_start: Option<f64>,
    /// `DefaultExperiment/@stopTime`.
    pub default_stop: Option<f64>,
    /// The names of `<LogCategories>`, in document order.
    pub log_categories: Vec<String>,
    /// All scalar variables, in document order (index + 1 is the
    /// ModelStructure index).
    pub variables: Vec<ScalarVariable>,
    /// For each output (by variable index): the variable indices it depends
    /// on, from `<ModelStructure><Outputs>`. `None`: dependencies not
    /// declared, which FMI 2.0 reads as "depends on all inputs".
    pub output_dependencies: HashMap<usize, Option<Vec<usize>>>,
}

/// A modelDescription.xml the master cannot use, or an FMU without one.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ModelDescriptionError {
    /// The `.fmu` is not a readable zip archive (the zip error).
    #[error("{0}")]
    Archive(String),
    /// The archive has no `modelDescription.xml`.
    #[error("no modelDescription.xml in the FMU")]
    Missing,
    /// The file is not XML, or not an FMI 2.0 description the master can
    /// use (what is wrong).
    #[error("modelDescription.xml: {0}")]
    Invalid(String),
}

fn err(msg: impl Into<String>) -> ModelDescriptionError {
    ModelDescriptionError::Invalid(msg.into())
}

/// Reads `modelDescription.xml` out of an `.fmu` archive in memory.
pub fn read_model_description(fmu: &[u8]) -> Result<ModelDescription, ModelDescriptionError> {
    let archive = |e: &dyn std::fmt::Display| ModelDescriptionError::Archive(e.to_string());
    let mut zip = ZipArchive::new(Cursor::new(fmu)).map_err(|e| archive(&e))?;
    let mut f = zip
        .by_name("modelDescription.xml")
        .map_err(|_| ModelDescriptionError::Missing)?;
    let mut xml = String::new();
    f.read_to_string(&mut xml).map_err(|e| archive(&e))?;
    ModelDescription::parse(&xml)
}

/// An attribute that should be an `xs:double` and is not.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{attr}=\"{value}\" is not a number")]
pub struct NotANumber {
    /// The attribute's name.
    pub attr: String,
    /// Its value as written.
    pub value: String,
}

/// The number in attribute `attr` of `node`, if there is one (also used by
/// the SSD reader).
pub(crate) fn attr_f64(
    node: roxmltree::Node<'_, '_>,
    attr: &str,
) -> Result<Option<f64>, NotANumber> {
    node.attribute(attr)
        .map(|s| {
            s.trim().parse::<f64>().map_err(|_| NotANumber {
                attr: attr.into(),
                value: s.into(),
            })
        })
        .transpose()
}

fn parse_f64(
    node: roxmltree::Node<'_, '_>,
    attr: &str,
) -> Result<Option<f64>, ModelDescriptionError> {
    attr_f64(node, attr).map_err(|e| err(e.to_string()))
}

/// A connection end that a component's description does not have as the
/// connection needs it.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum PortError {
    /// No variable of that name.
    #[error("{component} has no variable {variable}")]
    NoVariable {
        /// The component.
        component: String,
        /// The connector's name.
        variable: String,
    },
    /// The variable is there with another causality.
    #[error(
        "{component}.{variable} is not an {}",
        if *.want == Causality::Input { "input" } else { "output" }
    )]
    Causality {
        /// The component.
        component: String,
        /// The connector's name.
        variable: String,
        /// What the connection needs there: an output at its start, an
        /// input at its end.
        want: Causality,
    },
}

impl ModelDescription {
    /// Parses an FMI 2.0 `modelDescription.xml`.
    pub fn parse(xml: &str) -> Result<Self, ModelDescriptionError> {
        let doc = roxmltree::Document::parse(xml).map_err(|e| err(e.to_string()))?;
        let root = doc.root_element();
        if root.tag_name().name() != "fmiModelDescription" {
            return Err(err("root element is not <fmiModelDescription>"));
        }
        let attr = |name: &str| root.attribute(name).unwrap_or_default().to_string();
        let child = |name: &str| root.children().find(|n| n.has_tag_name(name));

        let cs = child("CoSimulation");
        let de = child("DefaultExperiment");
        let mut md = ModelDescription {
            fmi_version: attr("fmiVersion"),
            model_name: attr("modelName"),
            guid: attr("guid"),
            cs_model_identifier: cs.and_then(|c| c.attribute("modelIdentifier").map(String::from)),
            can_handle_variable_step: cs
                .and_then(|c| c.attribute("canHandleVariableCommunicationStepSize"))
                .is_some_and(|v| v == "true" || v == "1"),
            default_step: de.map(|d| parse_f64(d, "stepSize")).transpose()?.flatten(),
            default_start: de.map(|d| parse_f64(d, "startTime")).transpose()?.flatten(),
            default_stop: de.map(|d| parse_f64(d, "stopTime")).transpose()?.flatten(),
            log_categories: child("LogCategories")
                .map(|l| {
                    l.children()
                        .filter(|n| n.has_tag_name("Category"))
                        .filter_map(|n| n.attribute("name").map(String::from))
                        .collect()
                })
                .unwrap_or_default(),
            variables: Vec::new(),
            output_dependencies: HashMap::new(),
        };

        let vars = child("ModelVariables").ok_or_else(|| err("no <ModelVariables>"))?;
        for sv in vars.children().filter(|n| n.has_tag_name("ScalarVariable")) {
            let name = sv
                .attribute("name")
                .ok_or_else(|| err("a ScalarVariable has no name"))?;
            let vr = sv
                .attribute("valueReference")
                .and_then(|s| s.trim().parse::<u32>().ok())
                .ok_or_else(|| err(format!("{name}: missing or bad valueReference")))?;
            let causality = match sv.attribute("causality").unwrap_or("local") {
                "parameter" => Some(Causality::Parameter),
                "calculatedParameter" => Some(Causality::CalculatedParameter),
                "input" => Some(Causality::Input),
                "output" => Some(Causality::Output),
                "local" => Some(Causality::Local),
                "independent" => None,
                other => return Err(err(format!("{name}: unknown causality \"{other}\""))),
            };
            let variability = match sv.attribute("variability").unwrap_or("continuous") {
                "constant" => Variability::Constant,
                "fixed" => Variability::Fixed,
                "tunable" => Variability::Tunable,
                "discrete" => Variability::Discrete,
                "continuous" => Variability::Continuous,
                other => return Err(err(format!("{name}: unknown variability \"{other}\""))),
            };
            let ty = sv
                .children()
                .find(|n| n.is_element())
                .ok_or_else(|| err(format!("{name}: no type element")))?;
            let var_type = match ty.tag_name().name() {
                "Real" => VarType::Real,
                "Integer" | "Enumeration" => VarType::Integer,
                "Boolean" => VarType::Boolean,
                "String" => VarType::String,
                other => return Err(err(format!("{name}: unknown type <{other}>"))),
            };
            md.variables.push(ScalarVariable {
                name: name.to_string(),
                value_reference: vr,
                causality,
                variability,
                var_type,
                unit: ty.attribute("unit").map(String::from),
                start: ty.attribute("start").map(String::from),
            });
        }

        let n = md.variables.len();
        if let Some(outputs) =
            child("ModelStructure").and_then(|ms| ms.children().find(|c| c.has_tag_name("Outputs")))
        {
            for u in outputs.children().filter(|c| c.has_tag_name("Unknown")) {
                let index = u
                    .attribute("index")
                    .and_then(|s| s.trim().parse::<usize>().ok())
                    .filter(|&i| (1..=n).contains(&i))
                    .ok_or_else(|| err("ModelStructure/Outputs: bad Unknown index"))?;
                let deps = u
                    .attribute("dependencies")
                    .map(|d| {
                        d.split_whitespace()
                            .map(|s| {
                                s.parse::<usize>()
                                    .ok()
                                    .filter(|&i| (1..=n).contains(&i))
                                    .map(|i| i - 1)
                                    .ok_or_else(|| err(format!("bad dependency index \"{s}\"")))
                            })
                            .collect::<Result<Vec<_>, _>>()
                    })
                    .transpose()?;
                md.output_dependencies.insert(index - 1, deps);
            }
        }
        Ok(md)
    }

    /// The variable called `name`, with its index.
    pub fn variable(&self, name: &str) -> Option<(usize, &ScalarVariable)> {
        self.variables
            .iter()
            .enumerate()
            .find(|(_, v)| v.name == name)
    }

    /// Variable `name` with causality `want`, with its index: an end of a
    /// connection of component `component` (named in the error).
    pub fn port(
        &self,
        component: &str,
        name: &str,
        want: Causality,
    ) -> Result<(usize, &ScalarVariable), PortError> {
        let (i, v) = self.variable(name).ok_or_else(|| PortError::NoVariable {
            component: component.into(),
            variable: name.into(),
        })?;
        if v.causality != Some(want) {
            return Err(PortError::Causality {
                component: component.into(),
                variable: name.into(),
                want,
            });
        }
        Ok((i, v))
    }

    /// Indices of the outputs, in document order.
    pub fn outputs(&self) -> impl Iterator<Item = usize> + '_ {
        self.variables
            .iter()
            .enumerate()
            .filter(|(_, v)| v.causality == Some(Causality::Output))
            .map(|(i, _)| i)
    }

    /// Up to three variable names, among those `accept` takes, closest to
    /// `name` (for "did you mean" messages): the same letters and digits
    /// whatever the separators and case (`eta_x` for `eta.x`) first, then a
    /// name that ends in `.name` (`controller.k2` for `k2`), then one whose
    /// letters end with the letters of `name` (`initial.eta.z` for
    /// `eta0.z`), then by Jaro–Winkler similarity of the squashed names (at
    /// least 0.75).
    pub fn closest(&self, name: &str, accept: impl Fn(&ScalarVariable) -> bool) -> Vec<String> {
        let squash = |s: &str| -> String {
            s.chars()
                .filter(char::is_ascii_alphanumeric)
                .map(|c| c.to_ascii_lowercase())
                .collect()
        };
        let target = squash(name);
        let suffix = format!(".{name}");
        // `eta0.z` -> `etaz`, a tail of `initial.eta.z`.
        let letters: String = target.chars().filter(char::is_ascii_alphabetic).collect();
        let mut scored: Vec<(f64, &str)> = self
            .variables
            .iter()
            .filter(|v| accept(v))
            .map(|v| {
                let s = squash(&v.name);
                let score = if s == target {
                    2.0
                } else if v.name.ends_with(&suffix) {
                    1.5
                } else if !letters.is_empty() && s.ends_with(&letters) {
                    1.2
                } else {
                    strsim::jaro_winkler(&target, &s)
                };
                (score, v.name.as_str())
            })
            .filter(|(s, _)| *s >= 0.75)
            .collect();
        scored.sort_by(|a, b| b.0.total_cmp(&a.0).then(a.1.cmp(b.1)));
        scored
            .into_iter()
            .take(3)
            .map(|(_, n)| n.to_string())
            .collect()
    }

    /// This description with every output declared independent of every
    /// input at a communication point (dependencies on other variables are
    /// kept): what the master assumes for a component given
    /// `--assume-no-feedthrough`. Also returns how many outputs declared (or,
    /// without a declaration, implied) a dependency on an input.
    pub fn without_feedthrough(&self) -> (Self, usize) {
        let mut md = self.clone();
        let mut changed = 0;
        for out in self.outputs() {
            if !self.feedthrough_inputs(out).is_empty() {
                changed += 1;
            }
            let kept = match self.output_dependencies.get(&out) {
                Some(Some(deps)) => deps
                    .iter()
                    .copied()
                    .filter(|&i| self.variables[i].causality != Some(Causality::Input))
                    .collect(),
                _ => Vec::new(),
            };
            md.output_dependencies.insert(out, Some(kept));
        }
        (md, changed)
    }

    /// Indices of the inputs that output `index` depends on algebraically
    /// (direct feedthrough). Undeclared dependencies mean all inputs (FMI
    /// 2.0 section 2.2.8); only inputs are returned.
    pub fn feedthrough_inputs(&self, index: usize) -> Vec<usize> {
        let is_input = |i: &usize| self.variables[*i].causality == Some(Causality::Input);
        match self.output_dependencies.get(&index) {
            Some(Some(deps)) => deps.iter().copied().filter(is_input).collect(),
            _ => (0..self.variables.len()).filter(is_input).collect(),
        }
    }
}
