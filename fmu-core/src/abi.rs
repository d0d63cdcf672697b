//! The FMI 2.0 C ABI. Types match `fmi2TypesPlatform.h` and
//! `fmi2FunctionTypes.h` (the standard's headers, shipped with fmpy under
//! `fmpy/c-code/`): `fmi2Boolean` is `int`, `fmi2ValueReference` is
//! `unsigned int`, enums are `int`, the callback struct has the header's
//! field order.
//!
//! Each `pub unsafe fn` here implements one `fmi2*` function for a model `M`;
//! [`crate::export_fmu!`] emits the `#[no_mangle] extern "C"` symbols that
//! call them. Every function checks its pointers, runs under
//! `catch_unwind` (a panic becomes `fmi2Fatal` with a logged message, never
//! an unwind into the master), and passes the instance through the one
//! legality guard of [`crate::instance`].

#![allow(clippy::missing_safety_doc)]

use crate::instance::{Fail, FmuState, Func, Instance, INSTANCE_MAGIC};
use crate::model::Model;
use std::any::Any;
use std::ffi::{c_char, c_int, c_uint, c_void, CStr, CString};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::PathBuf;

/// `fmi2Component`.
pub type Fmi2Component = *mut c_void;
/// `fmi2ComponentEnvironment`.
pub type Fmi2ComponentEnvironment = *mut c_void;
/// `fmi2FMUstate`.
pub type Fmi2FmuState = *mut c_void;
/// `fmi2ValueReference`.
pub type Fmi2ValueReference = c_uint;
/// `fmi2Real`.
pub type Fmi2Real = f64;
/// `fmi2Integer`.
pub type Fmi2Integer = c_int;
/// `fmi2Boolean`.
pub type Fmi2Boolean = c_int;
/// `fmi2String`.
pub type Fmi2String = *const c_char;
/// `fmi2Byte`.
pub type Fmi2Byte = c_char;
/// `fmi2Status` (a C enum).
pub type Fmi2Status = c_int;
/// `fmi2Type` (a C enum: 0 ModelExchange, 1 CoSimulation).
pub type Fmi2Type = c_int;
/// `fmi2StatusKind` (a C enum).
pub type Fmi2StatusKind = c_int;

/// `fmi2CallbackLogger`: `void (*)(env, instanceName, status, category, message, ...)`.
pub type Fmi2CallbackLogger = unsafe extern "C" fn(
    Fmi2ComponentEnvironment,
    Fmi2String,
    Fmi2Status,
    Fmi2String,
    Fmi2String,
    ...
);

/// `fmi2CallbackFunctions`, field for field.
#[repr(C)]
#[derive(Clone, Copy)]
pub struct Fmi2CallbackFunctions {
    /// `logger` (may be NULL: then nothing is logged).
    pub logger: Option<Fmi2CallbackLogger>,
    /// `allocateMemory` (unused: `canNotUseMemoryManagementFunctions="true"`).
    pub allocate_memory: Option<unsafe extern "C" fn(usize, usize) -> *mut c_void>,
    /// `freeMemory` (unused).
    pub free_memory: Option<unsafe extern "C" fn(*mut c_void)>,
    /// `stepFinished` (unused: steps are synchronous; may be NULL).
    pub step_finished: Option<unsafe extern "C" fn(Fmi2ComponentEnvironment, Fmi2Status)>,
    /// `componentEnvironment`, handed back to the logger untouched.
    pub component_environment: Fmi2ComponentEnvironment,
}

/// `fmi2Status` values.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
#[repr(i32)]
pub enum Status {
    /// `fmi2OK`.
    Ok = 0,
    /// `fmi2Warning`.
    Warning = 1,
    /// `fmi2Discard`.
    Discard = 2,
    /// `fmi2Error`.
    Error = 3,
    /// `fmi2Fatal`.
    Fatal = 4,
    /// `fmi2Pending`.
    Pending = 5,
}

const ERROR: Fmi2Status = Status::Error as Fmi2Status;
const FATAL: Fmi2Status = Status::Fatal as Fmi2Status;

