//! The crate's unit tests of its tire files, records and tables.

use super::*;
use flexring::{Curves, Preset};

#[test]
fn preset_round_trips_through_toml_exactly() {
    for preset in Preset::ALL {
        let p = preset.params();
        let text = params_to_toml(&p, &[preset.description()]);
        let q = params_from_toml(&text, "test.toml").unwrap();
        assert_eq!(p, q, "{text}");
    }
}

#[test]
fn preset_base_with_overrides() {
    let p = params_from_toml("preset = \"int2\"\nk_w = 5e5\np0 = 200000\n", "t").unwrap();
    assert_eq!(p.k_w, 5e5);
    assert_eq!(p.p0, 2e5);
    assert_eq!(p.ei, Preset::Int2.params().ei);
}

#[test]
fn bad_files_name_the_problem() {
    let e = params_from_toml("k_w = 5e5\n", "f.toml").unwrap_err();
    assert!(matches!(&e, IoError::MissingKeys { missing, .. } if missing.contains("ei")));
    let e = params_from_toml("preset = \"table2\"\nk_q = 1\n", "f.toml").unwrap_err();
    assert!(
        matches!(&e, IoError::UnknownKey { key, .. } if key == "k_q"),
        "{e}"
    );
    let e = params_from_toml("preset = \"table2\"\nk_w = \"stiff\"\n", "f.toml").unwrap_err();
    assert!(
        matches!(&e, IoError::NotANumber { key, .. } if key == "k_w"),
        "{e}"
    );
    let e = params_from_toml("preset = \"table2\"\nk_w = -1.0\n", "f.toml").unwrap_err();
    assert!(e.to_string().contains("k_w"), "{e}");
    assert!(e.to_string().starts_with("f.toml"), "{e}");
    let e = params_from_toml("preset = \"table7\"\n", "f.toml").unwrap_err();
    assert!(e.to_string().contains("table7"), "{e}");
    let e = params_from_toml("k_w = = 1", "f.toml").unwrap_err();
    assert!(matches!(e, IoError::Toml { .. }), "{e}");
}

#[test]
fn csv_has_the_documented_columns() {
    let c = Curves {
        phi: vec![0.0, 1.0],
        w: vec![1e-3, 2e-3],
        v: vec![0.0; 2],
        strain: vec![0.0; 2],
        x: vec![0.0; 2],
        z: vec![0.0; 2],
    };
    let text = curves_to_csv(&c);
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("phi_rad,w_m,v_m,strain,x_m,z_m"));
    assert_eq!(lines.next(), Some("0.0,0.001,0.0,0.0,0.0,0.0"));
    assert_eq!(lines.count(), 1);
}

#[test]
fn a_file_without_the_tread_keys_takes_their_defaults_and_says_so() {
    // The 13 keys of the paper (a file from before the tread existed).
    let p = Preset::Int1.params();
    let text: String = p
        .values()
        .iter()
        .take(13)
        .map(|(k, v)| format!("{k} = {v:?}\n"))
        .collect();
    let file = tire_from_toml(&text, "old.toml").unwrap();
    assert_eq!(file.params, p, "the presets' tread");
    assert_eq!(
        file.defaulted,
        [
            "k_t",
            "e_t",
            "nu_t",
            "t_t",
            "ei_lat",
            "gj",
            "k_y",
            "k_theta",
            "k_y_tread"
        ]
    );
    let note = file.note("old.toml").unwrap();
    assert!(
        note.contains("old.toml gives no k_t, e_t, nu_t, t_t, ei_lat"),
        "{note}"
    );
    // A file with its k_t keeps its meaning: a Winkler tread of that stiffness.
    let file = tire_from_toml(&format!("{text}k_t = 7e7\n"), "winkler.toml").unwrap();
    assert_eq!(file.params.tread(), flexring::Tread::Winkler(7e7));
    // (its layer keys unused, so not said; the out-of-plane keys are derived)
    assert_eq!(
        file.defaulted,
        ["ei_lat", "gj", "k_y", "k_theta", "k_y_tread"]
    );
    // A key that has no default is still required.
    let short: String = text.lines().skip(1).map(|l| format!("{l}\n")).collect();
    let err = tire_from_toml(&short, "short.toml")
        .unwrap_err()
        .to_string();
    assert!(err.contains("missing keys b"), "{err}");
}

