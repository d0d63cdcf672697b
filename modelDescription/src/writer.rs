//! Deterministic `modelDescription.xml` writer.
//!
//! Same input, same bytes: elements and attributes follow the order of the FMI
//! 2.0 XSD, indentation is two spaces, reals use Rust's shortest round-trip
//! representation (`INF`, `-INF`, `NaN` for non-finite values). Optional
//! attributes that are `None`, and attributes equal to their XSD default, are
//! omitted. Empty optional lists (`UnitDefinitions`, `Outputs`, ...) are omitted
//! because the XSD requires at least one entry when present.

use std::borrow::Cow;

use quick_xml::events::attributes::Attribute;
use quick_xml::events::{BytesDecl, BytesEnd, BytesStart, Event};
use quick_xml::Writer;

use crate::format_real;
use crate::types::*;

/// Serializes `md` as an FMI 2.0 `modelDescription.xml` (UTF-8, with XML
/// declaration, trailing newline).
pub fn to_xml(md: &ModelDescription) -> String {
    let mut w = Xml {
        w: Writer::new_with_indent(Vec::new(), b' ', 2),
    };
    w.event(Event::Decl(BytesDecl::new("1.0", Some("UTF-8"), None)));

    let mut root = Element::new("fmiModelDescription");
    root.attr("fmiVersion", &md.fmi_version);
    root.attr("modelName", &md.model_name);
    root.attr("guid", &md.guid);
    root.opt("description", md.description.as_deref());
    root.opt("author", md.author.as_deref());
    root.opt("version", md.version.as_deref());
    root.opt("copyright", md.copyright.as_deref());
    root.opt("license", md.license.as_deref());
    root.opt("generationTool", md.generation_tool.as_deref());
    root.opt(
        "generationDateAndTime",
        md.generation_date_and_time.as_deref(),
    );
    if md.variable_naming_convention == NamingConvention::Structured {
        root.attr("variableNamingConvention", "structured");
    }
    if let Some(n) = md.number_of_event_indicators {
        root.attr("numberOfEventIndicators", &n.to_string());
    }
    w.start(&root);

    if let Some(me) = &md.model_exchange {
        write_model_exchange(&mut w, me);
    }
    if let Some(cs) = &md.co_simulation {
        write_co_simulation(&mut w, cs);
    }
    if !md.unit_definitions.is_empty() {
        w.start(&Element::new("UnitDefinitions"));
        for unit in &md.unit_definitions {
            write_unit(&mut w, unit);
        }
        w.end("UnitDefinitions");
    }
    if !md.type_definitions.is_empty() {
        w.start(&Element::new("TypeDefinitions"));
        for t in &md.type_definitions {
            write_simple_type(&mut w, t);
        }
        w.end("TypeDefinitions");
    }
    if !md.log_categories.is_empty() {
        w.start(&Element::new("LogCategories"));
        for c in &md.log_categories {
            let mut e = Element::new("Category");
            e.attr("name", &c.name);
            e.opt("description", c.description.as_deref());
            w.empty(&e);
        }
        w.end("LogCategories");
    }
    if let Some(de) = &md.default_experiment {
        let mut e = Element::new("DefaultExperiment");
        e.opt_real("startTime", de.start_time);
        e.opt_real("stopTime", de.stop_time);
        e.opt_real("tolerance", de.tolerance);
        e.opt_real("stepSize", de.step_size);
        w.empty(&e);
    }
    if md.model_variables.is_empty() {
        w.empty(&Element::new("ModelVariables"));
    } else {
        w.start(&Element::new("ModelVariables"));
        for v in &md.model_variables {
            write_variable(&mut w, v);
        }
        w.end("ModelVariables");
    }
    write_model_structure(&mut w, &md.model_structure);
    w.end("fmiModelDescription");

    let mut bytes = w.w.into_inner();
    bytes.push(b'\n');
    // Every piece written above is a `&str`, so the buffer is valid UTF-8.
    String::from_utf8(bytes).expect("the writer only emits UTF-8")
}

