use flexring::*;
fn main() {
    let p = Params::preset(Preset::Table2);
    let mut m = Model::new(&p, ModelConfig::default()).unwrap();
    for c in &m.basis().coefficients()[..5] { println!("n={} f={:.2} Hz k={:.4e}", c.n, c.natural_frequency_hz, c.k_n); }
    let s = m.solve(&LoadCase::default()).unwrap();
    println!("{:?}", s);
    let r = m.response();
    for phi in [-0.5, -0.32, -0.2, 0.0, 0.2, 0.32, 0.5, 1.0, 3.0] {
        let pt = r.at(phi, -p.h/2.0);
        let d = reference::direct(m.basis(), m.loads(), phi, -p.h/2.0);
        println!("phi={phi:5.2} w={:.6e} v={:.6e} e={:.6e} | ref w={:.6e} v={:.6e} e={:.6e}", pt.w, pt.v, pt.strain, d.w, d.v, d.strain);
    }
    let s = m.solve(&LoadCase{slip: -0.15, ..LoadCase::default()}).unwrap();
    println!("{:?}", s);
    println!("closed {}", brush::parabolic_brush_force(p.k_x, p.radius, s.patch_half_angle_rad, 1.0, 3000.0, -0.15));
}
