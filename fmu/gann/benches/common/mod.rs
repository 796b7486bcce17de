//! The round-robin runner shared by the benchmarks: every case runs one
//! batch per round, so that the noise of a shared machine hits all of them
//! alike; medians over rounds.

use std::time::Instant;

/// Minimum, quartiles (µs).
fn quantiles(mut xs: Vec<f64>) -> [f64; 4] {
    xs.sort_by(f64::total_cmp);
    [0.0, 0.25, 0.5, 0.75].map(|p| xs[((xs.len() - 1) as f64 * p) as usize] * 1e6)
}

struct Case<'a> {
    name: String,
    run: Box<dyn FnMut(usize) + 'a>,
    times: Vec<f64>,
}

/// Named cases, each called `batch` times per round with the call index.
#[derive(Default)]
pub struct Cases<'a> {
    cases: Vec<Case<'a>>,
}

impl<'a> Cases<'a> {
    pub fn add(&mut self, name: &str, run: impl FnMut(usize) + 'a) {
        self.cases.push(Case { name: name.into(), run: Box::new(run), times: Vec::new() });
    }

    /// `cargo bench -p gann -- WORD`: keeps only the cases whose name
    /// contains WORD, and the first `always` cases.
    pub fn filter_by_argument(&mut self, always: usize) {
        if let Some(word) = std::env::args().skip(1).find(|a| !a.starts_with("--")) {
            let mut k = 0;
            self.cases.retain(|c| {
                k += 1;
                k <= always || c.name.contains(&word)
            });
        }
    }

    /// Runs `rounds` rounds of `batch` calls of every case, prints each
    /// case's median, quartiles and fastest round (µs per call), and returns
    /// the medians.
    pub fn run(mut self, rounds: usize, batch: usize) -> Vec<(String, f64)> {
        for _ in 0..rounds {
            for case in self.cases.iter_mut() {
                let t0 = Instant::now();
                for k in 0..batch {
                    (case.run)(k);
                }
                case.times.push(t0.elapsed().as_secs_f64() / batch as f64);
            }
        }
        println!("{rounds} rounds of {batch} calls, round-robin; µs per call");
        let mut medians = Vec::new();
        for case in self.cases {
            let [min, q25, q50, q75] = quantiles(case.times);
            println!("{:<44} median {q50:6.2} µs  (quartiles {q25:.2} / {q75:.2}, fastest round {min:.2})", case.name);
            medians.push((case.name, q50));
        }
        medians
    }
}

/// The median of case `name` (its indentation aside) in [`Cases::run`]'s result.
#[allow(dead_code)] // memory_floor prints its table without it
pub fn median(medians: &[(String, f64)], name: &str) -> Option<f64> {
    medians.iter().find(|(n, _)| n.trim() == name).map(|m| m.1)
}
