//! `flexring sweep`: a design of experiments, one row per case, into Parquet or CSV.

use crate::args::{SensorArg, SweepArgs, SweepFormat};
use anyhow::{Context, Result, bail};
use flexring_sweep::{Axis, Base, Cases, SweepOptions};
use flexring_sweep::{Sweep, Table};
use indicatif::{ProgressBar, ProgressStyle};
use std::io::Write;
use std::sync::atomic::Ordering;

impl SweepArgs {
    /// The sweep the arguments describe, with where its tire came from and its axes' text.
    fn sweep(&self) -> Result<(Sweep, String, Vec<String>)> {
        let (params, source) = self.source.load()?;
        let sets = self.source.sets()?;
        let (cases, axes_text) = match &self.cases {
            Some(path) => (
                flexring_io::read_cases(path)?,
                vec![format!("cases={path}")],
            ),
            None => {
                let axes = self
                    .grid
                    .iter()
                    .map(|g| Axis::parse(g).with_context(|| format!("--grid {g}")))
                    .collect::<Result<Vec<_>>>()?;
                (Cases::grid(axes)?, self.grid.clone())
            }
        };
        let options = SweepOptions {
            load: self.load,
            modes: self.modes,
            load_steps: self.load_steps,
            sensor_offset_m: self.sensor_offset_m,
            signal: self.signal.map(SensorArg::kind),
            features: self.features || self.signal.is_some(),
            sample_rate_hz: self.sample_rate_hz,
            curves_points: if self.curves { self.points } else { 0 },
        };
        // The options are checked once here (a worker refuses bad ones).
        flexring_sweep::SweepWorker::new(options)?;
        let base = Base {
            params,
            sets,
            fz_n: self.fz_n,
            slip: self.slip,
            speed_kmh: self.speed_kmh,
        };
        Ok((
            Sweep {
                cases,
                base,
                options,
            },
            source,
            axes_text,
        ))
    }
}

/// Counts the error rows of a table.
fn errors_in(t: &Table) -> usize {
    match t.column("error") {
        Some(flexring_sweep::Column::Str(v)) => v.iter().filter(|e| e.is_some()).count(),
        _ => 0,
    }
}

pub fn run(a: SweepArgs) -> Result<()> {
    let format = match (a.format, &a.out) {
        (Some(f), _) => f,
        (None, Some(p)) if p.extension().is_some_and(|e| e == "parquet") => SweepFormat::Parquet,
        (None, _) => SweepFormat::Csv,
    };
    if format == SweepFormat::Parquet && a.out.is_none() {
        bail!("--format parquet writes a file: give --out FILE.parquet");
    }
    let lists = a.signal.is_some() || a.curves;
    if format == SweepFormat::Csv && lists {
        bail!("--signal and --curves add list columns: write them with --format parquet");
    }
    #[cfg(not(feature = "parquet"))]
    if format == SweepFormat::Parquet {
        bail!("this build of flexring has no Parquet (the `parquet` feature)");
    }
    let (sweep, source, axes) = a.sweep()?;
    let n = sweep.cases.len();
    let mut plot = match &a.plot {
        Some(path) => Some(PlotData::new(&sweep, path, a.plot_x.as_deref(), &a.plot_y)?),
        None => None,
    };
    crate::distinct_outputs(&[a.out.as_deref(), a.plot.as_deref()])?;
    if sweep.rolls_undamped() {
        eprintln!("note: {}", flexring::config::UNDAMPED_NOTE);
    }
    let default = sweep.default_chunk()?;
    let chunk = a.chunk_size.map_or(default, |c| c as usize);
    let threads = a.threads.map(usize::from);
    let stop = flexring_io::interrupt_flag();
    let bar = ProgressBar::new(n as u64);
    bar.set_style(
        ProgressStyle::with_template(
            "{bar:40} {pos}/{len} cases, {rate}, {elapsed_precise} (eta {eta})",
        )
        .expect("static template")
        .with_key("rate", crate::progress::cases_per_second)
        .progress_chars("=> "),
    );
    let meta = sweep.metadata(&source, &axes);
    let started = std::time::Instant::now();
    let mut errors = 0;
    let progress = |d: usize| bar.set_position(d as u64);
    let mut seen = |t: &Table| {
        if let Some(p) = plot.as_mut() {
            p.add(t);
        }
        errors += errors_in(t);
    };
    let mut run = Run {
        sweep: &sweep,
        meta: &meta,
        chunk,
        threads,
        seen: &mut seen,
        progress: &progress,
    };
    let done = match (format, &a.out) {
        (SweepFormat::Csv, None) => {
            let stdout = std::io::stdout();
            let mut out = std::io::BufWriter::new(stdout.lock());
            let done = run.csv_into(&mut out, "<stdout>")?;
            out.flush()?;
            done
        }
        (SweepFormat::Csv, Some(path)) => {
            let mut result = Ok(0);
            let name = path.display().to_string();
            let written = flexring_io::write_atomically(path, |file| {
                let mut out = std::io::BufWriter::new(file);
                result = run.csv_into(&mut out, &name);
                match &result {
                    Ok(_) => out.flush(),
                    Err(_) => Err(std::io::Error::other("the sweep failed")),
                }
            });
            // The sweep's own error first (it says more), then the file's.
            let done = result?;
            written?;
            done
        }
        (SweepFormat::Parquet, Some(path)) => run.parquet(path)?,
        (SweepFormat::Parquet, None) => unreachable!("checked above"),
    };
    bar.finish_and_clear();
    if let (Some(p), Some(path)) = (plot, &a.plot) {
        flexring_plot::render(&p.figure(&source), path)?;
    }
    let secs = started.elapsed().as_secs_f64();
    let to = a
        .out
        .as_ref()
        .map_or("standard output".to_string(), |p| p.display().to_string());
    if stop.load(Ordering::Relaxed) {
        // Interrupted (SIGINT or SIGTERM): the output is finished, with the cases done; the
        // status says so even when every case was done.
        eprintln!(
            "interrupted: {done} of {n} cases ({errors} error rows) in {secs:.2} s; {to} holds them"
        );
        std::process::exit(flexring_io::interrupt::exit_code().unwrap_or(130));
    }
    eprintln!(
        "sweep: {done} cases ({errors} error rows) in {secs:.2} s, {:.0} cases/s, on {} threads -> {to}",
        done as f64 / secs.max(1e-9),
        threads.unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get())),
    );
    Ok(())
}

