//! `flexring bench`: times the reference case in-process on the user's machine.

use anyhow::Result;
use flexring_bench::{EstimateCase, ReferenceCase, StreamCase, UnilateralCase, UnilateralKind};
use indicatif::{ProgressBar, ProgressStyle};
use std::hint::black_box;
use std::time::Instant;

/// Median time per call \[ns\] of `f`, over `samples` samples of `batch` calls each, after a
/// warm-up of one sample.
fn median_ns(samples: usize, batch: usize, bar: &ProgressBar, mut f: impl FnMut()) -> f64 {
    for _ in 0..batch {
        f();
    }
    let mut t: Vec<f64> = (0..samples)
        .map(|_| {
            let start = Instant::now();
            for _ in 0..batch {
                f();
            }
            bar.inc(1);
            start.elapsed().as_nanos() as f64 / batch as f64
        })
        .collect();
    t.sort_by(f64::total_cmp);
    t[t.len() / 2]
}

/// The median over `samples` pairs of the time of `a` less that of `b` \[ns\], the two run in
/// turn so that each pair sees the same state of a shared machine (after one warm-up pair).
fn paired_difference_ns(
    samples: usize,
    bar: &ProgressBar,
    mut a: impl FnMut(),
    mut b: impl FnMut(),
) -> f64 {
    a();
    b();
    let time = |f: &mut dyn FnMut()| {
        let start = Instant::now();
        f();
        start.elapsed().as_nanos() as f64
    };
    let mut d: Vec<f64> = (0..samples)
        .map(|i| {
            // Alternate which goes first.
            let (ta, tb) = if i % 2 == 0 {
                let ta = time(&mut a);
                (ta, time(&mut b))
            } else {
                let tb = time(&mut b);
                (time(&mut a), tb)
            };
            bar.inc(1);
            ta - tb
        })
        .collect();
    d.sort_by(f64::total_cmp);
    d[d.len() / 2]
}

/// Median times per call \[ns\] of `f` with the kernels' dispatch on and off (the SSE2
/// baseline), over `samples` samples of `batch` calls each, the two builds alternating sample
/// by sample so that both see the same state of a shared machine; after a warm-up of at least
/// 200 ms (a cold or descheduled core made the first figure of a run up to twice too slow).
fn dispatched_and_baseline_ns(
    samples: usize,
    batch: usize,
    bar: &ProgressBar,
    mut f: impl FnMut(),
) -> (f64, f64) {
    let warm = Instant::now();
    while warm.elapsed().as_millis() < 200 {
        for _ in 0..batch {
            f();
        }
    }
    let mut time = |on: bool| {
        flexring::simd::set_dispatch(on);
        let start = Instant::now();
        for _ in 0..batch {
            f();
        }
        start.elapsed().as_nanos() as f64 / batch as f64
    };
    let (mut fast, mut base) = (Vec::with_capacity(samples), Vec::with_capacity(samples));
    for _ in 0..samples {
        fast.push(time(true));
        base.push(time(false));
        bar.inc(2);
    }
    flexring::simd::set_dispatch(true);
    let median = |mut t: Vec<f64>| {
        t.sort_by(f64::total_cmp);
        t[t.len() / 2]
    };
    (median(fast), median(base))
}

const SWEEP_CASE: &str =
    "table2, distributed load, summary rows, fz_n=500:5000:256 x slip=-0.2:0.2:64, in memory";
const SWEEP_SIGNAL_CASE: &str = "table2, strain revolution at 10 kHz and 60 km/h with its features, fz_n=500:5000:64 x slip=-0.2:0.2:32, in memory";

const SWEEP_UNILATERAL_CASE: &str = "table2, unilateral contact (its tread layer), summary rows, fz_n=500:5000:256 x slip=-0.2:0.2:64, in memory";

/// The bench sweeps: summary rows, or with a strain revolution, on the paper's parabola (the
/// measurement of earlier releases); `unilateral` the summary rows on the unilateral contact.
fn sweep_fixture(signal: bool, unilateral: bool) -> Result<flexring_sweep::Sweep> {
    use flexring_sweep::{Axis, Base, Cases, SweepOptions};
    let (fz, slip, speed) = if signal {
        ("fz_n=500:5000:64", "slip=-0.2:0.2:32", 60.0)
    } else {
        ("fz_n=500:5000:256", "slip=-0.2:0.2:64", 0.0)
    };
    Ok(flexring_sweep::Sweep {
        cases: Cases::grid(vec![Axis::parse(fz)?, Axis::parse(slip)?])?,
        base: Base {
            speed_kmh: speed,
            ..Base::new(flexring::Preset::Table2.params())
        },
        options: SweepOptions {
            load: if unilateral {
                flexring::LoadModel::Unilateral
            } else {
                flexring::LoadModel::Distributed
            },
            signal: signal.then_some(flexring::sensor::SensorKind::Strain),
            features: signal,
            ..SweepOptions::default()
        },
    })
}

