//! `uaav swap BASE.ssp --replace COMPONENT=MY.fmu … --out NEW.ssp`: a new
//! SSP package with some components' FMUs replaced, after checking every
//! connection of the base package against the new FMUs.
//!
//! For each connection that touches a replaced component, the new FMU must
//! have the variable of that end, with the causality the connection needs
//! (output at the start, input at the end), the type of the other end, and
//! the same unit when both ends declare one. A missing variable is an error
//! naming what was expected and the closest names the FMU has, except for
//! the connections the interface marks optional (the plant's `appliedTau.*`:
//! without them the controller falls back to its own τ, which is right
//! under Gauss–Seidel exchange only); those are dropped and reported. Every
//! problem is reported at once.
//!
//! The new package's connector lists are built from the FMUs it holds
//! (every output, the connected inputs), its parameter bindings and default
//! experiment are the base's, and `--assume-no-feedthrough COMPONENT` is
//! recorded as the component's annotation, which `uaav run` honours. The
//! report says which outputs of the replaced FMUs the new ones lack (not
//! needed by the loop), what it assumed, and what to set next: the
//! controller's `nominal.*` parameters where the new plant's parameters of
//! the same names differ.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::str::FromStr;

use crate::interface;
use crate::master::graph;
use crate::master::model::{Causality, ModelDescription, ModelDescriptionError, ScalarVariable};
use crate::master::ssp::{self, Connection, Ssp, SspFmu, SystemStructure};
use crate::master::{FormError, MasterError};

/// `COMPONENT=PATH.fmu`.
#[derive(Debug, Clone, PartialEq)]
pub struct Replacement {
    /// The component of the base package.
    pub component: String,
    /// The FMU that replaces its FMU.
    pub fmu: PathBuf,
}

impl FromStr for Replacement {
    type Err = FormError;

    fn from_str(s: &str) -> Result<Self, FormError> {
        let bad = || FormError::new(s, "COMPONENT=FILE.fmu");
        let (c, f) = s.split_once('=').ok_or_else(bad)?;
        if c.trim().is_empty() || f.trim().is_empty() {
            return Err(bad());
        }
        Ok(Self {
            component: c.trim().to_string(),
            fmu: PathBuf::from(f.trim()),
        })
    }
}

/// What to swap.
#[derive(Debug, Clone)]
pub struct SwapConfig {
    /// The package to start from.
    pub base: PathBuf,
    /// The replacements.
    pub replace: Vec<Replacement>,
    /// Components whose outputs `uaav run` shall take as independent of
    /// their inputs (recorded in the package).
    pub assume_no_feedthrough: Vec<String>,
}

