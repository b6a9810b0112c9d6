use flexring::{LoadCase, LoadModel, Model, ModelConfig, Preset};
fn main() {
    let p = Preset::Int1.params();
    let mut m = Model::new(
        &p,
        ModelConfig {
            modes: 120,
            ..ModelConfig::default()
        },
    )
    .unwrap();
    m.prepare_unilateral().unwrap();
    let case = LoadCase {
        fz_n: 5000.0,
        load: LoadModel::Unilateral,
        ..LoadCase::default()
    };
    for i in 0..20000 {
        let mut q = p;
        q.k_w *= 1.0 + 1e-9 * (i as f64);
        m.set_params(&q).unwrap();
        m.solve(&case).unwrap();
    }
}
