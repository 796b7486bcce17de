//! FMU states, serialization, reset, and instances on several threads.

use crate::harness::{Fmu, OK};
use crate::lag::*;
use crate::*;
use fmi_layer::bytes::fnv1a64;
use fmi_layer::ffi::*;
use std::ptr::null_mut;

/// An Euler run with a nontrivial state at t = 0.5.
fn halfway() -> Fmu {
    let fmu = Fmu::new(false);
    run_halfway(&fmu);
    fmu
}

/// From instantiated: parameters, setup, initialization and 10 steps of 0.05 s.
fn run_halfway(fmu: &Fmu) {
    assert_eq!(fmu.set_real(T, 0.3), OK);
    assert_eq!(fmu.set_integer(N, 3), OK);
    assert_eq!(fmu.set_real(U, 1.0), OK);
    assert_eq!(fmu.setup(0.0, Some(2.0)), OK);
    fmu.initialize();
    fmu.run(0.05, 10);
}

/// The rest of a run after [`halfway`], with an input change.
fn finish(fmu: &Fmu) -> Vec<f64> {
    let mut ys = fmu.run(0.05, 5);
    assert_eq!(fmu.set_real(U, -1.0), OK);
    ys.extend(fmu.run(0.1, 5));
    ys.push(f64::from(fmu.get_integer(STEPS)));
    ys
}

#[test]
fn restoring_a_state_repeats_the_run_exactly() {
    let fmu = halfway();
    let s = fmu.save();
    let first = finish(&fmu);
    assert_eq!(unsafe { fmi2SetFMUstate(fmu.c, s) }, OK);
    assert!((fmu.time() - 0.5).abs() < 1e-12);
    assert_eq!(fmu.get_real(U), 1.0, "inputs are part of the state");
    assert_eq!(finish(&fmu), first);

    let bytes = fmu.serialize(s);
    let other = Fmu::new(false);
    let mut s2 = null_mut();
    assert_eq!(other.deserialize(&bytes, &mut s2), OK);
    assert_eq!(unsafe { fmi2SetFMUstate(other.c, s2) }, OK, "{}", other.last_error());
    assert_eq!(other.state(), "stepComplete");
    assert_eq!(finish(&other), first, "restored into another instance");
    assert_eq!(other.serialize(s2), bytes);
    other.free_state(s2);
    fmu.free_state(s);
}

#[test]
fn get_fmu_state_reuses_a_given_state() {
    let fmu = halfway();
    let mut s = fmu.save();
    let early = fmu.serialize(s);
    fmu.run(0.05, 1);
    let kept = s;
    assert_eq!(unsafe { fmi2GetFMUstate(fmu.c, &mut s) }, OK);
    assert_eq!(s, kept);
    assert_ne!(fmu.serialize(s), early);
    let mut foreign = [0u64; 4].as_mut_ptr() as fmi2FMUstate;
    fmu.assert_error(unsafe { fmi2GetFMUstate(fmu.c, &mut foreign) }, "FMUstate was not made by this FMU or was freed");
    fmu.assert_error(unsafe { fmi2SetFMUstate(fmu.c, foreign) }, "FMUstate was not made by this FMU");
    fmu.assert_error(unsafe { fmi2FreeFMUstate(fmu.c, &mut foreign) }, "FMUstate was not made by this FMU");
    fmu.assert_error(unsafe { fmi2GetFMUstate(fmu.c, null_mut()) }, "FMUstate is a null pointer");
    let mut size = 0;
    fmu.assert_error(unsafe { fmi2SerializedFMUstateSize(fmu.c, s, null_mut()) }, "size is a null pointer");
    assert_eq!(unsafe { fmi2SerializedFMUstateSize(fmu.c, s, &mut size) }, OK);
    let mut buffer = vec![0u8; size + 1];
    fmu.assert_error(
        unsafe { fmi2SerializeFMUstate(fmu.c, s, buffer.as_mut_ptr().cast(), size + 1) },
        &format!("size = {}, but the serialized FMU state has {size} bytes", size + 1),
    );
    fmu.assert_error(unsafe { fmi2SerializeFMUstate(fmu.c, s, null_mut(), size) }, "serializedState is a null pointer");
    fmu.free_state(s);
    fmu.free_state(null_mut());
}

#[test]
fn a_state_includes_the_machine_state() {
    let fmu = Fmu::new(false);
    assert_eq!(fmu.set_real(T, 0.5), OK);
    let s = fmu.save();
    fmu.initialize();
    fmu.run(0.1, 2);
    assert_eq!(unsafe { fmi2SetFMUstate(fmu.c, s) }, OK);
    assert_eq!(fmu.state(), "instantiated");
    assert_eq!(fmu.setup(0.0, None), OK);
    assert_eq!(unsafe { fmi2EnterInitializationMode(fmu.c) }, OK);
    assert_eq!(fmu.get_real(T), 0.5);
    fmu.free_state(s);
}

