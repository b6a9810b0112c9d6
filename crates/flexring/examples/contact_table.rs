//! The contact table of BENCHMARKS.md: the paper's parabolic pressure against the unilateral
//! contact, for every preset at 300, 1000, 3000 and 5000 N (converged modes, the preset's
//! tread): rim lowering δ, contact length, the largest gap between belt and road inside the
//! patch and the largest penetration.
//!
//! `cargo run --release -p flexring --example contact_table`
use flexring::{LoadCase, LoadModel, Model, ModelConfig, Preset};

fn main() {
    println!(
        "| preset | Fz [N] | parabola δ [mm] | L [mm] | gap max [% δ] | unilateral δ [mm] | L [mm] | gap max [% δ] | penetration max [% δ] | points |"
    );
    println!("|---|---|---|---|---|---|---|---|---|---|");
    for preset in Preset::ALL {
        let p = preset.params();
        let mut m = Model::new(&p, ModelConfig::converged(&p, 0.0)).unwrap();
        for fz in [300.0, 1000.0, 3000.0, 5000.0] {
            let a = m
                .solve(&LoadCase {
                    fz_n: fz,
                    load: flexring::LoadModel::Distributed,
                    ..LoadCase::default()
                })
                .unwrap();
            let ca = m.contact_check();
            let u = m
                .solve(&LoadCase {
                    fz_n: fz,
                    load: LoadModel::Unilateral,
                    ..LoadCase::default()
                })
                .unwrap();
            let cu = m.contact_check();
            println!(
                "| {} | {fz:.0} | {:.2} | {:.1} | {:.0} | {:.2} | {:.1} | {:.2} | {:.2} | {} |",
                preset.name(),
                a.rim_lowering_m * 1e3,
                a.contact_length_m * 1e3,
                100.0 * ca.patch_gap_max_m / a.rim_lowering_m,
                u.rim_lowering_m * 1e3,
                u.contact_length_m * 1e3,
                100.0 * cu.patch_gap_max_m / u.rim_lowering_m,
                100.0 * cu.patch_penetration_max_m / u.rim_lowering_m,
                u.load_steps
            );
        }
    }
}
