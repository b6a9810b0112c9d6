//! `flexring`: the command-line tool of the flexible ring tire model.
// The doc comments below are clap help texts, where `[N]` is a unit, not a link.
#![allow(rustdoc::broken_intra_doc_links)]

mod bench;
mod estimate;
mod features;
mod figures;
mod fit;
#[cfg(feature = "fmu")]
mod fmu;
mod plots;
mod signal;
mod sweep;

use anyhow::{Context, Result, bail};
use clap::{Args, Parser, Subcommand, ValueEnum};
use flexring::{LoadCase, LoadModel, Model, ModelConfig, Params, PatchSpec, Preset};
use flexring_io::RunSummary;
use std::path::PathBuf;

#[derive(Parser)]
#[command(
    name = "flexring",
    version,
    about = "Real-time analytical flexible ring tire model (FRTM) for intelligent tires",
    long_about = "Real-time analytical flexible ring tire model (FRTM) for intelligent tires.\n\
                  All inputs and outputs are SI units (angles in rad, forces in N, lengths in m) \
                  unless a flag says otherwise (--speed-kmh)."
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Solve one load case and write w, v, strain and the deformed shape around the ring.
    Simulate(SimulateArgs),
    /// Sample what a strain gauge, rim laser or accelerometer on the inner liner records.
    Signal(SignalArgs),
    /// Print a parameter preset as TOML (or JSON), to start a parameter file from.
    Params(ParamsArgs),
    /// List the built-in parameter sets, one line each.
    Presets(PresetsArgs),
    /// Print the modal coefficients of eq. (5) at a rolling speed, and the natural frequencies
    /// at rest.
    Modes(ModesArgs),
    /// Time the reference case on this machine (fast path, direct triple sum, patch solve).
    Bench(BenchArgs),
    /// Estimate Fz, slip, Fx, the contact patch and the rim lowering, once per revolution of a
    /// sensor record (a file, or streamed on standard input).
    #[command(
        long_about = "Estimate Fz, slip, Fx, the contact patch and the rim lowering, once \
per revolution of a sensor record: a file, or a stream on standard input.\n\n\
Input: CSV with `# key=value` lines (the record's conditions: its tire, sample rate, \
gravity), a header with `t_s` and one signal column (strain, dz_m, w_m or a_r_mps2; the \
sensor follows from it), one sample per line. The sample rate comes from --sample-rate-hz, \
the record's `# sample_rate_hz=` line, or a least-squares fit of the first 256 times.\n\n\
The times place each row on the record's clock: a gap becomes missing samples (its \
revolution flagged dropout), a duplicated, backward or wild time costs only its \
revolution (flagged parse_error), and times rounded coarser than the samples (ms at \
10 kHz) are read as a quantised clock when the rate is known. A line that does not parse, \
or is longer than 1 MiB, is skipped and flags its revolution parse_error.\n\n\
Revolutions are cut at the patch passages found in the signal (a detection level halfway \
between the median and the highest peak of the first two revolutions, or of the first 2 s \
of samples when --speed-kmh is not given, fixed after that). Each revolution spans one \
period centred on its passage; the period is the one of --speed-kmh, or else the mean \
spacing of the regular passages seen so far (one period for the whole buffer: a record \
whose speed changes is estimated with that mean). A missing passage is filled in at the \
period. Nothing is printed until the detection level is set.\n\n\
Output, one line per revolution: CSV (rev,t_s,fz_n,fz_se_n,fx_n,fx_se_n,slip,\
contact_length_m,rim_lowering_m,rms,flags; flags `ok` or names joined by `|`) or JSON \
lines (every field of the estimate; flags a list of names). Flags: clipped, no_patch, \
misfit, not_converged, out_of_range, sliding (the slip is then empty: not identifiable)."
    )]
    Estimate(EstimateArgs),
    /// Contact-patch features (entry, exit, contact length, peaks) of a signal file, measured
    /// or simulated: one revolution around the first patch passage. Angles are fixed-frame
    /// for records against phi_rad, and counted from the patch centre for records against time.
    Features(FeaturesArgs),
    /// Fit ring parameters (EI, k_w, k_v, k_x, ...) to measured records.
    Fit(FitArgs),
    /// Solve many cases (a grid or a case table: tire x load x slip or force x speed) into one
    /// table, Parquet or CSV, one row per case: the pre-calibration data set.
    Sweep(sweep::SweepArgs),
    /// Regenerate the figures of the paper's section 3 (SVG, PNG and CSV per panel, index.md).
    Figures(FiguresArgs),
    /// Pack the two FMUs (virtual sensor, estimator), FMI 2.0 and 3.0, into a folder.
    #[cfg(feature = "fmu")]
    Fmu(fmu::FmuArgs),
}