/// Rewrites the length field and the checksum of serialized bytes.
fn reseal(bytes: &mut Vec<u8>) {
    bytes.truncate(bytes.len() - 8);
    let len = (bytes.len() + 8) as u64;
    bytes[10..18].copy_from_slice(&len.to_le_bytes());
    let sum = fnv1a64(bytes);
    bytes.extend_from_slice(&sum.to_le_bytes());
}

#[test]
fn bad_bytes_are_rejected_and_change_nothing() {
    let fmu = halfway();
    let s = fmu.save();
    let bytes = fmu.serialize(s);
    let reference = finish(&halfway());
    let mut slot = s;
    let mut rejected = |bad: &[u8], part: &str| {
        let mut fresh = null_mut();
        fmu.assert_error(fmu.deserialize(bad, &mut fresh), part);
        assert!(fresh.is_null(), "no state made");
        fmu.assert_error(fmu.deserialize(bad, &mut slot), part);
        assert_eq!(slot, s);
    };
    for i in 0..bytes.len() {
        let mut bad = bytes.clone();
        bad[i] ^= 0xff;
        rejected(&bad, "fmi2DeSerializeFMUstate: serialized");
    }
    for n in 0..bytes.len() {
        rejected(&bytes[..n], "fmi2DeSerializeFMUstate: serialized");
    }
    rejected(&[bytes.as_slice(), &[0]].concat(), "truncated or padded");

    let mut version = bytes.clone();
    version[6..10].copy_from_slice(&2u32.to_le_bytes());
    reseal(&mut version);
    rejected(&version, "serialized FMU state has format version 2, this FMU reads version 1");

    let mut guid = bytes.clone();
    let at =
        guid.windows(fmi_layer::guid::<Lag>().len()).position(|w| w == fmi_layer::guid::<Lag>().as_bytes()).unwrap();
    guid[at + 1] = b'g';
    reseal(&mut guid);
    rejected(&guid, "serialized FMU state is of GUID \"{g");

    // The model's part: y (f64) and steps (u32), 12 bytes before the checksum.
    let mut model = bytes.clone();
    let end = model.len() - 8;
    model.remove(end - 1);
    model[end - 20..end - 12].copy_from_slice(&11u64.to_le_bytes());
    reseal(&mut model);
    rejected(&model, "serialized state truncated");

    rejected(&[], "does not start with \"FMI2RS\"");
    fmu.assert_error(
        unsafe { fmi2DeSerializeFMUstate(fmu.c, std::ptr::null(), 4, &mut slot) },
        "serializedState is a null pointer",
    );
    let null_slot = std::ptr::null_mut();
    fmu.assert_error(
        unsafe { fmi2DeSerializeFMUstate(fmu.c, bytes.as_ptr().cast(), bytes.len(), null_slot) },
        "FMUstate is a null pointer",
    );

    assert_eq!(fmu.serialize(s), bytes, "the given state is unchanged");
    assert_eq!(unsafe { fmi2SetFMUstate(fmu.c, s) }, OK);
    assert_eq!(finish(&fmu), reference, "the instance is unchanged");
    fmu.free_state(s);
}

#[test]
fn reset_gives_the_same_run_again() {
    let fmu = halfway();
    let first = finish(&fmu);
    assert_eq!(unsafe { fmi2SetDebugLogging(fmu.c, fmi2True, 1, [c"logCalls".as_ptr()].as_ptr()) }, OK);
    assert_eq!(unsafe { fmi2Reset(fmu.c) }, OK);
    assert_eq!(fmu.state(), "instantiated");
    assert_eq!(unsafe { fmi2EnterInitializationMode(fmu.c) }, OK);
    assert_eq!(fmu.get_real(T), 1.0, "start values are back");
    assert_eq!(unsafe { fmi2Reset(fmu.c) }, OK);
    run_halfway(&fmu);
    assert_eq!(finish(&fmu), first);
    assert!(fmu.messages().iter().any(|m| m.text.starts_with("fmi2DoStep(")), "logging settings kept");
}

#[test]
fn instances_on_two_threads() {
    let run = |tau: f64| {
        let fmu = Fmu::new(false);
        assert_eq!(fmu.set_real(T, tau), OK);
        assert_eq!(fmu.set_real(U, 1.0), OK);
        fmu.initialize();
        let mut ys = Vec::new();
        for _ in 0..200 {
            let s = fmu.save();
            ys.extend(fmu.run(0.01, 1));
            fmu.free_state(s);
        }
        ys
    };
    let alone = (run(0.2), run(0.7));
    let a = std::thread::spawn(move || run(0.2));
    let b = std::thread::spawn(move || run(0.7));
    assert_eq!((a.join().unwrap(), b.join().unwrap()), alone);
    let moved = halfway();
    let reference = finish(&halfway());
    assert_eq!(std::thread::spawn(move || finish(&moved)).join().unwrap(), reference, "an instance moves threads");
}
