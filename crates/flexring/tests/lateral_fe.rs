//! The out-of-plane ring against an independent finite-element reference
//! (`tests/fe/lateral_ring_fe.py`, written without reading flexring's lateral code): a polygon
//! of straight 3-D Euler–Bernoulli beams (12 dof, global assembly with the element rotations)
//! on lumped lateral and torsional springs, with the pre-tension's string geometric
//! stiffness, under a lateral point force and a point twisting moment; Richardson-extrapolated
//! to some 6e-10. The modal solution of eq. (L3) must agree to 1e-4 of the largest |u| and
//! |θ| at every stored angle, for three parameter sets (measured: 1e-8 or better; asserted:
//! 1e-7).

use flexring::Preset;
use flexring::lateral::{LateralParams, LateralRing};
use serde_json::Value;

fn reference() -> Value {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../tests/fe/lateral_ring_fe.json"
    );
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

fn floats(v: &Value) -> Vec<f64> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

#[test]
fn the_modal_ring_agrees_with_the_beam_fe() {
    let r = reference();
    for (name, set) in r["sets"].as_object().unwrap() {
        let q = &set["params"];
        let f = |k: &str| q[k].as_f64().unwrap();
        let mut p = Preset::Table2.params();
        p.radius = f("R");
        // T = p0 b R; a zero tension is a pressure of 1e-9 Pa (T ~ 1e-11 N).
        p.p0 = (f("T") / (p.b * p.radius)).max(1e-9);
        let lat = LateralParams {
            ei_lat: f("EI_lat"),
            gj: f("GJ"),
            k_y: f("k_y"),
            k_theta: f("k_theta"),
            ..LateralParams::derived(&p)
        };
        let ring = LateralRing::new(&p, &lat, 0.0, flexring::config::MAX_MODES).unwrap();
        for (case, force, moment) in [("force", 100.0, 0.0), ("moment", 0.0, 10.0)] {
            let c = &set[case];
            let phi = floats(&c["phi_rad"]);
            let u_fe = floats(&c["u_m"]);
            let t_fe = floats(&c["theta_rad"]);
            let umax = u_fe.iter().fold(0.0f64, |m, x| m.max(x.abs()));
            let tmax = t_fe.iter().fold(0.0f64, |m, x| m.max(x.abs()));
            let (mut eu, mut et) = (0.0f64, 0.0f64);
            for k in 0..phi.len() {
                let (u, t) = ring.point_response(force, moment, 0.0, phi[k]);
                eu = eu.max((u - u_fe[k]).abs() / umax);
                et = et.max((t - t_fe[k]).abs() / tmax);
            }
            eprintln!("set {name} {case}: max |u - u_fe| / max|u| = {eu:.2e}, theta {et:.2e}");
            assert!(eu < 1e-7 && et < 1e-7, "set {name} {case}: {eu:e} {et:e}");
        }
    }
}
