//! What the paper's parabola reads on signals of the contact that sits on the road
//! (BENCHMARKS.md, "The physical contact in real time"): a noiseless revolution made on the
//! unilateral contact (the tread layer, which the FE reference of `benchmarks/tread_fe.py`
//! confirms), estimated by the estimator on the parabola (`--load distributed`) and on the
//! unilateral contact. Every preset and sensor, 1000/3000/5000 N, free rolling, 60 km/h,
//! 10 kHz, 120 modes.
//!
//!     cargo run --release -p flexring --example parabola_on_contact

use flexring::inverse::estimate::{Estimator, EstimatorConfig, flags};
use flexring::sensor::{Sampling, SensorKind, SensorPlan};
use flexring::{LoadCase, LoadModel, Model, ModelConfig, Preset};

const MODES: usize = 120;
const SPEED_KMH: f64 = 60.0;
const FS: f64 = 10_000.0;

fn main() -> Result<(), flexring::Error> {
    println!(
        "| preset | sensor | Fz [N] | parabola: Fz error | its flags | unilateral: Fz error |"
    );
    println!("|---|---|---|---|---|---|");
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for preset in [Preset::Table2, Preset::Int1, Preset::Int2] {
        let p = preset.params();
        for kind in [
            SensorKind::Strain,
            SensorKind::Laser,
            SensorKind::Accelerometer,
        ] {
            let config = ModelConfig {
                speed_kmh: SPEED_KMH,
                modes: MODES,
                load_steps: 100,
            };
            let mut model = Model::new(&p, config)?;
            let mut plan = SensorPlan::new(&p, SPEED_KMH, MODES, kind, &Sampling::new(&p, FS))?;
            let estimator = |load| {
                let mut cfg = EstimatorConfig::new(kind);
                cfg.load = load;
                cfg.patch_modes = MODES;
                Estimator::new(&p, SPEED_KMH, cfg)
            };
            let mut parabola = estimator(LoadModel::Distributed)?;
            let mut contact = estimator(LoadModel::Unilateral)?;
            for fz in [1000.0, 3000.0, 5000.0] {
                let case = LoadCase {
                    fz_n: fz,
                    load: LoadModel::Unilateral,
                    ..LoadCase::default()
                };
                let second = if kind == SensorKind::Accelerometer {
                    plan.len()
                } else {
                    0
                };
                let (mut a, mut b) = (vec![0.0; plan.len()], vec![0.0; second]);
                plan.signal(&mut model, &case, &mut a, &mut b)?;
                let n = plan.samples_per_revolution().round() as usize;
                let e = parabola.estimate(&a[..n], FS, Some(SPEED_KMH))?;
                let u = contact.estimate(&a[..n], FS, Some(SPEED_KMH))?;
                let err = 100.0 * (e.fz_n / fz - 1.0);
                lo = lo.min(err);
                hi = hi.max(err);
                println!(
                    "| {} | {} | {fz} | {err:+.1} % | {} | {:+.3} % |",
                    preset.name(),
                    kind.name(),
                    flags::names(e.flags).collect::<Vec<_>>().join(", "),
                    100.0 * (u.fz_n / fz - 1.0)
                );
            }
        }
    }
    println!("\nthe parabola's Fz error: {lo:+.1} % to {hi:+.1} %");
    Ok(())
}
