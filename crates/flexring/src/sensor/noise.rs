//! Reproducible noise and quantisation: what a real sensor chain adds to a signal.

use crate::math::{cos, sqrt};
use crate::{Error, Result};
use core::f64::consts::PI;

/// A deterministic pseudo-random generator (SplitMix64, Steele, Lea & Flood 2014), so that
/// noisy signals are reproducible from a seed on every platform.
#[derive(Debug, Clone)]
pub struct SplitMix64(u64);

impl SplitMix64 {
    /// A generator from a seed.
    pub fn new(seed: u64) -> SplitMix64 {
        SplitMix64(seed)
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// A uniform number in (0, 1).
    pub fn uniform(&mut self) -> f64 {
        ((self.next_u64() >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    }

    /// A standard normal number (Box–Muller).
    pub fn normal(&mut self) -> f64 {
        let (u1, u2) = (self.uniform(), self.uniform());
        sqrt(-2.0 * libm::log(u1)) * cos(2.0 * PI * u2)
    }
}

/// Adds zero-mean Gaussian noise of standard deviation `std` (in the signal's unit) drawn from
/// `seed`. The same seed gives the same noise.
pub fn add_noise(signal: &mut [f64], std: f64, seed: u64) -> Result<()> {
    if !std.is_finite() || std < 0.0 {
        return Err(Error::InvalidInput {
            name: "noise",
            value: std,
            reason: "noise standard deviation must be finite and not negative",
        });
    }
    let mut rng = SplitMix64::new(seed);
    for x in signal {
        *x += std * rng.normal();
    }
    Ok(())
}

/// Rounds every value to the nearest multiple of `step` (an ADC's resolution, in the signal's
/// unit).
pub fn quantize(signal: &mut [f64], step: f64) -> Result<()> {
    if !step.is_finite() || step <= 0.0 {
        return Err(Error::InvalidInput {
            name: "quantize",
            value: step,
            reason: "quantisation step must be finite and positive",
        });
    }
    for x in signal.iter_mut() {
        *x = libm::round(*x / step) * step;
    }
    crate::error::check_finite(
        "signal",
        signal,
        "the quantisation step is so small that signal / step overflows",
    )
}

/// Degrades a recorded signal as a real sensor chain would: Gaussian noise of standard
/// deviation `noise` (the signal's unit) from `seed`, then quantisation to `quantize`. The
/// second channel (the accelerometer's tangential axis; may be empty) gets its own,
/// independent noise.
pub fn degrade(
    ch1: &mut [f64],
    ch2: &mut [f64],
    noise: Option<f64>,
    seed: u64,
    quantize_step: Option<f64>,
) -> Result<()> {
    if let Some(std) = noise {
        add_noise(ch1, std, seed)?;
        add_noise(ch2, std, seed.wrapping_add(0x5EED))?;
    }
    if let Some(step) = quantize_step {
        quantize(ch1, step)?;
        quantize(ch2, step)?;
    }
    Ok(())
}

/// The sample noise σ of a signal \[its unit\], from the median absolute second difference
/// `|y_{j+2} − 2y_{j+1} + y_j|`, robust to the signal itself: for white noise the second
/// difference has standard deviation `√6 σ`, and the median of its absolute value is
/// `0.6745` of that (hence `1.4826/√6`). `work` holds at least `signal.len()` values; a
/// signal of fewer than 3 samples has noise 0. Allocation-free.
pub fn sample_noise(signal: &[f64], work: &mut [f64]) -> f64 {
    let n = signal.len().min(work.len() + 2);
    if n < 3 {
        return 0.0;
    }
    let work = &mut work[..n - 2];
    for j in 0..n - 2 {
        work[j] = (signal[j + 2] - 2.0 * signal[j + 1] + signal[j]).abs();
    }
    let mid = work.len() / 2;
    1.4826 * *work.select_nth_unstable_by(mid, f64::total_cmp).1 / sqrt(6.0)
}
