//! Property-based fuzzing of the layer (proptest): random sequences of FMI
//! calls with random (often extreme or invalid) arguments and mutated FMU
//! state bytes, checked against the state machine written as data
//! (`fmi2_state_machine.txt`) and against the layer's argument guards.
//!
//! Properties, after every call:
//! * the status is the one the machine and the guards allow: a call outside
//!   its states, or with an argument a guard must refuse, returns fmi2Error;
//! * a refused call changes nothing (the serialized instance is bit-identical),
//!   except a step refused by the output guard, which enters state `error`;
//! * the output invariant: after fmi2OK / fmi2Warning no output is non-finite.
//!
//! Cases: `FMI2_FUZZ_CASES` (default [`CI_CASES`]); seed: `FMI2_FUZZ_SEED`
//! (default: drawn from the clock), printed on failure.

use crate::harness::Fmu;
use crate::lag::*;
use crate::*;
use fmi_layer::ffi::*;
use proptest::prelude::*;
use proptest::test_runner::{Config, RngAlgorithm, TestCaseError, TestRng, TestRunner};
use std::ptr::null_mut;

/// Cases per CI run (each up to [`MAX_CALLS`] calls).
pub const CI_CASES: u32 = 400;
const MAX_CALLS: usize = 40;

const STATES: [&str; 5] = ["instantiated", "initializationMode", "stepComplete", "terminated", "error"];

/// `fmi2_state_machine.txt`: for each function (with `:parameter` /
/// `:input` for the setters), the allowed states and the state after fmi2OK.
pub struct Machine(Vec<(String, Vec<(String, String)>)>);

impl Machine {
    pub fn load() -> Machine {
        let text = include_str!("../../fmi2_state_machine.txt");
        let rows = text
            .lines()
            .filter(|l| !l.starts_with('#') && !l.trim().is_empty())
            .map(|l| {
                let mut words = l.split_whitespace();
                let name = words.next().unwrap().to_string();
                let states = words
                    .map(|w| match w.split_once('>') {
                        Some((from, to)) => (from.to_string(), to.to_string()),
                        None => (w.to_string(), w.to_string()),
                    })
                    .collect();
                (name, states)
            })
            .collect();
        Machine(rows)
    }

    /// The state after fmi2OK of `function` in `state`, or `None` if the
    /// call is not allowed there.
    pub fn next(&self, function: &str, state: &str) -> Option<&str> {
        let (_, states) =
            self.0.iter().find(|(n, _)| n == function).unwrap_or_else(|| panic!("{function} is not in the machine"));
        states.iter().find(|(from, _)| from == state).map(|(_, to)| to.as_str())
    }
}

/// One FMI call of a fuzz case.
#[derive(Clone, Debug)]
pub enum Op {
    Setup {
        tol_defined: i32,
        tol: f64,
        start: f64,
        stop_defined: i32,
        stop: f64,
    },
    Enter,
    Exit,
    Terminate,
    Reset,
    SetReal {
        vr: u32,
        x: f64,
    },
    SetInteger {
        vr: u32,
        x: i32,
    },
    SetBoolean {
        vr: u32,
        x: i32,
    },
    /// `fmi2DoStep(time + dt, h, flag)`.
    DoStep {
        dt: f64,
        h: f64,
        flag: i32,
    },
    Save,
    /// `fmi2SetFMUstate` of saved state `k % saved`.
    Restore {
        k: usize,
    },
    /// Serialize saved state `k`, set byte `at % len` to `byte`, with the
    /// checksum recomputed if `resum`, deserialize and restore it.
    Mutate {
        k: usize,
        at: usize,
        byte: u8,
        resum: bool,
    },
}

/// Reals that break things: NaN, infinities, the extremes, subnormals.
fn real() -> impl Strategy<Value = f64> {
    prop_oneof![
        4 => -20.0..20.0f64,
        1 => any::<f64>(),
        2 => prop::sample::select(vec![
            f64::NAN, f64::INFINITY, f64::NEG_INFINITY, 0.0, -0.0, f64::MAX, f64::MIN, 1e308, -1e308,
            f64::MIN_POSITIVE, 5e-324, -5e-324, 1e-300, 1e300, 1e-3, 1e3,
        ]),
    ]
}

/// fmi2Boolean arguments: mostly valid.
fn boolean() -> impl Strategy<Value = i32> {
    prop_oneof![4 => 0..=1i32, 1 => prop::sample::select(vec![2, -1, 7, i32::MAX, i32::MIN])]
}

