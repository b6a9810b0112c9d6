//! The command line: every command's flags (clap), their help texts and formats.
// The doc comments below are clap help texts, where `[N]` is a unit, not a link.
#![allow(rustdoc::broken_intra_doc_links)]

use crate::tire::ParamSource;
use anyhow::Result;
use clap::{Args, Parser, Subcommand, ValueEnum};
use flexring::LoadModel;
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
pub(crate) struct Cli {
    #[command(subcommand)]
    pub(crate) command: Command,
}

#[derive(Subcommand)]
pub(crate) enum Command {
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
        long_about = format!("Estimate Fz, slip, Fx, the contact patch and the rim lowering, once \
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
{}", crate::tables::estimate_output_help())
    )]
    Estimate(EstimateArgs),
    /// Contact-patch features (entry, exit, contact length, peaks) of a signal file, measured
    /// or simulated: one revolution around the first patch passage. Angles are fixed-frame
    /// for records against phi_rad, and counted from the patch centre for records against time.
    Features(FeaturesArgs),
    /// Fit ring parameters (EI, k_w, k_v, k_x, ...) to measured records: sensor signals and
    /// lab sheets (`fz_n,deflection_m`; `fz_n,p0_pa,contact_length_m`;
    /// `mode,natural_frequency_hz`; `slip,fx_n` with `# fz_n=`), in one cost.
    Fit(FitArgs),
    /// A tire's standard characteristics from its parameters: deflection and vertical
    /// stiffness at a load, contact length, slip stiffness, loaded and effective rolling
    /// radius, natural frequencies; and its lab sheets (--out-dir), which `fit` reads.
    Characterize(CharacterizeArgs),
    /// Solve many cases (a grid or a case table: tire x load x slip or force x speed) into one
    /// table, Parquet or CSV, one row per case: the pre-calibration data set.
    Sweep(SweepArgs),
    /// Regenerate the figures of the paper's section 3 (SVG, PNG and CSV per panel, index.md).
    Figures(FiguresArgs),
    /// Pack the two FMUs (virtual sensor, estimator), FMI 2.0 and 3.0, into a folder.
    #[cfg(feature = "fmu")]
    Fmu(FmuArgs),
}

/// How a record's columns are read: by name and unit (`fit`, `features`, `estimate`).
#[derive(Args, Clone, Default)]
pub(crate) struct ColumnArgs {
    /// The time column (default: `t_s`, or a `Time [unit]` column).
    #[arg(long, value_name = "NAME")]
    pub(crate) time_column: Option<String>,
    /// The signal column (default: `strain`, `dz_m`, `w_m`, `a_r_mps2`, or e.g. a
    /// `Strain [unit]` column).
    #[arg(long, value_name = "NAME")]
    pub(crate) signal_column: Option<String>,
    /// The time column's unit: s, ms or us (default: from the column's `[unit]`, else s).
    #[arg(long, value_name = "UNIT")]
    pub(crate) time_unit: Option<String>,
    /// The signal column's unit: strain 1, ue or um/m; laser m, mm or um; accelerometer
    /// mps2 or g (default: from the column's `[unit]`, else SI).
    #[arg(long, value_name = "UNIT")]
    pub(crate) signal_unit: Option<String>,
    /// The sensor (default: from the signal column's name).
    #[arg(long, value_enum)]
    pub(crate) sensor: Option<SensorArg>,
}

