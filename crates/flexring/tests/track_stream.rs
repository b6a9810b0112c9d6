//! Self-calibration in the stream (#26): records made by a tire that is not its preset, at
//! loads that change every few revolutions, tracked back; a constant load that holds; a
//! saved state that round-trips.

use flexring::inverse::estimate::{EstimatorConfig, flags};
use flexring::inverse::stream::{Revolution, StreamConfig, StreamEstimator, TrackSpec};
use flexring::inverse::track::TrackConfig;
use flexring::sensor::SensorKind;
use flexring::{LoadModel, Params, Preset};

const FS: f64 = 10_000.0;

/// Revolutions of the tire `p` (each the model's, from the mount angle −π, so that they
/// join): revolution r at the load `loads[(r / per) % len]` (a new load every `per`
/// revolutions) and the speed `60 + 30 sin(2π r / 80)` km/h (30-90 km/h, a few m/s² at
/// most), with Gaussian noise of `noise` times the range. Returns the record and each
/// revolution's load and first sample.
fn record(
    p: &Params,
    loads: &[f64],
    per: usize,
    revs: usize,
    noise: f64,
) -> (Vec<f64>, Vec<(f64, usize)>) {
    record_of(|_| *p, loads, per, revs, noise)
}

/// [`record`] of a tire that changes: revolution r of `tire(r)`
/// ([`flexring::sensor::record::varying_load_record`], seed 11).
fn record_of(
    tire: impl Fn(usize) -> Params,
    loads: &[f64],
    per: usize,
    revs: usize,
    noise: f64,
) -> (Vec<f64>, Vec<(f64, usize)>) {
    let kmh = |r: usize| 60.0 + 30.0 * (2.0 * std::f64::consts::PI * r as f64 / 80.0).sin();
    flexring::sensor::record::varying_load_record(tire, loads, per, revs, kmh, noise, 11).unwrap()
}

fn run(st: &mut StreamEstimator, y: &[f64]) -> Vec<Revolution> {
    let mut out = vec![];
    for c in y.chunks(4096) {
        st.push(c, &mut |r| out.push(r));
    }
    st.finish(&mut |r| out.push(r));
    out
}

