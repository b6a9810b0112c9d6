//! The out-of-plane ring and the lateral brush (#27): the closed-form limits, the beam
//! theory, symmetry, linearity, equilibrium, combined slip.

use approx::assert_relative_eq;
use flexring::brush::parabolic_brush_force;
use flexring::lateral::{LateralContact, LateralParams, LateralRing};
use flexring::{LoadCase, LoadModel, Model, ModelConfig, Params, PatchSpec, Preset};

/// A tire with one friction coefficient, its parabola case solved at `fz` and `slip`.
fn solved(p: &Params, fz: f64, slip: f64) -> (Model, flexring::Summary) {
    let mut model = Model::new(p, ModelConfig::default()).unwrap();
    let s = model
        .solve(&LoadCase {
            fz_n: fz,
            slip,
            load: LoadModel::Distributed,
            patch: PatchSpec::Geometric,
        })
        .unwrap();
    (model, s)
}

fn one_mu(preset: Preset, mu: f64) -> Params {
    let mut p = preset.params();
    p.mu_s = mu;
    p.mu_d = mu;
    p
}

/// A carcass so stiff out of the plane that it is rigid.
fn rigid(p: &Params) -> LateralParams {
    LateralParams {
        ei_lat: 1e12,
        gj: 1e12,
        k_y: 1e15,
        k_theta: 1e15,
        ..LateralParams::derived(p)
    }
}

#[test]
fn a_rigid_carcass_is_the_rigid_brush() {
    for preset in Preset::ALL {
        let p = one_mu(preset, 0.9);
        let lat = rigid(&p);
        for fz in [1000.0, 3000.0, 5000.0] {
            let (model, s) = solved(&p, fz, 0.0);
            let mut c = LateralContact::new(&p, &lat, 0.0, model.loads().capacity()).unwrap();
            let a = p.radius * s.patch_half_angle_rad;
            let small = c.solve(model.loads(), s.patch_lead_rad, 0.0, 1e-8).unwrap();
            // C_α = 2 k a², t_p = a/3 (the midpoint rule's error is 1/(4N²)).
            assert_relative_eq!(
                small.cornering_stiffness_n_per_rad,
                2.0 * lat.k_y_tread * a * a,
                max_relative = 1e-4
            );
            assert_relative_eq!(small.pneumatic_trail_m, a / 3.0, max_relative = 1e-3);
            // The closed form at any α on the parabola (Pacejka, section 3.2).
            let theta = 2.0 * lat.k_y_tread * a * a / (3.0 * 0.9 * fz);
            for alpha in [0.002, 0.01, 0.03, 0.08, 0.3] {
                let r = c
                    .solve(model.loads(), s.patch_lead_rad, 0.0, alpha)
                    .unwrap();
                let t = alpha.tan();
                let fy = -parabolic_brush_force(
                    lat.k_y_tread * p.radius,
                    p.radius,
                    s.patch_half_angle_rad,
                    0.9,
                    fz,
                    t,
                );
                assert!(
                    (r.fy_n - fy).abs() < 5e-3 * 0.9 * fz,
                    "{preset:?} {fz} {alpha}: {} vs {fy}",
                    r.fy_n
                );
                let l = (theta * t).min(1.0);
                let mz = 0.9 * fz * a * l * (1.0 - l).powi(3);
                assert!(
                    (r.mz_nm - mz).abs() < 1e-2 * 0.9 * fz * a,
                    "{preset:?} {fz} {alpha}: {} vs {mz}",
                    r.mz_nm
                );
            }
            // Saturation at μ Fz.
            let full = c.solve(model.loads(), s.patch_lead_rad, 0.0, 1.2).unwrap();
            assert_relative_eq!(full.fy_n, -0.9 * fz, max_relative = 1e-3);
            assert_eq!(full.sliding_share, 1.0);
        }
    }
}