/// Why a swap was refused.
#[derive(Debug, thiserror::Error)]
pub enum SwapError {
    /// The base package cannot be read, or the new one cannot be built.
    #[error(transparent)]
    Ssp(#[from] ssp::SspError),
    /// A replacing FMU cannot be read.
    #[error("{}: {source}", .path.display())]
    Read {
        /// The FMU given to `--replace`.
        path: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
    /// An FMU's modelDescription.xml is missing or unusable.
    #[error("{}: {source}", .fmu.display())]
    ModelDescription {
        /// The FMU given to `--replace`, or its source in the base package
        /// (`resources/….fmu`).
        fmu: PathBuf,
        /// What is wrong with it.
        source: ModelDescriptionError,
    },
    /// A replacing FMU is not an FMI 2.0 Co-Simulation FMU.
    #[error(
        "{}: not an FMI 2.0 Co-Simulation FMU (fmiVersion {fmi_version}, {})",
        .path.display(),
        if *.co_simulation { "Co-Simulation" } else { "no Co-Simulation interface" }
    )]
    NotCoSimulation {
        /// The FMU given to `--replace`.
        path: PathBuf,
        /// Its fmiVersion.
        fmi_version: String,
        /// Whether it has a Co-Simulation interface.
        co_simulation: bool,
    },
    /// `--replace` or `--assume-no-feedthrough` names a component the base
    /// package does not have.
    #[error(
        "{what} {component}: {} has no such component (components: {})",
        .base.display(),
        .components.join(", ")
    )]
    UnknownComponent {
        /// The option: `--replace` or `--assume-no-feedthrough`.
        what: &'static str,
        /// The name given.
        component: String,
        /// The base package.
        base: PathBuf,
        /// Its components.
        components: Vec<String>,
    },
    /// `--replace` names the same component twice.
    #[error("--replace {0}: given twice")]
    ReplacedTwice(String),
    /// A `--replace` path that does not end in a file name.
    #[error("{}: not a file name", .0.display())]
    NotAFileName(PathBuf),
    /// The new system cannot be wired (a connection the master refuses).
    #[error(transparent)]
    Master(#[from] MasterError),
    /// The new FMUs do not fit the connections: one message per problem.
    #[error(
        "the new FMU does not fit the package's connections ({} problem{}):{}",
        .0.len(),
        if .0.len() == 1 { "" } else { "s" },
        .0.iter().map(|p| format!("\n  - {p}")).collect::<String>()
    )]
    Interface(Vec<String>),
    /// `--out` names the base package itself.
    #[error(
        "--out {} is the base package: write the new package to another file",
        .0.display()
    )]
    OutIsBase(PathBuf),
    /// `--out` does not end in a file name.
    #[error("--out {}: not a file name", .0.display())]
    OutNotAFileName(PathBuf),
    /// The folder of `--out` cannot be created.
    #[error("cannot create {}: {source}", .path.display())]
    CreateDir {
        /// The folder.
        path: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
    /// The new package cannot be written (to its temporary file, or renamed
    /// to `--out`).
    #[error("cannot write {}: {source}", .path.display())]
    Write {
        /// The file.
        path: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
}

/// The new package and what the swap found.
#[derive(Debug, Clone)]
pub struct Swapped {
    /// The `.ssp` archive.
    pub bytes: Vec<u8>,
    /// Its system structure.
    pub structure: SystemStructure,
    /// Connections left out because the new FMU lacks an optional end.
    pub dropped: Vec<String>,
    /// Remarks: outputs the new FMUs lack, undeclared units, feedthrough.
    pub notes: Vec<String>,
    /// What to set next, as `--set` arguments with the reason.
    pub next: Vec<String>,
}

/// One component's FMU while swapping.
struct Unit {
    file_name: String,
    bytes: Vec<u8>,
    md: ModelDescription,
    replaced: bool,
}

fn describe(v: &ScalarVariable) -> String {
    let causality = match v.causality {
        Some(Causality::Input) => "input",
        Some(Causality::Output) => "output",
        Some(Causality::Parameter) => "parameter",
        Some(Causality::CalculatedParameter) => "calculated parameter",
        Some(Causality::Local) => "local variable",
        None => "independent variable",
    };
    match &v.unit {
        Some(u) => format!("a {} {causality} `{}` [{u}]", v.var_type, v.name),
        None => format!("a {} {causality} `{}`", v.var_type, v.name),
    }
}

/// Up to three names of `md` with causality `want` closest to `name`.
fn closest(md: &ModelDescription, name: &str, want: Causality) -> Vec<String> {
    md.closest(name, |v| v.causality == Some(want))
}

fn grouped_str(names: &[&str]) -> String {
    let owned: Vec<String> = names.iter().map(|s| s.to_string()).collect();
    grouped(&owned).join(", ")
}

/// `a.{b,c}` for names sharing the prefix before their last dot.
fn grouped(names: &[String]) -> Vec<String> {
    let mut groups: BTreeMap<&str, Vec<&str>> = BTreeMap::new();
    let mut order = Vec::new();
    for n in names {
        let (head, tail) = n.rsplit_once('.').unwrap_or(("", n));
        if !groups.contains_key(head) {
            order.push(head);
        }
        groups.entry(head).or_default().push(tail);
    }
    order
        .into_iter()
        .map(|h| {
            let tails = &groups[h];
            match (h, tails.len()) {
                ("", _) => tails.join(", "),
                (_, 1) => format!("{h}.{}", tails[0]),
                _ => format!("{h}.{{{}}}", tails.join(",")),
            }
        })
        .collect()
}

fn load(path: &Path) -> Result<(Vec<u8>, ModelDescription), SwapError> {
    let bytes = std::fs::read(path).map_err(|source| SwapError::Read {
        path: path.into(),
        source,
    })?;
    let md = ssp::read_model_description(&bytes).map_err(|source| SwapError::ModelDescription {
        fmu: path.into(),
        source,
    })?;
    if md.fmi_version != "2.0" || md.cs_model_identifier.is_none() {
        return Err(SwapError::NotCoSimulation {
            path: path.into(),
            co_simulation: md.cs_model_identifier.is_some(),
            fmi_version: md.fmi_version,
        });
    }
    Ok((bytes, md))
}

/// Checks one end of a connection on a replaced component's new FMU:
/// causality, type against the other end, unit against the other end (or
/// the replaced FMU's variable).
#[allow(clippy::too_many_arguments)]
fn check_end(
    problems: &mut Vec<String>,
    unitless: &mut BTreeMap<(String, String), Vec<String>>,
    connection: &Connection,
    component: &str,
    fmu: &str,
    v: &ScalarVariable,
    wanted: Causality,
    other: Option<&ScalarVariable>,
    old: Option<&ScalarVariable>,
) {
    let role = if wanted == Causality::Output {
        "output"
    } else {
        "input"
    };
    if v.causality != Some(wanted) {
        problems.push(format!(
            "{connection}: {fmu} has {} where the connection needs an {role}",
            describe(v)
        ));
        return;
    }
    if let Some(o) = other {
        if o.var_type != v.var_type {
            problems.push(format!(
                "{connection}: {component}.{} in {fmu} is {}, the other end is {}",
                v.name, v.var_type, o.var_type
            ));
            return;
        }
    }
    let expected = other
        .and_then(|o| o.unit.clone())
        .or_else(|| old.and_then(|o| o.unit.clone()));
    match (&v.unit, &expected) {
        (Some(u), Some(e)) if u != e => problems.push(format!(
            "{connection}: {component}.{} in {fmu} is in {u}, expected {e}",
            v.name
        )),
        (None, Some(e)) => {
            let list = unitless
                .entry((component.to_string(), fmu.to_string()))
                .or_default();
            let entry = format!("{} [{e}]", v.name);
            if !list.contains(&entry) {
                list.push(entry);
            }
        }
        _ => {}
    }
}

/// Builds the swapped package (module doc). Nothing is written.
pub fn swap(config: &SwapConfig) -> Result<Swapped, SwapError> {
    let base = Ssp::read(&config.base)?;
    let names: Vec<&str> = base
        .structure
        .components
        .iter()
        .map(|c| c.name.as_str())
        .collect();
    let unknown = |c: &str, what: &'static str| SwapError::UnknownComponent {
        what,
        component: c.into(),
        base: config.base.clone(),
        components: names.iter().map(|n| n.to_string()).collect(),
    };
    let mut units: BTreeMap<String, Unit> = BTreeMap::new();
    for c in &base.structure.components {
        let bytes = base.files[&c.source].clone();
        let md =
            ssp::read_model_description(&bytes).map_err(|source| SwapError::ModelDescription {
                fmu: PathBuf::from(&c.source),
                source,
            })?;
        let file_name = c.source.trim_start_matches("resources/").to_string();
        units.insert(
            c.name.clone(),
            Unit {
                file_name,
                bytes,
                md,
                replaced: false,
            },
        );
    }
    let old: BTreeMap<String, ModelDescription> = units
        .iter()
        .map(|(k, u)| (k.clone(), u.md.clone()))
        .collect();
    let mut shown: BTreeMap<String, String> = BTreeMap::new();
    for r in &config.replace {
        let unit = units
            .get_mut(&r.component)
            .ok_or_else(|| unknown(&r.component, "--replace"))?;
        if unit.replaced {
            return Err(SwapError::ReplacedTwice(r.component.clone()));
        }
        let (bytes, md) = load(&r.fmu)?;
        let file_name = r
            .fmu
            .file_name()
            .map(|f| f.to_string_lossy().into_owned())
            .ok_or_else(|| SwapError::NotAFileName(r.fmu.clone()))?;
        *unit = Unit {
            file_name,
            bytes,
            md,
            replaced: true,
        };
        shown.insert(r.component.clone(), r.fmu.display().to_string());
    }
    for c in &config.assume_no_feedthrough {
        if !units.contains_key(c) {
            return Err(unknown(c, "--assume-no-feedthrough"));
        }
    }
    // Two different FMUs under one file name: prefix the component's name.
    let mut by_name: BTreeMap<String, Vec<u8>> = BTreeMap::new();
    for (component, u) in units.iter_mut() {
        if let Some(b) = by_name.get(&u.file_name) {
            if *b != u.bytes {
                u.file_name = format!("{component}-{}", u.file_name);
            }
        }
        by_name.insert(u.file_name.clone(), u.bytes.clone());
    }

    let mut problems = Vec::new();
    let mut notes = Vec::new();
    let mut unitless = BTreeMap::new();
    let mut kept = Vec::new();
    let mut dropped = Vec::new();
    for c in &base.structure.connections {
        let (a, b) = (&units[&c.start_element], &units[&c.end_element]);
        if !a.replaced && !b.replaced {
            kept.push(c.clone());
            continue;
        }
        let from = a.md.variable(&c.start_connector).map(|(_, v)| v);
        let to = b.md.variable(&c.end_connector).map(|(_, v)| v);
        let optional = interface::optional_connection(&c.start_connector, &c.end_connector);
        let mut missing_optional = false;
        for (unit, component, name, var, wanted, other, old_var) in [
            (
                a,
                &c.start_element,
                &c.start_connector,
                from,
                Causality::Output,
                to,
                old[&c.start_element]
                    .variable(&c.start_connector)
                    .map(|(_, v)| v),
            ),
            (
                b,
                &c.end_element,
                &c.end_connector,
                to,
                Causality::Input,
                from,
                old[&c.end_element]
                    .variable(&c.end_connector)
                    .map(|(_, v)| v),
            ),
        ] {
            if !unit.replaced {
                continue;
            }
            let fmu = &shown[component.as_str()];
            let Some(var) = var else {
                if optional {
                    missing_optional = true;
                    continue;
                }
                let expected = old_var.map(describe).unwrap_or_else(|| {
                    format!(
                        "an {}",
                        if wanted == Causality::Output {
                            "output"
                        } else {
                            "input"
                        }
                    )
                });
                let near = closest(&unit.md, name, wanted);
                let kind = if wanted == Causality::Output {
                    "outputs"
                } else {
                    "inputs"
                };
                let of_kind: Vec<&str> = unit
                    .md
                    .variables
                    .iter()
                    .filter(|v| v.causality == Some(wanted))
                    .map(|v| v.name.as_str())
                    .collect();
                problems.push(format!(
                    "{c}: {fmu} has no variable `{name}` (expected {expected}){}",
                    if !near.is_empty() {
                        format!("; closest names it has: {}", near.join(", "))
                    } else if of_kind.is_empty() {
                        format!("; it has no {kind}")
                    } else {
                        format!("; none of its {kind} is close: {}", grouped_str(&of_kind))
                    }
                ));
                continue;
            };
            check_end(
                &mut problems,
                &mut unitless,
                c,
                component,
                fmu,
                var,
                wanted,
                other,
                old_var,
            );
        }
        if missing_optional {
            dropped.push(c.to_string());
        } else {
            kept.push(c.clone());
        }
    }
    // Start values bound in the base package must exist in the new FMU.
    for p in &base.structure.parameter_values {
        let u = &units[&p.component];
        if u.replaced && u.md.variable(&p.variable).is_none() {
            problems.push(format!(
                "the package binds {}.{} = {}, which {} does not have",
                p.component, p.variable, p.value, shown[&p.component]
            ));
        }
    }
    if !problems.is_empty() {
        return Err(SwapError::Interface(problems));
    }
    for ((component, fmu), vars) in &unitless {
        notes.push(format!(
            "{fmu} declares no unit on {} connected variable{} of {component}, taken as the \
             other end's: {}",
            vars.len(),
            if vars.len() == 1 { "" } else { "s" },
            vars.join(", ")
        ));
    }

    // What the replaced FMUs offered that the new ones do not (the loop
    // does not need it: every connection is checked above).
    for (component, u) in &units {
        if !u.replaced {
            continue;
        }
        let missing: Vec<String> = old[component]
            .outputs()
            .map(|i| old[component].variables[i].name.clone())
            .filter(|n| u.md.variable(n).is_none())
            .collect();
        if !missing.is_empty() {
            notes.push(format!(
                "{} has no {} (outputs of the FMU it replaces that no connection needs: \
                 results.csv will not have them)",
                shown[component],
                grouped(&missing).join(", ")
            ));
        }
    }
    if !dropped.is_empty() {
        notes.push(format!(
            "left out {} optional connection{} whose end the new FMU does not have: {}",
            dropped.len(),
            if dropped.len() == 1 { "" } else { "s" },
            dropped.join(", ")
        ));
    }

    let order: Vec<&String> = base.structure.components.iter().map(|c| &c.name).collect();
    let fmus: Vec<SspFmu<'_>> = order
        .iter()
        .map(|c| SspFmu {
            component: c.as_str(),
            file_name: &units[c.as_str()].file_name,
            bytes: &units[c.as_str()].bytes,
        })
        .collect();
    let mut structure = SystemStructure::from_fmus(
        &base.structure.name,
        &fmus,
        &kept,
        base.structure.experiment,
    )?;
    structure.parameter_values = base.structure.parameter_values.clone();
    for (new, was) in structure
        .components
        .iter_mut()
        .zip(&base.structure.components)
    {
        new.assume_no_feedthrough = config.assume_no_feedthrough.contains(&new.name)
            || (was.assume_no_feedthrough && !units[&new.name].replaced);
    }

    // Would Gauss–Seidel order the new system?
    let comp_names: Vec<String> = order.iter().map(|s| s.to_string()).collect();
    let mds: Vec<ModelDescription> = structure
        .components
        .iter()
        .map(|c| {
            let md = &units[&c.name].md;
            if c.assume_no_feedthrough {
                md.without_feedthrough().0
            } else {
                md.clone()
            }
        })
        .collect();
    let refs: Vec<&ModelDescription> = mds.iter().collect();
    let links = graph::resolve(&comp_names, &refs, &structure.connections)?;
    match graph::gauss_seidel_order(&links, &comp_names, &refs) {
        Err(MasterError::AlgebraicLoop { components, .. }) => {
            let suspects: Vec<&String> = components
                .iter()
                .filter(|c| units[c.as_str()].replaced)
                .collect();
            notes.push(format!(
                "Gauss-Seidel exchange will find an algebraic loop: {} declare{} direct \
                 feedthrough (no dependencies attribute in ModelStructure/Outputs means every \
                 input). If {} outputs at a communication point do not depend on {} inputs, \
                 swap again with --assume-no-feedthrough {}; or run with --scheme jacobi",
                components.join(" and "),
                if components.len() == 1 { "s" } else { "" },
                if suspects.len() == 1 { "its" } else { "their" },
                if suspects.len() == 1 { "its" } else { "their" },
                suspects
                    .first()
                    .map_or_else(|| components[0].as_str(), |s| s.as_str())
            ));
        }
        Err(e) => return Err(e.into()),
        Ok(_) => {}
    }
    for c in structure
        .components
        .iter()
        .filter(|c| c.assume_no_feedthrough)
    {
        notes.push(format!(
            "recorded: uaav run takes {}'s outputs as independent of its inputs at a \
             communication point (AssumeNoFeedthrough)",
            c.name
        ));
    }

    // What to set next: a component with `nominal.X` parameters describing
    // a model of X, where a replaced FMU has a parameter X of another value.
    let mut next = Vec::new();
    for (component, u) in &units {
        if !u.replaced {
            continue;
        }
        for (other, ou) in &units {
            if other == component {
                continue;
            }
            let nominal: Vec<&ScalarVariable> = ou
                .md
                .variables
                .iter()
                .filter(|v| {
                    v.causality == Some(Causality::Parameter) && v.name.starts_with("nominal.")
                })
                .collect();
            if nominal.is_empty() {
                continue;
            }
            let mut told = 0;
            for n in &nominal {
                let name = &n.name["nominal.".len()..];
                // The nominal model's own discretisation is not the vehicle's.
                if name.starts_with("numerics.") {
                    continue;
                }
                let Some((_, p)) = u.md.variable(name) else {
                    continue;
                };
                let (Some(a), Some(b)) = (&p.start, &n.start) else {
                    continue;
                };
                let same = match (a.trim().parse::<f64>(), b.trim().parse::<f64>()) {
                    (Ok(x), Ok(y)) => x == y,
                    _ => a == b,
                };
                if !same {
                    next.push(format!(
                        "--set {other}.{}={a}   ({component}'s {name} is {a}, {other}'s nominal model has {b})",
                        n.name
                    ));
                }
                told += 1;
            }
            next.push(format!(
                "{other}'s nominal model describes the vehicle it controls through {} \
                 `nominal.*` parameters ({told} of them have a parameter of the same name in \
                 the new {component}): set those that differ for yours with \
                 `uaav run … --set {other}.nominal.NAME=VALUE` (mass and inertia matter most)",
                nominal.len()
            ));
        }
    }

    let bytes = ssp::write(&structure, &fmus)?;
    Ok(Swapped {
        bytes,
        structure,
        dropped,
        notes,
        next,
    })
}

