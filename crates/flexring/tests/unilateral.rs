//! The unilateral contact (`LoadModel::Unilateral`): the pressure is non-negative and carries
//! Fz, the belt neither penetrates the road where there is no pressure nor lifts off where
//! there is, the rigid road holds, the patch grows with the load and shrinks with the tread
//! stiffness, the symmetric and general solvers agree, and the paper's parabola is shown not
//! to sit on the road.

use flexring::unilateral::{CONTACT_STEP_RAD, penetration};
use flexring::{LoadCase, LoadModel, Model, ModelConfig, Params, Preset, Summary};

const LOADS: [f64; 4] = [300.0, 1000.0, 3000.0, 5000.0];

/// A preset with its tread as the Winkler bed of independent springs `k_t = e_t·b/t_t`
/// (the tread these tests check; the presets' own tread is the elastic layer).
fn winkler(preset: Preset) -> Params {
    let mut p = preset.params();
    p.k_t = p.layer_winkler_equivalent();
    p
}

fn model(p: &Params, modes: usize) -> Model {
    Model::new(
        p,
        ModelConfig {
            modes,
            ..ModelConfig::default()
        },
    )
    .unwrap()
}

fn unilateral(m: &mut Model, fz: f64, slip: f64) -> Summary {
    m.solve(&LoadCase {
        fz_n: fz,
        slip,
        load: LoadModel::Unilateral,
        ..LoadCase::default()
    })
    .unwrap()
}

/// The penetration of the belt at `phi` after a solve with rim lowering `delta`.
fn pen(m: &Model, delta: f64, phi: f64) -> f64 {
    let p = m.response().at(phi, 0.0);
    penetration(m.params().radius, delta, phi, p.w, p.v)
}

#[test]
fn pressure_is_non_negative_and_carries_fz() {
    for preset in Preset::ALL {
        let p = winkler(preset);
        let mut m = model(&p, 120);
        for fz in LOADS {
            let s = unilateral(&mut m, fz, 0.0);
            let c = m.unilateral().unwrap();
            assert!(c.pressure().iter().all(|q| *q >= 0.0), "{preset:?} {fz}");
            let integral: f64 = c.pressure().iter().sum::<f64>() * p.radius * CONTACT_STEP_RAD;
            assert!(
                (integral - fz).abs() < 1e-9 * fz,
                "{preset:?} {fz}: {integral}"
            );
            assert!(
                (s.fz_integrated_n - fz).abs() < 1e-9 * fz,
                "{preset:?} {fz}"
            );
            assert!(s.patch_lead_rad < 0.0 && s.patch_trail_rad > 0.0);
            assert!(
                s.load_steps >= 10,
                "{preset:?} {fz}: {} points",
                s.load_steps
            );
        }
    }
}

/// On the contact grid: penetration = q/k_t where q > 0 (to the solver's precision), and no
/// penetration beyond 0.1 % of δ where q = 0. On a fine grid between the points the same
/// hold to the grid's interpolation, 0.5 % of δ (the edges are resolved to a grid step).
#[test]
fn complementarity_holds_on_the_grid_and_between_its_points() {
    for preset in Preset::ALL {
        let p = winkler(preset);
        let mut m = model(&p, 120);
        for fz in LOADS {
            let s = unilateral(&mut m, fz, 0.0);
            let d = s.rim_lowering_m;
            let c = m.unilateral().unwrap();
            for (phi, q) in c.grid().iter().zip(c.pressure()) {
                let e = pen(&m, d, *phi);
                if *q > 0.0 {
                    assert!(
                        (e - q / p.k_t).abs() < 1e-8 * d,
                        "{preset:?} {fz} N at {phi}: penetration {e}, q/k_t {}",
                        q / p.k_t
                    );
                } else {
                    assert!(
                        e < 1e-3 * d,
                        "{preset:?} {fz} N at {phi}: penetration {e} of {d}"
                    );
                }
            }
            for j in 0..=2000 {
                let phi = -0.7 + 1.4 * j as f64 / 2000.0;
                let q = m.pressure_at(phi);
                let e = pen(&m, d, phi) - q / p.k_t;
                assert!(e < 5e-3 * d, "{preset:?} {fz} N at {phi}: {e} of {d}");
                // The edges are resolved to the grid: half a step either side of the
                // outermost points in contact is where the pressure's interpolation ends.
                let half = 0.5 * CONTACT_STEP_RAD;
                if phi > s.patch_lead_rad + half && phi < s.patch_trail_rad - half {
                    assert!(e > -5e-3 * d, "{preset:?} {fz} N at {phi}: gap {e} of {d}");
                }
            }
        }
    }
}

