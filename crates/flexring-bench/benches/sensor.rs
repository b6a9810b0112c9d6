//! Speed of the virtual sensors (BENCHMARKS.md): one revolution at 10 kHz and 60 km/h on
//! Table 2 (1131 samples), strain gauge and accelerometer, from a solved response. Run with
//! `cargo bench -p flexring-bench --bench sensor`.

use criterion::{Criterion, criterion_group, criterion_main};
use flexring::sensor::{Sampling, SensorKind, SensorPlan};
use flexring::{LoadCase, Model, ModelConfig, Preset};
use std::hint::black_box;

fn one_revolution(c: &mut Criterion) {
    let p = Preset::Table2.params();
    let speed = 60.0; // km/h
    let mut g = c.benchmark_group("sensor_revolution_10khz_60kmh");
    for modes in [30, 120] {
        let mut model = Model::new(
            &p,
            ModelConfig {
                speed_kmh: speed,
                modes,
                load_steps: 100,
            },
        )
        .unwrap();
        model
            .solve(&LoadCase {
                load: flexring::LoadModel::Distributed,
                ..LoadCase::default()
            })
            .unwrap();
        let sampling = Sampling::new(&p, 10_000.0);
        for kind in [SensorKind::Strain, SensorKind::Accelerometer] {
            let mut plan = SensorPlan::new(&p, speed, modes, kind, &sampling).unwrap();
            let (mut a, mut b) = (vec![0.0; plan.len()], vec![0.0; plan.len()]);
            g.bench_function(format!("{}_{modes}_modes", kind.name()), |bench| {
                bench.iter(|| {
                    plan.sample(model.response(), &mut a, &mut b).unwrap();
                    black_box(a[500])
                })
            });
            // The direct sum of the same series at every sample, for comparison.
            if modes == 30 && kind == SensorKind::Strain {
                let y = sampling.sensor_offset_m;
                g.bench_function("strain_30_modes_direct_per_sample", |bench| {
                    bench.iter(|| {
                        for (j, x) in a.iter_mut().enumerate() {
                            *x = model.response().at(plan.angle(j), y).strain;
                        }
                        black_box(a[500])
                    })
                });
            }
        }
    }
    g.finish();
}

criterion_group!(benches, one_revolution);
criterion_main!(benches);
