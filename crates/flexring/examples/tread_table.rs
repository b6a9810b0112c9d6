//! The tread comparison of BENCHMARKS.md ("The tread as an elastic layer"): for every preset at
//! 1000, 3000 and 5000 N and tread Poisson's ratios 0.45 and 0.3, the rim lowering, contact
//! length, peak and mean pressure and the belt's curvature at the patch centre (relative to
//! the undeformed 1/R: 0 is flat) of the unilateral contact on the elastic layer, on the
//! Winkler bed k_t = E b/t and of the paper's parabola, converged modes. Prints one JSON line
//! per case (benchmarks/tread_compare.py joins them with the FE of benchmarks/tread_fe.py).
//!
//! `cargo run --release -p flexring --example tread_table`

use flexring::{LoadCase, LoadModel, Model, ModelConfig, Params, Preset};

fn row(p: &Params, fz: f64, load: LoadModel) -> (f64, f64, f64, f64, f64) {
    let mut m = Model::new(p, ModelConfig::converged(p, 0.0)).unwrap();
    let s = m
        .solve(&LoadCase {
            fz_n: fz,
            load,
            ..LoadCase::default()
        })
        .unwrap();
    // 1 − G(0)/R, G = w + w'' = −ε R²/y (eq. 2 at y = 1 m).
    let eps = m.response().at(0.0, 1.0).strain;
    let curvature = 1.0 + eps * p.radius;
    let (mut peak, rf) = (0.0f64, flexring::tread::face_radius(p));
    if let (LoadModel::Unilateral, Some(u)) = (load, m.unilateral()) {
        for (q, phi) in u.pressure().iter().zip(u.grid()) {
            peak = peak.max(q * p.radius / (p.b * rf * phi.cos()));
        }
    } else {
        let phi_r = s.patch_half_angle_rad;
        for j in 0..=2000 {
            let phi = -phi_r + 2.0 * phi_r * j as f64 / 2000.0;
            peak = peak.max(m.pressure_at(phi) * p.radius / (p.b * p.radius * phi.cos()));
        }
    }
    let mean = fz / (p.b * s.contact_length_m);
    (s.rim_lowering_m, s.contact_length_m, peak, mean, curvature)
}

fn main() {
    for preset in Preset::ALL {
        for nu in [0.45, 0.3] {
            let mut layer = preset.params();
            layer.nu_t = nu;
            let mut winkler = layer;
            winkler.k_t = layer.layer_winkler_equivalent();
            for fz in [1000.0, 3000.0, 5000.0] {
                let l = row(&layer, fz, LoadModel::Unilateral);
                let w = row(&winkler, fz, LoadModel::Unilateral);
                let d = row(&layer, fz, LoadModel::Distributed);
                let j = |x: (f64, f64, f64, f64, f64)| {
                    format!(
                        "{{\"rim_lowering_m\":{},\"contact_length_m\":{},\"pressure_peak_pa\":{},\"pressure_mean_pa\":{},\"curvature_ratio_centre\":{}}}",
                        x.0, x.1, x.2, x.3, x.4
                    )
                };
                println!(
                    "{{\"preset\":\"{}\",\"fz_n\":{fz},\"nu_t\":{nu},\"layer\":{},\"winkler\":{},\"parabola\":{}}}",
                    preset.name(),
                    j(l),
                    j(w),
                    j(d)
                );
            }
        }
    }
}
