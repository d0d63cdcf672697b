//! One FMU instance: the state machine of FMI 2.0 §4.2.4 (one legality table,
//! one guard), logging through the master's callback, get/set dispatch,
//! stepping, FMU states and directional derivatives. Everything here is safe
//! Rust on Rust values; `abi` turns C pointers into these calls.

use crate::abi::{Fmi2CallbackFunctions, Status};
use crate::description::{Declaration, LOG_CATEGORIES};
use crate::model::{Access, BaseType, InstanceContext, Model, StepError, VarDecl};
use model_description::{Causality, Initial, Variability};
use std::ffi::{c_char, CString};

/// The states of the co-simulation state machine (FMI 2.0 §4.2.4), as bits.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[repr(u16)]
pub enum Mode {
    /// After `fmi2Instantiate` / `fmi2Reset`.
    Instantiated = 1,
    /// Between enter and exit initialization mode.
    InitializationMode = 2,
    /// Ready for `fmi2DoStep`.
    StepComplete = 4,
    /// An asynchronous step is running (never entered: we step synchronously).
    StepInProgress = 8,
    /// A step returned `fmi2Discard`.
    StepFailed = 16,
    /// A step was canceled (never entered: nothing to cancel).
    StepCanceled = 32,
    /// After `fmi2Terminate`.
    Terminated = 64,
    /// After `fmi2Error`.
    Error = 128,
    /// After `fmi2Fatal`.
    Fatal = 256,
}

impl Mode {
    /// The state's name as in the standard.
    pub fn name(self) -> &'static str {
        match self {
            Mode::Instantiated => "instantiated",
            Mode::InitializationMode => "initializationMode",
            Mode::StepComplete => "stepComplete",
            Mode::StepInProgress => "stepInProgress",
            Mode::StepFailed => "stepFailed",
            Mode::StepCanceled => "stepCanceled",
            Mode::Terminated => "terminated",
            Mode::Error => "error",
            Mode::Fatal => "fatal",
        }
    }

    pub(crate) fn from_bits(b: u16) -> Option<Mode> {
        [
            Mode::Instantiated,
            Mode::InitializationMode,
            Mode::StepComplete,
            Mode::StepInProgress,
            Mode::StepFailed,
            Mode::StepCanceled,
            Mode::Terminated,
            Mode::Error,
            Mode::Fatal,
        ]
        .into_iter()
        .find(|m| *m as u16 == b)
    }
}

const INST: u16 = Mode::Instantiated as u16;
const INIT: u16 = Mode::InitializationMode as u16;
const DONE: u16 = Mode::StepComplete as u16;
const PROG: u16 = Mode::StepInProgress as u16;
const FAIL: u16 = Mode::StepFailed as u16;
const CANC: u16 = Mode::StepCanceled as u16;
const TERM: u16 = Mode::Terminated as u16;
const ERR: u16 = Mode::Error as u16;

/// Every FMI function that takes an instance.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[allow(missing_docs)]
pub enum Func {
    SetDebugLogging,
    FreeInstance,
    SetupExperiment,
    EnterInitializationMode,
    ExitInitializationMode,
    Terminate,
    Reset,
    GetReal,
    GetInteger,
    GetBoolean,
    GetString,
    SetReal,
    SetInteger,
    SetBoolean,
    SetString,
    GetFMUstate,
    SetFMUstate,
    FreeFMUstate,
    SerializedFMUstateSize,
    SerializeFMUstate,
    DeSerializeFMUstate,
    GetDirectionalDerivative,
    SetRealInputDerivatives,
    GetRealOutputDerivatives,
    DoStep,
    CancelStep,
    GetStatus,
    GetRealStatus,
    GetIntegerStatus,
    GetBooleanStatus,
    GetStringStatus,
    /// Any Model Exchange function (this runtime is co-simulation only).
    ModelExchange(&'static str),
}

impl Func {
    /// The C function name.
    pub fn name(self) -> &'static str {
        use Func::*;
        match self {
            SetDebugLogging => "fmi2SetDebugLogging",
            FreeInstance => "fmi2FreeInstance",
            SetupExperiment => "fmi2SetupExperiment",
            EnterInitializationMode => "fmi2EnterInitializationMode",
            ExitInitializationMode => "fmi2ExitInitializationMode",
            Terminate => "fmi2Terminate",
            Reset => "fmi2Reset",
            GetReal => "fmi2GetReal",
            GetInteger => "fmi2GetInteger",
            GetBoolean => "fmi2GetBoolean",
            GetString => "fmi2GetString",
            SetReal => "fmi2SetReal",
            SetInteger => "fmi2SetInteger",
            SetBoolean => "fmi2SetBoolean",
            SetString => "fmi2SetString",
            GetFMUstate => "fmi2GetFMUstate",
            SetFMUstate => "fmi2SetFMUstate",
            FreeFMUstate => "fmi2FreeFMUstate",
            SerializedFMUstateSize => "fmi2SerializedFMUstateSize",
            SerializeFMUstate => "fmi2SerializeFMUstate",
            DeSerializeFMUstate => "fmi2DeSerializeFMUstate",
            GetDirectionalDerivative => "fmi2GetDirectionalDerivative",
            SetRealInputDerivatives => "fmi2SetRealInputDerivatives",
            GetRealOutputDerivatives => "fmi2GetRealOutputDerivatives",
            DoStep => "fmi2DoStep",
            CancelStep => "fmi2CancelStep",
            GetStatus => "fmi2GetStatus",
            GetRealStatus => "fmi2GetRealStatus",
            GetIntegerStatus => "fmi2GetIntegerStatus",
            GetBooleanStatus => "fmi2GetBooleanStatus",
            GetStringStatus => "fmi2GetStringStatus",
            ModelExchange(name) => name,
        }
    }

