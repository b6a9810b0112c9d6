//! The sweep worker: every row equals a cold `Model::solve` of its case (what `flexring
//! simulate` runs) to 1e-12, its peaks are the extremes of the strain, its slip stiffness the
//! derivative of the force, a target force is met, bad cases are errors that leave the
//! worker ready, rows do not depend on the history beyond the warm block, and a case
//! allocates nothing.

use flexring::sensor::{Sampling, SensorKind, SensorPlan, extract_features};
use flexring::{LoadCase, LoadModel, Model, ModelConfig, PatchSpec, Preset};
use flexring_sweep::{Axis, Base, Cases, SweepCase, SweepOptions, SweepWorker, WARM_BLOCK};
use flexring_testkit::{Counting, allocations};

#[global_allocator]
static GLOBAL: Counting = Counting;

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol * a.abs().max(b.abs()).max(1e-30)
}

fn grid(specs: &[&str]) -> Cases {
    Cases::grid(specs.iter().map(|s| Axis::parse(s).unwrap()).collect()).unwrap()
}

/// The cold solve of a case, as `flexring simulate` makes it.
fn cold(case: &SweepCase, load: LoadModel, slip: f64) -> (flexring::Summary, Model) {
    let config = ModelConfig::converged(&case.params, case.speed_kmh);
    let mut model = Model::new(&case.params, config).unwrap();
    let s = model
        .solve(&LoadCase {
            fz_n: case.fz_n,
            slip,
            load,
            patch: PatchSpec::Geometric,
        })
        .unwrap();
    (s, model)
}

#[test]
fn rows_equal_the_cold_solve_of_their_case() {
    let cases = grid(&[
        "preset=table2,int2",
        "speed_kmh=0,60",
        "fz_n=500:4500:5",
        "slip=-0.1:0.1:3",
    ]);
    assert_eq!(cases.len(), 60);
    let base = Base::new(Preset::Table2.params());
    for load in LoadModel::ALL {
        let mut worker = SweepWorker::new(SweepOptions {
            load,
            ..SweepOptions::default()
        })
        .unwrap();
        for i in 0..cases.len() {
            let case = cases.case(i, &base).unwrap();
            let row = worker.run_indexed(i, &case).unwrap();
            let (s, model) = cold(&case, load, case.slip);
            for (name, a, b) in [
                ("fx_n", row.fx_n, s.fx_n),
                ("rim_lowering_m", row.rim_lowering_m, s.rim_lowering_m),
                ("contact_length_m", row.contact_length_m, s.contact_length_m),
                ("patch_trail_rad", row.patch_trail_rad, s.patch_trail_rad),
            ] {
                assert!(close(a, b, 1e-12), "case {i} {name}: {a} vs {b}");
            }
            assert_eq!(row.modes, s.modes);
            // The peak strain equals the series at its angle on the cold model.
            let y = case.params.inner_liner_offset();
            let p = model.response().at(row.peak_strain_rad, y);
            assert!(close(row.peak_strain, p.strain, 1e-11), "case {i}");
        }
    }
}

