//! SSP 1.0 packages (System Structure and Parameterization, Modelica
//! Association): a zip holding `SystemStructure.ssd` and the FMUs under
//! `resources/`.
//!
//! The reader takes the subset a flat co-simulation needs: one `<System>`
//! of `<Component>`s (FMUs, `source="resources/X.fmu"`), their
//! `<Connectors>`, the `<Connections>` between component connectors, the
//! `<DefaultExperiment>`, and parameter values bound to a component inline
//! or through an `.ssv` file of the package, and this master's own
//! annotations (type [`MASTER_ANNOTATION`]): the step size on the default
//! experiment, `<master:AssumeNoFeedthrough/>` on a component. Anything else that changes
//! the meaning of the system (nested systems, connections to system
//! connectors, parameter mappings, signal dictionaries) is refused with an
//! error rather than ignored.
//!
//! The writer produces a package that validates against the SSP 1.0 schema
//! and that fmpy's `simulate_ssp` runs: geometry on every element, only
//! connected inputs declared as connectors (fmpy wires an input connector
//! without a connection to an unrelated source), every output declared (fmpy
//! records connectors only), and the step size in an annotation of the
//! default experiment (SSP 1.0 has no attribute for it).

use std::collections::BTreeMap;
use std::fmt::{self, Write as _};
use std::io::{Cursor, Read, Write as _};
use std::path::Path;

use fmi2_export::xml::escape;
use zip::write::SimpleFileOptions;
use zip::{CompressionMethod, DateTime, ZipArchive, ZipWriter};

use super::model::{Causality, ModelDescription, VarType};

/// Namespace of SystemStructure.ssd elements.
pub const NS_SSD: &str = "http://ssp-standard.org/SSP1/SystemStructureDescription";
/// Namespace of the SSP common types (`ssc:Real`, `ssc:Annotation`).
pub const NS_SSC: &str = "http://ssp-standard.org/SSP1/SystemStructureCommon";
/// Namespace of parameter values (`.ssv`).
pub const NS_SSV: &str = "http://ssp-standard.org/SSP1/SystemStructureParameterValues";
/// Annotation type of this master's settings: the communication step size
/// (on the default experiment) and an assumed absence of feedthrough (on a
/// component).
pub const MASTER_ANNOTATION: &str = "org.uaav-fmu.master";
/// Namespace of the element inside that annotation.
pub const NS_MASTER: &str = "urn:uaav-fmu:master";
/// Name of the system structure file inside the package.
pub const SSD_FILE: &str = "SystemStructure.ssd";

/// Kind of a connector (SSP 1.0 `kind`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ConnectorKind {
    /// `input`.
    Input,
    /// `output`.
    Output,
    /// `parameter`.
    Parameter,
    /// `calculatedParameter`.
    CalculatedParameter,
    /// `inout`.
    Inout,
    /// `unspecified`.
    Unspecified,
}

impl ConnectorKind {
    /// The attribute value.
    pub fn as_str(self) -> &'static str {
        match self {
            ConnectorKind::Input => "input",
            ConnectorKind::Output => "output",
            ConnectorKind::Parameter => "parameter",
            ConnectorKind::CalculatedParameter => "calculatedParameter",
            ConnectorKind::Inout => "inout",
            ConnectorKind::Unspecified => "unspecified",
        }
    }

    fn parse(s: &str) -> Option<Self> {
        Some(match s {
            "input" => ConnectorKind::Input,
            "output" => ConnectorKind::Output,
            "parameter" => ConnectorKind::Parameter,
            "calculatedParameter" => ConnectorKind::CalculatedParameter,
            "inout" => ConnectorKind::Inout,
            "unspecified" => ConnectorKind::Unspecified,
            _ => return None,
        })
    }
}

/// A `<Connector>` of a component: a variable of its FMU.
#[derive(Debug, Clone, PartialEq)]
pub struct Connector {
    /// The FMU variable's name.
    pub name: String,
    /// Its kind.
    pub kind: ConnectorKind,
    /// Its type, when the connector declares one.
    pub var_type: Option<VarType>,
}

