//! Speed of the real-time estimator (BENCHMARKS.md): one INT1 strain revolution at 10 kHz and
//! 60 km/h (1 % noise, 1500 N, slip -0.08), warm-started from the previous revolution, against
//! the feature-based baseline. Run with `cargo bench -p flexring-bench --bench estimate`.

use criterion::{Criterion, criterion_group, criterion_main};
use flexring::inverse::estimate::{Estimator, EstimatorConfig};
use flexring::sensor::{Sampling, SensorKind, SensorPlan, add_noise};
use flexring::{LoadCase, Model, ModelConfig, Preset};
use std::hint::black_box;

fn estimate(c: &mut Criterion) {
    let p = Preset::Int1.params();
    let v = 60.0; // km/h
    let fs = 10_000.0;
    let mut m = Model::new(
        &p,
        ModelConfig {
            speed_kmh: v,
            modes: 120,
            load_steps: 100,
        },
    )
    .unwrap();
    let mut plan = SensorPlan::new(&p, v, 120, SensorKind::Strain, &Sampling::new(&p, fs)).unwrap();
    let (mut a, mut b) = (vec![0.0; plan.len()], vec![]);
    plan.signal(
        &mut m,
        &LoadCase {
            fz_n: 1500.0,
            slip: -0.08,
            ..LoadCase::default()
        },
        &mut a,
        &mut b,
    )
    .unwrap();
    let n = plan.samples_per_revolution().round() as usize;
    let peak = a.iter().fold(0.0f64, |x, y| x.max(y.abs()));
    let revs: Vec<Vec<f64>> = (0..16)
        .map(|s| {
            let mut r = a[..n].to_vec();
            add_noise(&mut r, 0.01 * peak, s).unwrap();
            r
        })
        .collect();
    let mut est = Estimator::new(&p, 0.0, EstimatorConfig::new(SensorKind::Strain)).unwrap();
    let mut g = c.benchmark_group("estimate_int1_strain_10khz_60kmh");
    let mut i = 0;
    g.bench_function("model_based_warm", |bench| {
        bench.iter(|| {
            i = (i + 1) % revs.len();
            black_box(est.estimate(&revs[i], fs, Some(v)).unwrap())
        })
    });
    g.bench_function("model_based_cold", |bench| {
        bench.iter(|| {
            i = (i + 1) % revs.len();
            est.reset();
            black_box(est.estimate(&revs[i], fs, Some(v)).unwrap())
        })
    });
    g.bench_function("feature_baseline", |bench| {
        bench.iter(|| {
            i = (i + 1) % revs.len();
            black_box(est.baseline(&revs[i], fs, v).unwrap())
        })
    });
    g.finish();
}

criterion_group!(benches, estimate);
criterion_main!(benches);