/// Calls the master's variadic logger with a message in which no `%` is left
/// for a printf-style logger to expand (`%` is written `%%`).
pub(crate) fn log_raw(
    logger: Fmi2CallbackLogger,
    env: Fmi2ComponentEnvironment,
    instance_name: &CStr,
    status: Status,
    category: &str,
    msg: &str,
) {
    let msg = CString::new(msg.replace('%', "%%").replace('\0', "")).unwrap_or_default();
    let cat = CString::new(category).unwrap_or_default();
    // SAFETY: the master handed us this function for exactly this call; all
    // strings are NUL-terminated and outlive the call.
    unsafe {
        logger(
            env,
            instance_name.as_ptr(),
            status as Fmi2Status,
            cat.as_ptr(),
            msg.as_ptr(),
        )
    };
}

fn panic_message(p: &(dyn Any + Send)) -> String {
    if let Some(s) = p.downcast_ref::<&str>() {
        (*s).to_string()
    } else if let Some(s) = p.downcast_ref::<String>() {
        s.clone()
    } else {
        "panic with a non-string payload".to_string()
    }
}

/// Silences the default panic hook (it would print to stderr, which an FMU
/// must not do); the message is logged through the master's logger instead.
fn quiet_panics() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| std::panic::set_hook(Box::new(|_| {})));
}

/// The instance behind `c`: NULL is refused, and the magic number is read
/// before a reference is made. That catches a pointer to something else or
/// to a freed instance as long as the memory is still mapped; it cannot make
/// a wild pointer safe (no check can), so it is a best effort.
unsafe fn instance_mut<'a, M: Model>(c: Fmi2Component) -> Option<&'a mut Instance<M>> {
    if c.is_null() {
        return None;
    }
    let p = c as *mut Instance<M>;
    let magic = std::ptr::read_volatile(std::ptr::addr_of!((*p).magic));
    (magic == INSTANCE_MAGIC).then(|| &mut *p)
}

/// A slice from a C array; `None` when the pointer is NULL with `n > 0`.
unsafe fn slice<'a, T>(p: *const T, n: usize) -> Option<&'a [T]> {
    if n == 0 {
        return Some(&[]);
    }
    if p.is_null() || n > isize::MAX as usize / std::mem::size_of::<T>().max(1) {
        return None;
    }
    Some(std::slice::from_raw_parts(p, n))
}

unsafe fn slice_mut<'a, T>(p: *mut T, n: usize) -> Option<&'a mut [T]> {
    if n == 0 {
        return Some(&mut []);
    }
    if p.is_null() || n > isize::MAX as usize / std::mem::size_of::<T>().max(1) {
        return None;
    }
    Some(std::slice::from_raw_parts_mut(p, n))
}

fn null(what: &str) -> Fail {
    Fail::Rejected(format!("{what} is NULL"))
}

/// Runs `body` on the instance behind `c`, after the legality guard, under
/// `catch_unwind`, and funnels its result into one status.
unsafe fn with<M: Model>(
    c: Fmi2Component,
    func: Func,
    body: impl FnOnce(&mut Instance<M>) -> Result<Status, Fail>,
) -> Fmi2Status {
    let Some(inst) = instance_mut::<M>(c) else {
        return ERROR;
    };
    let r = catch_unwind(AssertUnwindSafe(|| {
        if !inst.guard(func) {
            return Status::Error;
        }
        let r = body(inst);
        inst.finish(func, r)
    }));
    match r {
        Ok(s) => s as Fmi2Status,
        Err(p) => {
            let msg = panic_message(&*p);
            let _ = catch_unwind(AssertUnwindSafe(|| inst.fatal(func.name(), &msg)));
            FATAL
        }
    }
}

/// `fmi2GetTypesPlatform`.
pub fn get_types_platform() -> *const c_char {
    c"default".as_ptr()
}

/// `fmi2GetVersion`.
pub fn get_version() -> *const c_char {
    c"2.0".as_ptr()
}

/// The path of the shared library that holds this code.
#[cfg(unix)]
fn library_path(addr: *const c_void) -> Option<PathBuf> {
    let mut info: libc::Dl_info = unsafe { std::mem::zeroed() };
    // SAFETY: dladdr only reads the address and fills `info`.
    if unsafe { libc::dladdr(addr, &mut info) } == 0 || info.dli_fname.is_null() {
        return None;
    }
    // SAFETY: dli_fname is a NUL-terminated path owned by the loader.
    let name = unsafe { CStr::from_ptr(info.dli_fname) };
    use std::os::unix::ffi::OsStrExt;
    Some(PathBuf::from(std::ffi::OsStr::from_bytes(name.to_bytes())))
}

