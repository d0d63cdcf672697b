//! The model side of fmu-core: what a model crate implements and how it
//! declares its variables, once.
//!
//! A model is plain data (`Default + Clone + Send`). Each variable is declared
//! with an accessor to the field that holds its value; the start value is the
//! value of that field in `M::default()`. From this one declaration fmu-core
//! derives the modelDescription XML, the value references, get/set dispatch,
//! the call-legality rules of each variable, the ModelStructure and the
//! serialized FMU state.

use model_description::{Causality, DefaultExperiment, EnumerationItem, Initial, Variability};
use std::path::PathBuf;

/// Static facts about a model.
#[derive(Debug, Clone)]
pub struct ModelInfo {
    /// `modelName`.
    pub model_name: &'static str,
    /// `modelIdentifier`: the file names of the binary derive from it.
    pub model_identifier: &'static str,
    /// `description`.
    pub description: &'static str,
    /// `author`.
    pub author: &'static str,
    /// `version` (usually `env!("CARGO_PKG_VERSION")` of the model crate).
    pub version: &'static str,
    /// `copyright`.
    pub copyright: &'static str,
    /// `license`.
    pub license: &'static str,
    /// `DefaultExperiment`.
    pub default_experiment: DefaultExperiment,
    /// Whether the outputs depend directly on the inputs (direct feedthrough).
    /// When `false`, every output is declared with `dependencies=""`, which a
    /// master uses to know there is no algebraic loop through this FMU.
    pub direct_feedthrough: bool,
    /// `providesDirectionalDerivative`: fmu-core computes them by central
    /// finite differences on a clone of the instance.
    pub provides_directional_derivative: bool,
}

impl ModelInfo {
    /// The facts every model of this project shares (author, licence, a
    /// default experiment of 0–600 s at 0.01 s, no direct feedthrough,
    /// directional derivatives provided); adjust with the builders below.
    /// `version` is usually `env!("CARGO_PKG_VERSION")` of the model crate.
    pub fn new(
        model_name: &'static str,
        model_identifier: &'static str,
        description: &'static str,
        version: &'static str,
    ) -> Self {
        ModelInfo {
            model_name,
            model_identifier,
            description,
            author: "fmu-export project",
            version,
            copyright: "",
            license: "MIT OR Apache-2.0",
            default_experiment: DefaultExperiment {
                start_time: Some(0.0),
                stop_time: Some(600.0),
                tolerance: None,
                step_size: Some(0.01),
            },
            direct_feedthrough: false,
            provides_directional_derivative: true,
        }
    }

    /// The default experiment: start, stop and communication step [s].
    pub fn experiment(mut self, start: f64, stop: f64, step: f64) -> Self {
        self.default_experiment = DefaultExperiment {
            start_time: Some(start),
            stop_time: Some(stop),
            tolerance: None,
            step_size: Some(step),
        };
        self
    }

    /// Outputs depend directly on inputs.
    pub fn direct_feedthrough(mut self) -> Self {
        self.direct_feedthrough = true;
        self
    }

    /// `providesDirectionalDerivative="false"`.
    pub fn without_directional_derivatives(mut self) -> Self {
        self.provides_directional_derivative = false;
        self
    }
}

/// How a variable's value is reached inside the model struct.
pub enum Access<M> {
    /// A `Real` variable.
    Real(fn(&mut M) -> &mut f64),
    /// An `Integer` variable.
    Integer(fn(&mut M) -> &mut i32),
    /// A `Boolean` variable.
    Boolean(fn(&mut M) -> &mut bool),
    /// A `String` variable.
    String(fn(&mut M) -> &mut String),
    /// An `Enumeration` variable, with the index of its type in
    /// [`Declaration::enumerations`].
    Enumeration(fn(&mut M) -> &mut i32, usize),
}

impl<M> Clone for Access<M> {
    fn clone(&self) -> Self {
        *self
    }
}
impl<M> Copy for Access<M> {}

/// The base type a value reference belongs to (FMI has one value-reference
/// space per base type; Enumeration shares the Integer one).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BaseType {
    /// `fmi2Real`.
    Real,
    /// `fmi2Integer` (Integer and Enumeration variables).
    Integer,
    /// `fmi2Boolean`.
    Boolean,
    /// `fmi2String`.
    String,
}