impl ColumnArgs {
    pub(crate) fn options(&self) -> flexring_io::reader::ColumnOptions {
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
    pub(crate) fn open(&self, path: &str) -> Result<flexring_io::reader::FileReader> {
        let r = flexring_io::open_record(path, &self.options())?;
        if let Some(n) = r.note() {
            eprintln!("note: {n}");
        }
        Ok(r)
    }
}

/// The load model from its name (`LoadModel::ALL`'s names, listed by `--help`).
pub(crate) fn load_model_parser() -> impl clap::builder::TypedValueParser<Value = LoadModel> {
    use clap::builder::TypedValueParser;
    clap::builder::PossibleValuesParser::new(LoadModel::ALL.map(LoadModel::name))
        .map(|name: String| LoadModel::from_name(&name).expect("one of the possible values"))
}

#[derive(Clone, Copy, ValueEnum, PartialEq, Eq)]
pub(crate) enum DataFormat {
    Csv,
    Json,
}

/// The tire and load case, shared by `simulate` and `signal`.
#[derive(Args, Clone)]
pub(crate) struct ModelArgs {
    #[command(flatten)]
    pub(crate) source: ParamSource,
    /// Vertical load Fz [N].
    #[arg(long, alias = "fz", default_value_t = flexring::config::FZ_N)]
    pub(crate) fz_n: f64,
    /// Slip ratio, SAE/ISO sign: traction positive, braking negative [-].
    #[arg(long, default_value_t = 0.0)]
    pub(crate) slip: f64,
    /// Rolling speed [km/h] (simulate: default 0, at rest; signal: required, > 0).
    #[arg(long, value_name = "KMH")]
    pub(crate) speed_kmh: Option<f64>,
    /// Contact load model: the pressure of a patch that sits on the road through its tread
    /// (unilateral, the default), the paper's parabola (distributed), or a point force
    /// (concentrated). With a given patch (--patch-half-angle-rad, --patch-length-m) the
    /// default is the paper's parabola.
    #[arg(long, value_parser = load_model_parser())]
    pub(crate) load: Option<LoadModel>,
    /// Contact patch half-angle phi_r [rad] (default: self-consistent geometric rule).
    #[arg(
        long,
        alias = "patch-half-angle",
        value_name = "RAD",
        conflicts_with = "patch_length_m"
    )]
    pub(crate) patch_half_angle_rad: Option<f64>,
    /// Contact patch length on the road [m] (default: geometric rule).
    #[arg(long, alias = "patch-length", value_name = "M")]
    pub(crate) patch_length_m: Option<f64>,
    /// Highest mode number kept (default: the converged rule, max(120, 8*sqrt(p0 b R^3/EI)),
    /// e.g. 121 for table2, 674 for int1; the paper's figures use 30).
    #[arg(long)]
    pub(crate) modes: Option<usize>,
    /// Load steps N_phi of the discrete approach (default: max(100, 2*modes*0.6/pi), so that
    /// the discrete load does not show through).
    #[arg(long)]
    pub(crate) load_steps: Option<usize>,
    /// Strain/accelerometer offset y from the ring mid-surface, outward [m] (default -h/2,
    /// the inner liner).
    #[arg(long, alias = "sensor-offset", value_name = "M")]
    pub(crate) sensor_offset_m: Option<f64>,
}

#[derive(Args, Clone)]
#[command(allow_negative_numbers = true)]
pub(crate) struct SimulateArgs {
    #[command(flatten)]
    pub(crate) model: ModelArgs,
    /// Slip angle [rad], ISO 8855 (positive: the wheel moves to its left; Fy < 0): adds the
    /// lateral brush's fy_n, mz_nm, pneumatic_trail_m, cornering_stiffness_n_per_rad to the
    /// summary and the columns u_m (lateral displacement), theta_rad (twist). The
    /// out-of-plane keys (ei_lat, gj, k_y, k_theta, k_y_tread) take --set; by default they
    /// are derived from the tire (docs/model.md, "Out of the plane").
    #[arg(long, value_name = "RAD")]
    pub(crate) slip_angle_rad: Option<f64>,
    /// Output points, uniform over [-pi, pi) starting at -pi.
    #[arg(long, default_value_t = 360)]
    pub(crate) points: usize,
    /// Output format.
    #[arg(long, value_enum, default_value = "csv")]
    pub(crate) format: DataFormat,
    /// Output file (default: standard output).
    #[arg(long, value_name = "FILE")]
    pub(crate) out: Option<PathBuf>,
    /// Also plot w, v and strain against phi as stacked panels (.svg or .png).
    #[arg(long, value_name = "FILE")]
    pub(crate) plot: Option<PathBuf>,
    /// Also draw the deformed ring over the undeformed one and the road line (.svg or .png).
    #[arg(long, value_name = "FILE")]
    pub(crate) plot_shape: Option<PathBuf>,
    /// Scale factor of the displacements in --plot-shape (1 = true scale).
    #[arg(long, value_name = "K", default_value_t = 1.0)]
    pub(crate) shape_scale: f64,
}

#[derive(Clone, Copy, ValueEnum, PartialEq, Eq)]
pub(crate) enum SensorArg {
    Strain,
    Laser,
    Accel,
}

