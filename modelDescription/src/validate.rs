//! The validation rules of FMI 2.0 (§2.2 of the specification, v2.0.x branch):
//! model attributes, units, type definitions, the causality × variability ×
//! initial tables of §2.2.7, start values, bounds, naming conventions (§2.2.9),
//! value references, and the ModelStructure (§2.2.8).
//!
//! [`required_initial_unknowns`] and [`output_indices`] expose the rules that
//! define `ModelStructure`, so a generator builds it from the same code that
//! checks it.

use std::collections::{BTreeMap, BTreeSet};
use std::fmt;

use crate::types::*;

/// One violated rule.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Problem {
    pub rule: Rule,
    pub message: String,
}

impl fmt::Display for Problem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "[{}] {}", self.rule, self.message)
    }
}

macro_rules! rules {
    ($($(#[$m:meta])* $variant:ident),+ $(,)?) => {
        /// The rules checked by [`validate`], one variant per rule.
        #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
        pub enum Rule { $($(#[$m])* $variant),+ }

        impl Rule {
            /// Every rule.
            pub const ALL: &'static [Rule] = &[$(Rule::$variant),+];

            /// The rule's name as used in messages.
            pub fn as_str(self) -> &'static str {
                match self { $(Rule::$variant => stringify!($variant)),+ }
            }
        }
    };
}

rules! {
    /// `fmiVersion` must be `"2.0"`.
    FmiVersion,
    /// `modelName` must not be empty.
    EmptyModelName,
    /// `guid` must not be empty.
    EmptyGuid,
    /// The `CoSimulation` element is required (this crate exports Co-Simulation FMUs).
    MissingCoSimulation,
    /// `modelIdentifier` must be a non-empty C identifier (file names derive from it).
    InvalidModelIdentifier,
    /// `ModelVariables` must contain at least one `ScalarVariable` (XSD).
    NoModelVariables,
    /// Unit names are unique in `UnitDefinitions`.
    DuplicateUnit,
    /// DisplayUnit names are unique within their Unit.
    DuplicateDisplayUnit,
    /// Every `unit` used by a variable or type definition is defined.
    UndefinedUnit,
    /// Every `displayUnit` is a DisplayUnit of the variable's unit.
    UndefinedDisplayUnit,
    /// SimpleType names are unique.
    DuplicateTypeName,
    /// A SimpleType name must differ from every ScalarVariable name.
    TypeNameClashesWithVariable,
    /// An Enumeration type has at least one Item, with unique names and values.
    InvalidEnumerationType,
    /// LogCategories names are unique.
    DuplicateLogCategory,
    /// DefaultExperiment: startTime < stopTime, tolerance > 0, stepSize > 0.
    InvalidDefaultExperiment,
    /// Variable (and type) names follow the `variableNamingConvention`.
    IllegalName,
    /// Variable names are unique.
    DuplicateName,
    /// Value references are unique per base type (strict mode: no aliases).
    DuplicateValueReference,
    /// Alias variables (same base type and value reference) break an alias restriction.
    IllegalAlias,
    /// The causality × variability combination is not allowed (§2.2.7 table).
    IllegalCausalityVariability,
    /// Only Real variables may be continuous.
    ContinuousNotReal,
    /// `initial` is not allowed for this causality × variability.
    IllegalInitial,
    /// A start value is required (initial exact/approx, input, parameter, constant).
    MissingStart,
    /// A start value is not allowed (initial calculated, independent).
    ForbiddenStart,
    /// At most one independent variable.
    IllegalIndependent,
    /// `declaredType` names no SimpleType (or is empty for an Enumeration).
    UndefinedDeclaredType,
    /// `declaredType` names a SimpleType of another base type.
    DeclaredTypeMismatch,
    /// An Enumeration start value is not one of the items' values.
    EnumerationStartNotItem,
    /// min ≤ max, neither NaN.
    InvalidBounds,
    /// min ≤ start ≤ max.
    StartOutOfBounds,
    /// nominal, if given, is finite and > 0.
    InvalidNominal,
    /// `derivative` refers to an existing Real variable other than itself.
    InvalidDerivative,
    /// `reinit` / `canHandleMultipleSetPerTimeInstant` are Model-Exchange-only (and input-only).
    ModelExchangeOnlyAttribute,
    /// An `Unknown` index is not a valid ScalarVariable index.
    UnknownIndexOutOfRange,
    /// The same index appears twice in one ModelStructure list.
    DuplicateUnknown,
    /// Outputs lists exactly the variables with causality output.
    OutputsMismatch,
    /// A Derivatives entry is a continuous Real variable with a `derivative` attribute.
    InvalidDerivativeUnknown,
    /// A continuous-time state is a continuous variable with causality local or output.
    IllegalState,
    /// InitialUnknowns lists exactly the required variables.
    InitialUnknownsMismatch,
    /// InitialUnknowns is ordered by ScalarVariable index.
    InitialUnknownsNotSorted,
    /// A dependency index is not a valid ScalarVariable index.
    DependencyOutOfRange,
    /// Dependencies are strictly increasing.
    DependenciesNotSorted,
    /// A dependency is not a known of its list (§2.2.8).
    IllegalDependency,
    /// dependenciesKind only together with dependencies, of the same length.
    DependenciesKindMismatch,
    /// A dependenciesKind value not allowed for this unknown.
    IllegalDependencyKind,
}

impl fmt::Display for Rule {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

/// Validation options.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Options {
    /// Accept variables sharing a value reference as FMI aliases (checking the
    /// alias restrictions of §2.2.7 instead). Off by default: we never
    /// generate aliases, so a shared value reference in our own FMUs is a bug.
    /// Turn it on to check other tools' FMUs.
    pub allow_aliases: bool,
}

/// Validates `md` against the FMI 2.0 rules, strict mode (no aliases).
pub fn validate(md: &ModelDescription) -> Vec<Problem> {
    validate_with(md, &Options::default())
}

/// Validates `md` with the given options.
pub fn validate_with(md: &ModelDescription, options: &Options) -> Vec<Problem> {
    let mut v = Validator::new(md);
    v.model();
    v.units();
    v.type_definitions();
    v.log_categories();
    v.default_experiment();
    v.variables();
    v.value_references(options.allow_aliases);
    v.model_structure();
    v.problems
}

// ---------------------------------------------------------------------------
// The tables of §2.2.7.

/// Whether the causality × variability combination is allowed (§2.2.7).
pub fn is_legal_combination(c: Causality, v: Variability) -> bool {
    use Causality as C;
    use Variability as V;
    match c {
        C::Parameter | C::CalculatedParameter => matches!(v, V::Fixed | V::Tunable),
        C::Input => matches!(v, V::Discrete | V::Continuous),
        C::Output | C::Local => !matches!((c, v), (C::Output, V::Fixed | V::Tunable)),
        C::Independent => v == V::Continuous,
    }
}

/// The allowed values of `initial` for a causality × variability (§2.2.7,
/// cases A, B, C; empty for inputs, the independent variable and illegal
/// combinations, where `initial` must not be given).
pub fn allowed_initials(c: Causality, v: Variability) -> &'static [Initial] {
    use Causality as C;
    use Variability as V;
    const A: &[Initial] = &[Initial::Exact];
    const B: &[Initial] = &[Initial::Approx, Initial::Calculated];
    const CC: &[Initial] = &[Initial::Exact, Initial::Approx, Initial::Calculated];
    if !is_legal_combination(c, v) {
        return &[];
    }
    match (c, v) {
        (_, V::Constant) => A,
        (C::Parameter, _) => A,
        (C::CalculatedParameter | C::Local, V::Fixed | V::Tunable) => B,
        (C::Output | C::Local, V::Discrete | V::Continuous) => CC,
        _ => &[],
    }
}

/// Whether a variable with causality `c`, variability `v` and effective
/// initial `initial` must carry a start value (FMI 2.0 §2.2.7): initial
/// exact or approx, an input, a parameter or a constant — unless initial is
/// calculated or the variable is the independent one, where a start is
/// forbidden.
pub fn start_required(c: Causality, v: Variability, initial: Option<Initial>) -> bool {
    let (required, forbidden) = start_rule(c, v, initial);
    required && !forbidden
}

/// The two halves of the start-value rule: (required, forbidden).
fn start_rule(c: Causality, v: Variability, initial: Option<Initial>) -> (bool, bool) {
    let required = matches!(initial, Some(Initial::Exact | Initial::Approx))
        || matches!(c, Causality::Input | Causality::Parameter)
        || v == Variability::Constant;
    let forbidden = initial == Some(Initial::Calculated) || c == Causality::Independent;
    (required, forbidden)
}

/// The value of `initial` when the attribute is absent (§2.2.7); `None` where
/// `initial` is not defined (inputs, independent, illegal combinations).
pub fn default_initial(c: Causality, v: Variability) -> Option<Initial> {
    match allowed_initials(c, v) {
        [] => None,
        [Initial::Exact] => Some(Initial::Exact),
        _ => Some(Initial::Calculated),
    }
}

/// `initial`, or its default when absent.
fn effective_initial(v: &ScalarVariable) -> Option<Initial> {
    v.initial
        .or_else(|| default_initial(v.causality, v.variability))
}

/// 1-based indices of the variables with causality output, ascending: the
/// content of `ModelStructure/Outputs`.
pub fn output_indices(md: &ModelDescription) -> Vec<u32> {
    md.model_variables
        .iter()
        .enumerate()
        .filter(|(_, v)| v.causality == Causality::Output)
        .map(|(i, _)| i as u32 + 1)
        .collect()
}

/// 1-based indices (sorted, without duplicates) of the variables that must be
/// listed in `ModelStructure/InitialUnknowns` (§2.2.8): outputs with initial
/// approx or calculated, calculated parameters, and the continuous-time states
/// and state derivatives (from `ModelStructure/Derivatives`) with initial
/// approx or calculated.
pub fn required_initial_unknowns(md: &ModelDescription) -> Vec<u32> {
    let vars = &md.model_variables;
    let not_exact = |i: usize| {
        matches!(
            effective_initial(&vars[i]),
            Some(Initial::Approx | Initial::Calculated)
        )
    };
    let mut set = BTreeSet::new();
    for (i, v) in vars.iter().enumerate() {
        if (v.causality == Causality::Output && not_exact(i))
            || v.causality == Causality::CalculatedParameter
        {
            set.insert(i);
        }
    }
    for u in &md.model_structure.derivatives {
        let Some(der) = index0(u.index, vars.len()) else {
            continue;
        };
        if not_exact(der) {
            set.insert(der);
        }
        if let Some(state) = state_of(md, der) {
            if not_exact(state) {
                set.insert(state);
            }
        }
    }
    set.into_iter().map(|i| i as u32 + 1).collect()
}

/// 0-based index of a 1-based ScalarVariable index, if in range.
fn index0(index: u32, n: usize) -> Option<usize> {
    let i = index as usize;
    (i >= 1 && i <= n).then(|| i - 1)
}

/// The 0-based index of the variable that variable `der` is the derivative of.
fn state_of(md: &ModelDescription, der: usize) -> Option<usize> {
    match &md.model_variables[der].kind {
        VariableKind::Real(r) => r
            .derivative
            .and_then(|d| index0(d, md.model_variables.len())),
        _ => None,
    }
}

// ---------------------------------------------------------------------------
// Naming conventions (§2.2.9).

/// `flat`: non-empty, no control characters (CR, LF, TAB are excluded by
/// xs:normalizedString; other control characters are not valid XML or are
/// invisible).
fn is_flat_name(s: &str) -> bool {
    !s.is_empty() && !s.chars().any(char::is_control)
}

/// `structured`: the EBNF of §2.2.9.
pub(crate) fn is_structured_name(s: &str) -> bool {
    let mut p = NameParser {
        s: s.as_bytes(),
        i: 0,
    };
    let ok = if s.starts_with("der(") {
        p.i = 4;
        p.identifier() && (!p.eat(b',') || p.unsigned_integer()) && p.eat(b')')
    } else {
        p.identifier()
    };
    ok && p.i == p.s.len()
}

struct NameParser<'a> {
    s: &'a [u8],
    i: usize,
}

impl NameParser<'_> {
    fn peek(&self) -> Option<u8> {
        self.s.get(self.i).copied()
    }

    fn eat(&mut self, c: u8) -> bool {
        if self.peek() == Some(c) {
            self.i += 1;
            true
        } else {
            false
        }
    }

    fn identifier(&mut self) -> bool {
        loop {
            if !self.b_name() {
                return false;
            }
            if self.peek() == Some(b'[') && !self.array_indices() {
                return false;
            }
            if !self.eat(b'.') {
                return true;
            }
        }
    }

    fn b_name(&mut self) -> bool {
        match self.peek() {
            Some(b'\'') => self.q_name(),
            Some(c) if c == b'_' || c.is_ascii_alphabetic() => {
                while matches!(self.peek(), Some(c) if c == b'_' || c.is_ascii_alphanumeric()) {
                    self.i += 1;
                }
                true
            }
            _ => false,
        }
    }

    fn q_name(&mut self) -> bool {
        self.i += 1; // opening '
        let start = self.i;
        loop {
            match self.peek() {
                Some(b'\'') => {
                    self.i += 1;
                    return self.i - 1 > start;
                }
                Some(b'\\') => {
                    self.i += 1;
                    match self.peek() {
                        Some(
                            b'\'' | b'"' | b'?' | b'\\' | b'a' | b'b' | b'f' | b'n' | b'r' | b't'
                            | b'v',
                        ) => self.i += 1,
                        _ => return false,
                    }
                }
                Some(c)
                    if c.is_ascii_alphanumeric()
                        || b"_!#$%&()*+,-./:;<>=?@[]^{}|~ ".contains(&c) =>
                {
                    self.i += 1
                }
                _ => return false,
            }
        }
    }

    fn array_indices(&mut self) -> bool {
        self.i += 1; // [
        loop {
            if !self.unsigned_integer() {
                return false;
            }
            if self.eat(b']') {
                return true;
            }
            if !self.eat(b',') {
                return false;
            }
        }
    }

    fn unsigned_integer(&mut self) -> bool {
        let start = self.i;
        while matches!(self.peek(), Some(c) if c.is_ascii_digit()) {
            self.i += 1;
        }
        self.i > start
    }
}

/// A C identifier: `[A-Za-z_][A-Za-z0-9_]*`.
fn is_c_identifier(s: &str) -> bool {
    let mut chars = s.chars();
    matches!(chars.next(), Some(c) if c == '_' || c.is_ascii_alphabetic())
        && chars.all(|c| c == '_' || c.is_ascii_alphanumeric())
}

// ---------------------------------------------------------------------------

/// The value-reference space of a variable's base type (Integer and
/// Enumeration share one).
fn vr_space(v: &ScalarVariable) -> &'static str {
    match v.kind {
        VariableKind::Real(_) => "Real",
        VariableKind::Integer(_) | VariableKind::Enumeration(_) => "Integer",
        VariableKind::Boolean(_) => "Boolean",
        VariableKind::String(_) => "String",
    }
}

