//! Which parameter mismatches the misfit test detects (BENCHMARKS.md): revolutions made with
//! one parameter off by ±5/10/20 % (k_w, k_v, p0, ei), estimated with the nominal tire.
//! For each: the fraction flagged `misfit`, and the mean Fz and Fx errors. INT1 strain gauge
//! and INT1 accelerometer, 1500 N, slip −0.03, 60 km/h, 10 kHz, 120 modes, 1 % noise of the
//! range, 20 seeds per row.
//!
//!     cargo run --release -p flexring --example mismatch

use flexring::inverse::estimate::{Estimator, flags};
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

const SEEDS: u64 = 20;

/// Flagged fraction, mean Fz error [%], mean Fx error [% of Fz].
fn row(truth: &Params, nominal: &Params, kind: SensorKind) -> (f64, f64, f64) {
    let (v, fs, fz, slip) = (60.0, 10_000.0, 1500.0, -0.03);
    let (a, s) = flexring::sensor::record::revolution(truth, kind, fz, slip, v, LOAD).unwrap();
    let (lo, hi) = a
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(x, y), w| {
            (x.min(*w), y.max(*w))
        });
    let mut est = Estimator::new(nominal, v, paper_config(kind)).unwrap();
    let (mut flagged, mut efz, mut efx) = (0, 0.0, 0.0);
    for seed in 0..SEEDS {
        let mut y = a.clone();
        add_noise(&mut y, 0.01 * (hi - lo), seed).unwrap();
        match est.estimate(&y, fs, Some(v)) {
            Ok(e) => {
                if e.flags & flags::MISFIT != 0 {
                    flagged += 1;
                }
                efz += (e.fz_n - fz) / fz;
                efx += (e.fx_n - s.fx_n) / fz;
            }
            Err(_) => flagged += 1,
        }
    }
    let n = SEEDS as f64;
    (flagged as f64 / n, 100.0 * efz / n, 100.0 * efx / n)
}

fn main() {
    let nominal = Preset::Int1.params();
    for kind in [SensorKind::Strain, SensorKind::Accelerometer] {
        println!(
            "\nINT1 {}, 1500 N, slip -0.03, 60 km/h, 1 % noise ({SEEDS} revolutions per row)\n",
            kind.name()
        );
        println!(
            "| parameter | off by | flagged misfit | mean Fz error | mean Fx error (% of Fz) |"
        );
        println!("|---|---:|---:|---:|---:|");
        let (f, ez, ex) = row(&nominal, &nominal, kind);
        println!(
            "| none | 0 % | {:.0} % | {ez:+.2} % | {ex:+.2} % |",
            100.0 * f
        );
        for key in ["k_w", "k_v", "p0", "ei"] {
            for pct in [-20.0, -10.0, -5.0, 5.0, 10.0, 20.0] {
                let mut truth = nominal;
                truth
                    .set(key, nominal.get(key).unwrap() * (1.0 + pct / 100.0))
                    .unwrap();
                let (f, ez, ex) = row(&truth, &nominal, kind);
                println!(
                    "| {key} | {pct:+.0} % | {:.0} % | {ez:+.2} % | {ex:+.2} % |",
                    100.0 * f
                );
            }
        }
    }
}
