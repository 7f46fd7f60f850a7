//! The SSP writer and reader of `uaav::master::ssp`: a package written from
//! the fixture FMUs reads back to the same structure, is deterministic,
//! declares what fmpy needs (geometry everywhere, only connected inputs,
//! every output) and, where xmllint and fmpy's copy of the SSP 1.0 schema
//! are available, validates against the schema.

mod master_common;

use std::process::Command;

use master_common::{chain_package, fixtures, package, scratch, write_file, Kind};
use uaav::master::model::VarType;
use uaav::master::ssp::{Connection, ConnectorKind, Experiment, ParameterValue, Ssp, SSD_FILE};

#[test]
fn round_trip_keeps_the_structure() {
    let (written, bytes) = package(
        "Chain",
        &[
            ("lag2", Kind::Lag),
            ("lag1", Kind::Lag),
            ("src", Kind::Sine),
        ],
        &[
            Connection::new("lag1", "y", "lag2", "u"),
            Connection::new("src", "y", "lag1", "u"),
        ],
        Experiment {
            start_time: Some(0.0),
            stop_time: Some(1.0),
            step_size: Some(1e-3),
        },
    );
    let read = Ssp::from_bytes(&bytes).expect("read back");
    assert_eq!(read.structure, written);
    // Both Lag components share one resource.
    let names: Vec<_> = read.files.keys().cloned().collect();
    assert_eq!(names, ["resources/Lag.fmu", "resources/Sine.fmu"]);
    assert_eq!(read.files["resources/Lag.fmu"], fixtures().lag);
    // Connectors: every output, and only the connected inputs.
    let src = &read.structure.components[2];
    assert_eq!(src.source, "resources/Sine.fmu");
    let kinds: Vec<_> = src
        .connectors
        .iter()
        .map(|c| (c.name.as_str(), c.kind, c.var_type))
        .collect();
    assert_eq!(
        kinds,
        [
            ("y", ConnectorKind::Output, Some(VarType::Real)),
            ("steps", ConnectorKind::Output, Some(VarType::Integer)),
            ("positive", ConnectorKind::Output, Some(VarType::Boolean)),
        ]
    );
    let lag1: Vec<_> = read.structure.components[1]
        .connectors
        .iter()
        .map(|c| c.name.as_str())
        .collect();
    assert_eq!(lag1, ["u", "x", "y", "steps"]);
    // Deterministic bytes.
    assert_eq!(chain_package(), chain_package());
}

#[test]
fn parameter_bindings_round_trip() {
    let (mut s, _) = package(
        "One",
        &[("lag", Kind::Lag)],
        &[],
        Experiment {
            start_time: None,
            stop_time: Some(0.5),
            step_size: None,
        },
    );
    s.parameter_values.push(ParameterValue {
        component: "lag".into(),
        variable: "T".into(),
        value: "0.05".into(),
    });
    let f = fixtures();
    let fmus = [uaav::master::ssp::SspFmu {
        component: "lag",
        file_name: "Lag.fmu",
        bytes: &f.lag,
    }];
    let bytes = uaav::master::ssp::write(&s, &fmus).unwrap();
    let read = Ssp::from_bytes(&bytes).unwrap();
    assert_eq!(read.structure, s);
    assert_eq!(read.structure.experiment.step_size, None);
}

#[test]
fn unsupported_content_is_refused() {
    let bytes = chain_package();
    let read = Ssp::from_bytes(&bytes).unwrap();
    let ssd = uaav::master::ssp::ssd_xml(&read.structure);
    let nested = ssd.replacen(
        "<ssd:Elements>",
        "<ssd:Elements>\n      <ssd:System name=\"inner\"/>",
        1,
    );
    let e = uaav::master::ssp::parse_ssd(&nested, &read.files).unwrap_err();
    assert!(e.to_string().contains("only a flat system"), "{e}");
    let e = Ssp::from_bytes(b"not a zip").unwrap_err();
    assert!(e.to_string().contains("SSP archive"), "{e}");
}

/// Validates SystemStructure.ssd against the SSP 1.0 schema that fmpy
/// ships (the schema fmpy's `read_ssd` applies), with xmllint. Skipped
/// (with a note) where either is missing.
#[test]
fn ssd_validates_against_the_ssp_schema() {
    let root = env!("CARGO_MANIFEST_DIR");
    let schema = std::fs::read_dir(format!("{root}/.venv/lib"))
        .ok()
        .and_then(|mut d| d.next())
        .and_then(|e| e.ok())
        .map(|e| {
            e.path()
                .join("site-packages/fmpy/ssp/schema/SystemStructureDescription.xsd")
        })
        .filter(|p| p.exists());
    let xmllint = Command::new("xmllint").arg("--version").output().is_ok();
    let (Some(schema), true) = (schema, xmllint) else {
        eprintln!("skipped: needs xmllint and fmpy's SSP schema in .venv");
        return;
    };
    let read = Ssp::from_bytes(&chain_package()).unwrap();
    let mut s = read.structure.clone();
    s.parameter_values.push(ParameterValue {
        component: "lag1".into(),
        variable: "T".into(),
        value: "0.1".into(),
    });
    let dir = scratch("ssd-schema");
    let ssd = write_file(&dir, SSD_FILE, uaav::master::ssp::ssd_xml(&s).as_bytes());
    let out = Command::new("xmllint")
        .arg("--noout")
        .arg("--schema")
        .arg(&schema)
        .arg(&ssd)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}