fn write_model_exchange(w: &mut Xml, me: &ModelExchange) {
    let mut e = Element::new("ModelExchange");
    e.attr("modelIdentifier", &me.model_identifier);
    e.flag("needsExecutionTool", me.needs_execution_tool);
    e.flag(
        "completedIntegratorStepNotNeeded",
        me.completed_integrator_step_not_needed,
    );
    e.flag(
        "canBeInstantiatedOnlyOncePerProcess",
        me.can_be_instantiated_only_once_per_process,
    );
    e.flag(
        "canNotUseMemoryManagementFunctions",
        me.can_not_use_memory_management_functions,
    );
    e.flag("canGetAndSetFMUstate", me.can_get_and_set_fmu_state);
    e.flag("canSerializeFMUstate", me.can_serialize_fmu_state);
    e.flag(
        "providesDirectionalDerivative",
        me.provides_directional_derivative,
    );
    write_with_source_files(w, &e, &me.source_files);
}

fn write_co_simulation(w: &mut Xml, cs: &CoSimulation) {
    let mut e = Element::new("CoSimulation");
    e.attr("modelIdentifier", &cs.model_identifier);
    e.flag("needsExecutionTool", cs.needs_execution_tool);
    e.flag(
        "canHandleVariableCommunicationStepSize",
        cs.can_handle_variable_communication_step_size,
    );
    e.flag("canInterpolateInputs", cs.can_interpolate_inputs);
    if cs.max_output_derivative_order != 0 {
        e.attr(
            "maxOutputDerivativeOrder",
            &cs.max_output_derivative_order.to_string(),
        );
    }
    e.flag("canRunAsynchronuously", cs.can_run_asynchronuously);
    e.flag(
        "canBeInstantiatedOnlyOncePerProcess",
        cs.can_be_instantiated_only_once_per_process,
    );
    e.flag(
        "canNotUseMemoryManagementFunctions",
        cs.can_not_use_memory_management_functions,
    );
    e.flag("canGetAndSetFMUstate", cs.can_get_and_set_fmu_state);
    e.flag("canSerializeFMUstate", cs.can_serialize_fmu_state);
    e.flag(
        "providesDirectionalDerivative",
        cs.provides_directional_derivative,
    );
    write_with_source_files(w, &e, &cs.source_files);
}

fn write_with_source_files(w: &mut Xml, e: &Element, files: &[String]) {
    if files.is_empty() {
        w.empty(e);
        return;
    }
    w.start(e);
    w.start(&Element::new("SourceFiles"));
    for f in files {
        let mut file = Element::new("File");
        file.attr("name", f);
        w.empty(&file);
    }
    w.end("SourceFiles");
    w.end(e.name);
}

fn write_unit(w: &mut Xml, unit: &Unit) {
    let mut e = Element::new("Unit");
    e.attr("name", &unit.name);
    if unit.base_unit.is_none() && unit.display_units.is_empty() {
        w.empty(&e);
        return;
    }
    w.start(&e);
    if let Some(b) = &unit.base_unit {
        let mut be = Element::new("BaseUnit");
        for (name, exp) in [
            ("kg", b.kg),
            ("m", b.m),
            ("s", b.s),
            ("A", b.a),
            ("K", b.k),
            ("mol", b.mol),
            ("cd", b.cd),
            ("rad", b.rad),
        ] {
            if exp != 0 {
                be.attr(name, &exp.to_string());
            }
        }
        be.real_unless("factor", b.factor, 1.0);
        be.real_unless("offset", b.offset, 0.0);
        w.empty(&be);
    }
    for d in &unit.display_units {
        let mut de = Element::new("DisplayUnit");
        de.attr("name", &d.name);
        de.real_unless("factor", d.factor, 1.0);
        de.real_unless("offset", d.offset, 0.0);
        w.empty(&de);
    }
    w.end("Unit");
}

