//! `documentation/index.html`: the model's variables with unit, causality,
//! variability, start and description, derived from the modelDescription.

use model_description::{ModelDescription, ScalarVariable, VariableKind};

fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// The start value as text (empty when there is none).
pub fn start_text(v: &ScalarVariable) -> String {
    match &v.kind {
        VariableKind::Real(r) => r.start.map(|x| format!("{x:?}")).unwrap_or_default(),
        VariableKind::Integer(i) => i.start.map(|x| x.to_string()).unwrap_or_default(),
        VariableKind::Boolean(b) => b.start.map(|x| x.to_string()).unwrap_or_default(),
        VariableKind::String(s) => s
            .start
            .clone()
            .map(|s| format!("\"{s}\""))
            .unwrap_or_default(),
        VariableKind::Enumeration(e) => e.start.map(|x| x.to_string()).unwrap_or_default(),
    }
}

/// The unit and display unit of a Real variable, as `unit [display]`.
pub fn unit_text(v: &ScalarVariable) -> String {
    match &v.kind {
        VariableKind::Real(r) => match (&r.unit, &r.display_unit) {
            (Some(u), Some(d)) => format!("{u} [{d}]"),
            (Some(u), None) => u.clone(),
            _ => String::new(),
        },
        VariableKind::Enumeration(e) => e.declared_type.clone(),
        _ => String::new(),
    }
}

/// Renders the page.
pub fn index_html(md: &ModelDescription) -> String {
    let mut h = String::new();
    let id = md
        .co_simulation
        .as_ref()
        .map(|c| c.model_identifier.as_str())
        .unwrap_or("");
    h.push_str("<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n");
    h.push_str(&format!(
        "<title>{} (FMI 2.0 Co-Simulation)</title>\n",
        esc(&md.model_name)
    ));
    h.push_str(
        "<style>body{font-family:sans-serif;margin:2em}table{border-collapse:collapse}\
         td,th{border:1px solid #ccc;padding:3px 6px;text-align:left;vertical-align:top}th{background:#eee}</style>\n",
    );
    h.push_str("</head>\n<body>\n");
    h.push_str(&format!("<h1>{}</h1>\n", esc(&md.model_name)));
    if let Some(d) = &md.description {
        h.push_str(&format!("<p>{}</p>\n", esc(d)));
    }
    h.push_str("<table>\n");
    for (k, v) in [
        ("modelIdentifier", id.to_string()),
        ("GUID", md.guid.clone()),
        ("version", md.version.clone().unwrap_or_default()),
        (
            "generationTool",
            md.generation_tool.clone().unwrap_or_default(),
        ),
        ("variableNamingConvention", "structured".to_string()),
    ] {
        h.push_str(&format!("<tr><th>{k}</th><td>{}</td></tr>\n", esc(&v)));
    }
    if let Some(de) = &md.default_experiment {
        let f = |x: Option<f64>| x.map(|x| format!("{x:?}")).unwrap_or_else(|| "-".into());
        h.push_str(&format!(
            "<tr><th>DefaultExperiment</th><td>start {} s, stop {} s, step {} s</td></tr>\n",
            f(de.start_time),
            f(de.stop_time),
            f(de.step_size)
        ));
    }
    h.push_str("</table>\n<h2>Variables</h2>\n<table>\n");
    h.push_str("<tr><th>#</th><th>name</th><th>vr</th><th>type</th><th>causality</th><th>variability</th><th>unit [display]</th><th>start</th><th>description</th></tr>\n");
    for (i, v) in md.model_variables.iter().enumerate() {
        h.push_str(&format!(
            "<tr><td>{}</td><td><code>{}</code></td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n",
            i + 1,
            esc(&v.name),
            v.value_reference,
            v.type_name(),
            v.causality,
            v.variability,
            esc(&unit_text(v)),
            esc(&start_text(v)),
            esc(v.description.as_deref().unwrap_or(""))
        ));
    }
    h.push_str("</table>\n</body>\n</html>\n");
    h
}
