//! The serialized FMU state: the layer's part (machine state, times, value
//! buffer) and the model's bytes, and the `FMUstate` objects that hold them.
//!
//! Layout: `"FMI2RS"`, format version ([`FORMAT_VERSION`], u32), total
//! length (u64), GUID (length-prefixed; FMI 2.0 and 3.0 alike), machine
//! state (u32), start time, stop time (u32 flag, f64; 0 when undefined),
//! current time, the value buffer (length-prefixed f64s; parameters within
//! min/max, Booleans 0/1), the model's bytes (length-prefixed), then the
//! FNV-1a 64 checksum of all that. Integers little-endian, `f64` bit-exact.
//! Truncated, padded, corrupted, other-version or other-GUID bytes are
//! refused.

use super::instance::{magic, tagged, Instance, Run};
use super::machine::State;
use crate::bytes::{fnv1a64, Reader, Writer};
use crate::guards;
use crate::model::Model;
use libc::c_void;

impl<M: Model> Instance<M> {
    /// The serialized FMU state, laid out as the module doc describes.
    pub(crate) fn save(&self) -> Vec<u8> {
        let mut model = Vec::new();
        self.model.serialize(&mut model);
        let run = &self.run;
        let mut out = FORMAT_MAGIC.to_vec();
        let mut w = Writer(&mut out);
        w.put_u32(FORMAT_VERSION);
        w.put_u64(0); // total length, patched below
        w.put_bytes(self.guid.as_bytes());
        w.put_u32(run.state as u32);
        w.put_f64(run.start_time);
        w.put_u32(run.stop_time.is_some().into());
        w.put_f64(run.stop_time.unwrap_or(0.0));
        w.put_f64(run.time);
        w.put_f64s(&run.values);
        w.put_bytes(&model);
        let len = (out.len() + 8) as u64;
        out[HEADER - 8..HEADER].copy_from_slice(&len.to_le_bytes());
        let sum = fnv1a64(&out);
        out.extend_from_slice(&sum.to_le_bytes());
        out
    }

    /// Restores what [`Self::save`] wrote; on `Err` nothing has changed.
    pub(crate) fn restore(&mut self, bytes: &[u8]) -> Result<(), String> {
        let (mut run, model) = decode::<M>(bytes, &self.guid)?;
        let restoring = run.restoring();
        self.model.deserialize(&run.values, model, &restoring)?;
        self.model.refresh_outputs(&mut run.values, &restoring);
        self.run = run;
        Ok(())
    }
}

const SNAPSHOT: &[u8; 8] = b"fmi2snap";
const FORMAT_MAGIC: &[u8; 6] = b"FMI2RS";
/// Version of the serialized FMU state layout (see the crate doc).
pub const FORMAT_VERSION: u32 = 1;
/// Magic, version and length.
const HEADER: usize = 6 + 4 + 8;

/// Checks serialized bytes completely: the layer's part, then the model's
/// part by deserializing it into a fresh model.
pub(crate) fn check<M: Model>(bytes: &[u8], guid: &str) -> Result<(), String> {
    let (run, model) = decode::<M>(bytes, guid)?;
    M::new().deserialize(&run.values, model, &run.restoring())
}

