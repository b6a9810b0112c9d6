//! Once set up, the hot paths do not allocate, counted by a global allocator (per thread, so
//! that tests running in parallel do not count each other): the solve (with the geometric
//! patch solve) and evaluation, sensor sampling, and the estimator, cold and warm.

use flexring::inverse::estimate::{Estimator, EstimatorConfig};
use flexring::response::GridEvaluator;
use flexring::sensor::{Sampling, SensorKind, SensorPlan, add_noise};
use flexring::{LoadCase, LoadModel, Model, ModelConfig, PatchSpec, Preset};
use flexring_testkit::{Counting, allocations};

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn the_counter_counts() {
    assert!(allocations(|| drop(std::hint::black_box(vec![1.0f64; 8]))) >= 1);
}

#[test]
fn solve_and_evaluate_do_not_allocate() {
    let params = Preset::Int2.params();
    let mut model = Model::new(&params, ModelConfig::default()).unwrap();
    let mut grid = GridEvaluator::new(360).unwrap();
    let (mut w, mut v, mut e) = (vec![0.0; 360], vec![0.0; 360], vec![0.0; 360]);
    let phi: Vec<f64> = (0..50).map(|j| j as f64 * 0.1).collect();
    let (mut w2, mut v2, mut e2) = (vec![0.0; 50], vec![0.0; 50], vec![0.0; 50]);
    let mut series = vec![0.0; 50];
    let n = allocations(|| {
        for (fz, slip, load, patch) in [
            (3000.0, 0.0, LoadModel::Distributed, PatchSpec::Geometric),
            (1000.0, -0.2, LoadModel::Distributed, PatchSpec::Length(0.1)),
            (
                5000.0,
                0.1,
                LoadModel::Concentrated,
                PatchSpec::HalfAngle(0.3),
            ),
        ] {
            model
                .solve(&LoadCase {
                    fz_n: fz,
                    slip,
                    load,
                    patch,
                })
                .unwrap();
            grid.evaluate(model.response(), -0.0005, &mut w, &mut v, &mut e)
                .unwrap();
            model
                .response()
                .evaluate(&phi, 0.0, &mut w2, &mut v2, &mut e2)
                .unwrap();
            model
                .response()
                .evaluate_series(&phi, |n| (0.0, n as f64), 0.0, &mut series)
                .unwrap();
        }
    });
    assert_eq!(n, 0);
}

#[test]
fn sensor_sampling_does_not_allocate() {
    let p = Preset::Table2.params();
    for (kind, gravity) in [
        (SensorKind::Strain, false),
        (SensorKind::Laser, false),
        (SensorKind::Accelerometer, true),
    ] {
        let mut model = Model::new(
            &p,
            ModelConfig {
                speed_kmh: 60.0,
                modes: 120,
                load_steps: 100,
            },
        )
        .unwrap();
        // The default load model is the unilateral contact: made at set-up.
        model.prepare_unilateral().unwrap();
        let s = Sampling {
            gravity,
            revolutions: 1.5,
            ..Sampling::new(&p, 10_000.0)
        };
        let mut plan = SensorPlan::new(&p, 60.0, 120, kind, &s).unwrap();
        let (mut a, mut b) = (vec![0.0; plan.len()], vec![0.0; plan.len()]);
        let n = allocations(|| {
            for (fz, slip) in [(3000.0, 0.0), (1500.0, -0.1)] {
                let case = LoadCase {
                    fz_n: fz,
                    slip,
                    ..LoadCase::default()
                };
                plan.signal(&mut model, &case, &mut a, &mut b).unwrap();
            }
        });
        assert_eq!(n, 0, "{kind:?}");
    }
}

