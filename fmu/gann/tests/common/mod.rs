//! Which kernels a test runs: every kernel this CPU can run, and a failure
//! (not a skip) when a kernel named in `GANN_REQUIRE_KERNELS` cannot run
//! (`./run test` names every kernel the CPU reports, so a CI machine with
//! AVX-512 cannot skip that kernel silently).

use gann::rbf::Kernel;

/// The environment variable: comma-separated kernel names (`portable`,
/// `avx2`, `avx512`) or `all-detected` (every kernel `Kernel::available`
/// accepts, i.e. nothing beyond what runs anyway).
pub const REQUIRE: &str = "GANN_REQUIRE_KERNELS";

/// The kernels to test given the requirement `spec` (`None`: nothing
/// required) and which kernels can run: all that can, or an error naming
/// a required kernel that cannot (or a name that is not a kernel).
pub fn resolve(spec: Option<&str>, available: impl Fn(Kernel) -> bool) -> Result<Vec<Kernel>, String> {
    let runnable: Vec<Kernel> = Kernel::ALL.into_iter().filter(|&k| available(k)).collect();
    let spec = spec.map(str::trim).unwrap_or("");
    if spec.is_empty() || spec == "all-detected" {
        return Ok(runnable);
    }
    for name in spec.split(',').map(str::trim).filter(|s| !s.is_empty()) {
        let kernel: Kernel = name.parse().map_err(|e| format!("{REQUIRE}: {e}"))?;
        if !runnable.contains(&kernel) {
            return Err(format!("{REQUIRE} requires the {name} kernel, which this CPU cannot run"));
        }
    }
    Ok(runnable)
}

/// [`resolve`] for this CPU and the environment; panics (fails the test) on
/// an unmet requirement. Prints the kernels it returns.
pub fn kernels() -> Vec<Kernel> {
    let spec = std::env::var(REQUIRE).ok();
    let kernels = resolve(spec.as_deref(), Kernel::available).unwrap_or_else(|e| panic!("{e}"));
    let names: Vec<&str> = kernels.iter().map(|k| k.name()).collect();
    println!("kernels tested: {} ({REQUIRE}={})", names.join(", "), spec.as_deref().unwrap_or(""));
    kernels
}
