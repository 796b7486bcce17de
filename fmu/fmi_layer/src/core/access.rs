//! Arguments of the C API made safe: slices, targets and strings from
//! pointers (null checked), and value references resolved against the
//! declaration, with the checks of a value set to a variable.

use super::machine::State;
use crate::description::fmt_value;
use crate::guards;
use crate::model::Model;
use crate::variable::{Causality, VarType, Variable};
use libc::c_char;
use std::ffi::{CStr, CString};

/// The instance name at `p` (empty for null).
///
/// # Safety
/// A non-null `p` points to a NUL-terminated string.
pub(crate) unsafe fn instance_name(p: *const c_char) -> CString {
    match p.is_null() {
        true => CString::default(),
        // SAFETY: not null, NUL-terminated per the contract.
        false => unsafe { CStr::from_ptr(p) }.to_owned(),
    }
}

/// `n` elements at `p` (`p` may be anything when `n == 0`).
///
/// # Safety
/// A non-null `p` points to `n` initialized `T`s that nothing mutates
/// while the slice lives.
pub(crate) unsafe fn slice<'a, T>(p: *const T, n: usize, what: &str) -> Result<&'a [T], String> {
    match n {
        0 => Ok(&[]),
        _ if p.is_null() => Err(format!("{what} is a null pointer, but {n} elements are expected")),
        // SAFETY: `p` is not null; its `n` elements are valid per the contract.
        _ => Ok(unsafe { std::slice::from_raw_parts(p, n) }),
    }
}

/// `n` writable elements at `p` (`p` may be anything when `n == 0`).
///
/// # Safety
/// A non-null `p` points to `n` writable `T`s (initialized: they are
/// overwritten, not read) that nothing else accesses while the slice lives.
pub(crate) unsafe fn slice_mut<'a, T>(p: *mut T, n: usize, what: &str) -> Result<&'a mut [T], String> {
    match n {
        0 => Ok(&mut []),
        _ if p.is_null() => Err(format!("{what} is a null pointer, but {n} elements are expected")),
        // SAFETY: `p` is not null; its `n` elements are valid per the contract.
        _ => Ok(unsafe { std::slice::from_raw_parts_mut(p, n) }),
    }
}

/// The one writable `T` at `p`.
///
/// # Safety
/// A non-null `p` points to a `T` that nothing else accesses meanwhile.
pub(crate) unsafe fn target<'a, T>(p: *mut T, what: &str) -> Result<&'a mut T, String> {
    // SAFETY: `as_mut` checks for null; the rest is the contract.
    unsafe { p.as_mut() }.ok_or_else(|| format!("{what} is a null pointer"))
}

/// The UTF-8 text of the C string at `p`.
///
/// # Safety
/// A non-null `p` points to a NUL-terminated string that outlives the result.
pub(crate) unsafe fn c_str<'a>(p: *const c_char, what: &str) -> Result<&'a str, String> {
    if p.is_null() {
        return Err(format!("{what} is a null pointer"));
    }
    // SAFETY: not null, NUL-terminated per the contract.
    unsafe { CStr::from_ptr(p) }.to_str().map_err(|_| format!("{what} is not UTF-8"))
}

/// `vr[0..nvr]`, with at most as many entries as there are scalars.
///
/// # Safety
/// As [`slice`].
pub(crate) unsafe fn refs<'a, M: Model>(vr: *const u32, nvr: usize) -> Result<&'a [u32], String> {
    let n = M::scalars().len();
    if nvr > n {
        return Err(format!("nvr = {nvr} exceeds the number of variables ({n})"));
    }
    // SAFETY: per this function's contract.
    unsafe { slice(vr, nvr, "vr") }
}

/// A scalar addressed by a value reference: its variable and component.
#[derive(Clone, Copy)]
pub(crate) struct Target {
    pub(crate) var: &'static Variable,
    pub(crate) k: usize,
    pub(crate) vr: u32,
}

impl Target {
    pub(crate) fn name(&self) -> String {
        self.var.scalar_name(self.k)
    }

    /// The scalar `k` places after this one in the same variable.
    pub(crate) fn element(self, k: usize) -> Target {
        Target { k: self.k + k, vr: self.vr + k as u32, ..self }
    }
}

pub(crate) fn variable<M: Model>(vr: u32) -> Result<Target, String> {
    let scalars = M::scalars();
    let s = scalars
        .get(vr as usize)
        .ok_or_else(|| format!("unknown value reference {vr} (the model has {} variables)", scalars.len()))?;
    Ok(Target { var: &M::VARIABLES[s.var as usize], k: s.k as usize, vr })
}

pub(crate) fn wrong_type(t: Target, wanted: &str) -> String {
    format!("`{}` (vr {}) is of type {:?}, not {wanted}", t.name(), t.vr, t.var.ty)
}

/// The scalar `vr` if it exists and is of type `ty`.
pub(crate) fn typed<M: Model>(vr: u32, ty: VarType) -> Result<Target, String> {
    let t = variable::<M>(vr)?;
    // FMI 2.0 reads and writes an Enumeration as an Integer.
    if t.var.ty == ty || (ty == VarType::Integer && t.var.ty == VarType::Enumeration) {
        Ok(t)
    } else {
        Err(wrong_type(t, &format!("{ty:?}")))
    }
}

/// May scalar `t` take the value `x` in `state`? Outputs never; parameters
/// not after initialization; Reals must be finite; declared min/max hold for
/// Integers and parameters (not for Real inputs, which may overshoot).
pub(crate) fn check_set(t: Target, state: State, x: f64) -> Result<(), String> {
    let (var, name, vr) = (t.var, || t.name(), t.vr);
    match var.causality {
        Causality::Output => return Err(format!("`{}` (vr {vr}) is an output and cannot be set", name())),
        Causality::Parameter if state == State::StepComplete => {
            return Err(format!("`{}` (vr {vr}) is a parameter and cannot be set after initialization", name()))
        }
        _ => {}
    }
    let shown = || fmt_value(var.ty, x);
    if !x.is_finite() {
        return Err(format!("`{}` = {} is not a finite number", name(), shown()));
    }
    if var.ty == VarType::Boolean {
        // The name is formatted only here: a set call builds no String per value.
        guards::boolean_value(var, &name(), vr, x)?;
    }
    if var.ty == VarType::Real && var.causality != Causality::Parameter {
        return Ok(());
    }
    if let Some(min) = var.min.filter(|&min| x < min) {
        return Err(format!("`{}` = {} is below its minimum {}", name(), shown(), fmt_value(var.ty, min)));
    }
    if let Some(max) = var.max.filter(|&max| x > max) {
        return Err(format!("`{}` = {} is above its maximum {}", name(), shown(), fmt_value(var.ty, max)));
    }
    Ok(())
}