#[derive(Args, Clone)]
#[command(allow_negative_numbers = true)]
pub(crate) struct SignalArgs {
    /// The sensor: strain gauge, rim laser or accelerometer on the inner liner.
    #[arg(long, value_enum)]
    pub(crate) sensor: SensorArg,
    #[command(flatten)]
    pub(crate) model: ModelArgs,
    /// Sample rate [Hz].
    #[arg(long, alias = "sample-rate", value_name = "HZ")]
    pub(crate) sample_rate_hz: f64,
    /// Record length in revolutions (need not be whole).
    #[arg(long, default_value_t = 1.0)]
    pub(crate) revolutions: f64,
    /// Fixed-frame angle of the sensor at t = 0 [rad] (default -pi: the top, so the patch
    /// passes mid-revolution).
    #[arg(long, alias = "mount-angle", value_name = "RAD", default_value_t = -std::f64::consts::PI)]
    pub(crate) mount_angle_rad: f64,
    /// Standard deviation of added Gaussian noise, in the signal's unit.
    #[arg(long, value_name = "STD")]
    pub(crate) noise: Option<f64>,
    /// Seed of the noise.
    #[arg(long, default_value_t = 0)]
    pub(crate) seed: u64,
    /// Quantisation step (ADC resolution), in the signal's unit.
    #[arg(long, value_name = "STEP")]
    pub(crate) quantize: Option<f64>,
    /// Add gravity to the accelerometer reading.
    #[arg(long)]
    pub(crate) gravity: bool,
    /// Extract the contact-patch features of the first revolution (printed to standard
    /// error as JSON with --format csv; always in the JSON output).
    #[arg(long)]
    pub(crate) features: bool,
    /// Output format.
    #[arg(long, value_enum, default_value = "csv")]
    pub(crate) format: DataFormat,
    /// Output file (default: standard output).
    #[arg(long, value_name = "FILE")]
    pub(crate) out: Option<PathBuf>,
    /// Also plot the signal against time (.svg or .png).
    #[arg(long, value_name = "FILE")]
    pub(crate) plot: Option<PathBuf>,
    /// Slip angle [rad], ISO 8855: the lateral brush runs (its Fy, Mz in the summary) and the
    /// sensor reads the out-of-plane ring too: a strain gauge pair at +-(--sensor-offset-lat-m)
    /// gives the column strain_diff (left minus right) beside strain (the pair's mean, the
    /// in-plane strain); the accelerometer adds the column a_y_mps2.
    #[arg(long, value_name = "RAD")]
    pub(crate) slip_angle_rad: Option<f64>,
    /// A strain gauge pair's offset across the width from the centreline [m], its left gauge
    /// at +M (ISO y) and its right at -M: 0 < M <= half the belt's width (with
    /// --slip-angle-rad and --sensor strain).
    #[arg(long, value_name = "M", default_value_t = 0.0)]
    pub(crate) sensor_offset_lat_m: f64,
}

