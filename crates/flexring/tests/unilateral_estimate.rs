//! Self-consistency of the estimator on the unilateral contact (issue: "physical contact in
//! real time", item 3): a revolution made by the sensor model on the unilateral contact,
//! with noise of 0.1 % of its range, estimated on the same contact, gives back its load:
//! every preset, every sensor, free rolling and braking.

use flexring::inverse::estimate::{Estimator, EstimatorConfig};
use flexring::sensor::{Sampling, SensorKind, SensorPlan, add_noise};
use flexring::{LoadCase, LoadModel, Model, ModelConfig, Preset};

const MODES: usize = 120;
const SPEED_KMH: f64 = 60.0;
const FS: f64 = 10_000.0;

#[test]
fn a_unilateral_record_is_estimated_back_on_every_preset_and_sensor() {
    let mut table = vec![];
    for (preset, fz) in [
        (Preset::Table2, 3000.0),
        (Preset::Int1, 1500.0),
        (Preset::Int2, 3000.0),
    ] {
        let p = preset.params();
        for kind in [
            SensorKind::Strain,
            SensorKind::Laser,
            SensorKind::Accelerometer,
        ] {
            let mut model = Model::new(
                &p,
                ModelConfig {
                    speed_kmh: SPEED_KMH,
                    modes: MODES,
                    load_steps: 100,
                },
            )
            .unwrap();
            let mut plan =
                SensorPlan::new(&p, SPEED_KMH, MODES, kind, &Sampling::new(&p, FS)).unwrap();
            let mut cfg = EstimatorConfig::new(kind);
            cfg.load = LoadModel::Unilateral;
            cfg.patch_modes = MODES;
            let mut est = Estimator::new(&p, SPEED_KMH, cfg).unwrap();
            for slip in [0.0, -0.05] {
                let case = LoadCase {
                    fz_n: fz,
                    slip,
                    load: LoadModel::Unilateral,
                    ..LoadCase::default()
                };
                let second = if kind == SensorKind::Accelerometer {
                    plan.len()
                } else {
                    0
                };
                let (mut a, mut b) = (vec![0.0; plan.len()], vec![0.0; second]);
                let truth = plan.signal(&mut model, &case, &mut a, &mut b).unwrap();
                let n = plan.samples_per_revolution().round() as usize;
                let range = a.iter().fold(f64::MIN, |m, v| m.max(*v))
                    - a.iter().fold(f64::MAX, |m, v| m.min(*v));
                let mut fx_sum = 0.0;
                let revolutions = 6;
                let mut worst = (0.0f64, 0.0f64, 0.0f64);
                for seed in 0..revolutions {
                    let mut r = a[..n].to_vec();
                    add_noise(&mut r, 1e-3 * range, seed).unwrap();
                    let e = est.estimate(&r, FS, Some(SPEED_KMH)).unwrap();
                    let what = format!(
                        "{} {} slip {slip} seed {seed}: {e:?}",
                        preset.name(),
                        kind.name()
                    );
                    assert_eq!(e.flags, 0, "{what}");
                    let dfz = (e.fz_n - fz).abs() / fz;
                    let dfx = (e.fx_n - truth.fx_n).abs() / fz;
                    let dl = (e.contact_length_m - truth.contact_length_m).abs()
                        / truth.contact_length_m;
                    assert!(dfz < 5e-3, "Fz: {what}");
                    assert!(dfx < 1e-2, "Fx: {what}");
                    assert!(dl < 2e-2, "contact length: {what}");
                    if slip == 0.0 {
                        // Free rolling: each within its noise, their mean within 5 N.
                        assert!(e.fx_n.abs() < 3.5 * e.fx_se_n.max(0.5), "Fx noise: {what}");
                        fx_sum += e.fx_n;
                    }
                    worst = (worst.0.max(dfz), worst.1.max(dfx), worst.2.max(dl));
                }
                if slip == 0.0 {
                    let mean = fx_sum / revolutions as f64;
                    assert!(
                        mean.abs() < 5.0,
                        "{} {}: mean Fx {mean}",
                        preset.name(),
                        kind.name()
                    );
                }
                table.push(format!(
                    "| {} | {} | {slip} | {:.3} % | {:.3} % | {:.4} % |",
                    preset.name(),
                    kind.name(),
                    100.0 * worst.0,
                    100.0 * worst.1,
                    100.0 * worst.2
                ));
            }
        }
    }
    eprintln!("| preset | sensor | slip | Fz error | Fx error / Fz | contact length |");
    eprintln!("|---|---|---|---|---|---|");
    for row in table {
        eprintln!("{row}");
    }
}