fn start_text(v: &ScalarVariable) -> Option<String> {
    match &v.kind {
        VariableKind::Real(r) => r.start.map(crate::format_real),
        VariableKind::Integer(i) => i.start.map(|s| s.to_string()),
        VariableKind::Boolean(b) => b.start.map(|s| s.to_string()),
        VariableKind::String(s) => s.start.clone(),
        VariableKind::Enumeration(e) => e.start.map(|s| s.to_string()),
    }
}

fn kind_name(k: &SimpleTypeKind) -> &'static str {
    match k {
        SimpleTypeKind::Real(_) => "Real",
        SimpleTypeKind::Integer(_) => "Integer",
        SimpleTypeKind::Boolean => "Boolean",
        SimpleTypeKind::String => "String",
        SimpleTypeKind::Enumeration(_) => "Enumeration",
    }
}

fn list_initials(list: &[Initial]) -> String {
    if list.is_empty() {
        "none (the attribute must be absent)".to_string()
    } else {
        list.iter()
            .map(|i| format!("\"{i}\""))
            .collect::<Vec<_>>()
            .join(", ")
    }
}

struct Validator<'a> {
    md: &'a ModelDescription,
    problems: Vec<Problem>,
    types: BTreeMap<&'a str, &'a SimpleType>,
    units: BTreeMap<&'a str, &'a Unit>,
}

