//! `cosim-check`: a small FMI 2.0 co-simulation master for the platform checks of `./run test`.
//!
//! It is built for each platform the FMUs ship for (a Windows `.exe` run under wine, an aarch64
//! Linux binary run under qemu-user, the x86-64 Linux binary run natively) and loads that
//! platform's shared libraries straight from the build, so the libraries are run by code of their
//! own platform, not by the bench's Python. It knows nothing about the models: the test writes a
//! plan of value references (from the model descriptions) and compares the recorded signals.
//!
//! ```text
//! cosim-check run PLAN OUT      run the plan, write OUT (little-endian f64, one row per point)
//! cosim-check describe LIB VERSION OUT
//!                               write what LIB declares as its model description (FMI VERSION 2
//!                               or 3, without generation date) into OUT
//! cosim-check kernels           print the RBF kernels this CPU runs and the one the controller
//!                               picks (`Kernel::best()` of fmu/gann, the code the controller
//!                               library of the same target runs), e.g. `portable,avx2 -> avx2`
//! ```
//!
//! A plan is a text file, one directive a line (`#` starts a comment):
//!
//! ```text
//! fmu NAME PATH               # NAME: plant, controller or reference (all three required)
//! link FROM VR TO VR          # Real output of FROM -> Real input of TO, at every point
//! record NAME VR              # a Real output recorded at every point (one column of OUT)
//! steps H N                   # communication step H and N steps (stop time N H)
//! ```
//!
//! Every parameter keeps its default: the default circle task of docs/reference.md. The order is
//! the bench's Gauss–Seidel loop (bench/coupling.py), with x_d from the CircleReference library
//! instead of numpy: initialization as there (the reference's outputs at
//! t_0 after its initialization); at t_k: the controller's inputs from the plant's and the
//! reference's outputs at t_k, controller doStep(t_k, h), the plant's inputs from the controller's
//! new outputs, plant and reference doStep(t_k, h). At t_N the controller steps once more. Row k of
//! OUT holds the plant's and reference's outputs at t_k and the controller's after its doStep(t_k).

#![deny(unsafe_op_in_unsafe_fn)]
#![warn(clippy::undocumented_unsafe_blocks)]

use gann::rbf::Kernel;
use std::ffi::{c_char, c_double, c_int, c_uint, c_void, CStr, CString};
use std::process::ExitCode;
use std::time::Instant;

type Component = *mut c_void;
type Status = c_int;
const OK: Status = 0;
const WARNING: Status = 1;

/// `fmi2CallbackLogger`, taking the text of the layer's `"%s"` format as a sixth fixed argument:
/// on x86-64 (System V and Windows) and on AArch64 Linux the first variadic pointer is passed
/// where a sixth fixed argument goes (the project's FMUs always log `"%s"`, text).
type Logger = unsafe extern "C" fn(*mut c_void, *const c_char, Status, *const c_char, *const c_char, *const c_char);

#[repr(C)]
struct Callbacks {
    logger: Logger,
    allocate: *const c_void,
    free: *const c_void,
    step_finished: *const c_void,
    environment: *mut c_void,
}

unsafe extern "C" fn logger(
    _env: *mut c_void,
    name: *const c_char,
    status: Status,
    category: *const c_char,
    format: *const c_char,
    text: *const c_char,
) {
    let show = |p: *const c_char| {
        if p.is_null() {
            String::new()
        } else {
            // SAFETY: `p` is not null: a C string the FMU passed to its logger.
            unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
        }
    };
    let message = if show(format) == "%s" { show(text) } else { show(format) };
    eprintln!("[{}] status {status} {}: {message}", show(name), show(category));
}

#[cfg(unix)]
mod dynamic {
    use std::ffi::{c_char, c_int, c_void, CStr, CString};
    #[cfg_attr(target_os = "linux", link(name = "dl"))]
    extern "C" {
        fn dlopen(file: *const c_char, flags: c_int) -> *mut c_void;
        fn dlsym(handle: *mut c_void, symbol: *const c_char) -> *mut c_void;
        fn dlerror() -> *const c_char;
    }
    const RTLD_NOW: c_int = 2;

    pub fn open(path: &str) -> Result<*mut c_void, String> {
        let c = CString::new(path).map_err(|e| e.to_string())?;
        // SAFETY: `path` is a NUL-terminated string.
        let h = unsafe { dlopen(c.as_ptr(), RTLD_NOW) };
        if h.is_null() {
            // SAFETY: no precondition.
            let e = unsafe { dlerror() };
            let why = match e.is_null() {
                true => "?".into(),
                // SAFETY: `e` is not null: the loader's error text.
                false => unsafe { CStr::from_ptr(e) }.to_string_lossy().into_owned(),
            };
            return Err(format!("dlopen {path}: {why}"));
        }
        Ok(h)
    }