/// The path of the DLL that holds this code.
#[cfg(windows)]
fn library_path(addr: *const c_void) -> Option<PathBuf> {
    use std::os::windows::ffi::OsStringExt;
    extern "system" {
        fn GetModuleHandleExW(flags: u32, address: *const c_void, module: *mut *mut c_void) -> i32;
        fn GetModuleFileNameW(module: *mut c_void, buffer: *mut u16, size: u32) -> u32;
    }
    const FROM_ADDRESS: u32 = 0x4;
    const UNCHANGED_REFCOUNT: u32 = 0x2;
    let mut module = std::ptr::null_mut();
    // SAFETY: documented Win32 calls; the buffer length is passed.
    unsafe {
        if GetModuleHandleExW(FROM_ADDRESS | UNCHANGED_REFCOUNT, addr, &mut module) == 0 {
            return None;
        }
        let mut buf = vec![0u16; 32 * 1024];
        let n = GetModuleFileNameW(module, buf.as_mut_ptr(), buf.len() as u32) as usize;
        (n > 0 && n < buf.len()).then(|| PathBuf::from(std::ffi::OsString::from_wide(&buf[..n])))
    }
}

/// `<fmu>/resources` for a binary at `<fmu>/binaries/<platform>/<id>.so|dll`
/// (used when the master passes no usable resource location).
fn resources_next_to_library<M: Model>() -> Option<PathBuf> {
    let lib = library_path(instantiate::<M> as *const c_void)?;
    let dir = lib.parent()?.parent()?.parent()?.join("resources");
    dir.is_dir().then_some(dir)
}

/// `fmi2Instantiate`.
pub unsafe fn instantiate<M: Model>(
    instance_name: Fmi2String,
    fmu_type: Fmi2Type,
    guid: Fmi2String,
    resource_location: Fmi2String,
    functions: *const Fmi2CallbackFunctions,
    _visible: Fmi2Boolean,
    logging_on: Fmi2Boolean,
) -> Fmi2Component {
    quiet_panics();
    if functions.is_null() {
        return std::ptr::null_mut();
    }
    let callbacks = *functions;
    let name = if instance_name.is_null() {
        None
    } else {
        Some(CStr::from_ptr(instance_name).to_string_lossy().into_owned())
    };
    let log_name =
        CString::new(name.clone().unwrap_or_default().replace('\0', "")).unwrap_or_default();
    let fail = |msg: &str| {
        if let Some(logger) = callbacks.logger {
            log_raw(
                logger,
                callbacks.component_environment,
                &log_name,
                Status::Error,
                "logStatusError",
                msg,
            );
        }
        std::ptr::null_mut()
    };
    let r = catch_unwind(AssertUnwindSafe(|| {
        let Some(name) = name.as_deref().filter(|n| !n.is_empty()) else {
            return fail("fmi2Instantiate: instanceName is NULL or empty");
        };
        if fmu_type != 1 {
            return fail(&format!(
                "fmi2Instantiate: fmuType = {fmu_type} requested, but this FMU implements only fmi2CoSimulation (1)"
            ));
        }
        let given_guid = if guid.is_null() {
            None
        } else {
            CStr::from_ptr(guid).to_str().ok()
        };
        let loc = if resource_location.is_null() {
            String::new()
        } else {
            CStr::from_ptr(resource_location)
                .to_string_lossy()
                .into_owned()
        };
        let (resource_dir, loc_problem) = match crate::resource::decode_resource_location(&loc) {
            Ok(Some(p)) => (Some(p), None),
            Ok(None) => (resources_next_to_library::<M>(), None),
            Err(e) => (resources_next_to_library::<M>(), Some(e)),
        };
        // The GUID first: a wrong one must not run any model code (resources, ...).
        let decl = crate::description::Declaration::<M>::new();
        match given_guid {
            Some(g) if g == decl.guid() => {}
            other => {
                return fail(&format!(
                    "fmi2Instantiate: GUID mismatch: this binary is {} but the master passed {}",
                    decl.guid(),
                    other
                        .map(|g| format!("'{g}'"))
                        .unwrap_or_else(|| "NULL or non-UTF-8".to_string())
                ))
            }
        }
        let inst = match Instance::<M>::new(decl, name, callbacks, logging_on != 0, resource_dir) {
            Ok(i) => i,
            Err(e) => {
                return fail(&format!(
                    "fmi2Instantiate: the model could not be created: {e}"
                ))
            }
        };
        if let Some(e) = loc_problem {
            inst.log_status(
                Status::Warning,
                &format!("fmi2Instantiate: {e}; using the folder next to the binary"),
            );
        }
        inst.log(
            Status::Ok,
            "logEvents",
            &format!(
                "instantiated {} ({})",
                inst.decl.info.model_identifier,
                inst.decl.guid()
            ),
        );
        Box::into_raw(inst) as Fmi2Component
    }));
    r.unwrap_or_else(|p| {
        fail(&format!(
            "fmi2Instantiate: internal error (panic): {}",
            panic_message(&*p)
        ))
    })
}

