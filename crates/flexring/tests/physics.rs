//! The invariants of the model, one test each. Literature values cite their source.

mod common;

use approx::assert_relative_eq;
use common::*;
use flexring::brush::parabolic_brush_force;
use flexring::{LoadCase, LoadModel, PatchSpec, Preset};

#[test]
fn natural_frequencies_of_table2_match_corrections() {
    // docs/corrections.md, C1: about 57, 74, 90, 108 Hz for n = 1..4 on Table 2.
    let m = model(&table2(), 0.0, 30, 100);
    let f: Vec<f64> = m.basis().coefficients()[1..5]
        .iter()
        .map(|c| c.natural_frequency_hz)
        .collect();
    for (got, want) in f.iter().zip([57.0, 74.0, 90.0, 108.0]) {
        assert!(
            (got - want).abs() < 0.6,
            "f = {got} Hz, expected about {want} Hz"
        );
    }
}

#[test]
fn geometric_patch_of_table2_at_3000n() {
    // docs/corrections.md, C12: phi_r = 0.3173 rad on Table 2 at 3000 N, 30 modes, 100 steps.
    let mut m = model(&table2(), 0.0, 30, 100);
    let s = solve(
        &mut m,
        LoadCase {
            load: LoadModel::Distributed,
            ..LoadCase::default()
        },
    );
    assert_relative_eq!(s.patch_half_angle_rad, 0.3173, epsilon = 5e-5);
    let g = m.geometric_patch(3000.0).unwrap();
    assert!(g.residual_rad.abs() < 1e-10);
    assert_relative_eq!(
        g.phi_r,
        libm::acos(1.0 - g.deflection_m / 0.3),
        epsilon = 1e-10
    );
}

#[test]
fn geometric_patch_has_a_root_from_100_to_8000_n_on_all_presets() {
    // docs/corrections.md, C12: one root for loads of 100-8000 N on all three parameter sets.
    for preset in Preset::ALL {
        let mut m = model(&preset.params(), 0.0, 30, 100);
        let mut last = 0.0;
        for fz in [100.0, 500.0, 1000.0, 3000.0, 5000.0, 8000.0] {
            let g = m.geometric_patch(fz).unwrap();
            assert!(g.phi_r > last, "{preset:?}: patch must grow with load");
            last = g.phi_r;
        }
    }
}

#[test]
fn equilibrium_the_load_integrates_to_fz() {
    let mut m = model(&table2(), 0.0, 30, 100);
    for (fz, slip) in [(500.0, 0.0), (3000.0, -0.15), (5000.0, 0.1)] {
        for load in [LoadModel::Distributed, LoadModel::Concentrated] {
            let s = solve(
                &mut m,
                LoadCase {
                    fz_n: fz,
                    slip,
                    load,
                    patch: PatchSpec::Geometric,
                },
            );
            assert_relative_eq!(s.fz_integrated_n, fz, max_relative = 1e-12);
            // The horizontal resultant of the ring loads is the brush force.
            let (fx, _) = m.loads().resultant(0.3);
            assert_relative_eq!(fx, s.fx_n, epsilon = 1e-9, max_relative = 1e-12);
        }
    }
}

#[test]
fn symmetry_without_slip_or_damping() {
    let mut m = model(&table2(), 15.0, 30, 100);
    solve(
        &mut m,
        LoadCase {
            load: LoadModel::Distributed,
            ..LoadCase::default()
        },
    );
    let r = m.response();
    let y = -0.005;
    for phi in [0.05, 0.2, 0.3173, 0.5, 1.0, 2.0, 3.0] {
        let (p, q) = (r.at(phi, y), r.at(-phi, y));
        assert_relative_eq!(p.w, q.w, epsilon = 1e-15, max_relative = 1e-10);
        assert_relative_eq!(p.v, -q.v, epsilon = 1e-15, max_relative = 1e-10);
        assert_relative_eq!(p.strain, q.strain, epsilon = 1e-15, max_relative = 1e-10);
    }
}

#[test]
fn linearity_in_fz_at_a_fixed_patch() {
    let mut m = model(&table2(), 0.0, 30, 100);
    let case = |fz| LoadCase {
        fz_n: fz,
        slip: 0.0,
        load: LoadModel::Distributed,
        patch: PatchSpec::HalfAngle(0.3),
    };
    solve(&mut m, case(1000.0));
    let a = curves(&m, 360);
    solve(&mut m, case(2500.0));
    let b = curves(&m, 360);
    for j in 0..360 {
        assert_relative_eq!(b.w[j], 2.5 * a.w[j], epsilon = 1e-15, max_relative = 1e-10);
        assert_relative_eq!(b.v[j], 2.5 * a.v[j], epsilon = 1e-15, max_relative = 1e-10);
        assert_relative_eq!(
            b.strain[j],
            2.5 * a.strain[j],
            epsilon = 1e-15,
            max_relative = 1e-10
        );
    }
}

