//! Sweeps at scale: the cases of a [`Cases`] solved in parallel (rayon, one
//! [`SweepWorker`] per thread) chunk by chunk into column [`Table`]s, written as CSV or
//! Parquet (one row group per chunk) by `flexring sweep`, or handed to Python.
//!
//! The rows do not depend on the number of threads: the cases are cut into blocks of
//! [`WARM_BLOCK`] aligned on the case index, each block runs in order on one worker from a
//! cold start, and the blocks are put back in order.

use crate::{
    Base, Cases, Column, FEATURE_COLUMNS, LATERAL_COLUMNS, MAX_LIST_VALUES, ROW_COLUMNS, Result,
    SweepCase, SweepError, SweepKey, SweepOptions, SweepRow, SweepWorker, Table, Values,
    WARM_BLOCK,
};
use rayon::prelude::*;
use std::ops::Range;
use std::sync::Mutex;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

/// The longest time between two progress reports of [`Sweep::run`] (a bar that moves at
/// least five times a second).
pub const PROGRESS_EVERY: std::time::Duration = std::time::Duration::from_millis(100);

/// A sweep: its cases, what they take from outside their axes, and what to compute.
#[derive(Debug, Clone)]
pub struct Sweep {
    /// The cases.
    pub cases: Cases,
    /// The base tire and load case.
    pub base: Base,
    /// What to compute.
    pub options: SweepOptions,
}

/// What one block of cases gave.
struct Block {
    cases: Vec<SweepCase>,
    rows: Vec<std::result::Result<SweepRow, String>>,
    signal: [Vec<f64>; 2],
    signal_len: Vec<usize>,
    curves: [Vec<f64>; 3],
}

impl Sweep {
    /// Whether the cases have a slip angle (a `slip_angle_rad` axis): the lateral brush runs.
    fn lateral(&self) -> bool {
        self.cases
            .axes()
            .iter()
            .any(|a| a.key == SweepKey::SlipAngleRad)
    }

    /// The names of the output columns, in order: `case` (the index), `preset` (if an axis),
    /// the parameter axes' keys, [`ROW_COLUMNS`], with a `slip_angle_rad` axis
    /// [`LATERAL_COLUMNS`], with features [`FEATURE_COLUMNS`], with a
    /// signal `signal_` and its channels' columns (`signal_strain`, `signal_dz_m`,
    /// `signal_a_r_mps2` and `signal_a_t_mps2`), with curves `curve_w_m`, `curve_v_m`,
    /// `curve_strain`, and last `error`.
    pub fn columns(&self) -> Vec<String> {
        let mut c = vec!["case".to_string()];
        for a in self.cases.axes() {
            if matches!(a.key, SweepKey::Preset | SweepKey::Param(_)) {
                c.push(a.key.name().to_string());
            }
        }
        c.extend(ROW_COLUMNS.iter().map(|s| s.to_string()));
        if self.lateral() {
            c.extend(LATERAL_COLUMNS.iter().map(|s| s.to_string()));
        }
        if self.options.features {
            c.extend(FEATURE_COLUMNS.iter().map(|s| s.to_string()));
        }
        if let Some(kind) = self.options.signal {
            for ch in kind.channels() {
                c.push(format!("signal_{}", ch.column));
            }
        }
        if self.options.curves_points > 0 {
            c.extend(["curve_w_m", "curve_v_m", "curve_strain"].map(String::from));
        }
        c.push("error".to_string());
        c
    }

