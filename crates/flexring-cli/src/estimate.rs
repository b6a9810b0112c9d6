//! `flexring estimate`: one estimate per revolution of a long sensor record, from a file or
//! streamed on standard input.

use crate::{DataFormat, EstimateArgs};
use anyhow::{Context, Result, bail};
use flexring::inverse::estimate::{EstimatorConfig, flags};
use flexring::inverse::stream::{Revolution, StreamConfig, StreamEstimator, WheelAngle};
use std::io::Write;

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

struct Output<'a> {
    w: Box<dyn Write + 'a>,
    json: bool,
    /// The first write error, kept until [`Output::result`] (the stream's callback cannot
    /// return it).
    error: Option<anyhow::Error>,
    /// Stream indices of the samples whose line did not parse (not yet reported).
    unparsed: std::collections::VecDeque<usize>,
    /// Revolutions written, those estimated without a flag, and each flag's count.
    revolutions: usize,
    ok: usize,
    errors: usize,
    by_flag: Vec<(u32, usize)>,
}

impl Output<'_> {
    fn new<'a>(w: Box<dyn Write + 'a>, json: bool) -> Output<'a> {
        Output {
            w,
            json,
            error: None,
            unparsed: std::collections::VecDeque::new(),
            revolutions: 0,
            ok: 0,
            errors: 0,
            by_flag: flags::NAMES.iter().map(|(b, _)| (*b, 0)).collect(),
        }
    }

    /// Writes one revolution of the stream (times from `t0`, the first sample's `t_s`),
    /// with the `parse_error` flag when one of its lines did not parse.
    fn revolution(&mut self, t0: f64, r: &Revolution) {
        if self.error.is_some() {
            return;
        }
        let mut r = r.clone();
        r.t_s += t0;
        while self.unparsed.front().is_some_and(|&i| i < r.first_sample) {
            self.unparsed.pop_front();
        }
        if self
            .unparsed
            .front()
            .is_some_and(|&i| i < r.first_sample + r.samples)
        {
            r.faults |= flags::PARSE_ERROR;
            if let Ok(e) = &mut r.estimate {
                e.flags |= flags::PARSE_ERROR;
            }
        }
        self.revolutions += 1;
        let set = match &r.estimate {
            Ok(e) => e.flags,
            Err(_) => {
                self.errors += 1;
                r.faults
            }
        };
        if set == 0 && r.estimate.is_ok() {
            self.ok += 1;
        }
        for (bit, n) in &mut self.by_flag {
            if set & *bit != 0 {
                *n += 1;
            }
        }
        let res = if self.json {
            // The core's one serialised form of a revolution.
            serde_json::to_string(&r)
                .map_err(anyhow::Error::from)
                .and_then(|l| Ok(writeln!(self.w, "{l}")?))
                .and_then(|()| Ok(self.w.flush()?))
        } else {
            self.csv_line(&r)
        };
        if let Err(e) = res {
            self.error = Some(e);
        }
    }

    /// The summary line: revolutions in, ok, flagged by reason.
    fn summary(&self, name: &str, unreadable: usize) -> String {
        let flagged: Vec<String> = self
            .by_flag
            .iter()
            .filter(|(_, n)| *n > 0)
            .map(|(b, n)| format!("{} {n}", flags::name(*b).unwrap_or("?")))
            .collect();
        let mut s = format!(
            "{name}: {} revolutions, {} ok, {} without an estimate",
            self.revolutions, self.ok, self.errors
        );
        if !flagged.is_empty() {
            s.push_str(&format!("; flagged: {}", flagged.join(", ")));
        }
        if unreadable > 0 {
            s.push_str(&format!("; {unreadable} unreadable line(s)"));
        }
        s
    }

    /// The first write error, if any.
    fn result(&mut self) -> Result<()> {
        self.error.take().map_or(Ok(()), Err)
    }

    /// One CSV line (the columns of [`HEADER`]).
    fn csv_line(&mut self, r: &Revolution) -> Result<()> {
        let (rev, t) = (r.rev, r.t_s);
        match &r.estimate {
            Ok(e) => writeln!(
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
            Err(e) => {
                let faults: Vec<&str> = flags::names(r.faults).collect();
                let prefix = if faults.is_empty() {
                    String::new()
                } else {
                    format!("{}|", faults.join("|"))
                };
                writeln!(
                    self.w,
                    "{rev},{t:.6},,,,,,,,,{prefix}error: {}",
                    e.to_string().replace(',', ";")
                )?
            }
        }
        self.w.flush()?;
        Ok(())
    }
}