#[test]
fn signs_follow_iso_and_fy_is_odd_in_the_slip_angle() {
    let p = Preset::Table2.params();
    let lat = LateralParams::derived(&p);
    let (model, s) = solved(&p, 3000.0, 0.0);
    let mut c = LateralContact::new(&p, &lat, 0.0, model.loads().capacity()).unwrap();
    let plus = c.solve(model.loads(), s.patch_lead_rad, 0.0, 0.02).unwrap();
    let minus = c
        .solve(model.loads(), s.patch_lead_rad, 0.0, -0.02)
        .unwrap();
    assert!(plus.fy_n < 0.0 && plus.mz_nm > 0.0, "{plus:?}");
    assert!(plus.cornering_stiffness_n_per_rad > 0.0 && plus.pneumatic_trail_m > 0.0);
    assert_relative_eq!(minus.fy_n, -plus.fy_n, max_relative = 1e-9);
    assert_relative_eq!(minus.mz_nm, -plus.mz_nm, max_relative = 1e-9);
    let zero = c.solve(model.loads(), s.patch_lead_rad, 0.0, 0.0).unwrap();
    assert_eq!(zero.fy_n, 0.0);
    assert!(zero.pneumatic_trail_m > 0.0 && zero.pneumatic_trail_m.is_finite());
}

#[test]
fn small_slip_angles_are_linear() {
    let p = Preset::Int1.params();
    let lat = LateralParams::derived(&p);
    let (model, s) = solved(&p, 3000.0, 0.0);
    let mut c = LateralContact::new(&p, &lat, 0.0, model.loads().capacity()).unwrap();
    let one = c.solve(model.loads(), s.patch_lead_rad, 0.0, 1e-5).unwrap();
    let two = c.solve(model.loads(), s.patch_lead_rad, 0.0, 2e-5).unwrap();
    assert_relative_eq!(two.fy_n, 2.0 * one.fy_n, max_relative = 1e-8);
    assert_relative_eq!(two.mz_nm, 2.0 * one.mz_nm, max_relative = 1e-8);
    assert_relative_eq!(
        -one.fy_n / 1e-5,
        one.cornering_stiffness_n_per_rad,
        max_relative = 1e-6
    );
}

/// The ring's foundation carries the lateral force: `∮ k_y u ds = Fy` (mode 0).
#[test]
fn the_foundation_carries_the_lateral_force() {
    let p = Preset::Table2.params();
    let lat = LateralParams::derived(&p);
    let (model, s) = solved(&p, 3000.0, 0.0);
    let mut c = LateralContact::new(&p, &lat, 0.0, model.loads().capacity()).unwrap();
    let r = c.solve(model.loads(), s.patch_lead_rad, 0.0, 0.03).unwrap();
    let n = 2048;
    let phi: Vec<f64> = (0..n)
        .map(|i| -std::f64::consts::PI + 2.0 * std::f64::consts::PI * i as f64 / n as f64)
        .collect();
    let (mut u, mut t) = (vec![0.0; n], vec![0.0; n]);
    c.respond(&phi, &mut u, &mut t).unwrap();
    let carried: f64 =
        u.iter().sum::<f64>() * lat.k_y * p.radius * 2.0 * std::f64::consts::PI / n as f64;
    assert_relative_eq!(carried, r.fy_n, max_relative = 1e-9);
    // The patch moves towards the force (Fy < 0: u < 0 there).
    assert!(u[n / 2] < 0.0, "{}", u[n / 2]);
}