    /// The legality table: the states in which the function may be called
    /// (FMI 2.0 §4.2.4, co-simulation).
    pub fn allowed_in(self) -> u16 {
        use Func::*;
        let settable = INST | INIT | DONE | FAIL | CANC | TERM | ERR;
        match self {
            SetDebugLogging => INST | INIT | DONE | PROG | FAIL | CANC | TERM | ERR,
            FreeInstance | Reset => settable,
            SetupExperiment | EnterInitializationMode => INST,
            ExitInitializationMode => INIT,
            Terminate => DONE | FAIL,
            GetReal | GetInteger | GetBoolean | GetString => INIT | DONE | FAIL | CANC | TERM | ERR,
            SetReal | SetInteger | SetBoolean | SetString => INST | INIT | DONE,
            GetFMUstate
            | SetFMUstate
            | FreeFMUstate
            | SerializedFMUstateSize
            | SerializeFMUstate
            | DeSerializeFMUstate => settable,
            GetDirectionalDerivative => INIT | DONE | FAIL | CANC | TERM | ERR,
            SetRealInputDerivatives => INST | INIT | DONE,
            GetRealOutputDerivatives => DONE | FAIL | CANC | TERM | ERR,
            DoStep => DONE,
            CancelStep => PROG,
            GetStatus | GetRealStatus | GetIntegerStatus | GetBooleanStatus | GetStringStatus => {
                DONE | PROG | FAIL | TERM
            }
            ModelExchange(_) => 0,
        }
    }
}

/// The states in which variable `v` may be set (FMI 2.0 §4.2.4, footnotes of
/// the co-simulation table): in `instantiated` variables with initial exact or
/// approx (and inputs, which masters set there too), in `initializationMode`
/// those with initial exact and inputs, in `stepComplete` inputs and tunable
/// parameters; constants never.
pub fn settable_modes<M>(v: &VarDecl<M>) -> u16 {
    if v.variability == Variability::Constant {
        return 0;
    }
    let initial = v.effective_initial();
    let input = v.causality == Causality::Input;
    let mut m = 0;
    if input || matches!(initial, Some(Initial::Exact) | Some(Initial::Approx)) {
        m |= INST;
    }
    if input || initial == Some(Initial::Exact) {
        m |= INIT;
    }
    if input || (v.causality == Causality::Parameter && v.variability == Variability::Tunable) {
        m |= DONE;
    }
    m
}

/// The part of an instance that an FMU state captures.
#[derive(Clone)]
pub struct Runtime<M> {
    /// The model itself.
    pub model: M,
    /// State-machine state.
    pub mode: Mode,
    /// Current communication time.
    pub time: f64,
    /// `startTime` of `fmi2SetupExperiment`.
    pub start_time: f64,
    /// `stopTime`, when defined.
    pub stop_time: Option<f64>,
    /// `tolerance`, when defined.
    pub tolerance: Option<f64>,
    /// Time up to which the last step succeeded.
    pub last_successful_time: f64,
    /// Completed steps since initialization.
    pub steps: u64,
    /// Time and step count at the last change of the communication step
    /// size: while the master keeps `h`, the time is `base_time + n·h`
    /// (never an accumulated sum).
    pub base_time: f64,
    /// Step count at `base_time`.
    pub base_steps: u64,
    /// The communication step size since `base_time` (0 before the first step).
    pub step_size: f64,
    /// Values were set since the model last computed its outputs.
    pub dirty: bool,
}

/// A boxed FMU state handed to the master.
pub struct FmuState<M> {
    pub(crate) magic: u64,
    pub(crate) rt: Runtime<M>,
}

pub(crate) const INSTANCE_MAGIC: u64 = 0x5253_464d_5532_494e; // "RSFMU2IN"
pub(crate) const STATE_MAGIC: u64 = 0x5253_464d_5532_5354; // "RSFMU2ST"

/// One instance of model `M`.
pub struct Instance<M: Model> {
    pub(crate) magic: u64,
    pub(crate) decl: Declaration<M>,
    pub(crate) rt: Runtime<M>,
    /// The model right after instantiation (start values + resources), for `fmi2Reset`.
    pristine: M,
    callbacks: Fmi2CallbackFunctions,
    instance_name: CString,
    /// Per declared log category: are its messages passed to the logger?
    categories_on: [bool; LOG_CATEGORIES.len()],
    /// FMU states created by this instance and not yet freed; the master
    /// holds pointers to them, which we compare by address before any use.
    states: Vec<Box<FmuState<M>>>,
    /// Keeps the strings returned by `fmi2GetString` alive until the next call.
    string_buffer: Vec<CString>,
}