fn step_size() -> impl Strategy<Value = f64> {
    prop_oneof![4 => 1e-3..0.5f64, 1 => real(), 1 => prop::sample::select(vec![1e-12, 1e-10, 2e-9, 5e-324])]
}

fn op() -> impl Strategy<Value = Op> {
    let vr = 0..10u32;
    prop_oneof![
        2 => (boolean(), real(), real(), boolean(), real())
            .prop_map(|(tol_defined, tol, start, stop_defined, stop)| Op::Setup { tol_defined, tol, start, stop_defined, stop }),
        2 => Just(Op::Enter),
        2 => Just(Op::Exit),
        1 => Just(Op::Terminate),
        1 => Just(Op::Reset),
        4 => (vr.clone(), prop_oneof![3 => real(), 1 => extreme()]).prop_map(|(vr, x)| Op::SetReal { vr, x }),
        1 => (vr.clone(), -3..120i32).prop_map(|(vr, x)| Op::SetInteger { vr, x }),
        2 => (vr, boolean()).prop_map(|(vr, x)| Op::SetBoolean { vr, x }),
        8 => (prop_oneof![6 => Just(0.0), 1 => real()], step_size(), boolean())
            .prop_map(|(dt, h, flag)| Op::DoStep { dt, h, flag }),
        1 => Just(Op::Save),
        1 => any::<usize>().prop_map(|k| Op::Restore { k }),
        1 => (any::<usize>(), any::<usize>(), any::<u8>(), any::<bool>())
            .prop_map(|(k, at, byte, resum)| Op::Mutate { k, at, byte, resum }),
    ]
}

/// Magnitudes that overflow when added or scaled.
fn extreme() -> impl Strategy<Value = f64> {
    prop::sample::select(vec![f64::MAX, f64::MIN, 1e308, -1e308, 1.5e308, -1.5e308])
}

/// A valid start (set up, some parameters and inputs, initialized) followed
/// by random calls, or random calls alone.
fn case() -> impl Strategy<Value = Vec<Op>> {
    let set =
        (prop::sample::select(vec![T, U, Y0, EXACT]), prop_oneof![real(), extreme()]).prop_map(|(vr, x)| match vr {
            EXACT => Op::SetBoolean { vr, x: i32::from(x > 0.0) },
            _ => Op::SetReal { vr, x },
        });
    let started =
        (prop::collection::vec(set, 0..4), prop::collection::vec(op(), 1..MAX_CALLS)).prop_map(|(sets, ops)| {
            let setup = Op::Setup { tol_defined: 0, tol: 0.0, start: 0.0, stop_defined: 0, stop: 0.0 };
            [vec![setup, Op::Enter], sets, vec![Op::Exit], ops].concat()
        });
    prop_oneof![1 => prop::collection::vec(op(), 1..MAX_CALLS), 2 => started]
}

/// What the fuzzer knows of the instance: the machine state and the times.
#[derive(Clone, Debug, PartialEq)]
struct Tracked {
    state: String,
    start: f64,
    time: f64,
    stop: Option<f64>,
}

impl Tracked {
    fn new() -> Tracked {
        Tracked { state: "instantiated".into(), start: 0.0, time: 0.0, stop: None }
    }
}

fn tolerance(t: f64) -> f64 {
    1e-9 * t.abs().max(1.0) + 1e-12
}

fn is_bool(b: i32) -> bool {
    b == 0 || b == 1
}

