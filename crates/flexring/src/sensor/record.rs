//! Making records, the one place of it: [`make_signal`] (what `flexring signal` and Python's
//! `signal` call), one revolution as they make it ([`revolution`]), and a strain stream at a
//! varying speed (each revolution solved at the speed of its passage). The tests, the
//! examples and the benches make their records here too (std only). The C ABI plans a
//! [`crate::sensor::SensorPlan`] itself, to sample into the caller's buffers without
//! allocating.

use crate::sensor::{Sampling, SensorKind, SensorPlan, degrade};
use crate::{LoadCase, Model, ModelConfig, Result, Summary};

/// The noise and quantisation of a made record (`flexring signal`'s `--noise`, `--seed`,
/// `--quantize`; see [`crate::sensor::degrade`]).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Degradation {
    /// Gaussian noise, its standard deviation in the signal's unit; None: none.
    pub noise: Option<f64>,
    /// The noise's seed.
    pub seed: u64,
    /// The quantisation step, in the signal's unit; None: none.
    pub quantize: Option<f64>,
}

/// A made record: the sensor's plan, its channels (the second only for the accelerometer,
/// else empty), each sample's time \[s\] and fixed-frame angle \[rad\], and the solved case.
#[derive(Debug)]
pub struct Signal {
    /// The plan the samples came from (sampling, revolutions, the first revolution's range).
    pub plan: SensorPlan,
    /// The solved case.
    pub summary: Summary,
    /// The first channel (strain, dz_m or a_r_mps2).
    pub ch1: Vec<f64>,
    /// The second (a_t_mps2 of the accelerometer), else empty.
    pub ch2: Vec<f64>,
    /// The time of each sample \[s\].
    pub t_s: Vec<f64>,
    /// The sensor's fixed-frame angle at each sample \[rad\].
    pub phi_rad: Vec<f64>,
}

/// Solves `case` on `model` and samples the sensor `kind` at `sampling` (the model's speed
/// and modes), with `degradation`. Allocates the record.
pub fn make_signal(
    model: &mut Model,
    kind: SensorKind,
    sampling: &Sampling,
    case: &LoadCase,
    degradation: Degradation,
) -> Result<Signal> {
    kind.check_gravity(sampling.gravity)?;
    let params = *model.params();
    let config = *model.config();
    let mut plan = SensorPlan::new(&params, config.speed_kmh, config.modes, kind, sampling)?;
    let n = plan.len();
    let mut ch1 = vec![0.0; n];
    let mut ch2 = if kind == SensorKind::Accelerometer {
        vec![0.0; n]
    } else {
        vec![]
    };
    let summary = plan.signal(model, case, &mut ch1, &mut ch2)?;
    degrade(
        &mut ch1,
        &mut ch2,
        degradation.noise,
        degradation.seed,
        degradation.quantize,
    )?;
    let t_s = (0..n).map(|j| plan.time(j)).collect();
    let phi_rad = (0..n).map(|j| plan.angle(j)).collect();
    Ok(Signal {
        plan,
        summary,
        ch1,
        ch2,
        t_s,
        phi_rad,
    })
}