/// How a record's columns are read: by name and unit (`fit`, `features`, `estimate`).
#[derive(Args, Clone, Default)]
struct ColumnArgs {
    /// The time column (default: `t_s`, or a `Time [unit]` column).
    #[arg(long, value_name = "NAME")]
    time_column: Option<String>,
    /// The signal column (default: `strain`, `dz_m`, `w_m`, `a_r_mps2`, or e.g. a
    /// `Strain [unit]` column).
    #[arg(long, value_name = "NAME")]
    signal_column: Option<String>,
    /// The time column's unit: s, ms or us (default: from the column's `[unit]`, else s).
    #[arg(long, value_name = "UNIT")]
    time_unit: Option<String>,
    /// The signal column's unit: strain 1, ue or um/m; laser m, mm or um; accelerometer
    /// mps2 or g (default: from the column's `[unit]`, else SI).
    #[arg(long, value_name = "UNIT")]
    signal_unit: Option<String>,
    /// The sensor (default: from the signal column's name).
    #[arg(long, value_enum)]
    sensor: Option<SensorArg>,
}

impl ColumnArgs {
    fn options(&self) -> flexring_io::reader::ColumnOptions {
        flexring_io::reader::ColumnOptions {
            time_column: self.time_column.clone(),
            signal_column: self.signal_column.clone(),
            time_unit: self.time_unit.clone(),
            signal_unit: self.signal_unit.clone(),
            sensor: self.sensor.map(SensorArg::kind),
        }
    }

    /// Opens a record (CSV or Parquet; `-` is standard input) and prints the note on the
    /// columns it does not read, if any.
    fn open(&self, path: &str) -> Result<flexring_io::reader::FileReader> {
        let r = flexring_io::open_record(path, &self.options())?;
        if let Some(n) = r.note() {
            eprintln!("note: {n}");
        }
        Ok(r)
    }
}

/// Where the tire parameters come from.
#[derive(Args, Clone)]
struct ParamSource {
    /// Built-in parameter set: table2 (paper Table 2), int1 (Table 3), int2 (Table 4).
    #[arg(long, value_name = "NAME", conflicts_with = "params")]
    preset: Option<String>,
    /// TOML parameter file (keys as printed by `flexring params`).
    #[arg(long, value_name = "FILE")]
    params: Option<PathBuf>,
    /// Override one parameter, e.g. `--set k_w=6e5` (SI units; repeatable).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    set: Vec<String>,
    /// The preset with its documented foundation damping c_w = c_v (a rolling-resistance
    /// coefficient of 0.010 at 80 km/h; the presets themselves are undamped, so their
    /// deformation does not depend on speed).
    #[arg(long, conflicts_with = "params")]
    damped: bool,
    /// The tread model of the unilateral contact: `layer` (the bonded elastic layer of e_t,
    /// nu_t, t_t: the presets' and the default where k_t is 0) or `winkler` (independent
    /// springs of k_t, or of e_t·b/t_t when k_t is 0). A k_t given and `layer` conflict.
    #[arg(long, value_name = "MODEL",
          value_parser = clap::builder::PossibleValuesParser::new(flexring::TreadKind::ALL.map(flexring::TreadKind::name)))]
    tread: Option<String>,
}

impl ParamSource {
    /// The parameters and a short name of their source: `--preset` or `--params` (table2
    /// when neither), then the `--set` overrides.
    fn load(&self) -> Result<(Params, String)> {
        let (params, name) = match self.base()? {
            Some(base) => base,
            None => self.preset_params(Preset::Table2),
        };
        self.apply_sets(params, name)
    }

    /// `--preset` or `--params`, if given.
    fn base(&self) -> Result<Option<(Params, String)>> {
        Ok(match (&self.preset, &self.params) {
            (_, Some(path)) => {
                let name = path.display().to_string();
                let file = flexring_io::read_params(path)?;
                note_once(file.note(&name));
                Some((file.params, name))
            }
            (Some(p), None) => Some(self.preset_params(Preset::from_name(p)?)),
            (None, None) => None,
        })
    }

    /// A preset's parameters and name, damped when `--damped` says so.
    fn preset_params(&self, preset: Preset) -> (Params, String) {
        if self.damped {
            // Named as a tire source a record's `# params=` line can read back.
            let c = preset.rolling_damping();
            let name = format!(
                "{} c_w={} c_v={}",
                preset.name(),
                flexring::error::Num(c),
                flexring::error::Num(c)
            );
            (preset.damped_params(), name)
        } else {
            (preset.params(), preset.name().to_string())
        }
    }

