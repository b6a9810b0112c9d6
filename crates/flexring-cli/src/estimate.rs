//! `flexring estimate`: one estimate per revolution of a long sensor record, from a file or
//! streamed on standard input.

use crate::{DataFormat, EstimateArgs};
use anyhow::{Context, Result, bail};
use flexring::inverse::estimate::{Estimate, Estimator, EstimatorConfig, flags};
use flexring::sensor::SensorKind;
use std::io::{BufRead, Write};

fn flag_text(f: u32) -> String {
    let set: Vec<&str> = flags::names(f).collect();
    if set.is_empty() {
        "ok".into()
    } else {
        set.join("|")
    }
}

pub const HEADER: &str =
    "rev,t_s,fz_n,fz_se_n,fx_n,fx_se_n,slip,contact_length_m,rim_lowering_m,rms,flags";

/// Finds the patch passages in `s` (the signal oriented so that the patch is a peak): the
/// argmax of every run above `threshold` (runs closer than `min_gap` samples merge).
fn passages(s: &[f64], threshold: f64, min_gap: usize, out: &mut Vec<usize>) {
    out.clear();
    let mut i = 0;
    while i < s.len() {
        if s[i] >= threshold {
            let mut best = i;
            let mut j = i;
            let mut last_above = i;
            while j < s.len() && j <= last_above + min_gap {
                if s[j] >= threshold {
                    last_above = j;
                    if s[j] > s[best] {
                        best = j;
                    }
                }
                j += 1;
            }
            out.push(best);
            i = j;
        } else {
            i += 1;
        }
    }
}

/// The centroid of the passage around `p`: the mean sample index weighted by `s − level`
/// over the samples at or above `level` connected to `p` \[samples\].
fn centroid(s: &[f64], p: usize, level: f64) -> f64 {
    let (mut lo, mut hi) = (p, p);
    while lo > 0 && s[lo - 1] >= level {
        lo -= 1;
    }
    while hi + 1 < s.len() && s[hi + 1] >= level {
        hi += 1;
    }
    let (mut w, mut wi) = (0.0, 0.0);
    for (i, v) in s.iter().enumerate().take(hi + 1).skip(lo) {
        w += v - level;
        wi += (v - level) * i as f64;
    }
    if w > 0.0 { wi / w } else { p as f64 }
}

/// Whether `s` holds two complete patch passages above `level` whose peaks both reach 80 %
/// of the way from the median `med` to the highest sample `max`: then the level can be fixed
/// (and the period measured) after two revolutions instead of waiting for more data.
/// A passage touching the start or the end of `s` does not count (it may be cut).
fn two_passages(s: &[f64], level: f64, med: f64, max: f64, scratch: &mut Vec<usize>) -> bool {
    const GAP: usize = 32;
    passages(s, level, GAP, scratch);
    let strong = scratch
        .iter()
        .filter(|&&p| p >= GAP && p + GAP < s.len() && s[p] >= med + 0.8 * (max - med))
        .count();
    strong >= 2
}

struct Output<'a> {
    w: Box<dyn Write + 'a>,
    json: bool,
}

impl Output<'_> {
    fn line(
        &mut self,
        rev: usize,
        t: f64,
        e: Option<&Estimate>,
        error: Option<&str>,
    ) -> Result<()> {
        match (self.json, e) {
            (false, Some(e)) => writeln!(
                self.w,
                "{rev},{t:.6},{:.3},{:.3},{:.3},{:.3},{},{:.6},{:.7},{:.6e},{}",
                e.fz_n,
                e.fz_se_n,
                e.fx_n,
                e.fx_se_n,
                // Empty when sliding (the slip is not identifiable).
                e.slip.map_or(String::new(), |s| format!("{s:.6}")),
                e.contact_length_m,
                e.rim_lowering_m,
                e.rms,
                flag_text(e.flags)
            )?,
            (false, None) => writeln!(
                self.w,
                "{rev},{t:.6},,,,,,,,,error: {}",
                error.unwrap_or("?").replace(',', ";")
            )?,
            (true, Some(e)) => {
                // The core's Estimate in its serde form (flags as a list of names), after the
                // revolution's number and time.
                let mut v = serde_json::json!({"rev": rev, "t_s": t});
                if let (Some(o), serde_json::Value::Object(fields)) =
                    (v.as_object_mut(), serde_json::to_value(e)?)
                {
                    o.extend(fields);
                }
                writeln!(self.w, "{v}")?
            }
            (true, None) => writeln!(
                self.w,
                "{}",
                serde_json::json!({"rev": rev, "t_s": t, "error": error.unwrap_or("?")})
            )?,
        }
        self.w.flush()?;
        Ok(())
    }
}