/// A made record's lateral part (issue #27): the lateral channel of its sensor, if it has
/// one (`strain_diff` for a gauge pair off the centreline, `a_y_mps2` for an accelerometer;
/// none for a laser or a gauge on the centreline), and the lateral brush's loads.
#[derive(Debug)]
pub struct LateralSignal {
    /// The lateral channel's record column and samples (degraded as the record).
    pub channel: Option<(&'static str, Vec<f64>)>,
    /// The lateral brush's solve: Fy, Mz, trail, cornering stiffness.
    pub loads: crate::lateral::LateralSummary,
}

/// [`make_signal`] under a slip angle `slip_angle_rad` \[rad\] (ISO 8855): the record made
/// clean, the lateral brush solved on its case ([`crate::lateral::LateralContact::of_solved`]),
/// a strain gauge pair at ±`sensor_offset_lat_m` \[m\] across the width whose mean is the
/// in-plane strain channel (the out-of-plane bending, L8, is odd in the offset) and whose
/// difference is the lateral channel, or an accelerometer's lateral axis, sampled at the same angles
/// (L9 or L10, [`crate::sensor::lateral::lateral_readings`]), then all degraded: the in-plane
/// channels with `degradation`'s seed, the lateral one with the seed + 1. What `flexring signal
/// --slip-angle-rad` and Python's `signal(slip_angle_rad=...)` call. Without a slip angle
/// (None) it is [`make_signal`], and a lateral offset other than 0 is refused (it matters
/// under a slip angle only). Allocates the record.
pub fn make_lateral_signal(
    model: &mut Model,
    kind: SensorKind,
    sampling: &Sampling,
    case: &LoadCase,
    degradation: Degradation,
    slip_angle_rad: Option<f64>,
    sensor_offset_lat_m: f64,
) -> Result<(Signal, Option<LateralSignal>)> {
    let Some(slip_angle_rad) = slip_angle_rad else {
        if sensor_offset_lat_m != 0.0 {
            return Err(crate::Error::InvalidInput {
                name: "sensor_offset_lat_m",
                value: sensor_offset_lat_m,
                reason: "a lateral offset matters under a slip angle only: give slip_angle_rad",
            });
        }
        return Ok((make_signal(model, kind, sampling, case, degradation)?, None));
    };
    let mut made = make_signal(
        model,
        kind,
        sampling,
        case,
        Degradation {
            noise: None,
            quantize: None,
            ..degradation
        },
    )?;
    // The channel beside the sensor, by the estimator's rule: a gauge pair at a positive
    // offset, an accelerometer without one; a centreline gauge or a laser has none.
    let params = *model.params();
    if !(sensor_offset_lat_m == 0.0 && kind != SensorKind::Accelerometer) {
        crate::sensor::lateral::LateralChannel::beside(
            kind,
            &params,
            (sensor_offset_lat_m != 0.0).then_some(sensor_offset_lat_m),
        )?;
    }
    let (mut brush, loads) =
        crate::lateral::LateralContact::of_solved(model, &made.summary, slip_angle_rad)?;
    let r = crate::sensor::lateral::lateral_readings(
        &mut brush,
        &params,
        model.config().speed_kmh,
        sampling.sensor_offset_m,
        sensor_offset_lat_m,
        &made.phi_rad,
    )?;
    // The strain channel stays the in-plane strain: the pair's mean (L8 is odd in y_lat).
    let mut channel = match kind {
        SensorKind::Strain => {
            (sensor_offset_lat_m != 0.0).then_some(("strain_diff", r.strain_diff))
        }
        SensorKind::Accelerometer => Some(("a_y_mps2", r.a_y_mps2)),
        SensorKind::Laser => None,
    };
    let Degradation {
        noise,
        seed,
        quantize,
    } = degradation;
    degrade(&mut made.ch1, &mut made.ch2, noise, seed, quantize)?;
    if let Some((_, ch)) = channel.as_mut() {
        degrade(ch, &mut [], noise, seed.wrapping_add(1), quantize)?;
    }
    Ok((made, Some(LateralSignal { channel, loads })))
}

/// The wheel angle of [`strain_record`] at each sample \[rad\]: the speed `kmh(t)` \[km/h\]
/// integrated (trapezoidal rule, 16 steps per sample) for a radius `r` \[m\], from 0.3
/// revolutions before a passage (the passages are at multiples of 2π).
pub fn wheel_angle(r: f64, kmh: &impl Fn(f64) -> f64, seconds: f64, fs: f64) -> Vec<f64> {
    use std::f64::consts::PI;
    let n = (seconds * fs) as usize;
    let mut theta = vec![0.0; n];
    let mut th = -0.3 * 2.0 * PI;
    let sub = 16;
    let h = 1.0 / fs / sub as f64;
    for (j, t) in theta.iter_mut().enumerate() {
        *t = th;
        for s in 0..sub {
            let t0 = j as f64 / fs + s as f64 * h;
            let w0 = crate::kmh_to_mps(kmh(t0)) / r;
            let w1 = crate::kmh_to_mps(kmh(t0 + h)) / r;
            th += 0.5 * (w0 + w1) * h;
        }
    }
    theta
}

/// A strain record of `seconds` at `fs` \[Hz\] with the wheel's speed `kmh(t)` \[km/h\]: the
/// wheel angle integrated from the speed (trapezoidal rule, 16 steps per sample, starting
/// 0.3 revolutions before a passage), every revolution's samples (half a revolution either
/// side of its patch passage) the model's strain at the sensor's angle (120 modes, the
/// modal series evaluated at each sample's own angle, not resampled), solved at the speed of
/// that passage, on the paper's model (the parabola, as the stream bench has always been
/// measured); Gaussian noise of `noise` times the record's range (seed 7). The test and
/// bench signal at varying speed.
pub fn strain_record(
    p: &crate::Params,
    fz: f64,
    kmh: impl Fn(f64) -> f64,
    seconds: f64,
    fs: f64,
    noise: f64,
) -> Result<Vec<f64>> {
    use crate::sensor::{Placement, SensorKind, add_noise};
    use std::f64::consts::PI;
    let n = (seconds * fs) as usize;
    let r = p.radius;
    let theta = wheel_angle(r, &kmh, seconds, fs);
    let kind = SensorKind::Strain;
    let mut y = vec![0.0; n];
    let mut j = 0;
    while j < n {
        let k = (theta[j] / (2.0 * PI)).round();
        let end = (j..n)
            .find(|&i| (theta[i] / (2.0 * PI)).round() != k)
            .unwrap_or(n);
        // The speed at this revolution's passage (θ = 2πk), at its nearest sample.
        let jp = (j..end)
            .min_by(|&a, &b| {
                (theta[a] - 2.0 * PI * k)
                    .abs()
                    .total_cmp(&(theta[b] - 2.0 * PI * k).abs())
            })
            .unwrap_or(j);
        let v = kmh(jp as f64 / fs);
        let mut m = Model::new(
            p,
            ModelConfig {
                speed_kmh: v,
                modes: 120,
                load_steps: 100,
            },
        )?;
        m.solve(&LoadCase {
            fz_n: fz,
            load: crate::LoadModel::Distributed,
            ..LoadCase::default()
        })?;
        let phi: Vec<f64> = theta[j..end].iter().map(|t| t - 2.0 * PI * k).collect();
        let at = Placement {
            radius_m: r,
            sensor_offset_m: p.inner_liner_offset(),
            omega_rad_per_s: crate::kmh_to_mps(v) / r,
        };
        m.response().evaluate_series(
            &phi,
            |n| kind.field_weights(0, n, &at),
            kind.field_constant(0, &at),
            &mut y[j..end],
        )?;
        j = end;
    }
    let (lo, hi) = y
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(*v), b.max(*v))
        });
    add_noise(&mut y, noise * (hi - lo), 7)?;
    Ok(y)
}