    /// The `--set` overrides, parsed: each key (one of [`flexring::params::KEYS`]) and value.
    fn sets(&self) -> Result<Vec<(&'static str, f64)>> {
        let mut out = Vec::with_capacity(self.set.len());
        for kv in &self.set {
            let (key, value) = kv.split_once('=').with_context(|| {
                format!(
                    "--set {}: expected KEY=VALUE",
                    flexring_io::reader::quote(kv)
                )
            })?;
            let value: f64 = value.trim().parse().with_context(|| {
                format!(
                    "--set {}: `{}` is not a number",
                    flexring_io::reader::quote(kv),
                    flexring_io::reader::quote(value)
                )
            })?;
            let Some(key) = flexring::params::KEYS.iter().find(|k| **k == key.trim()) else {
                return Err(flexring::Error::UnknownKey {
                    key: key.trim().to_string(),
                    known: &flexring::params::KEYS,
                }
                .into());
            };
            out.push((*key, value));
        }
        Ok(out)
    }

    /// The `--set` overrides applied to `params`, each appended to `name`; validated.
    fn apply_sets(&self, mut params: Params, mut name: String) -> Result<(Params, String)> {
        for (key, value) in self.sets()? {
            params.set(key, value)?;
            name.push_str(&format!(" {key}={}", flexring::error::Num(value)));
        }
        if let Some(kind) = self
            .tread
            .as_deref()
            .and_then(flexring::TreadKind::from_name)
        {
            if kind == flexring::TreadKind::Layer
                && params.k_t != flexring::config::TREAD_FROM_LAYER
                && self.sets()?.iter().any(|(k, _)| *k == "k_t")
            {
                bail!(
                    "--tread layer and --set k_t={} conflict: a k_t gives a Winkler tread of that stiffness; drop one",
                    flexring::error::Num(params.k_t)
                );
            }
            let before = params.k_t;
            params = params.with_tread(kind);
            if params.k_t != before {
                // Named as a `--set`, so that a record's `# params=` line reads it back.
                name.push_str(&format!(" k_t={}", flexring::error::Num(params.k_t)));
            }
        }
        params.validate()?;
        Ok((params, name))
    }

    /// The tire of a command that reads records (`fit`, `estimate`, `features`): `--preset`
    /// or `--params`, else the records' `# params=` (or `# preset=`) lines, then `--set`.
    /// `tires` holds each record's tire line: its source string, where it is (`file:line`)
    /// and the record's folder. It is an error when no tire is given, when records name
    /// different tires, and when the command line's tire disagrees with a record's on a key
    /// not in `free` (the keys a fit changes, whose given values are only a start).
    fn resolve(&self, tires: &[TireLine], free: &[&str]) -> Result<(Params, String)> {
        let mut named: Option<(Params, &TireLine)> = None;
        for tire in tires {
            let file = flexring_io::params_from_source(&tire.source, tire.dir.as_deref())
                .with_context(|| format!("{}: the record's tire", tire.at))?;
            note_once(file.note(&format!("{}: the record's tire", tire.at)));
            let p = file.params;
            match &named {
                None => named = Some((p, tire)),
                Some((first, at)) => {
                    let keys = differing(first, &p, free);
                    if !keys.is_empty() {
                        bail!(
                            "{} names the tire `{}` but {} names `{}` (they differ on {keys}): \
                             fit records of one tire together",
                            at.at,
                            at.source,
                            tire.at,
                            tire.source
                        );
                    }
                }
            }
        }
        match (self.base()?, named) {
            (None, None) => bail!(
                "no tire given: pass --preset NAME ({}) or --params FILE, or give the record \
                 a `# params=NAME` line (as `flexring signal` writes)",
                Preset::ALL.map(Preset::name).join(", ")
            ),
            (None, Some((p, tire))) => self.apply_sets(p, tire.source.clone()),
            (Some((base, name)), named) => {
                let (params, name) = self.apply_sets(base, name)?;
                if let Some((p, tire)) = named {
                    let keys = differing(&params, &p, free);
                    if !keys.is_empty() {
                        bail!(
                            "{}: the record's tire `{}` disagrees with the command line's \
                             `{name}` on {keys}: drop --preset/--params to use the record's \
                             tire (--set KEY=VALUE still changes it), or correct the record's \
                             tire line",
                            tire.at,
                            tire.source
                        );
                    }
                }
                Ok((params, name))
            }
        }
    }
}

/// The load model a record says it was made with (its `# load=` line, as `signal` writes),
/// if it says one.
pub(crate) fn record_load<R: std::io::BufRead>(
    r: &flexring_io::reader::RecordReader<R>,
) -> Result<Option<LoadModel>> {
    match r.condition("load") {
        None => Ok(None),
        Some((v, line)) => LoadModel::from_name(v).map(Some).with_context(|| {
            format!(
                "{}:{line}: `load={}` is none of {}",
                r.name(),
                flexring_io::reader::quote(v),
                LoadModel::ALL.map(LoadModel::name).join(", ")
            )
        }),
    }
}

/// Prints `note` on standard error, once per distinct text in this process.
pub(crate) fn note_once(note: Option<String>) {
    static PRINTED: std::sync::Mutex<Vec<String>> = std::sync::Mutex::new(Vec::new());
    let Some(note) = note else { return };
    let mut printed = PRINTED.lock().unwrap_or_else(|e| e.into_inner());
    if !printed.contains(&note) {
        eprintln!("note: {note}");
        printed.push(note);
    }
}

