//! `flexring figures` and the `--plot` options of `simulate`.

mod common;
use common::{flexring, temp_dir};

use std::path::Path;

/// A non-empty, well-formed SVG document.
fn check_svg(path: &Path) {
    let text = std::fs::read_to_string(path).unwrap();
    assert!(!text.is_empty(), "{} is empty", path.display());
    let doc = roxmltree::Document::parse(&text)
        .unwrap_or_else(|e| panic!("{} is not XML: {e}", path.display()));
    assert_eq!(doc.root_element().tag_name().name(), "svg");
}

/// A PNG with the right signature and the expected size (from its IHDR chunk).
fn check_png(path: &Path, width: u32, height: u32) {
    let b = std::fs::read(path).unwrap();
    assert!(b.len() > 1000, "{} is too small", path.display());
    assert_eq!(&b[..8], b"\x89PNG\r\n\x1a\n", "{}", path.display());
    assert_eq!(&b[12..16], b"IHDR");
    let w = u32::from_be_bytes(b[16..20].try_into().unwrap());
    let h = u32::from_be_bytes(b[20..24].try_into().unwrap());
    assert_eq!((w, h), (width, height), "{}", path.display());
}

fn simulate_rows(args: &[String]) -> Vec<String> {
    let mut argv = vec!["simulate"];
    argv.extend(args.iter().map(String::as_str));
    let out = flexring(&argv);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout)
        .unwrap()
        .lines()
        .skip(1)
        .map(String::from)
        .collect()
}

fn simulate_summary(args: &[String]) -> serde_json::Value {
    let mut argv = vec!["simulate", "--format", "json"];
    argv.extend(args.iter().map(String::as_str));
    let out = flexring(&argv);
    assert!(out.status.success());
    serde_json::from_slice::<serde_json::Value>(&out.stdout).unwrap()["summary"].clone()
}

