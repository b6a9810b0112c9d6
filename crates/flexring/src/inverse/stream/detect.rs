//! Finding the patch passages in the buffered samples: the detection level, the runs above
//! it, the missing passages filled in.

use super::*;

impl StreamEstimator {
    /// The detection level once enough has arrived, then the passages' centroids (complete
    /// runs only) into `self.cents`, with the missing ones filled in.
    pub(super) fn find_passages(&mut self, last: bool) {
        self.cents.clear();
        let n = self.buf.len();
        if n < 64 {
            return;
        }
        for (o, v) in self.s[..n].iter_mut().zip(&self.buf) {
            *o = self.sign * v;
        }
        let fs = self.cfg.sample_rate_hz;
        let min_gap = self.min_gap() as usize;
        // Without an estimate for four of the longest revolutions (a standstill, a change of
        // load that the level misses), detect afresh.
        if self.level.is_some() && self.total > self.last_estimated + 4 * self.max_period {
            self.level = None;
            self.last_estimated = self.total;
            // The wheel may come back at another speed: the old period says nothing (kept, a
            // shorter one would fill the new, longer gaps with passages that are not there).
            self.last_clean_period = f64::INFINITY;
        }
        if self.level.is_none() {
            // The level's statistics over the buffer, every 256 samples (each an O(n)
            // selection over up to the whole buffer), every 2048 once the buffer holds two
            // of the longest revolutions (a flat or noisy signal), or at the end.
            let every = if n > 2 * self.max_period { 2048 } else { 256 };
            if !(last || self.total.is_multiple_of(every)) {
                return;
            }
            let Some(level) = self.detection_level(n) else {
                return;
            };
            let (level, med, high) = level;
            // Enough: a revolution and a quarter at a known speed (a whole passage is in);
            // else two complete passages of similar height a revolution apart, or after two
            // seconds two of any height.
            let enough = last
                || match self.known_period {
                    Some(p) => n as f64 >= 1.25 * p,
                    None => {
                        self.two_passages(level, med, high, true)
                            || (n as f64 >= 2.0 * fs && self.two_passages(level, med, high, false))
                    }
                };
            if !enough {
                return;
            }
            self.level = Some(level);
            self.last_estimated = self.total;
        }
        let Some(level) = self.level else { return };
        let s = &self.s[..n];
        passages(s, level, min_gap, last, self.passages_cap, &mut self.found);
        for &(p, complete) in &self.found {
            if !complete {
                break;
            }
            self.cents.push(centroid(s, p, level));
        }
        self.fill_missing();
    }

    /// The detection level of the first `n` samples of `self.s`, with the median and the
    /// robust high: the median `med`, the `k`-th highest sample `high` (k = max(8, n/500):
    /// a few glitch samples cannot move it, the tops of the passages do), and the level
    /// halfway between. None when the passages do not stand out of the noise (`high − med`
    /// under 8 noise deviations: a standstill, a flat or a pure-noise signal).
    pub(super) fn detection_level(&mut self, n: usize) -> Option<(f64, f64, f64)> {
        // The finite samples, less the runs of one repeated value longer than half the
        // longest revolution: no moving wheel reads one value that long (a passage would
        // interrupt it), a wheel at rest read by an ADC does. Left in, such a standstill set
        // the median (the strain where the wheel stopped, possibly a compressive peak) and
        // its zero noise, and after it the stream took bumps for passages and never
        // recovered (#24 item 12).
        let long = (self.max_period / 2).max(64);
        let mut m = 0;
        let mut j = 0;
        while j < n {
            let v = self.s[j];
            let mut end = j + 1;
            while end < n && self.s[end] == v {
                end += 1;
            }
            if v.is_finite() && end - j < long {
                for k in j..end {
                    self.sorted[m] = self.s[k];
                    m += 1;
                }
            }
            j = end;
        }
        if m < 64 {
            return None;
        }
        // The noise of the samples in order, before the selections reorder them (its
        // scratch: the second half of `sorted`).
        let noise = {
            let (head, tail) = self.sorted.split_at_mut(m);
            sample_noise(head, tail)
        };
        let sorted = &mut self.sorted[..m];
        let med = *sorted.select_nth_unstable_by(m / 2, f64::total_cmp).1;
        let k = (m / 500).max(8).min(m - 1);
        let high = *sorted.select_nth_unstable_by(m - 1 - k, f64::total_cmp).1;
        if high.partial_cmp(&(med + 8.0 * noise)) != Some(core::cmp::Ordering::Greater) {
            return None;
        }
        Some((med + 0.5 * (high - med), med, high))
    }

