//! `flexring estimate`: one estimate per revolution of a long sensor record, from a file or
//! streamed on standard input.

use crate::{DataFormat, EstimateArgs};
use anyhow::{Context, Result, bail};
use flexring::inverse::estimate::{Estimate, EstimatorConfig, flags};
use flexring::inverse::stream::{Revolution, StreamConfig, StreamEstimator};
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

struct Output<'a> {
    w: Box<dyn Write + 'a>,
    json: bool,
    /// The first write error, kept until [`Output::result`] (the stream's callback cannot
    /// return it).
    error: Option<anyhow::Error>,
}

impl Output<'_> {
    /// Writes one revolution of the stream (times from `t0`, the first sample's `t_s`).
    fn revolution(&mut self, t0: f64, r: &Revolution) {
        if self.error.is_some() {
            return;
        }
        let mut r = r.clone();
        r.t_s += t0;
        let res = if self.json {
            // The core's one serialised form of a revolution.
            serde_json::to_string(&r)
                .map_err(anyhow::Error::from)
                .and_then(|l| Ok(writeln!(self.w, "{l}")?))
                .and_then(|()| Ok(self.w.flush()?))
        } else {
            self.csv_line(r.rev, r.t_s, &r.estimate)
        };
        if let Err(e) = res {
            self.error = Some(e);
        }
    }

    /// The first write error, if any.
    fn result(&mut self) -> Result<()> {
        self.error.take().map_or(Ok(()), Err)
    }

    /// One CSV line (the columns of [`HEADER`]).
    fn csv_line(&mut self, rev: usize, t: f64, e: &flexring::Result<Estimate>) -> Result<()> {
        match e {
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
            Err(e) => writeln!(
                self.w,
                "{rev},{t:.6},,,,,,,,,error: {}",
                e.to_string().replace(',', ";")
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
    // The columns of time, signal and pressure (if any).
    let mut header: Option<(usize, usize, Option<usize>)> = None;
    let mut tires: Vec<crate::TireLine> = vec![];
    let mut gravity = a.gravity;
    let mut t_prev = f64::NAN;
    let mut made: Option<Made> = None;
    let mut pending: Vec<(f64, f64, Option<f64>)> = Vec::with_capacity(FIRST_STEPS + 1);
    let mut stream: Option<StreamEstimator> = None;
    let mut sample_rate_hz = a.sample_rate_hz;
    let mut out = Output {
        w: Box::new(std::io::stdout().lock()),
        json: a.format == DataFormat::Json,
        error: None,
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
        let condition = l
            .strip_prefix('#')
            .and_then(|c| c.split_once('='))
            .map(|(k, v)| (k.trim(), v.trim()))
            .filter(|_| header.is_none());
        match condition {
            // The record says it was made with gravity (as `signal --gravity` writes).
            Some(("gravity", v)) => {
                gravity |= v
                    .parse::<bool>()
                    .with_context(|| format!("{name}:{ln}: `gravity={v}` must be true or false"))?;
            }
            // The rate it was sampled at (as `signal` writes), unless --sample-rate-hz.
            Some(("sample_rate_hz", v)) if sample_rate_hz.is_none() => {
                let fs: f64 = v
                    .parse()
                    .ok()
                    .filter(|f: &f64| f.is_finite() && *f > 0.0)
                    .with_context(|| {
                        format!("{name}:{ln}: `sample_rate_hz={v}` must be a positive number")
                    })?;
                sample_rate_hz = Some(fs);
            }
            _ => {}
        }
        if l.is_empty() || l.starts_with('#') {
            continue;
        }
        let Some((t_col, y_col, p_col)) = header else {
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
            let p_col = cols.iter().position(|c| *c == "p0_pa");
            header = Some((t_col, y_col, p_col));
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
            if p_col.is_some() {
                // A TPMS column: tables over half to one and a half times the tire's p0.
                cfg.p0_range_pa = Some([0.5 * params.p0, 1.5 * params.p0]);
            }
            cfg.patch_modes = a
                .patch_modes
                .unwrap_or(flexring::modes::converged_modes(&params).0);
            let mut stream = StreamConfig::new(f64::NAN);
            stream.speed_kmh = a.speed_kmh;
            stream.min_speed_kmh = a.min_speed_kmh;
            stream.max_acceleration_mps2 = a.max_acceleration_mps2;
            made = Some(Made {
                params,
                cfg,
                stream,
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
        let p0 = p_col.map(parse).transpose()?;
        if !t_prev.is_nan() && t <= t_prev {
            bail!("{name}:{ln}: `t_s` must increase");
        }
        t_prev = t;
        match stream.as_mut() {
            Some(st) => {
                let t0 = pending[0].0;
                push(st, y, p0, &mut |r| out.revolution(t0, &r))?;
            }
            None => {
                pending.push((t, y, p0));
                if pending.len() > FIRST_STEPS
                    && let Some(m) = &made
                {
                    stream = Some(start(m, &pending, sample_rate_hz, &mut out)?);
                }
            }
        }
        out.result()?;
    }
    let Some(made) = made else {
        bail!("{name}: empty input: no header line");
    };
    let mut st = match stream {
        Some(st) => st,
        None if pending.len() >= 2 || sample_rate_hz.is_some() => {
            start(&made, &pending, sample_rate_hz, &mut out)?
        }
        None => bail!(
            "{name}: {} sample(s): too few for a revolution",
            pending.len()
        ),
    };
    let t0 = pending.first().map_or(0.0, |p| p.0);
    st.finish(&mut |r| out.revolution(t0, &r));
    out.result()?;
    if st.revolutions() == 0 {
        eprintln!("{name}: no complete revolution found");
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
/// steps; pushes them.
fn start(
    made: &Made,
    pending: &[(f64, f64, Option<f64>)],
    sample_rate_hz: Option<f64>,
    out: &mut Output,
) -> Result<StreamEstimator> {
    let fs = match sample_rate_hz {
        Some(fs) => fs,
        None => {
            let mut steps: Vec<f64> = pending.windows(2).map(|w| w[1].0 - w[0].0).collect();
            steps.sort_by(f64::total_cmp);
            1.0 / steps[steps.len() / 2]
        }
    };
    let mut cfg = made.stream;
    cfg.sample_rate_hz = fs;
    let mut st = StreamEstimator::new(&made.params, made.cfg, cfg)?;
    let t0 = pending.first().map_or(0.0, |p| p.0);
    for &(_, y, p0) in pending {
        push(&mut st, y, p0, &mut |r| out.revolution(t0, &r))?;
    }
    out.result()?;
    Ok(st)
}

/// Pushes one sample, with its pressure when the record has a `p0_pa` column.
fn push(
    st: &mut StreamEstimator,
    y: f64,
    p0: Option<f64>,
    out: &mut dyn FnMut(Revolution),
) -> Result<()> {
    match p0 {
        Some(p) => st.push_with_pressure(&[y], &[p], out)?,
        None => st.push(&[y], out),
    }
    Ok(())
}
