//! Per-case time of the sweep worker with the dispatched kernel and with the baseline, in
//! turn (the machine's speed wanders; alternating compares like with like):
//! `cargo run --release -p flexring-bench --example sweep_dispatch`.
use flexring_sweep::{Axis, Base, Cases, SweepOptions, SweepWorker};
use std::time::Instant;

fn main() {
    let cases = Cases::grid(vec![
        Axis::parse("fz_n=500:5000:64").unwrap(),
        Axis::parse("slip=-0.2:0.2:64").unwrap(),
    ])
    .unwrap();
    let base = Base::new(flexring::Preset::Table2.params());
    let all: Vec<_> = (0..cases.len())
        .map(|i| cases.case(i, &base).unwrap())
        .collect();
    let mut worker = SweepWorker::new(SweepOptions::default()).unwrap();
    for round in 0..5 {
        for on in [true, false] {
            flexring::simd::set_dispatch(on);
            let t = Instant::now();
            for (i, c) in all.iter().enumerate() {
                std::hint::black_box(worker.run_indexed(i, c).unwrap());
            }
            let us = t.elapsed().as_secs_f64() * 1e6 / all.len() as f64;
            println!("round {round} dispatch {on:5}: {us:.2} us per case");
        }
    }
}
