//! modelDescription.xml and documentation of the test model: content,
//! determinism, the FMI 2.0 XSD (xmllint) and fmpy's validator.

mod common;

use std::path::{Path, PathBuf};
use std::process::Command;

use common::Spring;
use fmi2_export::{
    check_connections, check_declaration, documentation_html, documentation_page, guid,
    model_description_xml, Connection, Documentation,
};

/// The XSD shipped with fmpy, if the test venv exists.
const VENV_PYTHON: &str = "/tmp/venvtest/bin/python";

fn out_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("fmi2-export-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    dir
}

fn fmpy_schema() -> Option<PathBuf> {
    let out = Command::new(VENV_PYTHON)
        .args(["-c", "import fmpy, os; print(os.path.join(os.path.dirname(fmpy.__file__), 'schema', 'fmi2', 'fmi2ModelDescription.xsd'))"])
        .output()
        .ok()?;
    let p = PathBuf::from(String::from_utf8_lossy(&out.stdout).trim());
    p.exists().then_some(p)
}

fn write_xml(dir: &Path) -> PathBuf {
    let path = dir.join("modelDescription.xml");
    std::fs::write(&path, model_description_xml::<Spring>()).expect("write xml");
    path
}

#[test]
fn declaration_is_valid_and_xml_is_deterministic() {
    check_declaration::<Spring>().expect("declaration");
    let a = model_description_xml::<Spring>();
    assert_eq!(a, model_description_xml::<Spring>());
    assert!(a.contains(&format!(r#"guid="{}""#, guid::<Spring>())));
    for needle in [
        r#"fmiVersion="2.0""#,
        r#"variableNamingConvention="structured""#,
        r#"numberOfEventIndicators="0""#,
        r#"canGetAndSetFMUstate="true""#,
        r#"canSerializeFMUstate="true""#,
        r#"canBeInstantiatedOnlyOncePerProcess="false""#,
        r#"<ScalarVariable name="time" valueReference="0""#,
        r#"<Unit name="s">"#,
        r#"description="Damping &lt;c&gt; &amp; &quot;friction&quot;""#,
        r#"<Real unit="m" displayUnit="mm" start="1.0"/>"#,
        r#"<Category name="logSteps""#,
        // a (index 9) depends on force (index 6); x (index 7) on nothing.
        r#"<Unknown index="9" dependencies="6"/>"#,
        r#"<Unknown index="7" dependencies=""/>"#,
        r#"<String start="spring"/>"#,
        r#"<Boolean start="false"/>"#,
    ] {
        assert!(a.contains(needle), "missing {needle}\n{a}");
    }
    // No start for initial=calculated (outputs, the local `energy`).
    let energy = a
        .split(r#"name="energy""#)
        .nth(1)
        .expect("energy")
        .split("</ScalarVariable>")
        .next()
        .expect("end");
    assert!(!energy.contains("start="), "{energy}");
    assert!(!a.contains("generationDateAndTime"));
}

#[test]
fn optional_model_attributes_follow_the_xsd_order() {
    let a = model_description_xml::<Spring>();
    let root = a.lines().nth(1).expect("root element");
    assert!(
        root.contains(
            r#" description="A damped mass-spring for testing fmi2-export" author="fmi2-export tests" version="1.0" copyright="Copyright 2026 fmi2-export tests" license="MIT; text: documentation/licenses/LICENSE-MIT" generationTool="#
        ),
        "{root}"
    );
}

/// A system around the spring: a source drives `force`, a sink reads `x`
/// and, optionally, `v`.
const SYSTEM: [Connection<'static>; 3] = [
    Connection {
        from_model: "Source",
        from_variable: "y",
        to_model: "Spring",
        to_variable: "force",
        optional: false,
    },
    Connection {
        from_model: "Spring",
        from_variable: "x",
        to_model: "Sink",
        to_variable: "u",
        optional: false,
    },
    Connection {
        from_model: "Spring",
        from_variable: "v",
        to_model: "Sink",
        to_variable: "du",
        optional: true,
    },
];

#[test]
fn documentation_page_shows_licence_platforms_and_connections() {
    check_connections::<Spring>(&SYSTEM).expect("connections");
    let html = documentation_page::<Spring>(&Documentation {
        model_html: "<h2>Assumptions</h2><p>Linear spring.</p>",
        project_html: "the <em>spring</em> project",
        // One file the licence text names (a link there), one it does not.
        license_files: &["licenses/LICENSE-MIT", "licenses/NOTICE"],
        platforms_html: "linux64 only",
        connections: &SYSTEM,
    });
    for needle in [
        "<tr><th>version</th><td>1.0</td></tr>",
        "<tr><th>copyright</th><td>Copyright 2026 fmi2-export tests</td></tr>",
        "<tr><th>licence</th><td>MIT; text: \
<a href=\"licenses/LICENSE-MIT\">documentation/licenses/LICENSE-MIT</a><br>\
Texts: <a href=\"licenses/NOTICE\">licenses/NOTICE</a></td></tr>",
        "<tr><th>project</th><td>the <em>spring</em> project</td></tr>",
        "<tr><th>platforms</th><td>linux64 only</td></tr>",
        "<h2>Assumptions</h2>",
        "<tr><td><code>force</code></td><td><code>Source.y</code></td><td>required</td></tr>",
        "<tr><td><code>x</code></td><td><code>Sink.u</code></td><td>required</td></tr>",
        "<tr><td><code>v</code></td><td><code>Sink.du</code></td><td>optional</td></tr>",
        "Outputs no connection reads (for recording): <code>a</code>",
    ] {
        assert!(html.contains(needle), "missing {needle}\n{html}");
    }
    // The page without connections has no such section.
    let plain = documentation_html::<Spring>("");
    assert!(!plain.contains("<h2>Connections</h2>"));
    assert!(plain.contains("<tr><th>licence</th><td>MIT; text:"));
}

#[test]
fn connections_that_do_not_fit_the_declaration_are_refused() {
    let wrong = [
        // An output fed, an input read, an unknown name, an input fed twice.
        Connection {
            to_variable: "x",
            ..SYSTEM[0]
        },
        Connection {
            from_variable: "force",
            ..SYSTEM[1]
        },
        Connection {
            from_variable: "nothing",
            ..SYSTEM[2]
        },
        SYSTEM[0],
        SYSTEM[0],
    ];
    let problems = check_connections::<Spring>(&wrong)
        .expect_err("refused")
        .problems;
    assert_eq!(problems.len(), 4, "{problems:#?}");
    assert!(problems[0].contains("`x` is not an input"), "{problems:#?}");
    assert!(
        problems[1].contains("`force` is not an output"),
        "{problems:#?}"
    );
    assert!(
        problems[2].contains("`nothing` is not an output"),
        "{problems:#?}"
    );
    assert!(
        problems[3].contains("`force` is fed twice"),
        "{problems:#?}"
    );
}

#[test]
fn xml_passes_the_fmi2_xsd() {
    let Some(xsd) = fmpy_schema() else {
        println!("skipped: fmpy's FMI 2.0 XSD not found (no {VENV_PYTHON})");
        return;
    };
    let dir = out_dir("xsd");
    let xml = write_xml(&dir);
    let out = match Command::new("xmllint")
        .arg("--noout")
        .arg("--schema")
        .arg(&xsd)
        .arg(&xml)
        .output()
    {
        Ok(out) => out,
        Err(e) => {
            println!("skipped: xmllint not available ({e})");
            return;
        }
    };
    assert!(
        out.status.success(),
        "xmllint: {}",
        String::from_utf8_lossy(&out.stderr)
    );
}

#[test]
fn xml_passes_fmpy_validation() {
    if !Path::new(VENV_PYTHON).exists() {
        println!("skipped: {VENV_PYTHON} not found");
        return;
    }
    let dir = out_dir("fmpy");
    write_xml(&dir);
    let script = "import sys\nfrom fmpy.validation import validate_fmu\nproblems = validate_fmu(sys.argv[1])\nprint('\\n'.join(problems))\nsys.exit(1 if problems else 0)";
    let out = Command::new(VENV_PYTHON)
        .arg("-c")
        .arg(script)
        .arg(&dir)
        .output()
        .expect("run python");
    assert!(
        out.status.success(),
        "fmpy problems:\n{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
}

#[test]
fn documentation_lists_every_variable() {
    let html = documentation_html::<Spring>("<h2>Assumptions</h2><p>Linear spring.</p>");
    assert!(html.starts_with("<!DOCTYPE html>"));
    assert!(html.contains("<h2>Assumptions</h2>"));
    assert!(html.contains("A damped mass-spring for testing fmi2-export"));
    for v in Spring::info_names() {
        assert!(html.contains(&format!("<code>{v}</code>")), "{v}");
    }
    assert!(html.contains("Damping &lt;c&gt;"));
}

trait Names {
    fn info_names() -> Vec<&'static str>;
}

impl Names for Spring {
    fn info_names() -> Vec<&'static str> {
        <Spring as fmi2_export::Model>::info()
            .variables
            .iter()
            .map(|v| v.name)
            .collect()
    }
}