#[derive(Args)]
pub(crate) struct EstimateArgs {
    #[command(flatten)]
    pub(crate) source: ParamSource,
    #[command(flatten)]
    pub(crate) columns: ColumnArgs,
    /// The record (CSV or Parquet): a time and one signal column (`t_s`, `strain`, `dz_m`,
    /// `w_m` or `a_r_mps2`, or see --time-column), and optionally `p0_pa` (the pressure per
    /// sample) and `wheel_angle_rad` or `speed_kmh` (the wheel's angle or speed per sample:
    /// each revolution then takes its angle from it); `phi_rad` and `a_t_mps2` are not used.
    /// `-` or none: standard input.
    #[arg(long, value_name = "FILE")]
    pub(crate) input: Option<String>,
    /// Sample rate [Hz] (default: the record's `# sample_rate_hz=` line, as `signal` writes
    /// it, or else the median step of the first 16 `t_s`).
    #[arg(long, alias = "sample-rate", value_name = "HZ")]
    pub(crate) sample_rate_hz: Option<f64>,
    /// Rolling speed [km/h], when known and constant (default: each revolution's own, from
    /// its patch passages and its neighbours').
    #[arg(long)]
    pub(crate) speed_kmh: Option<f64>,
    /// Inflation pressure [Pa] of the whole record (overrides the tire's `p0`). A `p0_pa`
    /// column (a TPMS reading) instead gives it per sample: each revolution is estimated at
    /// its passage's pressure, within half to one and a half times the tire's `p0`.
    #[arg(long, alias = "p0", value_name = "PA")]
    pub(crate) p0_pa: Option<f64>,
    /// The lowest speed followed [km/h]: it sizes the buffers (the longest revolution).
    #[arg(long, default_value_t = flexring::config::MIN_SPEED_KMH)]
    pub(crate) min_speed_kmh: f64,
    /// The largest acceleration of the wheel [m/s^2]: a revolution whose length implies more
    /// is flagged `speed_change`.
    #[arg(long, default_value_t = flexring::config::MAX_ACCELERATION_MPS2)]
    pub(crate) max_acceleration_mps2: f64,
    /// Output: CSV lines, or JSON lines.
    #[arg(long, value_enum, default_value = "csv")]
    pub(crate) format: DataFormat,
    /// Harmonics compared by the estimator.
    #[arg(long, default_value_t = flexring::config::HARMONICS)]
    pub(crate) modes: usize,
    /// Modes of the geometric patch table, as the model of the signal (default: the converged
    /// rule, as `signal`).
    #[arg(long)]
    pub(crate) patch_modes: Option<usize>,
    /// Contact load model of the estimator's solves (as `simulate --load`; default: the
    /// record's `# load=` line, else unilateral).
    #[arg(long, value_parser = load_model_parser())]
    pub(crate) load: Option<LoadModel>,
    /// The accelerometer's record includes gravity (as `signal --gravity`, whose `# gravity=true`
    /// line also turns this on): the model adds its once-per-revolution `g cos(phi)`.
    #[arg(long)]
    pub(crate) gravity: bool,
    /// Self-calibration: track these tire keys while estimating (comma-separated, of ei,
    /// k_w, k_v, k_x, p0, k_t, e_t, t_t): every revolution reports `track_<key>` and
    /// `track_<key>_se`, and its loads use the tracked tire. The load must vary (and the slip,
    /// for k_x): where the revolutions in memory do not fix a key, they are flagged
    /// `track_unidentifiable` and the values hold.
    #[arg(long, value_name = "KEYS", value_delimiter = ',')]
    pub(crate) track: Vec<String>,
    /// The tracker's memory [revolutions]: what it learned that long ago weighs 1/e
    /// (forgetting factor 1 - 1/N).
    #[arg(long, value_name = "N", default_value_t = flexring::inverse::track::TrackConfig::default().memory_revs)]
    pub(crate) track_memory_revs: f64,
    /// The tracker's saved state (JSON): read when it exists (the tracking starts from what
    /// an earlier trip learned; the same --track keys), written at the end.
    #[arg(long, value_name = "FILE", requires = "track")]
    pub(crate) track_state: Option<PathBuf>,
    /// Also plot the estimated loads against time and, with --track, each tracked key with
    /// its band of two standard errors (.svg or .png).
    #[arg(long, value_name = "FILE")]
    pub(crate) plot: Option<PathBuf>,
    /// The lateral offset [m] of a gauge pair's gauges (at +-M across the width), for a
    /// `strain_diff` column (default: the record's `# sensor_offset_lat_m=` line, as `signal`
    /// writes it). With a lateral column (`strain_diff` beside a strain, `a_y_mps2` beside
    /// an acceleration) every revolution also gets its slip angle, Fy and Mz; beside
    /// `strain_diff` the `strain` column is the pair's mean, the in-plane strain (as `signal`
    /// writes it: `(left + right)/2`, and `strain_diff = left - right`).
    #[arg(long, value_name = "M")]
    pub(crate) sensor_offset_lat_m: Option<f64>,
}

#[derive(Args)]
pub(crate) struct FeaturesArgs {
    #[command(flatten)]
    pub(crate) source: ParamSource,
    #[command(flatten)]
    pub(crate) columns: ColumnArgs,
    /// The signal: a CSV with `t_s` or `phi_rad` and one of `strain`, `dz_m`/`w_m`,
    /// `a_r_mps2` (as `flexring signal` writes it, or measured).
    #[arg(long, value_name = "FILE")]
    pub(crate) input: PathBuf,
    /// Rolling speed [km/h], when the file has no `# speed_kmh=` line.
    #[arg(long)]
    pub(crate) speed_kmh: Option<f64>,
    /// Output format: a JSON object, or CSV (a header of the keys and one row).
    #[arg(long, value_enum, default_value = "json")]
    pub(crate) format: DataFormat,
    /// Output file (default: standard output).
    #[arg(long, value_name = "FILE")]
    pub(crate) out: Option<PathBuf>,
}

