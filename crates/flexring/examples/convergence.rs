//! The mode-count study of BENCHMARKS.md: strain on the inner liner with M modes against a
//! 2000-mode reference (whose load steps keep π·N_φ/φ_r above 2000), over the whole ring, for
//! every preset from 300 to 6000 N; and the angles of the tensile and compressive peaks.
//!
//! `cargo run --release -p flexring --example convergence [M ...]`
#[path = "../tests/support/peaks.rs"]
mod support;

use flexring::{Curves, LoadCase, Model, ModelConfig, Preset};
use support::peaks;

const POINTS: usize = 8192;

fn curves(p: &flexring::Params, modes: usize, steps: usize, fz: f64) -> Curves {
    let config = ModelConfig {
        modes,
        load_steps: steps,
        ..ModelConfig::default()
    };
    let case = LoadCase {
        fz_n: fz,
        load: flexring::LoadModel::Distributed,
        ..LoadCase::default()
    };
    Model::new(p, config)
        .unwrap()
        .simulate(&case, POINTS, p.inner_liner_offset())
        .unwrap()
        .1
}

fn main() {
    let candidates: Vec<usize> = std::env::args()
        .skip(1)
        .map(|a| a.parse().unwrap())
        .collect();
    let loads = [300.0, 600.0, 1000.0, 2000.0, 3000.0, 4500.0, 6000.0];
    println!("preset  n*    M  steps  max strain error [% of peak]  max peak-angle error [mrad]");
    for preset in Preset::ALL {
        let p = preset.params();
        let rule = flexring::modes::converged_modes(&p);
        let mut ms: Vec<usize> = if candidates.is_empty() {
            vec![30, 60, 120, rule.0]
        } else {
            candidates.clone()
        };
        ms.sort_unstable();
        ms.dedup();
        let refs: Vec<(Curves, [f64; 3])> = loads
            .iter()
            .map(|fz| {
                let c = curves(&p, 2000, 1200, *fz);
                let k = peaks(&c);
                (c, k)
            })
            .collect();
        for m in ms {
            let steps = flexring::modes::load_steps_for(m);
            let (mut err, mut ang) = (0.0f64, 0.0f64);
            for (fz, (r, rk)) in loads.iter().zip(&refs) {
                let c = curves(&p, m, steps, *fz);
                let peak = r.strain.iter().fold(0.0f64, |a, b| a.max(b.abs()));
                let e = c
                    .strain
                    .iter()
                    .zip(&r.strain)
                    .fold(0.0f64, |a, (x, y)| a.max((x - y).abs()))
                    / peak;
                err = err.max(e);
                let k = peaks(&c);
                for i in 0..3 {
                    ang = ang.max((k[i] - rk[i]).abs());
                }
            }
            println!(
                "{:<7} {:>3} {:>5} {:>5}  {:>10.3}  {:>10.2}{}",
                preset.name(),
                rule.1,
                m,
                steps,
                100.0 * err,
                1e3 * ang,
                if m == rule.0 { "   <- rule" } else { "" }
            );
        }
    }
}