#[test]
fn the_peaks_are_the_extremes_of_the_strain() {
    let base = Base::new(Preset::Int1.params());
    let cases = grid(&["fz_n=800,2500,5000", "slip=-0.08,0,0.05"]);
    let mut worker = SweepWorker::new(SweepOptions::default()).unwrap();
    for i in 0..cases.len() {
        let case = cases.case(i, &base).unwrap();
        let row = worker.run(&case).unwrap();
        let (_, model) = cold(&case, LoadModel::default(), case.slip);
        let y = case.params.inner_liner_offset();
        // A dense grid over the peak search's window.
        let width = row.patch_trail_rad - row.patch_lead_rad;
        let (from, to) = (row.patch_lead_rad - width, row.patch_trail_rad + width);
        let centre = 0.5 * (row.patch_lead_rad + row.patch_trail_rad);
        let (mut max, mut min_a, mut min_b) = (f64::MIN, f64::MAX, f64::MAX);
        for j in 0..=20_000 {
            let phi = from + (to - from) * j as f64 / 20_000.0;
            let e = model.response().at(phi, y).strain;
            max = max.max(e);
            if phi < centre {
                min_a = min_a.min(e);
            } else {
                min_b = min_b.min(e);
            }
        }
        let scale = max.abs().max(min_a.abs());
        assert!(row.peak_strain >= max - 1e-9 * scale, "case {i}: peak");
        assert!(
            row.compressive_peak_entry <= min_a + 1e-9 * scale,
            "case {i}: entry {} at {} vs {min_a}, window {from} {to}",
            row.compressive_peak_entry,
            row.compressive_peak_entry_rad
        );
        assert!(
            row.compressive_peak_exit <= min_b + 1e-9 * scale,
            "case {i}: exit"
        );
        assert!(row.compressive_peak_entry_rad < row.peak_strain_rad);
        assert!(row.peak_strain_rad < row.compressive_peak_exit_rad);
    }
}

#[test]
fn the_slip_stiffness_is_the_derivative_of_the_force() {
    let base = Base::new(Preset::Table2.params());
    let cases = grid(&["fz_n=1000,3000", "slip=-0.3,-0.02,0,0.01,0.2"]);
    let mut worker = SweepWorker::new(SweepOptions::default()).unwrap();
    for i in 0..cases.len() {
        let case = cases.case(i, &base).unwrap();
        let row = worker.run(&case).unwrap();
        let h = 1e-7;
        // One-sided at zero slip (the stiffness is the right derivative there).
        let lo = if case.slip == 0.0 { 0.0 } else { case.slip - h };
        let hi = case.slip + h;
        let f = |s: f64| cold(&case, LoadModel::default(), s).0.fx_n;
        let fd = (f(hi) - f(lo)) / (hi - lo);
        assert!(
            (row.cx_n - fd).abs() <= 1e-5 * row.cx_n.abs().max(1.0) + 1e-3,
            "case {i}: cx {} vs finite difference {fd}",
            row.cx_n
        );
    }
    // Adhesion at small slip: the textbook brush slope 2 k_x R^2 phi_r^2 (C_x = 2 c_p a^2).
    let row = worker.run(&cases.case(2, &base).unwrap()).unwrap();
    let p = base.params;
    let textbook = 2.0 * p.k_x * p.radius * row.patch_half_angle_rad.powi(2);
    assert!(
        close(row.cx_n, textbook, 1e-3),
        "{} vs {textbook}",
        row.cx_n
    );
}

#[test]
fn a_target_force_is_met_and_an_impossible_one_is_an_error() {
    let base = Base::new(Preset::Table2.params());
    let cases = grid(&["fz_n=3000", "fx_n=-1500,-200,0,300,1800,9000"]);
    let mut worker = SweepWorker::new(SweepOptions::default()).unwrap();
    for i in 0..cases.len() {
        let case = cases.case(i, &base).unwrap();
        let target = case.fx_n.unwrap();
        match worker.run(&case) {
            Ok(row) => {
                assert!(
                    (row.fx_n - target).abs() <= 1e-6 * target.abs().max(1.0),
                    "{i}"
                );
                let (s, _) = cold(&case, LoadModel::default(), row.slip);
                assert!(close(row.fx_n, s.fx_n, 1e-12));
            }
            Err(e) => {
                assert_eq!(target, 9000.0, "{e}");
                assert!(e.to_string().contains("friction limit"), "{e}");
            }
        }
    }
}

