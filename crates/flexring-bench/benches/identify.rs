//! Speed of parameter identification (BENCHMARKS.md): the noise-free 3-parameter fit of INT1
//! strain records with 720 samples each, from a start 30 % off, for 1, 2, 4 and 16 records.
//! Run with `cargo bench -p flexring-bench --bench identify`.

use criterion::{Criterion, criterion_group, criterion_main};
use flexring::inverse::identify::{FitConfig, Longitudinal, Record, fit};
use flexring::response::uniform_grid;
use flexring::sensor::SensorKind;
use flexring::{LoadCase, Model, ModelConfig, Params, Preset};
use std::hint::black_box;

fn record(truth: &Params, fz: f64, speed_kmh: f64) -> Record {
    let v = speed_kmh;
    let mut m = Model::new(
        truth,
        ModelConfig {
            speed_kmh: v,
            ..ModelConfig::default()
        },
    )
    .unwrap();
    m.solve(&LoadCase {
        fz_n: fz,
        load: flexring::LoadModel::Distributed,
        ..LoadCase::default()
    })
    .unwrap();
    let n = 720;
    let mut phi = vec![0.0; n];
    uniform_grid(n, &mut phi).unwrap();
    let (mut w, mut vv, mut e) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    m.response()
        .evaluate(&phi, -truth.h / 2.0, &mut w, &mut vv, &mut e)
        .unwrap();
    Record {
        name: format!("{fz} N {speed_kmh} km/h"),
        fz_n: fz,
        speed_kmh: v,
        longitudinal: Longitudinal::Slip(0.0),
        p0_pa: None,
        sensor: SensorKind::Strain,
        sensor_offset_m: None,
        x_is_time: false,
        x: phi,
        y: e,
        fit_offset: false,
        fit_patch: false,
        lateral: None,
    }
}

fn fits(c: &mut Criterion) {
    let truth = Preset::Int1.params();
    let keys = ["ei", "k_w", "k_v"];
    let mut start = truth;
    start.ei *= 1.3;
    start.k_w *= 0.7;
    start.k_v *= 1.3;
    let mut g = c.benchmark_group("fit_int1_3_params");
    g.sample_size(10);
    let two = vec![record(&truth, 500.0, 10.0), record(&truth, 1000.0, 30.0)];
    let report = fit(&start, &keys, &two, &FitConfig::default()).unwrap();
    eprintln!(
        "2 records: {} iterations, {} evaluations, stop: {}",
        report.iterations, report.evaluations, report.stop_reason
    );
    g.bench_function("2_records_720_samples", |b| {
        b.iter(|| black_box(fit(&start, &keys, &two, &FitConfig::default()).unwrap()))
    });
    for n in [1usize, 4, 16] {
        let recs: Vec<Record> = (0..n)
            .map(|i| {
                record(
                    &truth,
                    500.0 + 1500.0 * i as f64 / n.max(2) as f64,
                    10.0 + 5.0 * i as f64,
                )
            })
            .collect();
        g.bench_function(format!("{n}_records_720_samples"), |b| {
            b.iter(|| black_box(fit(&start, &keys, &recs, &FitConfig::default()).unwrap()))
        });
    }
    g.finish();
}

criterion_group!(benches, fits);
criterion_main!(benches);