fn write_simple_type(w: &mut Xml, t: &SimpleType) {
    let mut e = Element::new("SimpleType");
    e.attr("name", &t.name);
    e.opt("description", t.description.as_deref());
    w.start(&e);
    match &t.kind {
        SimpleTypeKind::Real(r) => {
            let mut re = Element::new("Real");
            re.opt("quantity", r.quantity.as_deref());
            re.opt("unit", r.unit.as_deref());
            re.opt("displayUnit", r.display_unit.as_deref());
            re.flag("relativeQuantity", r.relative_quantity);
            re.opt_real("min", r.min);
            re.opt_real("max", r.max);
            re.opt_real("nominal", r.nominal);
            re.flag("unbounded", r.unbounded);
            w.empty(&re);
        }
        SimpleTypeKind::Integer(i) => {
            let mut ie = Element::new("Integer");
            ie.opt("quantity", i.quantity.as_deref());
            ie.opt_display("min", i.min);
            ie.opt_display("max", i.max);
            w.empty(&ie);
        }
        SimpleTypeKind::Boolean => w.empty(&Element::new("Boolean")),
        SimpleTypeKind::String => w.empty(&Element::new("String")),
        SimpleTypeKind::Enumeration(en) => {
            let mut ee = Element::new("Enumeration");
            ee.opt("quantity", en.quantity.as_deref());
            if en.items.is_empty() {
                w.empty(&ee);
            } else {
                w.start(&ee);
                for item in &en.items {
                    let mut ie = Element::new("Item");
                    ie.attr("name", &item.name);
                    ie.attr("value", &item.value.to_string());
                    ie.opt("description", item.description.as_deref());
                    w.empty(&ie);
                }
                w.end("Enumeration");
            }
        }
    }
    w.end("SimpleType");
}

fn write_variable(w: &mut Xml, v: &ScalarVariable) {
    let mut e = Element::new("ScalarVariable");
    e.attr("name", &v.name);
    e.attr("valueReference", &v.value_reference.to_string());
    e.opt("description", v.description.as_deref());
    if v.causality != Causality::Local {
        e.attr("causality", v.causality.as_str());
    }
    if v.variability != Variability::Continuous {
        e.attr("variability", v.variability.as_str());
    }
    if let Some(i) = v.initial {
        e.attr("initial", i.as_str());
    }
    e.opt_bool(
        "canHandleMultipleSetPerTimeInstant",
        v.can_handle_multiple_set_per_time_instant,
    );
    w.start(&e);

    let mut t = Element::new(v.type_name());
    match &v.kind {
        VariableKind::Real(r) => {
            t.opt("declaredType", r.declared_type.as_deref());
            t.opt("quantity", r.quantity.as_deref());
            t.opt("unit", r.unit.as_deref());
            t.opt("displayUnit", r.display_unit.as_deref());
            t.opt_bool("relativeQuantity", r.relative_quantity);
            t.opt_real("min", r.min);
            t.opt_real("max", r.max);
            t.opt_real("nominal", r.nominal);
            t.opt_bool("unbounded", r.unbounded);
            t.opt_real("start", r.start);
            t.opt_display("derivative", r.derivative);
            t.flag("reinit", r.reinit);
        }
        VariableKind::Integer(i) => {
            t.opt("declaredType", i.declared_type.as_deref());
            t.opt("quantity", i.quantity.as_deref());
            t.opt_display("min", i.min);
            t.opt_display("max", i.max);
            t.opt_display("start", i.start);
        }
        VariableKind::Boolean(b) => {
            t.opt("declaredType", b.declared_type.as_deref());
            t.opt_bool("start", b.start);
        }
        VariableKind::String(s) => {
            t.opt("declaredType", s.declared_type.as_deref());
            t.opt("start", s.start.as_deref());
        }
        VariableKind::Enumeration(en) => {
            t.attr("declaredType", &en.declared_type);
            t.opt("quantity", en.quantity.as_deref());
            t.opt_display("min", en.min);
            t.opt_display("max", en.max);
            t.opt_display("start", en.start);
        }
    }
    w.empty(&t);
    w.end("ScalarVariable");
}

