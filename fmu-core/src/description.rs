//! A model's declaration, and the modelDescription derived from it.

use crate::model::{Access, Declarer, EnumerationDecl, Model, ModelInfo, VarDecl};
use crate::units;
use model_description as md;
use model_description::{
    Causality, CoSimulation, EnumerationType, EnumerationVariable, ModelDescription,
    ModelStructure, NamingConvention, ScalarVariable, SimpleType, SimpleTypeKind, Unknown,
    VariableKind,
};

/// Log categories every fmu-core FMU declares.
pub const LOG_CATEGORIES: &[(&str, &str)] = &[
    (
        "logEvents",
        "Life-cycle events: instantiation, mode changes, steps that were discarded",
    ),
    ("logStatusWarning", "Messages with status fmi2Warning"),
    ("logStatusDiscard", "Messages with status fmi2Discard"),
    ("logStatusError", "Messages with status fmi2Error"),
    ("logStatusFatal", "Messages with status fmi2Fatal"),
    (
        "logCalls",
        "A trace of every FMI function call (debug logging)",
    ),
];

/// Everything fmu-core knows about a model: its variables with accessors,
/// lookup tables by value reference, and the derived modelDescription.
pub struct Declaration<M> {
    /// Static facts.
    pub info: ModelInfo,
    /// Variables in ModelVariables order.
    pub vars: Vec<VarDecl<M>>,
    /// Enumeration types.
    pub enumerations: Vec<EnumerationDecl>,
    /// For each base type (index `BaseType as usize`), value reference → index into `vars`.
    by_vr: [Vec<Option<usize>>; 4],
    /// The modelDescription (with its GUID).
    pub description: ModelDescription,
}

impl<M: Model> Declaration<M> {
    /// Runs the model's declaration and derives the modelDescription.
    pub fn new() -> Self {
        let mut d = Declarer::<M>::default();
        M::declare(&mut d);
        let info = M::info();
        let mut by_vr: [Vec<Option<usize>>; 4] = Default::default();
        for (i, v) in d.vars.iter().enumerate() {
            let table = &mut by_vr[v.access.base_type() as usize];
            let vr = v.value_reference as usize;
            if table.len() <= vr {
                table.resize(vr + 1, None);
            }
            table[vr] = Some(i);
        }
        for v in &mut d.vars {
            v.settable_in = crate::instance::settable_modes(v);
        }
        let description = build_description(&info, &mut d);
        Declaration {
            info,
            vars: d.vars,
            enumerations: d.enumerations,
            by_vr,
            description,
        }
    }

    /// The variable of base type `ty` with value reference `vr`.
    #[inline]
    pub fn lookup(&self, ty: crate::model::BaseType, vr: u32) -> Option<&VarDecl<M>> {
        let i = (*self.by_vr[ty as usize].get(vr as usize)?)?;
        Some(&self.vars[i])
    }

    /// The variable named `name`.
    pub fn by_name(&self, name: &str) -> Option<&VarDecl<M>> {
        self.vars.iter().find(|v| v.name == name)
    }

    /// The GUID (a hash of the interface).
    pub fn guid(&self) -> &str {
        &self.description.guid
    }
}

impl<M: Model> Default for Declaration<M> {
    fn default() -> Self {
        Self::new()
    }
}

fn opt(s: &str) -> Option<String> {
    (!s.is_empty()).then(|| s.to_string())
}