/// The run and the model's bytes of a serialized state.
fn decode<'a, M: Model>(bytes: &'a [u8], this_guid: &str) -> Result<(Run, &'a [u8]), String> {
    let corrupt = |what: &str| Err(format!("serialized FMU state corrupt: {what}"));
    let Some(rest) = bytes.strip_prefix(FORMAT_MAGIC) else {
        return corrupt("it does not start with \"FMI2RS\"");
    };
    let mut r = Reader::new(rest);
    let version = r.get_u32()?;
    if version != FORMAT_VERSION {
        return Err(format!(
            "serialized FMU state has format version {version}, this FMU reads version {FORMAT_VERSION}"
        ));
    }
    let len = r.get_u64()?;
    if len != bytes.len() as u64 || bytes.len() < HEADER + 8 {
        return Err(format!(
            "serialized FMU state truncated or padded: its length field says {len} bytes, {} given",
            bytes.len()
        ));
    }
    let (body, sum) = bytes.split_at(bytes.len() - 8);
    if fnv1a64(body).to_le_bytes() != sum {
        return corrupt("checksum mismatch");
    }
    let mut r = Reader::new(&body[HEADER..]);
    let guid = r.get_bytes()?;
    if guid != this_guid.as_bytes() {
        return Err(format!(
            "serialized FMU state is of GUID \"{}\", this FMU has GUID \"{this_guid}\"",
            String::from_utf8_lossy(guid),
        ));
    }
    let state = State::from_code(r.get_u32()?)?;
    let start_time = r.get_f64()?;
    let (stop_defined, stop) = (r.get_u32()?, r.get_f64()?);
    let time = r.get_f64()?;
    let values = r.get_f64s()?;
    let model = r.get_bytes()?;
    r.finish()?;
    let stop_time = match stop_defined {
        0 => {
            guards::unused_field("stop time", stop)?;
            None
        }
        1 => Some(stop),
        _ => return corrupt("stop time flag"),
    };
    if values.len() != M::scalars().len() {
        return corrupt(&format!("{} values for {} variables", values.len(), M::scalars().len()));
    }
    if !values.iter().chain([start_time, time].iter()).chain(stop_time.iter()).all(|x| x.is_finite()) {
        return corrupt("non-finite time or value");
    }
    guards::representable_time::<M>("serialized FMU state: start time", start_time)?;
    guards::representable_time::<M>("serialized FMU state: time", time)?;
    if time < start_time {
        return corrupt(&format!("time {time:?} before the start time {start_time:?}"));
    }
    if let Some(stop) = stop_time.filter(|&stop| !(stop > start_time && time <= stop + guards::time_tolerance(stop))) {
        return corrupt(&format!(
            "stop time {stop:?} not after the start time {start_time:?} or before the time {time:?}"
        ));
    }
    if matches!(state, State::Instantiated | State::InitializationMode) && time != start_time {
        return corrupt(&format!("time {time:?} differs from the start time {start_time:?} before initialization"));
    }
    guards::declared_values::<M>(&values)?;
    Ok((Run { state, start_time, stop_time, time, values }, model))
}

/// What an `FMUstate` points to: a state serialized by [`Instance::save`].
#[repr(C)]
pub(crate) struct Snapshot {
    /// `magic::<M>(SNAPSHOT)` while alive (first field: read by [`tagged`]).
    magic: u64,
    pub(crate) bytes: Vec<u8>,
}

impl Snapshot {
    pub(crate) fn into_raw<M: Model>(bytes: Vec<u8>) -> *mut c_void {
        Box::into_raw(Box::new(Snapshot { magic: magic::<M>(SNAPSHOT), bytes })).cast()
    }

    /// The live snapshot behind `p`.
    ///
    /// # Safety
    /// `p` is null or a pointer the importer got from this FMU's
    /// get-FMU-state or deserialize function.
    pub(crate) unsafe fn from_ptr<'a, M: Model>(p: *mut c_void) -> Result<&'a mut Snapshot, String> {
        if p.is_null() {
            return Err("FMUstate is a null pointer".into());
        }
        // SAFETY: a snapshot pointer starts with its `u64` magic (`repr(C)`).
        unsafe { tagged(p, magic::<M>(SNAPSHOT)) }
            .ok_or_else(|| "FMUstate was not made by this FMU or was freed".into())
    }

    /// Frees the snapshot behind `p`.
    ///
    /// # Safety
    /// As [`Self::from_ptr`]; `p` is not used afterwards.
    pub(crate) unsafe fn free<M: Model>(p: *mut c_void) -> Result<(), String> {
        // SAFETY: per this function's contract.
        let snapshot = unsafe { Self::from_ptr::<M>(p)? };
        snapshot.magic = 0;
        // SAFETY: it came from `Box::into_raw` in `into_raw`.
        drop(unsafe { Box::from_raw(snapshot) });
        Ok(())
    }
}