fn category_index(name: &str) -> Option<usize> {
    LOG_CATEGORIES.iter().position(|(n, _)| *n == name)
}

fn status_category(status: Status) -> &'static str {
    match status {
        Status::Ok | Status::Pending => "logEvents",
        Status::Warning => "logStatusWarning",
        Status::Discard => "logStatusDiscard",
        Status::Error => "logStatusError",
        Status::Fatal => "logStatusFatal",
    }
}

/// Outcome of a call that failed, before or after it changed anything.
pub(crate) enum Fail {
    /// The call was refused: nothing changed; `fmi2Error`.
    Rejected(String),
    /// The model failed while computing: the instance enters `error`.
    Failed(String),
}

type CallResult = Result<Status, Fail>;
type RealAccess<M> = fn(&mut M) -> &mut f64;

fn reject<T>(msg: String) -> Result<T, Fail> {
    Err(Fail::Rejected(msg))
}

impl<M: Model> Instance<M> {
    /// Creates an instance; logs and returns `None` on failure.
    pub(crate) fn new(
        decl: Declaration<M>,
        name: &str,
        callbacks: Fmi2CallbackFunctions,
        logging_on: bool,
        resource_dir: Option<std::path::PathBuf>,
    ) -> Result<Box<Self>, String> {
        let mut model = M::default();
        let ctx = InstanceContext {
            instance_name: name.to_string(),
            resource_dir,
        };
        model.instantiated(&ctx)?;
        let start = decl.info.default_experiment.start_time.unwrap_or(0.0);
        Ok(Box::new(Instance {
            magic: INSTANCE_MAGIC,
            decl,
            pristine: model.clone(),
            rt: Runtime {
                model,
                mode: Mode::Instantiated,
                time: start,
                start_time: start,
                stop_time: None,
                tolerance: None,
                last_successful_time: start,
                steps: 0,
                base_time: start,
                base_steps: 0,
                step_size: 0.0,
                dirty: true,
            },
            callbacks,
            instance_name: CString::new(name.replace('\0', "")).unwrap_or_default(),
            // Status categories always start on; the debug ones follow loggingOn.
            categories_on: std::array::from_fn(|i| {
                logging_on || LOG_CATEGORIES[i].0.starts_with("logStatus")
            }),
            states: Vec::new(),
            string_buffer: Vec::new(),
        }))
    }

    /// The current state-machine state.
    pub fn mode(&self) -> Mode {
        self.rt.mode
    }

    // ----------------------------------------------------------------- logging

    /// Logs through the master's logger if the category is switched on
    /// (status categories are on unless switched off by name; the debug
    /// categories `logEvents`/`logCalls` follow `loggingOn` and
    /// `fmi2SetDebugLogging`).
    pub(crate) fn log(&self, status: Status, category: &str, msg: &str) {
        let Some(logger) = self.callbacks.logger else {
            return;
        };
        if !self.category_on(category) {
            return;
        }
        crate::abi::log_raw(
            logger,
            self.callbacks.component_environment,
            &self.instance_name,
            status,
            category,
            msg,
        );
    }

    fn category_on(&self, category: &str) -> bool {
        category_index(category).is_some_and(|i| self.categories_on[i])
    }

    pub(crate) fn log_status(&self, status: Status, msg: &str) {
        self.log(status, status_category(status), msg);
    }

    /// The one entry guard: is `func` legal in the current state?
    pub(crate) fn guard(&self, func: Func) -> bool {
        if func.allowed_in() & (self.rt.mode as u16) != 0 {
            if self.category_on("logCalls") {
                self.log(
                    Status::Ok,
                    "logCalls",
                    &format!("{} (state {})", func.name(), self.rt.mode.name()),
                );
            }
            return true;
        }
        let why = match func {
            Func::ModelExchange(_) => " (this FMU implements co-simulation only)".to_string(),
            Func::CancelStep => {
                " (no asynchronous step is in progress: fmi2DoStep runs synchronously)".to_string()
            }
            _ => String::new(),
        };
        self.log_status(
            Status::Error,
            &format!(
                "{}: illegal call sequence: not allowed in state {}{}",
                func.name(),
                self.rt.mode.name(),
                why
            ),
        );
        false
    }

    /// The status funnel: logs failures, moves to `error` on a failed
    /// computation, keeps the state on a rejected call.
    pub(crate) fn finish(&mut self, func: Func, r: CallResult) -> Status {
        match r {
            Ok(s) => s,
            Err(Fail::Rejected(msg)) => {
                self.log_status(Status::Error, &format!("{}: {}", func.name(), msg));
                Status::Error
            }
            Err(Fail::Failed(msg)) => {
                self.log_status(Status::Error, &format!("{}: {}", func.name(), msg));
                self.rt.mode = Mode::Error;
                Status::Error
            }
        }
    }

