//! A record's sample clock: where each row of a record goes in the stream of samples.
//!
//! The stream estimator ([`crate::inverse::stream`]) takes samples at a constant rate `fs`;
//! a record gives each row a time `t` \[s\]. The clock `t_k = t0 + k/fs` (sample k) places
//! each row: in the next slot, after a gap (the missing slots become missing samples, so
//! the revolution that holds them is flagged `dropout`), or nowhere (a duplicated or
//! backward time: the row is dropped, and the revolution where it was is flagged
//! `parse_error`). Nothing ends the stream: a bad time costs only its revolution.
//!
//! - **The rate** is given (`--sample-rate-hz`) or fitted by [`SampleClock::fit`] to the
//!   record's first rows: least squares of time against sample index, the indices from the
//!   median step, rows with a duplicated index or a residual beyond four times the median
//!   absolute residual left out. Timestamp jitter then averages out instead of setting the
//!   rate from a few steps.
//! - **A quantised clock**: times rounded coarser than the sample period (milliseconds at
//!   10 kHz) repeat for several samples. The clock's tolerance is then half a quantum, so
//!   the repeats are read as the clock's resolution, not as errors.
//! - **Drift** between the given rate and the record's clock is followed: each row placed
//!   in its slot pulls `t0` by 1/64 of its residual.
//! - **A wild time** (a row off the clock whose follower is back on it) is dropped when the
//!   follower takes its slot (an extra row) and kept in its slot, retimed, when the follower
//!   takes the slot after; one bad timestamp cannot carry the clock away.

use crate::{Error, Result};

/// The tolerance of a slot beyond the clock's own resolution \[samples\]: timestamp jitter up
/// to ±0.45 of a sample period is a row in its slot.
const JITTER_SAMPLES: f64 = 0.45;

/// The longest gap filled with missing samples \[s\]; a longer one restarts the clock at the
/// row after it (the slots between are not made).
pub const MAX_GAP_S: f64 = 60.0;

/// Where a row goes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Slot {
    /// In the next slot.
    Next,
    /// After `missing` empty slots (a gap in the record).
    AfterGap {
        /// Slots with no row.
        missing: usize,
    },
    /// A gap longer than [`MAX_GAP_S`]: the clock restarts at this row, `missing` slots on.
    Restart {
        /// The slots skipped (not made).
        missing: usize,
    },
    /// Nowhere: its time is behind the clock (a duplicated or backward time), or ahead of it
    /// while the next row is in this slot (an extra row with a wrong time).
    Dropped,
    /// In the next slot, although its own time is off the clock: the next row is in the
    /// slot after (a sample whose time is wrong).
    Retimed,
}

/// The clock of a record: `t_k = t0 + k/fs`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SampleClock {
    fs: f64,
    t0: f64,
    next: usize,
    tolerance: f64,
    quantum: f64,
    /// The last time placed \[s\].
    last_t: f64,
}

impl SampleClock {
    /// A clock of rate `fs` \[Hz\] whose sample 0 is at `t0` \[s\], for times quantised to
    /// `quantum_s` \[s\] (0: exact times).
    pub fn new(fs: f64, t0: f64, quantum_s: f64) -> Result<SampleClock> {
        crate::rules::SAMPLE_RATE_HZ.check(fs)?;
        if !(t0.is_finite() && quantum_s >= 0.0 && quantum_s.is_finite()) {
            return Err(Error::InvalidInput {
                name: "t_s",
                value: if t0.is_finite() { quantum_s } else { t0 },
                reason: "a record clock needs a finite first time and time resolution",
            });
        }
        Ok(SampleClock {
            fs,
            t0,
            next: 0,
            // A quantised clock's t0 is known to half a quantum: a row may be a whole quantum
            // from its slot.
            tolerance: quantum_s * fs + JITTER_SAMPLES,
            quantum: quantum_s,
            last_t: f64::NAN,
        })
    }