/// A record's tire line: its source string, where it is (`file:line`), the record's folder.
pub(crate) struct TireLine {
    source: String,
    at: String,
    dir: Option<PathBuf>,
}

impl TireLine {
    /// The tire line `source` at line `line` of the record `name`.
    pub(crate) fn at(source: &str, name: &str, line: usize) -> TireLine {
        TireLine {
            source: source.to_string(),
            at: format!("{name}:{line}"),
            dir: std::path::Path::new(name)
                .parent()
                .map(std::path::Path::to_path_buf),
        }
    }

    /// The tire line among a record's conditions, if it has one.
    pub(crate) fn of<R: std::io::BufRead>(
        r: &flexring_io::reader::RecordReader<R>,
    ) -> Result<Option<TireLine>> {
        Ok(flexring_io::tire_of(&r.conditions, r.name())?
            .map(|(source, line)| TireLine::at(&source, r.name(), line)))
    }
}

/// The keys (not in `free`) on which two tires differ by more than 1e-9 relative, with both
/// values, comma separated; empty when they agree.
fn differing(a: &Params, b: &Params, free: &[&str]) -> String {
    a.values()
        .iter()
        .zip(b.values())
        .filter(|((k, x), (_, y))| {
            !free.contains(k)
                && x != y
                && (!x.is_finite() || !y.is_finite() || (x - y).abs() > 1e-9 * x.abs().max(y.abs()))
        })
        .map(|((k, x), (_, y))| format!("{k} ({x} vs {y})"))
        .collect::<Vec<_>>()
        .join(", ")
}

/// The load model from its name (`LoadModel::ALL`'s names, listed by `--help`).
fn load_model_parser() -> impl clap::builder::TypedValueParser<Value = LoadModel> {
    use clap::builder::TypedValueParser;
    clap::builder::PossibleValuesParser::new(LoadModel::ALL.map(LoadModel::name))
        .map(|name: String| LoadModel::from_name(&name).expect("one of the possible values"))
}

#[derive(Clone, Copy, ValueEnum, PartialEq, Eq)]
enum DataFormat {
    Csv,
    Json,
}

/// The tire and load case, shared by `simulate` and `signal`.
#[derive(Args, Clone)]
struct ModelArgs {
    #[command(flatten)]
    source: ParamSource,
    /// Vertical load Fz [N].
    #[arg(long, alias = "fz", default_value_t = flexring::config::FZ_N)]
    fz_n: f64,
    /// Slip ratio, SAE/ISO sign: traction positive, braking negative [-].
    #[arg(long, default_value_t = 0.0)]
    slip: f64,
    /// Rolling speed [km/h] (simulate: default 0, at rest; signal: required, > 0).
    #[arg(long, value_name = "KMH")]
    speed_kmh: Option<f64>,
    /// Contact load model: the pressure of a patch that sits on the road through its tread
    /// (unilateral, the default), the paper's parabola (distributed), or a point force
    /// (concentrated). With a given patch (--patch-half-angle-rad, --patch-length-m) the
    /// default is the paper's parabola.
    #[arg(long, value_parser = load_model_parser())]
    load: Option<LoadModel>,
    /// Contact patch half-angle phi_r [rad] (default: self-consistent geometric rule).
    #[arg(
        long,
        alias = "patch-half-angle",
        value_name = "RAD",
        conflicts_with = "patch_length_m"
    )]
    patch_half_angle_rad: Option<f64>,
    /// Contact patch length on the road [m] (default: geometric rule).
    #[arg(long, alias = "patch-length", value_name = "M")]
    patch_length_m: Option<f64>,
    /// Highest mode number kept (default: the converged rule, max(120, 8*sqrt(p0 b R^3/EI)),
    /// e.g. 121 for table2, 674 for int1; the paper's figures use 30).
    #[arg(long)]
    modes: Option<usize>,
    /// Load steps N_phi of the discrete approach (default: max(100, 2*modes*0.6/pi), so that
    /// the discrete load does not show through).
    #[arg(long)]
    load_steps: Option<usize>,
    /// Strain/accelerometer offset y from the ring mid-surface, outward [m] (default -h/2,
    /// the inner liner).
    #[arg(long, alias = "sensor-offset", value_name = "M")]
    sensor_offset_m: Option<f64>,
}

