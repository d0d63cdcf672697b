//! The calling-sequence table of the FMI 2.0 standard for co-simulation
//! (FMI 2.0.4, §4.2.4 "State Machine of Calling Sequence from Master to
//! Slave"), typed in from the standard: which function may be called in which
//! state, and the footnotes on which variables fmi2SetXXX may set.
//! Deliberately independent of fmu-core's own table.

use crate::fmu::Var;
use model_description::{Causality, Initial, Variability};

// States, as bits. START is "start/end" (no instance).
pub const START: u16 = 1 << 0;
pub const INST: u16 = 1 << 1;
pub const INIT: u16 = 1 << 2;
pub const DONE: u16 = 1 << 3;
pub const PROG: u16 = 1 << 4;
pub const FAIL: u16 = 1 << 5;
pub const CANC: u16 = 1 << 6;
pub const TERM: u16 = 1 << 7;
pub const ERR: u16 = 1 << 8;
pub const FATAL_S: u16 = 1 << 9;
pub const NSTATES: usize = 10;
pub const ALL_STATES: u16 = (1 << NSTATES) - 1;

pub const STATE_NAMES: [&str; NSTATES] = [
    "start/end",
    "instantiated",
    "initializationMode",
    "stepComplete",
    "stepInProgress",
    "stepFailed",
    "stepCanceled",
    "terminated",
    "error",
    "fatal",
];

pub fn states_str(mask: u16) -> String {
    let v: Vec<&str> = (0..NSTATES)
        .filter(|i| mask & (1 << i) != 0)
        .map(|i| STATE_NAMES[i])
        .collect();
    format!("{{{}}}", v.join(", "))
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum F {
    GetTypesPlatform,
    GetVersion,
    SetDebugLogging,
    Instantiate,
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
}

impl F {
    pub const ALL: [F; 34] = [
        F::GetTypesPlatform,
        F::GetVersion,
        F::SetDebugLogging,
        F::Instantiate,
        F::FreeInstance,
        F::SetupExperiment,
        F::EnterInitializationMode,
        F::ExitInitializationMode,
        F::Terminate,
        F::Reset,
        F::GetReal,
        F::GetInteger,
        F::GetBoolean,
        F::GetString,
        F::SetReal,
        F::SetInteger,
        F::SetBoolean,
        F::SetString,
        F::GetFMUstate,
        F::SetFMUstate,
        F::FreeFMUstate,
        F::SerializedFMUstateSize,
        F::SerializeFMUstate,
        F::DeSerializeFMUstate,
        F::GetDirectionalDerivative,
        F::SetRealInputDerivatives,
        F::GetRealOutputDerivatives,
        F::DoStep,
        F::CancelStep,
        F::GetStatus,
        F::GetRealStatus,
        F::GetIntegerStatus,
        F::GetBooleanStatus,
        F::GetStringStatus,
    ];

    pub fn name(self) -> String {
        format!("fmi2{self:?}")
    }

    pub fn index(self) -> usize {
        self as usize
    }

    /// The table: the states in which the standard allows the call.
    pub fn allowed(self) -> u16 {
        use F::*;
        // Columns of the table, in order: start/end, instantiated,
        // initializationMode, stepComplete, stepInProgress, stepFailed,
        // stepCanceled, terminated, error, fatal.
        let every = ALL_STATES;
        let free_like = INST | INIT | DONE | FAIL | CANC | TERM | ERR;
        let getters = INIT | DONE | FAIL | CANC | TERM | ERR;
        match self {
            GetTypesPlatform | GetVersion => every,
            SetDebugLogging => INST | INIT | DONE | PROG | FAIL | CANC | TERM | ERR,
            Instantiate => START,
            FreeInstance => free_like,
            SetupExperiment => INST,
            EnterInitializationMode => INST,
            ExitInitializationMode => INIT,
            Terminate => DONE | FAIL,
            Reset => free_like,
            GetReal | GetInteger | GetBoolean | GetString => getters,
            // Per variable: see `settable`.
            SetReal | SetInteger | SetBoolean | SetString => INST | INIT | DONE,
            GetFMUstate
            | SetFMUstate
            | FreeFMUstate
            | SerializedFMUstateSize
            | SerializeFMUstate
            | DeSerializeFMUstate => free_like,
            GetDirectionalDerivative => getters,
            SetRealInputDerivatives => INST | INIT | DONE,
            GetRealOutputDerivatives => DONE | FAIL | CANC | TERM | ERR,
            DoStep => DONE,
            CancelStep => PROG,
            GetStatus | GetRealStatus | GetIntegerStatus | GetBooleanStatus | GetStringStatus => {
                DONE | PROG | FAIL | TERM
            }
        }
    }

    /// Statuses a legal call may return (fmi2Fatal never: it means the FMU
    /// broke; fmi2Pending only from an asynchronous fmi2DoStep).
    pub fn may_return(self, status: i32, async_ok: bool) -> bool {
        use crate::fmi::*;
        match status {
            OK | WARNING | ERROR => true,
            DISCARD => matches!(
                self,
                F::DoStep
                    | F::GetStatus
                    | F::GetRealStatus
                    | F::GetIntegerStatus
                    | F::GetBooleanStatus
                    | F::GetStringStatus
            ),
            PENDING => self == F::DoStep && async_ok,
            _ => false,
        }
    }
}

/// Footnotes of the fmi2SetXXX row: may `v` be set in state `s`?
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Settable {
    Yes,
    No,
    /// Inputs in `instantiated`: they have no `initial` attribute, so the
    /// letter of footnote 1 excludes them, but every master sets them there
    /// (FMI 3.0 made it explicit). Either answer is accepted.
    Either,
}

pub fn settable(v: &Var, s: u16) -> Settable {
    if v.variability == Variability::Constant {
        return Settable::No;
    }
    let input = v.causality == Causality::Input;
    let yes = |b: bool| if b { Settable::Yes } else { Settable::No };
    match s {
        // (1) variability != constant and initial = exact or approx
        INST => {
            if matches!(v.initial, Some(Initial::Exact) | Some(Initial::Approx)) {
                Settable::Yes
            } else if input {
                Settable::Either
            } else {
                Settable::No
            }
        }
        // (2) variability != constant and initial = exact, or causality = input
        INIT => yes(v.initial == Some(Initial::Exact) || input),
        // (3) causality = parameter and variability = tunable, or causality = input
        DONE => {
            yes(input
                || (v.causality == Causality::Parameter && v.variability == Variability::Tunable))
        }
        _ => Settable::No,
    }
}