/// A `<Component>`: one FMU instance.
#[derive(Debug, Clone, PartialEq)]
pub struct Component {
    /// Instance name (unique in the system).
    pub name: String,
    /// Path of the FMU inside the package, e.g. `resources/UaavPlant.fmu`.
    pub source: String,
    /// Declared connectors.
    pub connectors: Vec<Connector>,
    /// The master treats this component's outputs as independent of its
    /// inputs at a communication point, whatever its ModelStructure says
    /// (annotation `<master:AssumeNoFeedthrough/>`; `uaav run
    /// --assume-no-feedthrough`).
    pub assume_no_feedthrough: bool,
}

/// A `<Connection>` from a component's output to another's input.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Connection {
    /// Source component.
    pub start_element: String,
    /// Source connector (an output of the source component).
    pub start_connector: String,
    /// Destination component.
    pub end_element: String,
    /// Destination connector (an input of the destination component).
    pub end_connector: String,
}

impl Connection {
    /// `start_element.start_connector → end_element.end_connector`.
    pub fn new(
        start_element: &str,
        start_connector: &str,
        end_element: &str,
        end_connector: &str,
    ) -> Self {
        Self {
            start_element: start_element.into(),
            start_connector: start_connector.into(),
            end_element: end_element.into(),
            end_connector: end_connector.into(),
        }
    }
}

impl fmt::Display for Connection {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{}.{} -> {}.{}",
            self.start_element, self.start_connector, self.end_element, self.end_connector
        )
    }
}

/// `<DefaultExperiment>` plus the step size annotation.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Experiment {
    /// `startTime` (s).
    pub start_time: Option<f64>,
    /// `stopTime` (s).
    pub stop_time: Option<f64>,
    /// Communication step size (s), from the master annotation.
    pub step_size: Option<f64>,
}

/// A start value bound to a component variable by a `<ParameterBinding>`.
#[derive(Debug, Clone, PartialEq)]
pub struct ParameterValue {
    /// Component name.
    pub component: String,
    /// FMU variable name (binding prefix applied).
    pub variable: String,
    /// The value as written.
    pub value: String,
}

/// The content of `SystemStructure.ssd` that the master uses.
#[derive(Debug, Clone, PartialEq)]
pub struct SystemStructure {
    /// `SystemStructureDescription/@name`, also the system's name.
    pub name: String,
    /// The components, in document order.
    pub components: Vec<Component>,
    /// The connections, in document order.
    pub connections: Vec<Connection>,
    /// The default experiment, if given.
    pub experiment: Experiment,
    /// Start values from parameter bindings, in document order.
    pub parameter_values: Vec<ParameterValue>,
}

/// A read SSP package: the structure and every file under `resources/`.
#[derive(Debug, Clone)]
pub struct Ssp {
    /// SystemStructure.ssd.
    pub structure: SystemStructure,
    /// Every other file of the archive, by path.
    pub files: BTreeMap<String, Vec<u8>>,
}

/// An FMU to put into a package: component name, file name under
/// `resources/` and the `.fmu` bytes.
#[derive(Debug, Clone, Copy)]
pub struct SspFmu<'a> {
    /// Component (instance) name in the system.
    pub component: &'a str,
    /// File name of the FMU, e.g. `UaavPlant.fmu`; stored as `resources/<file_name>`.
    pub file_name: &'a str,
    /// The `.fmu` archive.
    pub bytes: &'a [u8],
}

/// An SSP package that cannot be read or written.
#[derive(Debug)]
pub enum SspError {
    /// The archive itself (zip, I/O).
    Archive(String),
    /// SystemStructure.ssd is malformed or uses what the master does not support.
    Structure(String),
}

