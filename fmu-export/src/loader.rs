//! Loading an FMU's shared library with `dlopen` and driving it through the
//! FMI 2.0 C API: the only `unsafe` code of fmu-export.

use std::ffi::{c_char, c_int, c_uint, c_void, CStr, CString};
use std::path::Path;
use std::sync::Mutex;

/// Every function of the FMI 2.0 API that a co-simulation FMU must export
/// (fmi2Functions.h: common and co-simulation functions).
pub const REQUIRED_SYMBOLS: &[&str] = &[
    "fmi2GetTypesPlatform",
    "fmi2GetVersion",
    "fmi2SetDebugLogging",
    "fmi2Instantiate",
    "fmi2FreeInstance",
    "fmi2SetupExperiment",
    "fmi2EnterInitializationMode",
    "fmi2ExitInitializationMode",
    "fmi2Terminate",
    "fmi2Reset",
    "fmi2GetReal",
    "fmi2GetInteger",
    "fmi2GetBoolean",
    "fmi2GetString",
    "fmi2SetReal",
    "fmi2SetInteger",
    "fmi2SetBoolean",
    "fmi2SetString",
    "fmi2GetFMUstate",
    "fmi2SetFMUstate",
    "fmi2FreeFMUstate",
    "fmi2SerializedFMUstateSize",
    "fmi2SerializeFMUstate",
    "fmi2DeSerializeFMUstate",
    "fmi2GetDirectionalDerivative",
    "fmi2SetRealInputDerivatives",
    "fmi2GetRealOutputDerivatives",
    "fmi2DoStep",
    "fmi2CancelStep",
    "fmi2GetStatus",
    "fmi2GetRealStatus",
    "fmi2GetIntegerStatus",
    "fmi2GetBooleanStatus",
    "fmi2GetStringStatus",
];

type Component = *mut c_void;
type Status = c_int;

/// The logger as we define it: x86-64 SysV and AArch64 pass the five fixed
/// arguments of the standard's variadic logger exactly like a non-variadic
/// call, so a master's non-variadic logger (fmpy does the same) is sound.
type LoggerFn =
    unsafe extern "C" fn(*mut c_void, *const c_char, Status, *const c_char, *const c_char);

#[repr(C)]
struct CallbackFunctions {
    logger: Option<LoggerFn>,
    allocate_memory: Option<unsafe extern "C" fn(usize, usize) -> *mut c_void>,
    free_memory: Option<unsafe extern "C" fn(*mut c_void)>,
    step_finished: Option<unsafe extern "C" fn(*mut c_void, Status)>,
    component_environment: *mut c_void,
}

unsafe extern "C" fn record_log(
    env: *mut c_void,
    _name: *const c_char,
    status: Status,
    cat: *const c_char,
    msg: *const c_char,
) {
    if env.is_null() {
        return;
    }
    let log = &*(env as *const Mutex<Vec<String>>);
    let text = |p: *const c_char| {
        if p.is_null() {
            String::new()
        } else {
            CStr::from_ptr(p).to_string_lossy().into_owned()
        }
    };
    if let Ok(mut l) = log.lock() {
        l.push(format!("[status {status}] [{}] {}", text(cat), text(msg)));
    }
}

unsafe extern "C" fn alloc_memory(n: usize, size: usize) -> *mut c_void {
    libc::calloc(n, size)
}

unsafe extern "C" fn free_memory(p: *mut c_void) {
    libc::free(p)
}

/// A loaded library (closed on drop).
pub struct Library {
    handle: *mut c_void,
}

impl Library {
    /// `dlopen(path, RTLD_NOW | RTLD_LOCAL)`.
    pub fn open(path: &Path) -> Result<Library, String> {
        let c = CString::new(path.as_os_str().as_encoded_bytes())
            .map_err(|_| "path contains NUL".to_string())?;
        // SAFETY: dlopen with a valid C string; the handle is closed in Drop.
        let handle = unsafe { libc::dlopen(c.as_ptr(), libc::RTLD_NOW | libc::RTLD_LOCAL) };
        if handle.is_null() {
            // SAFETY: dlerror returns a thread-local message or NULL.
            let err = unsafe { libc::dlerror() };
            let msg = if err.is_null() {
                "unknown error".into()
            } else {
                unsafe { CStr::from_ptr(err) }
                    .to_string_lossy()
                    .into_owned()
            };
            return Err(format!("dlopen {}: {msg}", path.display()));
        }
        Ok(Library { handle })
    }

    /// The address of `name`, if exported.
    pub fn symbol(&self, name: &str) -> Option<*mut c_void> {
        let c = CString::new(name).ok()?;
        // SAFETY: valid handle and C string.
        let p = unsafe { libc::dlsym(self.handle, c.as_ptr()) };
        (!p.is_null()).then_some(p)
    }

