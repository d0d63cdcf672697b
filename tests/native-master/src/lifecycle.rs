//! `lifecycle`: the whole life of an FMU as a C master drives it, errors
//! included. Every check prints one line; the exit code is 0 iff all pass.

use crate::fmi::*;
use crate::fmu::{Fmu, Ty, Value};
use crate::inst::{same_bits, Inst};
use model_description::{Causality, Initial, Variability};
use std::ffi::{c_char, CStr, CString};

pub struct Checks {
    pub passed: usize,
    pub failed: Vec<String>,
}

impl Checks {
    pub fn new() -> Checks {
        Checks {
            passed: 0,
            failed: Vec::new(),
        }
    }

    pub fn check(&mut self, name: &str, ok: bool, detail: impl FnOnce() -> String) -> bool {
        if ok {
            self.passed += 1;
            println!("ok   - {name}");
        } else {
            let d = detail();
            println!("FAIL - {name}: {d}");
            self.failed.push(format!("{name}: {d}"));
        }
        ok
    }

    pub fn result<T>(&mut self, name: &str, r: Result<T, String>) -> Option<T> {
        match r {
            Ok(v) => {
                self.check(name, true, String::new);
                Some(v)
            }
            Err(e) => {
                self.check(name, false, || e);
                None
            }
        }
    }

    /// `status` must be fmi2Error and at least one message must have been
    /// logged since the last mark.
    pub fn rejected(&mut self, name: &str, inst: &Inst, status: Status) {
        let msgs = inst.env.since_mark();
        let ok = status == ERROR && msgs.iter().any(|m| m.status == ERROR);
        self.check(name, ok, || {
            format!(
                "returned {}, logged {:?} (expected fmi2Error with an fmi2Error message)",
                status_name(status),
                msgs.iter().map(|m| &m.text).collect::<Vec<_>>()
            )
        });
        if ok {
            println!("       logged: {}", msgs.last().unwrap().text);
        }
    }
}

fn status_is(s: Status, want: Status) -> impl FnOnce() -> String {
    move || {
        format!(
            "returned {}, expected {}",
            status_name(s),
            status_name(want)
        )
    }
}

/// Setup, start values, initialization mode (checking Get* of every
/// variable there), inputs, exit. Returns the values read in init mode.
fn initialize(c: &mut Checks, inst: &Inst, t0: f64, tag: &str) -> Option<Vec<Value>> {
    let fmu = inst.fmu;
    let s = inst.setup(t0);
    c.check(
        &format!("{tag}fmi2SetupExperiment"),
        s == OK,
        status_is(s, OK),
    );
    let n = c.result(
        &format!("{tag}set start values in instantiated (initial exact/approx and inputs)"),
        inst.set_starts(|v| {
            v.variability != Variability::Constant
                && (v.causality == Causality::Input
                    || matches!(v.initial, Some(Initial::Exact) | Some(Initial::Approx)))
        }),
    )?;
    println!("       {n} variables set");
    let s = inst.enter_init();
    c.check(
        &format!("{tag}fmi2EnterInitializationMode"),
        s == OK,
        status_is(s, OK),
    );
    // Get* of every variable, one variable per call (as libcosim does) and all at once.
    let mut per_var_ok = true;
    let mut detail = String::new();
    for v in &fmu.vars {
        let (s, _) = inst.get(v.ty, &[v.vr]);
        if s != OK && per_var_ok {
            per_var_ok = false;
            detail = format!("fmi2Get{:?}({}) returned {}", v.ty, v.name, status_name(s));
        }
    }
    c.check(
        &format!(
            "{tag}Get* of each of the {} variables in initializationMode",
            fmu.vars.len()
        ),
        per_var_ok,
        || detail,
    );
    let snap = c.result(
        &format!("{tag}Get* of all variables at once in initializationMode"),
        inst.snapshot(),
    )?;
    // Exact start values read back unchanged.
    let mut bad = Vec::new();
    let mut k = 0;
    for ty in Ty::ALL {
        for v in fmu.vars_of(ty) {
            if let (Some(start), Some(Initial::Exact)) = (&v.start, v.initial) {
                let got = &snap[k];
                let same = match (start, got) {
                    (Value::Real(a), Value::Real(b)) => a.to_bits() == b.to_bits(),
                    (a, b) => a == b,
                };
                if !same {
                    bad.push(format!("{}: start {start:?}, got {got:?}", v.name));
                }
            }
            k += 1;
        }
    }
    c.check(
        &format!("{tag}exact start values read back in initializationMode"),
        bad.is_empty(),
        || bad.join("; "),
    );
    c.result(
        &format!("{tag}set inputs in initializationMode"),
        inst.set_starts(|v| v.causality == Causality::Input),
    );
    let s = inst.exit_init();
    c.check(
        &format!("{tag}fmi2ExitInitializationMode"),
        s == OK,
        status_is(s, OK),
    );
    Some(snap)
}