/// One noiseless revolution of `kind` as `flexring signal` makes it (120 modes, 100 load
/// steps, 10 kHz, mounted at −π so the patch passes mid-revolution) for the tire `p` at `fz`
/// \[N\], `slip` and `kmh` \[km/h\], with the true summary. The accuracy example, the
/// mismatch example and the estimator's tests share it.
pub fn revolution(
    p: &crate::Params,
    kind: crate::sensor::SensorKind,
    fz: f64,
    slip: f64,
    kmh: f64,
    load: crate::LoadModel,
) -> Result<(Vec<f64>, crate::Summary)> {
    let mut m = Model::new(
        p,
        ModelConfig {
            speed_kmh: kmh,
            modes: 120,
            load_steps: 100,
        },
    )?;
    let case = LoadCase {
        fz_n: fz,
        slip,
        load,
        ..LoadCase::default()
    };
    let sampling = Sampling::new(p, 10_000.0);
    let mut s = make_signal(&mut m, kind, &sampling, &case, Degradation::default())?;
    s.ch1
        .truncate(s.plan.samples_per_revolution().round() as usize);
    Ok((s.ch1, s.summary))
}

/// A varying-load record: its samples, and each revolution's load \[N\] and first sample.
pub type VaryingLoadRecord = (Vec<f64>, Vec<(f64, usize)>);

/// A strain record of a tire whose load changes: `revs` revolutions of `tire(r)` (a tire
/// that may change too, a leak say), revolution r at the load `loads[(r / per) % len]`
/// \[N\] and the speed `kmh(r)` \[km/h\], each one noiseless [`revolution`] on the unilateral
/// contact (from the mount angle −π, so that they join), then Gaussian noise of `noise` times
/// the record's range (seed `seed`). Returns the samples (10 kHz) and each revolution's load
/// and first sample. The record of the self-calibration tests and bench.
pub fn varying_load_record(
    tire: impl Fn(usize) -> crate::Params,
    loads: &[f64],
    per: usize,
    revs: usize,
    kmh: impl Fn(usize) -> f64,
    noise: f64,
    seed: u64,
) -> Result<VaryingLoadRecord> {
    if loads.is_empty() {
        return Err(crate::Error::InvalidChoice {
            name: "loads",
            reason: "a varying-load record needs one load at least",
        });
    }
    let mut y = Vec::new();
    let mut at = Vec::with_capacity(revs);
    for r in 0..revs {
        let fz = loads[(r / per.max(1)) % loads.len()];
        let (rev, _) = revolution(
            &tire(r),
            SensorKind::Strain,
            fz,
            0.0,
            kmh(r),
            crate::LoadModel::Unilateral,
        )?;
        at.push((fz, y.len()));
        y.extend_from_slice(&rev);
    }
    let (lo, hi) = y
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(*v), b.max(*v))
        });
    crate::sensor::add_noise(&mut y, noise * (hi - lo), seed)?;
    Ok((y, at))
}