pub fn run(a: EstimateArgs) -> Result<()> {
    let path = a.input.clone().unwrap_or_else(|| "-".into());
    let mut reader = a.columns.open(&path)?;
    let name = reader.name().to_string();
    let kind = reader.header.kind;
    let tires: Vec<crate::TireLine> = crate::TireLine::of(&reader)?.into_iter().collect();
    let mut gravity = a.gravity;
    // The record says it was made with gravity (as `signal --gravity` writes).
    if let Some((v, ln)) = reader.condition("gravity") {
        gravity |= v
            .parse::<bool>()
            .with_context(|| format!("{name}:{ln}: `gravity={v}` must be true or false"))?;
    }
    // The rate it was sampled at (as `signal` writes), unless --sample-rate-hz.
    let mut sample_rate_hz = a.sample_rate_hz;
    if sample_rate_hz.is_none()
        && let Some((v, ln)) = reader.condition("sample_rate_hz")
    {
        let fs = v
            .parse::<f64>()
            .ok()
            .filter(|f| f.is_finite() && *f > 0.0)
            .with_context(|| {
                format!("{name}:{ln}: `sample_rate_hz={v}` must be a positive number")
            })?;
        sample_rate_hz = Some(fs);
    }
    if reader.header.time.is_none() {
        bail!("{name}: `estimate` needs a time column (t_s, or --time-column)");
    }
    let (mut params, _) = a.source.resolve(&tires, &[])?;
    if let Some(p0) = a.p0_pa {
        params
            .set("p0", p0)
            .with_context(|| format!("--p0-pa {p0}"))?;
    }
    let mut cfg = EstimatorConfig::new(kind);
    cfg.modes = a.modes;
    cfg.load = a.load;
    cfg.gravity = gravity;
    if reader.header.p0.is_some() {
        // A TPMS column: tables over half to one and a half times the tire's p0.
        cfg.p0_range_pa = Some([0.5 * params.p0, 1.5 * params.p0]);
    }
    cfg.patch_modes = a
        .patch_modes
        .unwrap_or(flexring::modes::converged_modes(&params).0);
    let mut stream_cfg = StreamConfig::new(f64::NAN);
    stream_cfg.speed_kmh = a.speed_kmh;
    stream_cfg.min_speed_kmh = a.min_speed_kmh;
    stream_cfg.max_acceleration_mps2 = a.max_acceleration_mps2;
    let made = Made {
        params,
        cfg,
        stream: stream_cfg,
    };
    flexring_io::check_stdout()?;
    let mut out = Output::new(
        Box::new(std::io::stdout().lock()),
        a.format == DataFormat::Json,
    );
    if !out.json {
        writeln!(out.w, "{HEADER}")?;
    }
    let mut t_prev = f64::NAN;
    let mut pending: Vec<Sample> = Vec::with_capacity(FIRST_STEPS + 1);
    // The wheel angle: a `wheel_angle_rad` column, or a `speed_kmh` column integrated
    // (trapezoidal rule) [rad].
    let mut angle = WheelAngle::new(made.params.radius);
    // The stream, once started, and the time of its first sample.
    let mut stream: Option<(StreamEstimator, f64)> = None;
    // Lines that do not parse count as missing samples, flagged `parse_error` (the first
    // few are named on stderr).
    let (mut pushed, mut unreadable) = (0usize, 0usize);
    loop {
        let row = match reader.next_row() {
            Ok(Some(row)) => row,
            Ok(None) => break,
            Err(flexring_io::IoError::Record { line, message, .. }) => {
                unreadable += 1;
                if unreadable <= 10 {
                    eprintln!("{name}:{line}: {message}: counted as a missing sample");
                }
                out.unparsed.push_back(pushed);
                flexring_io::reader::Row {
                    line,
                    t_s: None,
                    phi_rad: None,
                    y: f64::NAN,
                    p0_pa: None,
                    wheel_angle_rad: None,
                    speed_kmh: None,
                }
            }
            Err(e) => return Err(e.into()),
        };
        pushed += 1;
        let t = row.t_s.unwrap_or(f64::NAN);
        if t.is_finite() && !t_prev.is_nan() && t <= t_prev {
            bail!("{name}:{}: the time must increase", row.line);
        }
        let wheel = match (row.wheel_angle_rad, row.speed_kmh) {
            (Some(a), _) => Some(a),
            (None, Some(v)) => angle.advance(flexring::kmh_to_mps(v), t - t_prev),
            (None, None) => None,
        };
        t_prev = t;
        let sample = Sample {
            t,
            y: row.y,
            p0: row.p0_pa,
            wheel,
        };
        match stream.as_mut() {
            Some((st, t0)) => {
                let t0 = *t0;
                push(st, &sample, &mut |r| out.revolution(t0, &r))?;
            }
            None => {
                pending.push(sample);
                if pending.len() > FIRST_STEPS {
                    stream = Some(start(&made, &pending, sample_rate_hz, &mut out)?);
                }
            }
        }
        out.result()?;
    }
    let (mut st, t0) = match stream {
        Some(started) => started,
        None if pending.len() >= 2 || sample_rate_hz.is_some() => {
            start(&made, &pending, sample_rate_hz, &mut out)?
        }
        None => bail!(
            "{name}: {} sample(s): too few for a revolution",
            pending.len()
        ),
    };
    st.finish(&mut |r| out.revolution(t0, &r));
    out.result()?;
    eprintln!("{}", out.summary(&name, unreadable));
    if out.revolutions == out.errors {
        bail!("{name}: no revolution estimated");
    }
    Ok(())
}

