//! Negative control of the fuzz tests: built with the cargo feature
//! `negative-control`, which removes the layer's output guard
//! (`src/guards.rs`), the fuzz of `fmu/fuzz.rs` must fail — with a call that
//! returned fmi2OK while an output was non-finite. Run by `./run test` as
//! `cargo test -p fmi_layer --features negative-control --test negative_control`.

#[path = "fmu/fuzz.rs"]
#[allow(dead_code)]
mod fuzz;
#[path = "fmu/harness.rs"]
#[allow(dead_code)]
mod harness;
#[path = "fmu/lag.rs"]
#[allow(dead_code)]
mod lag;

fmi_layer::export_fmi2!(lag::Lag);

/// Cases of the control. At the CI fuzz's 400 cases the fuzz found the
/// missing guard for 293 of the seeds 1–300 (a case finds it with
/// probability ≈ 1 %): a control at 400 would fail about one CI run in 40.
/// Ten times as many cases miss with probability ≈ (7/300)¹⁰, and the fuzz
/// stops at the first failure.
const CASES: u32 = 10 * fuzz::CI_CASES;

#[test]
fn the_fuzz_finds_the_missing_output_guard() {
    let (_, seed) = fuzz::settings();
    println!("negative control: {CASES} cases, seed {seed}");
    let failure = fuzz::fuzz(CASES, seed).expect_err("the fuzz passed without the output guard");
    println!("{failure}");
    assert!(failure.contains("with outputs"), "the fuzz failed for another reason: {failure}");
}