#[test]
fn a_rigid_translation_gives_no_strain() {
    // With only modes 0 and 1 the ring translates (n = 1) and rotates (n = 0) rigidly.
    let mut m = model(&table2(), 0.0, 1, 100);
    solve(
        &mut m,
        LoadCase {
            slip: 0.1,
            patch: PatchSpec::HalfAngle(0.3),
            load: LoadModel::Distributed,
            ..LoadCase::default()
        },
    );
    let c = curves(&m, 72);
    assert!(max_abs(&c.w) > 1e-4, "the load must move the ring");
    assert!(max_abs(&c.strain) < 1e-18, "strain {}", max_abs(&c.strain));
    // And the displacement field is a translation: every point moves by the same (dx, dz).
    let mut x = vec![0.0; 72];
    let mut z = vec![0.0; 72];
    let (a, _) = m.response().coefficients();
    let rot = a[0]; // uniform v of the n = 0 rigid rotation
    let v_no_rot: Vec<f64> = c.v.iter().map(|v| v - rot).collect();
    flexring::response::deformed_shape(0.0, &c.phi, &c.w, &v_no_rot, &mut x, &mut z).unwrap();
    for j in 1..72 {
        assert_relative_eq!(x[j], x[0], epsilon = 1e-15);
        assert_relative_eq!(z[j], z[0], epsilon = 1e-15);
    }
}

#[test]
fn speed_invariance_without_damping() {
    let p = table2();
    let mut rest = model(&p, 0.0, 30, 100);
    let mut fast = model(&p, 100.0, 30, 100);
    let case = LoadCase {
        slip: -0.1,
        load: LoadModel::Distributed,
        ..LoadCase::default()
    };
    let sa = solve(&mut rest, case);
    let sb = solve(&mut fast, case);
    assert_relative_eq!(
        sa.patch_half_angle_rad,
        sb.patch_half_angle_rad,
        max_relative = 1e-9
    );
    let (a, b) = (curves(&rest, 360), curves(&fast, 360));
    let scale = max_abs(&a.w);
    for j in 0..360 {
        assert_relative_eq!(a.w[j], b.w[j], epsilon = 1e-9 * scale);
        assert_relative_eq!(a.v[j], b.v[j], epsilon = 1e-9 * scale);
    }
}

#[test]
fn damping_shifts_the_deformation_towards_the_trailing_edge() {
    let mut p = table2();
    p.c_w = 400.0;
    p.c_v = 400.0;
    let mut m = model(&p, 20.0, 30, 100);
    solve(
        &mut m,
        LoadCase {
            load: LoadModel::Distributed,
            ..LoadCase::default()
        },
    );
    let r = m.response();
    // The trailing side (phi > 0) is pushed in further than the leading side.
    for phi in [0.1, 0.3, 0.6] {
        assert!(r.at(phi, 0.0).w < r.at(-phi, 0.0).w, "phi = {phi}");
    }
    // The deepest point of the ring lies behind the patch centre.
    let c = curves(&m, 3600);
    let jmin = (0..3600)
        .min_by(|&i, &j| c.w[i].total_cmp(&c.w[j]))
        .unwrap();
    assert!(c.phi[jmin] > 0.0, "minimum of w at {}", c.phi[jmin]);
}

#[test]
fn convergence_in_modes() {
    let p = table2();
    let mut rims = vec![];
    for modes in [15, 30, 60, 120, 240] {
        let mut m = model(&p, 0.0, modes, 100);
        let s = solve(
            &mut m,
            LoadCase {
                patch: PatchSpec::HalfAngle(0.3),
                load: LoadModel::Distributed,
                ..LoadCase::default()
            },
        );
        rims.push(s.rim_lowering_m);
    }
    let d: Vec<f64> = rims.windows(2).map(|w| (w[1] - w[0]).abs()).collect();
    for k in 1..d.len() {
        assert!(d[k] < d[k - 1], "differences must shrink: {d:?}");
    }
    assert!(d[d.len() - 1] / rims[4] < 1e-4, "{d:?}");
}