/// Rows read before the stream starts: the sample rate is the median of their steps.
const FIRST_STEPS: usize = 16;

/// What the header line makes: the estimator's set-up, waiting for the sample rate.
struct Made {
    params: flexring::Params,
    cfg: EstimatorConfig,
    stream: StreamConfig,
}

/// Starts the stream on the first rows: the sample rate given, or the median of their time
/// steps; pushes them. Returns the stream and the time of its first sample [s] (every
/// revolution's `t_s` is counted from it).
fn start(
    made: &Made,
    pending: &[Sample],
    sample_rate_hz: Option<f64>,
    out: &mut Output,
) -> Result<(StreamEstimator, f64)> {
    // The median time step of the first rows.
    let mut steps: Vec<f64> = pending
        .windows(2)
        .map(|w| w[1].t - w[0].t)
        .filter(|d| d.is_finite() && *d > 0.0)
        .collect();
    steps.sort_by(f64::total_cmp);
    let step = steps.get(steps.len() / 2).copied();
    let fs = match (sample_rate_hz, step) {
        (Some(fs), Some(dt)) if (fs * dt - 1.0).abs() > 0.01 => bail!(
            "a sample rate of {fs} Hz (--sample-rate-hz or the record's line), but the times \
             step by {dt:e} s ({:.6e} Hz): correct one of them",
            1.0 / dt
        ),
        (Some(fs), _) => fs,
        (None, Some(dt)) => 1.0 / dt,
        (None, None) => {
            bail!("the first rows' times do not give a sample rate: give --sample-rate-hz")
        }
    };
    let mut cfg = made.stream;
    cfg.sample_rate_hz = fs;
    let mut st = StreamEstimator::new(&made.params, made.cfg, cfg)?;
    let t0 = first_time(pending, fs);
    for p in pending {
        push(&mut st, p, &mut |r| out.revolution(t0, &r))?;
    }
    out.result()?;
    Ok((st, t0))
}

/// The time of the first sample: from the first row whose time parsed, less its index over
/// the sample rate.
fn first_time(pending: &[Sample], fs: f64) -> f64 {
    pending
        .iter()
        .enumerate()
        .find(|(_, p)| p.t.is_finite())
        .map_or(0.0, |(i, p)| p.t - i as f64 / fs)
}

/// One row for the stream.
struct Sample {
    t: f64,
    y: f64,
    p0: Option<f64>,
    wheel: Option<f64>,
}

/// Pushes one sample, with its pressure and wheel angle when the record has them.
fn push(st: &mut StreamEstimator, s: &Sample, out: &mut dyn FnMut(Revolution)) -> Result<()> {
    let p0 = s.p0.map(|p| [p]);
    let wheel = s.wheel.map(|a| [a]);
    st.push_with(
        &[s.y],
        p0.as_ref().map(|p| p.as_slice()),
        wheel.as_ref().map(|a| a.as_slice()),
        out,
    )?;
    Ok(())
}
