//! `fmi_rs_model_description`, the extra symbol of every binary of this
//! layer: the packager asks the binary for its own model descriptions.

use crate::description::{model_description, FmiVersion};
use crate::model::Model;
use libc::{c_char, c_int, size_t};
use std::ffi::CStr;
use std::panic::{catch_unwind, AssertUnwindSafe};

/// `fmi_rs_model_description(fmiVersion, generationDateAndTime, buffer,
/// size)`: the model description for FMI `fmiVersion` (2 or 3), with the
/// attribute `generationDateAndTime` if not null, as a NUL-terminated UTF-8
/// string. Returns the size it needs (length + 1), and writes the string if
/// `size` is at least that; returns 0 for an unknown version, a non-UTF-8
/// date or a panic.
///
/// # Safety
/// `generated` is null or a NUL-terminated string; `buffer` is null or
/// `size` writable bytes.
pub unsafe fn model_description_into<M: Model>(
    fmi_version: c_int,
    generated: *const c_char,
    buffer: *mut c_char,
    size: size_t,
) -> size_t {
    let made = catch_unwind(AssertUnwindSafe(|| {
        let version = match fmi_version {
            2 => FmiVersion::Fmi2,
            3 => FmiVersion::Fmi3,
            _ => return None,
        };
        let date = match generated.is_null() {
            true => None,
            // SAFETY: not null: a NUL-terminated string per the contract.
            false => Some(unsafe { CStr::from_ptr(generated) }.to_str().ok()?),
        };
        Some(model_description::<M>(version, date))
    }));
    let Ok(Some(xml)) = made else { return 0 };
    let needed = xml.len() + 1;
    if !buffer.is_null() && size >= needed {
        // SAFETY: `buffer` holds `size >= needed` writable bytes per the contract.
        let out = unsafe { std::slice::from_raw_parts_mut(buffer.cast::<u8>(), needed) };
        out[..xml.len()].copy_from_slice(xml.as_bytes());
        out[xml.len()] = 0;
    }
    needed
}