fn stream(p: &Params, keys: &[&'static str]) -> StreamEstimator {
    let cfg = EstimatorConfig::new(SensorKind::Strain);
    let s = StreamConfig::new(FS);
    if keys.is_empty() {
        StreamEstimator::new(p, cfg, s).unwrap()
    } else {
        let spec = TrackSpec {
            keys: keys.to_vec(),
            config: TrackConfig::default(),
            state: None,
        };
        StreamEstimator::with_tracking(p, cfg, s, &spec).unwrap()
    }
}

/// One case of the table: the record of `truth`, estimated untracked and tracking `keys`
/// from `start`; prints the table's row and returns the tracked revolutions and the largest
/// |Fz error| of the last 20 revolutions, tracked and untracked.
fn case(
    name: &str,
    start: &Params,
    truth: &Params,
    keys: &[&'static str],
    loads: &[f64],
    revs: usize,
) -> (Vec<Revolution>, f64, f64) {
    let (y, fz) = record(truth, loads, 3, revs, 0.005);
    let tracked = run(&mut stream(start, keys), &y);
    let plain = run(&mut stream(start, &[]), &y);
    // The load of the record's revolution that holds a revolution's passage.
    let load_at = |r: &Revolution| {
        let at = (r.t_s * FS).round() as usize;
        fz[fz.partition_point(|(_, first)| *first <= at) - 1].0
    };
    let err = |rs: &[Revolution]| {
        rs.iter()
            .rev()
            .take(20)
            .map(|r| {
                let e = r.estimate.as_ref().expect("an estimate");
                ((e.fz_n - load_at(r)) / load_at(r)).abs()
            })
            .fold(0.0, f64::max)
    };
    let (et, eu) = (err(&tracked), err(&plain));
    for (k, key) in keys.iter().enumerate() {
        let at = |n: usize| {
            tracked
                .get(n.min(tracked.len()) - 1)
                .map_or(f64::NAN, |r| r.track.unwrap().values[k])
        };
        let t = truth.get(key).unwrap();
        eprintln!(
            "| {name} | {key} | {t:.4e} | {:.4e} | {:.4e} | {:.4e} | {:.2} % | {:.2} % |",
            at(20),
            at(60),
            at(200),
            100.0 * et,
            100.0 * eu
        );
    }
    (tracked, et, eu)
}

/// The tracked value of key `k` after revolution `n` (1-based) relative to `truth`.
fn rel(revs: &[Revolution], n: usize, k: usize, truth: f64) -> f64 {
    (revs[n - 1].track.unwrap().values[k] - truth) / truth
}

const LOADS: [f64; 6] = [1000.0, 2600.0, 1700.0, 3000.0, 1300.0, 2200.0];

#[test]
fn a_stiffer_foundation_and_a_softer_belt_are_tracked() {
    let start = Params::preset(Preset::Int1);
    let mut truth = start;
    truth.k_w *= 1.15;
    truth.ei *= 0.85;
    let (revs, et, eu) = case(
        "k_w ×1.15, ei ×0.85",
        &start,
        &truth,
        &["k_w", "ei"],
        &LOADS,
        60,
    );
    assert!(revs.len() >= 57, "{} revolutions", revs.len());
    assert!(rel(&revs, revs.len(), 0, truth.k_w).abs() < 0.05);
    assert!(rel(&revs, revs.len(), 1, truth.ei).abs() < 0.05);
    assert!(et < 0.02 && eu > et, "tracked {et}, untracked {eu}");
}

#[test]
fn a_low_pressure_is_tracked() {
    let start = Params::preset(Preset::Int1);
    let mut truth = start;
    truth.p0 *= 0.8;
    let (revs, et, eu) = case("p0 ×0.8", &start, &truth, &["p0"], &LOADS, 60);
    assert!(rel(&revs, revs.len(), 0, truth.p0).abs() < 0.05);
    assert!(et < 0.02 && eu > et, "tracked {et}, untracked {eu}");
}

#[test]
fn a_stiffer_and_a_worn_tread_are_tracked() {
    let start = Params::preset(Preset::Int1);
    let mut truth = start;
    truth.e_t *= 1.3;
    truth.t_t *= 0.6;
    let (revs, et, eu) = case(
        "e_t ×1.3, t_t ×0.6",
        &start,
        &truth,
        &["e_t", "t_t"],
        &LOADS,
        60,
    );
    let n = revs.len();
    assert!(rel(&revs, n, 0, truth.e_t).abs() < 0.05);
    assert!(rel(&revs, n, 1, truth.t_t).abs() < 0.05);
    assert!(et < 0.02, "tracked {et}, untracked {eu}");
}

/// k_x without slip (Fx = 0) is not seen: the tracker says so from the first revolution and
/// holds every key at its start, at a constant load as at a varying one.
#[test]
fn an_unseen_key_is_flagged_and_held() {
    let start = Params::preset(Preset::Int1);
    let (revs, _, _) = case(
        "k_x, no slip",
        &start,
        &start,
        &["k_w", "ei", "k_x"],
        &[2000.0],
        30,
    );
    for r in &revs {
        let t = r.track.unwrap();
        assert!(!t.identifiable);
        let e = r.estimate.as_ref().unwrap();
        assert!(e.flags & flags::TRACK_UNIDENTIFIABLE != 0);
        for (k, key) in ["k_w", "ei", "k_x"].iter().enumerate() {
            assert_eq!(t.values[k], start.get(key).unwrap());
        }
    }
}

/// At a constant load the tracked values of the start tire stay within three standard
/// errors of the truth at every revolution (the first updates are the noisiest), and the
/// last within two, whatever the flag says.
#[test]
fn a_constant_load_does_not_drift() {
    let start = Params::preset(Preset::Int1);
    let (revs, _, _) = case(
        "constant load",
        &start,
        &start,
        &["k_w", "ei"],
        &[2000.0],
        40,
    );
    let mut held = 0;
    for r in &revs {
        let t = r.track.unwrap();
        held += usize::from(!t.identifiable);
        for (k, key) in ["k_w", "ei"].iter().enumerate() {
            let truth = start.get(key).unwrap();
            let bound = if r.rev == revs.len() { 2.0 } else { 3.0 };
            assert!(
                (t.values[k] - truth).abs() <= bound * t.std_errors[k],
                "rev {} {key}: {} ± {} for {truth}",
                r.rev,
                t.values[k],
                t.std_errors[k]
            );
        }
    }
    eprintln!(
        "constant load: {held} of {} revolutions held (unidentifiable)",
        revs.len()
    );
}

/// What a trip learned starts the next: the saved state gives a stream the same values and
/// standard errors, and it goes on from them (its JSON form: the CLI's `--track-state`
/// test).
#[test]
fn a_saved_state_round_trips() {
    let start = Params::preset(Preset::Int1);
    let mut truth = start;
    truth.k_w *= 1.15;
    truth.ei *= 0.85;
    let (y, _) = record(&truth, &LOADS, 3, 60, 0.005);
    let half = y.len() / 2;
    let mut first = stream(&start, &["k_w", "ei"]);
    run(&mut first, &y[..half]);
    let saved = first.track_state().unwrap();
    let back = saved.clone();
    let spec = TrackSpec {
        keys: vec!["k_w", "ei"],
        config: TrackConfig::default(),
        state: Some(back),
    };
    let mut second = StreamEstimator::with_tracking(
        &start,
        EstimatorConfig::new(SensorKind::Strain),
        StreamConfig::new(FS),
        &spec,
    )
    .unwrap();
    let (a, b) = (
        first.track_values().unwrap(),
        second.track_values().unwrap(),
    );
    for k in 0..2 {
        approx::assert_relative_eq!(a.values[k], b.values[k], max_relative = 1e-12);
        approx::assert_relative_eq!(a.std_errors[k], b.std_errors[k], max_relative = 1e-9);
    }
    let revs = run(&mut second, &y[half..]);
    let last = revs.last().unwrap().track.unwrap();
    assert!(((last.values[0] - truth.k_w) / truth.k_w).abs() < 0.05);
    assert!(((last.values[1] - truth.ei) / truth.ei).abs() < 0.05);
    // Another set of keys is refused.
    let other = TrackSpec {
        keys: vec!["p0"],
        ..spec
    };
    assert!(
        StreamEstimator::with_tracking(
            &start,
            EstimatorConfig::new(SensorKind::Strain),
            StreamConfig::new(FS),
            &other
        )
        .is_err()
    );
}

/// A leak: p0 falls 20 % over 200 revolutions. The tracked pressure follows within its
/// memory (50 revolutions): from the 60th revolution on it lies between the truth now and
/// the truth a memory ago (within 1 %).
#[test]
fn a_leak_is_followed_within_the_memory() {
    let start = Params::preset(Preset::Int1);
    let p0 = |r: f64| start.p0 * (1.0 - 0.2 * (r / 200.0).min(1.0));
    let (y, at) = record_of(
        |r| {
            let mut p = start;
            p.p0 = p0(r as f64);
            p
        },
        &LOADS,
        3,
        200,
        0.005,
    );
    let revs = run(&mut stream(&start, &["p0"]), &y);
    let memory = TrackConfig::default().memory_revs;
    let mut worst: f64 = 0.0;
    for r in &revs {
        // The record's revolution that holds this one's passage.
        let i = at.partition_point(|(_, first)| *first <= (r.t_s * FS).round() as usize) - 1;
        let tracked = r.track.unwrap().values[0];
        if i >= 60 {
            let (now, before) = (p0(i as f64), p0(i as f64 - memory));
            assert!(
                tracked >= now * 0.99 && tracked <= before * 1.01,
                "revolution {i}: p0 {tracked} for {now} (a memory ago {before})"
            );
            worst = worst.max((tracked - now).abs() / now);
        }
    }
    eprintln!(
        "leak: worst lag {:.2} % of p0 after the 60th revolution",
        100.0 * worst
    );
}

/// What the tracking layer reads off an estimate without solving (the model's harmonics at
/// the estimate and their load derivatives) is the model's: equal to `model_harmonics` at
/// the estimate, and its columns to central differences of it.
#[test]
fn the_solution_harmonics_are_the_models_at_the_estimate() {
    use flexring::inverse::estimate::Estimator;
    let p = Params::preset(Preset::Int1);
    let (rev, _) = flexring::sensor::record::revolution(
        &p,
        SensorKind::Strain,
        1800.0,
        0.01,
        60.0,
        LoadModel::Unilateral,
    )
    .unwrap();
    let mut est = Estimator::new(&p, 60.0, EstimatorConfig::new(SensorKind::Strain)).unwrap();
    let e = est.estimate(&rev, FS, Some(60.0)).unwrap();
    let m = est.harmonics_len();
    let (mut m0, mut ju) = (vec![0.0; m], vec![0.0; 3 * m]);
    est.solution_harmonics(&mut m0, &mut ju).unwrap();
    let v = 60.0 / 3.6;
    let (fz, slip, off) = (e.fz_n, e.slip.unwrap(), e.offset_rad);
    let mut other = est.clone();
    let mut at = |f: f64, s: f64, o: f64| {
        let mut out = vec![0.0; m];
        other.model_harmonics(f, s, o, v, &mut out).unwrap();
        out
    };
    let direct = at(fz, slip, off);
    let scale = direct.iter().map(|x| x.abs()).fold(0.0, f64::max);
    for i in 0..m {
        approx::assert_abs_diff_eq!(m0[i], direct[i], epsilon = 1e-9 * scale);
    }
    let h = 1e-4;
    let cols = [
        (
            at(fz * f64::exp(h), slip, off),
            at(fz * f64::exp(-h), slip, off),
        ),
        (at(fz, slip + h, off), at(fz, slip - h, off)),
        (at(fz, slip, off + h), at(fz, slip, off - h)),
    ];
    for (c, (hi, lo)) in cols.iter().enumerate() {
        let norm = (0..m)
            .map(|i| ((hi[i] - lo[i]) / (2.0 * h)).powi(2))
            .sum::<f64>()
            .sqrt();
        let diff = (0..m)
            .map(|i| (ju[3 * i + c] - (hi[i] - lo[i]) / (2.0 * h)).powi(2))
            .sum::<f64>()
            .sqrt();
        assert!(diff < 0.02 * norm, "column {c}: {diff} of {norm}");
    }
}

/// The report's table over 200 revolutions (BENCHMARKS.md): `cargo test -p flexring --test
/// track_stream -- --ignored --nocapture`. Ignored in the suite for its minute.
#[test]
#[ignore]
fn the_table_over_200_revolutions() {
    let start = Params::preset(Preset::Int1);
    let mut a = start;
    a.k_w *= 1.15;
    a.ei *= 0.85;
    let mut b = start;
    b.p0 *= 0.8;
    let mut c = start;
    c.e_t *= 1.3;
    c.t_t *= 0.6;
    for (name, truth, keys) in [
        ("k_w ×1.15, ei ×0.85", a, vec!["k_w", "ei"]),
        ("p0 ×0.8", b, vec!["p0"]),
        ("e_t ×1.3, t_t ×0.6", c, vec!["e_t", "t_t"]),
    ] {
        let (revs, et, _) = case(name, &start, &truth, &keys, &LOADS, 200);
        for (k, key) in keys.iter().enumerate() {
            assert!(rel(&revs, revs.len(), k, truth.get(key).unwrap()).abs() < 0.05);
        }
        assert!(et < 0.02);
    }
}