#[test]
fn a_tire_source_names_a_preset_or_a_file_then_overrides() {
    let p = params_from_source("int1 p0=200000 k_t=inf", None)
        .unwrap()
        .params;
    let mut want = Preset::Int1.params();
    want.p0 = 200000.0;
    want.k_t = f64::INFINITY;
    assert_eq!(p, want);
    // A relative file is found beside the record.
    let dir = std::env::temp_dir().join(format!("flexring-io-src-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("mine.toml"), "preset = \"int2\"\nk_w = 5e5\n").unwrap();
    let q = params_from_source("mine.toml ei=0.05", Some(&dir))
        .unwrap()
        .params;
    assert_eq!((q.k_w, q.ei), (5e5, 0.05));
    assert!(params_from_source("", None).is_err());
    assert!(params_from_source("int1 k_w", None).is_err());
    assert!(params_from_source("int1 k_w=soft", None).is_err());
    assert!(params_from_source("int1 nope=1", None).is_err());
    assert!(params_from_source("no-such-file.toml", Some(&dir)).is_err());
}

#[test]
fn a_record_names_at_most_one_tire() {
    let one = "# fz_n=1\n# params=int1 p0=2e5\nt_s,strain\n0,0\n";
    assert_eq!(
        record_tire(one, "r").unwrap(),
        Some(("int1 p0=2e5".to_string(), 2))
    );
    assert_eq!(
        record_tire("# preset = int2\nt_s,strain\n", "r")
            .unwrap()
            .unwrap()
            .0,
        "int2"
    );
    assert_eq!(record_tire("# fz_n=1\nt_s,strain\n", "r").unwrap(), None);
    let e = record_tire("# params=int1\n# preset=int2\n", "r").unwrap_err();
    assert!(e.to_string().contains("r:2"), "{e}");
}

/// A record's pressure is the condition `p0_pa`; `# p0=`, its old name, still reads, and
/// both at once are the same condition given twice.
#[test]
fn a_records_pressure_is_p0_pa_and_its_old_name_still_reads() {
    let rows: String = (0..20)
        .map(|i| format!("{},{}\n", -1.0 + 0.1 * i as f64, 1e-3 * (i % 3) as f64))
        .collect();
    let body = format!("# fz_n=1500\nphi_rad,strain\n{rows}");
    let body = body.as_str();
    for line in ["# p0_pa=130000\n", "# p0=130000\n"] {
        let r = crate::parse_record(&format!("{line}{body}"), "r", &[]).unwrap();
        assert_eq!(r.p0_pa, Some(130000.0), "{line}");
    }
    let both = format!("# p0=1e5\n# p0_pa=1.3e5\n{body}");
    let e = crate::parse_record(&both, "r", &[])
        .unwrap_err()
        .to_string();
    assert!(e.contains("r:2") && e.contains("twice"), "{e}");
    let over = [("p0".to_string(), "2e5".to_string())];
    let r = crate::parse_record(body, "r", &over).unwrap();
    assert_eq!(r.p0_pa, Some(2e5));
}

/// Case tables are bounded and say where they are wrong (#24, items 5 and 21): a file
/// without line ends (`/dev/zero`) is one over-long line, refused at once; a 5 MB header cell
/// is quoted to 80 characters; `;` and tabs separate cells as in records; errors name the
/// file line.
#[test]
fn case_tables_are_bounded_and_name_their_lines() {
    use crate::cases_from_csv;
    let zeros = std::io::Read::take(std::io::repeat(0), 50 << 20);
    let e = cases_from_csv(zeros, "z.csv").unwrap_err().to_string();
    assert!(e.contains("z.csv:1") && e.contains("longer than"), "{e}");
    let big = format!("{}\n1\n", "k".repeat(5 << 20));
    let e = cases_from_csv(big.as_bytes(), "b.csv")
        .unwrap_err()
        .to_string();
    assert!(e.len() < 400, "{} bytes: {}", e.len(), &e[..200]);
    let wide = format!("{},fz_n\n1,2\n", "x".repeat(200_000));
    let e = cases_from_csv(wide.as_bytes(), "w.csv")
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("w.csv:1") && e.contains("not a sweep key") && e.len() < 400,
        "{e}"
    );
    for sep in [";", "\t", ","] {
        let text = format!("# a comment\nfz_n{sep}slip\n1000{sep}0.1\n2000{sep}-0.1\n");
        let cases = cases_from_csv(text.as_bytes(), "s.csv").unwrap();
        assert_eq!(cases.len(), 2, "{sep:?}");
    }
    let e = cases_from_csv("# c\nfz_n,slip\n1000,0.1\n2000,x\n".as_bytes(), "l.csv")
        .unwrap_err()
        .to_string();
    assert!(e.contains("l.csv:4"), "{e}");
    let e = cases_from_csv("fz_n,slip\n1000,0.1,3\n".as_bytes(), "c.csv")
        .unwrap_err()
        .to_string();
    assert!(e.contains("c.csv:2") && e.contains("3 cells"), "{e}");
}

/// The lines before a header are bounded (#24, item 6): 3 M condition lines took 357 MB.
#[test]
fn the_preamble_is_bounded() {
    let mut text = String::new();
    while text.len() <= crate::MAX_PREAMBLE_BYTES {
        text.push_str("# fz_n=1500\n");
    }
    text.push_str("phi_rad,strain\n0,0\n");
    let e = crate::parse_record(&text, "p.csv", &[])
        .unwrap_err()
        .to_string();
    assert!(e.contains("bytes before the header"), "{e}");
    let e = crate::cases_from_csv(text.as_bytes(), "p.csv")
        .unwrap_err()
        .to_string();
    assert!(e.contains("bytes before the header"), "{e}");
}

/// Lines end in LF, CR LF or a lone CR (#24, item 21: a CR-only file read as "0 samples"),
/// and line numbers are the file's whichever it is.
#[test]
fn records_with_any_line_end_read_alike() {
    let mut lf = String::from("# fz_n=1500\nphi_rad,strain\n");
    for i in 0..20 {
        lf.push_str(&format!(
            "{},{}\n",
            -1.0 + 0.1 * i as f64,
            1e-3 * (i % 3) as f64
        ));
    }
    let want = crate::parse_record(&lf, "r", &[]).unwrap();
    for end in ["\r\n", "\r"] {
        let text = lf.replace('\n', end);
        let r = crate::parse_record(&text, "r", &[]).unwrap();
        assert_eq!(
            (r.x.clone(), r.y.clone()),
            (want.x.clone(), want.y.clone()),
            "{end:?}"
        );
        // A bad cell on file line 8 is reported there.
        let bad = text.replacen("-0.5,", "-0.5x,", 1);
        let e = crate::parse_record(&bad, "r", &[]).unwrap_err().to_string();
        assert!(e.contains("r:8"), "{end:?}: {e}");
    }
}