#[derive(Args, Clone)]
#[command(allow_negative_numbers = true)]
struct SimulateArgs {
    #[command(flatten)]
    model: ModelArgs,
    /// Output points, uniform over [-pi, pi) starting at -pi.
    #[arg(long, default_value_t = 360)]
    points: usize,
    /// Output format.
    #[arg(long, value_enum, default_value = "csv")]
    format: DataFormat,
    /// Output file (default: standard output).
    #[arg(long, value_name = "FILE")]
    out: Option<PathBuf>,
    /// Also plot w, v and strain against phi as stacked panels (.svg or .png).
    #[arg(long, value_name = "FILE")]
    plot: Option<PathBuf>,
    /// Also draw the deformed ring over the undeformed one and the road line (.svg or .png).
    #[arg(long, value_name = "FILE")]
    plot_shape: Option<PathBuf>,
    /// Scale factor of the displacements in --plot-shape (1 = true scale).
    #[arg(long, value_name = "K", default_value_t = 1.0)]
    shape_scale: f64,
}

#[derive(Clone, Copy, ValueEnum, PartialEq, Eq)]
enum SensorArg {
    Strain,
    Laser,
    Accel,
}

#[derive(Args, Clone)]
#[command(allow_negative_numbers = true)]
struct SignalArgs {
    /// The sensor: strain gauge, rim laser or accelerometer on the inner liner.
    #[arg(long, value_enum)]
    sensor: SensorArg,
    #[command(flatten)]
    model: ModelArgs,
    /// Sample rate [Hz].
    #[arg(long, alias = "sample-rate", value_name = "HZ")]
    sample_rate_hz: f64,
    /// Record length in revolutions (need not be whole).
    #[arg(long, default_value_t = 1.0)]
    revolutions: f64,
    /// Fixed-frame angle of the sensor at t = 0 [rad] (default -pi: the top, so the patch
    /// passes mid-revolution).
    #[arg(long, alias = "mount-angle", value_name = "RAD", default_value_t = -std::f64::consts::PI)]
    mount_angle_rad: f64,
    /// Standard deviation of added Gaussian noise, in the signal's unit.
    #[arg(long, value_name = "STD")]
    noise: Option<f64>,
    /// Seed of the noise.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Quantisation step (ADC resolution), in the signal's unit.
    #[arg(long, value_name = "STEP")]
    quantize: Option<f64>,
    /// Add gravity to the accelerometer reading.
    #[arg(long)]
    gravity: bool,
    /// Extract the contact-patch features of the first revolution (printed to standard
    /// error as JSON with --format csv; always in the JSON output).
    #[arg(long)]
    features: bool,
    /// Output format.
    #[arg(long, value_enum, default_value = "csv")]
    format: DataFormat,
    /// Output file (default: standard output).
    #[arg(long, value_name = "FILE")]
    out: Option<PathBuf>,
    /// Also plot the signal against time (.svg or .png).
    #[arg(long, value_name = "FILE")]
    plot: Option<PathBuf>,
}

#[derive(Args)]
struct EstimateArgs {
    #[command(flatten)]
    source: ParamSource,
    #[command(flatten)]
    columns: ColumnArgs,
    /// The record (CSV or Parquet): a time and one signal column (`t_s`, `strain`, `dz_m`,
    /// `w_m` or `a_r_mps2`, or see --time-column), and optionally `p0_pa` (the pressure per
    /// sample) and `wheel_angle_rad` or `speed_kmh` (the wheel's angle or speed per sample:
    /// each revolution then takes its angle from it); `phi_rad` and `a_t_mps2` are not used.
    /// `-` or none: standard input.
    #[arg(long, value_name = "FILE")]
    input: Option<String>,
    /// Sample rate [Hz] (default: the record's `# sample_rate_hz=` line, as `signal` writes
    /// it, or else the median step of the first 16 `t_s`).
    #[arg(long, alias = "sample-rate", value_name = "HZ")]
    sample_rate_hz: Option<f64>,
    /// Rolling speed [km/h], when known and constant (default: each revolution's own, from
    /// its patch passages and its neighbours').
    #[arg(long)]
    speed_kmh: Option<f64>,
    /// Inflation pressure [Pa] of the whole record (overrides the tire's `p0`). A `p0_pa`
    /// column (a TPMS reading) instead gives it per sample: each revolution is estimated at
    /// its passage's pressure, within half to one and a half times the tire's `p0`.
    #[arg(long, alias = "p0", value_name = "PA")]
    p0_pa: Option<f64>,
    /// The lowest speed followed [km/h]: it sizes the buffers (the longest revolution).
    #[arg(long, default_value_t = flexring::config::MIN_SPEED_KMH)]
    min_speed_kmh: f64,
    /// The largest acceleration of the wheel [m/s^2]: a revolution whose length implies more
    /// is flagged `speed_change`.
    #[arg(long, default_value_t = flexring::config::MAX_ACCELERATION_MPS2)]
    max_acceleration_mps2: f64,
    /// Output: CSV lines, or JSON lines.
    #[arg(long, value_enum, default_value = "csv")]
    format: DataFormat,
    /// Harmonics compared by the estimator.
    #[arg(long, default_value_t = flexring::config::HARMONICS)]
    modes: usize,
    /// Modes of the geometric patch table, as the model of the signal (default: the converged
    /// rule, as `signal`).
    #[arg(long)]
    patch_modes: Option<usize>,
    /// Contact load model of the estimator's solves (as `simulate --load`; default: the
    /// record's `# load=` line, else unilateral).
    #[arg(long, value_parser = load_model_parser())]
    load: Option<LoadModel>,
    /// The accelerometer's record includes gravity (as `signal --gravity`, whose `# gravity=true`
    /// line also turns this on): the model adds its once-per-revolution `g cos(phi)`.
    #[arg(long)]
    gravity: bool,
}

