use flexring::*;
fn main() {
    for preset in Preset::ALL {
        let p = preset.params();
        let mut m = Model::new(
            &p,
            ModelConfig {
                modes: 120,
                ..ModelConfig::default()
            },
        )
        .unwrap();
        for fz in [500.0, 1000.0, 3000.0, 5000.0] {
            let s = m
                .solve(&LoadCase {
                    fz_n: fz,
                    load: flexring::LoadModel::Distributed,
                    ..LoadCase::default()
                })
                .unwrap();
            let pr = s.patch_half_angle_rad;
            let n = 4000;
            let mut best = (0.0, f64::MIN);
            let mut best3 = (0.0, f64::MIN);
            let mut bestg = (0.0, f64::MIN);
            for j in 0..n {
                let phi = 2.0 * pr * j as f64 / n as f64;
                let d = m.response().derivatives_at(phi);
                if d.dw > best.1 {
                    best = (phi, d.dw);
                }
                if -d.d3w > best3.1 {
                    best3 = (phi, -d.d3w);
                }
                // G'' = w'' + w'''' approx via FD of G
                let g = |f: f64| {
                    let d = m.response().derivatives_at(f);
                    d.w + d.d2w
                };
                let h = 1e-4;
                let g2 = (g(phi + h) - 2.0 * g(phi) + g(phi - h)) / (h * h);
                if g2 > bestg.1 {
                    bestg = (phi, g2);
                }
            }
            println!(
                "{preset:?} {fz} w' max at {:.3} phi_r, -w''' max at {:.3}, G'' max at {:.3}",
                best.0 / pr,
                best3.0 / pr,
                bestg.0 / pr
            );
        }
    }
}
