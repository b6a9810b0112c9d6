//! The lateral channel in the stream (#27 item 4): records made by the sensor model (the
//! in-plane strain of the gauge pair's mean, and its `strain_diff`; or the accelerometer's
//! radial and lateral axes), pushed sample by sample beside each other, estimated back
//! revolution by revolution on the in-plane estimate of the same revolution.

use flexring::inverse::estimate::EstimatorConfig;
use flexring::inverse::lateral::LateralChannel;
use flexring::inverse::stream::{Revolution, StreamConfig, StreamEstimator};
use flexring::lateral::LateralContact;
use flexring::sensor::lateral::lateral_readings;
use flexring::sensor::record::{Degradation, make_signal};
use flexring::sensor::{Sampling, SensorKind};
use flexring::{LoadCase, Model, ModelConfig, Preset};

#[global_allocator]
static ALLOC: flexring_testkit::Counting = flexring_testkit::Counting;

const KMH: f64 = 60.0;
const FS: f64 = 10_000.0;

/// Six revolutions of the in-plane channel and the lateral one, each with 0.5 % of its
/// peak as noise, and the truth: (in-plane, lateral, Fz, Fy).
fn record(
    preset: Preset,
    kind: SensorKind,
    channel: LateralChannel,
    fz: f64,
    alpha: f64,
) -> (Vec<f64>, Vec<f64>, f64) {
    let p = preset.params();
    let mut model = Model::new(&p, ModelConfig::converged(&p, KMH)).unwrap();
    let case = LoadCase {
        fz_n: fz,
        ..LoadCase::default()
    };
    let sampling = Sampling {
        sample_rate_hz: FS,
        revolutions: 6.0,
        mount_angle_rad: -std::f64::consts::PI,
        gravity: false,
        sensor_offset_m: p.inner_liner_offset(),
    };
    let none = Degradation {
        noise: None,
        seed: 0,
        quantize: None,
    };
    let mut made = make_signal(&mut model, kind, &sampling, &case, none).unwrap();
    let (mut brush, l) = LateralContact::of_solved(&model, &made.summary, alpha).unwrap();
    let y_lat = match channel {
        LateralChannel::StrainDiff { y_lat } => y_lat,
        LateralChannel::AccelY { .. } => 0.0,
    };
    let r = lateral_readings(
        &mut brush,
        &p,
        KMH,
        p.inner_liner_offset(),
        y_lat,
        &made.phi_rad,
    )
    .unwrap();
    let mut lat = match channel {
        LateralChannel::StrainDiff { .. } => r.strain_diff,
        LateralChannel::AccelY { .. } => r.a_y_mps2,
    };
    let peak = |x: &[f64]| x.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let (pi, pl) = (peak(&made.ch1), peak(&lat));
    flexring::sensor::add_noise(&mut made.ch1, 0.005 * pi, 11).unwrap();
    flexring::sensor::add_noise(&mut lat, 0.005 * pl, 12).unwrap();
    (made.ch1, lat, l.fy_n)
}

fn stream(preset: Preset, kind: SensorKind, channel: LateralChannel) -> StreamEstimator {
    let p = preset.params();
    let mut s = StreamConfig::new(FS);
    s.speed_kmh = Some(KMH);
    StreamEstimator::new(&p, EstimatorConfig::new(kind), s)
        .unwrap()
        .with_lateral(channel)
        .unwrap()
}

fn run(st: &mut StreamEstimator, x: &[f64], lat: &[f64], chunk: usize) -> Vec<Revolution> {
    let mut out = vec![];
    for (a, b) in x.chunks(chunk).zip(lat.chunks(chunk)) {
        st.push_with_lateral(a, b, None, None, &mut |r| out.push(r))
            .unwrap();
    }
    st.finish(&mut |r| out.push(r));
    out
}