    fn run_block(&self, worker: &mut SweepWorker, range: Range<usize>) -> Block {
        let n = range.len();
        let mut b = Block {
            cases: Vec::with_capacity(n),
            rows: Vec::with_capacity(n),
            signal: [Vec::new(), Vec::new()],
            signal_len: Vec::with_capacity(n),
            curves: [Vec::new(), Vec::new(), Vec::new()],
        };
        worker.reset();
        for i in range {
            let (case, row) = match self.cases.case(i, &self.base) {
                Ok(case) => (
                    case,
                    worker.run_indexed(i, &case).map_err(|e| e.to_string()),
                ),
                Err(e) => (
                    SweepCase {
                        params: self.base.params,
                        fz_n: self.base.fz_n,
                        slip: self.base.slip,
                        fx_n: None,
                        speed_kmh: self.base.speed_kmh,
                        slip_angle_rad: None,
                    },
                    Err(e.to_string()),
                ),
            };
            let ok = row.is_ok();
            b.cases.push(case);
            b.rows.push(row);
            let s = if ok { worker.signal() } else { &[] };
            b.signal_len.push(s.len());
            b.signal[0].extend_from_slice(s);
            if ok {
                b.signal[1].extend_from_slice(worker.signal_tangential());
            }
            if self.options.curves_points > 0 {
                let (w, v, e) = worker.curves();
                let m = self.options.curves_points;
                for (k, c) in [w, v, e].into_iter().enumerate() {
                    if ok {
                        b.curves[k].extend_from_slice(c);
                    } else {
                        b.curves[k].extend(std::iter::repeat_n(f64::NAN, m));
                    }
                }
            }
        }
        b
    }

    fn table(&self, start: usize, blocks: Vec<Block>) -> Table {
        let names = self.columns();
        let n: usize = blocks.iter().map(|b| b.rows.len()).sum();
        let mut cols: Vec<Column> = Vec::with_capacity(names.len());
        cols.push(Column::I64(
            (start..start + n).map(|i| Some(i as i64)).collect(),
        ));
        let cases = || blocks.iter().flat_map(|b| b.cases.iter());
        let rows = || blocks.iter().flat_map(|b| b.rows.iter());
        for (ai, a) in self.cases.axes().iter().enumerate() {
            match a.key {
                SweepKey::Preset => {
                    let Values::Presets(p) = &a.values else {
                        continue;
                    };
                    cols.push(Column::Str(
                        (start..start + n)
                            .map(|i| Some(p[self.cases.value_index(ai, i)].name().to_string()))
                            .collect(),
                    ));
                }
                SweepKey::Param(k) => cols.push(Column::F64(
                    cases()
                        .map(|c| c.params.get(k).unwrap_or(f64::NAN))
                        .collect(),
                )),
                _ => {}
            }
        }
        // The row's columns; an error row keeps its inputs (load, slip or force, speed).
        for (j, name) in ROW_COLUMNS.iter().enumerate() {
            let integer = matches!(*name, "modes" | "load_steps");
            let value = |c: &SweepCase, r: &std::result::Result<SweepRow, String>| match r {
                Ok(row) => row.values()[j],
                Err(_) => match *name {
                    "fz_n" => c.fz_n,
                    "slip" if c.fx_n.is_none() => c.slip,
                    "fx_n" => c.fx_n.unwrap_or(f64::NAN),
                    "speed_kmh" => c.speed_kmh,
                    _ => f64::NAN,
                },
            };
            let it = cases().zip(rows()).map(|(c, r)| value(c, r));
            cols.push(if integer {
                Column::I64(it.map(|v| v.is_finite().then_some(v as i64)).collect())
            } else {
                Column::F64(it.collect())
            });
        }
        if self.lateral() {
            for j in 0..LATERAL_COLUMNS.len() {
                // An error row keeps its slip angle.
                let value = |c: &SweepCase, r: &std::result::Result<SweepRow, String>| match r {
                    Ok(row) => row.lateral_values()[j],
                    Err(_) if j == 0 => c.slip_angle_rad.unwrap_or(f64::NAN),
                    Err(_) => f64::NAN,
                };
                cols.push(Column::F64(
                    cases().zip(rows()).map(|(c, r)| value(c, r)).collect(),
                ));
            }
        }
        if self.options.features {
            for j in 0..FEATURE_COLUMNS.len() {
                cols.push(Column::F64(
                    rows()
                        .map(|r| match r {
                            Ok(row) => row.feature_values()[j].unwrap_or(f64::NAN),
                            Err(_) => f64::NAN,
                        })
                        .collect(),
                ));
            }
        }
        if let Some(kind) = self.options.signal {
            let lens: Vec<usize> = blocks
                .iter()
                .flat_map(|b| b.signal_len.iter().copied())
                .collect();
            let offsets: Vec<usize> = std::iter::once(0)
                .chain(lens.iter().scan(0, |acc, l| {
                    *acc += l;
                    Some(*acc)
                }))
                .collect();
            for k in 0..kind.channels().len() {
                let values: Vec<f64> = blocks
                    .iter()
                    .flat_map(|b| b.signal[k].iter().copied())
                    .collect();
                cols.push(Column::List {
                    offsets: offsets.clone(),
                    values,
                });
            }
        }
        if self.options.curves_points > 0 {
            let m = self.options.curves_points;
            for k in 0..3 {
                cols.push(Column::List {
                    offsets: (0..=n).map(|i| i * m).collect(),
                    values: blocks
                        .iter()
                        .flat_map(|b| b.curves[k].iter().copied())
                        .collect(),
                });
            }
        }
        cols.push(Column::Str(
            rows().map(|r| r.as_ref().err().cloned()).collect(),
        ));
        Table {
            start,
            columns: names.into_iter().zip(cols).collect(),
        }
    }

