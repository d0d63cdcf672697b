//! `fuzz`: a seeded random sequence of FMI calls on one instance, checked
//! against the standard's calling-sequence table (see `table.rs`).
//!
//! The master tracks the set of states the instance may be in. A call that
//! the table forbids in a state must return fmi2Error and leave that state;
//! a legal call may return what the standard allows for that function, and
//! moves the state as the standard says (a legal call returning fmi2Error may
//! have moved the instance to `error`, or left it where it was, e.g. for an
//! argument the FMU rejected, so both stay possible until a later call tells
//! them apart).

use crate::fmi::*;
use crate::fmu::{Fmu, Ty, Var};
use crate::table::*;
use model_description::Causality;
use std::collections::VecDeque;
use std::ffi::{c_char, c_int, CStr, CString};
use std::time::Instant;

pub struct Rng(u64);

impl Rng {
    pub fn new(seed: u64) -> Rng {
        Rng(seed ^ 0x9e37_79b9_7f4a_7c15)
    }
    pub fn u64(&mut self) -> u64 {
        // splitmix64
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }
    pub fn below(&mut self, n: usize) -> usize {
        (((self.u64() >> 11) as u128 * n as u128) >> 53) as usize
    }
    pub fn unit(&mut self) -> f64 {
        (self.u64() >> 11) as f64 / (1u64 << 53) as f64
    }
    pub fn chance(&mut self, p: f64) -> bool {
        self.unit() < p
    }
    pub fn pick<'a, T>(&mut self, v: &'a [T]) -> &'a T {
        &v[self.below(v.len())]
    }
}

struct StateRec {
    ptr: FmuState,
    modes: u16,
    time: Option<f64>,
    start: Option<f64>,
}

struct Blob {
    bytes: Vec<c_char>,
    modes: u16,
    time: Option<f64>,
    start: Option<f64>,
}

/// What the master knows about a call beyond the table.
#[derive(Default)]
struct Facts {
    /// States in which the call is illegal although the function is allowed
    /// there (fmi2SetXXX footnotes: a variable that may not be set).
    illegal_in: u16,
    /// Invalid arguments (unknown value reference, wrong communication point,
    /// h <= 0, corrupted serialized state, unsupported capability): a legal
    /// call must not succeed.
    must_fail: bool,
    /// Valid arguments of a call that cannot fail in these states (e.g.
    /// fmi2FreeFMUstate(NULL), which the standard says is ignored).
    must_succeed_in: u16,
    /// fmi2SetFMUstate: the states the FMU state may have been captured in.
    captured: u16,
}

pub struct Stats {
    /// [function][state index or NSTATES = ambiguous][status 0..=6]
    pub counts: Vec<[[u64; 7]; NSTATES + 1]>,
    pub violations: Vec<String>,
    pub violation_count: u64,
    pub hash: u64,
    pub calls: u64,
}

pub struct Fuzz<'a> {
    api: &'a Api,
    fmu: &'a Fmu,
    rng: Rng,
    c: Component,
    env: Box<Env>,
    cbs: Box<CallbackFunctions>,
    cname: CString,
    cguid: CString,
    cres: CString,
    categories: Vec<CString>,
    strings: Vec<CString>,
    poss: u16,
    time: Option<f64>,
    start_time: Option<f64>,
    states: Vec<StateRec>,
    blobs: Vec<Blob>,
    can_state: bool,
    can_serialize: bool,
    async_ok: bool,
    step: f64,
    vars: [Vec<Var>; 4],
    inputs: Vec<u32>,
    outputs: Vec<u32>,
    ring: VecDeque<String>,
    trace: bool,
    pub stats: Stats,
}

const WEIGHTS: [(F, u32); 34] = [
    (F::GetTypesPlatform, 1),
    (F::GetVersion, 1),
    (F::SetDebugLogging, 2),
    (F::Instantiate, 1),
    (F::FreeInstance, 1),
    (F::SetupExperiment, 4),
    (F::EnterInitializationMode, 6),
    (F::ExitInitializationMode, 6),
    (F::Terminate, 2),
    (F::Reset, 2),
    (F::GetReal, 8),
    (F::GetInteger, 4),
    (F::GetBoolean, 4),
    (F::GetString, 4),
    (F::SetReal, 8),
    (F::SetInteger, 4),
    (F::SetBoolean, 4),
    (F::SetString, 4),
    (F::GetFMUstate, 4),
    (F::SetFMUstate, 4),
    (F::FreeFMUstate, 4),
    (F::SerializedFMUstateSize, 2),
    (F::SerializeFMUstate, 3),
    (F::DeSerializeFMUstate, 3),
    (F::GetDirectionalDerivative, 3),
    (F::SetRealInputDerivatives, 2),
    (F::GetRealOutputDerivatives, 2),
    (F::DoStep, 30),
    (F::CancelStep, 1),
    (F::GetStatus, 2),
    (F::GetRealStatus, 3),
    (F::GetIntegerStatus, 1),
    (F::GetBooleanStatus, 1),
    (F::GetStringStatus, 1),
];

fn single(mask: u16) -> usize {
    if mask.count_ones() == 1 {
        mask.trailing_zeros() as usize
    } else {
        NSTATES
    }
}