impl BaseType {
    /// Name used in log messages.
    pub fn name(self) -> &'static str {
        match self {
            BaseType::Real => "Real",
            BaseType::Integer => "Integer",
            BaseType::Boolean => "Boolean",
            BaseType::String => "String",
        }
    }
}

impl<M> Access<M> {
    /// The value-reference space of this accessor.
    pub fn base_type(&self) -> BaseType {
        match self {
            Access::Real(_) => BaseType::Real,
            Access::Integer(_) | Access::Enumeration(..) => BaseType::Integer,
            Access::Boolean(_) => BaseType::Boolean,
            Access::String(_) => BaseType::String,
        }
    }
}

/// One declared variable.
pub struct VarDecl<M> {
    /// Structured name, e.g. `thrust[1]`.
    pub name: String,
    /// Value reference (assigned in declaration order within its base type).
    pub value_reference: u32,
    /// `description`.
    pub description: String,
    /// `causality`.
    pub causality: Causality,
    /// `variability`.
    pub variability: Variability,
    /// `initial`, when not the default of causality × variability.
    pub initial: Option<Initial>,
    /// Where the value lives.
    pub access: Access<M>,
    /// SI unit name (must be known to [`crate::units`]).
    pub unit: Option<&'static str>,
    /// Display unit name (must be a display unit of `unit`).
    pub display_unit: Option<&'static str>,
    /// `quantity`.
    pub quantity: Option<&'static str>,
    /// `min` (also applied to Integer values).
    pub min: Option<f64>,
    /// `max`.
    pub max: Option<f64>,
    /// `nominal`.
    pub nominal: Option<f64>,
    /// The state-machine states (bits of `instance::Mode`) in which the
    /// variable may be set; derived by [`crate::Declaration::new`].
    pub settable_in: u16,
    /// For a state derivative: the name of the state (written as the
    /// `derivative` attribute, the 1-based index of that variable).
    pub derivative_of: Option<String>,
}

impl<M> VarDecl<M> {
    /// The effective `initial` (declared, or the spec's default).
    pub fn effective_initial(&self) -> Option<Initial> {
        self.initial.or_else(|| {
            model_description::validate::default_initial(self.causality, self.variability)
        })
    }

    /// Whether the modelDescription carries a start value for this variable.
    pub fn has_start(&self) -> bool {
        model_description::validate::start_required(
            self.causality,
            self.variability,
            self.effective_initial(),
        )
    }
}

/// An enumeration type declared by a model.
#[derive(Debug, Clone)]
pub struct EnumerationDecl {
    /// Type name (`declaredType` of its variables).
    pub name: String,
    /// Description.
    pub description: Option<String>,
    /// Items with their values.
    pub items: Vec<EnumerationItem>,
}

/// Collects the declaration of a model's variables. Value references are
/// assigned in declaration order within each base type, starting at 1 for
/// Reals (0 is left unused so that a zero-initialised array from a master
/// never silently addresses a variable) and at 1 for the others: append new
/// variables at the end to keep the existing ones' value references stable.
pub struct Declarer<M> {
    pub(crate) vars: Vec<VarDecl<M>>,
    pub(crate) enumerations: Vec<EnumerationDecl>,
    next_vr: [u32; 4],
}

impl<M> Default for Declarer<M> {
    fn default() -> Self {
        Declarer {
            vars: Vec::new(),
            enumerations: Vec::new(),
            next_vr: [1; 4],
        }
    }
}

/// Builder for the variable just declared.
pub struct VarBuilder<'a, M> {
    var: &'a mut VarDecl<M>,
}