pub fn run(a: EstimateArgs) -> Result<()> {
    let reader: Box<dyn BufRead> = match a.input.as_deref() {
        None | Some("-") => Box::new(std::io::stdin().lock()),
        Some(path) => Box::new(std::io::BufReader::new(
            std::fs::File::open(path).with_context(|| format!("{path}: cannot read"))?,
        )),
    };
    let name = a.input.clone().unwrap_or_else(|| "<stdin>".into());
    let mut header: Option<(usize, usize, SensorKind)> = None;
    let mut tires: Vec<crate::TireLine> = vec![];
    let mut gravity = a.gravity;
    let mut t_prev = f64::NAN;
    let mut fs = a.sample_rate_hz;
    let speed = a.speed_kmh.map(flexring::kmh_to_mps);
    let mut stream: Option<Stream> = None;
    let mut out = Output {
        w: Box::new(std::io::stdout().lock()),
        json: a.format == DataFormat::Json,
    };
    if !out.json {
        writeln!(out.w, "{HEADER}")?;
    }
    for (i, line) in reader.lines().enumerate() {
        let ln = i + 1;
        let line = line.with_context(|| format!("{name}:{ln}: cannot read"))?;
        let l = line.trim();
        if let Some(source) = flexring_io::tire_line(l) {
            if header.is_some() {
                bail!("{name}:{ln}: a tire line after the header: put it before the header");
            }
            if let Some(first) = tires.first() {
                bail!(
                    "{name}:{ln}: a second tire line (the first is {})",
                    first.at
                );
            }
            tires.push(crate::TireLine::at(source, &name, ln));
        }
        if let Some(v) = l
            .strip_prefix('#')
            .and_then(|c| c.split_once('='))
            .filter(|(k, _)| k.trim() == "gravity")
            .map(|(_, v)| v.trim())
            && header.is_none()
        {
            // The record says it was made with gravity (as `signal --gravity` writes).
            gravity |= v
                .parse::<bool>()
                .with_context(|| format!("{name}:{ln}: `gravity={v}` must be true or false"))?;
        }
        if l.is_empty() || l.starts_with('#') {
            continue;
        }
        let Some((t_col, y_col, _)) = header else {
            let cols: Vec<&str> = l.split(',').map(str::trim).collect();
            let t_col = cols
                .iter()
                .position(|c| *c == "t_s")
                .with_context(|| format!("{name}:{ln}: no `t_s` column in the header `{l}`"))?;
            let (y_col, kind) = flexring::sensor::SIGNAL_COLUMNS
                .iter()
                .find_map(|(c, k)| cols.iter().position(|x| x == c).map(|i| (i, *k)))
                .with_context(|| {
                    format!("{name}:{ln}: no signal column (strain, dz_m, w_m or a_r_mps2)")
                })?;
            if let Some(want) = a.sensor.map(|s| s.kind())
                && want != kind
            {
                bail!(
                    "{name}:{ln}: --sensor {} but the signal column is `{}`",
                    want.name(),
                    cols[y_col]
                );
            }
            header = Some((t_col, y_col, kind));
            let (params, _) = a.source.resolve(&tires, &[])?;
            let mut cfg = EstimatorConfig::new(kind);
            cfg.modes = a.modes;
            cfg.load = a.load;
            cfg.gravity = gravity;
            cfg.patch_modes = a
                .patch_modes
                .unwrap_or(flexring::modes::converged_modes(&params).0);
            stream = Some(Stream {
                est: Estimator::new(&params, a.speed_kmh.unwrap_or(0.0), cfg)?,
                sign: kind.patch_sign(),
                radius: params.radius,
                speed,
                fs: f64::NAN,
                t0: f64::NAN,
                buf: vec![],
                offset: 0,
                level: None,
                found: vec![],
                next_from: 0,
                rev: 0,
            });
            continue;
        };
        let fields: Vec<&str> = l.split(',').collect();
        let parse = |c: usize| -> Result<f64> {
            let f = fields
                .get(c)
                .with_context(|| format!("{name}:{ln}: missing field {}", c + 1))?;
            let v: f64 = f
                .trim()
                .parse()
                .with_context(|| format!("{name}:{ln}: `{}` is not a number", f.trim()))?;
            Ok(v)
        };
        let (t, y) = (parse(t_col)?, parse(y_col)?);
        let st = stream.as_mut().expect("made with the header");
        if st.t0.is_nan() {
            st.t0 = t;
        } else if fs.is_none() {
            fs = Some(1.0 / (t - t_prev));
        }
        st.fs = fs.unwrap_or(f64::NAN);
        if !t_prev.is_nan() && t <= t_prev {
            bail!("{name}:{ln}: `t_s` must increase");
        }
        t_prev = t;
        st.buf.push(if y.is_finite() { y } else { f64::NAN });
        // Look for complete revolutions every 256 samples.
        if st.buf.len().is_multiple_of(256) {
            st.process(&mut out, false)?;
        }
    }
    let Some(mut st) = stream else {
        bail!("{name}: empty input: no header line");
    };
    st.process(&mut out, true)?;
    if st.rev == 0 {
        eprintln!("{name}: no complete revolution found");
    }
    Ok(())
}