#[derive(Clone, Copy, ValueEnum, PartialEq, Eq)]
pub(crate) enum ReportFormat {
    Toml,
    Json,
}

#[derive(Args)]
pub(crate) struct FitArgs {
    #[command(flatten)]
    pub(crate) source: ParamSource,
    #[command(flatten)]
    pub(crate) columns: ColumnArgs,
    /// A record: a CSV as `flexring signal` writes it. Conditions missing from its `# key=value`
    /// lines can follow the name: `FILE:fz_n=500,speed_kmh=10,slip=0`. Repeatable.
    #[arg(long, value_name = "FILE", required = true)]
    pub(crate) data: Vec<String>,
    /// The parameters to fit, comma separated (ei, k_w, k_v, k_x, c_w, c_v, mu_s, mu_d, p0;
    /// from records with a lateral channel also ei_lat, gj, k_y, k_theta, k_y_tread).
    #[arg(long, value_name = "KEYS")]
    pub(crate) fit: String,
    /// Also fit every record's angular offset.
    #[arg(long)]
    pub(crate) fit_offset: bool,
    /// Also fit every record's contact patch half-angle.
    #[arg(long)]
    pub(crate) fit_patch: bool,
    /// Highest mode number of the model (default: the converged rule, as `signal`).
    #[arg(long)]
    pub(crate) modes: Option<usize>,
    /// Load steps of the model (default: from the modes).
    #[arg(long)]
    pub(crate) load_steps: Option<usize>,
    /// Contact load model of the fit's solves (as `simulate --load`; default: the records'
    /// `# load=` lines, else unilateral).
    #[arg(long, value_parser = load_model_parser())]
    pub(crate) load: Option<LoadModel>,
    /// Number of starts of the multi-start (1 to 3).
    #[arg(long, default_value_t = 3, value_parser = clap::value_parser!(u8).range(1..=3))]
    pub(crate) starts: u8,
    /// Output: the fitted parameter set as TOML (loadable by --params), or a JSON report.
    #[arg(long, value_enum, default_value = "toml")]
    pub(crate) format: ReportFormat,
    /// Output file (default: standard output).
    #[arg(long, value_name = "FILE")]
    pub(crate) out: Option<PathBuf>,
    /// Plot measured against fitted signals, with residuals (.svg or .png).
    #[arg(long, value_name = "FILE")]
    pub(crate) plot: Option<PathBuf>,
}

#[derive(Args)]
pub(crate) struct FiguresArgs {
    /// Output folder (created if missing).
    #[arg(long, value_name = "DIR", default_value = "figures")]
    pub(crate) out: PathBuf,
    /// `json` also prints the index of the figures (figures.json) to standard output.
    #[arg(long, value_enum, default_value = "text")]
    pub(crate) format: TextFormat,
}

#[derive(Clone, Copy, ValueEnum, PartialEq, Eq)]
pub(crate) enum TextFormat {
    Text,
    Json,
}

#[derive(Clone, Copy, ValueEnum, PartialEq, Eq)]
pub(crate) enum ParamsFormat {
    Toml,
    Json,
}

#[derive(Args)]
pub(crate) struct ParamsArgs {
    #[command(flatten)]
    pub(crate) source: ParamSource,
    /// Output format: a TOML parameter file (loadable by --params), or JSON (the keys of
    /// every interface, SI units).
    #[arg(long, value_enum, default_value = "toml")]
    pub(crate) format: ParamsFormat,
    /// Output file (default: standard output).
    #[arg(long, value_name = "FILE")]
    pub(crate) out: Option<PathBuf>,
}

#[derive(Args)]
pub(crate) struct PresetsArgs {
    /// Output format.
    #[arg(long, value_enum, default_value = "text")]
    pub(crate) format: TextFormat,
}