impl<M> Declarer<M> {
    fn push(
        &mut self,
        name: &str,
        access: Access<M>,
        variability: Variability,
    ) -> VarBuilder<'_, M> {
        let slot = access.base_type() as usize;
        let vr = self.next_vr[slot];
        self.next_vr[slot] += 1;
        self.vars.push(VarDecl {
            name: name.to_string(),
            value_reference: vr,
            description: String::new(),
            causality: Causality::Local,
            variability,
            initial: None,
            access,
            unit: None,
            display_unit: None,
            quantity: None,
            min: None,
            max: None,
            nominal: None,
            settable_in: 0,
            derivative_of: None,
        });
        let last = self.vars.len() - 1;
        VarBuilder {
            var: &mut self.vars[last],
        }
    }

    /// Declares a Real variable (local, continuous until told otherwise).
    pub fn real(&mut self, name: &str, access: fn(&mut M) -> &mut f64) -> VarBuilder<'_, M> {
        self.push(name, Access::Real(access), Variability::Continuous)
    }

    /// Declares an Integer variable (local, discrete until told otherwise).
    pub fn integer(&mut self, name: &str, access: fn(&mut M) -> &mut i32) -> VarBuilder<'_, M> {
        self.push(name, Access::Integer(access), Variability::Discrete)
    }

    /// Declares a Boolean variable (local, discrete until told otherwise).
    pub fn boolean(&mut self, name: &str, access: fn(&mut M) -> &mut bool) -> VarBuilder<'_, M> {
        self.push(name, Access::Boolean(access), Variability::Discrete)
    }

    /// Declares a String variable (local, discrete until told otherwise).
    pub fn string(&mut self, name: &str, access: fn(&mut M) -> &mut String) -> VarBuilder<'_, M> {
        self.push(name, Access::String(access), Variability::Discrete)
    }

    /// Declares an enumeration type; returns its handle for [`Declarer::enumeration`].
    pub fn enumeration_type(
        &mut self,
        name: &str,
        description: &str,
        items: &[(&str, &str)],
    ) -> usize {
        self.enumerations.push(EnumerationDecl {
            name: name.to_string(),
            description: (!description.is_empty()).then(|| description.to_string()),
            items: items
                .iter()
                .zip(1..)
                .map(|((n, d), value)| EnumerationItem {
                    name: n.to_string(),
                    value,
                    description: (!d.is_empty()).then(|| d.to_string()),
                })
                .collect(),
        });
        self.enumerations.len() - 1
    }

    /// Declares an Enumeration variable of a type from [`Declarer::enumeration_type`].
    pub fn enumeration(
        &mut self,
        name: &str,
        ty: usize,
        access: fn(&mut M) -> &mut i32,
    ) -> VarBuilder<'_, M> {
        self.push(name, Access::Enumeration(access, ty), Variability::Discrete)
    }
}

impl<M> VarBuilder<'_, M> {
    fn continuous_or_discrete(&self) -> Variability {
        if matches!(self.var.access, Access::Real(_)) {
            Variability::Continuous
        } else {
            Variability::Discrete
        }
    }

    /// `causality="input"`.
    pub fn input(self) -> Self {
        let v = self.continuous_or_discrete();
        self.var.causality = Causality::Input;
        self.var.variability = v;
        self
    }

    /// `causality="output"`.
    pub fn output(self) -> Self {
        let v = self.continuous_or_discrete();
        self.var.causality = Causality::Output;
        self.var.variability = v;
        self
    }

    /// `causality="parameter" variability="fixed"`.
    pub fn parameter(self) -> Self {
        self.var.causality = Causality::Parameter;
        self.var.variability = Variability::Fixed;
        self
    }

    /// `causality="parameter" variability="tunable"`.
    pub fn tunable(self) -> Self {
        self.var.causality = Causality::Parameter;
        self.var.variability = Variability::Tunable;
        self
    }

    /// `causality="calculatedParameter" variability="fixed"`.
    pub fn calculated_parameter(self) -> Self {
        self.var.causality = Causality::CalculatedParameter;
        self.var.variability = Variability::Fixed;
        self
    }

    /// `causality="independent"`: the time variable (Real, continuous, no start).
    pub fn independent(self) -> Self {
        self.var.causality = Causality::Independent;
        self.var.variability = Variability::Continuous;
        self
    }

    /// Declares this variable as the time derivative of the state `state`
    /// (declared before it): the `derivative` attribute, and an entry of
    /// ModelStructure/Derivatives.
    pub fn derivative_of(self, state: &str) -> Self {
        self.var.derivative_of = Some(state.to_string());
        self
    }

    /// `causality="local"`.
    pub fn local(self) -> Self {
        self.var.causality = Causality::Local;
        self
    }

    /// Sets `variability` explicitly.
    pub fn variability(self, v: Variability) -> Self {
        self.var.variability = v;
        self
    }

    /// Sets `initial` explicitly.
    pub fn initial(self, i: Initial) -> Self {
        self.var.initial = Some(i);
        self
    }

    /// SI unit (e.g. `"m/s"`).
    pub fn unit(self, unit: &'static str) -> Self {
        self.var.unit = Some(unit);
        self
    }

    /// Display unit (e.g. `"kt"`).
    pub fn display_unit(self, unit: &'static str) -> Self {
        self.var.display_unit = Some(unit);
        self
    }

    /// `quantity`.
    pub fn quantity(self, q: &'static str) -> Self {
        self.var.quantity = Some(q);
        self
    }

    /// `min`.
    pub fn min(self, x: f64) -> Self {
        self.var.min = Some(x);
        self
    }

    /// `max`.
    pub fn max(self, x: f64) -> Self {
        self.var.max = Some(x);
        self
    }

    /// `nominal`.
    pub fn nominal(self, x: f64) -> Self {
        self.var.nominal = Some(x);
        self
    }

    /// `description`.
    pub fn describe(self, text: &str) -> Self {
        self.var.description = text.to_string();
        self
    }
}