    /// The clock of a record's first rows, `times` \[s\] (NaN: a row without a time): the
    /// rate `fs` if given, else fitted (module docs), and `t0`, with the times' resolution
    /// (the smallest step between different times, when it is coarser than the sample
    /// period). An error when the times give no rate.
    pub fn fit(times: &[f64], fs: Option<f64>) -> Result<SampleClock> {
        let no_rate = Error::InvalidInput {
            name: "sample_rate_hz",
            value: f64::NAN,
            reason: "the first rows' times do not give a sample rate: give the sample rate",
        };
        if !times.iter().any(|t| t.is_finite()) {
            return Err(no_rate);
        }
        // The smallest positive step: the resolution of a quantised clock.
        let mut smallest = f64::INFINITY;
        let mut prev = f64::NAN;
        for &t in times.iter().filter(|t| t.is_finite()) {
            let d = t - prev;
            if d > 0.0 && d < smallest {
                smallest = d;
            }
            prev = t;
        }
        // Times that repeat (a third of the steps or more): a clock coarser than the
        // samples, whose rows are consecutive samples.
        let steps = times
            .windows(2)
            .filter(|w| w[0].is_finite() && w[1].is_finite());
        let (zero, all) = steps.fold((0usize, 0usize), |(z, n), w| {
            (z + usize::from(w[1] == w[0]), n + 1)
        });
        let repeats = all > 0 && 3 * zero >= all;
        let fs = match fs {
            Some(fs) => fs,
            None if repeats => fit_rate(times, None).ok_or(no_rate)?,
            None => {
                // The median step of consecutive rows, then least squares.
                let mut steps: alloc::vec::Vec<f64> = times
                    .windows(2)
                    .map(|w| w[1] - w[0])
                    .filter(|d| d.is_finite() && *d > 0.0)
                    .collect();
                if steps.is_empty() {
                    return Err(no_rate);
                }
                steps.sort_by(f64::total_cmp);
                let dt = steps[steps.len() / 2];
                fit_rate(times, Some(dt)).ok_or(no_rate)?
            }
        };
        let quantum = if smallest.is_finite() && smallest * fs > 1.5 {
            smallest
        } else {
            0.0
        };
        // t0: the median of t_i − i/fs over the rows (robust to a bad row).
        let mut offsets: alloc::vec::Vec<f64> = times
            .iter()
            .enumerate()
            .filter(|(_, t)| t.is_finite())
            .map(|(i, t)| t - i as f64 / fs)
            .collect();
        // (For a quantised clock this is the middle of the rounding's spread, whether the
        // times were truncated or rounded.)
        offsets.sort_by(f64::total_cmp);
        SampleClock::new(fs, offsets[offsets.len() / 2], quantum)
    }

    /// The rate \[Hz\].
    pub fn sample_rate_hz(&self) -> f64 {
        self.fs
    }

    /// The time of sample 0 \[s\].
    pub fn t0(&self) -> f64 {
        self.t0
    }

    /// The index the next row would take in its slot.
    pub fn next_index(&self) -> usize {
        self.next
    }

    /// The resolution of the record's times when it is coarser than the sample period
    /// \[s\]; 0 for exact times.
    pub fn resolution_s(&self) -> f64 {
        self.quantum
    }

    /// The tolerance of a slot \[samples\].
    pub fn tolerance(&self) -> f64 {
        self.tolerance
    }

    /// How far `t` \[s\] is from the slot `k` \[samples\].
    fn offset(&self, t: f64, k: usize) -> f64 {
        (t - self.t0) * self.fs - k as f64
    }

