//! `flexring estimate`: one estimate per revolution of a long sensor record, from a file or
//! streamed on standard input.

use crate::args::{DataFormat, EstimateArgs};
use anyhow::{Context, Result, bail};
use flexring::inverse::clock::{MAX_GAP_S, SampleClock, Slot};
use flexring::inverse::estimate::{EstimatorConfig, flags};
use flexring::inverse::lateral::LateralChannel;
use flexring::inverse::stream::{
    Revolution, SavedTrack, StreamConfig, StreamEstimator, TrackSpec, WheelAngle,
};
use std::io::Write;

fn flag_text(f: u32) -> String {
    let set: Vec<&str> = flags::names(f).collect();
    if set.is_empty() {
        "ok".into()
    } else {
        set.join("|")
    }
}

use crate::tables::ESTIMATE_HEADER as HEADER;

struct Output<'a> {
    w: Box<dyn Write + 'a>,
    json: bool,
    /// The first write error, kept until [`Output::result`] (the stream's callback cannot
    /// return it).
    error: Option<anyhow::Error>,
    /// Stream indices where a line did not parse or a row was dropped by the clock (not
    /// yet reported).
    unparsed: std::collections::VecDeque<usize>,
    /// Gaps longer than the clock fills: from which stream index, how many seconds are not
    /// made as samples (added to the later revolutions' times).
    skipped: Vec<(usize, f64)>,
    /// Revolutions written, those estimated without a flag, and each flag's count.
    revolutions: usize,
    ok: usize,
    errors: usize,
    by_flag: Vec<(u32, usize)>,
    /// The figure's data (`--plot`).
    history: Option<crate::estimate_plot::History>,
    /// The stream has a lateral channel (its CSV columns follow).
    lateral: bool,
}

