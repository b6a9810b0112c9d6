//! From the passages to the revolutions: each one's angle map, resampling to the angle
//! grid, its faults, and its estimate.

use super::*;

impl StreamEstimator {
    /// Estimates every revolution whose samples (and next passage) are in.
    pub(super) fn estimate_revolutions(&mut self, out: &mut dyn FnMut(Revolution)) {
        let fs = self.cfg.sample_rate_hz;
        let mut drop_to = 0usize;
        let mut k = 0;
        while k < self.cents.len() {
            let c = self.cents[k];
            let abs = c + self.offset as f64;
            if abs < self.done_until {
                k += 1;
                continue; // handled in an earlier pass
            }
            let prev = if k > 0 {
                Some(self.cents[k - 1])
            } else {
                self.last_centroid.map(|l| l - self.offset as f64)
            };
            let next = self.cents.get(k + 1).copied();
            // The wheel angle, when the stream gives one and it is usable around this
            // passage; else (missing, constant or decreasing there) the passages give the
            // angle, and the revolution is counted in `angle_fallbacks`.
            let (column, fallback) = if self.angle_last.is_finite() {
                match AngleMap::of_usable_column(c, &self.abuf) {
                    Ok(Some(m)) => (Some(m), false),
                    Ok(None) => break, // the samples to half a revolution after it
                    Err(()) => (None, true),
                }
            } else {
                (None, false)
            };
            // The stream's first revolution need not wait for a passage on each side: with
            // one neighbour, the ratio of the two passages' widths gives the acceleration
            // (from the passage before; or, for the first passage when its whole revolution
            // is in the stream, to the passage after).
            let early = match (column, self.known_period, prev, next) {
                (None, None, Some(p), None) if self.rev == 0 && !self.early_failed_at(abs) => {
                    self.width_ratio(p, c).map(|r| AngleMap::backward(p, c, r))
                }
                (None, None, None, Some(n)) if self.rev == 0 => {
                    self.width_ratio(c, n).map(|r| AngleMap::forward(c, n, r))
                }
                _ => None,
            };
            let map = match (column, self.known_period, prev, next, early) {
                (Some(m), _, _, _, _) => m,
                (None, Some(p), _, _, _) => AngleMap::linear(c, p),
                (None, None, Some(p), Some(n), _) => AngleMap::through(p, c, n),
                (_, _, _, _, Some(m)) => m,
                // Wait for the passage after it.
                (None, None, Some(_), None, None) => break,
                (None, None, None, _, None) => {
                    // The first passage after a start or a gap: a neighbour only (one gap
                    // cannot tell the acceleration).
                    self.handled(abs);
                    k += 1;
                    continue;
                }
            };
            if let Some(tc) = map.column
                && self.abuf.last().is_some_and(|l| *l <= tc + PI)
            {
                break; // the wheel has not turned half a revolution past it yet
            }
            let (Some(j0), Some(j1)) = (map.index(-PI, &self.abuf), map.index(PI, &self.abuf))
            else {
                // Not monotonic over the revolution: no revolution there.
                self.handled(abs);
                k += 1;
                continue;
            };
            let n_out = libm::round(2.0 * PI / map.a) as usize;
            if j0 < 1.0 || n_out < 32 || n_out > self.window.len() {
                // The stream starts inside this revolution (or it is out of range).
                self.handled(abs);
                k += 1;
                continue;
            }
            if j1 + 3.0 > self.buf.len() as f64 {
                break; // not all of it has arrived
            }
            let speed_change = match (prev, next) {
                // With the wheel angle: the passage is a revolution after the one before.
                (Some(p), _) if map.column.is_some() => AngleMap::of_column(p, &self.abuf)
                    .and_then(|m| m.column)
                    .zip(map.column)
                    .is_some_and(|(a, b)| (b - a - 2.0 * PI).abs() > 0.25 * PI),
                (Some(p), Some(n)) if self.known_period.is_none() => {
                    let (t1, t2) = (c - p, n - c);
                    let alpha = (2.0 * PI / t2 - 2.0 * PI / t1) * fs * fs / (0.5 * (t1 + t2));
                    alpha.abs() * self.radius > self.cfg.max_acceleration_mps2
                }
                // The first revolution, by the widths: θ'' = 2b per sample².
                _ if early.is_some() => {
                    (2.0 * map.b * fs * fs).abs() * self.radius > self.cfg.max_acceleration_mps2
                }
                _ => false,
            };
            let mut faults = if speed_change { flags::SPEED_CHANGE } else { 0 };
            // A neighbour far away with nothing between: the wheel stood still.
            let typical = self.known_period.unwrap_or(self.typical);
            let far = |g: f64| typical.is_finite() && g > 2.0 * typical;
            if prev.is_some_and(|p| far(c - p)) || next.is_some_and(|n| far(n - c)) {
                faults |= flags::STANDSTILL;
            }
            let (first, end) = (
                libm::floor(j0) as usize,
                (libm::ceil(j1) as usize + 1).min(self.buf.len()),
            );
            // Missing samples (with the interpolation's reach): a dropout. Else spikes are
            // replaced (`despike`).
            let reach = (first.saturating_sub(1), (end + 2).min(self.buf.len()));
            if self.buf[reach.0..reach.1].iter().any(|v| !v.is_finite()) {
                faults |= flags::DROPOUT;
            } else if despike(&mut self.buf[first..end], &mut self.s) {
                faults |= flags::GLITCH;
            }
            // A wheel-angle column must be finite and increase over the revolution.
            let mut broken = map.column.is_some() && {
                let hi = (libm::ceil(j1) as usize + 1).min(self.abuf.len());
                !self.abuf[first..hi].windows(2).all(|w| w[1] > w[0])
            };
            for i in 0..n_out {
                let theta = (i as f64 - (n_out / 2) as f64) * 2.0 * PI / n_out as f64;
                self.window[i] = match map.index(theta, &self.abuf) {
                    Some(x) if !broken && x >= 1.0 && x + 2.0 < self.buf.len() as f64 => {
                        cubic(&self.buf, x)
                    }
                    _ => {
                        broken = true;
                        f64::NAN
                    }
                };
            }
            let raw = &self.buf[first..end];
            // The pressure at the passage, when the stream gives one.
            let pressure = self.pbuf[(libm::round(c).max(0.0) as usize).min(self.pbuf.len() - 1)];
            let speed_mps = map.a * fs * self.radius;
            let mut noise = f64::NAN;
            let raw_len = raw.len();
            let mut estimate = if faults & flags::DROPOUT != 0 {
                Err(Error::InvalidChoice {
                    name: "revolution",
                    reason: "dropout: it holds missing samples",
                })
            } else if broken {
                Err(Error::InvalidChoice {
                    name: "revolution",
                    reason: "its angle map leaves the samples (or the wheel angle does not increase)",
                })
            } else {
                // `s` is free now: scratch for the noise.
                noise = sample_noise(raw, &mut self.s);
                let fs_eq = n_out as f64 * map.a * fs / (2.0 * PI);
                let set = if pressure.is_finite() {
                    self.est.set_pressure(pressure)
                } else {
                    Ok(())
                };
                set.and_then(|()| {
                    self.est
                        .estimate_with_noise(
                            &self.window[..n_out],
                            fs_eq,
                            Some(crate::mps_to_kmh(speed_mps)),
                            Some(noise),
                        )
                        .map(|mut e| {
                            e.flags |= faults;
                            // On the raw samples: interpolation overshoots a clipped plateau.
                            if clipped(raw) {
                                e.flags |= flags::CLIPPED;
                            }
                            e
                        })
                })
            };
            // An early map (the first revolution, from two passages and their widths) that
            // does not fit is not reported: the passage waits for the one after it (or, the
            // first passage, stays a neighbour only), and the fit forgets it.
            if early.is_some()
                && !estimate
                    .as_ref()
                    .is_ok_and(|e| e.flags & (flags::MISFIT | flags::NOT_CONVERGED) == 0)
            {
                self.est.reset();
                self.early_failed = abs;
                if next.is_none() {
                    break;
                }
                self.handled(abs);
                k += 1;
                continue;
            }
            if estimate.as_ref().is_ok_and(|e| e.flags == 0) {
                self.last_estimated = self.total;
            }
            // The period of a revolution whose speed held (whatever its fit), so that it
            // follows the wheel through braking as through a bad stretch of the signal.
            if estimate.is_ok() && faults & (flags::SPEED_CHANGE | flags::STANDSTILL) == 0 {
                self.last_clean_period = 2.0 * PI / map.a;
            }
            self.rev += 1;
            if fallback {
                self.angle_fallbacks += 1;
            }
            // The lateral channel, while the estimator's model holds this revolution's
            // case (before the tracking solves it elsewhere).
            let lateral = match (self.lateral.as_mut(), &estimate) {
                (Some(l), Ok(_)) => l.revolution(
                    &self.est,
                    &self.abuf,
                    &map,
                    n_out,
                    crate::mps_to_kmh(speed_mps),
                ),
                _ => None,
            };
            let track = self.track_revolution(&mut estimate, raw_len, noise, speed_mps);
            out(Revolution {
                rev: self.rev,
                t_s: abs / fs,
                first_sample: first + self.offset,
                samples: raw_len,
                faults,
                estimate,
                track,
                lateral,
            });
            self.handled(abs);
            // Keep from a quarter revolution after this passage: the next revolution's
            // samples start about half a revolution after it.
            drop_to = libm::floor(c + 0.25 * 2.0 * PI / map.a).max(0.0) as usize;
            k += 1;
        }
        let drop_to = drop_to.min(self.buf.len());
        if drop_to > 0 {
            self.buf.drain(..drop_to);
            self.pbuf.drain(..drop_to);
            self.abuf.drain(..drop_to);
            if let Some(l) = self.lateral.as_mut() {
                l.buf.drain(..drop_to);
            }
            self.offset += drop_to;
        }
    }