impl<'a> Validator<'a> {
    fn new(md: &'a ModelDescription) -> Self {
        let mut types = BTreeMap::new();
        for t in &md.type_definitions {
            types.entry(t.name.as_str()).or_insert(t);
        }
        let mut units = BTreeMap::new();
        for u in &md.unit_definitions {
            units.entry(u.name.as_str()).or_insert(u);
        }
        Validator {
            md,
            problems: Vec::new(),
            types,
            units,
        }
    }

    fn report(&mut self, rule: Rule, message: String) {
        self.problems.push(Problem { rule, message });
    }

    /// `variable "x" (index 3)` for a 0-based index.
    fn var(&self, i: usize) -> String {
        // Debug formatting quotes the name and escapes control characters,
        // so every message stays on one line.
        format!(
            "variable {:?} (index {})",
            self.md.model_variables[i].name,
            i + 1
        )
    }

    fn model(&mut self) {
        let md = self.md;
        if md.fmi_version != "2.0" {
            self.report(
                Rule::FmiVersion,
                format!("fmiVersion is \"{}\", must be \"2.0\"", md.fmi_version),
            );
        }
        if md.model_name.trim().is_empty() {
            self.report(Rule::EmptyModelName, "modelName is empty".into());
        }
        if md.guid.trim().is_empty() {
            self.report(Rule::EmptyGuid, "guid is empty".into());
        }
        match &md.co_simulation {
            None => self.report(
                Rule::MissingCoSimulation,
                "the CoSimulation element is missing".into(),
            ),
            Some(cs) if !is_c_identifier(&cs.model_identifier) => self.report(
                Rule::InvalidModelIdentifier,
                format!(
                    "CoSimulation modelIdentifier \"{}\" is not a C identifier",
                    cs.model_identifier
                ),
            ),
            Some(_) => {}
        }
        if let Some(me) = &md.model_exchange {
            if !is_c_identifier(&me.model_identifier) {
                self.report(
                    Rule::InvalidModelIdentifier,
                    format!(
                        "ModelExchange modelIdentifier \"{}\" is not a C identifier",
                        me.model_identifier
                    ),
                );
            }
        }
        if md.model_variables.is_empty() {
            self.report(
                Rule::NoModelVariables,
                "ModelVariables has no ScalarVariable".into(),
            );
        }
    }