impl fmt::Display for SspError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SspError::Archive(m) => write!(f, "SSP archive: {m}"),
            SspError::Structure(m) => write!(f, "{SSD_FILE}: {m}"),
        }
    }
}

impl std::error::Error for SspError {}

fn structure_err(msg: impl Into<String>) -> SspError {
    SspError::Structure(msg.into())
}

fn archive_err(e: impl fmt::Display) -> SspError {
    SspError::Archive(e.to_string())
}

impl Ssp {
    /// Reads the package at `path`.
    pub fn read(path: &Path) -> Result<Self, SspError> {
        let bytes = std::fs::read(path)
            .map_err(|e| SspError::Archive(format!("{}: {e}", path.display())))?;
        Self::from_bytes(&bytes)
    }

    /// Reads a package from memory.
    pub fn from_bytes(bytes: &[u8]) -> Result<Self, SspError> {
        let mut zip = ZipArchive::new(Cursor::new(bytes)).map_err(archive_err)?;
        let mut files = BTreeMap::new();
        let mut ssd = None;
        for i in 0..zip.len() {
            let mut f = zip.by_index(i).map_err(archive_err)?;
            if f.is_dir() {
                continue;
            }
            let name = f.name().map_err(archive_err)?.to_string();
            let mut data = Vec::new();
            f.read_to_end(&mut data).map_err(archive_err)?;
            if name == SSD_FILE {
                ssd = Some(data);
            } else {
                files.insert(name, data);
            }
        }
        let ssd = ssd.ok_or_else(|| SspError::Archive(format!("no {SSD_FILE} in the package")))?;
        let xml = std::str::from_utf8(&ssd).map_err(|_| structure_err("not UTF-8"))?;
        let structure = parse_ssd(xml, &files)?;
        for c in &structure.components {
            if !files.contains_key(&c.source) {
                return Err(structure_err(format!(
                    "component {}: source \"{}\" is not in the package",
                    c.name, c.source
                )));
            }
        }
        Ok(Self { structure, files })
    }
}

fn is(node: &roxmltree::Node<'_, '_>, ns: &str, name: &str) -> bool {
    node.is_element() && node.tag_name().name() == name && node.tag_name().namespace() == Some(ns)
}

fn children<'a, 'i>(
    node: roxmltree::Node<'a, 'i>,
    ns: &'a str,
    name: &'a str,
) -> impl Iterator<Item = roxmltree::Node<'a, 'i>> + 'a {
    node.children().filter(move |c| is(c, ns, name))
}

fn child<'a, 'i>(
    node: roxmltree::Node<'a, 'i>,
    ns: &'a str,
    name: &'a str,
) -> Option<roxmltree::Node<'a, 'i>> {
    children(node, ns, name).next()
}

fn attr_f64(node: roxmltree::Node<'_, '_>, name: &str) -> Result<Option<f64>, SspError> {
    node.attribute(name)
        .map(|s| {
            s.trim()
                .parse::<f64>()
                .map_err(|_| structure_err(format!("{name}=\"{s}\" is not a number")))
        })
        .transpose()
}

fn type_of(node: roxmltree::Node<'_, '_>) -> Option<VarType> {
    node.children()
        .filter(|c| c.is_element() && c.tag_name().namespace() == Some(NS_SSC))
        .find_map(|c| match c.tag_name().name() {
            "Real" => Some(VarType::Real),
            "Integer" | "Enumeration" => Some(VarType::Integer),
            "Boolean" => Some(VarType::Boolean),
            "String" => Some(VarType::String),
            _ => None,
        })
}