    pub fn symbol(handle: *mut c_void, name: &CStr) -> *mut c_void {
        // SAFETY: `handle` is an open library, `name` NUL-terminated.
        unsafe { dlsym(handle, name.as_ptr()) }
    }
}

#[cfg(windows)]
mod dynamic {
    use std::ffi::{c_char, c_void, CStr};
    use std::os::windows::ffi::OsStrExt;
    #[link(name = "kernel32")]
    extern "system" {
        fn LoadLibraryW(file: *const u16) -> *mut c_void;
        fn GetProcAddress(module: *mut c_void, name: *const c_char) -> *mut c_void;
        fn GetLastError() -> u32;
    }

    pub fn open(path: &str) -> Result<*mut c_void, String> {
        let wide: Vec<u16> = std::ffi::OsStr::new(path).encode_wide().chain([0]).collect();
        // SAFETY: `path` is a NUL-terminated string.
        let h = unsafe { LoadLibraryW(wide.as_ptr()) };
        if h.is_null() {
            // SAFETY: `path` is a NUL-terminated string.
            return Err(format!("LoadLibraryW {path}: error {}", unsafe { GetLastError() }));
        }
        Ok(h)
    }

    pub fn symbol(handle: *mut c_void, name: &CStr) -> *mut c_void {
        // SAFETY: `handle` is an open library, `name` NUL-terminated.
        unsafe { GetProcAddress(handle, name.as_ptr()) }
    }
}

/// Looks up `name` in `lib` as a function of type `T` (a function pointer type).
fn function<T: Copy>(lib: *mut c_void, name: &str) -> Result<T, String> {
    assert_eq!(std::mem::size_of::<T>(), std::mem::size_of::<*mut c_void>());
    let c = CString::new(name).unwrap();
    let p = dynamic::symbol(lib, &c);
    if p.is_null() {
        return Err(format!("the library exports no {name}"));
    }
    // SAFETY: `T` is the function pointer type of the symbol's C signature (the size is checked).
    Ok(unsafe { std::mem::transmute_copy::<*mut c_void, T>(&p) })
}

type Describe = unsafe extern "C" fn(c_int, *const c_char, *mut c_char, usize) -> usize;

/// The model description `lib` declares (`fmi_rs_model_description`), without generation date.
fn description(lib: *mut c_void, version: c_int) -> Result<String, String> {
    let f: Describe = function(lib, "fmi_rs_model_description")?;
    // SAFETY: a null buffer of size 0, or `buf` of `size` bytes.
    let size = unsafe { f(version, std::ptr::null(), std::ptr::null_mut(), 0) };
    if size == 0 {
        return Err(format!("fmi_rs_model_description({version}) failed"));
    }
    let mut buf = vec![0u8; size];
    // SAFETY: a null buffer of size 0, or `buf` of `size` bytes.
    if unsafe { f(version, std::ptr::null(), buf.as_mut_ptr().cast(), size) } != size {
        return Err("fmi_rs_model_description changed its size".into());
    }
    let text = CStr::from_bytes_until_nul(&buf).map_err(|e| e.to_string())?;
    Ok(text.to_str().map_err(|e| e.to_string())?.to_owned())
}

/// One instance of an FMI 2.0 co-simulation library.
struct Fmu {
    name: String,
    c: Component,
    setup: unsafe extern "C" fn(Component, c_int, c_double, c_double, c_int, c_double) -> Status,
    enter_init: unsafe extern "C" fn(Component) -> Status,
    exit_init: unsafe extern "C" fn(Component) -> Status,
    get_real: unsafe extern "C" fn(Component, *const c_uint, usize, *mut c_double) -> Status,
    set_real: unsafe extern "C" fn(Component, *const c_uint, usize, *const c_double) -> Status,
    do_step: unsafe extern "C" fn(Component, c_double, c_double, c_int) -> Status,
    terminate: unsafe extern "C" fn(Component) -> Status,
    free: unsafe extern "C" fn(Component),
}

type Instantiate = unsafe extern "C" fn(
    *const c_char,
    c_int,
    *const c_char,
    *const c_char,
    *const Callbacks,
    c_int,
    c_int,
) -> Component;

static CALLBACKS: Callbacks = Callbacks {
    logger,
    allocate: std::ptr::null(),
    free: std::ptr::null(),
    step_finished: std::ptr::null(),
    environment: std::ptr::null_mut(),
};
// SAFETY: the callbacks are immutable and only read by the FMUs.
unsafe impl Sync for Callbacks {}