#[test]
fn a_rigid_road_is_not_penetrated() {
    for preset in Preset::ALL {
        let mut p = winkler(preset);
        p.k_t = f64::INFINITY;
        let mut m = model(&p, 150);
        for fz in LOADS {
            let s = unilateral(&mut m, fz, 0.0);
            let d = s.rim_lowering_m;
            let worst = (0..=2000)
                .map(|j| pen(&m, d, -0.7 + 1.4 * j as f64 / 2000.0))
                .fold(f64::NEG_INFINITY, f64::max);
            assert!(worst <= 5e-3 * d, "{preset:?} {fz} N: {worst} of {d}");
            let check = m.contact_check();
            assert!(check.patch_penetration_max_m <= 5e-3 * d, "{check:?}");
        }
    }
}

/// A rigid road near its mode limit, where one point at a time cycled (table2, 3000 N, the
/// converged 121 modes; the shared tire table found it): the primal fallback settles, on
/// the road, with the lowering of its neighbours in modes.
#[test]
fn a_rigid_road_near_its_mode_limit_settles() {
    let mut p = winkler(Preset::Table2);
    p.k_t = f64::INFINITY;
    let mut lowering = vec![];
    for modes in [100, 121, 150] {
        let mut m = model(&p, modes);
        let s = unilateral(&mut m, 3000.0, 0.0);
        let d = s.rim_lowering_m;
        assert!((s.fz_n - 3000.0).abs() < 1e-6 * 3000.0, "{s:?}");
        let worst = (0..=2000)
            .map(|j| pen(&m, d, -0.7 + 1.4 * j as f64 / 2000.0))
            .fold(f64::NEG_INFINITY, f64::max);
        assert!(worst <= 5e-3 * d, "{modes} modes: {worst} of {d}");
        lowering.push(d);
    }
    for d in &lowering {
        assert!((d / lowering[2] - 1.0).abs() < 0.01, "{lowering:?}");
    }
}

#[test]
fn the_patch_grows_with_the_load_and_shrinks_with_the_tread_stiffness() {
    for preset in Preset::ALL {
        let p = winkler(preset);
        let mut m = model(&p, 120);
        let lengths: Vec<f64> = LOADS
            .iter()
            .map(|fz| unilateral(&mut m, *fz, 0.0).contact_length_m)
            .collect();
        assert!(
            lengths.windows(2).all(|w| w[1] > w[0]),
            "{preset:?}: {lengths:?}"
        );
        let by_tread: Vec<f64> = [0.1, 1.0, 10.0]
            .iter()
            .map(|f| {
                let mut q = p;
                q.k_t *= f;
                let mut m = model(&q, 120);
                unilateral(&mut m, 3000.0, 0.0).contact_length_m
            })
            .collect();
        assert!(
            by_tread.windows(2).all(|w| w[1] < w[0]),
            "{preset:?}: {by_tread:?}"
        );
    }
}

/// A tire with a whisper of damping takes the general (non-symmetric) solver; it agrees with
/// the symmetric one of the undamped tire.
#[test]
fn the_symmetric_and_general_solvers_agree() {
    let p = winkler(Preset::Int1);
    let mut damped = p;
    damped.c_w = 1e-9;
    let a = unilateral(&mut model(&p, 60), 2000.0, 0.0);
    let b = unilateral(&mut model(&damped, 60), 2000.0, 0.0);
    assert!((a.rim_lowering_m - b.rim_lowering_m).abs() < 1e-9 * a.rim_lowering_m);
    assert_eq!(a.load_steps, b.load_steps);
    assert!((a.contact_length_m - b.contact_length_m).abs() < 1e-9);
}