    fn units(&mut self) {
        let mut seen = BTreeSet::new();
        for u in &self.md.unit_definitions {
            if !seen.insert(u.name.as_str()) {
                self.report(
                    Rule::DuplicateUnit,
                    format!("unit \"{}\" is defined more than once", u.name),
                );
            }
            let mut seen_du = BTreeSet::new();
            for d in &u.display_units {
                if !seen_du.insert(d.name.as_str()) {
                    self.report(
                        Rule::DuplicateDisplayUnit,
                        format!(
                            "display unit \"{}\" is defined more than once in unit \"{}\"",
                            d.name, u.name
                        ),
                    );
                }
            }
        }
    }

    /// Checks that `unit` is defined and `display_unit` belongs to it.
    fn check_unit(&mut self, who: &str, unit: Option<&str>, display_unit: Option<&str>) {
        let defined = match unit {
            None => None,
            Some(u) => match self.units.get(u) {
                Some(def) => Some(*def),
                None => {
                    self.report(
                        Rule::UndefinedUnit,
                        format!("{who}: unit \"{u}\" is not defined in UnitDefinitions"),
                    );
                    return;
                }
            },
        };
        if let Some(du) = display_unit {
            match defined {
                None => self.report(
                    Rule::UndefinedDisplayUnit,
                    format!("{who}: displayUnit \"{du}\" is given without a unit"),
                ),
                Some(def) if !def.display_units.iter().any(|d| d.name == du) => self.report(
                    Rule::UndefinedDisplayUnit,
                    format!(
                        "{who}: displayUnit \"{du}\" is not a DisplayUnit of unit \"{}\"",
                        def.name
                    ),
                ),
                Some(_) => {}
            }
        }
    }

    fn check_real_bounds(
        &mut self,
        who: &str,
        min: Option<f64>,
        max: Option<f64>,
        start: Option<f64>,
    ) {
        if min.is_some_and(f64::is_nan) || max.is_some_and(f64::is_nan) {
            self.report(
                Rule::InvalidBounds,
                format!("{who}: min/max must not be NaN"),
            );
            return;
        }
        if let (Some(lo), Some(hi)) = (min, max) {
            if lo > hi {
                self.report(
                    Rule::InvalidBounds,
                    format!("{who}: min = {} > max = {}", fr(lo), fr(hi)),
                );
                return;
            }
        }
        if let Some(s) = start {
            let below = min.is_some_and(|lo| s.is_nan() || s < lo);
            let above = max.is_some_and(|hi| s.is_nan() || s > hi);
            if below || above {
                self.report(
                    Rule::StartOutOfBounds,
                    format!(
                        "{who}: start = {} is outside [min, max] = [{}, {}]",
                        fr(s),
                        opt_f(min),
                        opt_f(max)
                    ),
                );
            }
        }
    }

    fn check_int_bounds(
        &mut self,
        who: &str,
        min: Option<i32>,
        max: Option<i32>,
        start: Option<i32>,
    ) {
        if let (Some(lo), Some(hi)) = (min, max) {
            if lo > hi {
                self.report(
                    Rule::InvalidBounds,
                    format!("{who}: min = {lo} > max = {hi}"),
                );
                return;
            }
        }
        if let Some(s) = start {
            if min.is_some_and(|lo| s < lo) || max.is_some_and(|hi| s > hi) {
                let f = |x: Option<i32>| x.map_or("-".to_string(), |x| x.to_string());
                self.report(
                    Rule::StartOutOfBounds,
                    format!(
                        "{who}: start = {s} is outside [min, max] = [{}, {}]",
                        f(min),
                        f(max)
                    ),
                );
            }
        }
    }

    fn check_nominal(&mut self, who: &str, nominal: Option<f64>) {
        if let Some(n) = nominal {
            if !(n.is_finite() && n > 0.0) {
                self.report(
                    Rule::InvalidNominal,
                    format!("{who}: nominal = {} must be finite and > 0", fr(n)),
                );
            }
        }
    }

    fn check_name(&mut self, who: &str, name: &str) {
        let ok = match self.md.variable_naming_convention {
            NamingConvention::Flat => is_flat_name(name),
            NamingConvention::Structured => is_structured_name(name),
        };
        if !ok {
            let convention = match self.md.variable_naming_convention {
                NamingConvention::Flat => "flat",
                NamingConvention::Structured => "structured",
            };
            self.report(
                Rule::IllegalName,
                format!("{who}: name {name:?} is not legal under variableNamingConvention=\"{convention}\""),
            );
        }
    }

    fn type_definitions(&mut self) {
        let md = self.md;
        let var_names: BTreeSet<&str> =
            md.model_variables.iter().map(|v| v.name.as_str()).collect();
        let mut seen = BTreeSet::new();
        for t in &md.type_definitions {
            let who = format!("type definition \"{}\"", t.name);
            if !seen.insert(t.name.as_str()) {
                self.report(
                    Rule::DuplicateTypeName,
                    format!("{who} is defined more than once"),
                );
            }
            if var_names.contains(t.name.as_str()) {
                self.report(
                    Rule::TypeNameClashesWithVariable,
                    format!("{who} has the same name as a ScalarVariable"),
                );
            }
            self.check_name(&who, &t.name);
            match &t.kind {
                SimpleTypeKind::Real(r) => {
                    self.check_unit(&who, r.unit.as_deref(), r.display_unit.as_deref());
                    self.check_real_bounds(&who, r.min, r.max, None);
                    self.check_nominal(&who, r.nominal);
                }
                SimpleTypeKind::Integer(i) => self.check_int_bounds(&who, i.min, i.max, None),
                SimpleTypeKind::Boolean | SimpleTypeKind::String => {}
                SimpleTypeKind::Enumeration(e) => {
                    if e.items.is_empty() {
                        self.report(Rule::InvalidEnumerationType, format!("{who} has no Item"));
                    }
                    let mut names = BTreeSet::new();
                    let mut values = BTreeSet::new();
                    for item in &e.items {
                        if !names.insert(item.name.as_str()) {
                            self.report(
                                Rule::InvalidEnumerationType,
                                format!("{who}: item name \"{}\" is used twice", item.name),
                            );
                        }
                        if !values.insert(item.value) {
                            self.report(
                                Rule::InvalidEnumerationType,
                                format!("{who}: item value {} is used twice", item.value),
                            );
                        }
                    }
                }
            }
        }
    }

