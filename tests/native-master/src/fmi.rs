//! The FMI 2.0 C API as a C master sees it: types, the function table
//! resolved with `dlsym`, and the callbacks (logger, memory) with a
//! recording component environment.

use std::cell::RefCell;
use std::ffi::{c_char, c_int, c_uint, c_void, CStr, CString};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Mutex;

pub type Component = *mut c_void;
pub type FmuState = *mut c_void;
pub type Vr = c_uint;
pub type Status = c_int;
pub type Boolean = c_int;

pub const OK: Status = 0;
pub const WARNING: Status = 1;
pub const DISCARD: Status = 2;
pub const ERROR: Status = 3;
pub const FATAL: Status = 4;
pub const PENDING: Status = 5;

pub const MODEL_EXCHANGE: c_int = 0;
pub const CO_SIMULATION: c_int = 1;

/// fmi2StatusKind
pub const DO_STEP_STATUS: c_int = 0;
pub const LAST_SUCCESSFUL_TIME: c_int = 2;

pub fn status_name(s: Status) -> String {
    match s {
        OK => "fmi2OK".into(),
        WARNING => "fmi2Warning".into(),
        DISCARD => "fmi2Discard".into(),
        ERROR => "fmi2Error".into(),
        FATAL => "fmi2Fatal".into(),
        PENDING => "fmi2Pending".into(),
        x => format!("<invalid status {x}>"),
    }
}

/// The logger as the FMU calls it. The C type is variadic; the FMUs pass a
/// pre-formatted message and no further arguments, and on x86-64 SysV a
/// non-variadic callee reads the fixed arguments from the same registers.
pub type LoggerFn =
    unsafe extern "C" fn(*mut c_void, *const c_char, Status, *const c_char, *const c_char);

#[repr(C)]
pub struct CallbackFunctions {
    pub logger: Option<LoggerFn>,
    pub allocate_memory: Option<unsafe extern "C" fn(usize, usize) -> *mut c_void>,
    pub free_memory: Option<unsafe extern "C" fn(*mut c_void)>,
    pub step_finished: Option<unsafe extern "C" fn(*mut c_void, Status)>,
    pub component_environment: *mut c_void,
}

macro_rules! api {
    ($($field:ident = $name:literal : fn($($a:ty),*) $(-> $r:ty)?;)*) => {
        /// Every fmi2 function of the co-simulation and common API.
        #[allow(non_snake_case)]
        pub struct Api {
            pub handle: *mut c_void,
            $(pub $field: unsafe extern "C" fn($($a),*) $(-> $r)?,)*
        }

        impl Api {
            pub const NAMES: &'static [&'static str] = &[$($name),*];

            /// `dlopen(path, RTLD_NOW | RTLD_LOCAL)` and `dlsym` of every function.
            #[allow(non_snake_case)]
            pub unsafe fn load(path: &str) -> Result<Api, String> {
                let cpath = CString::new(path).map_err(|e| e.to_string())?;
                let handle = libc::dlopen(cpath.as_ptr(), libc::RTLD_NOW | libc::RTLD_LOCAL);
                if handle.is_null() {
                    return Err(format!("dlopen({path}) failed: {}", dlerror()));
                }
                let mut missing = Vec::new();
                $(
                    let $field = libc::dlsym(handle, concat!($name, "\0").as_ptr() as *const c_char);
                    if $field.is_null() {
                        missing.push($name);
                    }
                )*
                if !missing.is_empty() {
                    libc::dlclose(handle);
                    return Err(format!("{path}: unresolved symbols: {}", missing.join(", ")));
                }
                Ok(Api {
                    handle,
                    $($field: std::mem::transmute::<*mut c_void, unsafe extern "C" fn($($a),*) $(-> $r)?>($field),)*
                })
            }
        }
    };
}