/// Writes the swapped package to `out` through a temporary file next to it,
/// so that a failed write never leaves a truncated package behind.
pub fn write(swapped: &Swapped, out: &Path) -> Result<(), SwapError> {
    let write_err = |path: &Path, source| SwapError::Write {
        path: path.into(),
        source,
    };
    if let Some(dir) = out.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(|source| SwapError::CreateDir {
            path: dir.into(),
            source,
        })?;
    }
    let name = out
        .file_name()
        .ok_or_else(|| SwapError::OutNotAFileName(out.into()))?;
    let tmp = out.with_file_name(format!(".{}.part", name.to_string_lossy()));
    std::fs::write(&tmp, &swapped.bytes).map_err(|e| write_err(&tmp, e))?;
    std::fs::rename(&tmp, out).map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        write_err(out, e)
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn md(outputs: &[&str]) -> ModelDescription {
        let vars: String = outputs
            .iter()
            .enumerate()
            .map(|(i, n)| {
                format!(
                    "<ScalarVariable name=\"{n}\" valueReference=\"{i}\" causality=\"output\" \
                     variability=\"continuous\" initial=\"exact\"><Real start=\"0\"/></ScalarVariable>"
                )
            })
            .collect();
        let unknowns: String = (1..=outputs.len())
            .map(|i| format!("<Unknown index=\"{i}\"/>"))
            .collect();
        ModelDescription::parse(&format!(
            "<?xml version=\"1.0\"?><fmiModelDescription fmiVersion=\"2.0\" modelName=\"M\" \
             guid=\"{{0}}\"><CoSimulation modelIdentifier=\"M\"/><ModelVariables>{vars}\
             </ModelVariables><ModelStructure><Outputs>{unknowns}</Outputs></ModelStructure>\
             </fmiModelDescription>"
        ))
        .expect("model description")
    }

    #[test]
    fn closest_names_ignore_separators_and_case() {
        let m = md(&["eta_x", "eta_y", "nu_u", "Height", "immersion"]);
        assert_eq!(
            closest(&m, "eta.x", Causality::Output)[0],
            "eta_x",
            "{:?}",
            closest(&m, "eta.x", Causality::Output)
        );
        assert_eq!(closest(&m, "height", Causality::Output)[0], "Height");
        assert!(closest(&m, "eta.x", Causality::Input).is_empty());
        assert!(closest(&m, "lyapunov", Causality::Output).is_empty());
        // `--set controller.k2=…` means variable `k2`; the FMU has `controller.k2`.
        let m = md(&["controller.k1", "controller.k2", "observer.c"]);
        assert_eq!(m.closest("k2", |_| true)[0], "controller.k2");
        let m = md(&["tau.Z", "initial.eta.z", "initial.nu.w"]);
        assert_eq!(m.closest("eta0.z", |_| true)[0], "initial.eta.z");
    }

    /// The messages the command line prints (and tests of it match on).
    #[test]
    fn refusals_print_the_messages_of_the_command_line() {
        let io = || std::io::Error::from(std::io::ErrorKind::NotFound);
        let cases = [
            (
                SwapError::Read {
                    path: "my/Lag.fmu".into(),
                    source: io(),
                },
                format!("my/Lag.fmu: {}", io()),
            ),
            (
                SwapError::ModelDescription {
                    fmu: "resources/Lag.fmu".into(),
                    source: ModelDescriptionError::Missing,
                },
                "resources/Lag.fmu: no modelDescription.xml in the FMU".into(),
            ),
            (
                SwapError::NotCoSimulation {
                    path: "Lag.fmu".into(),
                    fmi_version: "3.0".into(),
                    co_simulation: true,
                },
                "Lag.fmu: not an FMI 2.0 Co-Simulation FMU (fmiVersion 3.0, Co-Simulation)".into(),
            ),
            (
                SwapError::NotCoSimulation {
                    path: "Lag.fmu".into(),
                    fmi_version: "2.0".into(),
                    co_simulation: false,
                },
                "Lag.fmu: not an FMI 2.0 Co-Simulation FMU (fmiVersion 2.0, no Co-Simulation \
                 interface)"
                    .into(),
            ),
            (
                SwapError::UnknownComponent {
                    what: "--replace",
                    component: "lag9".into(),
                    base: "base.ssp".into(),
                    components: vec!["lag2".into(), "lag1".into()],
                },
                "--replace lag9: base.ssp has no such component (components: lag2, lag1)".into(),
            ),
            (
                SwapError::ReplacedTwice("lag1".into()),
                "--replace lag1: given twice".into(),
            ),
            (
                SwapError::NotAFileName("..".into()),
                "..: not a file name".into(),
            ),
            (
                SwapError::OutNotAFileName("..".into()),
                "--out ..: not a file name".into(),
            ),
            (
                SwapError::CreateDir {
                    path: "out".into(),
                    source: io(),
                },
                format!("cannot create out: {}", io()),
            ),
            (
                SwapError::Write {
                    path: "out/.new.ssp.part".into(),
                    source: io(),
                },
                format!("cannot write out/.new.ssp.part: {}", io()),
            ),
        ];
        for (e, text) in cases {
            assert_eq!(e.to_string(), text, "{e:?}");
        }
    }

    #[test]
    fn names_group_by_prefix() {
        let names: Vec<String> = ["disturbance.X", "disturbance.Y", "phase", "a.b.c", "a.b.d"]
            .iter()
            .map(|s| s.to_string())
            .collect();
        assert_eq!(grouped(&names), ["disturbance.{X,Y}", "phase", "a.b.{c,d}"]);
    }
}
