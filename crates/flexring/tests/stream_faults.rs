//! The streaming estimator on a long record with the faults every real sensor stream has:
//! a glitch, a standstill, a dropout and a NaN block, at known places.

use flexring::inverse::estimate::EstimatorConfig;
use flexring::inverse::stream::{Revolution, StreamConfig, StreamEstimator};
use flexring::sensor::SensorKind;
use flexring::{Params, Preset};
use std::f64::consts::PI;

const FS: f64 = 10_000.0;

struct Faulty {
    y: Vec<f64>,
    /// Sample ranges touched by a fault.
    faults: Vec<(usize, usize, &'static str)>,
}

fn faulty(p: &Params, seconds: f64) -> Faulty {
    let clean =
        flexring::sensor::record::strain_record(p, 1500.0, |_| 60.0, seconds, FS, 0.01).unwrap();
    let peak = clean.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let mut y = clean.clone();
    let mut faults = vec![];
    // A glitch of three times the peak in the first second.
    y[5010] = 3.0 * peak;
    faults.push((5010, 5011, "glitch"));
    // A NaN block of 100 samples.
    for v in &mut y[40_000..40_100] {
        *v = f64::NAN;
    }
    faults.push((40_000, 40_100, "nan"));
    // A dropout of 0.5 s (the samples lost are NaN in the stream).
    for v in &mut y[100_000..105_000] {
        *v = f64::NAN;
    }
    faults.push((100_000, 105_000, "dropout"));
    // A 3 s standstill inserted at 20 s: the strain of the sensor where it stopped, and noise.
    let at = 200_000;
    let still: Vec<f64> = (0..30_000)
        .map(|j| y[at] + 2e-7 * ((j * 7919 % 1000) as f64 / 500.0 - 1.0))
        .collect();
    y.splice(at..at, still);
    faults.push((at, at + 30_000, "standstill"));
    Faulty { y, faults }
}

fn run(p: &Params, y: &[f64]) -> Vec<Revolution> {
    let mut cfg = EstimatorConfig::new(SensorKind::Strain);
    cfg.patch_modes = 120;
    // The records are the paper's model (flexring::sensor::record::strain_record).
    cfg.load = flexring::LoadModel::Distributed;
    let mut st = StreamEstimator::new(p, cfg, StreamConfig::new(FS)).unwrap();
    let mut out = vec![];
    for c in y.chunks(1000) {
        st.push(c, &mut |r| out.push(r));
    }
    st.finish(&mut |r| out.push(r));
    out
}

#[test]
fn faults_cost_only_the_revolutions_they_touch() {
    let p = Preset::Int1.params();
    let f = faulty(&p, 40.0);
    let revs = run(&p, &f.y);
    let per_rev = 2.0 * PI * p.radius / flexring::kmh_to_mps(60.0) * FS;
    let (mut clean, mut touched) = (0, 0);
    for r in &revs {
        let (a, b) = (r.first_sample, r.first_sample + r.samples);
        let touches = f.faults.iter().any(|&(s, e, _)| a < e && s < b);
        let near = f.faults.iter().any(|&(s, e, _)| {
            (a as f64) < e as f64 + 2.0 * per_rev && (s as f64) < b as f64 + 2.0 * per_rev
        });
        let ok = r
            .estimate
            .as_ref()
            .is_ok_and(|e| e.flags == 0 && r.faults == 0);
        if touches {
            touched += 1;
            assert!(!ok, "a revolution touching a fault is flagged: {r:?}");
        } else if !near {
            clean += 1;
            let e = r.estimate.as_ref().unwrap_or_else(|e| panic!("{e} {r:?}"));
            assert!(ok, "{r:?}");
            assert!((e.fz_n - 1500.0).abs() < 0.02 * 1500.0, "{r:?}");
        }
    }
    eprintln!(
        "{} revolutions: {clean} clean and ok, {touched} touching a fault",
        revs.len()
    );
    assert!(clean >= 380, "{clean}");
}

mod fuzz {
    use super::*;
    use proptest::prelude::*;
    use std::sync::OnceLock;

    /// A 1.6 s INT1 record at 60 km/h (some 18 revolutions), made once.
    fn base() -> &'static Vec<f64> {
        static BASE: OnceLock<Vec<f64>> = OnceLock::new();
        BASE.get_or_init(|| {
            flexring::sensor::record::strain_record(
                &Preset::Int1.params(),
                1500.0,
                |_| 60.0,
                1.6,
                FS,
                0.01,
            )
            .unwrap()
        })
    }

    #[derive(Debug, Clone)]
    enum Fault {
        Glitch(usize, f64),
        Nan(usize, usize),
        Still(usize, usize),
        Garbage(usize, usize),
    }