#[derive(Clone, Copy, ValueEnum, PartialEq, Eq)]
pub(crate) enum TableFormat {
    Table,
    Csv,
    Json,
}

#[derive(Args)]
#[command(allow_negative_numbers = true)]
pub(crate) struct ModesArgs {
    #[command(flatten)]
    pub(crate) source: ParamSource,
    /// Rolling speed [km/h] of the coefficients k_n, M_n, G_n, C_n, A_n and n*gamma_n (they
    /// depend on it); the natural frequencies are always those at rest (Omega = 0).
    #[arg(long, default_value_t = 0.0)]
    pub(crate) speed_kmh: f64,
    /// Highest mode number.
    #[arg(long, default_value_t = flexring::config::PAPER_MODES)]
    pub(crate) modes: usize,
    /// Output format.
    #[arg(long, value_enum, default_value = "table")]
    pub(crate) format: TableFormat,
    /// Output file (default: standard output).
    #[arg(long, value_name = "FILE")]
    pub(crate) out: Option<PathBuf>,
}

#[derive(Args)]
pub(crate) struct CharacterizeArgs {
    #[command(flatten)]
    pub(crate) source: ParamSource,
    /// The load of the characteristics [N]; the sheets' loads are fractions of it.
    #[arg(long, default_value_t = flexring::config::FZ_N)]
    pub(crate) fz_n: f64,
    /// Contact load model of the solves (as `simulate --load`).
    #[arg(long, value_parser = load_model_parser())]
    pub(crate) load: Option<LoadModel>,
    /// Highest mode number (default: the converged rule, as `fit`'s).
    #[arg(long)]
    pub(crate) modes: Option<usize>,
    /// Output format.
    #[arg(long, value_enum, default_value = "text")]
    pub(crate) format: TextFormat,
    /// Write the lab sheets into this folder (deflection.csv, footprint.csv, modes.csv,
    /// slip_curve.csv; refused where they exist): `fit --data` reads them.
    #[arg(long, value_name = "DIR")]
    pub(crate) out_dir: Option<PathBuf>,
    /// Also plot the sheets (.svg or .png).
    #[arg(long, value_name = "FILE")]
    pub(crate) plot: Option<PathBuf>,
}

#[derive(Clone, Copy, ValueEnum, PartialEq, Eq)]
pub(crate) enum BenchFormat {
    Text,
    Json,
}

#[derive(Args)]
pub(crate) struct BenchArgs {
    /// Output format.
    #[arg(long, value_enum, default_value = "text")]
    pub(crate) format: BenchFormat,
    /// Timing samples per measurement (the median is reported), 1 to 10000.
    #[arg(long, default_value_t = 101, value_parser = clap::value_parser!(u16).range(1..=10_000))]
    pub(crate) samples: u16,
}

#[derive(Clone, Copy, ValueEnum, PartialEq, Eq)]
pub(crate) enum SweepFormat {
    Parquet,
    Csv,
}