    /// Solves the cases `range` on `threads` threads (all cores when `None`), `chunk` cases
    /// at a time (rounded up to a multiple of [`WARM_BLOCK`], so that the rows do not depend
    /// on it), handing each chunk's
    /// table to `sink` in order and the cases done so far to `progress` (at least every
    /// [`PROGRESS_EVERY`], within a chunk too, and after each chunk). Stops after the
    /// chunk in progress when `stop` becomes true. Returns the cases done.
    pub fn run<E: From<SweepError>>(
        &self,
        range: Range<usize>,
        chunk: usize,
        threads: Option<usize>,
        stop: Option<&AtomicBool>,
        mut sink: impl FnMut(Table) -> std::result::Result<(), E>,
        mut progress: impl FnMut(usize),
    ) -> std::result::Result<usize, E> {
        if range.end > self.cases.len() || range.start > range.end {
            return Err(SweepError::Model(flexring::Error::InvalidInput {
                name: "cases",
                value: range.end as f64,
                reason: "the range is outside the sweep's cases",
            })
            .into());
        }
        self.default_chunk()?;
        let mut builder = rayon::ThreadPoolBuilder::new();
        if let Some(t) = threads {
            flexring::rules::THREADS
                .check(t as f64)
                .map_err(SweepError::Model)?;
            builder = builder.num_threads(t);
        }
        let pool = builder.build().map_err(|e| SweepError::Threads {
            threads: threads.unwrap_or(0),
            message: e.to_string(),
        })?;
        let workers: Vec<Mutex<SweepWorker>> = (0..pool.current_num_threads())
            .map(|_| SweepWorker::new(self.options).map(Mutex::new))
            .collect::<Result<_>>()?;
        let chunk = chunk.max(1).div_ceil(WARM_BLOCK) * WARM_BLOCK;
        let mut done = 0;
        let mut at = range.start;
        while at < range.end {
            if stop.is_some_and(|s| s.load(Ordering::Relaxed)) {
                break;
            }
            let end = (at + chunk).min(range.end);
            // Blocks aligned on WARM_BLOCK.
            let mut blocks = Vec::new();
            let mut lo = at;
            while lo < end {
                let hi = ((lo / WARM_BLOCK + 1) * WARM_BLOCK).min(end);
                blocks.push(lo..hi);
                lo = hi;
            }
            // The chunk runs on the pool while this thread reports the cases done every
            // PROGRESS_EVERY (a chunk may take many seconds).
            let in_chunk = AtomicUsize::new(0);
            let out: Vec<Block> = std::thread::scope(|scope| {
                let (tx, rx) = std::sync::mpsc::channel();
                let (pool, workers, in_chunk) = (&pool, &workers, &in_chunk);
                scope.spawn(move || {
                    let out: Vec<Block> = pool.install(|| {
                        blocks
                            .into_par_iter()
                            .map(|r| {
                                let i = rayon::current_thread_index().unwrap_or(0) % workers.len();
                                let mut w = workers[i].lock().unwrap_or_else(|p| p.into_inner());
                                let n = r.len();
                                let b = self.run_block(&mut w, r);
                                in_chunk.fetch_add(n, Ordering::Relaxed);
                                b
                            })
                            .collect()
                    });
                    let _ = tx.send(out);
                });
                loop {
                    match rx.recv_timeout(PROGRESS_EVERY) {
                        Ok(out) => break out,
                        Err(std::sync::mpsc::RecvTimeoutError::Timeout) => {
                            progress(done + in_chunk.load(Ordering::Relaxed));
                        }
                        // The worker thread panicked: the scope re-raises its panic.
                        Err(std::sync::mpsc::RecvTimeoutError::Disconnected) => break Vec::new(),
                    }
                }
            });
            sink(self.table(at, out))?;
            done += end - at;
            progress(done);
            at = end;
        }
        Ok(done)
    }