    /// After a caught panic: the instance is unusable.
    pub(crate) fn fatal(&mut self, func: &str, msg: &str) {
        self.rt.mode = Mode::Fatal;
        self.log_status(
            Status::Fatal,
            &format!("{func}: internal error (panic): {msg}"),
        );
    }

    // ------------------------------------------------------------ life cycle

    pub(crate) fn set_debug_logging(&mut self, on: bool, categories: &[&str]) -> CallResult {
        let mut idx = Vec::with_capacity(categories.len());
        for c in categories {
            match category_index(c) {
                Some(i) => idx.push(i),
                None => {
                    let known: Vec<&str> = LOG_CATEGORIES.iter().map(|(n, _)| *n).collect();
                    return reject(format!(
                        "unknown log category '{c}' (declared: {})",
                        known.join(", ")
                    ));
                }
            }
        }
        // FMI 2.0 §2.1.5. The debug categories (logEvents, logCalls) follow
        // the call: all of them when none is named, otherwise exactly the
        // named ones ("only debug messages according to the categories
        // argument shall be output"). The status categories (warnings,
        // errors) stay on unless named with loggingOn = false: many masters
        // call fmi2SetDebugLogging(c, fmi2False, 0, NULL) right after
        // instantiation and would otherwise never learn why a call failed.
        for (i, (name, _)) in LOG_CATEGORIES.iter().enumerate() {
            let named = idx.contains(&i);
            if name.starts_with("logStatus") {
                if named {
                    self.categories_on[i] = on;
                }
            } else if idx.is_empty() {
                self.categories_on[i] = on;
            } else if on {
                self.categories_on[i] = named;
            } else if named {
                self.categories_on[i] = false;
            }
        }
        Ok(Status::Ok)
    }

    pub(crate) fn setup_experiment(
        &mut self,
        tol: Option<f64>,
        start: f64,
        stop: Option<f64>,
    ) -> CallResult {
        if !start.is_finite() {
            return reject(format!("startTime = {start} is not finite"));
        }
        if let Some(tol) = tol {
            if tol.is_nan() || tol <= 0.0 {
                return reject(format!("tolerance = {tol} must be > 0"));
            }
        }
        // stopTime may be +inf (Simulink does that); NaN or a stop before the start is refused.
        if let Some(stop) = stop {
            if stop.is_nan() || stop < start {
                return reject(format!(
                    "stopTime = {stop} must not be before startTime = {start}"
                ));
            }
        }
        self.rt.start_time = start;
        self.rt.time = start;
        self.rt.base_time = start;
        self.rt.last_successful_time = start;
        self.rt.stop_time = stop.filter(|s| s.is_finite());
        self.rt.tolerance = tol;
        Ok(Status::Ok)
    }

    pub(crate) fn enter_initialization_mode(&mut self) -> CallResult {
        self.rt.mode = Mode::InitializationMode;
        self.rt.dirty = true;
        self.log(
            Status::Ok,
            "logEvents",
            &format!("entered initialization mode at t = {}", self.rt.start_time),
        );
        Ok(Status::Ok)
    }

    fn refresh(&mut self) -> Result<(), Fail> {
        if !self.rt.dirty {
            return Ok(());
        }
        let r = if self.rt.mode == Mode::InitializationMode {
            self.rt.model.initialize(self.rt.start_time)
        } else {
            self.rt.model.update(self.rt.time)
        };
        r.map_err(Fail::Failed)?;
        self.rt.dirty = false;
        Ok(())
    }

    pub(crate) fn exit_initialization_mode(&mut self) -> CallResult {
        self.rt
            .model
            .initialize(self.rt.start_time)
            .map_err(Fail::Failed)?;
        self.rt.dirty = false;
        self.rt.mode = Mode::StepComplete;
        self.rt.time = self.rt.start_time;
        self.rt.last_successful_time = self.rt.start_time;
        self.rt.steps = 0;
        self.rt.base_time = self.rt.start_time;
        self.rt.base_steps = 0;
        self.rt.step_size = 0.0;
        self.log(Status::Ok, "logEvents", "exited initialization mode");
        Ok(Status::Ok)
    }

    pub(crate) fn terminate(&mut self) -> CallResult {
        self.rt.mode = Mode::Terminated;
        self.log(
            Status::Ok,
            "logEvents",
            &format!("terminated at t = {}", self.rt.time),
        );
        Ok(Status::Ok)
    }

    pub(crate) fn reset(&mut self) -> CallResult {
        let start = self.decl.info.default_experiment.start_time.unwrap_or(0.0);
        self.rt = Runtime {
            model: self.pristine.clone(),
            mode: Mode::Instantiated,
            time: start,
            start_time: start,
            stop_time: None,
            tolerance: None,
            last_successful_time: start,
            steps: 0,
            base_time: start,
            base_steps: 0,
            step_size: 0.0,
            dirty: true,
        };
        self.log(Status::Ok, "logEvents", "reset to the instantiated state");
        Ok(Status::Ok)
    }

