//! Writing an SSP package: the structure of a system of FMUs
//! ([`SystemStructure::from_fmus`]), its `SystemStructure.ssd`
//! ([`ssd_xml`]) and the deterministic archive ([`write()`]). The layout of
//! the drawing comes from [`super::geometry`]; nothing here reads a package.

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::io::{Cursor, Write as _};

use fmi2_export::xml::escape;
use zip::write::SimpleFileOptions;
use zip::{CompressionMethod, DateTime, ZipWriter};

use super::geometry;
use super::{
    archive_err, structure_err, Component, Connection, Connector, ConnectorKind, Experiment,
    SspError, SspFmu, SystemStructure, MASTER_ANNOTATION, NS_MASTER, NS_SSC, NS_SSD, NS_SSV,
    SSD_FILE,
};
use crate::master::model::{read_model_description, Causality};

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
                .port(component, var, want)
                .map_err(|e| structure_err(e.to_string()))?;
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

/// SystemStructure.ssd for `s`: components in a row (ElementGeometry),
/// inputs on their left and outputs on their right edge
/// (ConnectorGeometry), a SystemGeometry enclosing them, and the default
/// experiment with the step size annotation. Parameter values are written
/// as inline bindings (which fmpy ignores; see the module documentation).
pub fn ssd_xml(s: &SystemStructure) -> String {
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
            for (k, (gx, gy)) in c.connectors.iter().zip(geometry::connectors(&c.connectors)) {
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
        let g = geometry::element(i);
        let _ = writeln!(
            w,
            "        <ssd:ElementGeometry x1=\"{}\" y1=\"{}\" x2=\"{}\" y2=\"{}\"/>",
            g.x1, g.y1, g.x2, g.y2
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
            master_annotation(w, "        ", "AssumeNoFeedthrough", "");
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
    let g = geometry::system(s.components.len());
    let _ = writeln!(
        w,
        "    <ssd:SystemGeometry x1=\"{}\" y1=\"{}\" x2=\"{}\" y2=\"{}\"/>",
        g.x1, g.y1, g.x2, g.y2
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
            master_annotation(w, "    ", "FixedStepMaster", &format!(" stepSize=\"{h}\""));
            let _ = writeln!(w, "  </ssd:DefaultExperiment>");
        } else {
            let _ = writeln!(w, "/>");
        }
    }
    let _ = writeln!(w, "</ssd:SystemStructureDescription>");
    x
}

/// `<ssd:Annotations>` at `indent` holding this master's annotation with
/// the one element `<master:NAME ATTRIBUTES/>` (`attributes` starts with a
/// space when not empty).
fn master_annotation(w: &mut String, indent: &str, name: &str, attributes: &str) {
    let _ = writeln!(w, "{indent}<ssd:Annotations>");
    let _ = writeln!(w, "{indent}  <ssc:Annotation type=\"{MASTER_ANNOTATION}\">");
    let _ = writeln!(
        w,
        "{indent}    <master:{name} xmlns:master=\"{NS_MASTER}\"{attributes}/>"
    );
    let _ = writeln!(w, "{indent}  </ssc:Annotation>");
    let _ = writeln!(w, "{indent}</ssd:Annotations>");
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
