//! The mode-count study of BENCHMARKS.md: strain on the inner liner with M modes against a
//! 2000-mode reference (whose load steps keep π·N_φ/φ_r above 2000), over the whole ring, for
//! every preset from 300 to 6000 N; and the angles of the tensile and compressive peaks.
//!
//! `cargo run --release -p flexring --example convergence [M ...]`
use flexring::response::GridEvaluator;
use flexring::{Curves, LoadCase, Model, ModelConfig, Preset};

const POINTS: usize = 8192;

fn curves(p: &flexring::Params, modes: usize, steps: usize, fz: f64) -> Curves {
    let mut m = Model::new(
        p,
        ModelConfig {
            modes,
            load_steps: steps,
            ..ModelConfig::default()
        },
    )
    .unwrap();
    let mut grid = GridEvaluator::new(POINTS).unwrap();
    let z = || vec![0.0; POINTS];
    let mut c = Curves {
        phi: z(),
        w: z(),
        v: z(),
        strain: z(),
        x: z(),
        z: z(),
    };
    m.simulate_into(
        &LoadCase {
            fz_n: fz,
            ..LoadCase::default()
        },
        &mut grid,
        p.inner_liner_offset(),
        &mut c,
    )
    .unwrap();
    c
}

/// Angles of the tensile peak (near φ = 0) and the compressive peaks on either side.
fn peaks(c: &Curves) -> [f64; 3] {
    let n = c.phi.len();
    let near = |lo: f64, hi: f64, sign: f64| {
        let mut best = None::<usize>;
        for j in 0..n {
            if c.phi[j] > lo
                && c.phi[j] < hi
                && best.is_none_or(|b| sign * c.strain[j] > sign * c.strain[b])
            {
                best = Some(j);
            }
        }
        // The vertex of the parabola through the extreme sample and its neighbours.
        let j = best.unwrap();
        let (ym, y0, yp) = (c.strain[j - 1], c.strain[j], c.strain[j + 1]);
        let den = ym - 2.0 * y0 + yp;
        let off = if den != 0.0 {
            (0.5 * (ym - yp) / den).clamp(-0.5, 0.5)
        } else {
            0.0
        };
        c.phi[j] + off * (c.phi[1] - c.phi[0])
    };
    let centre = near(-0.2, 0.2, 1.0);
    [near(-1.2, centre, -1.0), centre, near(centre, 1.2, -1.0)]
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