/// The brush model on the solved pressure: Fx has the sign of the slip and grows with it
/// towards μ_d Fz. Unlike the parabola's, this pressure is not zero at the leading edge, so
/// the first bristles stick at any slip and Fx approaches μ_d Fz as the slip grows (sticking
/// bristles may carry up to μ_s q, so μ_s Fz is the bound).
#[test]
fn the_brush_runs_on_the_solved_pressure() {
    let p = winkler(Preset::Table2);
    let mut m = model(&p, 60);
    let fz = 3000.0;
    let fx: Vec<f64> = [0.01, 0.05, 0.5, 1.0]
        .iter()
        .map(|s| unilateral(&mut m, fz, *s).fx_n)
        .collect();
    assert!(fx.windows(2).all(|w| w[1] > w[0]) && fx[0] > 0.0, "{fx:?}");
    // Sticking bristles may carry up to μ_s q, so μ_s Fz bounds Fx.
    assert!(fx[3] <= p.mu_s * fz && fx[3] > 0.95 * p.mu_d * fz, "{fx:?}");
    let braking = unilateral(&mut m, fz, -0.05).fx_n;
    assert!((braking + fx[1]).abs() < 1e-9 * fz);
}

/// The paper's parabola leaves the belt far from the road inside its patch; the unilateral
/// contact sits on it. (The figures are in BENCHMARKS.md, made by the example
/// `contact_table`.)
#[test]
fn the_parabola_does_not_sit_on_the_road_and_the_unilateral_contact_does() {
    for preset in Preset::ALL {
        let p = winkler(preset);
        let mut m = model(&p, 120);
        for fz in [1000.0, 3000.0] {
            let s = m
                .solve(&LoadCase {
                    fz_n: fz,
                    load: LoadModel::Distributed,
                    ..LoadCase::default()
                })
                .unwrap();
            let parabola = m.contact_check();
            assert!(
                parabola.patch_gap_max_m > 0.3 * s.rim_lowering_m,
                "{preset:?} {fz}: {parabola:?}"
            );
            let u = unilateral(&mut m, fz, 0.0);
            let contact = m.contact_check();
            assert!(
                contact.patch_gap_max_m < 5e-3 * u.rim_lowering_m,
                "{contact:?}"
            );
            assert!(
                contact.patch_penetration_max_m < 5e-3 * u.rim_lowering_m,
                "{contact:?}"
            );
        }
    }
}

#[test]
fn a_given_patch_is_refused() {
    let mut m = model(&winkler(Preset::Table2), 30);
    let e = m.solve(&LoadCase {
        load: LoadModel::Unilateral,
        patch: flexring::PatchSpec::HalfAngle(0.2),
        ..LoadCase::default()
    });
    assert!(matches!(
        e,
        Err(flexring::Error::InvalidChoice { name: "patch", .. })
    ));
}

/// A preset's converged model at 60 km/h with an accelerometer on the inner liner sampled at
/// `fs` \[Hz\], and the reading's free level Ω²(R + y) \[m/s²\].
struct Accelerometer {
    m: Model,
    plan: flexring::sensor::SensorPlan,
    free: f64,
}

fn accelerometer(preset: Preset, fs: f64) -> Accelerometer {
    use flexring::sensor::{Sampling, SensorKind, SensorPlan};
    let p = winkler(preset);
    let config = ModelConfig::converged(&p, 60.0);
    let s = Sampling::new(&p, fs);
    let om = flexring::kmh_to_mps(60.0) / p.radius;
    Accelerometer {
        m: Model::new(&p, config).unwrap(),
        plan: SensorPlan::new(&p, 60.0, config.modes, SensorKind::Accelerometer, &s).unwrap(),
        free: om * om * (p.radius + s.sensor_offset_m),
    }
}

