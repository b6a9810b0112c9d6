//! `flexring`: the command-line tool of the flexible ring tire model.
// The doc comments below are clap help texts, where `[N]` is a unit, not a link.
#![allow(rustdoc::broken_intra_doc_links)]

mod args;
mod bench;
mod characterize;
mod estimate;
mod estimate_plot;
mod features;
mod figures;
mod fit;
#[cfg(feature = "fmu")]
mod fmu;
mod plots;
mod progress;
mod signal;
mod sweep;
mod tables;
mod tire;

use anyhow::{Result, bail};
use clap::Parser;
use flexring::{LoadCase, LoadModel, Model, ModelConfig, Params, PatchSpec, Preset};
use flexring_io::RunSummary;

use args::*;

fn main() {
    let cli = Cli::parse();
    // SIGINT and SIGTERM remove the temporary files of writes under way (a sweep stops after
    // its cases in progress and finishes its output instead).
    flexring_io::interrupt::install();
    let result = match cli.command {
        Command::Simulate(a) => simulate(a),
        Command::Signal(a) => signal::run(a),
        Command::Params(a) => params(a),
        Command::Presets(a) => presets(a),
        Command::Modes(a) => modes(a),
        Command::Bench(a) => bench::run(a.format == BenchFormat::Json, usize::from(a.samples)),
        Command::Figures(a) => figures::run(&a.out, a.format == TextFormat::Json),
        Command::Fit(a) => fit::run(a),
        Command::Characterize(a) => characterize::run(a),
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
    /// The lateral displacement and twist at the curves' angles (`--slip-angle-rad`).
    lateral: Option<(Vec<f64>, Vec<f64>)>,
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

/// Solves the case that `simulate` arguments describe (shared by `simulate` and `figures`),
/// with the lateral brush when a slip angle is given.
fn run_case(a: &SimulateArgs) -> Result<Run> {
    let s = a.model.setup()?;
    if s.config.speed_kmh > 0.0 && s.params.is_undamped() {
        eprintln!("note: {}", flexring::config::UNDAMPED_NOTE);
    }
    let mut model = Model::new(&s.params, s.config)?;
    let (summary, curves) = model.simulate(&s.case, a.points, s.y)?;
    let mut record = RunSummary::new(&summary, &model.contact_check(), s.y, &s.params, &s.source);
    let mut lateral = None;
    if let Some(alpha) = a.slip_angle_rad {
        let (mut brush, l) = flexring::lateral::LateralContact::of_solved(&model, &summary, alpha)?;
        let (mut u, mut theta) = (vec![0.0; curves.phi.len()], vec![0.0; curves.phi.len()]);
        brush.respond(&curves.phi, &mut u, &mut theta)?;
        record.lateral = Some(l);
        record.lateral_params = Some(flexring::lateral::LateralParams::of(&s.params));
        lateral = Some((u, theta));
    }
    Ok(Run {
        params: s.params,
        model,
        record,
        curves,
        lateral,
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
        DataFormat::Csv => flexring_io::curves_to_csv_with(
            &run.curves,
            run.lateral
                .as_ref()
                .map(|(u, t)| (u.as_slice(), t.as_slice())),
        ),
        DataFormat::Json => {
            let pressure: Vec<f64> = run
                .curves
                .phi
                .iter()
                .map(|p| run.model.pressure_at(*p))
                .collect();
            flexring_io::curves_to_json(
                &run.curves,
                &pressure,
                run.lateral
                    .as_ref()
                    .map(|(u, t)| (u.as_slice(), t.as_slice())),
                &run.record,
            )
        }
    };
    // The plots' data is checked before any output is written (a plot that cannot be drawn
    // does not leave --out replaced behind an error).
    let title = plots::case_title(&run.record, &run.params);
    let mut figures = vec![];
    if let Some(path) = &a.plot {
        let fig = plots::response_figure(&title, &[plots::Curve::new("", &run.curves, 0)]);
        figures.push((fig, path));
    }
    if let Some(path) = &a.plot_shape {
        let fig = plots::shape_figure(
            &title,
            &run.params,
            &[plots::Curve::new("deformed", &run.curves, 0)],
            run.record.summary.rim_lowering_m,
            a.shape_scale,
        );
        figures.push((fig, path));
    }
    for (fig, path) in &figures {
        flexring_plot::validate(fig, path)?;
    }
    flexring_io::write_output(a.out.as_deref(), &text)?;
    for (fig, path) in &figures {
        flexring_plot::render(fig, path)?;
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