    // ------------------------------------------------------------ get / set

    fn var(&self, ty: BaseType, vr: u32) -> Result<&VarDecl<M>, Fail> {
        match self.decl.lookup(ty, vr) {
            Some(v) => Ok(v),
            None => {
                let other = [
                    BaseType::Real,
                    BaseType::Integer,
                    BaseType::Boolean,
                    BaseType::String,
                ]
                .into_iter()
                .filter(|t| *t != ty)
                .find_map(|t| self.decl.lookup(t, vr).map(|v| (t, v)));
                let hint = match other {
                    Some((t, v)) => format!(" (vr {vr} is the {} variable '{}')", t.name(), v.name),
                    None => String::new(),
                };
                reject(format!("unknown {} value reference {vr}{hint}", ty.name()))
            }
        }
    }

    /// Why `v` cannot be set now, if it cannot (FMI 2.0 §4.2.4 footnotes).
    fn set_refusal(&self, v: &VarDecl<M>) -> Option<String> {
        let mode = self.rt.mode;
        if v.variability == Variability::Constant {
            return Some(format!("'{}' is a constant", v.name));
        }
        let ok = v.settable_in & (mode as u16) != 0;
        if ok {
            return None;
        }
        let what = match (v.causality, v.variability) {
            (Causality::Parameter, Variability::Fixed) => "a fixed parameter".to_string(),
            (c, _) => format!("a variable with causality {c}"),
        };
        Some(format!(
            "'{}' is {} and cannot be set in state {}",
            v.name,
            what,
            mode.name()
        ))
    }

    fn table_mismatch<T>(ty: BaseType, vr: u32) -> Result<T, Fail> {
        Err(Fail::Failed(format!(
            "internal error: {} value reference {vr} maps to a variable of another type",
            ty.name()
        )))
    }

    fn real_var(&self, vr: u32) -> Result<(&VarDecl<M>, RealAccess<M>), Fail> {
        let v = self.var(BaseType::Real, vr)?;
        match v.access {
            Access::Real(f) => Ok((v, f)),
            _ => Self::table_mismatch(BaseType::Real, vr),
        }
    }

    fn integer_var(&self, vr: u32) -> Result<fn(&mut M) -> &mut i32, Fail> {
        match self.var(BaseType::Integer, vr)?.access {
            Access::Integer(f) | Access::Enumeration(f, _) => Ok(f),
            _ => Self::table_mismatch(BaseType::Integer, vr),
        }
    }

    fn boolean_var(&self, vr: u32) -> Result<fn(&mut M) -> &mut bool, Fail> {
        match self.var(BaseType::Boolean, vr)?.access {
            Access::Boolean(f) => Ok(f),
            _ => Self::table_mismatch(BaseType::Boolean, vr),
        }
    }

    fn string_var(&self, vr: u32) -> Result<fn(&mut M) -> &mut String, Fail> {
        match self.var(BaseType::String, vr)?.access {
            Access::String(f) => Ok(f),
            _ => Self::table_mismatch(BaseType::String, vr),
        }
    }

    pub(crate) fn get_real(&mut self, vrs: &[u32], out: &mut [f64]) -> CallResult {
        self.refresh()?;
        for (vr, o) in vrs.iter().zip(out.iter_mut()) {
            let (_, f) = self.real_var(*vr)?;
            *o = *f(&mut self.rt.model);
        }
        Ok(Status::Ok)
    }

    pub(crate) fn get_integer(&mut self, vrs: &[u32], out: &mut [i32]) -> CallResult {
        self.refresh()?;
        for (vr, o) in vrs.iter().zip(out.iter_mut()) {
            let f = self.integer_var(*vr)?;
            *o = *f(&mut self.rt.model);
        }
        Ok(Status::Ok)
    }

    pub(crate) fn get_boolean(&mut self, vrs: &[u32], out: &mut [i32]) -> CallResult {
        self.refresh()?;
        for (vr, o) in vrs.iter().zip(out.iter_mut()) {
            let f = self.boolean_var(*vr)?;
            *o = i32::from(*f(&mut self.rt.model));
        }
        Ok(Status::Ok)
    }

    pub(crate) fn get_string(&mut self, vrs: &[u32], out: &mut [*const c_char]) -> CallResult {
        self.refresh()?;
        let mut buf = Vec::with_capacity(vrs.len());
        for vr in vrs {
            let f = self.string_var(*vr)?;
            buf.push(CString::new(f(&mut self.rt.model).replace('\0', "")).unwrap_or_default());
        }
        for (o, s) in out.iter_mut().zip(&buf) {
            *o = s.as_ptr();
        }
        self.string_buffer = buf;
        Ok(Status::Ok)
    }