/// With the unilateral contact the belt flattens in the patch and the radial accelerometer
/// reading falls towards zero there; under the parabola it stays at 40-60 % of its free
/// level Ω²(R + y). Checked where the patch is long enough for a belt to flatten (table2 at
/// 3000 and 5000 N, int1 from 1000 N, int2 at 5000 N): the mean over the central half of the
/// patch is below 15 % of the free level. (Below those loads the short patch does not flatten
/// the belt: what is left is the curvature of the tread's compression, see
/// `what_is_left_of_the_radial_acceleration_is_the_tread_compression`; BENCHMARKS.md gives
/// the figures.)
#[test]
fn the_radial_acceleration_falls_in_the_patch() {
    use flexring::sensor::SensorPlan;
    for (preset, loads) in [
        (Preset::Table2, &[3000.0, 5000.0][..]),
        (Preset::Int1, &[1000.0, 3000.0, 5000.0][..]),
        (Preset::Int2, &[5000.0][..]),
    ] {
        let Accelerometer {
            mut m,
            mut plan,
            free,
        } = accelerometer(preset, 20_000.0);
        let (mut ar, mut at) = (vec![0.0; plan.len()], vec![0.0; plan.len()]);
        for &fz in loads {
            let mut mean_in_centre = |m: &mut Model, plan: &mut SensorPlan, load| {
                let case = LoadCase {
                    fz_n: fz,
                    load,
                    ..LoadCase::default()
                };
                let sum = plan.signal(m, &case, &mut ar, &mut at).unwrap();
                let centre: Vec<f64> = (0..plan.len())
                    .filter(|&j| {
                        let phi = plan.angle(j);
                        phi > 0.5 * sum.patch_lead_rad && phi < 0.5 * sum.patch_trail_rad
                    })
                    .map(|j| ar[j])
                    .collect();
                centre.iter().sum::<f64>() / centre.len() as f64 / free
            };
            let parabola = mean_in_centre(&mut m, &mut plan, LoadModel::Distributed);
            let contact = mean_in_centre(&mut m, &mut plan, LoadModel::Unilateral);
            assert!(parabola > 0.35, "{preset:?} {fz} N: parabola {parabola}");
            assert!(contact < 0.15, "{preset:?} {fz} N: unilateral {contact}");
        }
    }
}

/// What is left of the radial accelerometer reading at the patch centre is the curvature of
/// the tread's compression. In the patch the ring follows the road at the depth q/k_t, so its
/// contour has the curvature d²(q/k_t)/dx² (x = Rφ along the road) and a point moving along it
/// at ΩR reads `a_r / Ω²(R + y) ≈ −(∂²q/∂φ²)/(R k_t)` instead of 0. Two independent parts of
/// the model agree on it: the sensor kinematics (the reading at φ = 0) and the contact
/// solver's pressure (its curvature from a parabola fitted over the central 60 % of the
/// patch), within 0.02 of the free level on every preset from 1000 to 5000 N. This is why a
/// short patch (low load, a stiff belt) keeps a large reading: its pressure is sharply
/// curved, and a stiffer tread shortens the patch and sharpens the pressure with it.
#[test]
fn what_is_left_of_the_radial_acceleration_is_the_tread_compression() {
    for preset in Preset::ALL {
        let p = winkler(preset);
        let Accelerometer {
            mut m,
            mut plan,
            free,
        } = accelerometer(preset, 200_000.0);
        let (mut ar, mut at) = (vec![0.0; plan.len()], vec![0.0; plan.len()]);
        for fz in [1000.0, 3000.0, 5000.0] {
            let case = LoadCase {
                fz_n: fz,
                load: LoadModel::Unilateral,
                ..LoadCase::default()
            };
            let sum = plan.signal(&mut m, &case, &mut ar, &mut at).unwrap();
            let centre = (0..plan.len())
                .min_by(|&i, &j| plan.angle(i).abs().total_cmp(&plan.angle(j).abs()))
                .unwrap();
            let reading = ar[centre] / free;
            // q ≈ c0 + c1 φ + c2 φ² by least squares over |φ| ≤ 0.3 of the half-patch.
            let half = 0.5 * (sum.patch_trail_rad - sum.patch_lead_rad);
            let mut normal = [[0.0; 3]; 3];
            let mut rhs = [0.0; 3];
            for i in -60..=60 {
                let phi = 0.3 * half * f64::from(i) / 60.0;
                let basis = [1.0, phi, phi * phi];
                let q = m.pressure_at(phi);
                for r in 0..3 {
                    rhs[r] += basis[r] * q;
                    for c in 0..3 {
                        normal[r][c] += basis[r] * basis[c];
                    }
                }
            }
            let c2 = solve3(normal, rhs)[2];
            let predicted = -2.0 * c2 / (p.radius * p.k_t);
            assert!(
                (reading - predicted).abs() < 0.02,
                "{preset:?} {fz} N: a_r(0)/free {reading:.4}, -q''/(R k_t) {predicted:.4}"
            );
        }
    }
}

