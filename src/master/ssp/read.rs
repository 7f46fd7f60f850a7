//! Reading an SSP package: the archive ([`Ssp::read`],
//! [`Ssp::from_bytes`]) and its `SystemStructure.ssd` ([`parse_ssd`]), with
//! the `.ssv` parameter files it names. What is not supported is refused
//! here (module doc of [`super`]); nothing here writes a package or checks
//! the FMUs' variables (that is [`super::write`](mod@super::write) and
//! [`crate::master::graph`]).

use std::collections::BTreeMap;
use std::io::{Cursor, Read, Seek};
use std::path::Path;

use zip::ZipArchive;

use super::{
    archive_err, structure_err, Component, Connection, Connector, ConnectorKind, Experiment,
    ParameterValue, Ssp, SspError, SystemStructure, MASTER_ANNOTATION, NS_MASTER, NS_SSC, NS_SSD,
    NS_SSV, SSD_FILE,
};
use crate::master::model::VarType;

impl Ssp {
    /// Reads the package at `path`.
    /// The archive is read from the file as its entries are (no copy of
    /// the whole file in memory beside the entries).
    pub fn read(path: &Path) -> Result<Self, SspError> {
        let file = std::fs::File::open(path)
            .map_err(|e| SspError::Archive(format!("{}: {e}", path.display())))?;
        Self::from_reader(std::io::BufReader::new(file))
    }

    /// Reads a package from memory.
    pub fn from_bytes(bytes: &[u8]) -> Result<Self, SspError> {
        Self::from_reader(Cursor::new(bytes))
    }

    /// Reads a package from `reader`.
    fn from_reader(reader: impl Read + Seek) -> Result<Self, SspError> {
        let mut zip = ZipArchive::new(reader).map_err(archive_err)?;
        let mut files = BTreeMap::new();
        let mut ssd = None;
        for i in 0..zip.len() {
            let mut f = zip.by_index(i).map_err(archive_err)?;
            if f.is_dir() {
                continue;
            }
            let name = f.name().map_err(archive_err)?.to_string();
            // Sized up front (the central directory's size, capped against
            // a forged one): no regrowing copies of an FMU's bytes.
            let mut data = Vec::with_capacity((f.size() as usize).min(1 << 28));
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
    crate::master::model::attr_f64(node, name).map_err(|e| structure_err(e.to_string()))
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
