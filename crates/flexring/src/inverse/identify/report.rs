//! What a fit reports: per record and overall, with its JSON form.

use super::FitProblem;
use super::lm::StopReason;
use crate::Params;
use crate::math::sqrt;
use alloc::string::String;
use alloc::vec;
use alloc::vec::Vec;

/// Per-record outcome. With the `serde` feature it serialises without `fitted` (the signal
/// is for plots).
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct RecordFit {
    /// The record's name.
    pub name: String,
    /// Samples.
    pub samples: usize,
    /// RMS of (model − measured), in the signal's unit.
    pub rmse: f64,
    /// The angular offset used \[rad\] (fitted or from the record).
    pub offset_rad: f64,
    /// The patch half-angle of the final solve \[rad\].
    pub patch_half_angle_rad: f64,
    /// The slip of the final solve (given, or solved from Fx).
    pub slip: f64,
    /// The model's signal at the record's samples, at the optimum.
    #[cfg_attr(feature = "serde", serde(skip))]
    pub fitted: Vec<f64>,
}

/// The result of a fit. With the `serde` feature it serialises as the JSON report of
/// `flexring fit --format json` and the dict of Python's `fit`: `params` (every key),
/// `fitted` (the keys), `values` and `std_errors` (maps by key), `correlation`, `rmse`,
/// `rmse_normalised`, `records`, `iterations`, `evaluations`, `stop_reason`, `converged` and
/// `warnings`.
#[derive(Debug, Clone, PartialEq)]
pub struct FitReport {
    /// The full parameter set with the fitted values.
    pub params: Params,
    /// The fitted keys, in the order of the vectors below.
    pub keys: Vec<&'static str>,
    /// Their fitted values (SI).
    pub values: Vec<f64>,
    /// Their standard errors (SI).
    pub std_errors: Vec<f64>,
    /// Correlation matrix of the fitted keys.
    pub correlation: Vec<Vec<f64>>,
    /// Overall RMS residual, normalised by each record's signal RMS \[-\].
    pub rmse_normalised: f64,
    /// Overall RMS residual in the signal unit (meaningful when all records measure the
    /// same signal).
    pub rmse: f64,
    /// Per record.
    pub records: Vec<RecordFit>,
    /// Levenberg–Marquardt iterations (all starts).
    pub iterations: usize,
    /// Residual evaluations (all starts, Jacobians included).
    pub evaluations: usize,
    /// Why the best start stopped.
    pub stop_reason: StopReason,
    /// Whether the fit can be trusted as a minimum: the solver met a convergence test, no
    /// fitted key ended on its bound, and every standard error is finite.
    pub converged: bool,
    /// Why not, and identifiability: the iteration limit, a key on its bound, a key with no
    /// information, correlations above 0.98.
    pub warnings: Vec<String>,
}

#[cfg(feature = "serde")]
impl serde::Serialize for FitReport {
    fn serialize<S: serde::Serializer>(&self, s: S) -> core::result::Result<S::Ok, S::Error> {
        use serde::ser::SerializeMap;
        /// `key: value` pairs as a map.
        struct ByKey<'a>(&'a [&'static str], &'a [f64]);
        impl serde::Serialize for ByKey<'_> {
            fn serialize<S: serde::Serializer>(
                &self,
                s: S,
            ) -> core::result::Result<S::Ok, S::Error> {
                s.collect_map(self.0.iter().zip(self.1))
            }
        }
        let mut m = s.serialize_map(Some(12))?;
        m.serialize_entry("params", &self.params)?;
        m.serialize_entry("fitted", &self.keys)?;
        m.serialize_entry("values", &ByKey(&self.keys, &self.values))?;
        m.serialize_entry("std_errors", &ByKey(&self.keys, &self.std_errors))?;
        m.serialize_entry("correlation", &self.correlation)?;
        m.serialize_entry("rmse", &self.rmse)?;
        m.serialize_entry("rmse_normalised", &self.rmse_normalised)?;
        m.serialize_entry("records", &self.records)?;
        m.serialize_entry("iterations", &self.iterations)?;
        m.serialize_entry("evaluations", &self.evaluations)?;
        m.serialize_entry("stop_reason", self.stop_reason.name())?;
        m.serialize_entry("converged", &self.converged)?;
        m.serialize_entry("warnings", &self.warnings)?;
        m.end()
    }
}

impl FitProblem<'_> {
    /// The per-record outcome from the residuals `r` of the last evaluation (at the
    /// optimum), and the overall RMS residual in the signals' unit.
    pub(super) fn record_fits(&self, theta: &[f64], r: &[f64]) -> (Vec<RecordFit>, f64) {
        let mut out = vec![];
        let mut at = 0;
        let mut ssr_unit = 0.0;
        for (i, rec) in self.records.iter().enumerate() {
            let k = rec.y.len();
            let s = self.scales[i];
            let ssr: f64 = r[at..at + k].iter().map(|v| v * v * s * s).sum();
            ssr_unit += ssr;
            out.push(RecordFit {
                name: rec.name.clone(),
                samples: k,
                rmse: sqrt(ssr / k as f64),
                offset_rad: match self.u.offsets[i] {
                    Some(j) => theta[j],
                    None => self.offsets0[i],
                },
                patch_half_angle_rad: self.last_patch[i],
                slip: self.last_slip[i],
                fitted: self.out[i].clone(),
            });
            at += k;
        }
        for (l, rec) in self.lab.iter().enumerate() {
            let k = rec.y.len();
            let s = rec.sigma();
            let ssr: f64 = r[at..at + k].iter().map(|v| v * v * s * s).sum();
            out.push(RecordFit {
                name: rec.name.clone(),
                samples: k,
                rmse: sqrt(ssr / k as f64),
                offset_rad: 0.0,
                patch_half_angle_rad: f64::NAN,
                slip: f64::NAN,
                fitted: self.lab_out[l].clone(),
            });
            at += k;
        }
        out.extend(self.lateral.record_fits(self.records, &r[at..]));
        // The overall RMS in the signals' unit: of the sensor records (a lab record's unit
        // is its own).
        let samples: usize = self.records.iter().map(|r| r.y.len()).sum();
        (out, sqrt(ssr_unit / samples.max(1) as f64))
    }
}