/// Every revolution of every preset, both channels: α within 0.5 mrad and Fy within 2 %
/// (#27's self-consistency targets), the in-plane estimate's own errors included.
#[test]
fn the_stream_estimates_the_slip_angle_beside_the_load() {
    let mut worst = (0.0f64, 0.0f64);
    for preset in Preset::ALL {
        let p = preset.params();
        for (kind, channel) in [
            (
                SensorKind::Strain,
                LateralChannel::StrainDiff { y_lat: 0.04 },
            ),
            (
                SensorKind::Accelerometer,
                LateralChannel::AccelY {
                    y: p.inner_liner_offset(),
                },
            ),
        ] {
            for (fz, alpha) in [(3000.0, 0.02), (1500.0, -0.01)] {
                let (x, lat, fy) = record(preset, kind, channel, fz, alpha);
                let revs = run(&mut stream(preset, kind, channel), &x, &lat, 500);
                assert!(
                    revs.len() >= 4,
                    "{preset:?} {kind:?}: {} revolutions",
                    revs.len()
                );
                for r in &revs {
                    let e = r.estimate.as_ref().unwrap();
                    let l = r.lateral.as_ref().unwrap().as_ref().unwrap();
                    let a = l.slip_angle_rad.expect("the patch does not slide whole");
                    let (da, dfy) = (a - alpha, (l.fy_n - fy) / fy);
                    println!(
                        "{preset:?} {kind:?} Fz {fz} ({:.1}) alpha {alpha}: {:.6} (se {:.1e}) Fy {:.1} vs {fy:.1} ({:+.2} %)",
                        e.fz_n,
                        a,
                        l.slip_angle_se_rad.unwrap(),
                        l.fy_n,
                        100.0 * dfy
                    );
                    assert!(da.abs() < 5e-4, "{preset:?} {kind:?} {fz} {alpha}: {l:?}");
                    assert!(dfy.abs() < 0.02, "{preset:?} {kind:?} {fz} {alpha}: {l:?}");
                    worst = (worst.0.max(da.abs()), worst.1.max(dfy.abs()));
                }
            }
        }
    }
    println!(
        "worst: alpha {:.3} mrad, Fy {:.2} %",
        1e3 * worst.0,
        1e2 * worst.1
    );
}

/// The chunks the samples come in do not matter, and a stream without a lateral channel
/// refuses lateral samples; a missing lateral sample costs its revolution's lateral
/// estimate only.
#[test]
fn the_lateral_channel_is_chunk_free_and_fails_alone() {
    let channel = LateralChannel::StrainDiff { y_lat: 0.04 };
    let (x, mut lat, _) = record(Preset::Table2, SensorKind::Strain, channel, 3000.0, 0.01);
    let a = run(
        &mut stream(Preset::Table2, SensorKind::Strain, channel),
        &x,
        &lat,
        97,
    );
    let b = run(
        &mut stream(Preset::Table2, SensorKind::Strain, channel),
        &x,
        &lat,
        4096,
    );
    assert_eq!(a, b);
    let p = Preset::Table2.params();
    let mut s = StreamConfig::new(FS);
    s.speed_kmh = Some(KMH);
    let mut plain = StreamEstimator::new(&p, EstimatorConfig::new(SensorKind::Strain), s).unwrap();
    assert!(
        plain
            .push_with_lateral(&x[..10], &lat[..10], None, None, &mut |_| {})
            .is_err()
    );
    // A NaN in the third revolution's lateral samples.
    let third = (2.5 * FS * 2.0 * std::f64::consts::PI * p.radius / (KMH / 3.6)) as usize;
    lat[third] = f64::NAN;
    let c = run(
        &mut stream(Preset::Table2, SensorKind::Strain, channel),
        &x,
        &lat,
        500,
    );
    let failed: Vec<_> = c
        .iter()
        .filter(|r| r.lateral.as_ref().is_some_and(|l| l.is_err()))
        .collect();
    assert_eq!(failed.len(), 1, "{c:?}");
    assert!(c.iter().all(|r| r.estimate.is_ok()));
}

/// Pushing samples and estimating revolutions with a lateral channel allocates nothing
/// once the stream is made.
#[test]
fn a_lateral_stream_allocates_nothing() {
    let channel = LateralChannel::StrainDiff { y_lat: 0.04 };
    let (x, lat, _) = record(Preset::Int1, SensorKind::Strain, channel, 3000.0, 0.01);
    let mut st = stream(Preset::Int1, SensorKind::Strain, channel);
    let mut n = 0;
    // Warm up the first revolutions (the level, the brush's first patch), then count.
    let half = x.len() / 2;
    st.push_with_lateral(&x[..half], &lat[..half], None, None, &mut |_| {})
        .unwrap();
    let count = flexring_testkit::allocations(|| {
        st.push_with_lateral(&x[half..], &lat[half..], None, None, &mut |r| {
            if r.lateral.as_ref().is_some_and(|l| l.is_ok()) {
                n += 1;
            }
        })
        .unwrap();
    });
    assert!(n >= 2, "{n} lateral estimates");
    assert_eq!(count, 0);
}