/// A flexible carcass lowers the cornering stiffness as the beam on an elastic (Winkler)
/// foundation predicts: with no twist (k_θ → ∞) and no tension, a ring much longer than the
/// beam's wavelength is the infinite beam, whose point compliance is
/// `g(x) = β/(2 k_y) e^{−β|x|} (cos β|x| + sin β|x|)`, `β = (k_y / 4 EI)^{1/4}`. The brush
/// on that beam, solved here with its own kernel, gives the ratio C_α/C_α,rigid.
#[test]
fn a_flexible_carcass_lowers_the_cornering_stiffness_as_the_beam_theory_does() {
    let mut p = Preset::Table2.params();
    p.p0 = 1.0; // no tension (1 Pa: T = 0.04 N)
    let fz = 3000.0;
    let (model, s) = solved(&p, fz, 0.0);
    let a = p.radius * s.patch_half_angle_rad;
    let mut last = 0.0;
    for ei_lat in [0.3, 1.0, 3.0, 10.0] {
        let lat = LateralParams {
            ei_lat,
            gj: 1e-6,
            k_y: 3e5,
            k_theta: 1e12,
            ..LateralParams::derived(&p)
        };
        let mut c = LateralContact::new(&p, &lat, 0.0, model.loads().capacity()).unwrap();
        let r = c.solve(model.loads(), s.patch_lead_rad, 0.0, 0.0).unwrap();
        let ratio = r.cornering_stiffness_n_per_rad / (2.0 * lat.k_y_tread * a * a);
        // The beam's own solve: τ_i + k Σ_j (g(x_i − x_j) − g(x_f − x_j)) w τ_j = −k d_i.
        let beta = (lat.k_y / (4.0 * ei_lat)).powf(0.25);
        let g = |x: f64| {
            let x = x.abs();
            beta / (2.0 * lat.k_y) * (-beta * x).exp() * ((beta * x).cos() + (beta * x).sin())
        };
        let phi = model.loads().phi();
        let m = phi.len();
        let w = p.radius * model.loads().dphi();
        let x = |f: f64| -p.radius * f;
        let mut mat = vec![0.0; m * m];
        let mut rhs = vec![0.0; m];
        for i in 0..m {
            for j in 0..m {
                mat[i * m + j] = lat.k_y_tread
                    * w
                    * (g(x(phi[i]) - x(phi[j])) - g(x(s.patch_lead_rad) - x(phi[j])));
            }
            mat[i * m + i] += 1.0;
            rhs[i] = -lat.k_y_tread * p.radius * (phi[i] - s.patch_lead_rad);
        }
        let tau = solve_dense(mat, rhs, m);
        let beam = -tau.iter().sum::<f64>() * w / (2.0 * lat.k_y_tread * a * a);
        assert_relative_eq!(ratio, beam, max_relative = 2e-4);
        assert!(
            ratio < 1.0 && ratio > last,
            "EI_lat {ei_lat}: {ratio} after {last}"
        );
        last = ratio;
    }
}

/// Gaussian elimination with partial pivoting (the test's own, not the crate's LU).
fn solve_dense(mut a: Vec<f64>, mut b: Vec<f64>, n: usize) -> Vec<f64> {
    for k in 0..n {
        let p = (k..n)
            .max_by(|&i, &j| a[i * n + k].abs().total_cmp(&a[j * n + k].abs()))
            .unwrap();
        for c in 0..n {
            a.swap(k * n + c, p * n + c);
        }
        b.swap(k, p);
        for i in k + 1..n {
            let f = a[i * n + k] / a[k * n + k];
            for c in k..n {
                a[i * n + c] -= f * a[k * n + c];
            }
            b[i] -= f * b[k];
        }
    }
    let mut x = vec![0.0; n];
    for i in (0..n).rev() {
        let s: f64 = (i + 1..n).map(|c| a[i * n + c] * x[c]).sum();
        x[i] = (b[i] - s) / a[i * n + i];
    }
    x
}

/// Combined slip: one friction limit on the resultant. At full sliding the force lies on the
/// friction circle `|(Fx, Fy)| = μ_d Fz`, inside it before; pure slip gives the in-plane Fx.
#[test]
fn combined_slip_traces_the_friction_circle() {
    let p = Preset::Table2.params();
    let lat = LateralParams::derived(&p);
    let fz = 3000.0;
    for slip in [0.0, 0.02, 0.1, 0.4, -0.4] {
        let (model, s) = solved(&p, fz, slip);
        let mut c = LateralContact::new(&p, &lat, 0.0, model.loads().capacity()).unwrap();
        let pure = c.solve(model.loads(), s.patch_lead_rad, slip, 0.0).unwrap();
        assert_relative_eq!(
            pure.fx_combined_n,
            s.fx_n,
            max_relative = 1e-12,
            epsilon = 1e-9
        );
        for alpha in [0.01, 0.05, 0.2, 0.6, 1.2] {
            let r = c
                .solve(model.loads(), s.patch_lead_rad, slip, alpha)
                .unwrap();
            let f = r.fx_combined_n.hypot(r.fy_n);
            assert!(f <= p.mu_s * fz * (1.0 + 1e-9), "{slip} {alpha}: {f}");
            if r.sliding_share == 1.0 {
                // At most μ_d times the pressure's integral (Fz to the discretisation): equal
                // where every point slides the same way (within 0.6 % here: the feedback
                // turns the directions along the patch).
                let w = p.radius * model.loads().dphi();
                let carried: f64 = model.loads().pressure().iter().sum::<f64>() * w;
                assert!(f <= p.mu_d * carried * (1.0 + 1e-12), "{f} {carried}");
                assert_relative_eq!(f, p.mu_d * carried, max_relative = 1e-2);
                // Sliding along the adhesion stress: Fy opposes α, Fx follows the slip.
                assert!(r.fy_n < 0.0 && r.fx_combined_n * slip >= 0.0, "{r:?}");
            }
            assert!(r.fx_combined_n.abs() <= s.fx_n.abs() * (1.0 + 1e-9) + 1e-9);
        }
    }
}

