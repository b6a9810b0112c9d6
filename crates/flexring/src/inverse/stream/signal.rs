//! Signal operations of the stream, without its state: interpolation, despiking, passage
//! runs, their centroids and widths.

use super::*;

/// Catmull–Rom cubic interpolation of `y` at the fractional index `x` (1 ≤ x ≤ len − 3).
pub(super) fn cubic(y: &[f64], x: f64) -> f64 {
    let i = libm::floor(x) as usize;
    let t = x - i as f64;
    catmull_rom(y[i - 1], y[i], y[i + 1], y[i + 2], t)
}

/// Replaces spikes in `y`; returns whether any was replaced. `work` holds at least `y.len()`
/// values. Allocation-free.
///
/// A sample's residual against the cubic through its four neighbours is
/// `r_j = y_j − p_j`, `p_j = (−y_{j−2} + 4y_{j−1} + 4y_{j+1} − y_{j+2})/6`: zero on any
/// cubic, small on a smooth signal. A candidate has `|r_j|` above 10 noise deviations (the
/// sample noise of `y`) and the largest of its own and its two neighbours'. It is a spike
///
/// - if, with `y_j` put at `p_j`, its neighbours' residuals fall within the tolerance (the
///   neighbours of a lone spike see −2/3 of it, and nothing once it is gone): it takes `p_j`;
/// - or if `|r_j|` exceeds a fifth of the range of `y` (a gross outlier, maybe of several
///   samples): it takes the median of itself and its four neighbours.
///
/// A kink of a smooth signal (the edge of a sharply sampled patch) has a large residual
/// too, but its neighbours keep theirs: it is left alone. (A test on the median alone
/// "repaired" the sharp patch of a noiseless signal, whose noise is nearly zero, into a
/// flat top that then read as `clipped`.)
pub(super) fn despike(y: &mut [f64], work: &mut [f64]) -> bool {
    let n = y.len();
    if n < 8 {
        return false;
    }
    let noise = sample_noise(y, work);
    let tol = 10.0 * noise;
    if tol.partial_cmp(&0.0) != Some(core::cmp::Ordering::Greater) {
        return false;
    }
    let (lo, hi) = y
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(*v), b.max(*v))
        });
    let gross = 0.2 * (hi - lo);
    let predicted =
        |y: &[f64], j: usize| (-y[j - 2] + 4.0 * y[j - 1] + 4.0 * y[j + 1] - y[j + 2]) / 6.0;
    let residual = |y: &[f64], j: usize| -> f64 {
        if j < 2 || j + 2 >= y.len() {
            0.0
        } else {
            y[j] - predicted(y, j)
        }
    };
    let mut any = false;
    for j in 2..n - 2 {
        let r = residual(y, j).abs();
        if !(r > tol && r >= residual(y, j - 1).abs() && r >= residual(y, j + 1).abs()) {
            continue;
        }
        let (old, p) = (y[j], predicted(y, j));
        y[j] = p;
        if residual(y, j - 1).abs() <= tol && residual(y, j + 1).abs() <= tol {
            any = true;
        } else if r > gross {
            let mut w = [y[j - 2], y[j - 1], old, y[j + 1], y[j + 2]];
            w.sort_unstable_by(f64::total_cmp);
            y[j] = w[2];
            any = true;
        } else {
            y[j] = old;
        }
    }
    any
}

/// The passages in `s`: the highest sample of every run above `level` (runs closer than
/// `min_gap` samples merge), and whether the run is complete (ends `min_gap` samples before
/// the end of `s`, or `last`). At most `cap` of them, into `out`.
pub(super) fn passages(
    s: &[f64],
    level: f64,
    min_gap: usize,
    last: bool,
    cap: usize,
    out: &mut Vec<(usize, bool)>,
) {
    out.clear();
    let mut i = 0;
    while i < s.len() && out.len() < cap {
        if s[i] >= level {
            let mut best = i;
            let mut j = i;
            let mut last_above = i;
            while j < s.len() && j <= last_above + min_gap {
                if s[j] >= level {
                    last_above = j;
                    if s[j] > s[best] {
                        best = j;
                    }
                }
                j += 1;
            }
            // A run of fewer than three samples above the level is a glitch, not a patch.
            let wide = (i..=last_above).filter(|&k| s[k] >= level).count() >= 3;
            if wide {
                out.push((best, last || j < s.len()));
            }
            i = j;
        } else {
            i += 1;
        }
    }
}