    fn log_categories(&mut self) {
        let mut seen = BTreeSet::new();
        for c in &self.md.log_categories {
            if !seen.insert(c.name.as_str()) {
                self.report(
                    Rule::DuplicateLogCategory,
                    format!("log category \"{}\" is defined more than once", c.name),
                );
            }
        }
    }

    fn default_experiment(&mut self) {
        let Some(de) = &self.md.default_experiment else {
            return;
        };
        for (name, value) in [("startTime", de.start_time), ("stopTime", de.stop_time)] {
            if let Some(x) = value.filter(|x| !x.is_finite()) {
                self.report(
                    Rule::InvalidDefaultExperiment,
                    format!("DefaultExperiment {name} = {} is not finite", fr(x)),
                );
            }
        }
        if let (Some(a), Some(b)) = (de.start_time, de.stop_time) {
            if a.is_finite() && b.is_finite() && a >= b {
                self.report(
                    Rule::InvalidDefaultExperiment,
                    format!(
                        "DefaultExperiment startTime = {} must be < stopTime = {}",
                        fr(a),
                        fr(b)
                    ),
                );
            }
        }
        for (name, value) in [("tolerance", de.tolerance), ("stepSize", de.step_size)] {
            if let Some(x) = value {
                if !(x.is_finite() && x > 0.0) {
                    self.report(
                        Rule::InvalidDefaultExperiment,
                        format!(
                            "DefaultExperiment {name} = {} must be finite and > 0",
                            fr(x)
                        ),
                    );
                }
            }
        }
    }

