//! One instance of an FMU, driven through the raw C API, with typed helpers.

use crate::fmi::*;
use crate::fmu::{Fmu, Ty, Value, Var};
use std::ffi::{c_char, c_int, CStr, CString};

pub struct Inst<'a> {
    pub api: &'a Api,
    pub fmu: &'a Fmu,
    pub c: Component,
    pub env: Box<Env>,
    // Kept alive as long as the instance: the FMU may keep the pointer.
    _cbs: Box<CallbackFunctions>,
}

impl<'a> Inst<'a> {
    /// fmi2Instantiate(name, CoSimulation, guid, resources, callbacks(env), 0, 0).
    pub fn new(api: &'a Api, fmu: &'a Fmu, name: &str) -> Result<Inst<'a>, String> {
        Self::with(api, fmu, name, &fmu.md.guid, CO_SIMULATION, true, 0)
    }

    pub fn with(
        api: &'a Api,
        fmu: &'a Fmu,
        name: &str,
        guid: &str,
        fmu_type: c_int,
        with_logger: bool,
        logging_on: Boolean,
    ) -> Result<Inst<'a>, String> {
        let env = Env::new(name, fmu.categories(), usize::MAX);
        let mut cbs = Box::new(env.callbacks());
        if !with_logger {
            cbs.logger = None;
        }
        let cname = CString::new(name).unwrap();
        let cguid = CString::new(guid).unwrap();
        let res = CString::new(fmu.resource_uri.as_str()).unwrap();
        let c = unsafe {
            (api.instantiate)(
                cname.as_ptr(),
                fmu_type,
                cguid.as_ptr(),
                res.as_ptr(),
                &*cbs,
                0,
                logging_on,
            )
        };
        if c.is_null() {
            let msgs: Vec<String> = env.since_mark().into_iter().map(|m| m.text).collect();
            return Err(format!("fmi2Instantiate returned NULL; log: {msgs:?}"));
        }
        Ok(Inst {
            api,
            fmu,
            c,
            env,
            _cbs: cbs,
        })
    }

    pub fn free(self) {
        unsafe { (self.api.free_instance)(self.c) };
    }

    pub fn setup(&self, start: f64) -> Status {
        unsafe { (self.api.setup_experiment)(self.c, 0, 0.0, start, 0, 0.0) }
    }

    pub fn enter_init(&self) -> Status {
        unsafe { (self.api.enter_initialization_mode)(self.c) }
    }

    pub fn exit_init(&self) -> Status {
        unsafe { (self.api.exit_initialization_mode)(self.c) }
    }

    pub fn do_step(&self, t: f64, h: f64) -> Status {
        unsafe { (self.api.do_step)(self.c, t, h, 1) }
    }

    pub fn terminate(&self) -> Status {
        unsafe { (self.api.terminate)(self.c) }
    }

    pub fn reset(&self) -> Status {
        unsafe { (self.api.reset)(self.c) }
    }

    pub fn last_successful_time(&self) -> (Status, f64) {
        let mut t = f64::NAN;
        let s = unsafe { (self.api.get_real_status)(self.c, LAST_SUCCESSFUL_TIME, &mut t) };
        (s, t)
    }

    /// Gets `vars` (all of type `ty`) in one call.
    pub fn get(&self, ty: Ty, vrs: &[u32]) -> (Status, Vec<Value>) {
        let n = vrs.len();
        unsafe {
            match ty {
                Ty::Real => {
                    let mut v = vec![f64::NAN; n];
                    let s = (self.api.get_real)(self.c, vrs.as_ptr(), n, v.as_mut_ptr());
                    (s, v.into_iter().map(Value::Real).collect())
                }
                Ty::Integer => {
                    let mut v = vec![0; n];
                    let s = (self.api.get_integer)(self.c, vrs.as_ptr(), n, v.as_mut_ptr());
                    (s, v.into_iter().map(Value::Integer).collect())
                }
                Ty::Boolean => {
                    let mut v = vec![0; n];
                    let s = (self.api.get_boolean)(self.c, vrs.as_ptr(), n, v.as_mut_ptr());
                    (s, v.into_iter().map(|b| Value::Boolean(b != 0)).collect())
                }
                Ty::String => {
                    let mut v: Vec<*const c_char> = vec![std::ptr::null(); n];
                    let s = (self.api.get_string)(self.c, vrs.as_ptr(), n, v.as_mut_ptr());
                    let vals = v
                        .into_iter()
                        .map(|p| {
                            if p.is_null() || s > WARNING {
                                Value::String(String::from("<NULL>"))
                            } else {
                                Value::String(CStr::from_ptr(p).to_string_lossy().into_owned())
                            }
                        })
                        .collect();
                    (s, vals)
                }
            }
        }
    }

    /// Sets values (all of type `ty`) in one call.
    pub fn set(&self, ty: Ty, vrs: &[u32], vals: &[Value]) -> Status {
        let n = vrs.len();
        unsafe {
            match ty {
                Ty::Real => {
                    let v: Vec<f64> = vals
                        .iter()
                        .map(|x| if let Value::Real(r) = x { *r } else { f64::NAN })
                        .collect();
                    (self.api.set_real)(self.c, vrs.as_ptr(), n, v.as_ptr())
                }
                Ty::Integer => {
                    let v: Vec<c_int> = vals
                        .iter()
                        .map(|x| if let Value::Integer(i) = x { *i } else { 0 })
                        .collect();
                    (self.api.set_integer)(self.c, vrs.as_ptr(), n, v.as_ptr())
                }
                Ty::Boolean => {
                    let v: Vec<c_int> = vals
                        .iter()
                        .map(|x| matches!(x, Value::Boolean(true)) as c_int)
                        .collect();
                    (self.api.set_boolean)(self.c, vrs.as_ptr(), n, v.as_ptr())
                }
                Ty::String => {
                    let owned: Vec<CString> = vals
                        .iter()
                        .map(|x| match x {
                            Value::String(s) => CString::new(s.as_str()).unwrap(),
                            _ => CString::default(),
                        })
                        .collect();
                    let ptrs: Vec<*const c_char> = owned.iter().map(|s| s.as_ptr()).collect();
                    (self.api.set_string)(self.c, vrs.as_ptr(), n, ptrs.as_ptr())
                }
            }
        }
    }

    /// Sets the start values of the variables selected by `pick`, one call per
    /// type; returns the worst status and a description of failures.
    pub fn set_starts(&self, pick: impl Fn(&Var) -> bool) -> Result<usize, String> {
        let mut n = 0;
        for ty in Ty::ALL {
            let sel: Vec<&Var> = self
                .fmu
                .vars_of(ty)
                .filter(|v| v.start.is_some() && pick(v))
                .collect();
            if sel.is_empty() {
                continue;
            }
            let vrs: Vec<u32> = sel.iter().map(|v| v.vr).collect();
            let vals: Vec<Value> = sel.iter().map(|v| v.start.clone().unwrap()).collect();
            let s = self.set(ty, &vrs, &vals);
            if s != OK {
                let names: Vec<&str> = sel.iter().map(|v| v.name.as_str()).collect();
                return Err(format!(
                    "fmi2Set{ty:?}({names:?}) returned {}",
                    status_name(s)
                ));
            }
            n += sel.len();
        }
        Ok(n)
    }

    /// Every variable's value, in declaration order per type; floats as bits
    /// for exact comparisons.
    pub fn snapshot(&self) -> Result<Vec<Value>, String> {
        let mut out = Vec::new();
        for ty in Ty::ALL {
            let vrs: Vec<u32> = self.fmu.vars_of(ty).map(|v| v.vr).collect();
            if vrs.is_empty() {
                continue;
            }
            let (s, vals) = self.get(ty, &vrs);
            if s != OK {
                return Err(format!("fmi2Get{ty:?}(all) returned {}", status_name(s)));
            }
            out.extend(vals);
        }
        Ok(out)
    }

    /// `n` steps of `h` from `t0` (times t0 + i·h), inputs set to their start
    /// values before each step; the snapshot after each step.
    pub fn run(&self, t0: f64, h: f64, n: usize) -> Result<Vec<Vec<Value>>, String> {
        let mut rows = Vec::with_capacity(n);
        for i in 0..n {
            let t = t0 + i as f64 * h;
            self.set_starts(|v| v.causality == model_description::Causality::Input)
                .map_err(|e| format!("at t = {t}: {e}"))?;
            let s = self.do_step(t, h);
            if s != OK {
                return Err(format!(
                    "fmi2DoStep({t}, {h}) returned {}; log: {:?}",
                    status_name(s),
                    self.env.since_mark().last().map(|m| m.text.clone())
                ));
            }
            rows.push(self.snapshot()?);
        }
        Ok(rows)
    }
}

/// Bitwise equality of two runs; the first difference if any.
pub fn same_bits(a: &[Vec<Value>], b: &[Vec<Value>]) -> Result<(), String> {
    if a.len() != b.len() {
        return Err(format!("{} vs {} rows", a.len(), b.len()));
    }
    for (i, (ra, rb)) in a.iter().zip(b).enumerate() {
        for (j, (x, y)) in ra.iter().zip(rb).enumerate() {
            let eq = match (x, y) {
                (Value::Real(p), Value::Real(q)) => p.to_bits() == q.to_bits(),
                _ => x == y,
            };
            if !eq {
                return Err(format!("step {i}, value #{j}: {x:?} vs {y:?}"));
            }
        }
    }
    Ok(())
}