/// A sweep's run to a file: its description, chunks and threads, and what sees each chunk
/// (the plot, the error count) and the progress.
struct Run<'a> {
    sweep: &'a Sweep,
    meta: &'a [(String, String)],
    chunk: usize,
    threads: Option<usize>,
    seen: &'a mut dyn FnMut(&Table),
    progress: &'a dyn Fn(usize),
}

impl Run<'_> {
    /// Runs the sweep into `out` (called `name` in errors) as CSV: the description as
    /// `# key=value` lines, then a header and the rows, chunk by chunk. Returns the cases
    /// done.
    fn csv_into(&mut self, out: &mut impl Write, name: &str) -> Result<usize> {
        let io = |source| flexring_io::IoError::File {
            path: name.to_string(),
            action: "write",
            source,
        };
        for (k, v) in self.meta {
            writeln!(out, "# {k}={v}").map_err(io)?;
        }
        let (mut first, mut buf) = (true, Vec::new());
        let stop = flexring_io::interrupt_flag();
        let seen = &mut *self.seen;
        Ok(self.sweep.run(
            0..self.sweep.cases.len(),
            self.chunk,
            self.threads,
            Some(stop),
            |t| {
                seen(&t);
                buf.clear();
                flexring_io::table_to_csv(&t, first, &mut buf)?;
                first = false;
                out.write_all(&buf).map_err(io)
            },
            self.progress,
        )?)
    }

    /// Runs the sweep into the Parquet file `path`, atomically: one row group per chunk.
    #[cfg(feature = "parquet")]
    fn parquet(&mut self, path: &std::path::Path) -> Result<usize> {
        let stop = flexring_io::interrupt_flag();
        let (sweep, meta) = (self.sweep, self.meta);
        let seen = &mut *self.seen;
        let mut result = Ok(0);
        let written = flexring_io::write_atomically(path, |file| {
            // The writer is made at the first chunk, from its columns.
            let mut out = Some(std::io::BufWriter::new(file));
            let mut writer: Option<flexring_io::TableWriter<_>> = None;
            let mut io_error: Option<std::io::Error> = None;
            let fail = |e: std::io::Error| flexring_io::IoError::File {
                path: path.display().to_string(),
                action: "write",
                source: e,
            };
            result = sweep.run(
                0..sweep.cases.len(),
                self.chunk,
                self.threads,
                Some(stop),
                |t| {
                    seen(&t);
                    let w = match (writer.as_mut(), out.take()) {
                        (Some(w), _) => w,
                        (None, Some(o)) => {
                            writer.insert(flexring_io::TableWriter::new(o, &t, meta).map_err(fail)?)
                        }
                        (None, None) => {
                            return Err(fail(std::io::Error::other("the writer was lost")));
                        }
                    };
                    w.write(&t).map_err(|e| {
                        let msg = e.to_string();
                        io_error = Some(e);
                        fail(std::io::Error::other(msg))
                    })
                },
                self.progress,
            );
            if result.is_err() {
                return Err(io_error.unwrap_or_else(|| std::io::Error::other("the sweep failed")));
            }
            match (writer, out) {
                (Some(w), _) => w.close(),
                // Interrupted before the first chunk: an empty file with the columns.
                (None, Some(o)) => {
                    flexring_io::TableWriter::new(o, &sweep.empty_table(), meta)?.close()
                }
                (None, None) => Err(std::io::Error::other("the writer was lost")),
            }
        });
        let done = result?;
        written?;
        Ok(done)
    }

    #[cfg(not(feature = "parquet"))]
    fn parquet(&mut self, _: &std::path::Path) -> Result<usize> {
        bail!("this build of flexring has no Parquet (the `parquet` feature)")
    }
}

