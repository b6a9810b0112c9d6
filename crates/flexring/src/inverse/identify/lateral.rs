//! The lateral channel of a record in a fit (issue #27): its residuals, which identify the
//! out-of-plane keys `ei_lat`, `gj`, `k_y`, `k_theta` and `k_y_tread`.
//!
//! A record made under a slip angle α ([`LateralRecord`]) carries, beside its in-plane
//! signal, a lateral channel at the same samples: a gauge pair's `strain_diff` (eq. L9) or the
//! accelerometer's `a_y_mps2` (eq. L10). Each evaluation solves the record's in-plane case
//! (the in-plane residuals'), plans the lateral brush on its contact pressure for the
//! evaluated tire ([`crate::lateral::LateralContact::of_solved`], which builds the carcass
//! kernel: some milliseconds), solves it at α and reads the channel at the record's angles
//! ([`crate::sensor::lateral::lateral_readings`]). The residual of sample i is
//! `(model_i − measured_i)/s`, `s` the channel's RMS, as the in-plane residuals are scaled;
//! they follow the lab records' residuals. A key at 0 (derived,
//! [`crate::Params::lateral_defaults`]) starts from its derived value.

use super::{FIT_MISFIT_NOISE, FIT_MISFIT_SHARE, Record, RecordFit, invalid};
use crate::lateral::{LateralContact, LateralParams};
use crate::math::sqrt;
use crate::sensor::lateral::LateralChannel;
use crate::{Error, Model, Params, Result, Summary};
use alloc::string::String;
use alloc::vec;
use alloc::vec::Vec;

/// The out-of-plane keys a fit can identify from lateral channels.
pub const LATERAL_FITTABLE: [&str; 5] = ["ei_lat", "gj", "k_y", "k_theta", "k_y_tread"];

/// A record's lateral channel: the slip angle it was made at and the channel's samples at
/// the record's abscissae. The channel is the record's sensor's: a strain record's is a
/// gauge pair's `strain_diff` at ±`sensor_offset_lat_m`, an accelerometer record's is its
/// `a_y_mps2` (at the record's `sensor_offset_m`).
#[derive(Debug, Clone, PartialEq)]
pub struct LateralRecord {
    /// The slip angle α \[rad\] (ISO 8855) of the test.
    pub slip_angle_rad: f64,
    /// The gauge pair's lateral offset \[m\] (a strain record's; > 0).
    pub sensor_offset_lat_m: Option<f64>,
    /// Its samples, in SI (strain, m/s²), one per abscissa of the record.
    pub y: Vec<f64>,
}

impl LateralRecord {
    /// The channel of `rec`'s lateral samples on the tire `p`.
    pub fn channel(&self, rec: &Record, p: &Params) -> Result<LateralChannel> {
        match rec.sensor {
            crate::sensor::SensorKind::Strain => {
                let y_lat = self.sensor_offset_lat_m.ok_or(Error::InvalidChoice {
                    name: "sensor_offset_lat_m",
                    reason: "a strain record's lateral channel is a gauge pair's strain_diff: \
                             give the gauges' offset",
                })?;
                let y_lat = p.check_sensor_offset_lat(y_lat)?;
                if y_lat <= 0.0 {
                    return Err(invalid(
                        "sensor_offset_lat_m",
                        y_lat,
                        "a gauge pair's offset must be positive (its gauges at ±y_lat)",
                    ));
                }
                Ok(LateralChannel::StrainDiff { y_lat })
            }
            crate::sensor::SensorKind::Accelerometer => Ok(LateralChannel::AccelY {
                y: p.check_sensor_offset(rec.sensor_offset_m.unwrap_or(p.inner_liner_offset()))?,
            }),
            crate::sensor::SensorKind::Laser => Err(Error::InvalidChoice {
                name: "sensor",
                reason: "a rim laser has no lateral channel",
            }),
        }
    }
}

/// The lateral channels of a fit's records: which records have one, their scales and the
/// model's channel at the last evaluation.
#[derive(Debug, Clone)]
pub(super) struct LateralFits {
    /// The records with a lateral channel.
    pub(super) index: Vec<usize>,
    pub(super) scales: Vec<f64>,
    pub(super) out: Vec<Vec<f64>>,
}

impl LateralFits {
    /// Checks each record's lateral channel against `base` (the rules of the slip angle
    /// and the gauge offset; its length; finite, not zero) and sizes the buffers.
    pub(super) fn new(records: &[Record], base: &Params) -> Result<LateralFits> {
        let mut f = LateralFits {
            index: vec![],
            scales: vec![],
            out: vec![],
        };
        for (i, r) in records.iter().enumerate() {
            let Some(l) = &r.lateral else { continue };
            crate::rules::SLIP_ANGLE_RAD.check(l.slip_angle_rad)?;
            if l.y.len() != r.x.len() {
                return Err(Error::BufferLength {
                    name: "lateral samples",
                    expected: r.x.len(),
                    got: l.y.len(),
                });
            }
            if let Some(bad) = l.y.iter().find(|v| !v.is_finite()) {
                return Err(invalid(
                    "lateral",
                    *bad,
                    "a record's lateral channel holds a non-finite value",
                ));
            }
            match l.channel(r, base)? {
                LateralChannel::StrainDiff { .. } => {}
                LateralChannel::AccelY { .. } => {
                    if r.speed_kmh <= 0.0 {
                        return Err(invalid(
                            "speed_kmh",
                            r.speed_kmh,
                            "a lateral acceleration needs a rolling speed",
                        ));
                    }
                }
            }
            let rms = sqrt(l.y.iter().map(|v| v * v).sum::<f64>() / l.y.len() as f64);
            if rms <= 0.0 {
                return Err(Error::InvalidChoice {
                    name: "lateral",
                    reason: "a record's lateral channel is zero everywhere",
                });
            }
            f.index.push(i);
            f.scales.push(rms);
            f.out.push(vec![0.0; l.y.len()]);
        }
        Ok(f)
    }

