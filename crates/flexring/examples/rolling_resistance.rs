//! Rolling resistance of the unilateral contact with foundation damping (BENCHMARKS.md):
//! for each preset, the damping c_w = c_v that gives a coefficient of 0.010 at 80 km/h and
//! its reference load, then the coefficient against speed and load, with the energy check
//! (the moment of the pressure against the dampers' power over Ω).
//!
//! `cargo run --release -p flexring --example rolling_resistance`

use flexring::{LoadCase, LoadModel, Model, ModelConfig, Params, Preset};

fn run(p: &Params, kmh: f64, fz: f64) -> (f64, f64, f64) {
    let mut m = Model::new(p, ModelConfig::converged(p, kmh)).unwrap();
    let s = m
        .solve(&LoadCase {
            fz_n: fz,
            load: LoadModel::Unilateral,
            ..LoadCase::default()
        })
        .unwrap();
    let om = flexring::kmh_to_mps(kmh) / p.radius;
    let energy = if om > 0.0 {
        m.damper_power_w() / om
    } else {
        0.0
    };
    (s.rolling_resistance, s.my_nm, energy)
}

fn main() {
    for (preset, fz) in [
        (Preset::Table2, 3000.0),
        (Preset::Int1, 1500.0),
        (Preset::Int2, 3000.0),
    ] {
        // Bisection in ln c for f_r(80 km/h) = 0.010.
        let (mut lo, mut hi) = (1.0f64.ln(), 1e5f64.ln());
        for _ in 0..40 {
            let mid = 0.5 * (lo + hi);
            let mut p = preset.params();
            p.c_w = mid.exp();
            p.c_v = mid.exp();
            if run(&p, 80.0, fz).0 < 0.010 {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        let c = (0.5 * (lo + hi)).exp();
        println!(
            "{}: c_w = c_v = {c:.1} N s/m2 (0.010 at 80 km/h, {fz} N)",
            preset.name()
        );
        let mut p = preset.params();
        p.c_w = c;
        p.c_v = c;
        for kmh in [20.0, 50.0, 80.0, 120.0] {
            for f in [0.5 * fz, fz, 1.5 * fz] {
                let (rr, my, energy) = run(&p, kmh, f);
                println!(
                    "  {kmh:5.0} km/h {f:6.0} N: f_r {rr:.5}, M_y {my:.3} N m, P/Ω {energy:.3} N m ({:+.2} %)",
                    100.0 * (my / energy - 1.0)
                );
            }
        }
    }
}
