//! documentation/index.html: what the model is, its version, licence and
//! platforms, how the system it is made for wires it, and every variable.

use std::fmt::Write;

use crate::model::{Causality, Model, Value};
use crate::xml::{escape, real, GENERATION_TOOL};

/// One connection of the system a model is made for: the output
/// `from_variable` of the model `from_model` feeds the input `to_variable`
/// of `to_model` (models named by their modelIdentifier).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Connection<'a> {
    /// modelIdentifier of the model whose output feeds the connection.
    pub from_model: &'a str,
    /// Name of that output.
    pub from_variable: &'a str,
    /// modelIdentifier of the model whose input is fed.
    pub to_model: &'a str,
    /// Name of that input.
    pub to_variable: &'a str,
    /// Whether the system works without this connection (the documentation
    /// marks it optional).
    pub optional: bool,
}

impl<'a> From<(&'a str, &'a str, &'a str, &'a str, bool)> for Connection<'a> {
    /// `(from_model, from_variable, to_model, to_variable, optional)`.
    fn from(
        (from_model, from_variable, to_model, to_variable, optional): (
            &'a str,
            &'a str,
            &'a str,
            &'a str,
            bool,
        ),
    ) -> Self {
        Self {
            from_model,
            from_variable,
            to_model,
            to_variable,
            optional,
        }
    }
}

/// What documentation/index.html says beyond the declaration. Every part
/// is optional: the default adds nothing.
#[derive(Debug, Clone, Copy, Default)]
pub struct Documentation<'a> {
    /// Model-specific HTML (equations, assumptions), inserted as is after
    /// the model's identity.
    pub model_html: &'a str,
    /// Where the model is developed, HTML inserted as is: a link, or the
    /// project's name where it has no public address.
    pub project_html: &'a str,
    /// The licence texts shipped in the FMU, as paths relative to
    /// `documentation/` (e.g. `licenses/LICENSE-MIT`), linked next to
    /// [`ModelInfo::license`](crate::ModelInfo::license). The packaging must
    /// put them there.
    pub license_files: &'a [&'a str],
    /// The platforms the FMU has binaries for and what they need, HTML
    /// inserted as is.
    pub platforms_html: &'a str,
    /// The connections of the system the model is made for: those with this
    /// model at one end are listed, per input and per output (check them
    /// with [`check_connections`] first).
    pub connections: &'a [Connection<'a>],
}

/// A self-contained `documentation/index.html` for `M`: the model's name and
/// description, its version, author, copyright and licence, `model_html`
/// (model-specific HTML such as equations and assumptions, inserted as is),
/// and a table of all variables with name, causality, variability, type,
/// unit, start, min, max and description. [`documentation_page`] adds the
/// rest of [`Documentation`].
pub fn documentation_html<M: Model>(model_html: &str) -> String {
    documentation_page::<M>(&Documentation {
        model_html,
        ..Documentation::default()
    })
}

/// What is wrong with the connections given for a model
/// ([`check_connections`]): every problem found, each naming the connection
/// and the variable.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("the connections do not fit the model: {}", .problems.join("; "))]
pub struct ConnectionError {
    /// The problems, in connection order.
    pub problems: Vec<String>,
}