    fn fault() -> impl Strategy<Value = Fault> {
        prop_oneof![
            (0usize..16_000, -10.0f64..10.0).prop_map(|(a, k)| Fault::Glitch(a, k)),
            (0usize..16_000, 1usize..3000).prop_map(|(a, n)| Fault::Nan(a, n)),
            (0usize..16_000, 1usize..8000).prop_map(|(a, n)| Fault::Still(a, n)),
            (0usize..16_000, 1usize..50).prop_map(|(a, n)| Fault::Garbage(a, n)),
        ]
    }

    proptest! {
        #![proptest_config(ProptestConfig {
            cases: std::env::var("FLEXRING_FUZZ_CASES").ok().and_then(|v| v.parse().ok()).unwrap_or(16),
            rng_seed: proptest::test_runner::RngSeed::Fixed(7),
            failure_persistence: None,
            ..ProptestConfig::default()
        })]

        /// Random glitches, NaN blocks, standstills and garbage (huge values) in a good
        /// signal: no panic, and every revolution two revolutions away from every fault is
        /// `ok` within 2 %.
        #[test]
        fn random_faults_cost_only_the_revolutions_near_them(
            faults in proptest::collection::vec(fault(), 1..4)
        ) {
            let p = Preset::Int1.params();
            let mut y = base().clone();
            let peak = y.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            let mut touched: Vec<(usize, usize)> = vec![];
            for f in &faults {
                match *f {
                    Fault::Glitch(a, k) => {
                        let a = a.min(y.len() - 1);
                        y[a] = k * peak;
                        touched.push((a, a + 1));
                    }
                    Fault::Nan(a, n) => {
                        let a = a.min(y.len() - 1);
                        let e = (a + n).min(y.len());
                        y[a..e].iter_mut().for_each(|v| *v = f64::NAN);
                        touched.push((a, e));
                    }
                    Fault::Still(a, n) => {
                        let a = a.min(y.len() - 1);
                        let v = y[a];
                        y.splice(a..a, std::iter::repeat_n(v, n));
                        // Later faults' places shift; mark the insert and what follows it.
                        touched = touched
                            .into_iter()
                            .map(|(s, e)| {
                                (if s >= a { s + n } else { s }, if e > a { e + n } else { e })
                            })
                            .collect();
                        touched.push((a, a + n));
                    }
                    Fault::Garbage(a, n) => {
                        let a = a.min(y.len() - 1);
                        let e = (a + n).min(y.len());
                        y[a..e].iter_mut().for_each(|v| *v = 1e300);
                        touched.push((a, e));
                    }
                }
            }
            let revs = run(&p, &y);
            let per_rev = 2.0 * PI * p.radius / flexring::kmh_to_mps(60.0) * FS;
            for r in &revs {
                let (a, b) = (r.first_sample as f64, (r.first_sample + r.samples) as f64);
                let near = touched
                    .iter()
                    .any(|&(s, e)| a < e as f64 + 2.0 * per_rev && (s as f64) < b + 2.0 * per_rev);
                if let Ok(e) = &r.estimate {
                    prop_assert!(e.fz_n.is_finite() && e.fx_n.is_finite() && e.rms.is_finite());
                }
                if !near {
                    let e = r.estimate.as_ref();
                    prop_assert!(e.is_ok_and(|e| e.flags == 0), "{r:?} faults {faults:?}");
                    let fz = e.map(|e| e.fz_n).unwrap_or(f64::NAN);
                    prop_assert!((fz - 1500.0).abs() < 0.02 * 1500.0, "{r:?}");
                }
            }
        }
    }
}

/// A record without noise (a simulation's, an FMU's) is clean: the sharp patch of a
/// noiseless strain once stood off the median of its neighbours by more than the near-zero
/// noise allows, was "repaired" into a flat top, and every revolution was flagged `clipped`
/// and `glitch`. A spike is now a sample whose neighbours are smooth once it is put back on
/// the local cubic; a kink (the patch edge) keeps its neighbours' residuals.
#[test]
fn a_noiseless_record_is_not_flagged() {
    let p = Preset::Int1.params();
    let clean =
        flexring::sensor::record::strain_record(&p, 1500.0, |_| 60.0, 1.0, FS, 0.0).unwrap();
    let revs = run(&p, &clean);
    assert!(revs.len() >= 6, "{}", revs.len());
    for r in &revs {
        let e = r.estimate.as_ref().unwrap();
        assert_eq!(e.flags, 0, "rev {}: flags {}", r.rev, e.flags);
        assert!((e.fz_n - 1500.0).abs() < 1.5, "rev {}: {}", r.rev, e.fz_n);
    }
}