    /// Checks every (vr, value) pair before anything is written, so a refused
    /// call leaves the instance unchanged.
    fn check_settable(
        &self,
        ty: BaseType,
        vrs: &[u32],
        check: impl Fn(&VarDecl<M>, usize) -> Option<String>,
    ) -> Result<bool, Fail> {
        // Whether the values set can change what a Get returns now: not when
        // only inputs are set between steps of a model without direct
        // feedthrough (its outputs then depend on the state alone).
        let mut stale = self.rt.mode != Mode::StepComplete || self.decl.info.direct_feedthrough;
        for (i, vr) in vrs.iter().enumerate() {
            let v = self.var(ty, *vr)?;
            if let Some(why) = self.set_refusal(v) {
                return reject(why);
            }
            if let Some(why) = check(v, i) {
                return reject(why);
            }
            stale |= v.causality != Causality::Input;
        }
        Ok(stale)
    }

    fn range_problem(v: &VarDecl<M>, x: f64) -> Option<String> {
        if v.min.is_some_and(|m| x < m) || v.max.is_some_and(|m| x > m) {
            return Some(format!(
                "value {x} for '{}' is outside [{}, {}]",
                v.name,
                v.min.unwrap_or(f64::NEG_INFINITY),
                v.max.unwrap_or(f64::INFINITY)
            ));
        }
        None
    }

    pub(crate) fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> CallResult {
        let stale = self.check_settable(BaseType::Real, vrs, |v, i| {
            let x = values[i];
            if !x.is_finite() {
                return Some(format!(
                    "value {x} for '{}' (vr {}) is not finite",
                    v.name, v.value_reference
                ));
            }
            Self::range_problem(v, x)
        })?;
        for (vr, x) in vrs.iter().zip(values) {
            if let Some(Access::Real(f)) = self.decl.lookup(BaseType::Real, *vr).map(|v| v.access) {
                *f(&mut self.rt.model) = *x;
            }
        }
        self.rt.dirty |= stale;
        Ok(Status::Ok)
    }

    pub(crate) fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> CallResult {
        let stale = self.check_settable(BaseType::Integer, vrs, |v, i| {
            let x = values[i];
            if let Access::Enumeration(_, ty) = v.access {
                let items = &self.decl.enumerations[ty].items;
                if !items.iter().any(|it| it.value == x) {
                    let legal: Vec<String> = items
                        .iter()
                        .map(|it| format!("{}={}", it.value, it.name))
                        .collect();
                    return Some(format!(
                        "value {x} for '{}' is not an item of its enumeration ({})",
                        v.name,
                        legal.join(", ")
                    ));
                }
            }
            Self::range_problem(v, f64::from(x))
        })?;
        for (vr, x) in vrs.iter().zip(values) {
            match self.decl.lookup(BaseType::Integer, *vr).map(|v| v.access) {
                Some(Access::Integer(f)) | Some(Access::Enumeration(f, _)) => {
                    *f(&mut self.rt.model) = *x
                }
                _ => {}
            }
        }
        self.rt.dirty |= stale;
        Ok(Status::Ok)
    }

    pub(crate) fn set_boolean(&mut self, vrs: &[u32], values: &[i32]) -> CallResult {
        let stale = self.check_settable(BaseType::Boolean, vrs, |_, _| None)?;
        for (vr, x) in vrs.iter().zip(values) {
            if let Some(Access::Boolean(f)) =
                self.decl.lookup(BaseType::Boolean, *vr).map(|v| v.access)
            {
                *f(&mut self.rt.model) = *x != 0;
            }
        }
        self.rt.dirty |= stale;
        Ok(Status::Ok)
    }

    pub(crate) fn set_string(&mut self, vrs: &[u32], values: &[Option<String>]) -> CallResult {
        let stale = self.check_settable(BaseType::String, vrs, |v, i| {
            values[i]
                .is_none()
                .then(|| format!("value for '{}' is NULL or not valid UTF-8", v.name))
        })?;
        for (vr, x) in vrs.iter().zip(values) {
            if let (Some(Access::String(f)), Some(s)) =
                (self.decl.lookup(BaseType::String, *vr).map(|v| v.access), x)
            {
                *f(&mut self.rt.model) = s.clone();
            }
        }
        self.rt.dirty |= stale;
        Ok(Status::Ok)
    }

    // ------------------------------------------------------------ stepping