/// The run of samples at or above `level` connected to `p` in the `len` samples `s(i)`:
/// its first and last indices. A lone missing sample (NaN) with the run going on beyond it
/// is part of the run (a dropped sample at a patch's top cut the run in two, and moved the
/// centroid and the neighbouring revolutions' angle maps with it).
pub(super) fn run_around(
    s: impl Fn(usize) -> f64,
    len: usize,
    p: usize,
    level: f64,
) -> (usize, usize) {
    let (mut lo, mut hi) = (p, p);
    loop {
        if lo > 0 && s(lo - 1) >= level {
            lo -= 1;
        } else if lo > 1 && s(lo - 1).is_nan() && s(lo - 2) >= level {
            lo -= 2;
        } else {
            break;
        }
    }
    loop {
        if hi + 1 < len && s(hi + 1) >= level {
            hi += 1;
        } else if hi + 2 < len && s(hi + 1).is_nan() && s(hi + 2) >= level {
            hi += 2;
        } else {
            break;
        }
    }
    (lo, hi)
}

/// `s[i]`, or for a missing sample (NaN) the mean of its finite neighbours.
fn bridged(s: &[f64], i: usize) -> f64 {
    let v = s[i];
    if v.is_finite() {
        return v;
    }
    let a = i.checked_sub(1).map(|k| s[k]).filter(|x| x.is_finite());
    let b = s.get(i + 1).copied().filter(|x| x.is_finite());
    match (a, b) {
        (Some(a), Some(b)) => 0.5 * (a + b),
        (Some(x), None) | (None, Some(x)) => x,
        (None, None) => f64::NAN,
    }
}

/// The centroid of the passage around `p`: the mean sample index weighted by `s − level`
/// over the samples at or above `level` connected to `p` \[samples\] (a lone missing sample
/// taking its neighbours' mean).
pub(super) fn centroid(s: &[f64], p: usize, level: f64) -> f64 {
    let (lo, hi) = run_around(|i| s[i], s.len(), p, level);
    let (mut w, mut wi) = (0.0, 0.0);
    for i in lo..=hi {
        let v = bridged(s, i);
        if v.is_finite() {
            w += v - level;
            wi += (v - level) * i as f64;
        }
    }
    if w > 0.0 { wi / w } else { p as f64 }
}

/// The width of the passage around `c`: the standard deviation of the sample index weighted
/// by `s − level` over the samples at or above `level` connected to `c` \[samples\], with
/// `s = sign · y`. None when the run is empty or not inside `y`.
pub(super) fn spread(y: &[f64], sign: f64, c: f64, level: f64) -> Option<f64> {
    let p = libm::round(c);
    if !(p >= 1.0 && p + 1.0 < y.len() as f64) {
        return None;
    }
    let mut p = p as usize;
    let s = |i: usize| sign * y[i];
    // A missing sample at the top: its neighbour's run (as the centroid bridges it).
    if s(p).is_nan() && s(p + 1) >= level {
        p += 1;
    }
    if s(p).is_nan() || s(p) < level || level.is_nan() {
        return None;
    }
    let (lo, hi) = run_around(s, y.len(), p, level);
    if lo == 0 || hi + 1 == y.len() {
        return None; // the run may go on beyond the buffer
    }
    let (mut w, mut m2) = (0.0, 0.0);
    for i in lo..=hi {
        let v = sign * bridged(y, i);
        if v.is_finite() {
            let d = i as f64 - c;
            w += v - level;
            m2 += (v - level) * d * d;
        }
    }
    let sd = sqrt(m2 / w);
    (w > 0.0 && sd.is_finite() && sd > 0.0).then_some(sd)
}
