//! Cost of an FMU communication step (BENCHMARKS.md, "FMUs"), through the safe instance
//! that the C functions wrap: the sensor FMU at constant inputs (the readings only), with a
//! new load every step (a solve), with a new speed every step (the modal basis changed in
//! place, then a solve), and the estimator FMU fed one strain sample a step (its revolution
//! estimates amortised over the steps). Table 2 for the sensor (121 modes, the converged
//! rule), INT1 strain at 10 kHz for the estimator. Run with
//! `cargo bench -p flexring-bench --bench fmu`.

use criterion::{Criterion, criterion_group, criterion_main};
use flexring_fmu::variables::value_reference;
use flexring_fmu::{FmuKind, Instance, Value, VarType};
use std::hint::black_box;

fn vr(kind: FmuKind, name: &str) -> u32 {
    value_reference(kind, name).expect("a variable of the table")
}

fn started(kind: FmuKind, params: &[(&str, Value)]) -> Instance {
    Instance::initialised(kind, params).expect("the FMU initialises")
}

fn fmu_steps(c: &mut Criterion) {
    let h = 1e-4;
    let mut g = c.benchmark_group("fmu_step");
    let s = FmuKind::Sensor;
    for (name, input) in [
        ("sensor_constant", None),
        ("sensor_new_load", Some("fz_n")),
        ("sensor_new_speed", Some("speed_kmh")),
    ] {
        let mut i = started(s, &[]);
        let mut k = 0u64;
        g.bench_function(name, |b| {
            b.iter(|| {
                if let Some(input) = input {
                    let base = if input == "fz_n" { 3000.0 } else { 60.0 };
                    let v = base * (1.0 + 0.01 * ((k % 2) as f64));
                    i.set(vr(s, input), Value::Real(v)).unwrap();
                }
                i.do_step(black_box(k as f64 * h), h).unwrap();
                k += 1;
            })
        });
    }
    // The estimator on a recorded strain of the sensor FMU (INT1, 1500 N, 60 km/h).
    let mut tire = started(
        s,
        &[
            ("preset", Value::String("int1".into())),
            ("fz_n", Value::Real(1500.0)),
        ],
    );
    let record: Vec<f64> = (0..20_000)
        .map(|k| {
            let v = match tire.get(vr(s, "strain"), VarType::Real).unwrap() {
                Value::Real(x) => *x,
                _ => f64::NAN,
            };
            tire.do_step(k as f64 * h, h).unwrap();
            v
        })
        .collect();
    let e = FmuKind::Estimator;
    let mut est = started(e, &[("preset", Value::String("int1".into()))]);
    let (strain, speed) = (vr(e, "strain"), vr(e, "speed_kmh"));
    let mut k = 0usize;
    g.bench_function("estimator_strain_10khz", |b| {
        b.iter(|| {
            est.set(strain, Value::Real(record[k % record.len()]))
                .unwrap();
            est.set(speed, Value::Real(60.0)).unwrap();
            est.do_step(k as f64 * h, h).unwrap();
            k += 1;
        })
    });
    g.finish();
}

criterion_group!(benches, fmu_steps);
criterion_main!(benches);