/// Checks `connections` against the declaration of `M`: every connection
/// that ends at `M` names one of its inputs, every one that starts at `M`
/// one of its outputs, and no input is fed twice. Returns every problem
/// found.
pub fn check_connections<M: Model>(connections: &[Connection<'_>]) -> Result<(), ConnectionError> {
    let info = M::info();
    let id = info.model_identifier;
    let causality = |name: &str| {
        info.variables
            .iter()
            .find(|v| v.name == name)
            .map(|v| v.causality)
    };
    let mut problems = Vec::new();
    for (i, c) in connections.iter().enumerate() {
        let text = format!(
            "{}.{} -> {}.{}",
            c.from_model, c.from_variable, c.to_model, c.to_variable
        );
        if c.from_model == id && causality(c.from_variable) != Some(Causality::Output) {
            problems.push(format!("{text}: `{}` is not an output", c.from_variable));
        }
        if c.to_model == id {
            if causality(c.to_variable) != Some(Causality::Input) {
                problems.push(format!("{text}: `{}` is not an input", c.to_variable));
            }
            if connections[..i]
                .iter()
                .any(|d| d.to_model == id && d.to_variable == c.to_variable)
            {
                problems.push(format!("{text}: `{}` is fed twice", c.to_variable));
            }
        }
    }
    if problems.is_empty() {
        Ok(())
    } else {
        Err(ConnectionError { problems })
    }
}

/// [`documentation_html`] with everything of [`Documentation`]: after the
/// model's identity a table of version, author, copyright, licence (with
/// links to the shipped texts), project and platforms (rows that are empty
/// are left out), then `model_html`, the connections of `M` (every input
/// with the output that feeds it, every connected output with the inputs it
/// feeds, the outputs left unconnected), and the variables.
pub fn documentation_page<M: Model>(doc: &Documentation<'_>) -> String {
    let info = M::info();
    let mut h = String::new();
    let w = &mut h;
    let title = escape(info.model_name);
    let _ = writeln!(
        w,
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">"
    );
    let _ = writeln!(w, "<title>{title}</title>");
    let _ = writeln!(
        w,
        "<style>body{{font-family:sans-serif;max-width:70em;margin:auto;padding:1em}}\
table{{border-collapse:collapse}}td,th{{border:1px solid #aaa;padding:.2em .5em;text-align:left}}\
th{{background:#eee}}code{{font-size:95%}}</style>\n</head>\n<body>"
    );
    let _ = writeln!(w, "<h1>{title}</h1>");
    let _ = writeln!(w, "<p>{}</p>", escape(info.description));
    let _ = writeln!(
        w,
        "<p>FMI 2.0 Co-Simulation, model identifier <code>{}</code>. \
Default experiment: {} s to {} s, step {} s.</p>",
        escape(info.model_identifier),
        info.default_experiment.start_time,
        info.default_experiment.stop_time,
        info.default_experiment.step_size
    );
    write_about::<M>(w, doc);
    if !doc.model_html.is_empty() {
        let _ = writeln!(w, "{}", doc.model_html);
    }
    write_connections::<M>(w, doc.connections);
    write_variables::<M>(w);
    let _ = writeln!(
        w,
        "<p><small>Generated by {}.</small></p>\n</body>\n</html>",
        escape(GENERATION_TOOL)
    );
    h
}

/// The "Version, licence and platforms" table (nothing if every row is
/// empty).
fn write_about<M: Model>(w: &mut String, doc: &Documentation<'_>) {
    let info = M::info();
    let (mut license_html, unnamed) = link_files(info.license, doc.license_files);
    if !unnamed.is_empty() {
        let links: Vec<String> = unnamed
            .iter()
            .map(|f| format!("<a href=\"{0}\">{0}</a>", escape(f)))
            .collect();
        if !license_html.is_empty() {
            license_html.push_str("<br>");
        }
        let _ = write!(license_html, "Texts: {}", links.join(", "));
    }
    let rows = [
        ("version", escape(info.version)),
        ("author", escape(info.author)),
        ("copyright", escape(info.copyright)),
        ("licence", license_html),
        ("project", doc.project_html.to_string()),
        ("platforms", doc.platforms_html.to_string()),
    ];
    if rows.iter().all(|(_, v)| v.is_empty()) {
        return;
    }
    let _ = writeln!(
        w,
        "<h2>Version, licence and platforms</h2>\n<table id=\"about\">"
    );
    for (name, value) in rows.iter().filter(|(_, v)| !v.is_empty()) {
        let _ = writeln!(w, "<tr><th>{name}</th><td>{value}</td></tr>");
    }
    let _ = writeln!(w, "</table>");
}

/// `text` as HTML with every `documentation/<file>` of `files` in it made a
/// link to `<file>` (the longest file that matches up to a character that
/// cannot continue a file name), and the files it does not name.
fn link_files<'f>(text: &str, files: &[&'f str]) -> (String, Vec<&'f str>) {
    let mut html = String::new();
    let mut named = vec![false; files.len()];
    let mut plain = 0;
    let mut i = 0;
    while i < text.len() {
        let rest = &text[i..];
        let hit = files
            .iter()
            .enumerate()
            .filter_map(|(k, f)| {
                let after = rest.strip_prefix("documentation/")?.strip_prefix(f)?;
                let ends = after
                    .chars()
                    .next()
                    .is_none_or(|c| !(c.is_alphanumeric() || c == '-' || c == '_'));
                ends.then_some((k, "documentation/".len() + f.len()))
            })
            .max_by_key(|&(_, len)| len);
        match hit {
            Some((k, len)) => {
                let shown = &text[i..i + len];
                let _ = write!(
                    html,
                    "{}<a href=\"{}\">{}</a>",
                    escape(&text[plain..i]),
                    escape(files[k]),
                    escape(shown)
                );
                named[k] = true;
                i += len;
                plain = i;
            }
            None => i += rest.chars().next().map_or(1, char::len_utf8),
        }
    }
    html.push_str(&escape(&text[plain..]));
    let unnamed = files
        .iter()
        .zip(named)
        .filter(|(_, n)| !n)
        .map(|(f, _)| *f)
        .collect();
    (html, unnamed)
}

