//! Rolling resistance of the unilateral contact: with foundation damping at speed the
//! pressure moves forward, and the moment of the road's vertical force about the wheel
//! centre, `M_y = Fz x_c`, is the energy the dampers take each revolution over 2π (their
//! power over Ω). The presets' documented damping gives a passenger car's coefficient.

use flexring::{LoadCase, LoadModel, Model, ModelConfig, Params, Preset};

fn solve(p: &Params, kmh: f64, fz: f64) -> (flexring::Summary, Model) {
    let mut m = Model::new(p, ModelConfig::converged(p, kmh)).unwrap();
    let s = m
        .solve(&LoadCase {
            fz_n: fz,
            load: LoadModel::Unilateral,
            ..LoadCase::default()
        })
        .unwrap();
    (s, m)
}

const REFERENCE: [(Preset, f64); 3] = [
    (Preset::Table2, 3000.0),
    (Preset::Int1, 1500.0),
    (Preset::Int2, 3000.0),
];

#[test]
fn an_undamped_tire_has_no_rolling_resistance() {
    for (preset, fz) in REFERENCE {
        let (s, _) = solve(&preset.params(), 80.0, fz);
        assert_eq!(
            (s.pressure_centre_m, s.my_nm, s.rolling_resistance),
            (0.0, 0.0, 0.0)
        );
    }
}

#[test]
fn the_documented_damping_gives_a_passenger_cars_coefficient() {
    for (preset, fz) in REFERENCE {
        let (s, _) = solve(&preset.damped_params(), 80.0, fz);
        assert!(
            (0.008..=0.012).contains(&s.rolling_resistance),
            "{}: {}",
            preset.name(),
            s.rolling_resistance
        );
        assert!(s.pressure_centre_m > 0.0, "the pressure moves forward");
        // Faster, more: viscous damping.
        let (fast, _) = solve(&preset.damped_params(), 120.0, fz);
        assert!(fast.rolling_resistance > s.rolling_resistance);
    }
}

#[test]
fn the_moment_is_the_energy_the_dampers_take_each_revolution() {
    for (preset, fz) in REFERENCE {
        for load in [0.5 * fz, fz, 1.5 * fz] {
            for kmh in [30.0, 80.0] {
                let p = preset.damped_params();
                let (s, m) = solve(&p, kmh, load);
                let omega = flexring::kmh_to_mps(kmh) / p.radius;
                // Energy per revolution over 2π = power over Ω.
                let energy = m.damper_power_w() / omega;
                assert!(
                    (s.my_nm / energy - 1.0).abs() < 0.05,
                    "{} {load} N {kmh} km/h: M_y {} vs P/Ω {energy}",
                    preset.name(),
                    s.my_nm
                );
            }
        }
    }
}