impl<'a> Fuzz<'a> {
    pub fn new(api: &'a Api, fmu: &'a Fmu, seed: u64, trace: bool) -> Fuzz<'a> {
        let env = Env::new("fuzz", fmu.categories(), 64);
        let cbs = Box::new(env.callbacks());
        let cs = fmu.md.co_simulation.clone().unwrap();
        let mut vars: [Vec<Var>; 4] = Default::default();
        for (i, ty) in Ty::ALL.iter().enumerate() {
            vars[i] = fmu.vars_of(*ty).cloned().collect();
        }
        let inputs = vars[0]
            .iter()
            .filter(|v| v.causality == Causality::Input)
            .map(|v| v.vr)
            .collect();
        let outputs = vars[0]
            .iter()
            .filter(|v| v.causality == Causality::Output)
            .map(|v| v.vr)
            .collect();
        let mut strings: Vec<CString> = ["", "abc", "%s%s%n%x", "äöü ∑", "file:///nonexistent"]
            .iter()
            .map(|s| CString::new(*s).unwrap())
            .collect();
        strings.push(CString::new("x".repeat(10_000)).unwrap());
        for v in &vars[3] {
            if let Some(crate::fmu::Value::String(s)) = &v.start {
                strings.push(CString::new(s.as_str()).unwrap());
            }
        }
        let mut categories: Vec<CString> = fmu
            .categories()
            .iter()
            .map(|s| CString::new(s.as_str()).unwrap())
            .collect();
        categories.push(CString::new("noSuchCategory").unwrap());
        Fuzz {
            api,
            fmu,
            rng: Rng::new(seed),
            c: std::ptr::null_mut(),
            env,
            cbs,
            cname: CString::new("fuzz").unwrap(),
            cguid: CString::new(fmu.md.guid.as_str()).unwrap(),
            cres: CString::new(fmu.resource_uri.as_str()).unwrap(),
            categories,
            strings,
            poss: START,
            time: None,
            start_time: Some(fmu.default_start_time()),
            states: Vec::new(),
            blobs: Vec::new(),
            can_state: cs.can_get_and_set_fmu_state,
            can_serialize: cs.can_serialize_fmu_state,
            async_ok: cs.can_run_asynchronuously,
            step: fmu.step_size(),
            vars,
            inputs,
            outputs,
            ring: VecDeque::with_capacity(32),
            trace,
            stats: Stats {
                counts: vec![[[0; 7]; NSTATES + 1]; F::ALL.len()],
                violations: Vec::new(),
                violation_count: 0,
                hash: 0xcbf2_9ce4_8422_2325,
                calls: 0,
            },
        }
    }

    // ------------------------------------------------------------ checking

    fn violation(&mut self, msg: String) {
        self.stats.violation_count += 1;
        if self.stats.violations.len() < 20 {
            let recent: Vec<String> = self.ring.iter().cloned().collect();
            self.stats.violations.push(format!(
                "call #{}: {msg}\n    last calls (oldest first):\n      {}",
                self.stats.calls,
                recent.join("\n      ")
            ));
        }
    }

    /// Checks `st` against the table and the facts, moves the tracked state.
    /// Returns true if the call took effect (it was legal and succeeded).
    fn record(&mut self, f: F, st: Status, desc: String, facts: Facts) -> bool {
        self.stats.calls += 1;
        let label = single(self.poss);
        self.stats.counts[f.index()][label][st.clamp(0, 6) as usize] += 1;
        self.stats.hash = (self.stats.hash ^ (f.index() as u64 * 8 + st.clamp(0, 7) as u64))
            .wrapping_mul(0x0100_0000_01b3);
        let line = format!(
            "#{} {desc} -> {} [in {}]",
            self.stats.calls,
            status_name(st),
            states_str(self.poss)
        );
        if self.trace {
            eprintln!("{line}");
            for m in self.env.since_mark() {
                eprintln!("      log [{}] {}", status_name(m.status), m.text);
            }
            self.env.mark();
        }
        if self.ring.len() == 24 {
            self.ring.pop_front();
        }
        self.ring.push_back(line);

        let before = self.poss;
        let mut next = 0u16;
        let mut took_effect = false;
        let mut reasons = Vec::new();
        for (i, state_name) in STATE_NAMES.iter().enumerate() {
            let s = 1u16 << i;
            if before & s == 0 {
                continue;
            }
            let legal = f.allowed() & s != 0 && facts.illegal_in & s == 0;
            if !legal {
                if st == ERROR {
                    next |= s;
                } else {
                    reasons.push(format!(
                        "illegal in {} (expected fmi2Error, state unchanged)",
                        state_name
                    ));
                }
                continue;
            }
            if !f.may_return(st, self.async_ok) {
                reasons.push(format!("{} may not return {}", f.name(), status_name(st)));
                continue;
            }
            if facts.must_fail && (st == OK || st == WARNING) {
                reasons.push("invalid arguments accepted".into());
                continue;
            }
            if facts.must_succeed_in & s != 0 && st != OK && st != WARNING {
                reasons.push(format!("valid call failed in {}", state_name));
                continue;
            }
            next |= match st {
                ERROR => s | ERR,
                DISCARD if f == F::DoStep => FAIL,
                DISCARD => s,
                PENDING => PROG,
                _ => {
                    took_effect = true;
                    match f {
                        F::SetupExperiment => INST,
                        F::EnterInitializationMode => INIT,
                        F::ExitInitializationMode | F::DoStep => DONE,
                        F::Terminate => TERM,
                        F::Reset => INST,
                        F::SetFMUstate => facts.captured,
                        F::FreeInstance => START,
                        _ => s,
                    }
                }
            };
        }
        if st == FATAL {
            self.violation(format!(
                "{desc} returned fmi2Fatal in {}",
                states_str(before)
            ));
            self.poss = FATAL_S;
            return false;
        }
        if next == 0 {
            self.violation(format!(
                "{desc} returned {} in possible states {}: {}",
                status_name(st),
                states_str(before),
                reasons.join("; ")
            ));
            // Recover: whatever a legal interpretation gives.
            let legal_states = before & f.allowed() & !facts.illegal_in;
            next = if legal_states == 0 {
                before
            } else {
                before | ERR
            };
        }
        self.poss = next;
        // A DoStep Discard "took effect" for the FMU-state side (stepFailed).
        took_effect || (f == F::DoStep && st == DISCARD && next == FAIL)
    }

    // ------------------------------------------------------------ arguments

    fn vrs(&mut self, ty: Ty, n_max: usize) -> (Vec<u32>, bool) {
        let n = if self.rng.chance(0.05) {
            0
        } else {
            1 + self.rng.below(n_max)
        };
        let vars = &self.vars[ty as usize];
        let mut out = Vec::with_capacity(n);
        let mut unknown = false;
        for _ in 0..n {
            let r = self.rng.unit();
            if !vars.is_empty() && r < 0.9 {
                out.push(vars[self.rng.below(vars.len())].vr);
            } else {
                let vr = if r < 0.95 {
                    self.fmu.unknown_vr(ty) + self.rng.below(1000) as u32
                } else {
                    u32::MAX - self.rng.below(3) as u32
                };
                if vars.iter().all(|v| v.vr != vr) {
                    unknown = true;
                }
                out.push(vr);
            }
        }
        (out, unknown)
    }

    fn var(&self, ty: Ty, vr: u32) -> Option<&Var> {
        self.vars[ty as usize].iter().find(|v| v.vr == vr)
    }

    fn real_value(&mut self, v: Option<&Var>) -> f64 {
        let start = match v.and_then(|v| v.start.clone()) {
            Some(crate::fmu::Value::Real(x)) => x,
            _ => 0.0,
        };
        let input = v.is_some_and(|v| v.causality == Causality::Input);
        let r = self.rng.unit();
        if r < 0.45 {
            start
        } else if r < 0.7 {
            start * (0.5 + self.rng.unit() * 1.5)
        } else if r < 0.8 {
            (self.rng.unit() - 0.5) * 2000.0
        } else {
            let mut specials = vec![
                f64::NAN,
                f64::INFINITY,
                f64::NEG_INFINITY,
                1e308,
                -1e308,
                0.0,
                -0.0,
                -1.0,
            ];
            if input {
                specials.extend([f64::MIN_POSITIVE, 5e-324]);
            }
            if let Some(v) = v {
                specials.extend(
                    v.min
                        .iter()
                        .chain(v.max.iter())
                        .flat_map(|m| [*m, m - 1.0, m + 1.0]),
                );
            }
            *self.rng.pick(&specials)
        }
    }

    fn int_value(&mut self, v: Option<&Var>) -> c_int {
        let start = match v.and_then(|v| v.start.clone()) {
            Some(crate::fmu::Value::Integer(x)) => x,
            _ => 0,
        };
        let mut c = vec![start, start, start, 0, 1, 2, 3, -1, i32::MAX, i32::MIN];
        if let Some(v) = v {
            c.extend(
                v.min
                    .iter()
                    .chain(v.max.iter())
                    .flat_map(|m| [*m as i32, *m as i32 - 1, *m as i32 + 1]),
            );
        }
        *self.rng.pick(&c)
    }

    fn known(&self, ty: Ty, vrs: &[u32]) -> Vec<Var> {
        vrs.iter()
            .filter_map(|vr| self.var(ty, *vr).cloned())
            .collect()
    }

    /// The states in which setting these variables is illegal (footnotes).
    fn set_illegal_in(&self, known: &[Var]) -> u16 {
        let mut m = 0;
        for s in [INST, INIT, DONE] {
            if known.iter().any(|v| settable(v, s) == Settable::No) {
                m |= s;
            }
        }
        m
    }

    // ------------------------------------------------------------ calls

    fn choose(&mut self) -> F {
        if self.poss == START {
            return F::Instantiate;
        }
        let guided = self.rng.chance(0.6);
        let total: u32 = WEIGHTS
            .iter()
            .filter(|(f, _)| !guided || f.allowed() & self.poss != 0)
            .map(|(_, w)| w)
            .sum();
        let mut r = self.rng.below(total as usize) as u32;
        for (f, w) in WEIGHTS {
            if guided && f.allowed() & self.poss == 0 {
                continue;
            }
            if r < w {
                return f;
            }
            r -= w;
        }
        F::GetReal
    }

    pub fn one(&mut self) {
        // Tell `s` from `error` after a legal call returned fmi2Error: a call
        // legal in `s` but not in `error` (with valid arguments).
        if self.poss.count_ones() == 2 && self.poss & ERR != 0 && self.rng.chance(0.5) {
            let s = self.poss & !ERR;
            unsafe {
                if s & (DONE | FAIL | TERM) != 0 {
                    let mut v: Status = -1;
                    let st = (self.api.get_status)(self.c, DO_STEP_STATUS, &mut v);
                    self.record(
                        F::GetStatus,
                        st,
                        "probe fmi2GetStatus(fmi2DoStepStatus)".into(),
                        Facts::default(),
                    );
                    return;
                }
                if s == INST {
                    if let Some(t0) = self.start_time {
                        let st = (self.api.setup_experiment)(self.c, 0, 0.0, t0, 0, 0.0);
                        self.record(
                            F::SetupExperiment,
                            st,
                            format!("probe fmi2SetupExperiment(0, 0, {t0}, 0, 0)"),
                            Facts::default(),
                        );
                        return;
                    }
                }
            }
        }
        let f = self.choose();
        unsafe { self.call(f) }
    }

    unsafe fn call(&mut self, f: F) {
        let api = self.api;
        let c = self.c;
        match f {
            F::GetTypesPlatform | F::GetVersion => {
                let p = if f == F::GetTypesPlatform {
                    (api.get_types_platform)()
                } else {
                    (api.get_version)()
                };
                let want = if f == F::GetTypesPlatform {
                    "default"
                } else {
                    "2.0"
                };
                self.stats.calls += 1;
                let label = single(self.poss);
                self.stats.counts[f.index()][label][0] += 1;
                if p.is_null() || CStr::from_ptr(p).to_bytes() != want.as_bytes() {
                    self.violation(format!("{}() did not return \"{want}\"", f.name()));
                }
            }
            F::Instantiate => {
                let r = self.rng.unit();
                let (guid, ty, res, expect_ok, what) = if r < 0.05 {
                    (
                        CString::new("{not-the-guid}").unwrap(),
                        CO_SIMULATION,
                        Some(self.cres.clone()),
                        false,
                        "wrong GUID",
                    )
                } else if r < 0.1 && self.fmu.md.model_exchange.is_none() {
                    (
                        self.cguid.clone(),
                        MODEL_EXCHANGE,
                        Some(self.cres.clone()),
                        false,
                        "fmi2ModelExchange",
                    )
                } else if r < 0.13 {
                    (
                        self.cguid.clone(),
                        CO_SIMULATION,
                        None,
                        true,
                        "resources NULL",
                    )
                } else if r < 0.16 {
                    (
                        self.cguid.clone(),
                        CO_SIMULATION,
                        Some(CString::default()),
                        true,
                        "resources \"\"",
                    )
                } else {
                    (
                        self.cguid.clone(),
                        CO_SIMULATION,
                        Some(self.cres.clone()),
                        true,
                        "",
                    )
                };
                let logging = self.rng.chance(0.1) as c_int;
                let comp = (api.instantiate)(
                    self.cname.as_ptr(),
                    ty,
                    guid.as_ptr(),
                    res.as_ref().map_or(std::ptr::null(), |s| s.as_ptr()),
                    &*self.cbs,
                    self.rng.chance(0.5) as c_int,
                    logging,
                );
                self.stats.calls += 1;
                self.stats.counts[f.index()][0][if comp.is_null() { 3 } else { 0 }] += 1;
                let line = format!(
                    "#{} fmi2Instantiate({what}, loggingOn={logging}) -> {comp:p}",
                    self.stats.calls
                );
                if self.trace {
                    eprintln!("{line}");
                }
                if self.ring.len() == 24 {
                    self.ring.pop_front();
                }
                self.ring.push_back(line);
                if comp.is_null() == expect_ok {
                    self.violation(format!("fmi2Instantiate({what}) returned {comp:p}"));
                }
                if !comp.is_null() {
                    if expect_ok && self.poss == START {
                        self.c = comp;
                        self.poss = INST;
                        self.time = None;
                        self.start_time = Some(self.fmu.default_start_time());
                    } else {
                        (api.free_instance)(comp);
                    }
                }
            }
            F::FreeInstance => {
                if self.poss & !f.allowed() != 0 || !self.rng.chance(0.02) {
                    return; // never free where the standard forbids it; and rarely
                }
                (api.free_instance)(c);
                self.record(f, OK, "fmi2FreeInstance".into(), Facts::default());
                self.c = std::ptr::null_mut();
                self.poss = START;
                self.states.clear();
            }
            F::SetDebugLogging => {
                let on = self.rng.chance(0.15) as c_int;
                let n = if self.rng.chance(0.4) {
                    0
                } else {
                    1 + self.rng.below(3)
                };
                let cats: Vec<*const c_char> = (0..n)
                    .map(|_| self.rng.pick(&self.categories).as_ptr())
                    .collect();
                let st = (api.set_debug_logging)(
                    c,
                    on,
                    n,
                    if n == 0 {
                        std::ptr::null()
                    } else {
                        cats.as_ptr()
                    },
                );
                self.record(
                    f,
                    st,
                    format!("fmi2SetDebugLogging({on}, {n} categories)"),
                    Facts::default(),
                );
            }
            F::SetupExperiment => {
                let tol_def = self.rng.chance(0.3) as c_int;
                let tol = *self.rng.pick(&[1e-6, 1e-4, 0.0, -1.0, f64::NAN]);
                let start = if self.rng.chance(0.8) {
                    self.fmu.default_start_time()
                } else {
                    *self
                        .rng
                        .pick(&[1.0, -3.5, 100.0, 1e6, f64::NAN, f64::INFINITY])
                };
                let stop_def = self.rng.chance(0.1) as c_int;
                let stop = *self.rng.pick(&[
                    start + 1.0,
                    start + 1000.0,
                    start - 1.0,
                    f64::INFINITY,
                    f64::NAN,
                ]);
                let st = (api.setup_experiment)(c, tol_def, tol, start, stop_def, stop);
                if self.record(
                    f,
                    st,
                    format!("fmi2SetupExperiment({tol_def}, {tol}, {start}, {stop_def}, {stop})"),
                    Facts::default(),
                ) {
                    self.start_time = Some(start);
                }
            }
            F::EnterInitializationMode => {
                let st = (api.enter_initialization_mode)(c);
                self.record(
                    f,
                    st,
                    "fmi2EnterInitializationMode".into(),
                    Facts::default(),
                );
            }
            F::ExitInitializationMode => {
                let st = (api.exit_initialization_mode)(c);
                if self.record(f, st, "fmi2ExitInitializationMode".into(), Facts::default()) {
                    self.time = self.start_time;
                }
            }
            F::Terminate => {
                if !self.rng.chance(0.3) {
                    return;
                }
                let st = (api.terminate)(c);
                self.record(f, st, "fmi2Terminate".into(), Facts::default());
            }
            F::Reset => {
                if self.poss != TERM && !self.rng.chance(0.3) {
                    return;
                }
                let st = (api.reset)(c);
                if self.record(f, st, "fmi2Reset".into(), Facts::default()) {
                    self.time = None;
                    self.start_time = Some(self.fmu.default_start_time());
                }
            }
            F::GetReal | F::GetInteger | F::GetBoolean | F::GetString => {
                let ty = match f {
                    F::GetReal => Ty::Real,
                    F::GetInteger => Ty::Integer,
                    F::GetBoolean => Ty::Boolean,
                    _ => Ty::String,
                };
                let (vrs, unknown) = self.vrs(ty, 6);
                let n = vrs.len();
                let st = match ty {
                    Ty::Real => {
                        let mut v = vec![0.0f64; n.max(1)];
                        (api.get_real)(c, vrs.as_ptr(), n, v.as_mut_ptr())
                    }
                    Ty::Integer => {
                        let mut v = vec![0; n.max(1)];
                        (api.get_integer)(c, vrs.as_ptr(), n, v.as_mut_ptr())
                    }
                    Ty::Boolean => {
                        let mut v = vec![0; n.max(1)];
                        (api.get_boolean)(c, vrs.as_ptr(), n, v.as_mut_ptr())
                    }
                    Ty::String => {
                        let mut v: Vec<*const c_char> = vec![std::ptr::null(); n.max(1)];
                        let st = (api.get_string)(c, vrs.as_ptr(), n, v.as_mut_ptr());
                        if st == OK || st == WARNING {
                            for p in &v[..n] {
                                if p.is_null() {
                                    self.violation(format!(
                                        "fmi2GetString({vrs:?}) returned OK with a NULL string"
                                    ));
                                } else {
                                    let _ = CStr::from_ptr(*p).to_bytes().len();
                                }
                            }
                        }
                        st
                    }
                };
                let facts = Facts {
                    must_fail: unknown,
                    ..Default::default()
                };
                self.record(f, st, format!("{}({vrs:?})", f.name()), facts);
            }
            F::SetReal | F::SetInteger | F::SetBoolean | F::SetString => {
                let ty = match f {
                    F::SetReal => Ty::Real,
                    F::SetInteger => Ty::Integer,
                    F::SetBoolean => Ty::Boolean,
                    _ => Ty::String,
                };
                let (vrs, unknown) = self.vrs(ty, 4);
                let known = self.known(ty, &vrs);
                let n = vrs.len();
                let (st, vals) = match ty {
                    Ty::Real => {
                        let v: Vec<f64> = vrs
                            .iter()
                            .map(|vr| {
                                let var = self.var(ty, *vr).cloned();
                                self.real_value(var.as_ref())
                            })
                            .collect();
                        (
                            (api.set_real)(c, vrs.as_ptr(), n, v.as_ptr()),
                            format!("{v:?}"),
                        )
                    }
                    Ty::Integer => {
                        let v: Vec<c_int> = vrs
                            .iter()
                            .map(|vr| {
                                let var = self.var(ty, *vr).cloned();
                                self.int_value(var.as_ref())
                            })
                            .collect();
                        (
                            (api.set_integer)(c, vrs.as_ptr(), n, v.as_ptr()),
                            format!("{v:?}"),
                        )
                    }
                    Ty::Boolean => {
                        let v: Vec<c_int> = vrs
                            .iter()
                            .map(|_| *self.rng.pick(&[0, 1, 0, 1, 2, -1]))
                            .collect();
                        (
                            (api.set_boolean)(c, vrs.as_ptr(), n, v.as_ptr()),
                            format!("{v:?}"),
                        )
                    }
                    Ty::String => {
                        let idx: Vec<usize> = vrs
                            .iter()
                            .map(|_| self.rng.below(self.strings.len()))
                            .collect();
                        let v: Vec<*const c_char> =
                            idx.iter().map(|i| self.strings[*i].as_ptr()).collect();
                        (
                            (api.set_string)(c, vrs.as_ptr(), n, v.as_ptr()),
                            format!("strings {idx:?}"),
                        )
                    }
                };
                let facts = Facts {
                    illegal_in: self.set_illegal_in(&known),
                    must_fail: unknown,
                    ..Default::default()
                };
                self.record(f, st, format!("{}({vrs:?}, {vals})", f.name()), facts);
            }
            F::GetFMUstate => {
                let overwrite =
                    !self.states.is_empty() && (self.states.len() >= 8 || self.rng.chance(0.3));
                let idx = if overwrite {
                    self.rng.below(self.states.len())
                } else {
                    0
                };
                let mut p: FmuState = if overwrite {
                    self.states[idx].ptr
                } else {
                    std::ptr::null_mut()
                };
                let st = (api.get_fmu_state)(c, &mut p);
                let facts = Facts {
                    must_fail: !self.can_state,
                    must_succeed_in: if self.can_state {
                        f.allowed() & !ERR
                    } else {
                        0
                    },
                    ..Default::default()
                };
                let before = self.poss;
                let desc = format!(
                    "fmi2GetFMUstate({}) -> {p:p}",
                    if overwrite { "overwrite" } else { "NULL" }
                );
                if self.record(f, st, desc, facts) {
                    if p.is_null() {
                        self.violation("fmi2GetFMUstate returned OK and a NULL state".into());
                    } else if overwrite {
                        self.states[idx] = StateRec {
                            ptr: p,
                            modes: before & f.allowed(),
                            time: self.time,
                            start: self.start_time,
                        };
                    } else {
                        self.states.push(StateRec {
                            ptr: p,
                            modes: before & f.allowed(),
                            time: self.time,
                            start: self.start_time,
                        });
                    }
                }
            }
            F::SetFMUstate => {
                let real = !self.states.is_empty() && self.rng.chance(0.95);
                let idx = if real {
                    self.rng.below(self.states.len())
                } else {
                    0
                };
                let p = if real {
                    self.states[idx].ptr
                } else {
                    std::ptr::null_mut()
                };
                let facts = Facts {
                    must_fail: !real || !self.can_state,
                    captured: if real { self.states[idx].modes } else { 0 },
                    ..Default::default()
                };
                let st = (api.set_fmu_state)(c, p);
                if self.record(f, st, format!("fmi2SetFMUstate({p:p})"), facts) && real {
                    self.time = self.states[idx].time;
                    self.start_time = self.states[idx].start;
                }
            }
            F::FreeFMUstate => {
                let real = !self.states.is_empty() && self.rng.chance(0.9);
                let idx = if real {
                    self.rng.below(self.states.len())
                } else {
                    0
                };
                let mut p = if real {
                    self.states[idx].ptr
                } else {
                    std::ptr::null_mut()
                };
                let p0 = p;
                let st = (api.free_fmu_state)(c, &mut p);
                let facts = Facts {
                    // FMI 2.0: "If a null pointer is provided, the call is ignored."
                    must_succeed_in: if real || !self.can_state {
                        0
                    } else {
                        f.allowed() & !ERR
                    },
                    must_fail: !self.can_state,
                    ..Default::default()
                };
                if self.record(f, st, format!("fmi2FreeFMUstate({p0:p})"), facts) && real {
                    if !p.is_null() {
                        self.violation("fmi2FreeFMUstate did not set the FMUstate to NULL".into());
                    }
                    self.states.swap_remove(idx);
                }
            }
            F::SerializedFMUstateSize | F::SerializeFMUstate => {
                let real = !self.states.is_empty() && self.rng.chance(0.95);
                let idx = if real {
                    self.rng.below(self.states.len())
                } else {
                    0
                };
                let p = if real {
                    self.states[idx].ptr
                } else {
                    std::ptr::null_mut()
                };
                let mut size = 0usize;
                let st = (api.serialized_fmu_state_size)(c, p, &mut size);
                let facts = Facts {
                    must_fail: !real || !self.can_serialize,
                    ..Default::default()
                };
                let ok = self.record(
                    F::SerializedFMUstateSize,
                    st,
                    format!("fmi2SerializedFMUstateSize({p:p})"),
                    facts,
                );
                if f == F::SerializeFMUstate {
                    let r = self.rng.unit();
                    let (len, too_small) = if !ok || size == 0 {
                        (64, true)
                    } else if r < 0.85 {
                        (size, false)
                    } else if r < 0.95 {
                        (size - 1, true)
                    } else {
                        (size + 16, false)
                    };
                    let mut buf = vec![0 as c_char; len];
                    let st = (api.serialize_fmu_state)(c, p, buf.as_mut_ptr(), len);
                    let facts = Facts {
                        must_fail: !real || !self.can_serialize || (too_small && ok),
                        ..Default::default()
                    };
                    let desc = format!(
                        "fmi2SerializeFMUstate({}, size {len} of {size})",
                        if real { "live" } else { "NULL" }
                    );
                    if self.record(f, st, desc, facts) && real && len == size {
                        let blob = Blob {
                            bytes: buf,
                            modes: self.states[idx].modes,
                            time: self.states[idx].time,
                            start: self.states[idx].start,
                        };
                        if self.blobs.len() < 6 {
                            self.blobs.push(blob);
                        } else {
                            let k = self.rng.below(6);
                            self.blobs[k] = blob;
                        }
                    }
                }
            }
            F::DeSerializeFMUstate => {
                let r = self.rng.unit();
                let (bytes, kind, valid): (Vec<c_char>, &str, Option<usize>) =
                    if self.blobs.is_empty() || r >= 0.9 {
                        let n = if self.rng.chance(0.3) {
                            0
                        } else {
                            self.rng.below(300)
                        };
                        (
                            (0..n).map(|_| self.rng.u64() as c_char).collect(),
                            "random",
                            None,
                        )
                    } else {
                        let k = self.rng.below(self.blobs.len());
                        let mut b = self.blobs[k].bytes.clone();
                        if r < 0.7 {
                            (b, "valid", Some(k))
                        } else if r < 0.8 {
                            let i = self.rng.below(b.len());
                            b[i] ^= (1 + self.rng.below(255)) as c_char;
                            (b, "one byte changed", None)
                        } else {
                            let n = self.rng.below(b.len());
                            b.truncate(n);
                            (b, "truncated", None)
                        }
                    };
                let mut p: FmuState = std::ptr::null_mut();
                let st = (api.de_serialize_fmu_state)(c, bytes.as_ptr(), bytes.len(), &mut p);
                let facts = Facts {
                    must_fail: valid.is_none() || !self.can_serialize,
                    ..Default::default()
                };
                let desc = format!(
                    "fmi2DeSerializeFMUstate({kind}, {} bytes) -> {p:p}",
                    bytes.len()
                );
                if self.record(f, st, desc, facts) {
                    if p.is_null() {
                        self.violation(
                            "fmi2DeSerializeFMUstate returned OK and a NULL state".into(),
                        );
                    } else {
                        let (modes, time, start) = match valid {
                            Some(k) => {
                                (self.blobs[k].modes, self.blobs[k].time, self.blobs[k].start)
                            }
                            None => (ALL_STATES & !START & !FATAL_S, None, None),
                        };
                        if self.states.len() >= 8 {
                            let mut old = self.states.swap_remove(0).ptr;
                            let st = (api.free_fmu_state)(c, &mut old);
                            self.record(
                                F::FreeFMUstate,
                                st,
                                "fmi2FreeFMUstate(live, to make room)".into(),
                                Facts::default(),
                            );
                        }
                        self.states.push(StateRec {
                            ptr: p,
                            modes,
                            time,
                            start,
                        });
                    }
                }
            }
            F::GetDirectionalDerivative => {
                let pick_from = |s: &mut Self, pref: &[u32]| -> Vec<u32> {
                    let n = s.rng.below(4);
                    (0..n)
                        .map(|_| {
                            if !pref.is_empty() && s.rng.chance(0.7) {
                                *s.rng.pick(pref)
                            } else {
                                s.vrs(Ty::Real, 1).0.first().copied().unwrap_or(7)
                            }
                        })
                        .collect()
                };
                let outputs = self.outputs.clone();
                let inputs = self.inputs.clone();
                let unk = pick_from(self, &outputs);
                let kn = pick_from(self, &inputs);
                let dv: Vec<f64> = kn
                    .iter()
                    .map(|_| *self.rng.pick(&[1.0, 0.0, -2.5, f64::NAN, 1e308]))
                    .collect();
                let mut out = vec![0.0; unk.len().max(1)];
                let st = (api.get_directional_derivative)(
                    c,
                    unk.as_ptr(),
                    unk.len(),
                    kn.as_ptr(),
                    kn.len(),
                    dv.as_ptr(),
                    out.as_mut_ptr(),
                );
                let unknown = unk
                    .iter()
                    .chain(&kn)
                    .any(|vr| self.var(Ty::Real, *vr).is_none());
                let facts = Facts {
                    must_fail: unknown
                        || !self
                            .fmu
                            .md
                            .co_simulation
                            .as_ref()
                            .unwrap()
                            .provides_directional_derivative,
                    ..Default::default()
                };
                self.record(
                    f,
                    st,
                    format!("fmi2GetDirectionalDerivative({unk:?}, {kn:?}, {dv:?})"),
                    facts,
                );
            }
            F::SetRealInputDerivatives | F::GetRealOutputDerivatives => {
                let pref = if f == F::SetRealInputDerivatives {
                    self.inputs.clone()
                } else {
                    self.outputs.clone()
                };
                let n = self.rng.below(3);
                let vrs: Vec<u32> = (0..n)
                    .map(|_| {
                        if !pref.is_empty() && self.rng.chance(0.8) {
                            *self.rng.pick(&pref)
                        } else {
                            self.fmu.unknown_vr(Ty::Real)
                        }
                    })
                    .collect();
                let order: Vec<c_int> = vrs
                    .iter()
                    .map(|_| *self.rng.pick(&[1, 1, 2, 0, -1, 99]))
                    .collect();
                let mut vals: Vec<f64> = vrs
                    .iter()
                    .map(|_| *self.rng.pick(&[0.0, 1.5, f64::NAN, -1e308]))
                    .collect();
                vals.push(0.0);
                let st = if f == F::SetRealInputDerivatives {
                    (api.set_real_input_derivatives)(
                        c,
                        vrs.as_ptr(),
                        n,
                        order.as_ptr(),
                        vals.as_ptr(),
                    )
                } else {
                    (api.get_real_output_derivatives)(
                        c,
                        vrs.as_ptr(),
                        n,
                        order.as_ptr(),
                        vals.as_mut_ptr(),
                    )
                };
                let unknown = vrs.iter().any(|vr| self.var(Ty::Real, *vr).is_none());
                let facts = Facts {
                    must_fail: unknown,
                    ..Default::default()
                };
                self.record(f, st, format!("{}({vrs:?}, {order:?})", f.name()), facts);
            }
            F::DoStep => {
                if self.time.is_none()
                    && self.poss & (DONE | FAIL | TERM) != 0
                    && self.rng.chance(0.9)
                {
                    return self.call(F::GetRealStatus);
                }
                let h0 = self.step;
                let r = self.rng.unit();
                let (h, bad_h) = if r < 0.7 {
                    (h0, false)
                } else if r < 0.85 {
                    (1e-4 + self.rng.unit() * 0.05, false)
                } else if r < 0.88 {
                    (0.1 + self.rng.unit(), false)
                } else {
                    (
                        *self
                            .rng
                            .pick(&[0.0, -h0, f64::NAN, f64::INFINITY, f64::NEG_INFINITY]),
                        true,
                    )
                };
                let r = self.rng.unit();
                let (t, bad_t) = match self.time {
                    Some(t) if r < 0.93 => (t, false),
                    Some(t) => {
                        let d = *self.rng.pick(&[0.5, -0.5, 100.0, -1e-3 - 1e-6 * t.abs()]);
                        let bad = *self.rng.pick(&[t + d, f64::NAN, f64::INFINITY, t + d]);
                        (bad, true)
                    }
                    None => (self.rng.unit() * 10.0, false),
                };
                let st = (api.do_step)(c, t, h, 0);
                let facts = Facts {
                    must_fail: bad_h || bad_t,
                    ..Default::default()
                };
                let ok = self.record(f, st, format!("fmi2DoStep({t:?}, {h:?})"), facts);
                if ok && st != DISCARD {
                    self.time = Some(t + h);
                }
            }
            F::CancelStep => {
                let st = (api.cancel_step)(c);
                self.record(f, st, "fmi2CancelStep".into(), Facts::default());
            }
            F::GetStatus
            | F::GetRealStatus
            | F::GetIntegerStatus
            | F::GetBooleanStatus
            | F::GetStringStatus => {
                let kind = if self.rng.chance(0.9) {
                    if f == F::GetRealStatus && self.rng.chance(0.5) {
                        LAST_SUCCESSFUL_TIME
                    } else {
                        self.rng.below(4) as c_int
                    }
                } else {
                    *self.rng.pick(&[-1, 4, 1000, i32::MIN])
                };
                let mut real = f64::NAN;
                let mut int: c_int = -7;
                let mut s: *const c_char = std::ptr::null();
                let st = match f {
                    F::GetStatus => (api.get_status)(c, kind, &mut int),
                    F::GetRealStatus => (api.get_real_status)(c, kind, &mut real),
                    F::GetIntegerStatus => (api.get_integer_status)(c, kind, &mut int),
                    F::GetBooleanStatus => (api.get_boolean_status)(c, kind, &mut int),
                    _ => (api.get_string_status)(c, kind, &mut s),
                };
                let facts = Facts {
                    must_fail: !(0..=3).contains(&kind),
                    ..Default::default()
                };
                let known_before = self.poss;
                let ok = self.record(f, st, format!("{}(kind {kind})", f.name()), facts);
                if ok && f == F::GetStatus && !(OK..=PENDING).contains(&int) {
                    self.violation(format!("fmi2GetStatus returned OK with value {int}"));
                }
                if ok && f == F::GetStringStatus && !s.is_null() {
                    let _ = CStr::from_ptr(s).to_bytes().len();
                }
                if ok
                    && f == F::GetRealStatus
                    && kind == LAST_SUCCESSFUL_TIME
                    && known_before & !(DONE) == 0
                    && self.poss == DONE
                {
                    match self.time {
                        None => self.time = Some(real),
                        Some(t) => {
                            let tol = 1e-9 * t.abs().max(1.0);
                            if (real - t).abs() > tol && !(real.is_nan() && t.is_nan()) {
                                self.violation(format!(
                                    "fmi2LastSuccessfulTime = {real}, expected {t} in stepComplete"
                                ));
                                self.time = Some(real);
                            }
                        }
                    }
                }
            }
        }
    }

    /// Frees what is left (if the instance is in a state that allows it).
    pub fn finish(&mut self) {
        if self.poss != START && self.poss & !F::FreeInstance.allowed() == 0 {
            unsafe { (self.api.free_instance)(self.c) };
            self.poss = START;
        }
    }

    pub fn env_problems(&self) -> Vec<String> {
        self.env.problems()
    }

    pub fn messages(&self) -> u64 {
        self.env.count()
    }
}