/// Without damping the steady lateral deformation does not depend on the speed; with it,
/// it does.
#[test]
fn only_damping_makes_the_speed_matter() {
    let p = Preset::Int2.params();
    let lat = LateralParams::derived(&p);
    let (model, s) = solved(&p, 3000.0, 0.0);
    let run = |p: &Params, kmh: f64| {
        let mut c = LateralContact::new(p, &lat, kmh, model.loads().capacity()).unwrap();
        c.solve(model.loads(), s.patch_lead_rad, 0.0, 0.02).unwrap()
    };
    assert_relative_eq!(run(&p, 0.0).fy_n, run(&p, 120.0).fy_n, max_relative = 1e-12);
    let d = Preset::Int2.damped_params();
    assert!((run(&d, 0.0).mz_nm - run(&d, 120.0).mz_nm).abs() > 1e-6 * run(&d, 0.0).mz_nm.abs());
}

#[test]
fn bad_inputs_are_errors() {
    let p = Preset::Table2.params();
    let mut lat = LateralParams::derived(&p);
    assert!(lat.set("k_y", -1.0).is_err());
    assert!(lat.set("k_y", f64::NAN).is_err());
    assert!(lat.set("no_such", 1.0).is_err());
    lat.set("gj", 5.0).unwrap();
    assert_eq!(lat.get("gj").unwrap(), 5.0);
    let (model, s) = solved(&p, 3000.0, 0.0);
    let mut c = LateralContact::new(&p, &lat, 0.0, model.loads().capacity()).unwrap();
    for bad in [f64::NAN, 2.0, -1.6] {
        assert!(c.solve(model.loads(), s.patch_lead_rad, 0.0, bad).is_err());
    }
    assert!(LateralRing::new(&p, &lat, f64::NAN, 10).is_err());
    assert!(LateralRing::new(&p, &lat, 0.0, 0).is_err());
}

/// The curves of the report (`cargo test -p flexring --test lateral -- --ignored
/// --nocapture`): each preset's derived lateral keys, Fy and Mz against α at 1000, 3000 and
/// 5000 N on the parabola, with the rigid carcass's cornering stiffness beside.
#[test]
#[ignore]
fn print_the_lateral_curves() {
    for preset in Preset::ALL {
        let p = preset.params();
        let lat = LateralParams::derived(&p);
        println!("{preset:?}: {lat:?}");
        for fz in [1000.0, 3000.0, 5000.0] {
            let (model, s) = solved(&p, fz, 0.0);
            let mut c = LateralContact::new(&p, &lat, 0.0, model.loads().capacity()).unwrap();
            let mut r = LateralContact::new(&p, &rigid(&p), 0.0, model.loads().capacity()).unwrap();
            let z = c.solve(model.loads(), s.patch_lead_rad, 0.0, 0.0).unwrap();
            let zr = r.solve(model.loads(), s.patch_lead_rad, 0.0, 0.0).unwrap();
            print!(
                "  Fz {fz:5}: C_a {:8.0} N/rad (rigid {:8.0}, ratio {:.3}), t_p {:.4} m (rigid {:.4});",
                z.cornering_stiffness_n_per_rad,
                zr.cornering_stiffness_n_per_rad,
                z.cornering_stiffness_n_per_rad / zr.cornering_stiffness_n_per_rad,
                z.pneumatic_trail_m,
                zr.pneumatic_trail_m
            );
            for deg in [1.0f64, 2.0, 4.0, 8.0, 15.0] {
                let l = c
                    .solve(model.loads(), s.patch_lead_rad, 0.0, deg.to_radians())
                    .unwrap();
                print!(" {deg}°: Fy {:.0} Mz {:.1}", l.fy_n, l.mz_nm);
            }
            println!();
        }
    }
}