#[test]
fn figures_writes_every_panel_with_data_that_simulate_reproduces() {
    let dir = temp_dir("figures");
    // What the folder held before is left as it is (it used to be deleted).
    std::fs::write(dir.join("thesis.txt"), "x").unwrap();
    std::fs::create_dir(dir.join("notes")).unwrap();
    std::fs::write(dir.join("notes/a.md"), "y").unwrap();
    let out = flexring(&["figures", "--out", dir.to_str().unwrap()]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert_eq!(
        std::fs::read_to_string(dir.join("thesis.txt")).unwrap(),
        "x"
    );
    assert_eq!(
        std::fs::read_to_string(dir.join("notes/a.md")).unwrap(),
        "y"
    );
    let hidden: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .filter_map(|e| e.ok())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.starts_with('.'))
        .collect();
    assert!(hidden.is_empty(), "temporary files left: {hidden:?}");
    let manifest: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("figures.json")).unwrap()).unwrap();
    let entries = manifest.as_array().unwrap();
    let ids: Vec<&str> = entries.iter().map(|e| e["id"].as_str().unwrap()).collect();
    for want in [
        "fig02a", "fig02b", "fig03a", "fig03b", "fig04a", "fig04b", "fig05a", "fig05b", "fig06a",
        "fig06b", "fig07", "fig08a", "fig08b", "fig09", "fig13", "fx_slip", "contact",
    ] {
        assert!(ids.contains(&want), "{want} missing from {ids:?}");
    }
    let index = std::fs::read_to_string(dir.join("index.md")).unwrap();
    for e in entries {
        let (w, h) = (
            e["width"].as_u64().unwrap() as u32,
            e["height"].as_u64().unwrap() as u32,
        );
        check_svg(&dir.join(e["svg"].as_str().unwrap()));
        check_png(&dir.join(e["png"].as_str().unwrap()), w, h);
        assert!(index.contains(e["png"].as_str().unwrap()));
        assert!(index.contains(e["caption"].as_str().unwrap()));
        let csv = std::fs::read_to_string(dir.join(e["csv"].as_str().unwrap())).unwrap();
        let mut lines = csv.lines();
        let header = lines.next().unwrap();
        let rows: Vec<&str> = lines.collect();
        let curves = e["curves"].as_array().unwrap();
        let args = |c: &serde_json::Value| -> Vec<String> {
            c["args"]
                .as_array()
                .unwrap()
                .iter()
                .map(|a| a.as_str().unwrap().to_string())
                .collect()
        };
        match e["kind"].as_str().unwrap() {
            "response" | "shape" => {
                assert_eq!(header, "curve,phi_rad,w_m,v_m,strain,x_m,z_m");
                for c in curves {
                    let label = c["label"].as_str().unwrap();
                    let ours: Vec<&str> = rows
                        .iter()
                        .filter_map(|r| r.strip_prefix(label).and_then(|r| r.strip_prefix(',')))
                        .collect();
                    let theirs = simulate_rows(&args(c));
                    assert_eq!(ours, theirs, "{}: curve {label}", e["id"]);
                }
            }
            "traction" => {
                // The stress integrates to the Fx that simulate reports.
                let c = &curves[0];
                let s = simulate_summary(&args(c));
                let phi: Vec<f64> = rows
                    .iter()
                    .map(|r| r.split(',').next().unwrap().parse().unwrap())
                    .collect();
                let tau: f64 = rows
                    .iter()
                    .map(|r| r.split(',').nth(1).unwrap().parse::<f64>().unwrap())
                    .sum();
                let dphi = phi[1] - phi[0];
                let fx = tau * 0.3 * dphi;
                approx::assert_relative_eq!(fx, s["fx_n"].as_f64().unwrap(), max_relative = 1e-9);
            }
            "fx_slip" => {
                assert_eq!(header, "curve,slip,fx_n");
                let c = &curves[1];
                let label = c["label"].as_str().unwrap();
                for row in rows.iter().filter(|r| r.starts_with(label)).step_by(10) {
                    let f: Vec<&str> = row.split(',').collect();
                    let mut a = args(c);
                    a.extend(["--slip".to_string(), f[1].to_string()]);
                    let s = simulate_summary(&a);
                    assert_eq!(
                        f[2].parse::<f64>().unwrap(),
                        s["fx_n"].as_f64().unwrap(),
                        "{row}"
                    );
                }
            }
            "fy_mz_slip_angle" => {
                // Each row is simulate's Fy and Mz at that slip angle; Fy is ISO-signed and
                // within the friction limit (μ_d times the pressure's integral along the arc,
                // which is Fz/cos φ on average: 0.4 % above μ_d Fz at 5000 N).
                assert_eq!(header, "curve,slip_angle_rad,fy_n,mz_nm");
                let c = &curves[2];
                let label = c["label"].as_str().unwrap();
                for row in rows.iter().filter(|r| r.starts_with(label)).step_by(7) {
                    let f: Vec<&str> = row.split(',').collect();
                    let mut a = args(c);
                    a.extend(["--slip-angle-rad".to_string(), f[1].to_string()]);
                    let s = simulate_summary(&a);
                    assert_eq!(
                        f[2].parse::<f64>().unwrap(),
                        s["fy_n"].as_f64().unwrap(),
                        "{row}"
                    );
                    assert_eq!(
                        f[3].parse::<f64>().unwrap(),
                        s["mz_nm"].as_f64().unwrap(),
                        "{row}"
                    );
                    let fy = f[2].parse::<f64>().unwrap();
                    assert!((-0.8 * 5000.0 * 1.01..=0.0).contains(&fy), "{row}");
                }
            }
            "contact" => {
                // The pressure is simulate's `pressure_n_per_m` at the same angles; the
                // unilateral belts have no gap where there is pressure.
                assert_eq!(header, "curve,phi_rad,pressure_n_per_m,gap_m");
                for c in curves {
                    let label = c["label"].as_str().unwrap();
                    let mut argv: Vec<String> =
                        vec!["simulate".into(), "--format".into(), "json".into()];
                    argv.extend(args(c));
                    let argv: Vec<&str> = argv.iter().map(String::as_str).collect();
                    let out = flexring(&argv);
                    assert!(out.status.success());
                    let j: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
                    let phi = j["phi_rad"].as_array().unwrap();
                    let q = j["pressure_n_per_m"].as_array().unwrap();
                    let delta = j["summary"]["rim_lowering_m"].as_f64().unwrap();
                    let ours: Vec<Vec<f64>> = rows
                        .iter()
                        .filter_map(|r| r.strip_prefix(label).and_then(|r| r.strip_prefix(',')))
                        .map(|r| r.split(',').map(|x| x.parse().unwrap()).collect())
                        .collect();
                    assert!(ours.len() > 20, "{label}");
                    for row in &ours {
                        // (serde_json may parse a float one ulp off: compare to 1e-12.)
                        let k = phi
                            .iter()
                            .position(|p| (p.as_f64().unwrap() - row[0]).abs() < 1e-12)
                            .unwrap();
                        let want = q[k].as_f64().unwrap();
                        assert!(
                            (row[1] - want).abs() <= 1e-12 * want.abs(),
                            "{label} at {}",
                            row[0]
                        );
                        if label.starts_with("unilateral") && row[1] > 0.0 {
                            assert!(
                                row[2].abs() < 5e-3 * delta,
                                "{label}: gap {} at {}",
                                row[2],
                                row[0]
                            );
                        }
                    }
                }
            }
            k => panic!("unknown kind {k}"),
        }
    }
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn figures_fails_clearly_on_an_unwritable_folder() {
    let dir = temp_dir("unwritable");
    let file = dir.join("a-file");
    std::fs::write(&file, "not a folder").unwrap();
    let target = file.join("figures");
    let out = flexring(&["figures", "--out", target.to_str().unwrap()]);
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("cannot create the output folder"), "{err}");
    assert!(err.contains(target.to_str().unwrap()), "{err}");
    assert!(!err.contains("panicked"), "{err}");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn simulate_plots_itself() {
    let dir = temp_dir("plot");
    for ext in ["svg", "png"] {
        let plot = dir.join(format!("run.{ext}"));
        let shape = dir.join(format!("shape.{ext}"));
        let out = flexring(&[
            "simulate",
            "--slip",
            "-0.1",
            "--out",
            dir.join("run.csv").to_str().unwrap(),
            "--plot",
            plot.to_str().unwrap(),
            "--plot-shape",
            shape.to_str().unwrap(),
            "--shape-scale",
            "4",
        ]);
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        if ext == "svg" {
            check_svg(&plot);
            check_svg(&shape);
            let text = std::fs::read_to_string(&plot).unwrap();
            assert!(text.contains("strain") && text.contains("phi [deg]"));
        } else {
            check_png(&plot, 900, 50 + 3 * 420);
            check_png(&shape, 820, 50 + 800);
        }
    }
    let out = flexring(&["simulate", "--plot", dir.join("x.pdf").to_str().unwrap()]);
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains(".svg or .png"));
    std::fs::remove_dir_all(&dir).ok();
}