/// Why the layer must refuse `op` in `now` (a guard), if it must.
fn guard(op: &Op, now: &Tracked) -> Option<&'static str> {
    let set = |vr: u32, ty: fmi_layer::VarType, x: f64| -> Option<&'static str> {
        let Some(v): Option<fmi_layer::Variable> = var_of(vr) else { return Some("unknown value reference") };
        if v.ty != ty {
            return Some("wrong type");
        }
        if v.causality == fmi_layer::Causality::Output {
            return Some("output");
        }
        if v.causality == fmi_layer::Causality::Parameter && now.state == "stepComplete" {
            return Some("parameter after initialization");
        }
        if !x.is_finite() {
            return Some("non-finite value");
        }
        if ty == fmi_layer::VarType::Boolean && !(x == 0.0 || x == 1.0) {
            return Some("Boolean other than fmi2True / fmi2False");
        }
        let ranged = ty == fmi_layer::VarType::Integer || v.causality == fmi_layer::Causality::Parameter;
        if ranged && (v.min.is_some_and(|m| x < m) || v.max.is_some_and(|m| x > m)) {
            return Some("out of range");
        }
        None
    };
    match *op {
        Op::Setup { tol_defined, tol, start, stop_defined, stop } => {
            if !is_bool(tol_defined) || !is_bool(stop_defined) {
                Some("Boolean flag other than fmi2True / fmi2False")
            } else if tol_defined == 1 && !(tol.is_finite() && tol > 0.0) {
                Some("tolerance not finite and > 0")
            } else if !start.is_finite() || (stop_defined == 1 && !(stop.is_finite() && stop > start)) {
                Some("bad start or stop time")
            } else {
                None
            }
        }
        Op::SetReal { vr, x } => set(vr, fmi_layer::VarType::Real, x),
        Op::SetInteger { vr, x } => set(vr, fmi_layer::VarType::Integer, f64::from(x)),
        Op::SetBoolean { vr, x } => set(vr, fmi_layer::VarType::Boolean, f64::from(x)),
        Op::DoStep { dt, h, flag } => {
            let t = now.time + dt;
            if !is_bool(flag) {
                Some("Boolean flag other than fmi2True / fmi2False")
            } else if !(h.is_finite() && h > tolerance(t)) {
                Some("step size not longer than the time resolution")
            } else if !(t.is_finite() && (t - now.time).abs() <= tolerance(t)) {
                Some("wrong communication point")
            } else if now.stop.is_some_and(|s| t + h > s + tolerance(s)) {
                Some("beyond the stop time")
            } else {
                None
            }
        }
        _ => None,
    }
}

fn var_of(vr: u32) -> Option<fmi_layer::Variable> {
    let s = <Lag as fmi_layer::Model>::scalars().get(vr as usize)?;
    Some(<Lag as fmi_layer::Model>::VARIABLES[s.var as usize])
}

/// The machine's name of the call (`:parameter` / `:input` for setters).
fn function(op: &Op) -> String {
    let setter = |name: &str, vr: u32| match var_of(vr).map(|v| v.causality) {
        Some(fmi_layer::Causality::Parameter) => format!("{name}:parameter"),
        _ => format!("{name}:input"),
    };
    match op {
        Op::Setup { .. } => "fmi2SetupExperiment".into(),
        Op::Enter => "fmi2EnterInitializationMode".into(),
        Op::Exit => "fmi2ExitInitializationMode".into(),
        Op::Terminate => "fmi2Terminate".into(),
        Op::Reset => "fmi2Reset".into(),
        Op::SetReal { vr, .. } => setter("fmi2SetReal", *vr),
        Op::SetInteger { vr, .. } => setter("fmi2SetInteger", *vr),
        Op::SetBoolean { vr, .. } => setter("fmi2SetBoolean", *vr),
        Op::DoStep { .. } => "fmi2DoStep".into(),
        Op::Save => "fmi2GetFMUstate".into(),
        Op::Restore { .. } | Op::Mutate { .. } => "fmi2SetFMUstate".into(),
    }
}

/// The serialized instance (`None` where fmi2GetFMUstate is not allowed).
fn fingerprint(fmu: &Fmu) -> Option<Vec<u8>> {
    let mut s = null_mut();
    if unsafe { fmi2GetFMUstate(fmu.c, &mut s) } != fmi2OK {
        return None;
    }
    let bytes = fmu.serialize(s);
    fmu.free_state(s);
    Some(bytes)
}

/// Every output of the lag, if the state allows reading them.
fn outputs(fmu: &Fmu) -> Option<[f64; 2]> {
    let (vr, mut out) = ([Y, STEPS], [0.0; 1]);
    let mut steps = [0; 1];
    let ok = unsafe { fmi2GetReal(fmu.c, &vr[0], 1, out.as_mut_ptr()) } == fmi2OK
        && unsafe { fmi2GetInteger(fmu.c, &vr[1], 1, steps.as_mut_ptr()) } == fmi2OK;
    ok.then(|| [out[0], f64::from(steps[0])])
}

fn fnv1a64(data: &[u8]) -> u64 {
    fmi_layer::bytes::fnv1a64(data)
}