/// The "Connections" section: a table of every input of `M` with the
/// output that feeds it (or none), one of every connected output with the
/// inputs it feeds, and the outputs no connection reads (nothing if no
/// connection has `M` at either end).
/// One row of a wiring table: `name`, the far ends of `feeds` (`far` picks
/// model and variable of a connection) and whether each is optional; "none"
/// and "not connected" when nothing is wired to it.
fn wiring_row<'c>(
    w: &mut String,
    name: &str,
    feeds: &[&Connection<'c>],
    far: impl Fn(&Connection<'c>) -> (&'c str, &'c str),
) {
    let ends: Vec<String> = feeds
        .iter()
        .map(|c| {
            let (model, variable) = far(c);
            format!("<code>{}.{}</code>", escape(model), escape(variable))
        })
        .collect();
    let kinds: Vec<&str> = feeds
        .iter()
        .map(|c| if c.optional { "optional" } else { "required" })
        .collect();
    let _ = writeln!(
        w,
        "<tr><td><code>{}</code></td><td>{}</td><td>{}</td></tr>",
        escape(name),
        if ends.is_empty() {
            "none".to_string()
        } else {
            ends.join(", ")
        },
        if kinds.is_empty() {
            "not connected".to_string()
        } else {
            kinds.join(", ")
        }
    );
}

fn write_connections<M: Model>(w: &mut String, connections: &[Connection<'_>]) {
    let info = M::info();
    let id = info.model_identifier;
    if !connections
        .iter()
        .any(|c| c.from_model == id || c.to_model == id)
    {
        return;
    }
    let _ = writeln!(
        w,
        "<h2>Connections</h2>\n<p>The connections of the system <code>{}</code> is made for: \
the output that feeds each input, the inputs each output feeds. An optional connection may be \
left out; an input that is not connected keeps the value last set (its start value).</p>",
        escape(id)
    );
    let _ = writeln!(
        w,
        "<table id=\"connected-inputs\">\n<tr><th>input</th><th>fed by the output</th><th>connection</th></tr>"
    );
    for v in info
        .variables
        .iter()
        .filter(|v| v.causality == Causality::Input)
    {
        let feeds: Vec<&Connection<'_>> = connections
            .iter()
            .filter(|c| c.to_model == id && c.to_variable == v.name)
            .collect();
        wiring_row(w, v.name, &feeds, |c| (c.from_model, c.from_variable));
    }
    let _ = writeln!(w, "</table>");

    let outputs = info
        .variables
        .iter()
        .filter(|v| v.causality == Causality::Output);
    let (connected, unconnected): (Vec<_>, Vec<_>) = outputs.partition(|v| {
        connections
            .iter()
            .any(|c| c.from_model == id && c.from_variable == v.name)
    });
    if !connected.is_empty() {
        let _ = writeln!(
            w,
            "<table id=\"connected-outputs\">\n<tr><th>output</th><th>feeds the input</th><th>connection</th></tr>"
        );
        for v in connected {
            let feeds: Vec<&Connection<'_>> = connections
                .iter()
                .filter(|c| c.from_model == id && c.from_variable == v.name)
                .collect();
            wiring_row(w, v.name, &feeds, |c| (c.to_model, c.to_variable));
        }
        let _ = writeln!(w, "</table>");
    }
    if !unconnected.is_empty() {
        let names: Vec<String> = unconnected
            .iter()
            .map(|v| format!("<code>{}</code>", escape(v.name)))
            .collect();
        let _ = writeln!(
            w,
            "<p>Outputs no connection reads (for recording): {}.</p>",
            names.join(", ")
        );
    }
}

/// The "Variables" table: `time` and every declared variable.
fn write_variables<M: Model>(w: &mut String) {
    let info = M::info();
    let model = M::default();
    let _ = writeln!(w, "<h2>Variables</h2>\n<table>");
    let _ = writeln!(
        w,
        "<tr><th>name</th><th>causality</th><th>variability</th><th>type</th><th>unit</th>\
<th>start</th><th>min</th><th>max</th><th>description</th></tr>"
    );
    let _ = writeln!(
        w,
        "<tr><td><code>time</code></td><td>independent</td><td>continuous</td><td>Real</td>\
<td>s</td><td></td><td></td><td></td><td>Simulation time</td></tr>"
    );
    for v in info.variables {
        let (unit, min, max, start) = match &v.value {
            Value::Real {
                unit,
                min,
                max,
                get,
                ..
            } => (
                unit.unwrap_or("").to_string(),
                min.map(real).unwrap_or_default(),
                max.map(real).unwrap_or_default(),
                real(get.read(&model)),
            ),
            Value::Integer { min, max, get, .. } => (
                String::new(),
                min.map(|m| m.to_string()).unwrap_or_default(),
                max.map(|m| m.to_string()).unwrap_or_default(),
                get(&model).to_string(),
            ),
            Value::Boolean { get, .. } => (
                String::new(),
                String::new(),
                String::new(),
                get(&model).to_string(),
            ),
            Value::String { get, .. } => (
                String::new(),
                String::new(),
                String::new(),
                format!("\"{}\"", get(&model)),
            ),
        };
        let start = if v.has_start() { start } else { String::new() };
        let _ = writeln!(
            w,
            "<tr><td><code>{}</code></td><td>{:?}</td><td>{:?}</td><td>{}</td><td>{}</td><td>{}</td>\
<td>{}</td><td>{}</td><td>{}</td></tr>",
            escape(v.name),
            v.causality,
            v.variability,
            v.value.type_name(),
            escape(&unit),
            escape(&start),
            min,
            max,
            escape(v.description)
        );
    }
    let _ = writeln!(w, "</table>");
}
