//! Runs the reference case's fast path N times (for profiling with callgrind).
use flexring_bench::ReferenceCase;
fn main() {
    let mut c = ReferenceCase::new().unwrap();
    let n: usize = std::env::args()
        .nth(1)
        .map(|s| s.parse().unwrap())
        .unwrap_or(10000);
    let t = std::time::Instant::now();
    for _ in 0..n {
        c.run_fast().unwrap();
    }
    println!(
        "{} ns per run, strain[180] = {}",
        t.elapsed().as_nanos() / n as u128,
        c.strain[180]
    );
}