/// Runs one fuzz case: the calls `ops` on a fresh instance.
fn run_case(machine: &Machine, ops: &[Op]) -> Result<(), TestCaseError> {
    let fmu = Fmu::new(false);
    let mut now = Tracked::new();
    let mut saved: Vec<(fmi2FMUstate, Tracked)> = Vec::new();
    let result = (|| {
        for (i, op) in ops.iter().enumerate() {
            let before = fingerprint(&fmu);
            let name = function(op);
            let allowed = machine.next(&name, &now.state).map(str::to_string);
            let mut restored: Option<Tracked> = None;
            let status = unsafe {
                match *op {
                    Op::Setup { tol_defined, tol, start, stop_defined, stop } => {
                        fmi2SetupExperiment(fmu.c, tol_defined, tol, start, stop_defined, stop)
                    }
                    Op::Enter => fmi2EnterInitializationMode(fmu.c),
                    Op::Exit => fmi2ExitInitializationMode(fmu.c),
                    Op::Terminate => fmi2Terminate(fmu.c),
                    Op::Reset => fmi2Reset(fmu.c),
                    Op::SetReal { vr, x } => fmi2SetReal(fmu.c, &vr, 1, &x),
                    Op::SetInteger { vr, x } => fmi2SetInteger(fmu.c, &vr, 1, &x),
                    Op::SetBoolean { vr, x } => fmi2SetBoolean(fmu.c, &vr, 1, &x),
                    Op::DoStep { dt, h, flag } => fmi2DoStep(fmu.c, now.time + dt, h, flag),
                    Op::Save => {
                        let mut s = null_mut();
                        let status = fmi2GetFMUstate(fmu.c, &mut s);
                        if status == fmi2OK {
                            saved.push((s, now.clone()));
                        }
                        status
                    }
                    Op::Restore { k } => match saved.get(k % saved.len().max(1)) {
                        None => continue,
                        Some((s, t)) => {
                            restored = Some(t.clone());
                            fmi2SetFMUstate(fmu.c, *s)
                        }
                    },
                    Op::Mutate { k, at, byte, resum } => {
                        let Some((s, _)) = saved.get(k % saved.len().max(1)) else { continue };
                        let mut bytes = fmu.serialize(*s);
                        let at = at % bytes.len();
                        let changed = bytes[at] != byte;
                        bytes[at] = byte;
                        if resum && at < bytes.len() - 8 {
                            let n = bytes.len() - 8;
                            let sum = fnv1a64(&bytes[..n]);
                            bytes[n..].copy_from_slice(&sum.to_le_bytes());
                        }
                        let mut m = null_mut();
                        let status = fmi2DeSerializeFMUstate(fmu.c, bytes.as_ptr().cast(), bytes.len(), &mut m);
                        if changed && !resum {
                            prop_assert_eq!(
                                status,
                                fmi2Error,
                                "call {}: a state with byte {} changed was accepted",
                                i,
                                at
                            );
                        }
                        if status != fmi2OK {
                            prop_assert_eq!(
                                fingerprint(&fmu),
                                before,
                                "call {}: refused bytes changed the instance",
                                i
                            );
                            continue;
                        }
                        // Accepted (checksum recomputed, contents still valid): a
                        // consistent state, whose times the fuzzer reads back.
                        let status = fmi2SetFMUstate(fmu.c, m);
                        let mut mm = m;
                        fmi2FreeFMUstate(fmu.c, &mut mm);
                        prop_assert_eq!(status, fmi2OK, "call {}: a deserialized state was not restorable", i);
                        restored = Some(read_back(&fmu));
                        status
                    }
                }
            };
            let refused_by_guard = guard(op, &now);
            match (status, &allowed) {
                (fmi2OK | fmi2Warning, None) => {
                    return Err(TestCaseError::fail(format!(
                        "call {i} {op:?}: {name} returned {status:?} in state {}",
                        now.state
                    )))
                }
                (fmi2OK | fmi2Warning, Some(next)) => {
                    if let Some(why) = refused_by_guard {
                        return Err(TestCaseError::fail(format!(
                            "call {i} {op:?}: accepted although the guard must refuse it ({why})"
                        )));
                    }
                    apply(op, &mut now, next, restored);
                }
                (fmi2Error, _) => {
                    let message = fmu.last_error();
                    let error_state = fmu.state() == "error";
                    if error_state && now.state != "error" {
                        prop_assert!(matches!(op, Op::DoStep { .. }), "call {}: {:?} entered state error", i, op);
                        prop_assert!(
                            message.contains("is not finite"),
                            "call {}: state error without the output guard: {}",
                            i,
                            message
                        );
                        now.state = "error".into();
                    } else {
                        prop_assert_eq!(fingerprint(&fmu), before, "call {}: refused {:?} changed the instance", i, op);
                    }
                }
                (other, _) => return Err(TestCaseError::fail(format!("call {i} {op:?}: status {other:?}"))),
            }
            prop_assert_eq!(fmu.state(), now.state.as_str(), "call {}: {:?}", i, op);
            if status == fmi2OK || status == fmi2Warning {
                if let Some(out) = outputs(&fmu) {
                    prop_assert!(
                        out.iter().all(|x| x.is_finite()),
                        "call {}: {:?} returned {:?} with outputs {:?}",
                        i,
                        op,
                        status,
                        out
                    );
                }
            }
        }
        Ok(())
    })();
    for (mut s, _) in saved {
        unsafe { fmi2FreeFMUstate(fmu.c, &mut s) };
    }
    result
}