    /// Names from [`REQUIRED_SYMBOLS`] that are missing.
    pub fn missing_symbols(&self) -> Vec<&'static str> {
        REQUIRED_SYMBOLS
            .iter()
            .copied()
            .filter(|s| self.symbol(s).is_none())
            .collect()
    }

    unsafe fn func<T: Copy>(&self, name: &str) -> Result<T, String> {
        let p = self
            .symbol(name)
            .ok_or_else(|| format!("symbol {name} not exported"))?;
        Ok(std::mem::transmute_copy::<*mut c_void, T>(&p))
    }

    /// A `const char* f(void)` string function, e.g. `fmi2GetVersion`.
    pub fn string_fn(&self, name: &str) -> Result<String, String> {
        // SAFETY: the standard declares these as `const char* (void)`.
        unsafe {
            let f: unsafe extern "C" fn() -> *const c_char = self.func(name)?;
            let p = f();
            if p.is_null() {
                return Err(format!("{name} returned NULL"));
            }
            Ok(CStr::from_ptr(p).to_string_lossy().into_owned())
        }
    }

    /// A `size_t f(char*, size_t)` text function of fmu-core (the model's
    /// modelDescription, declaration problems), if the library has it.
    pub fn text_fn(&self, name: &str) -> Option<Result<String, String>> {
        self.symbol(name)?;
        // SAFETY: fmu-core declares these as `size_t (char*, size_t)`.
        Some(unsafe {
            (|| {
                let f: unsafe extern "C" fn(*mut c_char, usize) -> usize = self.func(name)?;
                let n = f(std::ptr::null_mut(), 0);
                if n == 0 {
                    return Err(format!("{name} failed"));
                }
                let mut buf = vec![0u8; n];
                let m = f(buf.as_mut_ptr() as *mut c_char, n);
                if m != n {
                    return Err(format!("{name} changed its size from {n} to {m}"));
                }
                buf.pop();
                String::from_utf8(buf).map_err(|_| format!("{name} returned non-UTF-8 text"))
            })()
        })
    }
}

impl Drop for Library {
    fn drop(&mut self) {
        // SAFETY: the handle came from dlopen.
        unsafe { libc::dlclose(self.handle) };
    }
}

/// Value references of the variables to read after a step, per base type.
#[derive(Debug, Default, Clone)]
pub struct ReadSet {
    /// Real variables (name, vr).
    pub reals: Vec<(String, u32)>,
    /// Integer and Enumeration variables.
    pub integers: Vec<(String, u32)>,
    /// Boolean variables.
    pub booleans: Vec<(String, u32)>,
    /// String variables.
    pub strings: Vec<(String, u32)>,
}

/// What a smoke run needs to know.
pub struct SmokeRun<'a> {
    /// GUID from the modelDescription.
    pub guid: &'a str,
    /// `file:` URI of the resources folder.
    pub resource_uri: &'a str,
    /// Start time.
    pub start: f64,
    /// Communication step.
    pub step: f64,
    /// Variables to read (readable in initialization mode and after the step).
    pub read: &'a ReadSet,
}