/// The 3×3 linear system `a x = b` by Cramer's rule (the normal equations of a parabola fit).
fn solve3(a: [[f64; 3]; 3], b: [f64; 3]) -> [f64; 3] {
    let det = |m: [[f64; 3]; 3]| {
        m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
            - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
            + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])
    };
    let d = det(a);
    core::array::from_fn(|k| {
        let mut m = a;
        for r in 0..3 {
            m[r][k] = b[r];
        }
        det(m) / d
    })
}

/// A very soft belt (EI → 0): the unilateral pressure tends to a limit (EI = 0.002 and 0.0002
/// N m² on table2 give the same pressure), and that limit is not the paper's parabola. Its
/// mean over the patch is 0.82 of its peak, between the parabola's 2/3 and the uniform
/// pressure p0·b of a membrane (1), and it exceeds p0·b by about half. What is left is the
/// ring's own coupling: without bending the belt is a pretensioned membrane, but an
/// inextensible one on a foundation. Flattening it onto the road moves material along the
/// ring (w = −∂v/∂φ), which the tangential springs k_v resist, and lowers it, which the radial
/// springs k_w resist; both loads come back through the patch on top of the membrane's p0·b,
/// most at its centre, where the deflection is largest.
#[test]
fn a_soft_belt_tends_to_a_limit_that_is_not_the_parabola() {
    let fz = 3000.0;
    let mut shapes = vec![];
    for ei in [0.002, 0.0002] {
        let mut p = winkler(Preset::Table2);
        p.ei = ei;
        let mut m = model(&p, 1200);
        let s = unilateral(&mut m, fz, 0.0);
        let c = m.unilateral().unwrap();
        let peak = c.pressure().iter().fold(0.0f64, |a, b| a.max(*b));
        let inside: Vec<f64> = c.pressure().iter().copied().filter(|q| *q > 0.0).collect();
        let mean = inside.iter().sum::<f64>() / inside.len() as f64;
        let membrane = p.p0 * p.b;
        assert!(
            mean / peak > 0.75 && mean / peak < 0.9,
            "EI {ei}: mean/peak {}",
            mean / peak
        );
        assert!(
            mean > 1.3 * membrane,
            "EI {ei}: mean {mean} vs p0 b {membrane}"
        );
        shapes.push((s.contact_length_m, c.pressure().to_vec()));
    }
    let (a, b) = (&shapes[0], &shapes[1]);
    assert!((a.0 - b.0).abs() < 1e-4 * a.0, "patch {} vs {}", a.0, b.0);
    let peak = a.1.iter().fold(0.0f64, |m, q| m.max(*q));
    let diff =
        a.1.iter()
            .zip(&b.1)
            .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
    assert!(diff < 0.01 * peak, "{diff} of {peak}");
}