    /// The ratio `σ_a/σ_b` of the widths of the passages at `a` and `b` ([`spread`]), when
    /// both are real passages in the buffer and the ratio is plausible (0.8 to 1.25: a
    /// speed change of at most a quarter over a revolution).
    pub(super) fn width_ratio(&self, a: f64, b: f64) -> Option<f64> {
        let level = self.level?;
        let wa = spread(&self.buf, self.sign, a, level)?;
        let wb = spread(&self.buf, self.sign, b, level)?;
        let r = wa / wb;
        (0.8..=1.25).contains(&r).then_some(r)
    }

    /// Whether the early map of the passage at `abs` (absolute samples) misfit before (the
    /// centroid is recomputed each pass: within half a sample).
    pub(super) fn early_failed_at(&self, abs: f64) -> bool {
        (abs - self.early_failed).abs() < 0.5
    }

    /// Marks the passage at stream index `abs` handled.
    pub(super) fn handled(&mut self, abs: f64) {
        self.last_centroid = Some(abs);
        self.done_until = abs + 0.5 * self.min_gap();
    }

    /// Runs above the level closer than this merge into one passage \[samples\]: a quarter of
    /// the known period, else 32.
    pub(super) fn min_gap(&self) -> f64 {
        self.known_period.map_or(32.0, |p| p / 4.0)
    }
}