#[test]
fn bad_cases_are_errors_and_the_worker_goes_on() {
    let base = Base::new(Preset::Table2.params());
    let cases = grid(&["k_w=-5,4e5", "fz_n=3000,2e7"]);
    let mut worker = SweepWorker::new(SweepOptions::default()).unwrap();
    let results: Vec<_> = (0..4)
        .map(|i| worker.run(&cases.case(i, &base).unwrap()))
        .collect();
    assert!(results[0].as_ref().unwrap_err().to_string().contains("k_w"));
    assert!(results[1].is_err());
    assert!(
        results[3]
            .as_ref()
            .unwrap_err()
            .to_string()
            .contains("fz_n")
    );
    let good = results[2].as_ref().unwrap();
    let (s, _) = cold(&cases.case(2, &base).unwrap(), LoadModel::default(), 0.0);
    assert!(close(good.rim_lowering_m, s.rim_lowering_m, 1e-12));
    // Axes that cannot be read.
    for bad in [
        "fz_n=1:2",
        "fz_n=1:2:0",
        "slip=a,b",
        "nope=1",
        "fz_n",
        "preset=tablex",
    ] {
        assert!(Axis::parse(bad).is_err(), "{bad}");
    }
    assert!(
        Cases::grid(vec![
            Axis::parse("slip=0").unwrap(),
            Axis::parse("fx_n=0").unwrap()
        ])
        .is_err()
    );
    assert!(
        Cases::grid(vec![
            Axis::parse("p0=1").unwrap(),
            Axis::parse("p0=2").unwrap()
        ])
        .is_err()
    );
}

#[test]
fn the_order_is_row_major_and_ranges_include_both_ends() {
    let cases = grid(&["fz_n=1000:3000:3", "slip=0,0.1"]);
    let base = Base::new(Preset::Table2.params());
    let got: Vec<(f64, f64)> = (0..6)
        .map(|i| {
            let c = cases.case(i, &base).unwrap();
            (c.fz_n, c.slip)
        })
        .collect();
    assert_eq!(
        got,
        [
            (1000.0, 0.0),
            (1000.0, 0.1),
            (2000.0, 0.0),
            (2000.0, 0.1),
            (3000.0, 0.0),
            (3000.0, 0.1)
        ]
    );
}

#[test]
fn a_row_depends_only_on_its_case_and_its_warm_block() {
    let base = Base::new(Preset::Table2.params());
    let cases = grid(&["p0=1.5e5,2e5", "fz_n=500:5000:40", "slip=-0.05,0.05"]);
    let run = |order: &mut dyn Iterator<Item = usize>| {
        let mut worker = SweepWorker::new(SweepOptions::default()).unwrap();
        let mut rows = vec![None; cases.len()];
        let ids: Vec<usize> = order.collect();
        // Blocks in the given order, cases in order within a block (as the sweep runs them).
        for b in ids {
            let (lo, hi) = (b * WARM_BLOCK, ((b + 1) * WARM_BLOCK).min(cases.len()));
            for (i, row) in rows.iter_mut().enumerate().take(hi).skip(lo) {
                *row = Some(
                    worker
                        .run_indexed(i, &cases.case(i, &base).unwrap())
                        .unwrap(),
                );
            }
        }
        rows
    };
    let blocks = cases.len().div_ceil(WARM_BLOCK);
    let forward = run(&mut (0..blocks));
    let backward = run(&mut (0..blocks).rev());
    assert_eq!(forward, backward);
}