/// The state of a stream: the estimator, the samples not yet used, the detection level.
struct Stream {
    est: Estimator,
    sign: f64,
    radius: f64,
    speed: Option<f64>,
    fs: f64,
    t0: f64,
    buf: Vec<f64>,
    /// Samples dropped from the front of `buf`.
    offset: usize,
    level: Option<f64>,
    found: Vec<usize>,
    /// Absolute index after the last passage estimated.
    next_from: usize,
    rev: usize,
}

impl Stream {
    /// Cuts the buffered samples into revolutions centred on patch passages and estimates
    /// each; `last` at the end of the input.
    fn process(&mut self, out: &mut Output, last: bool) -> Result<()> {
        if !self.fs.is_finite() || self.fs <= 0.0 || self.buf.len() < 64 {
            return Ok(());
        }
        // Oriented signal and a detection level: halfway between the median and the highest
        // peak seen (fixed once enough data has been seen, so it does not drift).
        let s: Vec<f64> = self.buf.iter().map(|v| self.sign * v).collect();
        let known_rev = self
            .speed
            .map(|v| (2.0 * std::f64::consts::PI * self.radius / v * self.fs).round() as usize);
        // Enough data for a few passages: two revolutions; when the speed is unknown, two
        // complete passages of similar height (at most two seconds).
        let need = known_rev.map_or((2.0 * self.fs) as usize, |n| 2 * n);
        if self.level.is_none() {
            let mut sorted: Vec<f64> = s.iter().copied().filter(|v| v.is_finite()).collect();
            if sorted.is_empty() {
                return Ok(());
            }
            sorted.sort_by(f64::total_cmp);
            let med = sorted[sorted.len() / 2];
            let max = sorted[sorted.len() - 1];
            let level = med + 0.5 * (max - med);
            let enough = s.len() >= need
                || last
                || (known_rev.is_none() && two_passages(&s, level, med, max, &mut self.found));
            if !enough {
                return Ok(());
            }
            self.level = Some(level);
        }
        let level = self.level.expect("set above");
        let min_gap = known_rev.map_or(32, |n| n / 4);
        passages(&s, level, min_gap, &mut self.found);
        // Period [samples]: the known speed, or the mean spacing of the regular passages (those
        // within ±30 % of the median gap).
        let period_f = match (self.speed, known_rev) {
            (Some(v), Some(_)) => 2.0 * std::f64::consts::PI * self.radius / v * self.fs,
            _ => {
                if self.found.len() < 2 {
                    return Ok(());
                }
                // Gaps between the passages' centroids above the level (the noise averages
                // out there, not at the highest sample), so that one gap is already precise.
                let peaks: Vec<f64> = self.found.iter().map(|&p| centroid(&s, p, level)).collect();
                let mut gaps: Vec<f64> = peaks.windows(2).map(|w| w[1] - w[0]).collect();
                gaps.sort_by(f64::total_cmp);
                let med = gaps[gaps.len() / 2];
                let regular: Vec<f64> = gaps
                    .iter()
                    .copied()
                    .filter(|g| (g - med).abs() < 0.3 * med)
                    .collect();
                regular.iter().sum::<f64>() / regular.len() as f64
            }
        };
        let period = period_f.round() as usize;
        let speed = 2.0 * std::f64::consts::PI * self.radius * self.fs / period_f;
        let half = period / 2;
        // Passages, with the missing ones (a clipped or lost patch) filled in at the period.
        let mut expected: Vec<usize> = vec![];
        for (k, &p) in self.found.iter().enumerate() {
            if k > 0 {
                let prev = *expected.last().expect("pushed below");
                let mut next = prev as f64 + period_f;
                while (p as f64) - next > 0.5 * period_f {
                    expected.push(next.round() as usize);
                    next += period_f;
                }
            }
            expected.push(p);
        }
        let mut drop_to = 0;
        for &p in expected.iter() {
            let abs = p + self.offset;
            if abs < self.next_from {
                continue;
            }
            if p < half {
                // The record starts inside this revolution: skip it.
                self.next_from = abs + 1;
                continue;
            }
            if p - half + period > self.buf.len() {
                break; // not all of it has arrived
            }
            let rev_samples = &self.buf[p - half..p - half + period];
            self.rev += 1;
            let t = self.t0 + abs as f64 / self.fs;
            let speed_kmh = flexring::mps_to_kmh(speed);
            match self.est.estimate(rev_samples, self.fs, Some(speed_kmh)) {
                Ok(e) => out.line(self.rev, t, Some(&e), None)?,
                Err(e) => out.line(self.rev, t, None, Some(&e.to_string()))?,
            }
            self.next_from = abs + 1;
            drop_to = p.saturating_sub(half);
        }
        if drop_to > 0 {
            self.buf.drain(..drop_to);
            self.offset += drop_to;
        }
        Ok(())
    }
}