    /// Looks up a declared type, reporting a missing one or one of another base type.
    fn declared(
        &mut self,
        who: &str,
        name: Option<&str>,
        expected: &str,
    ) -> Option<&'a SimpleType> {
        let name = name?;
        match self.types.get(name).copied() {
            None => {
                self.report(
                    Rule::UndefinedDeclaredType,
                    format!("{who}: declaredType \"{name}\" is not defined"),
                );
                None
            }
            Some(t) if kind_name(&t.kind) != expected => {
                self.report(
                    Rule::DeclaredTypeMismatch,
                    format!(
                        "{who} is {expected} but declaredType \"{name}\" is {}",
                        kind_name(&t.kind)
                    ),
                );
                None
            }
            Some(t) => Some(t),
        }
    }

    fn variables(&mut self) {
        let md = self.md;
        let n = md.model_variables.len();
        let mut names: BTreeMap<&str, usize> = BTreeMap::new();
        let mut independent: Option<usize> = None;
        for (i, v) in md.model_variables.iter().enumerate() {
            let who = self.var(i);
            self.check_name(&who, &v.name);
            if let Some(first) = names.get(v.name.as_str()) {
                self.report(
                    Rule::DuplicateName,
                    format!("{who}: the name is already used by index {}", first + 1),
                );
            } else {
                names.insert(&v.name, i);
            }

            let (c, var) = (v.causality, v.variability);
            let legal = is_legal_combination(c, var);
            if !legal {
                self.report(
                    Rule::IllegalCausalityVariability,
                    format!("{who}: causality=\"{c}\" with variability=\"{var}\" is not allowed"),
                );
            }
            if var == Variability::Continuous && !matches!(v.kind, VariableKind::Real(_)) {
                self.report(
                    Rule::ContinuousNotReal,
                    format!(
                        "{who} is {} and cannot be continuous (give an explicit variability)",
                        v.type_name()
                    ),
                );
            }
            if let (true, Some(init)) = (legal, v.initial) {
                let allowed = allowed_initials(c, var);
                if !allowed.contains(&init) {
                    self.report(
                        Rule::IllegalInitial,
                        format!(
                            "{who}: initial=\"{init}\" is not allowed for causality=\"{c}\", variability=\"{var}\" (allowed: {})",
                            list_initials(allowed)
                        ),
                    );
                }
            }

            let eff = effective_initial(v);
            let (required, forbidden) = start_rule(c, var, eff);
            if required && !forbidden && !v.has_start() {
                self.report(
                    Rule::MissingStart,
                    format!(
                        "{who} (causality=\"{c}\", variability=\"{var}\", initial=\"{}\") needs a start value",
                        eff.map_or("-", Initial::as_str)
                    ),
                );
            }
            if forbidden && !required && v.has_start() {
                self.report(
                    Rule::ForbiddenStart,
                    format!(
                        "{who} (causality=\"{c}\", initial=\"{}\") must not have a start value",
                        eff.map_or("-", Initial::as_str)
                    ),
                );
            }

            if c == Causality::Independent {
                match independent {
                    Some(first) => self.report(
                        Rule::IllegalIndependent,
                        format!(
                            "{who} is a second independent variable (the first is index {})",
                            first + 1
                        ),
                    ),
                    None => independent = Some(i),
                }
            }

            if let Some(m) = v.can_handle_multiple_set_per_time_instant {
                if md.model_exchange.is_none() {
                    self.report(
                        Rule::ModelExchangeOnlyAttribute,
                        format!("{who}: canHandleMultipleSetPerTimeInstant=\"{m}\" must not be present in a Co-Simulation-only FMU"),
                    );
                } else if c != Causality::Input {
                    self.report(
                        Rule::ModelExchangeOnlyAttribute,
                        format!("{who}: canHandleMultipleSetPerTimeInstant is only for inputs"),
                    );
                }
            }

            match &v.kind {
                VariableKind::Real(r) => {
                    let t = self.declared(&who, r.declared_type.as_deref(), "Real");
                    let tr = match t.map(|t| &t.kind) {
                        Some(SimpleTypeKind::Real(tr)) => Some(tr),
                        _ => None,
                    };
                    let unit = r.unit.as_deref().or(tr.and_then(|t| t.unit.as_deref()));
                    let display = r
                        .display_unit
                        .as_deref()
                        .or(tr.and_then(|t| t.display_unit.as_deref()));
                    self.check_unit(&who, unit, display);
                    let min = r.min.or(tr.and_then(|t| t.min));
                    let max = r.max.or(tr.and_then(|t| t.max));
                    self.check_real_bounds(&who, min, max, r.start);
                    self.check_nominal(&who, r.nominal);
                    if let Some(d) = r.derivative {
                        match index0(d, n) {
                            None => self.report(
                                Rule::InvalidDerivative,
                                format!("{who}: derivative=\"{d}\" is not a ScalarVariable index (1..={n})"),
                            ),
                            Some(j) if j == i => self.report(
                                Rule::InvalidDerivative,
                                format!("{who}: derivative=\"{d}\" refers to the variable itself"),
                            ),
                            Some(j) if !matches!(md.model_variables[j].kind, VariableKind::Real(_)) => self.report(
                                Rule::InvalidDerivative,
                                format!(
                                    "{who}: derivative=\"{d}\" refers to {} which is not Real",
                                    self.var(j)
                                ),
                            ),
                            Some(_) => {}
                        }
                    }
                    if r.reinit && md.model_exchange.is_none() {
                        self.report(
                            Rule::ModelExchangeOnlyAttribute,
                            format!(
                                "{who}: reinit must not be present in a Co-Simulation-only FMU"
                            ),
                        );
                    }
                }
                VariableKind::Integer(iv) => {
                    let t = self.declared(&who, iv.declared_type.as_deref(), "Integer");
                    let ti = match t.map(|t| &t.kind) {
                        Some(SimpleTypeKind::Integer(ti)) => Some(ti),
                        _ => None,
                    };
                    let min = iv.min.or(ti.and_then(|t| t.min));
                    let max = iv.max.or(ti.and_then(|t| t.max));
                    self.check_int_bounds(&who, min, max, iv.start);
                }
                VariableKind::Boolean(b) => {
                    self.declared(&who, b.declared_type.as_deref(), "Boolean");
                }
                VariableKind::String(s) => {
                    self.declared(&who, s.declared_type.as_deref(), "String");
                }
                VariableKind::Enumeration(e) => {
                    if e.declared_type.is_empty() {
                        self.report(
                            Rule::UndefinedDeclaredType,
                            format!("{who}: an Enumeration variable needs a declaredType"),
                        );
                    }
                    let t = self.declared(
                        &who,
                        Some(e.declared_type.as_str()).filter(|s| !s.is_empty()),
                        "Enumeration",
                    );
                    self.check_int_bounds(&who, e.min, e.max, e.start);
                    if let (Some(SimpleTypeKind::Enumeration(te)), Some(s)) =
                        (t.map(|t| &t.kind), e.start)
                    {
                        if !te.items.iter().any(|it| it.value == s) {
                            let values: Vec<String> =
                                te.items.iter().map(|it| it.value.to_string()).collect();
                            self.report(
                                Rule::EnumerationStartNotItem,
                                format!(
                                    "{who}: start = {s} is not a value of enumeration \"{}\" (values: {})",
                                    e.declared_type,
                                    values.join(", ")
                                ),
                            );
                        }
                    }
                }
            }
        }
    }

    fn value_references(&mut self, allow_aliases: bool) {
        let md = self.md;
        let mut groups: BTreeMap<(&str, u32), Vec<usize>> = BTreeMap::new();
        for (i, v) in md.model_variables.iter().enumerate() {
            groups
                .entry((vr_space(v), v.value_reference))
                .or_default()
                .push(i);
        }
        let mut groups: Vec<_> = groups.into_iter().filter(|(_, g)| g.len() > 1).collect();
        groups.sort_by_key(|(_, g)| g[0]);
        for ((space, vr), g) in groups {
            let labels: Vec<String> = g.iter().map(|&i| self.var(i)).collect();
            let labels = labels.join(", ");
            if !allow_aliases {
                self.report(
                    Rule::DuplicateValueReference,
                    format!(
                        "{space} valueReference {vr} is used by {labels} (aliases are not allowed)"
                    ),
                );
                continue;
            }
            let vars: Vec<&ScalarVariable> = g.iter().map(|&i| &md.model_variables[i]).collect();
            let settable = |v: &ScalarVariable| {
                matches!(v.causality, Causality::Parameter | Causality::Input)
                    || (v.variability != Variability::Constant
                        && matches!(effective_initial(v), Some(Initial::Exact | Initial::Approx)))
            };
            let n_settable = vars.iter().filter(|v| settable(v)).count();
            let n_independent = vars
                .iter()
                .filter(|v| v.causality == Causality::Independent)
                .count();
            if n_settable >= 2 || (n_settable >= 1 && n_independent >= 1) {
                self.report(
                    Rule::IllegalAlias,
                    format!("{space} valueReference {vr}: {labels} are aliases but more than one can be set"),
                );
            }
            let n_start = vars
                .iter()
                .filter(|v| v.variability != Variability::Constant && v.has_start())
                .count();
            if n_start > 1 {
                self.report(
                    Rule::IllegalAlias,
                    format!("{space} valueReference {vr}: more than one non-constant alias of {labels} has a start value"),
                );
            }
            let n_const = vars
                .iter()
                .filter(|v| v.variability == Variability::Constant)
                .count();
            if n_const > 0 && n_const < vars.len() {
                self.report(
                    Rule::IllegalAlias,
                    format!("{space} valueReference {vr}: a constant is aliased to a non-constant ({labels})"),
                );
            } else if n_const > 1 {
                let starts: BTreeSet<Option<String>> = vars.iter().map(|v| start_text(v)).collect();
                if starts.len() > 1 {
                    self.report(
                        Rule::IllegalAlias,
                        format!("{space} valueReference {vr}: aliased constants {labels} have different start values"),
                    );
                }
            }
            let unit_of = |v: &ScalarVariable| match &v.kind {
                VariableKind::Real(r) => r.unit.clone().or_else(|| {
                    r.declared_type
                        .as_deref()
                        .and_then(|t| self.types.get(t))
                        .and_then(|t| match &t.kind {
                            SimpleTypeKind::Real(tr) => tr.unit.clone(),
                            _ => None,
                        })
                }),
                _ => None,
            };
            let units: BTreeSet<Option<String>> = vars.iter().map(|v| unit_of(v)).collect();
            if units.len() > 1 {
                self.report(
                    Rule::IllegalAlias,
                    format!("{space} valueReference {vr}: aliases {labels} have different units"),
                );
            }
        }
    }

    fn model_structure(&mut self) {
        let md = self.md;
        let ms = &md.model_structure;
        let vars = &md.model_variables;
        let n = vars.len();

        // Continuous-time states: what the Derivatives entries are derivatives of.
        let mut states = BTreeSet::new();
        for u in &ms.derivatives {
            if let Some(state) = index0(u.index, n).and_then(|d| state_of(md, d)) {
                states.insert(state);
            }
        }
        let is_input_or_independent =
            |j: usize| matches!(vars[j].causality, Causality::Input | Causality::Independent);
        let known_at_communication_points =
            |j: usize| is_input_or_independent(j) || states.contains(&j);
        let known_at_initialization = |j: usize| {
            is_input_or_independent(j) || effective_initial(&vars[j]) == Some(Initial::Exact)
        };

        type IsKnown<'f> = &'f dyn Fn(usize) -> bool;
        let lists: [(&str, &Vec<Unknown>, IsKnown, &str); 3] = [
            (
                "Outputs",
                &ms.outputs,
                &known_at_communication_points,
                "inputs, continuous-time states and the independent variable",
            ),
            (
                "Derivatives",
                &ms.derivatives,
                &known_at_communication_points,
                "inputs, continuous-time states and the independent variable",
            ),
            (
                "InitialUnknowns",
                &ms.initial_unknowns,
                &known_at_initialization,
                "inputs, variables with initial=\"exact\" and the independent variable",
            ),
        ];
        for (list_name, list, known, known_text) in lists {
            let mut seen = BTreeSet::new();
            for (k, u) in list.iter().enumerate() {
                let at = format!("ModelStructure/{list_name}/Unknown[{}]", k + 1);
                let Some(i) = index0(u.index, n) else {
                    self.report(
                        Rule::UnknownIndexOutOfRange,
                        format!(
                            "{at}: index {} is not a ScalarVariable index (1..={n})",
                            u.index
                        ),
                    );
                    continue;
                };
                let who = format!("{at} ({})", self.var(i));
                if !seen.insert(i) {
                    self.report(
                        Rule::DuplicateUnknown,
                        format!("{who} is listed more than once"),
                    );
                }
                if let Some(deps) = &u.dependencies {
                    for (pos, &d) in deps.iter().enumerate() {
                        match index0(d, n) {
                            None => self.report(
                                Rule::DependencyOutOfRange,
                                format!("{who}: dependency {d} is not a ScalarVariable index (1..={n})"),
                            ),
                            Some(j) if !known(j) => self.report(
                                Rule::IllegalDependency,
                                format!("{who}: dependency {d} ({}) is not a known here (allowed: {known_text})", self.var(j)),
                            ),
                            Some(_) => {}
                        }
                        if pos > 0 && deps[pos - 1] >= d {
                            self.report(
                                Rule::DependenciesNotSorted,
                                format!(
                                    "{who}: dependencies {:?} are not strictly increasing",
                                    deps
                                ),
                            );
                            break;
                        }
                    }
                }
                if let Some(kinds) = &u.dependencies_kind {
                    match &u.dependencies {
                        None => self.report(
                            Rule::DependenciesKindMismatch,
                            format!("{who}: dependenciesKind is given without dependencies"),
                        ),
                        Some(deps) if deps.len() != kinds.len() => self.report(
                            Rule::DependenciesKindMismatch,
                            format!(
                                "{who}: {} dependencies but {} dependenciesKind entries",
                                deps.len(),
                                kinds.len()
                            ),
                        ),
                        Some(_) => {}
                    }
                    let is_real = matches!(vars[i].kind, VariableKind::Real(_));
                    for kind in kinds {
                        let ok = match kind {
                            DependencyKind::Dependent => true,
                            DependencyKind::Constant => is_real,
                            _ => is_real && list_name != "InitialUnknowns",
                        };
                        if !ok {
                            self.report(
                                Rule::IllegalDependencyKind,
                                format!(
                                    "{who}: dependenciesKind \"{kind}\" is not allowed for a {} unknown in {list_name}",
                                    vars[i].type_name()
                                ),
                            );
                        }
                    }
                }
            }
        }

        // Outputs: exactly the variables with causality output.
        let expected: BTreeSet<usize> = output_indices(md)
            .into_iter()
            .map(|i| i as usize - 1)
            .collect();
        let listed: BTreeSet<usize> = ms
            .outputs
            .iter()
            .filter_map(|u| index0(u.index, n))
            .collect();
        for &i in expected.difference(&listed) {
            self.report(
                Rule::OutputsMismatch,
                format!(
                    "{} has causality output but is not in ModelStructure/Outputs",
                    self.var(i)
                ),
            );
        }
        for &i in listed.difference(&expected) {
            self.report(
                Rule::OutputsMismatch,
                format!(
                    "{} is in ModelStructure/Outputs but has causality \"{}\"",
                    self.var(i),
                    vars[i].causality
                ),
            );
        }

        // Derivatives: continuous Real variables with a derivative attribute;
        // their states continuous with causality local or output.
        for u in &ms.derivatives {
            let Some(i) = index0(u.index, n) else {
                continue;
            };
            let v = &vars[i];
            match &v.kind {
                VariableKind::Real(r) if r.derivative.is_some() => {
                    if v.variability != Variability::Continuous {
                        self.report(
                            Rule::InvalidDerivativeUnknown,
                            format!("{} is listed in ModelStructure/Derivatives but is not continuous", self.var(i)),
                        );
                    }
                    if let Some(s) = state_of(md, i) {
                        let sv = &vars[s];
                        if !matches!(sv.causality, Causality::Local | Causality::Output)
                            || sv.variability != Variability::Continuous
                        {
                            self.report(
                                Rule::IllegalState,
                                format!(
                                    "{} is a continuous-time state (derivative {}) but has causality=\"{}\", variability=\"{}\" (must be continuous local or output)",
                                    self.var(s),
                                    self.var(i),
                                    sv.causality,
                                    sv.variability
                                ),
                            );
                        }
                    }
                }
                _ => self.report(
                    Rule::InvalidDerivativeUnknown,
                    format!(
                        "{} is listed in ModelStructure/Derivatives but is not a Real variable with a derivative attribute",
                        self.var(i)
                    ),
                ),
            }
        }

        // InitialUnknowns: ordered, and exactly the required set.
        let listed: Vec<u32> = ms.initial_unknowns.iter().map(|u| u.index).collect();
        if listed.windows(2).any(|w| w[0] > w[1]) {
            self.report(
                Rule::InitialUnknownsNotSorted,
                format!(
                    "ModelStructure/InitialUnknowns indices {listed:?} are not in ascending order"
                ),
            );
        }
        let required: BTreeSet<usize> = required_initial_unknowns(md)
            .into_iter()
            .map(|i| i as usize - 1)
            .collect();
        let listed: BTreeSet<usize> = listed.into_iter().filter_map(|i| index0(i, n)).collect();
        for &i in required.difference(&listed) {
            self.report(
                Rule::InitialUnknownsMismatch,
                format!(
                    "{} must be listed in ModelStructure/InitialUnknowns",
                    self.var(i)
                ),
            );
        }
        for &i in listed.difference(&required) {
            self.report(
                Rule::InitialUnknownsMismatch,
                format!(
                    "{} is listed in ModelStructure/InitialUnknowns but is not an initial unknown (causality=\"{}\", initial=\"{}\")",
                    self.var(i),
                    vars[i].causality,
                    effective_initial(&vars[i]).map_or("-", Initial::as_str)
                ),
            );
        }
    }
}