/// The lateral brush works on the unilateral contact's pressure too (its grid is wider than
/// the patch: only the points in contact are solved): rigid, its small-α cornering
/// stiffness is `2 k a²` whatever the pressure's shape, with `a` half the patch's arc; the
/// flexible carcass lowers it.
#[test]
fn the_unilateral_pressure_carries_the_lateral_brush() {
    for preset in Preset::ALL {
        let p = preset.params();
        let lat = LateralParams::derived(&p);
        let mut model = Model::new(&p, ModelConfig::converged(&p, 0.0)).unwrap();
        let s = model.solve(&LoadCase::default()).unwrap();
        let loads = model.loads();
        let in_contact = loads.points_in_contact();
        let a = 0.5 * p.radius * (s.patch_trail_rad - s.patch_lead_rad);
        let mut rigid_c = LateralContact::new(&p, &rigid(&p), 0.0, in_contact).unwrap();
        let r0 = rigid_c.solve(loads, s.patch_lead_rad, 0.0, 0.0).unwrap();
        assert_relative_eq!(
            r0.cornering_stiffness_n_per_rad,
            2.0 * lat.k_y_tread * a * a,
            max_relative = 2e-3
        );
        let mut c = LateralContact::new(&p, &lat, 0.0, in_contact).unwrap();
        let r = c.solve(loads, s.patch_lead_rad, 0.0, 0.02).unwrap();
        assert!(r.fy_n < 0.0 && r.mz_nm > 0.0, "{r:?}");
        assert!(r.cornering_stiffness_n_per_rad < r0.cornering_stiffness_n_per_rad);
    }
}

/// The extremes a hostile tester found: a vanishing sidewall stiffness is a limit, not the
/// rigid answer (the uniform translation, which cancels in the brush, is left out of its
/// kernel); huge stiffnesses are the rigid carcass, not an overflow.
#[test]
fn extreme_stiffnesses_are_limits() {
    let p = Preset::Table2.params();
    let (model, s) = solved(&p, 3000.0, 0.0);
    let c_alpha = |key: &str, v: f64| {
        let mut lat = LateralParams::derived(&p);
        lat.set(key, v).unwrap();
        let mut c = LateralContact::new(&p, &lat, 0.0, model.loads().capacity()).unwrap();
        c.solve(model.loads(), s.patch_lead_rad, 0.0, 0.01)
            .unwrap()
            .cornering_stiffness_n_per_rad
    };
    let rigid = {
        let mut c = LateralContact::new(&p, &rigid(&p), 0.0, model.loads().capacity()).unwrap();
        c.solve(model.loads(), s.patch_lead_rad, 0.0, 0.01)
            .unwrap()
            .cornering_stiffness_n_per_rad
    };
    let soft = c_alpha("k_y", 1e-12);
    assert_relative_eq!(soft, c_alpha("k_y", 1e-3), max_relative = 1e-6);
    assert!(soft < c_alpha("k_y", 1e5) && c_alpha("k_y", 1e5) < rigid);
    for (key, v) in [
        ("k_y", 1e300),
        ("k_theta", 1e200),
        ("ei_lat", 1e19),
        ("gj", 1e19),
    ] {
        let c = c_alpha(key, v);
        assert!(
            c.is_finite() && c > 0.0 && c <= rigid * (1.0 + 1e-6),
            "{key}={v}: {c}"
        );
    }
}

/// The lateral sensor channels (L8)-(L10) against second differences of the solved u and θ.
#[test]
fn the_lateral_readings_are_the_rings_curvature_and_acceleration() {
    use flexring::sensor::lateral::lateral_readings;
    let p = Preset::Int1.params();
    let (model, s) = solved(&p, 3000.0, 0.0);
    let (mut brush, _) = LateralContact::of_solved(&model, &s, 0.03).unwrap();
    let phi: Vec<f64> = (0..200).map(|i| -0.6 + 0.006 * i as f64).collect();
    let (y, y_lat, kmh) = (p.inner_liner_offset(), 0.05, 60.0);
    let r = lateral_readings(&mut brush, &p, kmh, y, y_lat, &phi).unwrap();
    let h = 1e-3;
    let at = |brush: &mut LateralContact, f: f64| {
        let (mut u, mut t) = ([0.0; 3], [0.0; 3]);
        brush.respond(&[f - h, f, f + h], &mut u, &mut t).unwrap();
        (
            (u[0] - 2.0 * u[1] + u[2]) / (h * h),
            (t[0] - 2.0 * t[1] + t[2]) / (h * h),
            t[1],
        )
    };
    let omega = kmh / 3.6 / p.radius;
    let (emax, amax) = (
        r.strain_lat.iter().fold(0.0f64, |m, x| m.max(x.abs())),
        r.a_y_mps2.iter().fold(0.0f64, |m, x| m.max(x.abs())),
    );
    for (j, f) in phi.iter().enumerate() {
        let (u2, t2, t) = at(&mut brush, *f);
        let kappa = u2 / (p.radius * p.radius) - t / p.radius;
        assert!((r.strain_lat[j] + y_lat * kappa).abs() < 1e-3 * emax, "{f}");
        assert_eq!(r.strain_diff[j], 2.0 * r.strain_lat[j]);
        let a = omega * omega * (u2 - y * t2);
        assert!(
            (r.a_y_mps2[j] - a).abs() < 1e-3 * amax,
            "{f}: {} vs {a}",
            r.a_y_mps2[j]
        );
    }
    assert!(
        lateral_readings(&mut brush, &p, kmh, y, 0.2, &phi).is_err(),
        "off the belt"
    );
}