#[derive(Args)]
struct FeaturesArgs {
    #[command(flatten)]
    source: ParamSource,
    #[command(flatten)]
    columns: ColumnArgs,
    /// The signal: a CSV with `t_s` or `phi_rad` and one of `strain`, `dz_m`/`w_m`,
    /// `a_r_mps2` (as `flexring signal` writes it, or measured).
    #[arg(long, value_name = "FILE")]
    input: PathBuf,
    /// Rolling speed [km/h], when the file has no `# speed_kmh=` line.
    #[arg(long)]
    speed_kmh: Option<f64>,
    /// Output format: a JSON object, or CSV (a header of the keys and one row).
    #[arg(long, value_enum, default_value = "json")]
    format: DataFormat,
    /// Output file (default: standard output).
    #[arg(long, value_name = "FILE")]
    out: Option<PathBuf>,
}

#[derive(Clone, Copy, ValueEnum, PartialEq, Eq)]
enum ReportFormat {
    Toml,
    Json,
}

#[derive(Args)]
struct FitArgs {
    #[command(flatten)]
    source: ParamSource,
    #[command(flatten)]
    columns: ColumnArgs,
    /// A record: a CSV as `flexring signal` writes it. Conditions missing from its `# key=value`
    /// lines can follow the name: `FILE:fz_n=500,speed_kmh=10,slip=0`. Repeatable.
    #[arg(long, value_name = "FILE", required = true)]
    data: Vec<String>,
    /// The parameters to fit, comma separated (ei, k_w, k_v, k_x, c_w, c_v, mu_s, mu_d, p0).
    #[arg(long, value_name = "KEYS")]
    fit: String,
    /// Also fit every record's angular offset.
    #[arg(long)]
    fit_offset: bool,
    /// Also fit every record's contact patch half-angle.
    #[arg(long)]
    fit_patch: bool,
    /// Highest mode number of the model (default: the converged rule, as `signal`).
    #[arg(long)]
    modes: Option<usize>,
    /// Load steps of the model (default: from the modes).
    #[arg(long)]
    load_steps: Option<usize>,
    /// Contact load model of the fit's solves (as `simulate --load`; default: the records'
    /// `# load=` lines, else unilateral).
    #[arg(long, value_parser = load_model_parser())]
    load: Option<LoadModel>,
    /// Number of starts of the multi-start (1 to 3).
    #[arg(long, default_value_t = 3, value_parser = clap::value_parser!(u8).range(1..=3))]
    starts: u8,
    /// Output: the fitted parameter set as TOML (loadable by --params), or a JSON report.
    #[arg(long, value_enum, default_value = "toml")]
    format: ReportFormat,
    /// Output file (default: standard output).
    #[arg(long, value_name = "FILE")]
    out: Option<PathBuf>,
    /// Plot measured against fitted signals, with residuals (.svg or .png).
    #[arg(long, value_name = "FILE")]
    plot: Option<PathBuf>,
}

#[derive(Args)]
struct FiguresArgs {
    /// Output folder (created if missing).
    #[arg(long, value_name = "DIR", default_value = "figures")]
    out: PathBuf,
    /// `json` also prints the index of the figures (figures.json) to standard output.
    #[arg(long, value_enum, default_value = "text")]
    format: TextFormat,
}

#[derive(Clone, Copy, ValueEnum, PartialEq, Eq)]
enum TextFormat {
    Text,
    Json,
}

#[derive(Clone, Copy, ValueEnum, PartialEq, Eq)]
enum ParamsFormat {
    Toml,
    Json,
}

#[derive(Args)]
struct ParamsArgs {
    #[command(flatten)]
    source: ParamSource,
    /// Output format: a TOML parameter file (loadable by --params), or JSON (the keys of
    /// every interface, SI units).
    #[arg(long, value_enum, default_value = "toml")]
    format: ParamsFormat,
    /// Output file (default: standard output).
    #[arg(long, value_name = "FILE")]
    out: Option<PathBuf>,
}

#[derive(Args)]
struct PresetsArgs {
    /// Output format.
    #[arg(long, value_enum, default_value = "text")]
    format: TextFormat,
}

#[derive(Clone, Copy, ValueEnum, PartialEq, Eq)]
enum TableFormat {
    Table,
    Csv,
    Json,
}