api! {
    get_types_platform = "fmi2GetTypesPlatform": fn() -> *const c_char;
    get_version = "fmi2GetVersion": fn() -> *const c_char;
    set_debug_logging = "fmi2SetDebugLogging": fn(Component, Boolean, usize, *const *const c_char) -> Status;
    instantiate = "fmi2Instantiate": fn(*const c_char, c_int, *const c_char, *const c_char, *const CallbackFunctions, Boolean, Boolean) -> Component;
    free_instance = "fmi2FreeInstance": fn(Component);
    setup_experiment = "fmi2SetupExperiment": fn(Component, Boolean, f64, f64, Boolean, f64) -> Status;
    enter_initialization_mode = "fmi2EnterInitializationMode": fn(Component) -> Status;
    exit_initialization_mode = "fmi2ExitInitializationMode": fn(Component) -> Status;
    terminate = "fmi2Terminate": fn(Component) -> Status;
    reset = "fmi2Reset": fn(Component) -> Status;
    get_real = "fmi2GetReal": fn(Component, *const Vr, usize, *mut f64) -> Status;
    get_integer = "fmi2GetInteger": fn(Component, *const Vr, usize, *mut c_int) -> Status;
    get_boolean = "fmi2GetBoolean": fn(Component, *const Vr, usize, *mut Boolean) -> Status;
    get_string = "fmi2GetString": fn(Component, *const Vr, usize, *mut *const c_char) -> Status;
    set_real = "fmi2SetReal": fn(Component, *const Vr, usize, *const f64) -> Status;
    set_integer = "fmi2SetInteger": fn(Component, *const Vr, usize, *const c_int) -> Status;
    set_boolean = "fmi2SetBoolean": fn(Component, *const Vr, usize, *const Boolean) -> Status;
    set_string = "fmi2SetString": fn(Component, *const Vr, usize, *const *const c_char) -> Status;
    get_fmu_state = "fmi2GetFMUstate": fn(Component, *mut FmuState) -> Status;
    set_fmu_state = "fmi2SetFMUstate": fn(Component, FmuState) -> Status;
    free_fmu_state = "fmi2FreeFMUstate": fn(Component, *mut FmuState) -> Status;
    serialized_fmu_state_size = "fmi2SerializedFMUstateSize": fn(Component, FmuState, *mut usize) -> Status;
    serialize_fmu_state = "fmi2SerializeFMUstate": fn(Component, FmuState, *mut c_char, usize) -> Status;
    de_serialize_fmu_state = "fmi2DeSerializeFMUstate": fn(Component, *const c_char, usize, *mut FmuState) -> Status;
    get_directional_derivative = "fmi2GetDirectionalDerivative": fn(Component, *const Vr, usize, *const Vr, usize, *const f64, *mut f64) -> Status;
    set_real_input_derivatives = "fmi2SetRealInputDerivatives": fn(Component, *const Vr, usize, *const c_int, *const f64) -> Status;
    get_real_output_derivatives = "fmi2GetRealOutputDerivatives": fn(Component, *const Vr, usize, *const c_int, *mut f64) -> Status;
    do_step = "fmi2DoStep": fn(Component, f64, f64, Boolean) -> Status;
    cancel_step = "fmi2CancelStep": fn(Component) -> Status;
    get_status = "fmi2GetStatus": fn(Component, c_int, *mut Status) -> Status;
    get_real_status = "fmi2GetRealStatus": fn(Component, c_int, *mut f64) -> Status;
    get_integer_status = "fmi2GetIntegerStatus": fn(Component, c_int, *mut c_int) -> Status;
    get_boolean_status = "fmi2GetBooleanStatus": fn(Component, c_int, *mut Boolean) -> Status;
    get_string_status = "fmi2GetStringStatus": fn(Component, c_int, *mut *const c_char) -> Status;
}

impl Api {
    /// `dlclose`; returns its result (0 on success).
    pub unsafe fn close(self) -> c_int {
        libc::dlclose(self.handle)
    }
}

pub unsafe fn dlerror() -> String {
    let e = libc::dlerror();
    if e.is_null() {
        "(no dlerror)".into()
    } else {
        CStr::from_ptr(e).to_string_lossy().into_owned()
    }
}

// ------------------------------------------------------------------ logger

/// One logged message.
#[derive(Debug, Clone)]
pub struct Message {
    pub status: Status,
    #[allow(dead_code)] // kept for debugging output
    pub category: String,
    pub text: String,
}

pub struct EnvData {
    /// Messages kept (all of them, or the last `keep`).
    pub messages: Vec<Message>,
    pub keep: usize,
    /// Messages received in total, and per status (0..=5, 6 = invalid).
    pub count: u64,
    pub per_status: [u64; 7],
    /// What was wrong with the logger calls.
    pub problems: Vec<String>,
    /// Set by the master before a call: messages since then are "new".
    pub mark: u64,
}

/// The component environment handed to `fmi2Instantiate`; the logger
/// receives it back and must get exactly this address.
pub struct Env {
    pub instance_name: CString,
    pub categories: Vec<String>,
    pub data: RefCell<EnvData>,
}

static LIVE_ENVS: Mutex<Vec<usize>> = Mutex::new(Vec::new());
/// Logger calls whose componentEnvironment was not a live `Env`.
pub static BAD_ENV_CALLS: AtomicU64 = AtomicU64::new(0);
pub static BAD_ENV_LAST: Mutex<String> = Mutex::new(String::new());

impl Env {
    /// A boxed environment registered as live (its address is what the FMU
    /// must hand back).
    pub fn new(instance_name: &str, categories: Vec<String>, keep: usize) -> Box<Env> {
        let env = Box::new(Env {
            instance_name: CString::new(instance_name).unwrap(),
            categories,
            data: RefCell::new(EnvData {
                messages: Vec::new(),
                keep,
                count: 0,
                per_status: [0; 7],
                problems: Vec::new(),
                mark: 0,
            }),
        });
        LIVE_ENVS.lock().unwrap().push(&*env as *const Env as usize);
        env
    }