impl Output<'_> {
    fn new<'a>(w: Box<dyn Write + 'a>, json: bool) -> Output<'a> {
        Output {
            w,
            json,
            error: None,
            unparsed: std::collections::VecDeque::new(),
            skipped: Vec::new(),
            revolutions: 0,
            ok: 0,
            errors: 0,
            by_flag: flags::NAMES.iter().map(|(b, _)| (*b, 0)).collect(),
            history: None,
            lateral: false,
        }
    }

    /// Writes one revolution of the stream (times from `t0`, the first sample's `t_s`),
    /// with the `parse_error` flag when one of its lines did not parse or its clock dropped
    /// a row.
    fn revolution(&mut self, t0: f64, r: &Revolution) {
        if self.error.is_some() {
            return;
        }
        let mut r = r.clone();
        r.t_s += t0
            + self
                .skipped
                .iter()
                .filter(|(from, _)| *from <= r.first_sample)
                .map(|(_, s)| s)
                .sum::<f64>();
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
        if let Some(h) = &mut self.history {
            h.push(&r);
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

    /// One CSV line (the columns of [`HEADER`], then the tracked keys' when the stream
    /// tracks).
    fn csv_line(&mut self, r: &Revolution) -> Result<()> {
        let (rev, t) = (r.rev, r.t_s);
        let mut track = String::new();
        if let Some(v) = &r.track {
            for k in 0..v.n {
                track.push_str(&format!(",{:e},{:e}", v.values[k], v.std_errors[k]));
            }
        }
        match &r.lateral {
            // A patch that slides whole: the slip angle empty (not identified).
            Some(Ok(l)) => track.push_str(&format!(
                ",{},{},{:.3},{:.3},{:.4},",
                l.slip_angle_rad
                    .map_or(String::new(), |a| format!("{a:.7}")),
                l.slip_angle_se_rad
                    .map_or(String::new(), |a| format!("{a:.3e}")),
                l.fy_n,
                l.fy_se_n,
                l.mz_nm
            )),
            Some(Err(e)) => {
                track.push_str(&format!(",,,,,,\"{}\"", e.to_string().replace('"', "\"\"")))
            }
            // A stream with a lateral channel, a revolution without an in-plane estimate.
            None if self.lateral => track.push_str(",,,,,,"),
            None => {}
        }
        match &r.estimate {
            Ok(e) => writeln!(
                self.w,
                "{rev},{t:.6},{:.3},{:.3},{:.3},{:.3},{},{:.6},{:.7},{:.6e},{},{track}",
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
            // No estimate: the flags cell keeps to flag names (the faults of the
            // revolution, empty when none), the message goes in its own quoted cell.
            Err(e) => writeln!(
                self.w,
                "{rev},{t:.6},,,,,,,,,{},\"{}\"{track}",
                flags::names(r.faults).collect::<Vec<_>>().join("|"),
                e.to_string().replace('"', "\"\"")
            )?,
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
    let tires: Vec<crate::tire::TireLine> =
        crate::tire::TireLine::of(&reader)?.into_iter().collect();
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
    cfg.load = match a.load {
        Some(l) => l,
        None => crate::tire::record_load(&reader)?.unwrap_or_default(),
    };
    cfg.gravity = gravity;
    if reader.header.p0.is_some() {
        // A TPMS column: tables over half to one and a half times the tire's p0.
        cfg.p0_range_pa = Some(flexring::config::pressure_range_pa(params.p0));
    }
    cfg.patch_modes = a.patch_modes.unwrap_or(flexring::config::MODES_CONVERGED);
    let mut stream_cfg = StreamConfig::new(f64::NAN);
    stream_cfg.speed_kmh = a.speed_kmh;
    stream_cfg.min_speed_kmh = a.min_speed_kmh;
    stream_cfg.max_acceleration_mps2 = a.max_acceleration_mps2;
    let track = track_spec(&a)?;
    let lateral = lateral_channel(&a, &reader, &params)?;
    let made = Made {
        params,
        cfg,
        stream: stream_cfg,
        track,
        lateral,
    };
    flexring_io::check_stdout()?;
    let mut out = Output::new(
        Box::new(std::io::stdout().lock()),
        a.format == DataFormat::Json,
    );
    if let Some(path) = &a.plot {
        flexring_plot::check_path(path)?;
        out.history = Some(Default::default());
    }
    out.lateral = made.lateral.is_some();
    if !out.json {
        let mut header = HEADER.to_string();
        if let Some(t) = &made.track {
            for k in &t.keys {
                header.push_str(&format!(",track_{k},track_{k}_se"));
            }
        }
        if out.lateral {
            header.push(',');
            header.push_str(crate::tables::ESTIMATE_LATERAL_HEADER);
        }
        writeln!(out.w, "{header}")?;
    }
    // Rows wait until the clock is known: the first FIRST_ROWS rows with a time.
    let mut pending: Vec<Pending> = Vec::with_capacity(FIRST_ROWS + 1);
    let mut feed: Option<Feed> = None;
    let mut wheel = WheelAngle::new(made.params.radius);
    let mut t_prev = f64::NAN;
    // Lines that do not parse are skipped; the revolution where they were is flagged
    // `parse_error` (the first few are named on stderr).
    let mut unreadable = 0usize;
    // A long run into a file shows how far it is on the terminal.
    let busy = crate::progress::spinner(
        format!("{name}: estimating"),
        crate::progress::stdout_redirected(),
    );
    let mut rows = 0u64;
    loop {
        rows += 1;
        if rows.is_multiple_of(65_536) {
            busy.set_message(format!(
                "{name}: {rows} rows, {} revolutions",
                out.revolutions
            ));
        }
        let item = match reader.next_row() {
            Ok(Some(row)) => {
                let t = row.t_s.unwrap_or(f64::NAN);
                // The wheel angle: a `wheel_angle_rad` column, or a `speed_kmh` column
                // integrated (trapezoidal rule) [rad].
                let angle = match (row.wheel_angle_rad, row.speed_kmh) {
                    (Some(a), _) => Some(a),
                    (None, Some(v)) if t > t_prev || t_prev.is_nan() => {
                        wheel.advance(flexring::kmh_to_mps(v), t - t_prev)
                    }
                    _ => None,
                };
                if t.is_finite() && (t > t_prev || t_prev.is_nan()) {
                    t_prev = t;
                }
                Pending::Row(Sample {
                    t,
                    y: row.y,
                    p0: row.p0_pa,
                    wheel: angle,
                    lateral: row.lateral,
                })
            }
            Ok(None) => break,
            Err(flexring_io::IoError::Record { line, message, .. }) => {
                unreadable += 1;
                if unreadable <= 10 {
                    eprintln!(
                        "{name}:{line}: {message}: skipped, its revolution flagged parse_error"
                    );
                }
                Pending::Unparsed
            }
            Err(e) => return Err(e.into()),
        };
        match feed.as_mut() {
            Some(f) => f.take(item, &mut out)?,
            None => {
                pending.push(item);
                let timed = pending
                    .iter()
                    .filter(|p| matches!(p, Pending::Row(s) if s.t.is_finite()))
                    .count();
                if timed >= FIRST_ROWS {
                    let rows = std::mem::take(&mut pending);
                    feed = Some(Feed::start(&made, rows, sample_rate_hz, &mut out)?);
                }
            }
        }
        out.result()?;
    }
    let f = match feed {
        Some(started) => started,
        None => {
            let n = pending.len();
            Feed::start(&made, pending, sample_rate_hz, &mut out)
                .with_context(|| format!("{name}: {n} row(s): too few for a revolution"))?
        }
    };
    let (fallbacks, learned) = f.finish(&mut out)?;
    busy.finish_and_clear();
    eprintln!("{}", out.summary(&name, unreadable));
    if let Some((state, values)) = learned {
        let text: Vec<String> = (0..values.n)
            .map(|k| {
                format!(
                    "{} = {:.6e} ± {:.2e}",
                    values.keys[k], values.values[k], values.std_errors[k]
                )
            })
            .collect();
        eprintln!("{name}: tracked {}", text.join(", "));
        if let Some(path) = &a.track_state {
            flexring_io::write_output(Some(path), &serde_json::to_string_pretty(&state)?)?;
        }
    }
    if fallbacks > 0 {
        eprintln!(
            "{name}: the wheel angle (its `wheel_angle_rad` column, or the `speed_kmh` column \
             integrated) is missing, constant or decreasing around {fallbacks} revolution(s): \
             they took their angle from the patch passages"
        );
    }
    if out.revolutions == out.errors {
        bail!("{name}: no revolution estimated");
    }
    if let (Some(path), Some(h)) = (&a.plot, &out.history) {
        let fig = h.figure(&name);
        flexring_plot::validate(&fig, path)?;
        flexring_plot::render(&fig, path)?;
    }
    Ok(())
}

/// Rows read before the stream starts: the record's clock is fitted to them
/// ([`SampleClock::fit`]).
const FIRST_ROWS: usize = 256;

/// What the header line makes: the estimator's set-up, waiting for the sample rate.
struct Made {
    params: flexring::Params,
    cfg: EstimatorConfig,
    stream: StreamConfig,
    track: Option<TrackSpec>,
    /// The record's lateral channel, when it has one.
    lateral: Option<LateralChannel>,
}

/// The record's lateral channel: `strain_diff` beside a strain (its gauges' offset from
/// --sensor-offset-lat-m or the record's line), `a_y_mps2` beside an acceleration (on the
/// inner liner); None without one.
fn lateral_channel(
    a: &EstimateArgs,
    reader: &flexring_io::reader::RecordReader<impl std::io::BufRead>,
    params: &flexring::Params,
) -> Result<Option<LateralChannel>> {
    let name = reader.name();
    let Some(column) = reader.header.lateral else {
        if let Some(m) = a.sensor_offset_lat_m {
            bail!(
                "--sensor-offset-lat-m {m}: {name} has no lateral column (strain_diff beside a \
                 strain, a_y_mps2 beside an acceleration)"
            );
        }
        return Ok(None);
    };
    let kind = reader.header.kind;
    let y_lat = match (
        kind,
        a.sensor_offset_lat_m,
        reader.condition("sensor_offset_lat_m"),
    ) {
        (flexring::sensor::SensorKind::Strain, None, Some((v, ln))) => {
            Some(v.parse::<f64>().ok().with_context(|| {
                format!("{name}:{ln}: `sensor_offset_lat_m={v}` must be a number [m]")
            })?)
        }
        (flexring::sensor::SensorKind::Strain, None, None) => bail!(
            "{name}: the column `{}` needs its gauges' lateral offset: give \
             --sensor-offset-lat-m M",
            reader.header.columns[column].trim()
        ),
        (_, m, _) => m,
    };
    // The rule of the channel beside the sensor is the core's.
    let channel = LateralChannel::beside(kind, params, y_lat).with_context(|| match y_lat {
        Some(m) => format!("--sensor-offset-lat-m {m} ({name})"),
        None => format!("{name}'s lateral column"),
    })?;
    Ok(Some(channel))
}

/// The keys to track (`--track`), with the memory and the saved state to start from
/// (`--track-state`, when the file exists); None without --track.
fn track_spec(a: &EstimateArgs) -> Result<Option<TrackSpec>> {
    if a.track.is_empty() {
        return Ok(None);
    }
    let keys = flexring::inverse::stream::track_keys(&a.track.join(","))
        .with_context(|| format!("--track {}", a.track.join(",")))?;
    let config = flexring::inverse::track::TrackConfig {
        memory_revs: a.track_memory_revs,
        ..Default::default()
    };
    let state = match &a.track_state {
        Some(path) if path.symlink_metadata().is_ok() => {
            let text = flexring_io::read_text_at_most(path, 1 << 20)?;
            let saved: SavedTrack = serde_json::from_str(&text).with_context(|| {
                format!(
                    "--track-state {}: not a saved tracker state",
                    path.display()
                )
            })?;
            Some(saved)
        }
        _ => None,
    };
    Ok(Some(TrackSpec {
        keys,
        config,
        state,
    }))
}

/// A row as read: a sample, or a line that did not parse.
enum Pending {
    Row(Sample),
    Unparsed,
}

/// The stream and the record's clock that places rows in it.
struct Feed {
    stream: StreamEstimator,
    clock: SampleClock,
    /// The row read last, held until the next one is read (the clock looks one row ahead).
    held: Option<Pending>,
    /// Slots of the clock not made as samples (gaps longer than [`MAX_GAP_S`]): a stream
    /// index is the clock's index less this.
    lag: usize,
}

impl Feed {
    /// Starts on the first rows: the clock (the rate given, or fitted to their times; a
    /// given rate must agree with the times unless the clock is coarser than the samples),
    /// the stream, and the rows pushed.
    fn start(
        made: &Made,
        pending: Vec<Pending>,
        sample_rate_hz: Option<f64>,
        out: &mut Output,
    ) -> Result<Feed> {
        let times: Vec<f64> = pending
            .iter()
            .filter_map(|p| match p {
                Pending::Row(s) => Some(s.t),
                Pending::Unparsed => None,
            })
            .collect();
        let fitted = SampleClock::fit(&times, None).ok();
        let clock = match (sample_rate_hz, fitted) {
            (Some(fs), Some(c)) => {
                let quantised = c.resolution_s() > 0.0;
                let ratio = c.sample_rate_hz() / fs;
                if !quantised && (ratio - 1.0).abs() > 0.01 {
                    bail!(
                        "a sample rate of {fs} Hz (--sample-rate-hz or the record's line), but \
                         the times step by {:e} s ({:.6e} Hz): correct one of them",
                        1.0 / c.sample_rate_hz(),
                        c.sample_rate_hz()
                    );
                }
                SampleClock::fit(&times, Some(fs))?
            }
            (Some(fs), None) => SampleClock::fit(&times, Some(fs))?,
            (None, Some(c)) if c.resolution_s() > 0.0 => bail!(
                "the times repeat: they are rounded to {:.3e} s, coarser than the samples; \
                 give --sample-rate-hz",
                c.resolution_s()
            ),
            (None, Some(c)) => c,
            (None, None) => {
                bail!("the first rows' times do not give a sample rate: give --sample-rate-hz")
            }
        };
        let mut cfg = made.stream;
        cfg.sample_rate_hz = clock.sample_rate_hz();
        let mut stream = match &made.track {
            Some(spec) => StreamEstimator::with_tracking(&made.params, made.cfg, cfg, spec)
                .with_context(|| "--track")?,
            None => StreamEstimator::new(&made.params, made.cfg, cfg)?,
        };
        if let Some(ch) = made.lateral {
            stream = stream.with_lateral(ch)?;
        }
        let mut feed = Feed {
            stream,
            clock,
            held: None,
            lag: 0,
        };
        for p in pending {
            feed.take(p, out)?;
        }
        out.result()?;
        Ok(feed)
    }

    /// Takes the next row: the one held before is placed now that its follower is known.
    fn take(&mut self, p: Pending, out: &mut Output) -> Result<()> {
        let following = match &p {
            Pending::Row(s) if s.t.is_finite() => Some(s.t),
            _ => None,
        };
        match self.held.replace(p) {
            Some(held) => self.place(held, following, out),
            None => Ok(()),
        }
    }

    /// Places the last row held, and finishes the stream; returns how many revolutions could
    /// not use the record's wheel angle (or speed) and took their angle from the passages,
    /// and what the tracker learned (when the stream tracks).
    fn finish(
        mut self,
        out: &mut Output,
    ) -> Result<(
        usize,
        Option<(SavedTrack, flexring::inverse::stream::TrackValues)>,
    )> {
        if let Some(held) = self.held.take() {
            self.place(held, None, out)?;
        }
        let t0 = self.clock.t0();
        self.stream.finish(&mut |r| out.revolution(t0, &r));
        out.result()?;
        let learned = self.stream.track_state().zip(self.stream.track_values());
        Ok((self.stream.angle_fallbacks(), learned))
    }

    /// The stream index of the clock's next slot.
    fn index(&self) -> usize {
        self.clock.next_index() - self.lag
    }

    /// Places one row on the clock (its follower's time `following`) and pushes it, after
    /// the missing samples of a gap; a row the clock drops or retimes, or a line that did
    /// not parse, flags the revolution where it was `parse_error`.
    fn place(&mut self, p: Pending, following: Option<f64>, out: &mut Output) -> Result<()> {
        let s = match p {
            Pending::Row(s) => s,
            Pending::Unparsed => {
                out.unparsed.push_back(self.index());
                return Ok(());
            }
        };
        let t0 = self.clock.t0();
        let missing = match self.clock.place(s.t, following) {
            Slot::Next => 0,
            Slot::AfterGap { missing } => missing,
            Slot::Restart { missing } => {
                // Longer than MAX_GAP_S: that much of it is missing samples, the rest is
                // not made (the revolutions after it keep the record's clock).
                let fs = self.clock.sample_rate_hz();
                let made = missing.min((MAX_GAP_S * fs) as usize);
                self.lag += missing - made;
                out.skipped
                    .push((self.index() - 1, (missing - made) as f64 / fs));
                made
            }
            Slot::Dropped => {
                out.unparsed.push_back(self.index());
                return Ok(());
            }
            Slot::Retimed => {
                out.unparsed.push_back(self.index() - 1);
                0
            }
        };
        let gap = Sample {
            t: f64::NAN,
            y: f64::NAN,
            p0: None,
            wheel: None,
            lateral: Some(f64::NAN),
        };
        for _ in 0..missing {
            push(&mut self.stream, &gap, &mut |r| out.revolution(t0, &r))?;
        }
        push(&mut self.stream, &s, &mut |r| out.revolution(t0, &r))
    }
}

/// One row for the stream.
struct Sample {
    t: f64,
    y: f64,
    p0: Option<f64>,
    wheel: Option<f64>,
    /// The lateral channel (None: the record has none).
    lateral: Option<f64>,
}

/// Pushes one sample, with its pressure, wheel angle and lateral channel when the record has
/// them.
fn push(st: &mut StreamEstimator, s: &Sample, out: &mut dyn FnMut(Revolution)) -> Result<()> {
    let p0 = s.p0.map(|p| [p]);
    let wheel = s.wheel.map(|a| [a]);
    let (p0, wheel) = (
        p0.as_ref().map(|p| p.as_slice()),
        wheel.as_ref().map(|a| a.as_slice()),
    );
    match s.lateral {
        Some(l) if st.has_lateral() => st.push_with_lateral(&[s.y], &[l], p0, wheel, out)?,
        _ => st.push_with(&[s.y], p0, wheel, out)?,
    }
    Ok(())
}
