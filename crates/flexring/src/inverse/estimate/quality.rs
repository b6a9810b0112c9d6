//! The quality thresholds of an estimate: when the tire slides, when a revolution is a misfit,
//! the signal's own noise and clipping.

use crate::math::sqrt;
use crate::sensor::SensorKind;

/// The fraction of the zero-slip brush stiffness `C₀ = 2 k_x R φ_r²` \[N\] (the slope of
/// [`crate::brush::parabolic_brush_force`] at s = 0, φ_r the patch half-angle) below which
/// `|∂Fx/∂s|` means sliding. In the brush closed form `∂Fx/∂s = C₀ (1 − θ|s|)²`, so 0.01 is
/// the last tenth of the way to full sliding, where a slip error of 1 moves Fx by 1 % of C₀.
pub const SLIDING_SLOPE: f64 = 0.01;

/// The relative distance to the full-sliding force `μ_d Fz` within which `|Fx|` means
/// sliding: full sliding gives that force for every slip beyond the sliding limit, and with
/// μ_s > μ_d a slip of partial sliding gives it too, so the signal cannot tell them apart.
pub const SLIDING_FORCE: f64 = 0.03;

/// The nominal false-alarm rate of the misfit test on a revolution the model matches, with
/// white noise: 0.1 % (its normal quantile [`MISFIT_Z`]). Measured on matched signals (the
/// test `misfit_false_alarms_on_matched_data`), the rate is below 1 %.
pub const MISFIT_ALPHA: f64 = 1e-3;

/// The standard normal quantile of `1 − MISFIT_ALPHA`.
pub const MISFIT_Z: f64 = 3.090_232;

/// The estimator's own model error, RMS over a revolution, as a fraction of the signal's
/// range: the floor below which a residual is not noise's but not a misfit either. The
/// strain gauge and the laser are read exactly to first order; the accelerometer's radial
/// reading drops second-order terms. Measured on matched INT1/INT2 signals at 0.1 % noise
/// (1500 N, 60 km/h; the residual's excess over the noise: strain below 1e-4, laser
/// 4.3e-4, accelerometer 1.35e-3), with a margin of about 1.5.
pub fn model_error_floor(kind: SensorKind) -> f64 {
    match kind {
        SensorKind::Strain => 2e-4,
        SensorKind::Laser => 7e-4,
        SensorKind::Accelerometer => 2e-3,
    }
}

/// The misfit test's threshold on the cost (the mean squared misfit of the compared band).
///
/// On a revolution the model matches, with white noise of standard deviation σ, each of the
/// `len` weighted residuals has variance `σ²/N` (N samples), so `cost·N/σ²` follows χ² with
/// `ν = len − 3` degrees of freedom (three unknowns fitted), and `F = cost·N/(ν σ̂²)` with
/// the estimated σ̂ is near an F distribution. Its log is near normal with variance
/// `2/ν + 2/ν_σ`, `ν_σ ≈ N/4` the degrees of freedom of σ̂ (the median absolute second
/// difference; measured), so the threshold is `F* = exp(z √(2/ν + 8/N))` with
/// `z` = [`MISFIT_Z`], and a revolution is a misfit when
/// `cost > F* (ν σ̂²/N + (ε range)²)`, ε the sensor's [`model_error_floor`].
pub fn misfit_cost(kind: SensorKind, nu: usize, n: usize, var: f64, range: f64) -> f64 {
    let nu = nu.max(1) as f64;
    let f = libm::exp(MISFIT_Z * sqrt(2.0 / nu + 8.0 / n.max(1) as f64));
    let floor = model_error_floor(kind) * range;
    f * (nu * var + floor * floor)
}

/// The highest and the lowest sample.
pub(super) fn extremes(signal: &[f64]) -> (f64, f64) {
    signal
        .iter()
        .fold((f64::NEG_INFINITY, f64::INFINITY), |(a, b), v| {
            (a.max(*v), b.min(*v))
        })
}

/// Whether a revolution is clipped: a run of at least 3 samples stuck at its highest or its
/// lowest value (a saturated sensor) ([`super::flags::CLIPPED`]).
pub fn clipped(signal: &[f64]) -> bool {
    let (max, min) = extremes(signal);
    let stuck = |level: f64| {
        let mut run = 0;
        let mut best = 0;
        for v in signal {
            run = if *v == level { run + 1 } else { 0 };
            best = best.max(run);
        }
        best >= 3
    };
    stuck(max) || stuck(min)
}