impl Fmu {
    fn load(name: &str, path: &str) -> Result<Fmu, String> {
        let lib = dynamic::open(path)?;
        let xml = description(lib, 2)?;
        let guid = attribute(&xml, "guid").ok_or("no guid in the model description")?;
        let instantiate: Instantiate = function(lib, "fmi2Instantiate")?;
        let (n, g, r) = (CString::new(name).unwrap(), CString::new(guid).unwrap(), CString::new("").unwrap());
        // fmi2CoSimulation = 1, not visible, logging off
        // SAFETY: NUL-terminated strings and callbacks that live for the whole program.
        let c = unsafe { instantiate(n.as_ptr(), 1, g.as_ptr(), r.as_ptr(), &CALLBACKS, 0, 0) };
        if c.is_null() {
            return Err(format!("{name}: fmi2Instantiate failed"));
        }
        Ok(Fmu {
            name: name.to_owned(),
            c,
            setup: function(lib, "fmi2SetupExperiment")?,
            enter_init: function(lib, "fmi2EnterInitializationMode")?,
            exit_init: function(lib, "fmi2ExitInitializationMode")?,
            get_real: function(lib, "fmi2GetReal")?,
            set_real: function(lib, "fmi2SetReal")?,
            do_step: function(lib, "fmi2DoStep")?,
            terminate: function(lib, "fmi2Terminate")?,
            free: function(lib, "fmi2FreeInstance")?,
        })
    }

    fn check(&self, what: &str, status: Status) -> Result<(), String> {
        if status == OK || status == WARNING {
            Ok(())
        } else {
            Err(format!("{}: {what} returned status {status}", self.name))
        }
    }
}

/// The value of `name="..."` in the first element of `xml` that has it.
fn attribute(xml: &str, name: &str) -> Option<String> {
    let key = format!(" {name}=\"");
    let start = xml.find(&key)? + key.len();
    Some(xml[start..].split('"').next()?.to_owned())
}

const NAMES: [&str; 3] = ["plant", "controller", "reference"];

#[derive(Default)]
struct Plan {
    paths: [Option<String>; 3],
    /// (from, vr, to, vr)
    links: Vec<(usize, u32, usize, u32)>,
    records: Vec<(usize, u32)>,
    step: f64,
    n_steps: usize,
}

fn parse(text: &str) -> Result<Plan, String> {
    let mut plan = Plan::default();
    let fmu = |s: &str| NAMES.iter().position(|n| *n == s).ok_or(format!("unknown FMU {s:?}"));
    let num = |s: &str| s.parse::<f64>().map_err(|e| format!("{s:?}: {e}"));
    let vr = |s: &str| s.parse::<u32>().map_err(|e| format!("{s:?}: {e}"));
    for (i, line) in text.lines().enumerate() {
        let words: Vec<&str> = line.split('#').next().unwrap_or("").split_whitespace().collect();
        let bad = || format!("plan line {}: {line:?}", i + 1);
        match words.as_slice() {
            [] => {}
            ["fmu", name, path] => plan.paths[fmu(name)?] = Some((*path).to_owned()),
            ["link", a, ra, b, rb] => plan.links.push((fmu(a)?, vr(ra)?, fmu(b)?, vr(rb)?)),
            ["record", name, r] => plan.records.push((fmu(name)?, vr(r)?)),
            ["steps", h, n] => {
                plan.step = num(h)?;
                plan.n_steps = n.parse().map_err(|e| format!("{n:?}: {e}"))?;
            }
            _ => return Err(bad()),
        }
    }
    if plan.paths.iter().any(Option::is_none) || plan.n_steps == 0 || plan.step.is_nan() || plan.step <= 0.0 {
        return Err("the plan needs the three fmu lines and a steps line".into());
    }
    Ok(plan)
}