    /// A table with the sweep's columns and no rows.
    pub fn empty_table(&self) -> Table {
        self.table(0, Vec::new())
    }

    /// Solves the cases `range` into one table (as [`Sweep::run`]).
    pub fn table_of(&self, range: Range<usize>, threads: Option<usize>) -> Result<Table> {
        let mut all: Option<Table> = None;
        self.run::<SweepError>(
            range.clone(),
            16 * WARM_BLOCK,
            threads,
            None,
            |t| {
                match all.as_mut() {
                    Some(a) => a.append(t),
                    None => all = Some(t),
                }
                Ok(())
            },
            |_| {},
        )?;
        Ok(all.unwrap_or_else(|| self.empty_table()))
    }

    /// The sweep's description as key–value pairs (the Parquet file's metadata, the CSV's
    /// `# key=value` lines): the flexring version, the base tire (JSON, every key), where
    /// it came from, the load case's defaults (those no axis gives), the options and the axes.
    pub fn metadata(&self, params_source: &str, axes: &[String]) -> Vec<(String, String)> {
        let o = &self.options;
        let mut m = vec![
            (
                "flexring_version".to_string(),
                env!("CARGO_PKG_VERSION").to_string(),
            ),
            (
                "params".to_string(),
                serde_json::to_string(&self.base.params).unwrap_or_default(),
            ),
            ("params_source".to_string(), params_source.to_string()),
        ];
        // The load case's base values, but those the axes (or a case table's columns) give:
        // a value every case overrides is no description of the cases (a target force
        // `fx_n` gives the slip).
        let given = |k: SweepKey| self.cases.axes().iter().any(|a| a.key == k);
        for (key, value, overridden) in [
            (SweepKey::FzN, self.base.fz_n, given(SweepKey::FzN)),
            (
                SweepKey::Slip,
                self.base.slip,
                given(SweepKey::Slip) || given(SweepKey::FxN),
            ),
            (
                SweepKey::SpeedKmh,
                self.base.speed_kmh,
                given(SweepKey::SpeedKmh),
            ),
        ] {
            if !overridden {
                m.push((key.name().to_string(), format!("{value:?}")));
            }
        }
        m.extend([
            ("load".to_string(), o.load.name().to_string()),
            (
                "modes".to_string(),
                o.modes.map_or("converged".to_string(), |m| m.to_string()),
            ),
            (
                "sensor_offset_m".to_string(),
                o.sensor_offset_m
                    .map_or("inner_liner".to_string(), |y| format!("{y:?}")),
            ),
            ("cases".to_string(), self.cases.len().to_string()),
            (
                "order".to_string(),
                "row-major: the first axis varies slowest, the last fastest".to_string(),
            ),
            ("axes".to_string(), axes.join(" ")),
        ]);
        if let Some(kind) = o.sampled() {
            m.push(("sensor".to_string(), kind.name().to_string()));
            m.push((
                "sample_rate_hz".to_string(),
                format!("{:?}", o.sample_rate_hz),
            ));
            m.push((
                "sampling".to_string(),
                "one revolution from t = 0 at the mount angle -pi, t_j = j / sample_rate_hz"
                    .to_string(),
            ));
        }
        if o.curves_points > 0 {
            m.push(("curves_points".to_string(), o.curves_points.to_string()));
            m.push((
                "curves_phi_rad".to_string(),
                "phi_j = -pi + 2 pi j / curves_points".to_string(),
            ));
        }
        m
    }
}