/// The curves of `--plot`: one output column against one axis, a curve per combination of
/// the other axes.
struct PlotData {
    x_key: String,
    y_key: String,
    /// The product of the lengths of the axes after the x axis, and the x axis' length.
    stride: usize,
    len: usize,
    labels: Vec<String>,
    curves: Vec<(Vec<f64>, Vec<f64>)>,
    /// The grid has a preset axis: the title names no one tire.
    presets: bool,
}

/// The most curves a plot shows.
const MAX_CURVES: usize = 12;

impl PlotData {
    fn new(sweep: &Sweep, path: &std::path::Path, x: Option<&str>, y: &str) -> Result<PlotData> {
        flexring_plot::check_path(path)?;
        let cases = &sweep.cases;
        if !cases.is_grid() {
            bail!("--plot needs a grid (--grid), not a case table");
        }
        let axes = cases.axes();
        let axis = match x {
            Some(k) => axes
                .iter()
                .position(|a| a.key.name() == k)
                .with_context(|| format!("--plot-x {k}: not one of the grid's axes"))?,
            None => axes
                .len()
                .checked_sub(1)
                .context("--plot needs at least one --grid axis")?,
        };
        if matches!(axes[axis].values, flexring_sweep::Values::Presets(_)) {
            bail!("--plot-x preset: the x axis must be a number");
        }
        if !sweep.columns().iter().any(|c| c == y) || y == "error" || y == "case" {
            bail!("--plot-y {y}: not one of the output's number columns");
        }
        let len = axes[axis].values.len();
        let stride: usize = axes[axis + 1..].iter().map(|a| a.values.len()).product();
        let groups = cases.len() / len;
        if groups > MAX_CURVES {
            bail!(
                "--plot: {groups} curves (one per combination of the other axes); at most \
                 {MAX_CURVES}: narrow the grid, or plot from the file"
            );
        }
        // A curve's label: the other axes' values at its first case.
        let labels = (0..groups)
            .map(|g| {
                let first = (g / stride) * stride * len + g % stride;
                axes.iter()
                    .enumerate()
                    .filter(|(i, _)| *i != axis)
                    .map(|(i, a)| {
                        let j = cases.value_index(i, first);
                        match &a.values {
                            flexring_sweep::Values::Numbers(v) => {
                                format!("{}={}", a.key.name(), flexring::error::Num(v[j]))
                            }
                            flexring_sweep::Values::Presets(p) => p[j].name().to_string(),
                        }
                    })
                    .collect::<Vec<_>>()
                    .join(" ")
            })
            .collect();
        Ok(PlotData {
            x_key: axes[axis].key.name().to_string(),
            y_key: y.to_string(),
            stride,
            len,
            labels,
            curves: vec![(Vec::new(), Vec::new()); groups],
            presets: axes
                .iter()
                .any(|a| matches!(a.values, flexring_sweep::Values::Presets(_))),
        })
    }

    /// Adds a chunk's points (error rows and missing values are left out).
    fn add(&mut self, t: &Table) {
        use flexring_sweep::Column;
        let value = |c: Option<&Column>, i: usize| match c {
            Some(Column::F64(v)) => Some(v[i]).filter(|x| x.is_finite()),
            Some(Column::I64(v)) => v[i].map(|x| x as f64),
            _ => None,
        };
        let (x, y) = (t.column(&self.x_key), t.column(&self.y_key));
        for i in 0..t.len() {
            let case = t.start + i;
            let g = (case / (self.stride * self.len)) * self.stride + case % self.stride;
            if let (Some(xv), Some(yv)) = (value(x, i), value(y, i)) {
                self.curves[g].0.push(xv);
                self.curves[g].1.push(yv);
            }
        }
    }

    fn figure(self, source: &str) -> flexring_plot::Figure {
        let series = self
            .curves
            .into_iter()
            .zip(self.labels)
            .enumerate()
            .map(|(i, ((x, y), label))| flexring_plot::Series {
                label,
                x,
                y,
                // Past the palette's six colours, the next six dashed: no two curves alike.
                color: i % flexring_plot::PALETTE.len(),
                style: if i < flexring_plot::PALETTE.len() {
                    flexring_plot::LineStyle::Solid
                } else {
                    flexring_plot::LineStyle::Dashed
                },
            })
            .collect();
        let source = if self.presets { "presets" } else { source };
        flexring_plot::Figure::new(
            format!(
                "flexring sweep, {source}: {} against {}",
                self.y_key, self.x_key
            ),
            vec![flexring_plot::Panel {
                x_label: with_unit(&self.x_key),
                y_label: with_unit(&self.y_key),
                series,
                equal_aspect: false,
            }],
        )
    }
}

/// An axis label: the column's name and its unit (`fz_n [N]`, `slip [1]`), from the one rule
/// of units ([`flexring::names::unit_of`]).
fn with_unit(name: &str) -> String {
    match flexring::names::unit_of(name) {
        Some(u) => format!("{name} [{u}]"),
        None => name.to_string(),
    }
}
