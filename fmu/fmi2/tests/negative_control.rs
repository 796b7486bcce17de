//! Negative control of the fuzz tests: built with the cargo feature
//! `negative-control`, which removes the layer's output guard
//! (`src/guards.rs`), the fuzz of `fmu/fuzz.rs` must fail — with a call that
//! returned fmi2OK while an output was non-finite. Run by `./run test` as
//! `cargo test -p fmi2 --features negative-control --test negative_control`.

#[path = "fmu/fuzz.rs"]
mod fuzz;
#[path = "fmu/harness.rs"]
#[allow(dead_code)]
mod harness;
#[path = "fmu/lag.rs"]
#[allow(dead_code)]
mod lag;

fmi2::export_fmi2!(lag::Lag);

#[test]
fn the_fuzz_finds_the_missing_output_guard() {
    let (_, seed) = fuzz::settings();
    let failure = fuzz::fuzz(fuzz::CI_CASES, seed).expect_err("the fuzz passed without the output guard");
    println!("{failure}");
    assert!(failure.contains("with outputs"), "the fuzz failed for another reason: {failure}");
}
