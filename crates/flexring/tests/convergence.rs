//! The converged defaults: with the modes of `modes::converged_modes` and the load steps of
//! `modes::load_steps_for`, the strain on the inner liner is within 0.5 % (of its peak) of a
//! 2000-mode result over the whole ring, and its tensile and compressive peaks within 2 mrad,
//! on every preset at both ends of the load range. (The full study, 300-6000 N, is the
//! example `convergence`; its table is in BENCHMARKS.md.) The study is made on the paper's
//! parabola, whose load does not depend on the modes.

#[path = "support/peaks.rs"]
mod support;

use flexring::{Curves, LoadCase, LoadModel, Model, ModelConfig, Params, Preset};
use support::peaks;

const POINTS: usize = 8192;

fn strain(p: &Params, config: ModelConfig, fz: f64) -> Curves {
    let case = LoadCase {
        fz_n: fz,
        load: LoadModel::Distributed,
        ..LoadCase::default()
    };
    let mut m = Model::new(p, config).unwrap();
    m.simulate(&case, POINTS, p.inner_liner_offset()).unwrap().1
}

#[test]
fn the_default_mode_count_converges_the_strain_on_every_preset() {
    for preset in Preset::ALL {
        let p = preset.params();
        let rule = ModelConfig::converged(&p, 0.0);
        let reference = ModelConfig {
            modes: 2000,
            load_steps: 1200,
            ..ModelConfig::default()
        };
        for fz in [300.0, 6000.0] {
            let (a, r) = (strain(&p, rule, fz), strain(&p, reference, fz));
            let peak = r.strain.iter().fold(0.0f64, |m, x| m.max(x.abs()));
            let err = a
                .strain
                .iter()
                .zip(&r.strain)
                .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
            assert!(
                err < 5e-3 * peak,
                "{preset:?} {fz} N, {} modes: strain off by {:.3} %",
                rule.modes,
                100.0 * err / peak
            );
            for (x, y) in peaks(&a).iter().zip(peaks(&r)) {
                assert!(
                    (x - y).abs() < 2e-3,
                    "{preset:?} {fz} N, {} modes: peak at {x} vs {y}",
                    rule.modes
                );
            }
        }
    }
}

/// The paper's 30 modes are not converged: the rule is needed.
#[test]
fn thirty_modes_are_not_enough() {
    let p = Preset::Int1.params();
    let thirty = strain(&p, ModelConfig::default(), 1000.0);
    let reference = strain(
        &p,
        ModelConfig {
            modes: 2000,
            load_steps: 1200,
            ..ModelConfig::default()
        },
        1000.0,
    );
    let peak = reference.strain.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    let err = thirty
        .strain
        .iter()
        .zip(&reference.strain)
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
    assert!(err > 0.05 * peak, "{}", err / peak);
}