    /// Whether the buffer holds two consecutive complete passages above `level`, a
    /// plausible revolution apart (the speed between the stream's lowest and 400 km/h):
    /// with `strict`, both peaks reaching 80 % of the way from the median to the high (the
    /// level can then be fixed after two revolutions); else of any height (after two
    /// seconds). A standstill, a drift or noise has no such pair.
    pub(super) fn two_passages(&mut self, level: f64, med: f64, high: f64, strict: bool) -> bool {
        const GAP: usize = 32;
        let s = &self.s[..self.buf.len()];
        passages(s, level, GAP, false, self.passages_cap, &mut self.found);
        let fs = self.cfg.sample_rate_hz;
        let shortest = 2.0 * PI * self.radius * fs / crate::kmh_to_mps(400.0);
        let longest = self.max_period as f64;
        let mut prev: Option<usize> = None;
        for &(p, done) in &self.found {
            let good = done
                && p >= GAP
                && p + GAP < s.len()
                && (!strict || s[p] >= med + 0.8 * (high - med));
            if !good {
                prev = None;
                continue;
            }
            if let Some(q) = prev {
                let gap = (p - q) as f64;
                if gap >= shortest && gap <= longest {
                    return true;
                }
            }
            prev = Some(p);
        }
        false
    }

    /// Fills in passages missing from `self.cents` (a gap over 1.5 times the typical one),
    /// evenly between their neighbours. The typical gap is the known period, or the median
    /// gap.
    pub(super) fn fill_missing(&mut self) {
        // The last passage handled, before this pass's first, so that a passage missing
        // right after it is filled in too.
        let before = self
            .last_centroid
            .map(|l| l - self.offset as f64)
            .filter(|l| self.cents.first().is_some_and(|c| c > l))
            .filter(|_| self.cents.len() < 2 * self.passages_cap);
        if let Some(l) = before {
            self.cents.insert(0, l);
        }
        self.fill_gaps();
        if before.is_some() {
            self.cents.remove(0);
        }
    }

    pub(super) fn fill_gaps(&mut self) {
        let k = self.cents.len();
        if k < 2 {
            return;
        }
        let typical = match self.known_period {
            Some(p) => p,
            None => {
                // The median gap, by selection in the scratch buffer, or the last clean
                // revolution's when shorter: with few passages in the buffer the median may
                // be the long gap itself (a dropout, a standstill).
                let g = &mut self.sorted[..k - 1];
                for (i, w) in self.cents.windows(2).enumerate() {
                    g[i] = w[1] - w[0];
                }
                g.select_nth_unstable_by((k - 1) / 2, f64::total_cmp)
                    .1
                    .min(self.last_clean_period)
            }
        };
        if typical.partial_cmp(&0.0) != Some(core::cmp::Ordering::Greater) {
            return;
        }
        self.typical = typical;
        // From the back, so that inserting does not move what is still to be looked at.
        let mut i = k - 1;
        while i > 0 {
            let gap = self.cents[i] - self.cents[i - 1];
            // Fill a gap of one or two lost passages, or one over missing samples (a
            // dropout); a longer gap without is a standstill, not lost passages.
            let (a, b) = (
                (libm::floor(self.cents[i - 1]).max(0.0) as usize).min(self.buf.len()),
                (libm::ceil(self.cents[i]).max(0.0) as usize).min(self.buf.len()),
            );
            let missing = self.buf[a..b].iter().any(|v| !v.is_finite());
            if gap > 1.5 * typical && (gap < 3.5 * typical || missing) {
                let parts = libm::round(gap / typical).max(2.0) as usize;
                for m in (1..parts).rev() {
                    if self.cents.len() >= 2 * self.passages_cap {
                        return;
                    }
                    let c = self.cents[i - 1] + gap * m as f64 / parts as f64;
                    self.cents.insert(i, c);
                }
            }
            i -= 1;
        }
    }
}