impl Sweep {
    /// Whether the sweep asks speed-dependent rows of an undamped tire: some case rolls
    /// (the base speed or a `speed_kmh` axis above 0), and the tire is undamped
    /// ([`flexring::Params::is_undamped`]) with no axis giving it a damping. The rows then
    /// equal those at rest ([`flexring::config::UNDAMPED_NOTE`], which the CLI prints).
    pub fn rolls_undamped(&self) -> bool {
        let axes = self.cases.axes();
        let rolls = self.base.speed_kmh > 0.0
            || axes.iter().any(|a| {
                a.key == SweepKey::SpeedKmh
                    && matches!(&a.values, Values::Numbers(v) if v.iter().any(|x| *x > 0.0))
            });
        let damping_axis = axes
            .iter()
            .any(|a| matches!(a.key, SweepKey::Param("c_w" | "c_v")));
        rolls && self.base.params.is_undamped() && !damping_axis
    }

    /// The values per case of the list columns, at most: the curves' 3 × points and the
    /// signal's channels × samples of one revolution at the slowest positive speed of the
    /// cases.
    pub fn list_values_per_case(&self) -> usize {
        let o = &self.options;
        let curves = 3 * o.curves_points;
        let Some(kind) = o.signal else {
            return curves;
        };
        let mut speeds: Vec<f64> = self
            .cases
            .axes()
            .iter()
            .filter(|a| a.key == SweepKey::SpeedKmh)
            .flat_map(|a| match &a.values {
                Values::Numbers(v) => v.clone(),
                Values::Presets(_) => vec![],
            })
            .collect();
        if speeds.is_empty() {
            speeds.push(self.base.speed_kmh);
        }
        let slowest = speeds
            .iter()
            .copied()
            .filter(|v| *v > 0.0)
            .fold(f64::INFINITY, f64::min);
        if !slowest.is_finite() {
            return curves;
        }
        let per_rev = o.sample_rate_hz * 2.0 * std::f64::consts::PI * self.base.params.radius
            / flexring::kmh_to_mps(slowest);
        curves.saturating_add(
            kind.channels()
                .len()
                .saturating_mul(per_rev.ceil() as usize),
        )
    }

    /// The default chunk: 65536 summary cases, or with list columns as many as keep them
    /// within 64 MB (64 to 1024 cases). An error when one case's lists exceed
    /// [`MAX_LIST_VALUES`].
    pub fn default_chunk(&self) -> Result<usize> {
        let values = self.list_values_per_case();
        if values == 0 {
            return Ok(1024 * WARM_BLOCK);
        }
        if values > MAX_LIST_VALUES {
            return Err(SweepError::TooManyListValues {
                values,
                max: MAX_LIST_VALUES,
            });
        }
        let fit = (64 << 20) / (8 * values);
        Ok((fit / WARM_BLOCK).clamp(1, 16) * WARM_BLOCK)
    }
}