fn run(plan: &Plan, out: &str) -> Result<(), String> {
    let fmus: Vec<Fmu> = NAMES
        .iter()
        .zip(&plan.paths)
        .map(|(name, path)| Fmu::load(name, path.as_deref().unwrap()))
        .collect::<Result<_, _>>()?;
    let (plant, controller, reference) = (0, 1, 2);
    let (h, n) = (plan.step, plan.n_steps);
    let duration = n as f64 * h;
    // Values of the outputs the links read, per link.
    let mut buffer = vec![0.0; plan.links.len()];
    let transfer = |to: usize, buffer: &mut [f64]| -> Result<(), String> {
        for (j, &(from, ra, target, rb)) in plan.links.iter().enumerate() {
            if target != to {
                continue;
            }
            let f = &fmus[from];
            // SAFETY: the instance is live and of the library the function came from; the pointers are to live locals.
            f.check("fmi2GetReal", unsafe { (f.get_real)(f.c, &ra, 1, &mut buffer[j]) })?;
            let t = &fmus[to];
            // SAFETY: the instance is live and of the library the function came from; the pointers are to live locals.
            t.check("fmi2SetReal", unsafe { (t.set_real)(t.c, &rb, 1, &buffer[j]) })?;
        }
        Ok(())
    };
    let stops = [duration, duration + h, duration];
    for (f, stop) in fmus.iter().zip(stops) {
        // SAFETY: the instance is live and of the library the function came from; the pointers are to live locals.
        f.check("fmi2SetupExperiment", unsafe { (f.setup)(f.c, 0, 0.0, 0.0, 1, stop) })?;
    }
    for i in [plant, controller, reference] {
        let f = &fmus[i];
        // SAFETY: the instance is live and of the library the function came from; the pointers are to live locals.
        f.check("fmi2EnterInitializationMode", unsafe { (f.enter_init)(f.c) })?;
    }
    for i in [plant, reference] {
        let f = &fmus[i];
        // SAFETY: the instance is live and of the library the function came from; the pointers are to live locals.
        f.check("fmi2ExitInitializationMode", unsafe { (f.exit_init)(f.c) })?;
    }
    transfer(controller, &mut buffer)?;
    let c = &fmus[controller];
    // SAFETY: the instance is live and of the library the function came from; the pointers are to live locals.
    c.check("fmi2ExitInitializationMode", unsafe { (c.exit_init)(c.c) })?;

    let mut rows = Vec::with_capacity((n + 1) * plan.records.len() * 8);
    let started = Instant::now();
    for k in 0..=n {
        let t = k as f64 * h;
        if k > 0 {
            transfer(controller, &mut buffer)?;
        }
        let c = &fmus[controller];
        // SAFETY: the instance is live and of the library the function came from; the pointers are to live locals.
        c.check("fmi2DoStep", unsafe { (c.do_step)(c.c, t, h, 1) })?;
        for &(i, r) in &plan.records {
            let f = &fmus[i];
            let mut v = 0.0;
            // SAFETY: the instance is live and of the library the function came from; the pointers are to live locals.
            f.check("fmi2GetReal", unsafe { (f.get_real)(f.c, &r, 1, &mut v) })?;
            rows.extend_from_slice(&v.to_le_bytes());
        }
        if k == n {
            break;
        }
        transfer(plant, &mut buffer)?;
        for i in [plant, reference] {
            let f = &fmus[i];
            // SAFETY: the instance is live and of the library the function came from; the pointers are to live locals.
            f.check("fmi2DoStep", unsafe { (f.do_step)(f.c, t, h, 1) })?;
        }
    }
    let wall = started.elapsed().as_secs_f64();
    for f in &fmus {
        // SAFETY: the instance is live and of the library the function came from; the pointers are to live locals.
        f.check("fmi2Terminate", unsafe { (f.terminate)(f.c) })?;
        // SAFETY: `f.c` is a live instance of the library `f.free` came from, not used afterwards.
        unsafe { (f.free)(f.c) };
    }
    std::fs::write(out, rows).map_err(|e| format!("{out}: {e}"))?;
    eprintln!("{n} steps of {h} s, {} columns, {wall:.3} s", plan.records.len());
    Ok(())
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().collect();
    let result = match args.iter().map(String::as_str).collect::<Vec<_>>().as_slice() {
        [_, "run", plan, out] => std::fs::read_to_string(plan)
            .map_err(|e| format!("{plan}: {e}"))
            .and_then(|t| parse(&t))
            .and_then(|p| run(&p, out)),
        [_, "describe", lib, version, out] => match version.parse::<c_int>() {
            Ok(v) => dynamic::open(lib)
                .and_then(|l| description(l, v))
                .and_then(|xml| std::fs::write(out, xml).map_err(|e| format!("{out}: {e}"))),
            Err(e) => Err(format!("{version:?}: {e}")),
        },
        [_, "kernels"] => {
            let runs: Vec<&str> = Kernel::ALL.into_iter().filter(|k| k.available()).map(Kernel::name).collect();
            println!("{} -> {}", runs.join(","), Kernel::best().name());
            Ok(())
        }
        _ => Err("usage: cosim-check run PLAN OUT | describe LIB VERSION OUT | kernels".into()),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("cosim-check: {e}");
            ExitCode::FAILURE
        }
    }
}