fn write_model_structure(w: &mut Xml, ms: &ModelStructure) {
    let lists = [
        ("Outputs", &ms.outputs),
        ("Derivatives", &ms.derivatives),
        ("InitialUnknowns", &ms.initial_unknowns),
    ];
    if lists.iter().all(|(_, l)| l.is_empty()) {
        w.empty(&Element::new("ModelStructure"));
        return;
    }
    w.start(&Element::new("ModelStructure"));
    for (name, list) in lists {
        if list.is_empty() {
            continue;
        }
        w.start(&Element::new(name));
        for u in list.iter() {
            let mut e = Element::new("Unknown");
            e.attr("index", &u.index.to_string());
            if let Some(deps) = &u.dependencies {
                e.attr("dependencies", &join(deps.iter().map(|d| d.to_string())));
            }
            if let Some(kinds) = &u.dependencies_kind {
                e.attr(
                    "dependenciesKind",
                    &join(kinds.iter().map(|k| k.as_str().to_string())),
                );
            }
            w.empty(&e);
        }
        w.end(name);
    }
    w.end("ModelStructure");
}

fn join(items: impl Iterator<Item = String>) -> String {
    items.collect::<Vec<_>>().join(" ")
}

/// Escapes an attribute value: quick-xml's escaping of `< > & ' "`, plus
/// character references for tab, line feed and carriage return, which a
/// reader would otherwise normalize to spaces.
fn escape_attr(value: &str) -> String {
    let escaped = quick_xml::escape::escape(value);
    if !escaped.contains(['\t', '\n', '\r']) {
        return escaped.into_owned();
    }
    let mut out = String::with_capacity(escaped.len() + 8);
    for c in escaped.chars() {
        match c {
            '\t' => out.push_str("&#9;"),
            '\n' => out.push_str("&#10;"),
            '\r' => out.push_str("&#13;"),
            c => out.push(c),
        }
    }
    out
}

/// An element with its attributes in insertion (= XSD) order, values already
/// escaped.
struct Element {
    name: &'static str,
    attrs: Vec<(&'static str, String)>,
}

impl Element {
    fn new(name: &'static str) -> Self {
        Element {
            name,
            attrs: Vec::new(),
        }
    }

    fn attr(&mut self, key: &'static str, value: &str) {
        self.attrs.push((key, escape_attr(value)));
    }

    fn opt(&mut self, key: &'static str, value: Option<&str>) {
        if let Some(v) = value {
            self.attr(key, v);
        }
    }

    fn opt_display<T: ToString>(&mut self, key: &'static str, value: Option<T>) {
        if let Some(v) = value {
            self.attr(key, &v.to_string());
        }
    }

    fn opt_real(&mut self, key: &'static str, value: Option<f64>) {
        if let Some(v) = value {
            self.attr(key, &format_real(v));
        }
    }

    /// A real with an XSD default: written unless equal to it.
    fn real_unless(&mut self, key: &'static str, value: f64, default: f64) {
        if value != default {
            self.attr(key, &format_real(value));
        }
    }

    fn opt_bool(&mut self, key: &'static str, value: Option<bool>) {
        if let Some(v) = value {
            self.attr(key, if v { "true" } else { "false" });
        }
    }

    /// A boolean with XSD default `false`: written only when `true`.
    fn flag(&mut self, key: &'static str, value: bool) {
        if value {
            self.attr(key, "true");
        }
    }

    fn to_start(&self) -> BytesStart<'_> {
        let mut start = BytesStart::new(self.name);
        for (k, v) in &self.attrs {
            // Raw (already escaped) key and value.
            start.push_attribute(Attribute::from((k.as_bytes(), v.as_bytes())));
        }
        start
    }
}

struct Xml {
    w: Writer<Vec<u8>>,
}

impl Xml {
    fn event(&mut self, e: Event<'_>) {
        // Writing into a Vec<u8> cannot fail.
        self.w
            .write_event(e)
            .expect("writing to memory cannot fail");
    }

    fn start(&mut self, e: &Element) {
        self.event(Event::Start(e.to_start()));
    }

    fn empty(&mut self, e: &Element) {
        self.event(Event::Empty(e.to_start()));
    }

    fn end(&mut self, name: &str) {
        self.event(Event::End(BytesEnd::new(Cow::Borrowed(name))));
    }
}