/// Parses SystemStructure.ssd; `files` resolves `.ssv` parameter sources.
pub fn parse_ssd(
    xml: &str,
    files: &BTreeMap<String, Vec<u8>>,
) -> Result<SystemStructure, SspError> {
    let doc = roxmltree::Document::parse(xml).map_err(|e| structure_err(e.to_string()))?;
    let root = doc.root_element();
    if !is(&root, NS_SSD, "SystemStructureDescription") {
        return Err(structure_err(
            "root is not an SSP 1.0 <ssd:SystemStructureDescription>",
        ));
    }
    let version = root.attribute("version").unwrap_or_default();
    if !version.starts_with("1.") {
        return Err(structure_err(format!(
            "SSP version \"{version}\" is not 1.x"
        )));
    }
    let system = child(root, NS_SSD, "System").ok_or_else(|| structure_err("no <System>"))?;
    let mut s = SystemStructure {
        name: root.attribute("name").unwrap_or_default().to_string(),
        components: Vec::new(),
        connections: Vec::new(),
        experiment: Experiment::default(),
        parameter_values: Vec::new(),
    };
    if child(system, NS_SSD, "ParameterBindings").is_some() {
        return Err(structure_err(
            "parameter bindings on the system are not supported (bind them to a component, or use --set)",
        ));
    }
    if child(system, NS_SSD, "SignalDictionaries").is_some() {
        return Err(structure_err("signal dictionaries are not supported"));
    }
    if let Some(elements) = child(system, NS_SSD, "Elements") {
        for e in elements.children().filter(|n| n.is_element()) {
            if !is(&e, NS_SSD, "Component") {
                return Err(structure_err(format!(
                    "<{}> in <Elements> is not supported (only a flat system of components)",
                    e.tag_name().name()
                )));
            }
            let name = e
                .attribute("name")
                .ok_or_else(|| structure_err("a component has no name"))?
                .to_string();
            let ty = e
                .attribute("type")
                .unwrap_or("application/x-fmu-sharedlibrary");
            if ty != "application/x-fmu-sharedlibrary" {
                return Err(structure_err(format!(
                    "component {name}: type \"{ty}\" is not an FMU"
                )));
            }
            let source = e
                .attribute("source")
                .ok_or_else(|| structure_err(format!("component {name}: no source")))?
                .trim_start_matches("./")
                .to_string();
            let mut connectors = Vec::new();
            if let Some(cs) = child(e, NS_SSD, "Connectors") {
                for c in children(cs, NS_SSD, "Connector") {
                    let cname = c.attribute("name").ok_or_else(|| {
                        structure_err(format!("component {name}: a connector has no name"))
                    })?;
                    let kind = c
                        .attribute("kind")
                        .and_then(ConnectorKind::parse)
                        .ok_or_else(|| {
                            structure_err(format!("connector {name}.{cname}: bad kind"))
                        })?;
                    connectors.push(Connector {
                        name: cname.to_string(),
                        kind,
                        var_type: type_of(c),
                    });
                }
            }
            if let Some(pbs) = child(e, NS_SSD, "ParameterBindings") {
                for pb in children(pbs, NS_SSD, "ParameterBinding") {
                    read_binding(&name, pb, files, &mut s.parameter_values)?;
                }
            }
            if s.components.iter().any(|c| c.name == name) {
                return Err(structure_err(format!("two components are named {name}")));
            }
            let assume_no_feedthrough = child(e, NS_SSD, "Annotations").is_some_and(|anns| {
                children(anns, NS_SSC, "Annotation")
                    .filter(|a| a.attribute("type") == Some(MASTER_ANNOTATION))
                    .any(|a| {
                        a.children()
                            .any(|n| is(&n, NS_MASTER, "AssumeNoFeedthrough"))
                    })
            });
            s.components.push(Component {
                name,
                source,
                connectors,
                assume_no_feedthrough,
            });
        }
    }
    if let Some(conns) = child(system, NS_SSD, "Connections") {
        for c in children(conns, NS_SSD, "Connection") {
            let get = |a: &str| c.attribute(a).map(str::to_string);
            let (Some(se), Some(sc), Some(ee), Some(ec)) = (
                get("startElement"),
                get("startConnector"),
                get("endElement"),
                get("endConnector"),
            ) else {
                return Err(structure_err(
                    "a connection to a system connector (no startElement or endElement) is not supported",
                ));
            };
            if c.children()
                .any(|n| n.is_element() && n.tag_name().name().ends_with("Transformation"))
            {
                return Err(structure_err(format!(
                    "connection {se}.{sc} -> {ee}.{ec}: transformations are not supported"
                )));
            }
            s.connections.push(Connection {
                start_element: se,
                start_connector: sc,
                end_element: ee,
                end_connector: ec,
            });
        }
    }
    if let Some(de) = child(root, NS_SSD, "DefaultExperiment") {
        s.experiment.start_time = attr_f64(de, "startTime")?;
        s.experiment.stop_time = attr_f64(de, "stopTime")?;
        if let Some(anns) = child(de, NS_SSD, "Annotations") {
            for a in children(anns, NS_SSC, "Annotation") {
                if a.attribute("type") != Some(MASTER_ANNOTATION) {
                    continue;
                }
                if let Some(fs) = a.children().find(|n| is(n, NS_MASTER, "FixedStepMaster")) {
                    s.experiment.step_size = attr_f64(fs, "stepSize")?;
                }
            }
        }
    }
    Ok(s)
}