    pub fn ptr(&self) -> *mut c_void {
        self as *const Env as *mut c_void
    }

    /// Callback functions with our logger, calloc/free and no stepFinished.
    pub fn callbacks(&self) -> CallbackFunctions {
        CallbackFunctions {
            logger: Some(logger),
            allocate_memory: Some(alloc_mem),
            free_memory: Some(free_mem),
            step_finished: None,
            component_environment: self.ptr(),
        }
    }

    pub fn mark(&self) {
        let mut d = self.data.borrow_mut();
        d.mark = d.count;
    }

    /// Messages logged since the last `mark` (those still kept).
    pub fn since_mark(&self) -> Vec<Message> {
        let d = self.data.borrow();
        let new = (d.count - d.mark) as usize;
        let n = d.messages.len();
        d.messages[n.saturating_sub(new)..].to_vec()
    }

    pub fn count(&self) -> u64 {
        self.data.borrow().count
    }

    pub fn problems(&self) -> Vec<String> {
        self.data.borrow().problems.clone()
    }
}

impl Drop for Env {
    fn drop(&mut self) {
        let me = self as *const Env as usize;
        LIVE_ENVS.lock().unwrap().retain(|p| *p != me);
    }
}

unsafe fn opt_str(p: *const c_char) -> Option<String> {
    (!p.is_null()).then(|| CStr::from_ptr(p).to_string_lossy().into_owned())
}

/// A '%' that a printf-style master would expand ("%%" is a literal '%').
pub fn has_format_directive(s: &str) -> bool {
    let b = s.as_bytes();
    let mut i = 0;
    while i < b.len() {
        if b[i] == b'%' {
            if i + 1 < b.len() && b[i + 1] == b'%' {
                i += 2;
                continue;
            }
            return true;
        }
        i += 1;
    }
    false
}

pub unsafe extern "C" fn logger(
    env: *mut c_void,
    instance_name: *const c_char,
    status: Status,
    category: *const c_char,
    message: *const c_char,
) {
    let live = LIVE_ENVS.lock().unwrap().contains(&(env as usize));
    if !live {
        BAD_ENV_CALLS.fetch_add(1, Ordering::Relaxed);
        *BAD_ENV_LAST.lock().unwrap() = format!(
            "componentEnvironment {env:p} is not the pointer passed to fmi2Instantiate; message: {:?}",
            opt_str(message)
        );
        return;
    }
    let env = &*(env as *const Env);
    let Ok(mut d) = env.data.try_borrow_mut() else {
        // Re-entrant call while the master itself reads the environment:
        // cannot happen with a synchronous FMU.
        BAD_ENV_CALLS.fetch_add(1, Ordering::Relaxed);
        return;
    };
    let name = opt_str(instance_name);
    let cat = opt_str(category);
    let text = opt_str(message);
    let mut problems = Vec::new();
    if name.as_deref() != Some(env.instance_name.to_str().unwrap()) {
        problems.push(format!(
            "logger got instanceName {:?}, expected {:?}",
            name, env.instance_name
        ));
    }
    match &cat {
        None => problems.push("logger got category NULL".into()),
        Some(c) if !env.categories.is_empty() && !env.categories.contains(c) => {
            problems.push(format!("logger got undeclared category {c:?}"))
        }
        _ => {}
    }
    match &text {
        None => problems.push("logger got message NULL".into()),
        Some(t) if t.trim().is_empty() => problems.push("logger got an empty message".into()),
        Some(t) if has_format_directive(t) => problems.push(format!(
            "message contains a '%' directive that a printf-style logger would expand: {t:?}"
        )),
        _ => {}
    }
    if !(OK..=PENDING).contains(&status) {
        problems.push(format!("logger got invalid status {status}"));
    }
    d.count += 1;
    d.per_status[status.clamp(0, 6) as usize] += 1;
    for p in problems {
        if d.problems.len() < 50 {
            d.problems.push(p);
        }
    }
    if d.keep > 0 {
        if d.messages.len() >= d.keep {
            let k = d.keep / 2;
            d.messages.drain(..k);
        }
        d.messages.push(Message {
            status,
            category: cat.unwrap_or_default(),
            text: text.unwrap_or_default(),
        });
    }
}

pub unsafe extern "C" fn alloc_mem(n: usize, size: usize) -> *mut c_void {
    libc::calloc(n, size)
}

pub unsafe extern "C" fn free_mem(p: *mut c_void) {
    libc::free(p)
}

pub fn bad_env_report() -> Option<String> {
    let n = BAD_ENV_CALLS.load(Ordering::Relaxed);
    (n > 0).then(|| {
        format!(
            "{n} logger call(s) with a wrong componentEnvironment; last: {}",
            BAD_ENV_LAST.lock().unwrap()
        )
    })
}
