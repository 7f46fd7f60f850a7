//! SSP 1.0 packages (System Structure and Parameterization, Modelica
//! Association): a zip holding `SystemStructure.ssd` and the FMUs under
//! `resources/`.
//!
//! This module holds what the reader and the writer share: the namespaces
//! and file names, the types of a system structure ([`SystemStructure`],
//! [`Component`], [`Connection`], ...) and [`SspError`]. It reads and writes
//! no XML itself, and none of its types knows how it is drawn:
//!
//! - [`read`](mod@read): [`Ssp::read`] and [`parse_ssd`]. The reader takes
//!   the subset a flat co-simulation needs: one `<System>` of
//!   `<Component>`s (FMUs, `source="resources/X.fmu"`), their
//!   `<Connectors>`, the `<Connections>` between component connectors, the
//!   `<DefaultExperiment>`, and parameter values bound to a component inline
//!   or through an `.ssv` file of the package, and this master's own
//!   annotations (type [`MASTER_ANNOTATION`]): the step size on the default
//!   experiment, `<master:AssumeNoFeedthrough/>` on a component. Anything
//!   else that changes the meaning of the system (nested systems,
//!   connections to system connectors, parameter mappings, signal
//!   dictionaries) is refused with an error rather than ignored.
//! - [`write`](mod@write): [`SystemStructure::from_fmus`], [`ssd_xml`] and
//!   [`write()`]. The writer produces a package that validates against the
//!   SSP 1.0 schema and that fmpy's `simulate_ssp` runs: geometry on every
//!   element, only connected inputs declared as connectors (fmpy wires an
//!   input connector without a connection to an unrelated source), every
//!   output declared (fmpy records connectors only), and the step size in an
//!   annotation of the default experiment (SSP 1.0 has no attribute for it).
//! - [`geometry`]: where the writer draws the components and their
//!   connectors (numbers only, no XML).
//!
//! The FMUs' own modelDescription.xml is read by [`super::model`]
//! ([`read_model_description`] is re-exported here for the callers that
//! read an FMU of a package).

use std::collections::BTreeMap;
use std::fmt;

use super::model::VarType;

pub mod geometry;
pub mod read;
pub mod write;

pub use super::model::read_model_description;
pub use read::parse_ssd;
pub use write::{ssd_xml, write};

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

    /// The kind named by the attribute value `s`.
    pub(super) fn parse(s: &str) -> Option<Self> {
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
#[derive(Debug, thiserror::Error)]
pub enum SspError {
    /// The archive itself (zip, I/O): what went wrong.
    #[error("SSP archive: {0}")]
    Archive(String),
    /// SystemStructure.ssd is malformed or uses what the master does not
    /// support: what and where.
    #[error("{SSD_FILE}: {0}")]
    Structure(String),
}

pub(super) fn structure_err(msg: impl Into<String>) -> SspError {
    SspError::Structure(msg.into())
}

pub(super) fn archive_err(e: impl fmt::Display) -> SspError {
    SspError::Archive(e.to_string())
}