/// The fit and the estimator take the load model: records of the unilateral contact fit back
/// their parameters with it, and the estimator with it recovers the load of its signal.
#[test]
fn fit_and_estimate_take_the_unilateral_contact() {
    use flexring::inverse::estimate::{Estimator, EstimatorConfig};
    use flexring::inverse::identify::{FitConfig, Longitudinal, Record, fit};
    use flexring::sensor::{Sampling, SensorKind, SensorPlan};
    let truth = winkler(Preset::Int1);
    let config = ModelConfig {
        speed_kmh: 30.0,
        modes: 60,
        load_steps: 100,
    };
    let mut m = Model::new(&truth, config).unwrap();
    let mut records = vec![];
    let mut revolution = vec![];
    for fz in [800.0, 1600.0] {
        let mut plan = SensorPlan::new(
            &truth,
            30.0,
            60,
            SensorKind::Strain,
            &Sampling::new(&truth, 6000.0),
        )
        .unwrap();
        let (mut a, mut b) = (vec![0.0; plan.len()], vec![]);
        let case = LoadCase {
            fz_n: fz,
            load: LoadModel::Unilateral,
            ..LoadCase::default()
        };
        plan.signal(&mut m, &case, &mut a, &mut b).unwrap();
        let phi: Vec<f64> = (0..plan.len()).map(|j| plan.angle(j)).collect();
        // Sort by angle: a record's abscissae increase.
        let mut pairs: Vec<(f64, f64)> = phi.into_iter().zip(a.iter().copied()).collect();
        pairs.sort_by(|x, y| x.0.total_cmp(&y.0));
        pairs.dedup_by(|x, y| x.0 == y.0);
        revolution = a.clone();
        records.push(Record {
            name: format!("{fz} N"),
            fz_n: fz,
            speed_kmh: 30.0,
            longitudinal: Longitudinal::Slip(0.0),
            p0_pa: None,
            sensor: SensorKind::Strain,
            sensor_offset_m: None,
            x_is_time: false,
            x: pairs.iter().map(|p| p.0).collect(),
            y: pairs.iter().map(|p| p.1).collect(),
            fit_offset: false,
            fit_patch: false,
            lateral: None,
        });
    }
    let mut start = truth;
    start.k_w *= 0.8;
    let cfg = FitConfig {
        modes: 60,
        load_steps: 100,
        starts: 1,
        load: LoadModel::Unilateral,
        ..FitConfig::default()
    };
    let r = fit(&start, &["k_w"], &records, &cfg).unwrap();
    assert!(
        (r.values[0] - truth.k_w).abs() < 5e-3 * truth.k_w,
        "{:?}",
        r.values
    );
    let mut ecfg = EstimatorConfig::new(SensorKind::Strain);
    ecfg.load = LoadModel::Unilateral;
    ecfg.patch_modes = 60;
    let mut est = Estimator::new(&truth, 30.0, ecfg).unwrap();
    let n = (6000.0 * 2.0 * std::f64::consts::PI * truth.radius / (30.0 / 3.6)).round() as usize;
    let e = est
        .estimate(&revolution[..n.min(revolution.len())], 6000.0, Some(30.0))
        .unwrap();
    assert!((e.fz_n - 1600.0).abs() < 0.02 * 1600.0, "{e:?}");
}

/// `Params::with_tread`: the layer is k_t = 0; Winkler keeps a k_t given and otherwise
/// takes e_t·b/t_t; the names are those of `--tread`.
#[test]
fn the_tread_kind_chooses_the_model() {
    use flexring::{Tread, TreadKind};
    let p = Preset::Int1.params();
    assert!(matches!(p.tread(), Tread::Layer { .. }));
    let w = p.with_tread(TreadKind::Winkler);
    assert_eq!(w.tread(), Tread::Winkler(p.layer_winkler_equivalent()));
    let mut given = p;
    given.k_t = 5e7;
    assert_eq!(
        given.with_tread(TreadKind::Winkler).tread(),
        Tread::Winkler(5e7)
    );
    assert_eq!(given.with_tread(TreadKind::Layer), p);
    for kind in TreadKind::ALL {
        assert_eq!(TreadKind::from_name(kind.name()), Some(kind));
    }
    assert_eq!(TreadKind::from_name("pasternak"), None);
}
