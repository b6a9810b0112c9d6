//! The accuracy tables of BENCHMARKS.md: the model-based estimator against the feature-based
//! baseline, on INT1 strain, INT2 laser and Table 2 accelerometer revolutions (120 modes, 10 kHz, 300-5000 N, slip
//! -0.15..0.15, 20-100 km/h), for several noise levels and with a wrong k_w.
//!
//!     cargo run --release -p flexring --example estimator_accuracy

use flexring::inverse::estimate::Estimator;
use flexring::sensor::{SensorKind, add_noise};
use flexring::{Params, Preset};

/// These cases are the paper's model (the parabola): the signals and the estimator both.
const LOAD: flexring::LoadModel = flexring::LoadModel::Distributed;

/// The estimator's configuration for `kind` on the paper's model.
fn paper_config(
    kind: flexring::sensor::SensorKind,
) -> flexring::inverse::estimate::EstimatorConfig {
    let mut cfg = flexring::inverse::estimate::EstimatorConfig::new(kind);
    cfg.load = LOAD;
    cfg
}

struct Stats {
    fz: Vec<f64>,
    fx: Vec<f64>,
    l: Vec<f64>,
    bfz: Vec<f64>,
    bl: Vec<f64>,
}

fn run(truth: &Params, model_params: &Params, kind: SensorKind, noise: f64) -> Stats {
    let mut cfg = paper_config(kind);
    if let Some(m) = std::env::var("FLEXRING_MODES")
        .ok()
        .and_then(|s| s.parse().ok())
    {
        cfg.modes = m;
    }
    let mut est = Estimator::new(model_params, 0.0, cfg).unwrap();
    let mut st = Stats {
        fz: vec![],
        fx: vec![],
        l: vec![],
        bfz: vec![],
        bl: vec![],
    };
    let mut seed = 0;
    for fz in [300.0, 700.0, 1500.0, 3000.0, 5000.0] {
        for slip in [-0.15, -0.05, 0.0, 0.05, 0.15] {
            for kmh in [20.0, 60.0, 100.0] {
                let v: f64 = kmh;
                let fs = 10_000.0;
                let (mut a, s) =
                    flexring::sensor::record::revolution(truth, kind, fz, slip, v, LOAD).unwrap();
                let peak = a.iter().fold(0.0f64, |x, y| x.max(y.abs()));
                seed += 1;
                add_noise(&mut a, noise * peak, seed).unwrap();
                est.reset();
                if let Ok(e) = est.estimate(&a, fs, Some(v)) {
                    st.fz.push(100.0 * (e.fz_n - fz).abs() / fz);
                    st.fx.push(100.0 * (e.fx_n - s.fx_n).abs() / fz);
                    if std::env::var_os("FLEXRING_DEBUG").is_some()
                        && 100.0 * (e.fx_n - s.fx_n).abs() / fz > 3.0
                    {
                        eprintln!(
                            "{fz} N slip {slip} {kmh} km/h noise {noise} kw {}: Fx {} vs {} (se {:.1}) slip {:?} flags {} it {}",
                            model_params.k_w / truth.k_w,
                            e.fx_n,
                            s.fx_n,
                            e.fx_se_n,
                            e.slip,
                            e.flags,
                            e.iterations
                        );
                    }
                    st.l.push(
                        100.0 * (e.contact_length_m - s.contact_length_m).abs()
                            / s.contact_length_m,
                    );
                }
                if let Ok(bl) = est.baseline(&a, fs, v) {
                    st.bfz.push(100.0 * (bl.fz_n - fz).abs() / fz);
                    st.bl.push(
                        100.0 * (bl.contact_length_m - s.contact_length_m).abs()
                            / s.contact_length_m,
                    );
                }
            }
        }
    }
    st
}

fn mm(x: &[f64]) -> String {
    if x.is_empty() {
        return "-".into();
    }
    let mean = x.iter().sum::<f64>() / x.len() as f64;
    let max = x.iter().fold(0.0f64, |a, b| a.max(*b));
    format!("{mean:.2} / {max:.2}")
}

fn main() {
    println!(
        "| tire, sensor | noise | k_w | model Fz err % | model Fx err % of Fz | model L err % | baseline Fz err % | baseline L err % |"
    );
    println!("|---|---|---|---|---|---|---|---|");
    for (preset, kind) in [
        (Preset::Int1, SensorKind::Strain),
        (Preset::Int2, SensorKind::Laser),
        (Preset::Table2, SensorKind::Accelerometer),
    ] {
        let truth = preset.params();
        let mut wrong = truth;
        wrong.k_w *= 1.1;
        for (noise, params, label) in [
            (0.005, truth, "true"),
            (0.01, truth, "true"),
            (0.02, truth, "true"),
            (0.05, truth, "true"),
            (0.01, wrong, "+10 %"),
        ] {
            let s = run(&truth, &params, kind, noise);
            println!(
                "| {} {} | {:.1} % | {label} | {} | {} | {} | {} | {} |",
                preset.name(),
                kind.name(),
                noise * 100.0,
                mm(&s.fz),
                mm(&s.fx),
                mm(&s.l),
                mm(&s.bfz),
                mm(&s.bl)
            );
        }
    }
    println!("\n(mean / max over 75 revolutions per row: 5 loads x 5 slips x 3 speeds)");
}
