//! The FMU state functions of both APIs: save, restore, free, serialize and
//! deserialize the [`Snapshot`]s behind `FMUstate` pointers.
//!
//! # Safety
//! As [`super::lifecycle`]: every pointer is null or valid for the use the
//! FMI standards describe, and an instance is not used by two threads at once.
#![allow(clippy::missing_safety_doc)] // the section above covers every function

use super::access::{slice, slice_mut, target};
use super::call::call;
use super::machine::{Api, ERR, LIVE};
use super::snapshot::{check, Snapshot};
use crate::ffi::{fmi2OK, fmi2Status};
use crate::model::Model;
use libc::{c_void, size_t};
use std::ptr::null_mut;

/// Stores a new state in `*slot`: in the snapshot it already points to
/// (resolved before `bytes` runs, so a foreign pointer changes nothing), or
/// in a new one. `bytes` may refuse.
///
/// # Safety
/// `*slot` is null or a snapshot pointer of this FMU.
unsafe fn store<M: Model>(
    slot: &mut *mut c_void,
    bytes: impl FnOnce() -> Result<Vec<u8>, String>,
) -> Result<(), String> {
    let reused = match slot.is_null() {
        true => None,
        // SAFETY: not null: a snapshot pointer per the contract (checked by its tag).
        false => Some(unsafe { Snapshot::from_ptr::<M>(*slot)? }),
    };
    match reused {
        Some(snapshot) => snapshot.bytes = bytes()?,
        None => *slot = Snapshot::into_raw::<M>(bytes()?),
    }
    Ok(())
}

/// Saves the whole instance (machine state, times, values, model) except
/// the logging settings. Reuses `*state` if it is not null.
pub(crate) unsafe fn get_fmu_state<M: Model>(
    (api, name): (Api, &str),
    c: *mut c_void,
    state: *mut *mut c_void,
) -> fmi2Status {
    // SAFETY: `c` and `state` are as the caller's contract requires.
    unsafe {
        call::<M>(api, c, name, LIVE, format_args!(""), |inst| {
            store::<M>(target(state, "FMUstate")?, || Ok(inst.save()))?;
            Ok(fmi2OK)
        })
    }
}

pub(crate) unsafe fn set_fmu_state<M: Model>(
    (api, name): (Api, &str),
    c: *mut c_void,
    state: *mut c_void,
) -> fmi2Status {
    // SAFETY: `c` and `state` are as the caller's contract requires.
    unsafe {
        call::<M>(api, c, name, LIVE | ERR, format_args!(""), |inst| {
            inst.restore(&Snapshot::from_ptr::<M>(state)?.bytes)?;
            Ok(fmi2OK)
        })
    }
}

/// Frees `*state` and sets it to null; a null `*state` is ignored.
pub(crate) unsafe fn free_fmu_state<M: Model>(
    (api, name): (Api, &str),
    c: *mut c_void,
    state: *mut *mut c_void,
) -> fmi2Status {
    // SAFETY: `c` and `state` are as the caller's contract requires.
    unsafe {
        call::<M>(api, c, name, LIVE | ERR, format_args!(""), |_| {
            let slot = target(state, "FMUstate")?;
            if !slot.is_null() {
                Snapshot::free::<M>(*slot)?;
                *slot = null_mut();
            }
            Ok(fmi2OK)
        })
    }
}

pub(crate) unsafe fn serialized_fmu_state_size<M: Model>(
    (api, name): (Api, &str),
    c: *mut c_void,
    state: *mut c_void,
    size: *mut size_t,
) -> fmi2Status {
    // SAFETY: `c`, `state` and `size` are as the caller's contract requires.
    unsafe {
        call::<M>(api, c, name, LIVE | ERR, format_args!(""), |_| {
            let bytes = &Snapshot::from_ptr::<M>(state)?.bytes;
            *target(size, "size")? = bytes.len();
            Ok(fmi2OK)
        })
    }
}

/// `size` must be what the serialized-size function gave.
pub(crate) unsafe fn serialize_fmu_state<M: Model>(
    (api, name): (Api, &str),
    c: *mut c_void,
    state: *mut c_void,
    serialized: *mut u8,
    size: size_t,
) -> fmi2Status {
    // SAFETY: `c`, `state` and `serialized` (`size` bytes) are as the caller's contract requires.
    unsafe {
        call::<M>(api, c, name, LIVE | ERR, format_args!("size = {size}"), |_| {
            let bytes = &Snapshot::from_ptr::<M>(state)?.bytes;
            if size != bytes.len() {
                return Err(format!("size = {size}, but the serialized FMU state has {} bytes", bytes.len()));
            }
            slice_mut(serialized, size, "serializedState")?.copy_from_slice(bytes);
            Ok(fmi2OK)
        })
    }
}

/// Checks the bytes completely (format, version, GUID, length, checksum, and
/// the model's part) before making or overwriting `*state`.
pub(crate) unsafe fn deserialize_fmu_state<M: Model>(
    (api, name): (Api, &str),
    c: *mut c_void,
    (serialized, size): (*const u8, size_t),
    state: *mut *mut c_void,
) -> fmi2Status {
    // SAFETY: `c`, `serialized` (`size` bytes) and `state` are as the caller's contract requires.
    unsafe {
        call::<M>(api, c, name, LIVE | ERR, format_args!("size = {size}"), |inst| {
            let bytes = slice(serialized, size, "serializedState")?;
            let slot = target(state, "FMUstate")?;
            store::<M>(slot, || check::<M>(bytes, &inst.guid).map(|()| bytes.to_vec()))?;
            Ok(fmi2OK)
        })
    }
}