#[test]
fn features_and_signal_equal_a_fresh_sensor_plan() {
    let params = Preset::Int1.params();
    let base = Base {
        speed_kmh: 60.0,
        ..Base::new(params)
    };
    let cases = grid(&["fz_n=1500,3000", "slip=-0.05,0.0"]);
    for kind in [
        SensorKind::Strain,
        SensorKind::Accelerometer,
        SensorKind::Laser,
    ] {
        let mut worker = SweepWorker::new(SweepOptions {
            signal: Some(kind),
            features: true,
            sample_rate_hz: 10_000.0,
            ..SweepOptions::default()
        })
        .unwrap();
        for i in 0..cases.len() {
            let case = cases.case(i, &base).unwrap();
            let row = worker.run(&case).unwrap();
            let config = ModelConfig::converged(&params, 60.0);
            let mut model = Model::new(&params, config).unwrap();
            let mut plan = SensorPlan::new(
                &params,
                60.0,
                config.modes,
                kind,
                &Sampling::new(&params, 1e4),
            )
            .unwrap();
            let n = plan.len();
            let mut ch1 = vec![0.0; n];
            let mut ch2 = vec![
                0.0;
                if kind == SensorKind::Accelerometer {
                    n
                } else {
                    0
                }
            ];
            let lc = LoadCase {
                fz_n: case.fz_n,
                slip: case.slip,
                ..LoadCase::default()
            };
            plan.signal(&mut model, &lc, &mut ch1, &mut ch2).unwrap();
            let scale = ch1.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            assert_eq!(worker.signal().len(), n);
            let worst = worker
                .signal()
                .iter()
                .zip(&ch1)
                .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
            assert!(
                worst <= 1e-12 * scale,
                "{kind:?} case {i}: {worst:e} of {scale:e}"
            );
            let range = plan.first_revolution();
            let t: Vec<f64> = range.clone().map(|j| plan.time(j)).collect();
            let f = extract_features(
                kind,
                &t,
                &ch1[range.clone()],
                plan.omega(),
                params.radius,
                plan.angle(range.start),
            )
            .unwrap();
            let g = row.features.unwrap();
            assert!(
                close(g.entry_angle_rad, f.entry_angle_rad, 1e-9),
                "{kind:?} {i}"
            );
            assert!(
                close(g.contact_length_m, f.contact_length_m, 1e-9),
                "{kind:?} {i}"
            );
        }
    }
    // A signal needs a speed: an error row at rest.
    let mut worker = SweepWorker::new(SweepOptions {
        signal: Some(SensorKind::Strain),
        ..SweepOptions::default()
    })
    .unwrap();
    let at_rest = cases.case(0, &Base::new(params)).unwrap();
    assert!(worker.run(&at_rest).is_err());
}

#[test]
fn a_case_allocates_nothing() {
    let base = Base {
        speed_kmh: 60.0,
        ..Base::new(Preset::Table2.params())
    };
    let cases = grid(&["k_w=3e5,4e5", "fz_n=1000:4000:4", "slip=-0.1,0.02"]);
    let mut worker = SweepWorker::new(SweepOptions {
        signal: Some(SensorKind::Strain),
        features: true,
        curves_points: 360,
        ..SweepOptions::default()
    })
    .unwrap();
    worker.run(&cases.case(0, &base).unwrap()).unwrap();
    let all: Vec<SweepCase> = (0..cases.len())
        .map(|i| cases.case(i, &base).unwrap())
        .collect();
    let n = allocations(|| {
        for (i, c) in all.iter().enumerate() {
            std::hint::black_box(worker.run_indexed(i, c).unwrap());
        }
    });
    assert_eq!(n, 0);
}

/// The limits of every interface: threads by `rules::THREADS`, a case's list columns by
/// `MAX_LIST_VALUES`, both before any case runs.
#[test]
fn a_sweep_refuses_absurd_threads_and_lists() {
    use flexring_sweep::{Sweep, SweepError};
    let sweep = |curves_points| Sweep {
        cases: grid(&["fz_n=1000"]),
        base: Base::new(Preset::Int1.params()),
        options: SweepOptions {
            curves_points,
            ..Default::default()
        },
    };
    for t in [0, 1025, 1_000_000] {
        let e = sweep(0).table_of(0..1, Some(t)).unwrap_err();
        assert!(e.to_string().contains("threads"), "{e}");
    }
    assert_eq!(sweep(0).table_of(0..1, Some(1)).unwrap().len(), 1);
    let e = sweep(10_000_000).table_of(0..1, None).unwrap_err();
    assert!(matches!(e, SweepError::TooManyListValues { .. }), "{e}");
    assert!(SweepWorker::new(sweep(10_000_000).options).is_err());
}