#[derive(Args)]
#[command(allow_negative_numbers = true)]
struct ModesArgs {
    #[command(flatten)]
    source: ParamSource,
    /// Rolling speed [km/h] of the coefficients k_n, M_n, G_n, C_n, A_n and n*gamma_n (they
    /// depend on it); the natural frequencies are always those at rest (Omega = 0).
    #[arg(long, default_value_t = 0.0)]
    speed_kmh: f64,
    /// Highest mode number.
    #[arg(long, default_value_t = flexring::config::PAPER_MODES)]
    modes: usize,
    /// Output format.
    #[arg(long, value_enum, default_value = "table")]
    format: TableFormat,
    /// Output file (default: standard output).
    #[arg(long, value_name = "FILE")]
    out: Option<PathBuf>,
}

#[derive(Clone, Copy, ValueEnum, PartialEq, Eq)]
enum BenchFormat {
    Text,
    Json,
}

#[derive(Args)]
struct BenchArgs {
    /// Output format.
    #[arg(long, value_enum, default_value = "text")]
    format: BenchFormat,
    /// Timing samples per measurement (the median is reported), 1 to 10000.
    #[arg(long, default_value_t = 101, value_parser = clap::value_parser!(u16).range(1..=10_000))]
    samples: u16,
}

fn main() {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Simulate(a) => simulate(a),
        Command::Signal(a) => signal::run(a),
        Command::Params(a) => params(a),
        Command::Presets(a) => presets(a),
        Command::Modes(a) => modes(a),
        Command::Bench(a) => bench::run(a.format == BenchFormat::Json, usize::from(a.samples)),
        Command::Figures(a) => figures::run(&a.out, a.format == TextFormat::Json),
        Command::Fit(a) => fit::run(a),
        Command::Features(a) => features::run(a),
        Command::Estimate(a) => estimate::run(a),
        Command::Sweep(a) => sweep::run(a),
        #[cfg(feature = "fmu")]
        Command::Fmu(a) => fmu::run(a),
    };
    if let Err(e) = result {
        // A reader that stops early (`| head`) is not an error of ours.
        let broken_pipe = e.chain().any(|c| {
            c.downcast_ref::<std::io::Error>()
                .is_some_and(|io| io.kind() == std::io::ErrorKind::BrokenPipe)
        });
        if broken_pipe {
            std::process::exit(0);
        }
        eprintln!("error: {e:#}");
        let status = if e.downcast_ref::<fit::NotConverged>().is_some() {
            3
        } else {
            1
        };
        std::process::exit(status);
    }
}

/// One solved `simulate` case.
struct Run {
    params: Params,
    model: Model,
    record: RunSummary,
    curves: flexring::Curves,
}

/// The parameters, load case and model set-up that `ModelArgs` describe.
struct Setup {
    params: Params,
    source: String,
    case: LoadCase,
    config: ModelConfig,
    y: f64,
}

impl ModelArgs {
    fn setup(&self) -> Result<Setup> {
        let (params, source) = self.source.load()?;
        let patch = match (self.patch_half_angle_rad, self.patch_length_m) {
            (Some(phi), _) => PatchSpec::HalfAngle(phi),
            (None, Some(l)) => PatchSpec::Length(l),
            (None, None) => PatchSpec::Geometric,
        };
        let case = LoadCase {
            fz_n: self.fz_n,
            slip: self.slip,
            load: LoadModel::of_case(self.load, patch),
            patch,
        };
        let config = converged_config(
            &params,
            self.speed_kmh.unwrap_or(0.0),
            self.modes,
            self.load_steps,
        );
        let y = self.sensor_offset_m.unwrap_or(params.inner_liner_offset());
        Ok(Setup {
            params,
            source,
            case,
            config,
            y,
        })
    }
}

/// The model set-up: the given modes and load steps, or the converged rule
/// ([`ModelConfig::converged`]).
pub(crate) fn converged_config(
    params: &Params,
    speed_kmh: f64,
    modes: Option<usize>,
    load_steps: Option<usize>,
) -> ModelConfig {
    ModelConfig::converged_with(params, speed_kmh, modes, load_steps)
}

/// Solves the case that `simulate` arguments describe (shared by `simulate` and `figures`).
fn run_case(a: &SimulateArgs) -> Result<Run> {
    let s = a.model.setup()?;
    let mut model = Model::new(&s.params, s.config)?;
    let (summary, curves) = model.simulate(&s.case, a.points, s.y)?;
    let record = RunSummary::new(&summary, &model.contact_check(), s.y, &s.params, &s.source);
    Ok(Run {
        params: s.params,
        model,
        record,
        curves,
    })
}