/// The brush's kernel table against the series it tabulates, at off-grid angles.
#[test]
fn the_kernel_table_is_the_series() {
    for preset in Preset::ALL {
        let p = preset.damped_params();
        let ring = LateralRing::new(
            &p,
            &LateralParams::of(&p),
            80.0,
            flexring::config::LATERAL_MODES,
        )
        .unwrap();
        let lever = 0.5 * p.h + p.t_t;
        let table = ring.kernel_table(lever, 1.2, 4096);
        let scale = ring.kernel(lever, 0.0).abs();
        for k in 0..997 {
            let d = -1.19 + 2.38 * k as f64 / 997.0 + 1.234e-5;
            let (a, b) = (table.at(d).unwrap(), ring.kernel(lever, d));
            assert!((a - b).abs() < 1e-8 * scale, "{preset:?} {d}: {a} vs {b}");
        }
        assert!(table.at(1.5).is_none() && table.at(-1.5).is_none());
    }
}

/// The ring's response (Clenshaw's recurrence over the modes) against its harmonics summed
/// term by term, `Re Σ U_n e^{inφ}` and `Re Σ −n² U_n e^{inφ}`, at angles around the ring.
#[test]
fn the_response_is_its_harmonics_summed() {
    for preset in Preset::ALL {
        let p = preset.damped_params();
        let mut ring = LateralRing::new(
            &p,
            &LateralParams::of(&p),
            80.0,
            flexring::config::LATERAL_MODES,
        )
        .unwrap();
        let lever = 0.5 * p.h + p.t_t;
        let phi_in: Vec<f64> = (0..40).map(|i| -0.2 + 0.01 * i as f64).collect();
        let forces: Vec<f64> = phi_in
            .iter()
            .map(|f| 100.0 * (1.0 - 25.0 * f * f))
            .collect();
        let mut h = vec![[(0.0, 0.0); 2]; ring.modes() + 1];
        ring.harmonics(lever, &phi_in, &forces, &mut h);
        let phi_out: Vec<f64> = (0..61).map(|i| -3.1 + 0.1033 * i as f64).collect();
        let n = phi_out.len();
        let (mut u, mut t, mut u2, mut t2) =
            (vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        ring.respond_with_second(
            lever,
            &phi_in,
            &forces,
            &phi_out,
            (&mut u, &mut t),
            (&mut u2, &mut t2),
        )
        .unwrap();
        let sum = |phi: f64, q: usize, order: i32| -> f64 {
            h.iter()
                .enumerate()
                .map(|(k, w)| {
                    let f = if order == 2 { -((k * k) as f64) } else { 1.0 };
                    let a = k as f64 * phi;
                    f * (w[q].0 * a.cos() - w[q].1 * a.sin())
                })
                .sum()
        };
        let scale = |v: &[f64]| v.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        let (su, st, su2, st2) = (scale(&u), scale(&t), scale(&u2), scale(&t2));
        for (j, phi) in phi_out.iter().enumerate() {
            for (got, want, s) in [
                (u[j], sum(*phi, 0, 0), su),
                (t[j], sum(*phi, 1, 0), st),
                (u2[j], sum(*phi, 0, 2), su2),
                (t2[j], sum(*phi, 1, 2), st2),
            ] {
                assert!(
                    (got - want).abs() < 1e-10 * s,
                    "{preset:?} {phi}: {got} vs {want}"
                );
            }
        }
    }
}