fn build_description<M: Model>(info: &ModelInfo, d: &mut Declarer<M>) -> ModelDescription {
    let mut start = M::default();
    let mut model_variables = Vec::with_capacity(d.vars.len());
    for v in &d.vars {
        let has_start = v.has_start();
        let kind = match v.access {
            Access::Real(f) => VariableKind::Real(md::RealVariable {
                quantity: v.quantity.map(str::to_string),
                unit: v.unit.map(str::to_string),
                display_unit: v.display_unit.map(str::to_string),
                min: v.min,
                max: v.max,
                nominal: v.nominal,
                start: has_start.then(|| *f(&mut start)),
                derivative: v.derivative_of.as_ref().and_then(|state| {
                    d.vars
                        .iter()
                        .position(|w| &w.name == state)
                        .map(|i| i as u32 + 1)
                }),
                ..Default::default()
            }),
            Access::Integer(f) => VariableKind::Integer(md::IntegerVariable {
                quantity: v.quantity.map(str::to_string),
                min: v.min.map(|x| x as i32),
                max: v.max.map(|x| x as i32),
                start: has_start.then(|| *f(&mut start)),
                ..Default::default()
            }),
            Access::Boolean(f) => VariableKind::Boolean(md::BooleanVariable {
                declared_type: None,
                start: has_start.then(|| *f(&mut start)),
            }),
            Access::String(f) => VariableKind::String(md::StringVariable {
                declared_type: None,
                start: has_start.then(|| f(&mut start).clone()),
            }),
            Access::Enumeration(f, ty) => VariableKind::Enumeration(EnumerationVariable {
                declared_type: d
                    .enumerations
                    .get(ty)
                    .map(|e| e.name.clone())
                    .unwrap_or_default(),
                quantity: v.quantity.map(str::to_string),
                min: v.min.map(|x| x as i32),
                max: v.max.map(|x| x as i32),
                start: has_start.then(|| *f(&mut start)),
            }),
        };
        model_variables.push(ScalarVariable {
            name: v.name.clone(),
            value_reference: v.value_reference,
            description: opt(&v.description),
            causality: v.causality,
            variability: v.variability,
            initial: v.initial,
            can_handle_multiple_set_per_time_instant: None,
            kind,
        });
    }

    // UnitDefinitions: every unit used, with the display units used with it,
    // sorted by name so the XML does not depend on declaration order.
    let mut unit_names: Vec<&str> = d.vars.iter().filter_map(|v| v.unit).collect();
    unit_names.sort_unstable();
    unit_names.dedup();
    let unit_definitions = unit_names
        .iter()
        .map(|u| {
            let displays: Vec<&str> = d
                .vars
                .iter()
                .filter(|v| v.unit == Some(u))
                .filter_map(|v| v.display_unit)
                .collect();
            // An unknown unit becomes a definition without BaseUnit; the
            // exporter's check reports it (see `unknown_units`).
            units::unit_definition(u, &displays).unwrap_or(md::Unit {
                name: u.to_string(),
                ..Default::default()
            })
        })
        .collect();

    let type_definitions = d
        .enumerations
        .iter()
        .map(|e| SimpleType {
            name: e.name.clone(),
            description: e.description.clone(),
            kind: SimpleTypeKind::Enumeration(EnumerationType {
                quantity: None,
                items: e.items.clone(),
            }),
        })
        .collect();

    let mut description = ModelDescription {
        fmi_version: "2.0".to_string(),
        model_name: info.model_name.to_string(),
        guid: String::new(),
        description: opt(info.description),
        author: opt(info.author),
        version: opt(info.version),
        copyright: opt(info.copyright),
        license: opt(info.license),
        generation_tool: Some(format!("fmu-core {}", env!("CARGO_PKG_VERSION"))),
        generation_date_and_time: None,
        variable_naming_convention: NamingConvention::Structured,
        number_of_event_indicators: Some(0),
        model_exchange: None,
        co_simulation: Some(CoSimulation {
            model_identifier: info.model_identifier.to_string(),
            needs_execution_tool: false,
            can_handle_variable_communication_step_size: true,
            can_interpolate_inputs: false,
            max_output_derivative_order: 0,
            can_run_asynchronuously: false,
            can_be_instantiated_only_once_per_process: false,
            can_not_use_memory_management_functions: true,
            can_get_and_set_fmu_state: true,
            can_serialize_fmu_state: true,
            provides_directional_derivative: info.provides_directional_derivative,
            source_files: Vec::new(),
        }),
        unit_definitions,
        type_definitions,
        log_categories: LOG_CATEGORIES
            .iter()
            .map(|(n, d)| md::Category {
                name: n.to_string(),
                description: Some(d.to_string()),
            })
            .collect(),
        default_experiment: Some(info.default_experiment.clone()),
        model_variables,
        model_structure: ModelStructure::default(),
    };
    let output_deps = if info.direct_feedthrough {
        None
    } else {
        Some(Vec::new())
    };
    description.model_structure = ModelStructure {
        outputs: md::validate::output_indices(&description)
            .into_iter()
            .map(|index| Unknown {
                index,
                dependencies: output_deps.clone(),
                dependencies_kind: None,
            })
            .collect(),
        derivatives: description
            .model_variables
            .iter()
            .enumerate()
            .filter(|(_, v)| matches!(&v.kind, VariableKind::Real(r) if r.derivative.is_some()))
            .map(|(i, _)| Unknown {
                index: i as u32 + 1,
                dependencies: None,
                dependencies_kind: None,
            })
            .collect(),
        initial_unknowns: Vec::new(),
    };
    // After Outputs and Derivatives are in place: the required set includes
    // the state derivatives, which the rules find through Derivatives.
    description.model_structure.initial_unknowns =
        md::validate::required_initial_unknowns(&description)
            .into_iter()
            .map(|index| Unknown {
                index,
                dependencies: None,
                dependencies_kind: None,
            })
            .collect();
    description.guid = md::guid::interface_guid(&description);
    description
}

/// Problems in a declaration that the modelDescription validator cannot see
/// (units unknown to the unit library, display units not belonging to their
/// unit, duplicate causality misuse of accessors).
pub fn declaration_problems<M: Model>(decl: &Declaration<M>) -> Vec<String> {
    let mut out = Vec::new();
    for v in &decl.vars {
        if let Some(u) = v.unit {
            if units::unit_definition(u, &[]).is_none() {
                out.push(format!(
                    "variable '{}': unit '{}' is not in fmu-core's unit library",
                    v.name, u
                ));
            }
            if let Some(d) = v.display_unit {
                if !units::is_display_unit_of(u, d) {
                    out.push(format!(
                        "variable '{}': '{}' is not a display unit of '{}'",
                        v.name, d, u
                    ));
                }
            }
        } else if v.display_unit.is_some() {
            out.push(format!(
                "variable '{}': display unit without a unit",
                v.name
            ));
        }
        if let Access::Enumeration(_, ty) = v.access {
            if ty >= decl.enumerations.len() {
                out.push(format!(
                    "variable '{}': enumeration type handle {ty} was not declared",
                    v.name
                ));
            }
        }
        if let Some(state) = &v.derivative_of {
            if !decl
                .vars
                .iter()
                .any(|w| &w.name == state && matches!(w.access, Access::Real(_)))
            {
                out.push(format!(
                    "variable '{}': derivative of '{}', which is not a Real variable",
                    v.name, state
                ));
            }
        }
        if v.causality != Causality::Local && v.description.is_empty() {
            out.push(format!(
                "variable '{}': public variable without a description",
                v.name
            ));
        }
    }
    out
}