/// Reads one component `<ParameterBinding>` (inline values or an `.ssv`
/// file of the package) into `out`.
fn read_binding(
    component: &str,
    pb: roxmltree::Node<'_, '_>,
    files: &BTreeMap<String, Vec<u8>>,
    out: &mut Vec<ParameterValue>,
) -> Result<(), SspError> {
    if child(pb, NS_SSD, "ParameterMapping").is_some() {
        return Err(structure_err(format!(
            "component {component}: parameter mappings are not supported"
        )));
    }
    let prefix = pb.attribute("prefix").unwrap_or_default();
    let mut push_set = |set: roxmltree::Node<'_, '_>| -> Result<(), SspError> {
        let params = child(set, NS_SSV, "Parameters");
        for p in params
            .into_iter()
            .flat_map(|ps| children(ps, NS_SSV, "Parameter"))
        {
            let name = p.attribute("name").ok_or_else(|| {
                structure_err(format!("component {component}: a parameter has no name"))
            })?;
            let value = p
                .children()
                .find(|n| n.is_element() && n.tag_name().namespace() == Some(NS_SSV))
                .and_then(|v| v.attribute("value"))
                .ok_or_else(|| structure_err(format!("parameter {component}.{name}: no value")))?;
            let variable = name.strip_prefix(prefix).unwrap_or(name);
            out.push(ParameterValue {
                component: component.to_string(),
                variable: variable.to_string(),
                value: value.to_string(),
            });
        }
        Ok(())
    };
    if let Some(src) = pb.attribute("source") {
        let src = src.trim_start_matches("./");
        let bytes = files.get(src).ok_or_else(|| {
            structure_err(format!(
                "component {component}: parameter source \"{src}\" is not in the package"
            ))
        })?;
        let xml =
            std::str::from_utf8(bytes).map_err(|_| structure_err(format!("{src}: not UTF-8")))?;
        let doc =
            roxmltree::Document::parse(xml).map_err(|e| structure_err(format!("{src}: {e}")))?;
        let set = doc.root_element();
        if !is(&set, NS_SSV, "ParameterSet") {
            return Err(structure_err(format!(
                "{src}: root is not <ssv:ParameterSet>"
            )));
        }
        push_set(set)?;
    }
    if let Some(values) = child(pb, NS_SSD, "ParameterValues") {
        for set in children(values, NS_SSV, "ParameterSet") {
            push_set(set)?;
        }
    }
    Ok(())
}

