//! Speed of the real-time estimator (BENCHMARKS.md): one INT1 strain revolution at 10 kHz and
//! 60 km/h (1 % noise, 1500 N, slip -0.08), warm-started from the previous revolution or cold,
//! against the feature-based baseline; and the stream at varying speed (40 → 100 → 40 km/h,
//! per revolution); the lateral estimate of a gauge pair's revolution. Run with `cargo bench -p flexring-bench --bench estimate`.

use criterion::{Criterion, criterion_group, criterion_main};
use flexring_bench::{EstimateCase, LateralCase, StreamCase};
use std::hint::black_box;

fn estimate(c: &mut Criterion) {
    let mut case = EstimateCase::new().unwrap();
    let mut g = c.benchmark_group("estimate_int1_strain_10khz_60kmh");
    g.bench_function("model_based_warm", |bench| {
        bench.iter(|| black_box(case.run(false).unwrap()))
    });
    g.bench_function("model_based_cold", |bench| {
        bench.iter(|| black_box(case.run(true).unwrap()))
    });
    let (fs, v) = (case.fs, case.speed_kmh);
    let mut i = 0;
    g.bench_function("feature_baseline", |bench| {
        bench.iter(|| {
            i = (i + 1) % case.revs.len();
            black_box(case.est.baseline(&case.revs[i], fs, v).unwrap())
        })
    });
    g.finish();
    // The lateral estimate (#27): a gauge pair's revolution, the slip angle and Fy.
    let mut lateral = LateralCase::new().unwrap();
    let mut g = c.benchmark_group("estimate_lateral_table2_gauge_pair_10khz_60kmh");
    g.bench_function("warm", |bench| {
        bench.iter(|| black_box(lateral.run().unwrap()))
    });
    g.finish();
    // The stream: a whole 6 s record (about 90 revolutions) per iteration.
    let mut stream = StreamCase::new().unwrap();
    let mut g = c.benchmark_group("stream_int1_strain_10khz_40_100_kmh");
    g.sample_size(10);
    g.bench_function("record_6s", |bench| bench.iter(|| black_box(stream.run())));
    g.finish();
}

criterion_group!(benches, estimate);
criterion_main!(benches);