#[test]
fn estimator_cold_and_warm_do_not_allocate() {
    let p = Preset::Int1.params();
    for kind in [
        SensorKind::Strain,
        SensorKind::Laser,
        SensorKind::Accelerometer,
    ] {
        let mut model = Model::new(
            &p,
            ModelConfig {
                speed_kmh: 60.0,
                modes: 120,
                load_steps: 100,
            },
        )
        .unwrap();
        let fs = 10_000.0;
        let mut plan = SensorPlan::new(&p, 60.0, 120, kind, &Sampling::new(&p, fs)).unwrap();
        let (mut a, mut b) = (vec![0.0; plan.len()], vec![0.0; plan.len()]);
        let case = LoadCase {
            fz_n: 1500.0,
            slip: -0.05,
            ..LoadCase::default()
        };
        plan.signal(&mut model, &case, &mut a, &mut b).unwrap();
        let scale = a.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        add_noise(&mut a, 0.005 * scale, 7).unwrap();
        let mut cfg = EstimatorConfig::new(kind);
        cfg.p0_range_pa = Some([0.8 * p.p0, 1.2 * p.p0]);
        let mut est = Estimator::new(&p, 60.0, cfg).unwrap();
        let n = allocations(|| {
            // Cold (features, baseline and three starts), then warm, then at a new pressure.
            let cold = est.estimate(&a, fs, Some(60.0)).unwrap();
            let warm = est.estimate(&a, fs, None).unwrap();
            est.reset();
            let baseline = est.baseline(&a, fs, 60.0).unwrap();
            est.set_pressure(1.1 * p.p0).unwrap();
            let other = est.estimate(&a, fs, None).unwrap();
            std::hint::black_box((cold, warm, baseline, other));
        });
        assert_eq!(n, 0, "{kind:?}");
    }
}

#[test]
fn the_unilateral_contact_does_not_allocate_once_prepared() {
    let p = Preset::Table2.params();
    let mut model = Model::new(
        &p,
        ModelConfig {
            modes: 60,
            ..ModelConfig::default()
        },
    )
    .unwrap();
    model.prepare_unilateral().unwrap();
    let n = allocations(|| {
        for (fz, slip) in [(3000.0, 0.0), (1000.0, -0.1), (5000.0, 0.05)] {
            model
                .solve(&LoadCase {
                    fz_n: fz,
                    slip,
                    load: LoadModel::Unilateral,
                    ..LoadCase::default()
                })
                .unwrap();
            std::hint::black_box(model.contact_check());
        }
    });
    assert_eq!(n, 0);
}

#[test]
fn the_stream_does_not_allocate_once_made() {
    use flexring::inverse::stream::{StreamConfig, StreamEstimator};
    let p = Preset::Int1.params();
    let mut model = Model::new(
        &p,
        ModelConfig {
            speed_kmh: 60.0,
            modes: 120,
            load_steps: 100,
        },
    )
    .unwrap();
    let fs = 10_000.0;
    let mut plan =
        SensorPlan::new(&p, 60.0, 120, SensorKind::Strain, &Sampling::new(&p, fs)).unwrap();
    let (mut a, mut b) = (vec![0.0; plan.len()], vec![0.0; plan.len()]);
    let case = LoadCase {
        fz_n: 1500.0,
        ..LoadCase::default()
    };
    plan.signal(&mut model, &case, &mut a, &mut b).unwrap();
    a.truncate(plan.samples_per_revolution().round() as usize);
    // Twelve revolutions, with noise.
    let mut y: Vec<f64> = (0..12).flat_map(|_| a.iter().copied()).collect();
    let scale = y.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    add_noise(&mut y, 0.005 * scale, 7).unwrap();
    for speed in [None, Some(60.0)] {
        let mut cfg = StreamConfig::new(fs);
        cfg.speed_kmh = speed;
        let mut st =
            StreamEstimator::new(&p, EstimatorConfig::new(SensorKind::Strain), cfg).unwrap();
        let mut revs = 0;
        let n = allocations(|| {
            for c in y.chunks(333) {
                st.push(c, &mut |r| {
                    assert!(r.estimate.is_ok());
                    revs += 1;
                });
            }
            st.finish(&mut |_| revs += 1);
        });
        assert!(revs >= 9, "{speed:?}: {revs} revolutions");
        assert_eq!(n, 0, "{speed:?}");
    }
}