/// What a model is told when it is instantiated.
#[derive(Debug, Clone)]
pub struct InstanceContext {
    /// `instanceName`.
    pub instance_name: String,
    /// The decoded `resources/` folder, when one could be found.
    pub resource_dir: Option<PathBuf>,
}

/// Why a step could not be completed.
#[derive(Debug, Clone, PartialEq)]
pub enum StepError {
    /// The step cannot be done as asked (e.g. a state would become non-finite);
    /// the instance keeps its pre-step state and returns `fmi2Discard`.
    Discard(String),
    /// The model cannot continue: `fmi2Error`.
    Error(String),
}

/// Visits every internal (non-declared) part of a model's state, for FMU
/// state serialization. The same visit is used to write and to read, so the
/// two can never drift apart.
pub trait StateVisitor {
    /// A named array of reals.
    fn reals(&mut self, name: &str, values: &mut [f64]);
    /// A named array of integers.
    fn integers(&mut self, name: &str, values: &mut [i32]);
    /// A named array of booleans.
    fn booleans(&mut self, name: &str, values: &mut [bool]);
}

/// An FMI 2.0 co-simulation model.
pub trait Model: Default + Clone + Send + 'static {
    /// Static facts (names, capabilities, default experiment).
    fn info() -> ModelInfo;

    /// Declares every variable, in the order of ModelVariables.
    fn declare(d: &mut Declarer<Self>);

    /// Called once at instantiation (and again at reset) on a model holding
    /// the start values.
    fn instantiated(&mut self, _ctx: &InstanceContext) -> Result<(), String> {
        Ok(())
    }

    /// Computes the calculated parameters, the initial state and the outputs
    /// from the current parameter, start and input values. Called in
    /// initialization mode whenever a value is read after a set, and at
    /// `fmi2ExitInitializationMode`; it must therefore be idempotent.
    fn initialize(&mut self, start_time: f64) -> Result<(), String>;

    /// Recomputes the outputs after an input or tunable parameter was set
    /// between steps (only needed with direct feedthrough or tunables that act
    /// on outputs at once).
    fn update(&mut self, _time: f64) -> Result<(), String> {
        Ok(())
    }

    /// Advances the model from `t` to `t + h` and updates its outputs. On
    /// `Err`, fmu-core restores the state the model had before the call.
    fn do_step(&mut self, t: f64, h: f64) -> Result<(), StepError>;

    /// Visits the internal state that is not a declared variable.
    fn visit_state(&mut self, _v: &mut dyn StateVisitor) {}

    /// The exact partial derivative ∂unknown/∂known (Real value references)
    /// at the current values, if the model knows it. When it returns `None`
    /// for any pair of a `fmi2GetDirectionalDerivative` call, fmu-core uses
    /// central finite differences on a copy of the instance instead.
    fn partial_derivative(&mut self, _unknown: u32, _known: u32) -> Option<f64> {
        None
    }
}
