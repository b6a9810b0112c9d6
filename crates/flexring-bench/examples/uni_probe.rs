use flexring::{LoadCase, LoadModel, Model, ModelConfig, Preset};
use std::time::Instant;
fn main() {
    for (name, winkler) in [("layer", false), ("winkler", true)] {
        let mut p = Preset::Int1.params();
        if winkler {
            p.k_t = p.layer_winkler_equivalent();
        }
        let mut m = Model::new(
            &p,
            ModelConfig {
                modes: 120,
                ..ModelConfig::default()
            },
        )
        .unwrap();
        m.prepare_unilateral().unwrap();
        let case = |fz: f64| LoadCase {
            fz_n: fz,
            load: LoadModel::Unilateral,
            ..LoadCase::default()
        };
        let s = m.solve(&case(5000.0)).unwrap();
        println!(
            "{name}: points {} delta {:.5} len {:.4}",
            s.load_steps, s.rim_lowering_m, s.contact_length_m
        );
        let loads = [4500.0, 5000.0, 5500.0];
        let n = 3000;
        let t = Instant::now();
        for i in 0..n {
            m.solve(&case(loads[i % 3])).unwrap();
        }
        println!(
            "  warm cycle 4500/5000/5500: {:.2} us",
            t.elapsed().as_secs_f64() / n as f64 * 1e6
        );
        let t = Instant::now();
        for i in 0..n {
            m.solve(&case(5000.0 + (i % 7) as f64)).unwrap();
        }
        println!(
            "  warm near: {:.2} us",
            t.elapsed().as_secs_f64() / n as f64 * 1e6
        );
        let t = Instant::now();
        let n2 = 300;
        for i in 0..n2 {
            let mut q = p;
            q.k_w *= 1.0 + 1e-9 * (i as f64);
            m.set_params(&q).unwrap();
            m.solve(&case(5000.0)).unwrap();
        }
        println!(
            "  cold (kernel rebuilt): {:.2} us",
            t.elapsed().as_secs_f64() / n2 as f64 * 1e6
        );
        let t = Instant::now();
        for i in 0..n2 {
            let mut q = p;
            q.k_w *= 1.0 + 1e-9 * (i as f64);
            m.set_params(&q).unwrap();
        }
        println!(
            "  set_params alone: {:.2} us",
            t.elapsed().as_secs_f64() / n2 as f64 * 1e6
        );
        let mut paper = Model::new(
            &p,
            ModelConfig {
                modes: 120,
                ..ModelConfig::default()
            },
        )
        .unwrap();
        let t = Instant::now();
        for i in 0..n2 {
            let mut q = p;
            q.k_w *= 1.0 + 1e-9 * (i as f64);
            paper.set_params(&q).unwrap();
        }
        println!(
            "  set_params (no contact): {:.2} us",
            t.elapsed().as_secs_f64() / n2 as f64 * 1e6
        );
        m.set_params(&p).unwrap();
        m.set_unilateral_general_only(true).unwrap();
        let t = Instant::now();
        for i in 0..300 {
            m.solve(&case(loads[i % 3])).unwrap();
        }
        println!(
            "  general path cycle: {:.2} us",
            t.elapsed().as_secs_f64() / 300.0 * 1e6
        );
    }
}
#[allow(dead_code)]
fn unused() {}