/// Parses `simulate` arguments from a list (as `flexring simulate ARGS...` would).
fn parse_simulate(args: &[String]) -> Result<SimulateArgs> {
    let argv = ["flexring", "simulate"]
        .into_iter()
        .map(String::from)
        .chain(args.iter().cloned());
    match Cli::try_parse_from(argv)?.command {
        Command::Simulate(a) => Ok(a),
        _ => unreachable!("parsed as simulate"),
    }
}

/// Output paths of one run must differ: two would overwrite each other.
pub(crate) fn distinct_outputs(paths: &[Option<&std::path::Path>]) -> Result<()> {
    let given: Vec<&std::path::Path> = paths.iter().flatten().copied().collect();
    for (i, a) in given.iter().enumerate() {
        for b in &given[i + 1..] {
            let same = a == b
                || (a.exists()
                    && b.exists()
                    && std::fs::canonicalize(a).ok() == std::fs::canonicalize(b).ok());
            if same {
                bail!(
                    "{}: given for two outputs (--out and --plot): give each its own file",
                    a.display()
                );
            }
        }
    }
    Ok(())
}

fn simulate(a: SimulateArgs) -> Result<()> {
    if !a.shape_scale.is_finite() || a.shape_scale <= 0.0 {
        bail!("--shape-scale {}: must be a positive number", a.shape_scale);
    }
    for path in a.plot.iter().chain(&a.plot_shape) {
        flexring_plot::check_path(path)?;
    }
    distinct_outputs(&[a.out.as_deref(), a.plot.as_deref(), a.plot_shape.as_deref()])?;
    let run = run_case(&a)?;
    let text = match a.format {
        DataFormat::Csv => flexring_io::curves_to_csv(&run.curves),
        DataFormat::Json => {
            let pressure: Vec<f64> = run
                .curves
                .phi
                .iter()
                .map(|p| run.model.pressure_at(*p))
                .collect();
            flexring_io::curves_to_json(&run.curves, &pressure, &run.record)
        }
    };
    flexring_io::write_output(a.out.as_deref(), &text)?;
    let title = plots::case_title(&run.record, &run.params);
    if let Some(path) = &a.plot {
        let fig = plots::response_figure(&title, &[plots::Curve::new("", &run.curves, 0)]);
        flexring_plot::render(&fig, path)?;
    }
    if let Some(path) = &a.plot_shape {
        let fig = plots::shape_figure(
            &title,
            &run.params,
            &[plots::Curve::new("deformed", &run.curves, 0)],
            run.record.summary.rim_lowering_m,
            a.shape_scale,
        );
        flexring_plot::render(&fig, path)?;
    }
    eprintln!("{}", run.record.one_line());
    Ok(())
}

fn params(a: ParamsArgs) -> Result<()> {
    if a.source.preset.is_none() && a.source.params.is_none() {
        bail!("give --preset NAME (table2, int1, int2) or --params FILE");
    }
    let (params, source) = a.source.load()?;
    let description = Preset::from_name(&source)
        .map(|p| p.description().to_string())
        .unwrap_or_else(|_| format!("parameters from {source}"));
    let header = [
        format!("flexring parameter file: {description}"),
        "All values in SI units. Load with `flexring simulate --params FILE`.".to_string(),
    ];
    let header: Vec<&str> = header.iter().map(String::as_str).collect();
    let text = match a.format {
        ParamsFormat::Toml => flexring_io::params_to_toml(&params, &header),
        ParamsFormat::Json => format!("{}\n", serde_json::to_string_pretty(&params)?),
    };
    flexring_io::write_output(a.out.as_deref(), &text)?;
    Ok(())
}

fn presets(a: PresetsArgs) -> Result<()> {
    let text = match a.format {
        TextFormat::Text => Preset::ALL
            .iter()
            .map(|p| format!("{:<8} {}\n", p.name(), p.description()))
            .collect::<String>(),
        TextFormat::Json => {
            let list: Vec<serde_json::Value> = Preset::ALL
                .iter()
                .map(|p| {
                    serde_json::json!({
                        "name": p.name(),
                        "description": p.description(),
                        "params": p.params(),
                    })
                })
                .collect();
            format!("{}\n", serde_json::to_string_pretty(&list)?)
        }
    };
    flexring_io::write_output(None, &text)?;
    Ok(())
}

fn modes(a: ModesArgs) -> Result<()> {
    let (params, _) = a.source.load()?;
    let basis = flexring::modes::ModalBasis::new(&params, a.speed_kmh, a.modes)?;
    let c = basis.coefficients();
    let text = match a.format {
        TableFormat::Table => format!(
            "{}coefficients at {} km/h; natural frequencies f_n at rest (Omega = 0)\n",
            flexring_io::modes_to_table(c),
            a.speed_kmh
        ),
        TableFormat::Csv => flexring_io::modes_to_csv(c),
        TableFormat::Json => flexring_io::modes_to_json(c),
    };
    flexring_io::write_output(a.out.as_deref(), &text)?;
    Ok(())
}