#[test]
fn convergence_in_load_steps() {
    let p = table2();
    let run = |steps| {
        let mut m = model(&p, 0.0, 30, steps);
        let s = solve(
            &mut m,
            LoadCase {
                slip: -0.15,
                patch: PatchSpec::HalfAngle(0.3),
                load: LoadModel::Distributed,
                ..LoadCase::default()
            },
        );
        (s.rim_lowering_m, s.fx_n)
    };
    let fine = run(12800);
    let mut errs = vec![];
    for steps in [25, 50, 100, 200, 400, 800] {
        let (rim, fx) = run(steps);
        errs.push((
            (rim - fine.0).abs() / fine.0,
            (fx - fine.1).abs() / fine.1.abs(),
        ));
    }
    // Rim lowering: smooth loads, second order in the step; shrinks every time.
    for k in 1..errs.len() {
        assert!(
            errs[k].0 < errs[k - 1].0,
            "rim lowering errors must shrink: {errs:?}"
        );
    }
    // Fx: the stick/slip transition falls inside one cell, so the error is first order and
    // not monotone; it stays below one cell's share of the force and shrinks overall.
    for (k, steps) in [25.0, 50.0, 100.0, 200.0, 400.0, 800.0].iter().enumerate() {
        assert!(
            errs[k].1 < 1.0 / steps,
            "Fx error {} at {steps} steps",
            errs[k].1
        );
    }
    assert!(errs[5].1 < errs[0].1 / 8.0, "{errs:?}");
    assert!(errs[3].0 < 1e-5, "{errs:?}");
}

#[test]
fn strain_is_tensile_at_the_centre_and_compressive_outside_both_edges() {
    for preset in Preset::ALL {
        let p = preset.params();
        let mut m = model(&p, 0.0, 30, 100);
        let s = solve(
            &mut m,
            LoadCase {
                fz_n: 1000.0,
                load: LoadModel::Distributed,
                ..LoadCase::default()
            },
        );
        let r = m.response();
        let y = -p.h / 2.0;
        let pr = s.patch_half_angle_rad;
        assert!(
            r.at(0.0, y).strain > 0.0,
            "{preset:?}: tension at the centre"
        );
        for phi in [-1.15 * pr, 1.15 * pr] {
            assert!(
                r.at(phi, y).strain < 0.0,
                "{preset:?}: compression at {phi}"
            );
        }
        // And the outer surface sees the opposite sign.
        assert!(r.at(0.0, p.h / 2.0).strain < 0.0);
    }
}

#[test]
fn brush_force_matches_the_textbook_closed_form() {
    // Parabolic-pressure brush model, mu_s = mu_d: F = mu Fz (3ts - 3ts^2 + ts^3), ts <= 1
    // (Pacejka, Tire and Vehicle Dynamics, sec. 3.2); within 0.5 % at 2000 load steps.
    let mut p = table2();
    p.mu_s = 0.9;
    p.mu_d = 0.9;
    let mut m = model(&p, 0.0, 30, 2000);
    for fz in [1000.0, 3000.0, 5000.0] {
        for slip in [-0.3, -0.15, -0.05, -0.01, 0.02, 0.1, 0.25] {
            let s = solve(
                &mut m,
                LoadCase {
                    fz_n: fz,
                    slip,
                    load: LoadModel::Distributed,
                    ..LoadCase::default()
                },
            );
            let want =
                parabolic_brush_force(p.k_x, p.radius, s.patch_half_angle_rad, 0.9, fz, slip);
            assert_relative_eq!(s.fx_n, want, max_relative = 5e-3);
            assert_eq!(
                s.fx_n.signum(),
                slip.signum(),
                "Fx has the sign of the SAE slip"
            );
        }
    }
}

fn peak_strain(c: &Curves) -> f64 {
    max_abs(&c.strain)
}

fn concentrated_vs_distributed(fz: f64) -> (Curves, Curves) {
    let mut m = model(&table2(), 0.0, 30, 100);
    let mut case = LoadCase {
        fz_n: fz,
        load: LoadModel::Distributed,
        ..LoadCase::default()
    };
    solve(&mut m, case);
    let dist = curves(&m, 3600);
    case.load = LoadModel::Concentrated;
    solve(&mut m, case);
    (curves(&m, 3600), dist)
}

#[test]
fn paper_section3_at_500n_displacements_agree_but_concentrated_strain_is_larger() {
    let (conc, dist) = concentrated_vs_distributed(500.0);
    let rel = |a: &[f64], b: &[f64]| {
        let d: Vec<f64> = a.iter().zip(b).map(|(x, y)| x - y).collect();
        max_abs(&d) / max_abs(b)
    };
    assert!(
        rel(&conc.w, &dist.w) < 0.10,
        "w differs by {}",
        rel(&conc.w, &dist.w)
    );
    assert!(
        rel(&conc.v, &dist.v) < 0.10,
        "v differs by {}",
        rel(&conc.v, &dist.v)
    );
    let ratio = peak_strain(&conc) / peak_strain(&dist);
    assert!(ratio > 1.5, "concentrated strain only {ratio} times larger");
}

