//! The angle map of one revolution: from its samples to the wheel angle.

use super::*;

/// The angle map of one revolution: `θ(j) = a x + b x²`, `x = j − c` \[rad, samples\]; or,
/// when the stream gives the wheel angle (`column`: its value at the passage), that angle
/// less the passage's (`a` then its slope at the passage).
#[derive(Debug, Clone, Copy)]
pub(super) struct AngleMap {
    /// The passage \[samples\].
    pub(super) c: f64,
    /// The slope \[rad/sample\].
    pub(super) a: f64,
    /// The curvature \[rad/sample²\].
    pub(super) b: f64,
    /// The wheel angle at the passage \[rad\], when the stream gives it.
    pub(super) column: Option<f64>,
}

impl AngleMap {
    /// The quadratic through `(p, −2π)`, `(c, 0)`, `(n, 2π)`.
    pub(super) fn through(p: f64, c: f64, n: f64) -> AngleMap {
        let (x1, x2) = (p - c, n - c);
        // a x1 + b x1² = −2π, a x2 + b x2² = 2π.
        let det = x1 * x2 * x2 - x2 * x1 * x1;
        let a = (-2.0 * PI * x2 * x2 - 2.0 * PI * x1 * x1) / det;
        let b = (2.0 * PI * x1 + 2.0 * PI * x2) / det;
        AngleMap {
            c,
            a,
            b,
            column: None,
        }
    }

    /// The quadratic through `(p, −2π)` and `(c, 0)` whose angular speeds at `p` and `c` are
    /// in the ratio `1 : r`: constant angular acceleration from one passage to the next,
    /// with the ratio of the speeds read from the passages' widths (`r = σ_p/σ_c`, a passage
    /// lasts the less the faster the wheel turns). `θ(x) = a x + b x²`, x = j − c, with
    /// `a = 4πr/((1+r)T)`, `b = 2π(r−1)/((1+r)T²)`, `T = c − p`.
    pub(super) fn backward(p: f64, c: f64, r: f64) -> AngleMap {
        let t = c - p;
        AngleMap {
            c,
            a: 4.0 * PI * r / ((1.0 + r) * t),
            b: 2.0 * PI * (r - 1.0) / ((1.0 + r) * t * t),
            column: None,
        }
    }

    /// The quadratic through `(c, 0)` and `(n, 2π)` whose angular speeds at `c` and `n` are
    /// in the ratio `1 : r` (`r = σ_c/σ_n`, as [`AngleMap::backward`]):
    /// `a = 4π/((1+r)T)`, `b = 2π(r−1)/((1+r)T²)`, `T = n − c`.
    pub(super) fn forward(c: f64, n: f64, r: f64) -> AngleMap {
        let t = n - c;
        AngleMap {
            c,
            a: 4.0 * PI / ((1.0 + r) * t),
            b: 2.0 * PI * (r - 1.0) / ((1.0 + r) * t * t),
            column: None,
        }
    }

    /// The constant-speed map with `period` samples per revolution.
    pub(super) fn linear(c: f64, period: f64) -> AngleMap {
        AngleMap {
            c,
            a: 2.0 * PI / period,
            b: 0.0,
            column: None,
        }
    }

    /// The map of a wheel-angle column `angle` at the passage `c`, if the column is
    /// finite and increasing around it.
    pub(super) fn of_column(c: f64, angle: &[f64]) -> Option<AngleMap> {
        let i = libm::floor(c) as usize;
        if i == 0 || i + 2 >= angle.len() {
            return None;
        }
        let (a0, a1, a2) = (angle[i - 1], angle[i], angle[i + 1]);
        let theta_c = a1 + (c - i as f64) * (a2 - a1);
        let slope = 0.5 * (a2 - a0);
        (theta_c.is_finite() && slope > 0.0).then_some(AngleMap {
            c,
            a: slope,
            b: 0.0,
            column: Some(theta_c),
        })
    }

    /// The map of a wheel-angle column at the passage `c` when the column is usable over
    /// the revolution around it (finite and strictly increasing from θ_c − π to θ_c + π):
    /// `Ok(Some(map))`; `Ok(None)` while the samples up to θ_c + π have not all arrived;
    /// `Err(())` when it is not usable there (missing, constant or decreasing), so that the
    /// revolution takes its angle from the passages.
    pub(super) fn of_usable_column(
        c: f64,
        angle: &[f64],
    ) -> core::result::Result<Option<AngleMap>, ()> {
        let Some(map) = AngleMap::of_column(c, angle) else {
            return Err(());
        };
        let (Some(tc), i) = (map.column, libm::floor(c) as usize) else {
            return Err(());
        };
        let mut k = i;
        while k > 0 && angle[k] > tc - PI {
            if !(angle[k - 1].is_finite() && angle[k - 1] < angle[k]) {
                return Err(());
            }
            k -= 1;
        }
        let mut k = i;
        while angle[k] < tc + PI {
            if k + 1 >= angle.len() {
                return Ok(None);
            }
            if !(angle[k + 1].is_finite() && angle[k + 1] > angle[k]) {
                return Err(());
            }
            k += 1;
        }
        Ok(Some(map))
    }

    /// The sample index at angle θ from the passage: the root of `b x² + a x − θ` nearest
    /// 0, or the column's fractional index; None where the map is not monotonic.
    pub(super) fn index(&self, theta: f64, angle: &[f64]) -> Option<f64> {
        if let Some(tc) = self.column {
            let target = tc + theta;
            // The last sample at or below the target (the column increases).
            let last = angle.len().checked_sub(1)?;
            if !(angle[0] <= target && angle[last] > target) {
                return None;
            }
            let hi = angle.partition_point(|a| *a <= target);
            let lo = hi - 1;
            let d = angle[hi] - angle[lo];
            return (d > 0.0).then(|| lo as f64 + (target - angle[lo]) / d);
        }
        let disc = self.a * self.a + 4.0 * self.b * theta;
        if disc < 0.0 || self.a <= 0.0 {
            return None;
        }
        // x = 2θ / (a + √disc): the stable form of (−a + √disc) / (2b), also for b = 0.
        Some(self.c + 2.0 * theta / (self.a + sqrt(disc)))
    }
}