    /// The lateral samples of all records.
    pub(super) fn total(&self, records: &[Record]) -> usize {
        self.index
            .iter()
            .filter_map(|i| records[*i].lateral.as_ref())
            .map(|l| l.y.len())
            .sum()
    }

    /// Fills the residuals of record `r`'s lateral channel (the `k`-th) into `res`, its
    /// in-plane case solved in `model` (`summary`, on the evaluated tire), its samples at
    /// the model angles `phi` \[rad\].
    pub(super) fn fill(
        &mut self,
        k: usize,
        rec: &Record,
        model: &Model,
        summary: &Summary,
        phi: &[f64],
        res: &mut [f64],
    ) -> Result<()> {
        let Some(l) = &rec.lateral else {
            return Ok(());
        };
        let p = model.params();
        let (mut brush, _) = LateralContact::of_solved(model, summary, l.slip_angle_rad)?;
        let channel = l.channel(rec, p)?;
        let (y, y_lat) = match channel {
            LateralChannel::StrainDiff { y_lat } => (p.inner_liner_offset(), y_lat),
            LateralChannel::AccelY { y } => (y, 0.0),
        };
        let readings = crate::sensor::lateral::lateral_readings(
            &mut brush,
            p,
            model.config().speed_kmh,
            y,
            y_lat,
            phi,
        )?;
        let m = match channel {
            LateralChannel::StrainDiff { .. } => readings.strain_diff,
            LateralChannel::AccelY { .. } => readings.a_y_mps2,
        };
        let s = self.scales[k];
        for (i, (o, (v, meas))) in self.out[k].iter_mut().zip(m.iter().zip(&l.y)).enumerate() {
            *o = *v;
            res[i] = (v - meas) / s;
        }
        Ok(())
    }
}

impl LateralFits {
    /// The per-channel outcome from the lateral residuals `r` (of the last evaluation), named
    /// `<record> (<channel>)`; the angle, patch and slip are the record's own entry's.
    pub(super) fn record_fits(&self, records: &[Record], r: &[f64]) -> Vec<RecordFit> {
        let mut out = vec![];
        let mut at = 0;
        for (k, i) in self.index.iter().enumerate() {
            let rec = &records[*i];
            let Some(l) = &rec.lateral else { continue };
            let n = l.y.len();
            let s = self.scales[k];
            let ssr: f64 = r[at..at + n].iter().map(|v| v * v * s * s).sum();
            out.push(RecordFit {
                name: alloc::format!("{} ({})", rec.name, channel_name(rec.sensor)),
                samples: n,
                rmse: sqrt(ssr / n as f64),
                offset_rad: f64::NAN,
                patch_half_angle_rad: f64::NAN,
                slip: f64::NAN,
                fitted: self.out[k].clone(),
            });
            at += n;
        }
        out
    }

    /// Whether a lateral channel is not fitted (its residual above
    /// [`FIT_MISFIT_NOISE`] times its sample noise and [`FIT_MISFIT_SHARE`] of its RMS, as
    /// the in-plane records are judged), with a warning for each into `warnings`.
    pub(super) fn misfits(
        &self,
        records: &[Record],
        fits: &[RecordFit],
        warnings: &mut Vec<String>,
    ) -> bool {
        let mut any = false;
        let mut work = vec![0.0; self.out.iter().map(Vec::len).max().unwrap_or(0)];
        for ((k, i), f) in self.index.iter().enumerate().zip(fits) {
            let Some(l) = &records[*i].lateral else {
                continue;
            };
            let noise = crate::sensor::sample_noise(&l.y, &mut work);
            if f.rmse > FIT_MISFIT_NOISE * noise && f.rmse > FIT_MISFIT_SHARE * self.scales[k] {
                any = true;
                warnings.push(alloc::format!(
                    "`{}` is not fitted: its residual {:.3e} is {:.0} % of its signal (RMS): \
                     check its slip_angle_rad and sensor_offset_lat_m",
                    f.name,
                    f.rmse,
                    100.0 * f.rmse / self.scales[k]
                ));
            }
        }
        any
    }
}

/// The record column of a sensor's lateral channel.
fn channel_name(kind: crate::sensor::SensorKind) -> &'static str {
    crate::sensor::lateral::LATERAL_COLUMNS
        .iter()
        .find(|(_, k)| *k == kind)
        .map_or("lateral", |(n, _)| n)
}

/// The start of a lateral key: its value, or (at 0, derived) its derived value.
pub(super) fn start_value(base: &Params, key: &str) -> Result<f64> {
    let v = base.get(key)?;
    if v > 0.0 {
        return Ok(v);
    }
    LateralParams::of(base).get(key)
}