pub fn run(path: &str, calls: u64, seed: u64, trace: bool) -> i32 {
    let fmu = match Fmu::open(std::path::Path::new(path)) {
        Ok(f) => f,
        Err(e) => {
            println!("FAIL - open {path}: {e}");
            return 1;
        }
    };
    let api = match unsafe { Api::load(&fmu.lib_path) } {
        Ok(a) => a,
        Err(e) => {
            println!("FAIL - {e}");
            return 1;
        }
    };
    println!(
        "# fuzz {} ({}): {calls} calls, seed {seed}",
        fmu.md.model_name, fmu.lib_path
    );
    let t = Instant::now();
    let mut fz = Fuzz::new(&api, &fmu, seed, trace);
    while fz.stats.calls < calls {
        fz.one();
        if fz.poss == FATAL_S || fz.stats.violation_count >= 1000 {
            break;
        }
    }
    let fatal = fz.poss == FATAL_S;
    if !fatal {
        fz.finish();
    }
    let secs = t.elapsed().as_secs_f64();
    let st = &fz.stats;
    // Coverage report.
    println!(
        "# {} calls in {secs:.2} s ({:.0} calls/s), {} messages logged",
        st.calls,
        st.calls as f64 / secs,
        fz.messages()
    );
    let mut pairs = 0;
    let mut triples = 0;
    let mut state_calls = [0u64; NSTATES + 1];
    println!(
        "# calls per function and state (columns: {}; ?=ambiguous):",
        STATE_NAMES.join(", ")
    );
    for fi in F::ALL {
        let row = &st.counts[fi.index()];
        let cells: Vec<String> = (0..=NSTATES)
            .map(|s| row[s].iter().sum::<u64>().to_string())
            .collect();
        for (s, r) in row.iter().enumerate() {
            let n: u64 = r.iter().sum();
            state_calls[s] += n;
            if n > 0 && s < NSTATES {
                pairs += 1;
            }
            triples += r.iter().filter(|x| **x > 0).count();
        }
        let statuses: Vec<String> = (0..7)
            .filter_map(|k| {
                let n: u64 = row.iter().map(|r| r[k]).sum();
                (n > 0).then(|| format!("{}={n}", status_name(k as i32).trim_start_matches("fmi2")))
            })
            .collect();
        println!(
            "#   {:<30} {}   [{}]",
            fi.name(),
            cells.join(" "),
            statuses.join(" ")
        );
    }
    println!(
        "# calls per state: {}",
        (0..=NSTATES)
            .map(|s| format!(
                "{}={}",
                if s < NSTATES {
                    STATE_NAMES[s]
                } else {
                    "ambiguous"
                },
                state_calls[s]
            ))
            .collect::<Vec<_>>()
            .join(" ")
    );
    println!(
        "# (function, state) pairs covered: {pairs}; (function, state, status) triples: {triples}"
    );
    let reachable = [INST, INIT, DONE, FAIL, TERM];
    let missing: Vec<String> = F::ALL
        .iter()
        .filter(|f| **f != F::Instantiate)
        .flat_map(|f| reachable.iter().map(move |s| (*f, *s)))
        .filter(|(f, s)| st.counts[f.index()][single(*s)].iter().sum::<u64>() == 0)
        .map(|(f, s)| format!("{} in {}", f.name(), STATE_NAMES[single(s)]))
        .collect();
    println!(
        "# of the {} pairs in the states this FMU can reach for sure ({}), not covered: {}",
        33 * reachable.len(),
        reachable
            .iter()
            .map(|s| STATE_NAMES[single(*s)])
            .collect::<Vec<_>>()
            .join(", "),
        if missing.is_empty() {
            "none".to_string()
        } else {
            missing.join(", ")
        }
    );
    println!("# trace hash {:016x}", st.hash);
    let mut fail = false;
    for p in fz.env_problems() {
        println!("FAIL - logger: {p}");
        fail = true;
    }
    if let Some(r) = bad_env_report() {
        println!("FAIL - {r}");
        fail = true;
    }
    for v in &st.violations {
        println!("FAIL - {v}");
    }
    if st.violation_count > 0 {
        println!("# {} violations", st.violation_count);
        fail = true;
    }
    if fatal {
        println!("# stopped: the instance returned fmi2Fatal (not freed, library left loaded)");
        return 1;
    }
    let r = unsafe { api.close() };
    if r != 0 {
        println!("FAIL - dlclose returned {r}");
        fail = true;
    }
    if fail {
        println!(
            "# FAILED (reproduce with: fuzz {path} --calls {} --seed {seed} --trace)",
            st.calls
        );
        1
    } else {
        println!("# ok: no violations");
        0
    }
}