/// Instantiates, initialises, steps once and reads every variable. Returns
/// the problems found (with the FMU's log messages attached).
pub fn smoke_run(lib: &Library, run: &SmokeRun) -> Vec<String> {
    let log = Box::new(Mutex::new(Vec::<String>::new()));
    let mut problems = Vec::new();
    // SAFETY: every function pointer type below is the one of fmi2FunctionTypes.h;
    // arrays passed are valid for the lengths given; the component is freed once.
    unsafe {
        let r = (|| -> Result<(), String> {
            type Inst = unsafe extern "C" fn(
                *const c_char,
                c_int,
                *const c_char,
                *const c_char,
                *const CallbackFunctions,
                c_int,
                c_int,
            ) -> Component;
            type Setup = unsafe extern "C" fn(Component, c_int, f64, f64, c_int, f64) -> Status;
            type Plain = unsafe extern "C" fn(Component) -> Status;
            type Free = unsafe extern "C" fn(Component);
            type GetR = unsafe extern "C" fn(Component, *const c_uint, usize, *mut f64) -> Status;
            type GetI = unsafe extern "C" fn(Component, *const c_uint, usize, *mut c_int) -> Status;
            type GetS =
                unsafe extern "C" fn(Component, *const c_uint, usize, *mut *const c_char) -> Status;
            type Step = unsafe extern "C" fn(Component, f64, f64, c_int) -> Status;
            let instantiate: Inst = lib.func("fmi2Instantiate")?;
            let setup: Setup = lib.func("fmi2SetupExperiment")?;
            let enter: Plain = lib.func("fmi2EnterInitializationMode")?;
            let exit: Plain = lib.func("fmi2ExitInitializationMode")?;
            let terminate: Plain = lib.func("fmi2Terminate")?;
            let free: Free = lib.func("fmi2FreeInstance")?;
            let get_real: GetR = lib.func("fmi2GetReal")?;
            let get_integer: GetI = lib.func("fmi2GetInteger")?;
            let get_boolean: GetI = lib.func("fmi2GetBoolean")?;
            let get_string: GetS = lib.func("fmi2GetString")?;
            let do_step: Step = lib.func("fmi2DoStep")?;

            let callbacks = CallbackFunctions {
                logger: Some(record_log),
                allocate_memory: Some(alloc_memory),
                free_memory: Some(free_memory),
                step_finished: None,
                component_environment: &*log as *const Mutex<Vec<String>> as *mut c_void,
            };
            let name = c"fmu-export-check";
            let guid = CString::new(run.guid).map_err(|_| "GUID contains NUL")?;
            let uri = CString::new(run.resource_uri).map_err(|_| "resource URI contains NUL")?;
            let c = instantiate(
                name.as_ptr(),
                1,
                guid.as_ptr(),
                uri.as_ptr(),
                &callbacks,
                0,
                0,
            );
            if c.is_null() {
                return Err("fmi2Instantiate returned NULL".into());
            }
            let go = || -> Result<(), String> {
                let ok = |what: &str, s: Status| {
                    if s <= 1 {
                        Ok(())
                    } else {
                        Err(format!("{what} returned status {s}"))
                    }
                };
                ok("fmi2SetupExperiment", setup(c, 0, 0.0, run.start, 0, 0.0))?;
                ok("fmi2EnterInitializationMode", enter(c))?;
                read_all(
                    c,
                    run.read,
                    get_real,
                    get_integer,
                    get_boolean,
                    get_string,
                    "initialization mode",
                )?;
                ok("fmi2ExitInitializationMode", exit(c))?;
                ok("fmi2DoStep", do_step(c, run.start, run.step, 1))?;
                read_all(
                    c,
                    run.read,
                    get_real,
                    get_integer,
                    get_boolean,
                    get_string,
                    "after one step",
                )?;
                ok("fmi2Terminate", terminate(c))
            };
            let r = go();
            free(c);
            r
        })();
        if let Err(e) = r {
            problems.push(e);
        }
    }
    if !problems.is_empty() {
        if let Ok(l) = log.lock() {
            problems.extend(l.iter().map(|m| format!("  log: {m}")));
        }
    }
    problems
}

#[allow(clippy::too_many_arguments)]
unsafe fn read_all(
    c: Component,
    read: &ReadSet,
    get_real: unsafe extern "C" fn(Component, *const c_uint, usize, *mut f64) -> Status,
    get_integer: unsafe extern "C" fn(Component, *const c_uint, usize, *mut c_int) -> Status,
    get_boolean: unsafe extern "C" fn(Component, *const c_uint, usize, *mut c_int) -> Status,
    get_string: unsafe extern "C" fn(Component, *const c_uint, usize, *mut *const c_char) -> Status,
    when: &str,
) -> Result<(), String> {
    let vrs = |v: &[(String, u32)]| v.iter().map(|(_, r)| *r).collect::<Vec<c_uint>>();
    let r = vrs(&read.reals);
    let mut values = vec![0.0; r.len()];
    if get_real(c, r.as_ptr(), r.len(), values.as_mut_ptr()) > 1 {
        return Err(format!("fmi2GetReal of all Real variables failed ({when})"));
    }
    for ((name, _), v) in read.reals.iter().zip(&values) {
        if !v.is_finite() {
            return Err(format!("Real variable '{name}' is {v} ({when})"));
        }
    }
    let i = vrs(&read.integers);
    let mut ints = vec![0; i.len()];
    if get_integer(c, i.as_ptr(), i.len(), ints.as_mut_ptr()) > 1 {
        return Err(format!(
            "fmi2GetInteger of all Integer/Enumeration variables failed ({when})"
        ));
    }
    let b = vrs(&read.booleans);
    let mut bools = vec![0; b.len()];
    if get_boolean(c, b.as_ptr(), b.len(), bools.as_mut_ptr()) > 1 {
        return Err(format!(
            "fmi2GetBoolean of all Boolean variables failed ({when})"
        ));
    }
    let s = vrs(&read.strings);
    let mut strs = vec![std::ptr::null(); s.len()];
    if get_string(c, s.as_ptr(), s.len(), strs.as_mut_ptr()) > 1 {
        return Err(format!(
            "fmi2GetString of all String variables failed ({when})"
        ));
    }
    if let Some(((name, _), _)) = read.strings.iter().zip(&strs).find(|(_, p)| p.is_null()) {
        return Err(format!("String variable '{name}' is NULL ({when})"));
    }
    Ok(())
}