    pub(crate) fn do_step(&mut self, t: f64, h: f64) -> CallResult {
        if h.is_nan() || h <= 0.0 || !h.is_finite() {
            return reject(format!(
                "communicationStepSize = {h} must be finite and > 0"
            ));
        }
        let now = self.rt.time;
        let tol = 1e-9 * now.abs().max(h).max(1e-3);
        if !t.is_finite() || (t - now).abs() > tol {
            return reject(format!(
                "expected currentCommunicationPoint = {now} (end of the last step) but was {t}"
            ));
        }
        if let Some(stop) = self.rt.stop_time {
            if t + h > stop + tol {
                return reject(format!(
                    "step to {} would pass stopTime = {stop} declared in fmi2SetupExperiment",
                    t + h
                ));
            }
        }
        // No refresh first: the step reads the inputs as they are and
        // recomputes the outputs, which leaves nothing stale.
        let before = self.rt.model.clone();
        match self.rt.model.do_step(t, h) {
            Ok(()) => {
                if h != self.rt.step_size {
                    self.rt.base_time = now;
                    self.rt.base_steps = self.rt.steps;
                    self.rt.step_size = h;
                }
                self.rt.steps += 1;
                self.rt.time = self.rt.base_time + (self.rt.steps - self.rt.base_steps) as f64 * h;
                self.rt.last_successful_time = self.rt.time;
                self.rt.dirty = false;
                Ok(Status::Ok)
            }
            Err(StepError::Discard(why)) => {
                self.rt.model = before;
                self.rt.last_successful_time = now;
                self.rt.mode = Mode::StepFailed;
                self.log_status(
                    Status::Discard,
                    &format!("fmi2DoStep: step from t = {t} with h = {h} discarded, state kept at t = {now}: {why}"),
                );
                Ok(Status::Discard)
            }
            Err(StepError::Error(why)) => {
                self.rt.model = before;
                Err(Fail::Failed(format!(
                    "step from t = {t} with h = {h} failed: {why}"
                )))
            }
        }
    }

    pub(crate) fn get_status(&self, kind: i32) -> Result<(Status, Status), Fail> {
        match kind {
            // The last step's status follows from the state: a discarded step
            // leaves stepFailed (and survives fmi2SetFMUstate consistently).
            0 => Ok((
                Status::Ok,
                if self.rt.mode == Mode::StepFailed {
                    Status::Discard
                } else {
                    Status::Ok
                },
            )),
            1 => Ok((Status::Discard, Status::Ok)),
            2 | 3 => reject(format!(
                "status kind {kind} is not a fmi2Status kind (use the typed getter)"
            )),
            _ => reject(format!("unknown status kind {kind}")),
        }
    }

    pub(crate) fn get_real_status(&self, kind: i32) -> Result<(Status, f64), Fail> {
        match kind {
            2 => Ok((Status::Ok, self.rt.last_successful_time)),
            0 | 1 | 3 => {
                self.log_status(
                    Status::Discard,
                    &format!("fmi2GetRealStatus: status kind {kind} has no Real value"),
                );
                Ok((Status::Discard, 0.0))
            }
            _ => reject(format!("unknown status kind {kind}")),
        }
    }

    pub(crate) fn get_boolean_status(&self, kind: i32) -> Result<(Status, bool), Fail> {
        match kind {
            // The slave never asks to end the simulation by itself.
            3 => Ok((Status::Ok, false)),
            0..=2 => {
                self.log_status(
                    Status::Discard,
                    &format!("fmi2GetBooleanStatus: status kind {kind} has no Boolean value"),
                );
                Ok((Status::Discard, false))
            }
            _ => reject(format!("unknown status kind {kind}")),
        }
    }

    pub(crate) fn get_other_status(&self, func: &str, kind: i32) -> Result<Status, Fail> {
        match kind {
            0..=3 => {
                self.log_status(Status::Discard, &format!("{func}: status kind {kind} has no value of this type (no asynchronous step pending)"));
                Ok(Status::Discard)
            }
            _ => reject(format!("unknown status kind {kind}")),
        }
    }

    // ------------------------------------------------------------ FMU states

    pub(crate) fn get_fmu_state(
        &mut self,
        reuse: Option<*mut FmuState<M>>,
    ) -> Result<*mut FmuState<M>, Fail> {
        if let Some(p) = reuse {
            let i = self.state_index(p)?;
            self.states[i].rt = self.rt.clone();
            return Ok(p);
        }
        Ok(self.adopt_state(self.rt.clone()))
    }

    fn adopt_state(&mut self, rt: Runtime<M>) -> *mut FmuState<M> {
        let mut b = Box::new(FmuState {
            magic: STATE_MAGIC,
            rt,
        });
        let p: *mut FmuState<M> = &mut *b;
        self.states.push(b);
        p
    }

    fn state_index(&self, p: *mut FmuState<M>) -> Result<usize, Fail> {
        if p.is_null() {
            return reject("FMUstate is NULL".to_string());
        }
        match self.states.iter().position(|b| std::ptr::eq(&**b, p)) {
            Some(i) if self.states[i].magic == STATE_MAGIC => Ok(i),
            _ => reject(format!(
                "FMUstate {p:?} was not created by this instance or was already freed"
            )),
        }
    }

    pub(crate) fn owned_state(&self, p: *mut FmuState<M>) -> Result<&FmuState<M>, Fail> {
        let i = self.state_index(p)?;
        Ok(&self.states[i])
    }

    pub(crate) fn set_fmu_state(&mut self, p: *mut FmuState<M>) -> CallResult {
        let rt = self.owned_state(p)?.rt.clone();
        self.rt = rt;
        Ok(Status::Ok)
    }

    pub(crate) fn free_fmu_state(&mut self, p: *mut FmuState<M>) -> CallResult {
        let i = self.state_index(p)?;
        self.states.swap_remove(i);
        Ok(Status::Ok)
    }