#[derive(Args)]
#[command(allow_negative_numbers = true)]
pub(crate) struct SweepArgs {
    #[command(flatten)]
    pub(crate) source: ParamSource,
    /// An axis of the grid, KEY=SPEC (repeatable): SPEC is start:stop:count (both ends
    /// included) or v1,v2,...; KEY is fz_n, slip, fx_n (a target force: the slip is solved
    /// for), speed_kmh, preset (names), slip_angle_rad (ISO 8855: adds the lateral brush's
    /// columns fy_n, mz_nm, pneumatic_trail_m, cornering_stiffness_n_per_rad, ...) or a
    /// parameter key (p0, k_w, ...). The cases are the Cartesian product, the first axis
    /// varying slowest: put the tire and speed axes first and fz_n, slip last.
    #[arg(long = "grid", value_name = "KEY=SPEC")]
    pub(crate) grid: Vec<String>,
    /// A case table instead of a grid (CSV or Parquet): one case per row, columns named as
    /// the grid's keys.
    #[arg(long, value_name = "FILE", conflicts_with = "grid")]
    pub(crate) cases: Option<String>,
    /// Vertical load [N] of the cases whose axes do not give it.
    #[arg(long, default_value_t = flexring::config::FZ_N)]
    pub(crate) fz_n: f64,
    /// Slip ratio [-] of the cases whose axes give neither slip nor fx_n.
    #[arg(long, default_value_t = 0.0)]
    pub(crate) slip: f64,
    /// Rolling speed [km/h] of the cases whose axes do not give it.
    #[arg(long, default_value_t = 0.0)]
    pub(crate) speed_kmh: f64,
    /// Contact load model (as `simulate --load`).
    #[arg(long, value_parser = crate::args::load_model_parser(), default_value = flexring::LoadModel::DEFAULT.name())]
    pub(crate) load: LoadModel,
    /// Highest mode number (default: the converged rule of each case's tire, as `simulate`).
    #[arg(long)]
    pub(crate) modes: Option<usize>,
    /// Load steps (default: from the modes, as `simulate`).
    #[arg(long)]
    pub(crate) load_steps: Option<usize>,
    /// Strain and sensor offset from the mid-surface, outward [m] (default -h/2).
    #[arg(long, value_name = "M")]
    pub(crate) sensor_offset_m: Option<f64>,
    /// Add one sampled revolution of this sensor as list columns (as `flexring signal`,
    /// mounted at -pi; Parquet only) and its contact-patch features.
    #[arg(long, value_enum)]
    pub(crate) signal: Option<SensorArg>,
    /// The contact-patch features (as `signal --features`) of a strain revolution, or of the
    /// --signal one.
    #[arg(long)]
    pub(crate) features: bool,
    /// Sample rate of the signal and features [Hz].
    #[arg(
        long,
        alias = "sample-rate",
        value_name = "HZ",
        default_value_t = 10_000.0
    )]
    pub(crate) sample_rate_hz: f64,
    /// Add w, v and strain on --points angles as list columns (Parquet only).
    #[arg(long)]
    pub(crate) curves: bool,
    /// Points of the curves, uniform over [-pi, pi) from -pi (as `simulate --points`).
    #[arg(long, default_value_t = 360)]
    pub(crate) points: usize,
    /// Output format (default: parquet for an --out ending in .parquet, else csv).
    #[arg(long, value_enum)]
    pub(crate) format: Option<SweepFormat>,
    /// Output file (default: standard output, CSV only). Written atomically; on Ctrl-C it
    /// holds the chunks done.
    #[arg(long, value_name = "FILE")]
    pub(crate) out: Option<PathBuf>,
    /// Also plot one output column against one axis (.svg or .png): one curve per
    /// combination of the other axes (at most 12), e.g. Fx against slip at each load.
    #[arg(long, value_name = "FILE")]
    pub(crate) plot: Option<PathBuf>,
    /// The plot's x axis: a grid axis (default: the last one, the fastest).
    #[arg(long, value_name = "KEY")]
    pub(crate) plot_x: Option<String>,
    /// The plot's y axis: an output column.
    #[arg(long, value_name = "COLUMN", default_value = "fx_n")]
    pub(crate) plot_y: String,
    /// Threads (default: every core; at most 1024). The rows are the same whatever the number.
    #[arg(long)]
    pub(crate) threads: Option<u16>,
    /// Cases per chunk (a Parquet row group; memory is bounded by it), rounded up to a
    /// multiple of 64. Default: 65536, or with signals or curves as many as keep their lists
    /// within 64 MB (from 64 to 1024).
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=10_000_000))]
    pub(crate) chunk_size: Option<u32>,
}

#[cfg(feature = "fmu")]
#[derive(Args)]
pub(crate) struct FmuArgs {
    /// Output folder: the FMI 2.0 FMUs go in it, the FMI 3.0 ones in its `fmi3/` (created if
    /// missing; only the four `.fmu` files are written, nothing else is touched).
    #[arg(long, value_name = "DIR", default_value = "fmu")]
    pub(crate) out: PathBuf,
    /// Pack this FMU library instead of the one built with this binary, e.g. one built for
    /// another platform with `cargo build --release -p flexring-fmu --target ...`.
    #[arg(long, value_name = "FILE")]
    pub(crate) lib: Option<PathBuf>,
    /// The library's platform, as an FMI 3.0 tuple (x86_64-linux, x86_64-windows,
    /// x86_64-darwin, aarch64-darwin) or FMI 2.0 folder (linux64, win64) (default: this
    /// host's; required with --lib for another platform).
    #[arg(long, value_name = "NAME")]
    pub(crate) platform: Option<String>,
}