/// The times of the instance after a restore, from its status functions.
fn read_back(fmu: &Fmu) -> Tracked {
    let state = fmu.state().to_string();
    let mut t = 0.0;
    unsafe { fmi2GetRealStatus(fmu.c, fmi2LastSuccessfulTime, &mut t) };
    // start and stop are not readable: a restored state keeps the ones saved;
    // mutated bytes may change them, so the fuzzer stops predicting them.
    Tracked { state, start: f64::NAN, time: t, stop: Some(f64::INFINITY) }
}

fn apply(op: &Op, now: &mut Tracked, next: &str, restored: Option<Tracked>) {
    match *op {
        Op::Setup { start, stop_defined, stop, .. } => {
            (now.start, now.time, now.stop) = (start, start, (stop_defined == 1).then_some(stop));
        }
        Op::Exit => now.time = now.start,
        Op::Reset => *now = Tracked::new(),
        Op::DoStep { dt, h, .. } => now.time = now.time + dt + h,
        _ => {}
    }
    if let Some(r) = restored {
        *now = r;
    } else if next != "saved" {
        now.state = next.to_string();
    }
}

/// Runs `cases` fuzz cases from `seed`; `Err` names the seed, the minimal
/// failing call sequence and what failed.
pub fn fuzz(cases: u32, seed: u64) -> Result<(), String> {
    let machine = Machine::load();
    let config = Config { cases, failure_persistence: None, ..Config::default() };
    let rng = TestRng::from_seed(RngAlgorithm::ChaCha, &seed_bytes(seed));
    let mut runner = TestRunner::new_with_rng(config, rng);
    runner
        .run(&case(), |ops| run_case(&machine, &ops))
        .map_err(|e| format!("fuzz failed (seed {seed}: rerun with FMI2_FUZZ_SEED={seed}): {e}"))
}

fn seed_bytes(seed: u64) -> [u8; 32] {
    let mut b = [0u8; 32];
    for (i, chunk) in b.chunks_mut(8).enumerate() {
        chunk.copy_from_slice(&(seed ^ (i as u64).wrapping_mul(0x9e37_79b9_7f4a_7c15)).to_le_bytes());
    }
    b
}

/// `FMI2_FUZZ_CASES` and `FMI2_FUZZ_SEED`, with their defaults.
pub fn settings() -> (u32, u64) {
    let env = |name: &str| std::env::var(name).ok().and_then(|v| v.parse::<u64>().ok());
    let clock = std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).map_or(0, |d| d.as_nanos() as u64);
    (env("FMI2_FUZZ_CASES").map_or(CI_CASES, |c| c as u32), env("FMI2_FUZZ_SEED").unwrap_or(clock))
}

#[cfg(not(feature = "negative-control"))]
#[test]
fn random_call_sequences_keep_the_machine_the_guards_and_the_invariant() {
    let (cases, seed) = settings();
    println!("fuzz: {cases} cases, seed {seed}");
    if let Err(e) = fuzz(cases, seed) {
        panic!("{e}");
    }
}

#[test]
fn the_machine_covers_every_state() {
    let machine = Machine::load();
    for state in STATES {
        assert_eq!(machine.next("fmi2Reset", state), Some("instantiated"));
    }
    assert_eq!(machine.next("fmi2DoStep", "stepComplete"), Some("stepComplete"));
    assert_eq!(machine.next("fmi2DoStep", "error"), None);
}