/// The sensor FMU's communication step with a new `fz_n` every step \[ns\] (table2, its
/// default set-up: the converged modes and the unilateral contact).
#[cfg(feature = "fmu")]
fn fmu_sensor_new_load_ns(samples: usize, bar: &ProgressBar) -> Result<f64> {
    use flexring_fmu::variables::value_reference;
    use flexring_fmu::{FmuKind, Instance, Value};
    let kind = FmuKind::Sensor;
    let mut i = Instance::initialised(kind, &[])?;
    let fz = value_reference(kind, "fz_n").expect("the sensor FMU has fz_n");
    let (h, mut k) = (1e-4, 0u64);
    let mut failed = None;
    let ns = median_ns(samples, 200, bar, || {
        let v = 3000.0 * (1.0 + 0.01 * ((k % 2) as f64));
        let step = i
            .set(fz, Value::Real(v))
            .and_then(|()| i.do_step(black_box(k as f64 * h), h));
        if let Err(e) = step {
            failed.get_or_insert(e);
        }
        k += 1;
    });
    match failed {
        Some(e) => Err(e.into()),
        None => Ok(ns),
    }
}

/// The fewest pairs of passes the tracking layer's figure is the median of.
const TRACK_PAIRS: usize = 30;

/// Runs the measurements and prints them.
pub fn run(json: bool, samples: usize) -> Result<()> {
    let samples = samples.max(1);
    let direct_samples = samples.div_ceil(10).max(3);
    let mut case = ReferenceCase::new()?;
    let mut unilateral = UnilateralCase::new(UnilateralKind::Reference)?;
    let mut uni_warm_case = UnilateralCase::new(UnilateralKind::Warm)?;
    let mut uni_cold_case = UnilateralCase::new(UnilateralKind::Cold)?;
    let mut points = usize::MAX;
    let mut fast_points = usize::MAX;
    let mut estimate = EstimateCase::new()?;
    let mut estimate_uni = EstimateCase::with_load(flexring::LoadModel::Unilateral)?;
    let mut stream = StreamCase::new()?;
    let track = flexring_bench::TrackCase::new()?;
    let mut lateral = flexring_bench::LateralCase::new()?;
    let stream_samples = samples.div_ceil(20).max(3);
    let sweep_samples = samples.div_ceil(20).max(3);
    let bar = ProgressBar::new(
        (12 * samples
            + direct_samples
            + stream_samples
            + 3 * stream_samples.max(TRACK_PAIRS / 3)
            + 4 * sweep_samples) as u64,
    );
    bar.set_style(
        ProgressStyle::with_template("{msg:>18} [{bar:40}] {pos}/{len} samples")
            .expect("static template")
            .progress_chars("=> "),
    );
    bar.set_message("fast path");
    let (fast, fast_sse2) = dispatched_and_baseline_ns(samples, 2000, &bar, || {
        case.run_fast().expect("reference case solves");
        black_box(case.strain[180]);
    });
    bar.set_message("patch solve");
    let patch = median_ns(samples, 100, &bar, || {
        black_box(case.run_patch_solve().expect("reference patch solves"));
    });
    bar.set_message("lateral estimate");
    let lateral_ns = median_ns(samples, 20, &bar, || {
        black_box(lateral.run().expect("the lateral case estimates"));
    });
    bar.set_message("unilateral case");
    let uni = median_ns(samples, 10, &bar, || {
        points = points.min(unilateral.run().expect("unilateral case solves"));
    });
    bar.set_message("unilateral, warm");
    let uni_warm = median_ns(samples, 200, &bar, || {
        fast_points = fast_points.min(uni_warm_case.run().expect("unilateral case solves"));
    });
    bar.set_message("unilateral, cold");
    let uni_cold = median_ns(samples, 20, &bar, || {
        fast_points = fast_points.min(uni_cold_case.run().expect("unilateral case solves"));
    });
    bar.set_message("estimate, warm");
    let mut failed = None;
    let warm = median_ns(samples, 20, &bar, || {
        if let Err(e) = estimate.run(false) {
            failed.get_or_insert(e);
        }
    });
    bar.set_message("estimate, cold");
    let cold = median_ns(samples, 5, &bar, || {
        if let Err(e) = estimate.run(true) {
            failed.get_or_insert(e);
        }
    });
    bar.set_message("estimate, unilateral");
    let uni_est_warm = median_ns(samples, 20, &bar, || {
        if let Err(e) = estimate_uni.run(false) {
            failed.get_or_insert(e);
        }
    });
    bar.set_message("estimate, uni. cold");
    let uni_est_cold = median_ns(samples, 5, &bar, || {
        if let Err(e) = estimate_uni.run(true) {
            failed.get_or_insert(e);
        }
    });
    if let Some(e) = failed {
        anyhow::bail!("the estimator's bench case failed: {e}");
    }
    // The stream: per revolution, over whole passes of the record.
    bar.set_message("stream, 40-100 km/h");
    let (mut revs, mut ok) = (0, 0);
    let pass = median_ns(stream_samples, 1, &bar, || {
        let (r, o) = stream.run();
        revs = r;
        ok = o;
    });
    if revs == 0 {
        anyhow::bail!("the stream's bench case gave no revolution");
    }
    let varying = pass / revs as f64;
    // The tracking layer: the same record through a tracking and a plain stream, per
    // revolution; the difference is the layer's cost.
    bar.set_message("stream, tracking");
    let (mut t_revs, mut p_revs) = (0, 0);
    let track = std::cell::RefCell::new(track);
    // Enough pairs that the median of a difference is steady (9 pairs spread it 30-78 µs,
    // 30 pairs 23.2-23.5 µs): a pair is two passes of 36 revolutions, some 7 ms.
    let pairs = (3 * stream_samples).max(TRACK_PAIRS);
    let diff = paired_difference_ns(
        pairs,
        &bar,
        || t_revs = track.borrow_mut().run(true),
        || p_revs = track.borrow_mut().run(false),
    );
    if t_revs == 0 || t_revs != p_revs {
        anyhow::bail!("the tracking bench case gave {t_revs} and {p_revs} revolutions");
    }
    let tracking = diff / t_revs as f64;
    // Sweeps: whole runs of the in-memory sweep (no file), the median run.
    bar.set_message("sweep, 2 threads");
    let summary = sweep_fixture(false, false)?;
    let run = |s: &flexring_sweep::Sweep, threads: usize| {
        s.run::<flexring_sweep::SweepError>(
            0..s.cases.len(),
            4096,
            Some(threads),
            None,
            |t| {
                black_box(t);
                Ok(())
            },
            |_| {},
        )
        .expect("the bench sweep runs");
    };
    let per_case = |ns: f64, s: &flexring_sweep::Sweep| ns / s.cases.len() as f64;
    let sweep2 = per_case(
        median_ns(sweep_samples, 1, &bar, || run(&summary, 2)),
        &summary,
    );
    bar.set_message("sweep, 1 thread");
    let sweep1 = per_case(
        median_ns(sweep_samples, 1, &bar, || run(&summary, 1)),
        &summary,
    );
    bar.set_message("sweep with signals");
    let signals = sweep_fixture(true, false)?;
    let sweep_sig = per_case(
        median_ns(sweep_samples, 1, &bar, || run(&signals, 2)),
        &signals,
    );
    bar.set_message("sweep, unilateral");
    let uni_sweep = sweep_fixture(false, true)?;
    let sweep_uni = per_case(
        median_ns(sweep_samples, 1, &bar, || run(&uni_sweep, 2)),
        &uni_sweep,
    );
    // The sensor FMU with a new load every communication step (the default load model).
    #[cfg(feature = "fmu")]
    let fmu_new_load = {
        bar.set_message("sensor FMU, new load");
        fmu_sensor_new_load_ns(samples, &bar)?
    };
    #[cfg(not(feature = "fmu"))]
    let fmu_new_load = f64::NAN;
    case.run_fast()?;
    bar.set_message("direct triple sum");
    let direct = median_ns(direct_samples, 1, &bar, || {
        case.run_direct();
        black_box(case.strain[180]);
    });
    bar.finish_and_clear();
    let ratio = direct / fast;
    if json {
        println!(
            "{}",
            serde_json::json!({
                "case": "table2, 3000 N, no slip, distributed, 100 load steps, 30 modes, 360 points",
                "fast_ns": fast,
                "fast_sse2_ns": fast_sse2,
                "simd": flexring::simd::level(),
                "direct_ns": direct,
                "ratio": ratio,
                "patch_solve_ns": patch,
                "unilateral_solve_ns": uni,
                "unilateral_case": "int1, 4500/5000/5500 N in turn, free rolling, 120 modes, the general active set on the Winkler tread k_t = e_t b/t_t (the earlier measurement)",
                "unilateral_contact_points_min": points,
                "unilateral_warm_ns": uni_warm,
                "unilateral_cold_ns": uni_cold,
                "unilateral_fast_case": "int1, its tread layer, 120 modes, free rolling; warm: 4500-5500 N in 10 N steps; cold: the tire changed before every solve (kernel and factorization made again), 5000 N",
                "unilateral_fast_contact_points_min": fast_points,
                "estimate_warm_ns": warm,
                "estimate_cold_ns": cold,
                "estimate_varying_speed_ns": varying,
                "estimate_unilateral_warm_ns": uni_est_warm,
                "estimate_unilateral_cold_ns": uni_est_cold,
                "estimate_case": "int1 strain, 1500 N, slip -0.08, 10 kHz, 60 km/h, 1 % noise, 30 harmonics, per revolution (the parabola; the unilateral keys: signal and estimate on the unilateral contact, INT1's tread layer, contact on 120 modes)",
                "stream_case": "int1 strain, 1500 N, 10 kHz, 40-100-40 km/h in 6 s, 1 % noise, per revolution (cut, resampled, estimated)",
                "stream_revolutions": revs,
                "estimate_tracking_warm_ns": tracking,
                "estimate_tracking_case": "int1 strain, 10 kHz, 60 km/h, a new load every 3 revolutions (1000-3000 N), 0.5 % noise, the default estimator (unilateral); tracking p0 and k_w of the matched tire (no rebuild), per revolution, less the same stream untracked",
                "stream_revolutions_unflagged": ok,
                "sweep_cases_per_s": 1e9 / sweep2,
                "sweep_signal_cases_per_s": 1e9 / sweep_sig,
                "sweep_scaling": sweep1 / sweep2,
                "sweep_case": SWEEP_CASE,
                "sweep_signal_case": SWEEP_SIGNAL_CASE,
                "sweep_unilateral_cases_per_s": 1e9 / sweep_uni,
                "sweep_unilateral_case": SWEEP_UNILATERAL_CASE,
                "estimate_lateral_warm_ns": lateral_ns,
                "estimate_lateral_case": "table2, the unilateral contact, 3000 N, 60 km/h, a gauge pair at +-4 cm (strain_diff), slip angle 0.02 rad, 10 kHz, 0.5 % noise, 30 harmonics, the in-plane case known; per revolution (the measured harmonics, the linear start, Gauss-Newton steps of two brush solves each)",
                "fmu_sensor_new_load_ns": fmu_new_load,
                "fmu_case": "the sensor FMU (table2, 121 modes, the unilateral contact), a new fz_n at every 0.1 ms step",
            })
        );
    } else {
        println!("reference case: Table 2, 3000 N, no slip, distributed load, 100 load steps,");
        println!(
            "                30 modes, w/v/strain at 360 points (median of {samples} samples)"
        );
        println!("fast path          {fast:>14.0} ns");
        println!(
            "fast path, SSE2    {fast_sse2:>14.0} ns  (dispatched build: {})",
            flexring::simd::level()
        );
        println!("direct triple sum  {direct:>14.0} ns");
        println!("ratio              {ratio:>14.0} x");
        println!("patch solve        {patch:>14.0} ns");
        println!(
            "lateral estimate   {lateral_ns:>14.0} ns  (table2, unilateral, 3000 N, gauge pair, 0.02 rad, per revolution)"
        );
        println!(
            "unilateral case    {uni:>14.0} ns  (int1, 4500-5500 N, 120 modes, >= {points} points in contact; general solver, Winkler tread)"
        );
        println!(
            "unilateral, warm   {uni_warm:>14.0} ns  (int1 tread layer, 4500-5500 N in 10 N steps, >= {fast_points} points)"
        );
        println!(
            "unilateral, cold   {uni_cold:>14.0} ns  (the tire new at every solve: kernel and factorization)"
        );
        println!(
            "estimate, warm     {warm:>14.0} ns  per revolution (int1 strain, 10 kHz, 60 km/h)"
        );
        println!("estimate, cold     {cold:>14.0} ns  per revolution");
        println!(
            "tracking layer     {tracking:>14.0} ns  per revolution, warm (p0 and k_w tracked, less the untracked stream)"
        );
        println!(
            "estimate, unilat.  {uni_est_warm:>14.0} ns  per revolution, warm (the same, made and estimated on the unilateral contact)"
        );
        println!("estimate, unil. cold {uni_est_cold:>12.0} ns  per revolution");
        println!(
            "stream, varying    {varying:>14.0} ns  per revolution (40-100-40 km/h; {ok} of {revs} unflagged)"
        );
        println!(
            "sweep              {:>14.0} cases/s on 2 threads ({SWEEP_CASE}); scaling {:.2}",
            1e9 / sweep2,
            sweep1 / sweep2
        );
        println!(
            "sweep, signals     {:>14.0} cases/s on 2 threads ({SWEEP_SIGNAL_CASE})",
            1e9 / sweep_sig
        );
        println!(
            "sweep, unilateral  {:>14.0} cases/s on 2 threads ({SWEEP_UNILATERAL_CASE})",
            1e9 / sweep_uni
        );
        println!(
            "sensor FMU step    {fmu_new_load:>14.0} ns  (a new fz_n every step, the unilateral contact)"
        );
    }
    Ok(())
}