/// `fmi2FreeInstance`: frees in any state (also after `fmi2Fatal`, so nothing leaks).
pub unsafe fn free_instance<M: Model>(c: Fmi2Component) {
    if instance_mut::<M>(c).is_some() {
        let _ = catch_unwind(|| drop(Box::from_raw(c as *mut Instance<M>)));
    }
}

/// `fmi2SetDebugLogging`.
pub unsafe fn set_debug_logging<M: Model>(
    c: Fmi2Component,
    logging_on: Fmi2Boolean,
    n: usize,
    categories: *const Fmi2String,
) -> Fmi2Status {
    with::<M>(c, Func::SetDebugLogging, |inst| {
        let cats = slice(categories, n).ok_or_else(|| null("categories[]"))?;
        let mut names = Vec::with_capacity(n);
        for (i, p) in cats.iter().enumerate() {
            if p.is_null() {
                return Err(null(&format!("categories[{i}]")));
            }
            names.push(CStr::from_ptr(*p).to_string_lossy().into_owned());
        }
        let refs: Vec<&str> = names.iter().map(String::as_str).collect();
        inst.set_debug_logging(logging_on != 0, &refs)
    })
}

/// `fmi2SetupExperiment`.
pub unsafe fn setup_experiment<M: Model>(
    c: Fmi2Component,
    tolerance_defined: Fmi2Boolean,
    tolerance: f64,
    start_time: f64,
    stop_time_defined: Fmi2Boolean,
    stop_time: f64,
) -> Fmi2Status {
    with::<M>(c, Func::SetupExperiment, |inst| {
        inst.setup_experiment(
            (tolerance_defined != 0).then_some(tolerance),
            start_time,
            (stop_time_defined != 0).then_some(stop_time),
        )
    })
}

/// `fmi2EnterInitializationMode`.
pub unsafe fn enter_initialization_mode<M: Model>(c: Fmi2Component) -> Fmi2Status {
    with::<M>(c, Func::EnterInitializationMode, |i| {
        i.enter_initialization_mode()
    })
}

/// `fmi2ExitInitializationMode`.
pub unsafe fn exit_initialization_mode<M: Model>(c: Fmi2Component) -> Fmi2Status {
    with::<M>(c, Func::ExitInitializationMode, |i| {
        i.exit_initialization_mode()
    })
}

/// `fmi2Terminate`.
pub unsafe fn terminate<M: Model>(c: Fmi2Component) -> Fmi2Status {
    with::<M>(c, Func::Terminate, |i| i.terminate())
}

/// `fmi2Reset`.
pub unsafe fn reset<M: Model>(c: Fmi2Component) -> Fmi2Status {
    with::<M>(c, Func::Reset, |i| i.reset())
}