pub fn run(path: &str) -> i32 {
    let mut c = Checks::new();
    let fmu = match Fmu::open(std::path::Path::new(path)) {
        Ok(f) => f,
        Err(e) => {
            println!("FAIL - open {path}: {e}");
            return 1;
        }
    };
    println!(
        "# {} ({}), {} variables, library {}",
        fmu.md.model_name,
        fmu.md.guid,
        fmu.vars.len(),
        fmu.lib_path
    );
    let api = match unsafe { Api::load(&fmu.lib_path) } {
        Ok(a) => a,
        Err(e) => {
            println!("FAIL - dlopen and resolve every fmi2 function: {e}");
            return 1;
        }
    };
    c.check(
        &format!("dlopen and resolve all {} fmi2 functions", Api::NAMES.len()),
        true,
        String::new,
    );
    let cs = fmu.md.co_simulation.clone().unwrap();
    unsafe {
        let p = CStr::from_ptr((api.get_types_platform)())
            .to_string_lossy()
            .into_owned();
        c.check(
            "fmi2GetTypesPlatform() == \"default\"",
            p == "default",
            || p.clone(),
        );
        let v = CStr::from_ptr((api.get_version)())
            .to_string_lossy()
            .into_owned();
        c.check("fmi2GetVersion() == \"2.0\"", v == "2.0", || v.clone());
    }

    // --- instantiation failures
    match Inst::with(
        &api,
        &fmu,
        "wrong-guid",
        "{00000000-0000-0000-0000-000000000000}",
        CO_SIMULATION,
        true,
        0,
    ) {
        Ok(i) => {
            c.check(
                "fmi2Instantiate with a wrong GUID returns NULL",
                false,
                || "returned an instance".into(),
            );
            i.free();
        }
        Err(e) => {
            c.check(
                "fmi2Instantiate with a wrong GUID returns NULL and logs why",
                e.contains("log: [\""),
                || e.clone(),
            );
        }
    }
    if fmu.md.model_exchange.is_none() {
        match Inst::with(
            &api,
            &fmu,
            "wrong-type",
            &fmu.md.guid,
            MODEL_EXCHANGE,
            true,
            0,
        ) {
            Ok(i) => {
                c.check(
                    "fmi2Instantiate(fmi2ModelExchange) of a CS-only FMU returns NULL",
                    false,
                    || "returned an instance".into(),
                );
                i.free();
            }
            Err(e) => {
                c.check(
                    "fmi2Instantiate(fmi2ModelExchange) of a CS-only FMU returns NULL and logs why",
                    e.contains("log: [\""),
                    || e.clone(),
                );
            }
        }
    }

    // --- the main instance
    let Some(inst) = c.result("fmi2Instantiate", Inst::new(&api, &fmu, "lifecycle-1")) else {
        return finish(c, api);
    };
    // Debug logging on for every category, then off.
    unsafe {
        let cats: Vec<CString> = fmu
            .categories()
            .iter()
            .map(|s| CString::new(s.as_str()).unwrap())
            .collect();
        let ptrs: Vec<*const c_char> = cats.iter().map(|s| s.as_ptr()).collect();
        let s = (api.set_debug_logging)(inst.c, 1, ptrs.len(), ptrs.as_ptr());
        c.check(
            "fmi2SetDebugLogging(on, every declared category)",
            s == OK,
            status_is(s, OK),
        );
        let s = (api.set_debug_logging)(inst.c, 1, 0, std::ptr::null());
        c.check(
            "fmi2SetDebugLogging(on, nCategories = 0)",
            s == OK,
            status_is(s, OK),
        );
        let before = inst.env.count();
        let _ = inst.setup(fmu.default_start_time());
        let _ = inst.reset();
        println!(
            "       (2 calls with debug logging on logged {} messages)",
            inst.env.count() - before
        );
        let s = (api.set_debug_logging)(inst.c, 0, 0, std::ptr::null());
        c.check("fmi2SetDebugLogging(off)", s == OK, status_is(s, OK));
    }
    let t0 = fmu.default_start_time();
    let h = fmu.step_size();
    let n1 = 50;
    let m = 30;
    let init1 = initialize(&mut c, &inst, t0, "");
    let run1 = c.result(
        &format!("{n1} steps of h = {h} (inputs set before each)"),
        inst.run(t0, h, n1),
    );
    let t1 = t0 + n1 as f64 * h;
    let (s, lst) = inst.last_successful_time();
    c.check(
        "fmi2GetRealStatus(fmi2LastSuccessfulTime) == t0 + n*h",
        s == OK && (lst - t1).abs() <= 1e-12 * t1.abs().max(1.0),
        || format!("returned {} and {lst}, expected {t1}", status_name(s)),
    );
    unsafe {
        let mut st: Status = -1;
        let s = (api.get_status)(inst.c, DO_STEP_STATUS, &mut st);
        c.check(
            "fmi2GetStatus(fmi2DoStepStatus) == fmi2OK",
            s == OK && st == OK,
            || format!("returned {} with value {}", status_name(s), status_name(st)),
        );
    }

    // --- FMU state: get, continue, set, continue again: identical.
    let mut t_now = t1;
    if cs.can_get_and_set_fmu_state {
        unsafe {
            let mut st: FmuState = std::ptr::null_mut();
            let s = (api.get_fmu_state)(inst.c, &mut st);
            c.check("fmi2GetFMUstate", s == OK && !st.is_null(), || {
                format!("returned {} and {st:p}", status_name(s))
            });
            let a = c.result(
                &format!("{m} steps after fmi2GetFMUstate"),
                inst.run(t1, h, m),
            );
            let s = (api.set_fmu_state)(inst.c, st);
            c.check("fmi2SetFMUstate", s == OK, status_is(s, OK));
            let b = c.result(
                &format!("{m} steps after fmi2SetFMUstate"),
                inst.run(t1, h, m),
            );
            if let (Some(a), Some(b)) = (&a, &b) {
                c.result(
                    "outputs after fmi2SetFMUstate continue bit for bit",
                    same_bits(a, b),
                );
            }
            // Overwrite the same state (FMUstate != NULL on input).
            let t2 = t1 + m as f64 * h;
            let old = st;
            let s = (api.get_fmu_state)(inst.c, &mut st);
            c.check(
                "fmi2GetFMUstate overwriting an existing FMUstate",
                s == OK && !st.is_null(),
                || format!("returned {} and {st:p}", status_name(s)),
            );
            if st != old {
                println!("       (the FMU returned a new pointer when overwriting)");
            }
            let c1 = inst.run(t2, h, 10);
            let s = (api.set_fmu_state)(inst.c, st);
            let c2 = inst.run(t2, h, 10);
            c.check(
                "fmi2SetFMUstate of the overwritten FMUstate",
                s == OK,
                status_is(s, OK),
            );
            if let (Ok(x), Ok(y)) = (&c1, &c2) {
                c.result(
                    "outputs after the overwritten FMUstate continue bit for bit",
                    same_bits(x, y),
                );
            }
            t_now = t2 + 10.0 * h;
            // --- serialization into a second instance
            if cs.can_serialize_fmu_state {
                // The state captured at t2, through bytes, into a second instance.
                let mut first: FmuState = std::ptr::null_mut();
                let mut size = 0usize;
                let s = (api.serialized_fmu_state_size)(inst.c, st, &mut size);
                c.check("fmi2SerializedFMUstateSize", s == OK && size > 0, || {
                    format!("returned {} and size {size}", status_name(s))
                });
                let mut buf = vec![0 as c_char; size];
                let s = (api.serialize_fmu_state)(inst.c, st, buf.as_mut_ptr(), size);
                c.check("fmi2SerializeFMUstate", s == OK, status_is(s, OK));
                let mut buf2 = vec![0 as c_char; size];
                let s2 = (api.serialize_fmu_state)(inst.c, st, buf2.as_mut_ptr(), size);
                c.check(
                    "fmi2SerializeFMUstate twice gives the same bytes",
                    s2 == OK && buf == buf2,
                    || format!("returned {}, equal: {}", status_name(s2), buf == buf2),
                );
                if let Some(i2) = c.result(
                    "fmi2Instantiate a second instance",
                    Inst::new(&api, &fmu, "lifecycle-2"),
                ) {
                    let mut st2: FmuState = std::ptr::null_mut();
                    let s = (api.de_serialize_fmu_state)(i2.c, buf.as_ptr(), size, &mut st2);
                    c.check(
                        "fmi2DeSerializeFMUstate into the second (instantiated) instance",
                        s == OK && !st2.is_null(),
                        || format!("returned {} and {st2:p}", status_name(s)),
                    );
                    let s = (api.set_fmu_state)(i2.c, st2);
                    c.check(
                        "fmi2SetFMUstate of the deserialized state",
                        s == OK,
                        status_is(s, OK),
                    );
                    let d = c.result("10 steps of the second instance", i2.run(t2, h, 10));
                    if let (Ok(x), Some(y)) = (&c1, &d) {
                        c.result(
                            "second instance continues bit for bit like the first",
                            same_bits(x, y),
                        );
                    }
                    let s = (api.free_fmu_state)(i2.c, &mut st2);
                    c.check(
                        "fmi2FreeFMUstate sets the pointer to NULL",
                        s == OK && st2.is_null(),
                        || format!("returned {} and {st2:p}", status_name(s)),
                    );
                    c.check(
                        "logger messages of the second instance well-formed",
                        i2.env.problems().is_empty(),
                        || i2.env.problems().join("; "),
                    );
                    i2.free();
                }
                // Corrupted and truncated bytes are rejected (first instance).
                let mut bad = buf.clone();
                let mid = size / 2;
                bad[mid] ^= 0x5a;
                inst.env.mark();
                let s = (api.de_serialize_fmu_state)(inst.c, bad.as_ptr(), size, &mut first);
                c.rejected("fmi2DeSerializeFMUstate of corrupted bytes", &inst, s);
                if s == OK && !first.is_null() {
                    let _ = (api.free_fmu_state)(inst.c, &mut first);
                }
                inst.env.mark();
                let s = (api.de_serialize_fmu_state)(inst.c, buf.as_ptr(), size - 1, &mut first);
                c.rejected("fmi2DeSerializeFMUstate of truncated bytes", &inst, s);
                if s == OK && !first.is_null() {
                    let _ = (api.free_fmu_state)(inst.c, &mut first);
                }
                inst.env.mark();
                let s = (api.serialize_fmu_state)(inst.c, st, buf.as_mut_ptr(), size - 1);
                c.rejected(
                    "fmi2SerializeFMUstate into a buffer one byte too small",
                    &inst,
                    s,
                );
                // back to where the first instance is expected to be
                let _ = (api.set_fmu_state)(inst.c, st);
                let _ = inst.run(t2, h, 10);
            }
            let s = (api.free_fmu_state)(inst.c, &mut st);
            c.check("fmi2FreeFMUstate", s == OK && st.is_null(), || {
                format!("returned {} and {st:p}", status_name(s))
            });
            let mut null: FmuState = std::ptr::null_mut();
            let s = (api.free_fmu_state)(inst.c, &mut null);
            c.check(
                "fmi2FreeFMUstate(NULL) is ignored",
                s == OK,
                status_is(s, OK),
            );
        }
    } else {
        unsafe {
            let mut st: FmuState = std::ptr::null_mut();
            inst.env.mark();
            let s = (api.get_fmu_state)(inst.c, &mut st);
            c.rejected("fmi2GetFMUstate without canGetAndSetFMUstate", &inst, s);
        }
    }
    let (s, lst) = inst.last_successful_time();
    if s == OK {
        t_now = lst;
    }

    // --- rejected calls
    inst.env.mark();
    let s = inst.exit_init();
    c.rejected(
        "fmi2ExitInitializationMode in stepComplete (illegal call)",
        &inst,
        s,
    );
    inst.env.mark();
    let s = unsafe { (api.setup_experiment)(inst.c, 0, 0.0, 0.0, 0, 0.0) };
    c.rejected(
        "fmi2SetupExperiment in stepComplete (illegal call)",
        &inst,
        s,
    );
    inst.env.mark();
    let s = inst.do_step(t_now + 1.0, h);
    c.rejected(
        &format!(
            "fmi2DoStep at a wrong communication point ({} instead of {t_now})",
            t_now + 1.0
        ),
        &inst,
        s,
    );
    inst.env.mark();
    let s = inst.do_step(t_now, 0.0);
    c.rejected("fmi2DoStep with communicationStepSize = 0", &inst, s);
    for ty in Ty::ALL {
        let bad = fmu.unknown_vr(ty);
        inst.env.mark();
        let (s, _) = inst.get(ty, &[bad]);
        c.rejected(
            &format!("fmi2Get{ty:?} of unknown value reference {bad}"),
            &inst,
            s,
        );
        inst.env.mark();
        let val = match ty {
            Ty::Real => Value::Real(1.0),
            Ty::Integer => Value::Integer(1),
            Ty::Boolean => Value::Boolean(true),
            Ty::String => Value::String("x".into()),
        };
        let s = inst.set(ty, &[bad], &[val]);
        c.rejected(
            &format!("fmi2Set{ty:?} of unknown value reference {bad}"),
            &inst,
            s,
        );
    }
    if let Some(v) = fmu
        .vars_of(Ty::Real)
        .find(|v| v.causality == Causality::Input)
    {
        inst.env.mark();
        let s = inst.set(Ty::Real, &[v.vr], &[Value::Real(f64::NAN)]);
        c.rejected(
            &format!("fmi2SetReal({} = NaN) into a Real input", v.name),
            &inst,
            s,
        );
    } else {
        println!("       (no Real input: NaN check skipped)");
    }
    if let Some(v) = fmu
        .vars_of(Ty::Real)
        .find(|v| v.causality == Causality::Output)
    {
        inst.env.mark();
        let s = inst.set(Ty::Real, &[v.vr], &[Value::Real(1.0)]);
        c.rejected(
            &format!(
                "fmi2SetReal of output {} in stepComplete (illegal call)",
                v.name
            ),
            &inst,
            s,
        );
    }
    if let Some(v) = fmu.vars.iter().find(|v| {
        v.causality == Causality::Parameter
            && v.variability == Variability::Fixed
            && v.start.is_some()
    }) {
        inst.env.mark();
        let s = inst.set(v.ty, &[v.vr], &[v.start.clone().unwrap()]);
        c.rejected(
            &format!(
                "fmi2Set{:?} of fixed parameter {} in stepComplete (illegal call)",
                v.ty, v.name
            ),
            &inst,
            s,
        );
    }
    inst.env.mark();
    let s = unsafe { (api.cancel_step)(inst.c) };
    c.rejected(
        "fmi2CancelStep without a step in progress (illegal call)",
        &inst,
        s,
    );
    // After rejected calls the instance is in stepComplete (arguments were
    // rejected, nothing computed) or in error: both are standard.
    let s = inst.do_step(t_now, h);
    println!(
        "       fmi2DoStep at the right point after the rejected calls: {} ({})",
        status_name(s),
        if s == OK {
            "state kept"
        } else {
            "instance in error state"
        }
    );
    let kept = s == OK;
    let s = inst.terminate();
    c.check(
        "fmi2Terminate",
        (kept && s == OK) || (!kept && s == ERROR),
        || format!("returned {}", status_name(s)),
    );
    inst.env.mark();
    let s = inst.do_step(t_now + h, h);
    c.rejected("fmi2DoStep after fmi2Terminate (illegal call)", &inst, s);
    c.result("Get* of all variables in terminated", inst.snapshot());

    // --- reset and a second run equal to the first
    let s = inst.reset();
    c.check("fmi2Reset", s == OK, status_is(s, OK));
    let init2 = initialize(&mut c, &inst, t0, "after reset: ");
    if let (Some(a), Some(b)) = (&init1, &init2) {
        c.result(
            "after reset: initializationMode values equal the first run",
            same_bits(std::slice::from_ref(a), std::slice::from_ref(b)),
        );
    }
    let run2 = c.result(&format!("after reset: {n1} steps"), inst.run(t0, h, n1));
    if let (Some(a), Some(b)) = (&run1, &run2) {
        c.result(
            "after reset: the second run equals the first bit for bit",
            same_bits(a, b),
        );
    }
    let s = inst.terminate();
    c.check("fmi2Terminate", s == OK, status_is(s, OK));
    c.check(
        "every logger call well-formed (instance name, declared category, no '%')",
        inst.env.problems().is_empty(),
        || inst.env.problems().join("; "),
    );
    println!(
        "       {} messages logged by the main instance",
        inst.env.count()
    );
    inst.free();
    println!("ok   - fmi2FreeInstance");

    // --- a master without logger and stepFinished callbacks
    match Inst::with(
        &api,
        &fmu,
        "no-logger",
        &fmu.md.guid,
        CO_SIMULATION,
        false,
        1,
    ) {
        Ok(i) => {
            let ok = i.setup(t0) == OK
                && i.enter_init() == OK
                && i.exit_init() == OK
                && i.do_step(t0, h) == OK
                && i.exit_init() == ERROR
                && i.do_step(t0 + 5.0, h) == ERROR;
            c.check(
                "instance with NULL logger (loggingOn) runs and rejects calls silently",
                ok,
                || "a call returned an unexpected status".into(),
            );
            i.free();
        }
        Err(e) => {
            c.check("fmi2Instantiate with NULL logger", false, || e);
        }
    }
    // Resource locations real masters pass.
    let dir = fmu.dir.join("resources");
    let plain = dir.to_string_lossy().into_owned();
    for loc in [
        Some(format!("file://{plain}")),
        Some(format!("file://{plain}/")),
        Some(format!("file:{plain}")),
        Some(format!("file://localhost{plain}")),
        Some(String::new()),
        None,
    ] {
        let cl = loc.as_ref().map(|l| CString::new(l.as_str()).unwrap());
        let env = Env::new("resources", fmu.categories(), 100);
        let cbs = env.callbacks();
        let name = CString::new("resources").unwrap();
        let guid = CString::new(fmu.md.guid.as_str()).unwrap();
        let comp = unsafe {
            (api.instantiate)(
                name.as_ptr(),
                CO_SIMULATION,
                guid.as_ptr(),
                cl.as_ref().map_or(std::ptr::null(), |s| s.as_ptr()),
                &cbs,
                0,
                0,
            )
        };
        c.check(
            &format!("fmi2Instantiate with fmuResourceLocation {loc:?}"),
            !comp.is_null(),
            || {
                format!(
                    "returned NULL: {:?}",
                    env.since_mark().iter().map(|m| &m.text).collect::<Vec<_>>()
                )
            },
        );
        if !comp.is_null() {
            unsafe { (api.free_instance)(comp) };
        }
    }
    if let Some(r) = bad_env_report() {
        c.check(
            "componentEnvironment handed back exactly as passed",
            false,
            || r,
        );
    } else {
        c.check(
            "componentEnvironment handed back exactly as passed (every logger call)",
            true,
            String::new,
        );
    }
    finish(c, api)
}

fn finish(c: Checks, api: Api) -> i32 {
    let mut c = c;
    let r = unsafe { api.close() };
    c.check("dlclose", r == 0, || {
        format!("returned {r}: {}", unsafe { dlerror() })
    });
    println!("# {} passed, {} failed", c.passed, c.failed.len());
    for f in &c.failed {
        println!("# FAILED: {f}");
    }
    if c.failed.is_empty() {
        0
    } else {
        1
    }
}