/// A small lone spike (40 noise deviations, about 1 % of the range) is still found and repaired,
/// in the revolution that holds it only.
#[test]
fn a_small_lone_spike_is_repaired() {
    use flexring::inverse::estimate::flags;
    let p = Preset::Int1.params();
    let noise = 1e-6;
    let mut y =
        flexring::sensor::record::strain_record(&p, 1500.0, |_| 60.0, 1.0, FS, noise).unwrap();
    let at = 3000;
    y[at] += 40.0 * noise;
    let revs = run(&p, &y);
    let hit: Vec<_> = revs
        .iter()
        .filter(|r| {
            r.estimate
                .as_ref()
                .is_ok_and(|e| e.flags & flags::GLITCH != 0)
        })
        .map(|r| (r.first_sample, r.samples))
        .collect();
    assert_eq!(hit.len(), 1, "{hit:?}");
    assert!(hit[0].0 <= at && at < hit[0].0 + hit[0].1, "{hit:?}");
}

/// A standstill whose sensor reads one constant value (an ADC at rest) is visible and costs
/// only its own revolutions (#24, item 12): its zero noise let the samples before it pass for
/// passages after a re-detection, and the stream never recovered (24 of 31 revolutions
/// flagged); and a standstill left no row at all ("16 revolutions, 16 ok" for 18). A long
/// one (3 s) is one row flagged `standstill` without an estimate; a short one (1 s) flags
/// the two revolutions around it.
#[test]
fn a_constant_standstill_is_one_flagged_row_and_the_stream_recovers() {
    use flexring::inverse::estimate::flags;
    let p = Preset::Int1.params();
    let clean =
        flexring::sensor::record::strain_record(&p, 1500.0, |_| 60.0, 2.0, FS, 0.01).unwrap();
    let at = 8000;
    for (seconds, rows_without) in [(3.0, 1), (1.0, 0)] {
        let mut y = clean.clone();
        let still = vec![y[at]; (seconds * FS) as usize];
        y.splice(at..at, still);
        let revs = run(&p, &y);
        let standstill: Vec<&Revolution> = revs
            .iter()
            .filter(|r| {
                r.faults & flags::STANDSTILL != 0
                    || r.estimate
                        .as_ref()
                        .is_ok_and(|e| e.flags & flags::STANDSTILL != 0)
            })
            .collect();
        assert!(!standstill.is_empty(), "{seconds} s: no standstill flag");
        let without = revs.iter().filter(|r| r.estimate.is_err()).count();
        assert_eq!(without, rows_without, "{seconds} s");
        // Every revolution clear of the standstill is estimated as on the clean record.
        let per_rev = 2.0 * PI * p.radius / flexring::kmh_to_mps(60.0) * FS;
        let clear = |r: &Revolution| {
            let (a, b) = (r.first_sample as f64, (r.first_sample + r.samples) as f64);
            b + per_rev < at as f64 || a > at as f64 + seconds * FS + per_rev
        };
        let mut after = 0;
        for r in revs.iter().filter(|r| clear(r)) {
            let e = r.estimate.as_ref().unwrap();
            assert_eq!(e.flags, 0, "{seconds} s: rev {}: {:?}", r.rev, r);
            assert!(
                (e.fz_n - 1500.0).abs() < 0.02 * 1500.0,
                "{seconds} s: {r:?}"
            );
            after += usize::from(r.first_sample > at);
        }
        assert!(
            after >= 10,
            "{seconds} s: {after} clean revolutions after the standstill"
        );
    }
}

/// After a standstill the wheel may roll again at another speed (80 km/h, stop, 30 km/h):
/// the revolutions after it are estimated at their own speed, and no passage is invented in
/// their longer gaps from the period before the stop.
#[test]
fn after_a_standstill_the_wheel_may_come_back_slower() {
    let p = Preset::Int1.params();
    let fast =
        flexring::sensor::record::strain_record(&p, 1500.0, |_| 80.0, 1.0, FS, 0.01).unwrap();
    let slow =
        flexring::sensor::record::strain_record(&p, 1500.0, |_| 30.0, 2.0, FS, 0.01).unwrap();
    let mut y = fast.clone();
    y.extend(std::iter::repeat_n(fast[fast.len() - 1], 30_000));
    let at = y.len();
    y.extend_from_slice(&slow);
    let revs = run(&p, &y);
    let per_rev = 2.0 * PI * p.radius / flexring::kmh_to_mps(30.0) * FS;
    let after: Vec<&Revolution> = revs
        .iter()
        .filter(|r| r.first_sample as f64 > at as f64 + per_rev)
        .collect();
    assert!(
        after.len() >= 5,
        "{} revolutions after the stop",
        after.len()
    );
    for r in after {
        let e = r.estimate.as_ref().unwrap();
        assert_eq!(e.flags, 0, "{r:?}");
        assert!((e.speed_kmh - 30.0).abs() < 0.3, "{r:?}");
        assert!((e.fz_n - 1500.0).abs() < 0.02 * 1500.0, "{r:?}");
    }
}