macro_rules! getter {
    ($(#[$m:meta])* $fn:ident, $func:ident, $t:ty, $method:ident) => {
        $(#[$m])*
        pub unsafe fn $fn<M: Model>(c: Fmi2Component, vr: *const Fmi2ValueReference, n: usize, value: *mut $t) -> Fmi2Status {
            with::<M>(c, Func::$func, |inst| {
                let vr = slice(vr, n).ok_or_else(|| null("vr[]"))?;
                let value = slice_mut(value, n).ok_or_else(|| null("value[]"))?;
                inst.$method(vr, value)
            })
        }
    };
}

getter!(
    /// `fmi2GetReal`.
    get_real, GetReal, f64, get_real
);
getter!(
    /// `fmi2GetInteger`.
    get_integer, GetInteger, Fmi2Integer, get_integer
);
getter!(
    /// `fmi2GetBoolean`.
    get_boolean, GetBoolean, Fmi2Boolean, get_boolean
);
getter!(
    /// `fmi2GetString`: the strings stay valid until the next `fmi2GetString`
    /// on this instance or until it is freed.
    get_string, GetString, Fmi2String, get_string
);

macro_rules! setter {
    ($(#[$m:meta])* $fn:ident, $func:ident, $t:ty, $method:ident) => {
        $(#[$m])*
        pub unsafe fn $fn<M: Model>(c: Fmi2Component, vr: *const Fmi2ValueReference, n: usize, value: *const $t) -> Fmi2Status {
            with::<M>(c, Func::$func, |inst| {
                let vr = slice(vr, n).ok_or_else(|| null("vr[]"))?;
                let value = slice(value, n).ok_or_else(|| null("value[]"))?;
                inst.$method(vr, value)
            })
        }
    };
}

setter!(
    /// `fmi2SetReal`.
    set_real, SetReal, f64, set_real
);
setter!(
    /// `fmi2SetInteger`.
    set_integer, SetInteger, Fmi2Integer, set_integer
);
setter!(
    /// `fmi2SetBoolean`.
    set_boolean, SetBoolean, Fmi2Boolean, set_boolean
);

/// `fmi2SetString`.
pub unsafe fn set_string<M: Model>(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    n: usize,
    value: *const Fmi2String,
) -> Fmi2Status {
    with::<M>(c, Func::SetString, |inst| {
        let vr = slice(vr, n).ok_or_else(|| null("vr[]"))?;
        let value = slice(value, n).ok_or_else(|| null("value[]"))?;
        let strings: Vec<Option<String>> = value
            .iter()
            .map(|p| {
                if p.is_null() {
                    None
                } else {
                    CStr::from_ptr(*p).to_str().ok().map(str::to_string)
                }
            })
            .collect();
        inst.set_string(vr, &strings)
    })
}

/// `fmi2GetFMUstate`.
pub unsafe fn get_fmu_state<M: Model>(c: Fmi2Component, state: *mut Fmi2FmuState) -> Fmi2Status {
    with::<M>(c, Func::GetFMUstate, |inst| {
        if state.is_null() {
            return Err(null("FMUstate*"));
        }
        let reuse = (!(*state).is_null()).then(|| *state as *mut FmuState<M>);
        *state = inst.get_fmu_state(reuse)? as Fmi2FmuState;
        Ok(Status::Ok)
    })
}

/// `fmi2SetFMUstate`.
pub unsafe fn set_fmu_state<M: Model>(c: Fmi2Component, state: Fmi2FmuState) -> Fmi2Status {
    with::<M>(c, Func::SetFMUstate, |inst| {
        inst.set_fmu_state(state as *mut FmuState<M>)
    })
}

/// `fmi2FreeFMUstate`: a NULL pointer (or `*FMUstate == NULL`) is ignored, as the standard says.
pub unsafe fn free_fmu_state<M: Model>(c: Fmi2Component, state: *mut Fmi2FmuState) -> Fmi2Status {
    with::<M>(c, Func::FreeFMUstate, |inst| {
        if state.is_null() || (*state).is_null() {
            return Ok(Status::Ok);
        }
        inst.free_fmu_state(*state as *mut FmuState<M>)?;
        *state = std::ptr::null_mut();
        Ok(Status::Ok)
    })
}

/// `fmi2SerializedFMUstateSize`.
pub unsafe fn serialized_fmu_state_size<M: Model>(
    c: Fmi2Component,
    state: Fmi2FmuState,
    size: *mut usize,
) -> Fmi2Status {
    with::<M>(c, Func::SerializedFMUstateSize, |inst| {
        if size.is_null() {
            return Err(null("size*"));
        }
        *size = inst.serialize_state(state as *mut FmuState<M>)?.len();
        Ok(Status::Ok)
    })
}

/// `fmi2SerializeFMUstate`: `size` must be the value `fmi2SerializedFMUstateSize` gave.
pub unsafe fn serialize_fmu_state<M: Model>(
    c: Fmi2Component,
    state: Fmi2FmuState,
    bytes: *mut Fmi2Byte,
    size: usize,
) -> Fmi2Status {
    with::<M>(c, Func::SerializeFMUstate, |inst| {
        let data = inst.serialize_state(state as *mut FmuState<M>)?;
        if size != data.len() {
            return Err(Fail::Rejected(format!(
                "size = {size}, but the serialized state has {} bytes (ask fmi2SerializedFMUstateSize)",
                data.len()
            )));
        }
        let out = slice_mut(bytes as *mut u8, size).ok_or_else(|| null("serializedState[]"))?;
        out.copy_from_slice(&data);
        Ok(Status::Ok)
    })
}

/// `fmi2DeSerializeFMUstate`.
pub unsafe fn deserialize_fmu_state<M: Model>(
    c: Fmi2Component,
    bytes: *const Fmi2Byte,
    size: usize,
    state: *mut Fmi2FmuState,
) -> Fmi2Status {
    with::<M>(c, Func::DeSerializeFMUstate, |inst| {
        if state.is_null() {
            return Err(null("FMUstate*"));
        }
        let data = slice(bytes as *const u8, size).ok_or_else(|| null("serializedState[]"))?;
        let old = *state;
        if !old.is_null() {
            // Reusing a state the master passes back: it must be ours.
            inst.owned_state(old as *mut FmuState<M>)?;
        }
        let p = inst.deserialize_state(data)?;
        if !old.is_null() {
            inst.free_fmu_state(old as *mut FmuState<M>)?;
        }
        *state = p as Fmi2FmuState;
        Ok(Status::Ok)
    })
}

/// `fmi2GetDirectionalDerivative` (central finite differences on a copy).
pub unsafe fn get_directional_derivative<M: Model>(
    c: Fmi2Component,
    unknowns: *const Fmi2ValueReference,
    n_unknown: usize,
    knowns: *const Fmi2ValueReference,
    n_known: usize,
    dv_known: *const f64,
    dv_unknown: *mut f64,
) -> Fmi2Status {
    with::<M>(c, Func::GetDirectionalDerivative, |inst| {
        if !inst.decl.info.provides_directional_derivative {
            return Err(Fail::Rejected(
                "not provided (providesDirectionalDerivative=\"false\")".to_string(),
            ));
        }
        let u = slice(unknowns, n_unknown).ok_or_else(|| null("vUnknown_ref[]"))?;
        let k = slice(knowns, n_known).ok_or_else(|| null("vKnown_ref[]"))?;
        let dv = slice(dv_known, n_known).ok_or_else(|| null("dvKnown[]"))?;
        let out = slice_mut(dv_unknown, n_unknown).ok_or_else(|| null("dvUnknown[]"))?;
        inst.directional_derivative(u, k, dv, out)
    })
}

/// `fmi2SetRealInputDerivatives`: not supported (`canInterpolateInputs="false"`).
pub unsafe fn set_real_input_derivatives<M: Model>(
    c: Fmi2Component,
    _vr: *const Fmi2ValueReference,
    _n: usize,
    _order: *const Fmi2Integer,
    _value: *const f64,
) -> Fmi2Status {
    with::<M>(c, Func::SetRealInputDerivatives, |_| {
        Err(Fail::Rejected(
            "input derivatives are not supported (canInterpolateInputs=\"false\"); inputs are held constant over a step"
                .to_string(),
        ))
    })
}

/// `fmi2GetRealOutputDerivatives`: not supported (`maxOutputDerivativeOrder="0"`).
pub unsafe fn get_real_output_derivatives<M: Model>(
    c: Fmi2Component,
    _vr: *const Fmi2ValueReference,
    _n: usize,
    _order: *const Fmi2Integer,
    _value: *mut f64,
) -> Fmi2Status {
    with::<M>(c, Func::GetRealOutputDerivatives, |_| {
        Err(Fail::Rejected(
            "output derivatives are not provided (maxOutputDerivativeOrder=\"0\")".to_string(),
        ))
    })
}

/// `fmi2DoStep`.
pub unsafe fn do_step<M: Model>(
    c: Fmi2Component,
    t: f64,
    h: f64,
    _no_set_prior: Fmi2Boolean,
) -> Fmi2Status {
    with::<M>(c, Func::DoStep, |inst| inst.do_step(t, h))
}

/// `fmi2CancelStep`: there is never a step to cancel (the guard says why).
pub unsafe fn cancel_step<M: Model>(c: Fmi2Component) -> Fmi2Status {
    with::<M>(c, Func::CancelStep, |_| Ok(Status::Ok))
}

/// `fmi2GetStatus`.
pub unsafe fn get_status<M: Model>(
    c: Fmi2Component,
    kind: Fmi2StatusKind,
    value: *mut Fmi2Status,
) -> Fmi2Status {
    with::<M>(c, Func::GetStatus, |inst| {
        if value.is_null() {
            return Err(null("value*"));
        }
        let (s, v) = inst.get_status(kind)?;
        if s == Status::Discard {
            inst.log_status(
                Status::Discard,
                "fmi2GetStatus: no asynchronous step is pending",
            );
        } else {
            *value = v as Fmi2Status;
        }
        Ok(s)
    })
}

/// `fmi2GetRealStatus` (`fmi2LastSuccessfulTime`).
pub unsafe fn get_real_status<M: Model>(
    c: Fmi2Component,
    kind: Fmi2StatusKind,
    value: *mut f64,
) -> Fmi2Status {
    with::<M>(c, Func::GetRealStatus, |inst| {
        if value.is_null() {
            return Err(null("value*"));
        }
        let (s, v) = inst.get_real_status(kind)?;
        if s == Status::Ok {
            *value = v;
        }
        Ok(s)
    })
}

/// `fmi2GetIntegerStatus` (FMI 2.0 defines no Integer status).
pub unsafe fn get_integer_status<M: Model>(
    c: Fmi2Component,
    kind: Fmi2StatusKind,
    value: *mut Fmi2Integer,
) -> Fmi2Status {
    with::<M>(c, Func::GetIntegerStatus, |inst| {
        if value.is_null() {
            return Err(null("value*"));
        }
        inst.get_other_status("fmi2GetIntegerStatus", kind)
    })
}

/// `fmi2GetBooleanStatus` (`fmi2Terminated`).
pub unsafe fn get_boolean_status<M: Model>(
    c: Fmi2Component,
    kind: Fmi2StatusKind,
    value: *mut Fmi2Boolean,
) -> Fmi2Status {
    with::<M>(c, Func::GetBooleanStatus, |inst| {
        if value.is_null() {
            return Err(null("value*"));
        }
        let (s, v) = inst.get_boolean_status(kind)?;
        if s == Status::Ok {
            *value = Fmi2Boolean::from(v);
        }
        Ok(s)
    })
}

/// `fmi2GetStringStatus` (`fmi2PendingStatus`: never pending).
pub unsafe fn get_string_status<M: Model>(
    c: Fmi2Component,
    kind: Fmi2StatusKind,
    value: *mut Fmi2String,
) -> Fmi2Status {
    with::<M>(c, Func::GetStringStatus, |inst| {
        if value.is_null() {
            return Err(null("value*"));
        }
        inst.get_other_status("fmi2GetStringStatus", kind)
    })
}

/// Any Model Exchange function: refused with a logged reason.
pub unsafe fn model_exchange_only<M: Model>(c: Fmi2Component, name: &'static str) -> Fmi2Status {
    with::<M>(c, Func::ModelExchange(name), |_| Ok(Status::Ok))
}

fn copy_out(text: &str, buf: *mut c_char, size: usize) -> usize {
    let bytes = text.as_bytes();
    if !buf.is_null() && size > bytes.len() {
        // SAFETY: the caller gave a buffer of `size` bytes.
        unsafe {
            std::ptr::copy_nonoverlapping(bytes.as_ptr(), buf as *mut u8, bytes.len());
            *buf.add(bytes.len()) = 0;
        }
    }
    bytes.len() + 1
}

/// The modelDescription XML, copied into `buf` (with a terminating NUL) if
/// it holds `size` ≥ the returned number of bytes. Returns the size needed,
/// or 0 if the description could not be built.
pub unsafe fn model_description_xml<M: Model>(buf: *mut c_char, size: usize) -> usize {
    catch_unwind(|| {
        let decl = crate::description::Declaration::<M>::new();
        copy_out(
            &model_description::writer::to_xml(&decl.description),
            buf,
            size,
        )
    })
    .unwrap_or(0)
}

/// Declaration problems the XML cannot show (unknown units, ...), one a
/// line; same buffer protocol as [`model_description_xml`].
pub unsafe fn declaration_problems<M: Model>(buf: *mut c_char, size: usize) -> usize {
    catch_unwind(|| {
        let decl = crate::description::Declaration::<M>::new();
        copy_out(
            &crate::description::declaration_problems(&decl).join("\n"),
            buf,
            size,
        )
    })
    .unwrap_or(0)
}

impl<M: Model> Drop for Instance<M> {
    fn drop(&mut self) {
        // Best effort against a component pointer used after fmi2FreeInstance
        // (volatile, so the store is not dropped as dead before the free).
        // SAFETY: writes a field of `self`, which is valid here.
        unsafe { std::ptr::write_volatile(&mut self.magic, 0) };
    }
}