fn opt_f(x: Option<f64>) -> String {
    x.map_or("-".to_string(), crate::format_real)
}

fn fr(x: f64) -> String {
    crate::format_real(x)
}

#[cfg(test)]
mod tests {
    use super::*;
    use Causality as C;
    use Initial as I;
    use Variability as V;

    /// The two tables of §2.2.7, transcribed row by row: (variability,
    /// [(causality, default, allowed)]). `None` allowed = illegal combination.
    #[test]
    fn initial_table_matches_spec() {
        type Row = (C, Option<&'static [I]>, Option<I>);
        let a: Option<&[I]> = Some(&[I::Exact]);
        let b: Option<&[I]> = Some(&[I::Approx, I::Calculated]);
        let c: Option<&[I]> = Some(&[I::Exact, I::Approx, I::Calculated]);
        let none: Option<&[I]> = Some(&[]);
        let illegal: Option<&[I]> = None;
        let table: Vec<(V, Vec<Row>)> = vec![
            (
                V::Constant,
                vec![
                    (C::Parameter, illegal, None),
                    (C::CalculatedParameter, illegal, None),
                    (C::Input, illegal, None),
                    (C::Output, a, Some(I::Exact)),
                    (C::Local, a, Some(I::Exact)),
                    (C::Independent, illegal, None),
                ],
            ),
            (
                V::Fixed,
                vec![
                    (C::Parameter, a, Some(I::Exact)),
                    (C::CalculatedParameter, b, Some(I::Calculated)),
                    (C::Input, illegal, None),
                    (C::Output, illegal, None),
                    (C::Local, b, Some(I::Calculated)),
                    (C::Independent, illegal, None),
                ],
            ),
            (
                V::Tunable,
                vec![
                    (C::Parameter, a, Some(I::Exact)),
                    (C::CalculatedParameter, b, Some(I::Calculated)),
                    (C::Input, illegal, None),
                    (C::Output, illegal, None),
                    (C::Local, b, Some(I::Calculated)),
                    (C::Independent, illegal, None),
                ],
            ),
            (
                V::Discrete,
                vec![
                    (C::Parameter, illegal, None),
                    (C::CalculatedParameter, illegal, None),
                    (C::Input, none, None),
                    (C::Output, c, Some(I::Calculated)),
                    (C::Local, c, Some(I::Calculated)),
                    (C::Independent, illegal, None),
                ],
            ),
            (
                V::Continuous,
                vec![
                    (C::Parameter, illegal, None),
                    (C::CalculatedParameter, illegal, None),
                    (C::Input, none, None),
                    (C::Output, c, Some(I::Calculated)),
                    (C::Local, c, Some(I::Calculated)),
                    (C::Independent, none, None),
                ],
            ),
        ];
        let mut count = 0;
        for (v, row) in &table {
            for (c, allowed, default) in row {
                count += 1;
                assert_eq!(is_legal_combination(*c, *v), allowed.is_some(), "{c} × {v}");
                assert_eq!(
                    allowed_initials(*c, *v),
                    allowed.unwrap_or(&[]),
                    "{c} × {v}"
                );
                assert_eq!(default_initial(*c, *v), *default, "{c} × {v}");
            }
        }
        assert_eq!(count, C::ALL.len() * V::ALL.len());
    }

    #[test]
    fn structured_names() {
        for ok in [
            "x",
            "_a1",
            "thrust[1]",
            "a.b[3].c",
            "T[1,2,3]",
            "der(x)",
            "der(pipe[3,4].T[14],2)",
            "robot.axis.'motor #234'",
            "'a\\'b'",
            "'[weird].name'",
        ] {
            assert!(is_structured_name(ok), "{ok:?} rejected");
        }
        for bad in [
            "", "1x", "a..b", "a.", ".a", "x[]", "x[1", "x[a]", "x[-1]", "der(x", "der()",
            "der(x,)", "a b", "''", "'a", "'a\\q'", "x(1)", "der(x))", "ä", "a-b",
        ] {
            assert!(!is_structured_name(bad), "{bad:?} accepted");
        }
    }

    #[test]
    fn flat_names_and_c_identifiers() {
        assert!(is_flat_name("any name: with [] and ünïcödé"));
        assert!(!is_flat_name(""));
        assert!(!is_flat_name("a\tb"));
        assert!(!is_flat_name("a\nb"));
        assert!(is_c_identifier("PointMass_2"));
        assert!(!is_c_identifier("2PointMass"));
        assert!(!is_c_identifier("Point-Mass"));
        assert!(!is_c_identifier(""));
    }
}