    /// Places a row of time `t` \[s\] (NaN: no time, it takes the next slot) and moves the
    /// clock on. `following` is the time of the row after it, when known: a row ahead of
    /// the clock whose follower is back in the slot after this one is a wrong time, dropped,
    /// not a gap (so one wild time cannot move the clock away from the record).
    pub fn place(&mut self, t: f64, following: Option<f64>) -> Slot {
        if !t.is_finite() {
            self.next += 1;
            return Slot::Next;
        }
        // Exact times must increase; a quantised clock's may repeat, not go back.
        if self.last_t.is_finite() && (t < self.last_t || (t == self.last_t && self.quantum == 0.0))
        {
            return Slot::Dropped;
        }
        let d = self.offset(t, self.next);
        let reach = self.tolerance + 0.5;
        if d.abs() > reach {
            // Off the clock: the follower tells an extra row (it is in this slot) from a
            // sample with a wrong time (it is in the slot after).
            if let Some(f) = following {
                let (here, after) = (self.offset(f, self.next), self.offset(f, self.next + 1));
                if here.abs() <= reach && here.abs() <= after.abs() {
                    return Slot::Dropped;
                }
                if after.abs() <= reach {
                    self.next += 1;
                    return Slot::Retimed;
                }
            }
        }
        if d < -reach {
            return Slot::Dropped;
        }
        if d > reach {
            let missing = libm::round(d).max(1.0) as usize;
            if d > MAX_GAP_S * self.fs {
                // Restart here: this row is sample `next + missing`.
                self.next += missing + 1;
                self.t0 = t - (self.next - 1) as f64 / self.fs;
                self.last_t = t;
                return Slot::Restart { missing };
            }
            self.next += missing + 1;
            self.t0 += (d - missing as f64) / self.fs / 64.0;
            self.last_t = t;
            return Slot::AfterGap { missing };
        }
        // In its slot: follow the record's clock slowly (drift), not its jitter.
        self.t0 += d.clamp(-self.tolerance, self.tolerance) / self.fs / 64.0;
        self.next += 1;
        self.last_t = t;
        Slot::Next
    }
}

/// The least-squares line `t = a + b·k` through `points` (k, t); None for fewer than two
/// distinct k.
fn line(points: impl Iterator<Item = (f64, f64)>) -> Option<(f64, f64)> {
    let (mut n, mut sk, mut st, mut skk, mut skt) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for (k, t) in points {
        n += 1.0;
        sk += k;
        st += t;
        skk += k * k;
        skt += k * t;
    }
    let den = n * skk - sk * sk;
    (n >= 2.0 && den > 0.0).then(|| {
        let b = (n * skt - sk * st) / den;
        ((st - b * sk) / n, b)
    })
}

/// The rate of the rows' `times` \[Hz\]: least squares of time against sample index.
///
/// - The rows as consecutive samples first: when every row lies within half a step of
///   that line (no gap, duplicate or wild time among them), it is the fit. So is it for a
///   clock coarser than the samples (`median_step` None), whose rows are consecutive.
/// - Otherwise the line starts from the median of the slopes `(t_{i+m} − t_i)/m` over a
///   quarter of the rows (`m = n/4`: a gap or a duplicate spoils fewer than half of them),
///   anchored at the median of `t_i − i·dt`, and is refitted three times to the rows whose
///   rounded index on it is within three of their row number less the median shift.
fn fit_rate(times: &[f64], median_step: Option<f64>) -> Option<f64> {
    let rows = || {
        times
            .iter()
            .enumerate()
            .filter(|(_, t)| t.is_finite())
            .map(|(i, &t)| (i as f64, t))
    };
    let rate = |b: f64| (b > 0.0 && b.is_finite()).then(|| 1.0 / b);
    let (a, b) = line(rows())?;
    if median_step.is_none() || rows().all(|(i, t)| (t - a - b * i).abs() < 0.5 * b) {
        return rate(b);
    }
    let median = |mut v: alloc::vec::Vec<f64>| -> Option<f64> {
        v.sort_by(f64::total_cmp);
        v.get(v.len() / 2).copied()
    };
    let m = (times.len() / 4).max(1);
    let mut b = median(
        (0..times.len().saturating_sub(m))
            .map(|i| (times[i + m] - times[i]) / m as f64)
            .filter(|s| s.is_finite() && *s > 0.0)
            .collect(),
    )?;
    let mut a = median(rows().map(|(i, t)| t - i * b).collect())?;
    for _ in 0..3 {
        let shift = median(rows().map(|(i, t)| libm::round((t - a) / b) - i).collect())?;
        let on_line = rows().filter_map(|(i, t)| {
            let k = libm::round((t - a) / b);
            ((k - i - shift).abs() <= 3.0).then_some((k, t))
        });
        (a, b) = line(on_line)?;
    }
    rate(b)
}