#[test]
fn paper_section3_at_5000n_strains_differ_by_a_factor_of_four() {
    let (conc, dist) = concentrated_vs_distributed(5000.0);
    let ratio = peak_strain(&conc) / peak_strain(&dist);
    assert!(ratio >= 4.0, "ratio {ratio}");
}

#[test]
fn paper_section3_distributed_shape_is_flat_bottomed_concentrated_has_a_cusp() {
    let (conc, dist) = concentrated_vs_distributed(5000.0);
    let r = 0.3;
    // Largest departure of the bottom from the flat road line z = zc within 4 cm of the
    // centre (well inside the 0.23 m patch at 5000 N), relative to the rim lowering.
    let bottom = |c: &Curves| {
        let mut x = vec![0.0; c.phi.len()];
        let mut z = vec![0.0; c.phi.len()];
        flexring::response::deformed_shape(r, &c.phi, &c.w, &c.v, &mut x, &mut z).unwrap();
        let zc = -(r + c.w[c.phi.len() / 2]);
        let near: Vec<f64> = (0..c.phi.len())
            .filter(|&j| x[j].abs() < 0.04 && z[j] < 0.0)
            .map(|j| (z[j] - zc).abs())
            .collect();
        let lowering = -c.w[c.phi.len() / 2];
        near.iter().fold(0.0f64, |m, v| m.max(*v)) / lowering
    };
    let (flat, cusp) = (bottom(&dist), bottom(&conc));
    assert!(
        flat < 0.05,
        "distributed bottom departs {flat} of the deflection from flat"
    );
    assert!(
        cusp > 0.1 && cusp > 3.0 * flat,
        "concentrated bottom departs only {cusp} from flat"
    );
}

/// With damping the speed changes the response as the modal solution says: a radial point
/// force Q at φ = 0 gives `w(φ) = Q Σ_n n A_n2 cos(nφ − nγ_n)`, with eq. (5) written out here
/// again, independently, at 0, 50 and 100 km/h (and the response does change with speed).
#[test]
fn damped_response_follows_the_modal_solution_at_every_speed() {
    let mut p = Preset::Int1.params();
    p.c_w = 250.0;
    p.c_v = 120.0;
    let fz = 2000.0;
    let modes = 60;
    let mut previous: Option<Vec<f64>> = None;
    for speed_kmh in [0.0, 50.0, 100.0] {
        let mut m = model(&p, speed_kmh, modes, 100);
        solve(
            &mut m,
            LoadCase {
                fz_n: fz,
                load: LoadModel::Concentrated,
                patch: PatchSpec::HalfAngle(0.2),
                ..LoadCase::default()
            },
        );
        let om = speed_kmh / 3.6 / p.radius;
        let (r, ra) = (p.radius, p.rho_a);
        let sigma = p.p0 * p.b * r + ra * r * r * om * om;
        let q = -fz / r;
        let phis: Vec<f64> = (0..73)
            .map(|j| -std::f64::consts::PI + j as f64 * 0.086)
            .collect();
        let mut got = vec![];
        for &phi in &phis {
            let mut w = 0.0;
            for n in 1..=modes {
                let nf = n as f64;
                let one = 1.0 - nf * nf;
                let k = (p.ei * nf * nf / r.powi(4) + sigma / (r * r)) * one * one
                    - p.p0 * p.b / r * one
                    + p.k_v
                    + p.k_w * nf * nf
                    - ra * (1.0 + nf * nf) * om * om;
                let (mn, gn, cn) = (
                    ra * (1.0 + nf * nf),
                    -4.0 * ra * nf * om,
                    p.c_v + p.c_w * nf * nf,
                );
                let (big_m, big_g, big_c) =
                    (k - (nf * om).powi(2) * mn, nf * om * gn, nf * om * cn);
                let a1 =
                    1.0 / (std::f64::consts::PI * ((big_m - big_g).powi(2) + big_c.powi(2)).sqrt());
                let n_gamma = big_c.atan2(big_m - big_g);
                w += q * nf * (nf * a1) * (nf * phi - n_gamma).cos();
            }
            let model_w = m.response().at(phi, 0.0).w;
            assert_relative_eq!(model_w, w, epsilon = 1e-12, max_relative = 1e-9);
            got.push(model_w);
        }
        if let Some(prev) = previous {
            let change = got
                .iter()
                .zip(&prev)
                .fold(0.0f64, |a, (x, y)| a.max((x - y).abs()));
            let scale = got.iter().fold(0.0f64, |a, x| a.max(x.abs()));
            assert!(
                change > 1e-3 * scale,
                "{speed_kmh} km/h: the speed changed nothing"
            );
        }
        previous = Some(got);
    }
}