impl SystemStructure {
    /// The structure of a system of `fmus` wired by `connections`, with the
    /// connectors that fmpy needs: each connected input and every output of
    /// each FMU, typed from its modelDescription.xml. Checks that every
    /// connection joins an output to an input of the same type.
    pub fn from_fmus(
        name: &str,
        fmus: &[SspFmu<'_>],
        connections: &[Connection],
        experiment: Experiment,
    ) -> Result<Self, SspError> {
        let mut descriptions = BTreeMap::new();
        for f in fmus {
            let md = read_model_description(f.bytes)
                .map_err(|e| structure_err(format!("{}: {e}", f.file_name)))?;
            if descriptions.insert(f.component, md).is_some() {
                return Err(structure_err(format!(
                    "two components are named {}",
                    f.component
                )));
            }
        }
        let find = |component: &str, var: &str, want: Causality| {
            let md = descriptions
                .get(component)
                .ok_or_else(|| structure_err(format!("no component {component}")))?;
            let (_, v) = md
                .variable(var)
                .ok_or_else(|| structure_err(format!("{component} has no variable {var}")))?;
            if v.causality != Some(want) {
                return Err(structure_err(format!(
                    "{component}.{var} is not an {}",
                    if want == Causality::Input {
                        "input"
                    } else {
                        "output"
                    }
                )));
            }
            Ok(v.var_type)
        };
        for c in connections {
            let a = find(&c.start_element, &c.start_connector, Causality::Output)?;
            let b = find(&c.end_element, &c.end_connector, Causality::Input)?;
            if a != b {
                return Err(structure_err(format!("{c}: {a} to {b}")));
            }
        }
        let components = fmus
            .iter()
            .map(|f| {
                let md = &descriptions[f.component];
                let connectors = md
                    .variables
                    .iter()
                    .filter(|v| match v.causality {
                        Some(Causality::Output) => true,
                        Some(Causality::Input) => connections
                            .iter()
                            .any(|c| c.end_element == f.component && c.end_connector == v.name),
                        _ => false,
                    })
                    .map(|v| Connector {
                        name: v.name.clone(),
                        kind: if v.causality == Some(Causality::Input) {
                            ConnectorKind::Input
                        } else {
                            ConnectorKind::Output
                        },
                        var_type: Some(v.var_type),
                    })
                    .collect();
                Component {
                    name: f.component.to_string(),
                    source: format!("resources/{}", f.file_name),
                    connectors,
                    assume_no_feedthrough: false,
                }
            })
            .collect();
        Ok(Self {
            name: name.to_string(),
            components,
            connections: connections.to_vec(),
            experiment,
            parameter_values: Vec::new(),
        })
    }
}

/// Reads `modelDescription.xml` out of an `.fmu` archive in memory.
pub fn read_model_description(fmu: &[u8]) -> Result<ModelDescription, String> {
    let mut zip = ZipArchive::new(Cursor::new(fmu)).map_err(|e| e.to_string())?;
    let mut f = zip
        .by_name("modelDescription.xml")
        .map_err(|_| "no modelDescription.xml in the FMU".to_string())?;
    let mut xml = String::new();
    f.read_to_string(&mut xml).map_err(|e| e.to_string())?;
    ModelDescription::parse(&xml).map_err(|e| e.to_string())
}

/// SystemStructure.ssd for `s`: components in a row (ElementGeometry),
/// inputs on their left and outputs on their right edge
/// (ConnectorGeometry), a SystemGeometry enclosing them, and the default
/// experiment with the step size annotation. Parameter values are written
/// as inline bindings (which fmpy ignores; see the module documentation).
pub fn ssd_xml(s: &SystemStructure) -> String {
    const W: f64 = 120.0;
    const H: f64 = 80.0;
    const GAP: f64 = 80.0;
    let mut x = String::new();
    let w = &mut x;
    let _ = writeln!(w, "<?xml version=\"1.0\" encoding=\"UTF-8\"?>");
    let _ = writeln!(
        w,
        "<ssd:SystemStructureDescription xmlns:ssc=\"{NS_SSC}\" xmlns:ssd=\"{NS_SSD}\" \
         xmlns:ssv=\"{NS_SSV}\" version=\"1.0\" name=\"{}\" generationTool=\"uaav master\">",
        escape(&s.name)
    );
    let _ = writeln!(w, "  <ssd:System name=\"{}\">", escape(&s.name));
    if !s.components.is_empty() {
        let _ = writeln!(w, "    <ssd:Elements>");
    }
    for (i, c) in s.components.iter().enumerate() {
        let _ = writeln!(
            w,
            "      <ssd:Component name=\"{}\" type=\"application/x-fmu-sharedlibrary\" source=\"{}\">",
            escape(&c.name),
            escape(&c.source)
        );
        if !c.connectors.is_empty() {
            let _ = writeln!(w, "        <ssd:Connectors>");
            let inputs = c
                .connectors
                .iter()
                .filter(|k| k.kind == ConnectorKind::Input)
                .count();
            let others = c.connectors.len() - inputs;
            let (mut ni, mut no) = (0usize, 0usize);
            for k in &c.connectors {
                let (gx, gy) = if k.kind == ConnectorKind::Input {
                    ni += 1;
                    (0.0, ni as f64 / (inputs + 1) as f64)
                } else {
                    no += 1;
                    (1.0, no as f64 / (others + 1) as f64)
                };
                let _ = writeln!(
                    w,
                    "          <ssd:Connector name=\"{}\" kind=\"{}\">",
                    escape(&k.name),
                    k.kind.as_str()
                );
                if let Some(t) = k.var_type {
                    let _ = writeln!(w, "            <ssc:{t}/>");
                }
                let _ = writeln!(
                    w,
                    "            <ssd:ConnectorGeometry x=\"{gx}\" y=\"{gy}\"/>"
                );
                let _ = writeln!(w, "          </ssd:Connector>");
            }
            let _ = writeln!(w, "        </ssd:Connectors>");
        }
        let x1 = i as f64 * (W + GAP);
        let _ = writeln!(
            w,
            "        <ssd:ElementGeometry x1=\"{x1}\" y1=\"0\" x2=\"{}\" y2=\"{H}\"/>",
            x1 + W
        );
        let bound: Vec<_> = s
            .parameter_values
            .iter()
            .filter(|p| p.component == c.name)
            .collect();
        if !bound.is_empty() {
            let _ = writeln!(w, "        <ssd:ParameterBindings>");
            let _ = writeln!(w, "          <ssd:ParameterBinding>");
            let _ = writeln!(w, "            <ssd:ParameterValues>");
            let _ = writeln!(
                w,
                "              <ssv:ParameterSet version=\"1.0\" name=\"{}\">",
                escape(&c.name)
            );
            let _ = writeln!(w, "                <ssv:Parameters>");
            for p in bound {
                let _ = writeln!(
                    w,
                    "                  <ssv:Parameter name=\"{}\"><ssv:Real value=\"{}\"/></ssv:Parameter>",
                    escape(&p.variable),
                    escape(&p.value)
                );
            }
            let _ = writeln!(w, "                </ssv:Parameters>");
            let _ = writeln!(w, "              </ssv:ParameterSet>");
            let _ = writeln!(w, "            </ssd:ParameterValues>");
            let _ = writeln!(w, "          </ssd:ParameterBinding>");
            let _ = writeln!(w, "        </ssd:ParameterBindings>");
        }
        if c.assume_no_feedthrough {
            let _ = writeln!(w, "        <ssd:Annotations>");
            let _ = writeln!(w, "          <ssc:Annotation type=\"{MASTER_ANNOTATION}\">");
            let _ = writeln!(
                w,
                "            <master:AssumeNoFeedthrough xmlns:master=\"{NS_MASTER}\"/>"
            );
            let _ = writeln!(w, "          </ssc:Annotation>");
            let _ = writeln!(w, "        </ssd:Annotations>");
        }
        let _ = writeln!(w, "      </ssd:Component>");
    }
    if !s.components.is_empty() {
        let _ = writeln!(w, "    </ssd:Elements>");
    }
    if !s.connections.is_empty() {
        let _ = writeln!(w, "    <ssd:Connections>");
        for c in &s.connections {
            let _ = writeln!(
                w,
                "      <ssd:Connection startElement=\"{}\" startConnector=\"{}\" endElement=\"{}\" endConnector=\"{}\"/>",
                escape(&c.start_element),
                escape(&c.start_connector),
                escape(&c.end_element),
                escape(&c.end_connector)
            );
        }
        let _ = writeln!(w, "    </ssd:Connections>");
    }
    let n = s.components.len().max(1) as f64;
    let _ = writeln!(
        w,
        "    <ssd:SystemGeometry x1=\"{}\" y1=\"{}\" x2=\"{}\" y2=\"{}\"/>",
        -GAP / 2.0,
        -GAP / 2.0,
        n * (W + GAP) - GAP / 2.0,
        H + GAP / 2.0
    );
    let _ = writeln!(w, "  </ssd:System>");
    let e = &s.experiment;
    if e.start_time.is_some() || e.stop_time.is_some() || e.step_size.is_some() {
        let _ = write!(w, "  <ssd:DefaultExperiment");
        if let Some(t) = e.start_time {
            let _ = write!(w, " startTime=\"{t}\"");
        }
        if let Some(t) = e.stop_time {
            let _ = write!(w, " stopTime=\"{t}\"");
        }
        if let Some(h) = e.step_size {
            let _ = writeln!(w, ">");
            let _ = writeln!(w, "    <ssd:Annotations>");
            let _ = writeln!(w, "      <ssc:Annotation type=\"{MASTER_ANNOTATION}\">");
            let _ = writeln!(
                w,
                "        <master:FixedStepMaster xmlns:master=\"{NS_MASTER}\" stepSize=\"{h}\"/>"
            );
            let _ = writeln!(w, "      </ssc:Annotation>");
            let _ = writeln!(w, "    </ssd:Annotations>");
            let _ = writeln!(w, "  </ssd:DefaultExperiment>");
        } else {
            let _ = writeln!(w, "/>");
        }
    }
    let _ = writeln!(w, "</ssd:SystemStructureDescription>");
    x
}

/// Writes an SSP 1.0 package: `SystemStructure.ssd` (from [`ssd_xml`]),
/// then each FMU as `resources/<file_name>`. Every component's `source`
/// must name one of `fmus`. The archive is deterministic (fixed order,
/// timestamps and permissions), so an unchanged input gives identical bytes.
pub fn write(structure: &SystemStructure, fmus: &[SspFmu<'_>]) -> Result<Vec<u8>, SspError> {
    for c in &structure.components {
        if !fmus
            .iter()
            .any(|f| format!("resources/{}", f.file_name) == c.source)
        {
            return Err(structure_err(format!(
                "component {}: no FMU given for source \"{}\"",
                c.name, c.source
            )));
        }
    }
    let mut zip = ZipWriter::new(Cursor::new(Vec::new()));
    let file = SimpleFileOptions::default()
        .compression_method(CompressionMethod::Deflated)
        .last_modified_time(DateTime::default())
        .unix_permissions(0o644);
    // FMUs are zips already: store them.
    let stored = file.compression_method(CompressionMethod::Stored);
    let dir = stored.unix_permissions(0o755);
    zip.start_file(SSD_FILE, file).map_err(archive_err)?;
    zip.write_all(ssd_xml(structure).as_bytes())
        .map_err(archive_err)?;
    zip.add_directory("resources/", dir).map_err(archive_err)?;
    let mut written = std::collections::BTreeSet::new();
    for f in fmus {
        if !written.insert(f.file_name) {
            continue; // two components of one FMU: one file
        }
        zip.start_file(format!("resources/{}", f.file_name), stored)
            .map_err(archive_err)?;
        zip.write_all(f.bytes).map_err(archive_err)?;
    }
    Ok(zip.finish().map_err(archive_err)?.into_inner())
}
