//! Speed of the reference case (BENCHMARKS.md): the fast path against the direct triple sum
//! of eq. (15), and the geometric patch solve. Run with `cargo bench -p flexring`.

use criterion::{Criterion, criterion_group, criterion_main};
use flexring_bench::{ReferenceCase, UnilateralCase, UnilateralKind};
use std::hint::black_box;

fn reference_case(c: &mut Criterion) {
    let mut case = ReferenceCase::new().expect("reference case");
    let mut g = c.benchmark_group("reference_case");
    g.bench_function("fast_path", |b| {
        b.iter(|| {
            case.run_fast().unwrap();
            black_box(case.strain[180])
        })
    });
    // The same case on the baseline (SSE2) build of the projection, in the same run.
    flexring::simd::set_dispatch(false);
    g.bench_function("fast_path_sse2", |b| {
        b.iter(|| {
            case.run_fast().unwrap();
            black_box(case.strain[180])
        })
    });
    flexring::simd::set_dispatch(true);
    let mut braking = ReferenceCase::new().expect("reference case");
    braking.case.slip = -0.15;
    g.bench_function("fast_path_slip_-0.15", |b| {
        b.iter(|| {
            braking.run_fast().unwrap();
            black_box(braking.strain[180])
        })
    });
    g.bench_function("patch_solve", |b| {
        b.iter(|| black_box(case.run_patch_solve().unwrap()))
    });
    case.run_fast().unwrap();
    g.sample_size(10);
    g.bench_function("direct_triple_sum", |b| {
        b.iter(|| {
            case.run_direct();
            black_box(case.strain[180])
        })
    });
    g.finish();
}

/// One unilateral load case with more than 100 points in contact (BENCHMARKS.md): the
/// earlier measurement (the general active set, Winkler tread) against the fast path warm
/// and cold, in one run.
fn unilateral_case(c: &mut Criterion) {
    let mut g = c.benchmark_group("unilateral (int1, 4500-5500 N, 120 modes)");
    for (name, kind) in [
        ("general, Winkler (earlier)", UnilateralKind::Reference),
        ("fast, warm", UnilateralKind::Warm),
        ("fast, cold", UnilateralKind::Cold),
    ] {
        let mut case = UnilateralCase::new(kind).expect("unilateral case");
        g.bench_function(name, |b| b.iter(|| black_box(case.run().expect("solves"))));
    }
    g.finish();
}

criterion_group!(benches, reference_case, unilateral_case, sweep_case);
criterion_main!(benches, parts);

/// Sweep cases on one worker: table2, 3000-3100 N, slips -0.2 to 0.2 (a summary row each),
/// and the same with a strain revolution at 10 kHz and 60 km/h.
fn sweep_case(c: &mut Criterion) {
    use flexring_sweep::{Axis, Base, Cases, SweepOptions, SweepWorker};
    let cases = Cases::grid(vec![
        Axis::parse("fz_n=3000:3100:4").unwrap(),
        Axis::parse("slip=-0.2:0.2:16").unwrap(),
    ])
    .unwrap();
    let mut g = c.benchmark_group("sweep");
    for (name, speed, signal) in [
        ("summary_row_64_cases", 0.0, None),
        (
            "strain_signal_64_cases",
            60.0,
            Some(flexring::sensor::SensorKind::Strain),
        ),
    ] {
        let base = Base {
            speed_kmh: speed,
            ..Base::new(flexring::Preset::Table2.params())
        };
        let all: Vec<_> = (0..cases.len())
            .map(|i| cases.case(i, &base).unwrap())
            .collect();
        let mut worker = SweepWorker::new(SweepOptions {
            signal,
            features: signal.is_some(),
            ..SweepOptions::default()
        })
        .unwrap();
        g.bench_function(name, |b| {
            b.iter(|| {
                for (i, case) in all.iter().enumerate() {
                    black_box(worker.run_indexed(i, case).unwrap());
                }
            })
        });
    }
    g.finish();
}

fn components(c: &mut Criterion) {
    let mut case = ReferenceCase::new().expect("reference case");
    case.run_fast().unwrap();
    let params = *case.model.params();
    let phi_r = match case.case.patch {
        flexring::PatchSpec::HalfAngle(a) => a,
        _ => unreachable!(),
    };
    let mut g = c.benchmark_group("components");
    let mut loads = flexring::contact::Loads::new(100).unwrap();
    g.bench_function("fill_loads", |b| {
        b.iter(|| {
            loads
                .fill_distributed(&params, 3000.0, 0.0, phi_r, 100)
                .unwrap();
            black_box(loads.q_w()[3])
        })
    });
    let mut slip_loads = flexring::contact::Loads::new(100).unwrap();
    slip_loads
        .fill_distributed(&params, 3000.0, -0.15, phi_r, 100)
        .unwrap();
    let mut response = case.model.response().clone();
    g.bench_function("project_no_slip", |b| {
        b.iter(|| {
            response.project(case.model.basis(), &loads).unwrap();
            black_box(response.coefficients().0[3])
        })
    });
    g.bench_function("project_slip", |b| {
        b.iter(|| {
            response.project(case.model.basis(), &slip_loads).unwrap();
            black_box(response.coefficients().0[3])
        })
    });
    g.bench_function("grid_evaluate_360", |b| {
        b.iter(|| {
            case.grid
                .evaluate(
                    &response,
                    case.y,
                    &mut case.w,
                    &mut case.v,
                    &mut case.strain,
                )
                .unwrap();
            black_box(case.w[7])
        })
    });
    g.finish();
}

criterion_group!(parts, components);