    pub(crate) fn serialize_state(&mut self, p: *mut FmuState<M>) -> Result<Vec<u8>, Fail> {
        let st = self.owned_state(p)?;
        let mut rt = st.rt.clone();
        Ok(crate::state::serialize(&self.decl, &mut rt))
    }

    pub(crate) fn deserialize_state(&mut self, bytes: &[u8]) -> Result<*mut FmuState<M>, Fail> {
        let rt = crate::state::deserialize(&self.decl, &self.rt, bytes)
            .map_err(|e| Fail::Rejected(format!("rejected serialized FMU state: {e}")))?;
        Ok(self.adopt_state(rt))
    }

    // ------------------------------------------------------------ derivatives

    pub(crate) fn directional_derivative(
        &mut self,
        unknowns: &[u32],
        knowns: &[u32],
        dv: &[f64],
        out: &mut [f64],
    ) -> CallResult {
        let mut known_access = Vec::with_capacity(knowns.len());
        for (vr, d) in knowns.iter().zip(dv) {
            let (v, f) = self.real_var(*vr)?;
            let is_state = self
                .decl
                .vars
                .iter()
                .any(|w| w.derivative_of.as_deref() == Some(v.name.as_str()));
            let ok = v.causality == Causality::Input
                || is_state
                || (self.rt.mode == Mode::InitializationMode
                    && v.effective_initial() == Some(Initial::Exact));
            if !ok {
                return reject(format!(
                    "'{}' (vr {vr}) is not a known (an input, a continuous state, or a variable with initial exact in initialization mode)",
                    v.name
                ));
            }
            if !d.is_finite() {
                return reject(format!("seed {d} for '{}' is not finite", v.name));
            }
            known_access.push(f);
        }
        let mut unknown_access = Vec::with_capacity(unknowns.len());
        for vr in unknowns {
            let (v, f) = self.real_var(*vr)?;
            if !matches!(
                v.causality,
                Causality::Output | Causality::CalculatedParameter | Causality::Local
            ) {
                return reject(format!(
                    "'{}' (vr {vr}) is not an unknown (output, calculated parameter or local)",
                    v.name
                ));
            }
            unknown_access.push(f);
        }
        self.refresh()?;
        // Exact, when the model knows every partial derivative asked for.
        let mut jacobian = Vec::with_capacity(unknowns.len() * knowns.len());
        'pairs: for u in unknowns {
            for k in knowns {
                match self.rt.model.partial_derivative(*u, *k) {
                    Some(j) => jacobian.push(j),
                    None => break 'pairs,
                }
            }
        }
        if jacobian.len() == unknowns.len() * knowns.len() {
            for (i, o) in out.iter_mut().enumerate() {
                *o = (0..knowns.len())
                    .map(|j| jacobian[i * knowns.len() + j] * dv[j])
                    .sum();
            }
            return Ok(Status::Ok);
        }
        let dv_max = dv.iter().fold(0.0_f64, |m, d| m.max(d.abs()));
        if dv_max == 0.0 {
            out.iter_mut().for_each(|o| *o = 0.0);
            return Ok(Status::Ok);
        }
        // The size of the knowns that are actually perturbed (a one-hot seed
        // must not take its step from an unrelated large known).
        let x_max = known_access
            .iter()
            .zip(dv)
            .filter(|(_, d)| **d != 0.0)
            .fold(0.0_f64, |m, (f, _)| m.max(f(&mut self.rt.model).abs()));
        // Central differences: step ~ cbrt(machine epsilon) relative to the knowns.
        let eps = 6e-6 * x_max.max(1.0) / dv_max;
        if !eps.is_finite() || eps == 0.0 {
            return reject(format!("no usable finite-difference step for seeds up to {dv_max:e} and knowns up to {x_max:e}"));
        }
        let init = self.rt.mode == Mode::InitializationMode;
        let (start, time) = (self.rt.start_time, self.rt.time);
        let eval = |sign: f64, base: &M| -> Result<Vec<f64>, Fail> {
            let mut m = base.clone();
            for (f, d) in known_access.iter().zip(dv) {
                *f(&mut m) += sign * eps * d;
            }
            let r = if init {
                m.initialize(start)
            } else {
                m.update(time)
            };
            r.map_err(|e| {
                Fail::Rejected(format!(
                    "model evaluation for the finite difference failed: {e}"
                ))
            })?;
            Ok(unknown_access.iter().map(|f| *f(&mut m)).collect())
        };
        let plus = eval(1.0, &self.rt.model)?;
        let minus = eval(-1.0, &self.rt.model)?;
        let mut result = Vec::with_capacity(out.len());
        for (p, m) in plus.iter().zip(&minus) {
            let d = (p - m) / (2.0 * eps);
            if !d.is_finite() {
                return reject(format!(
                    "the finite difference (step {eps:e}) gave {d}: the seeds or the values are out of range"
                ));
            }
            result.push(d);
        }
        out.copy_from_slice(&result);
        Ok(Status::Ok)
    }
}
