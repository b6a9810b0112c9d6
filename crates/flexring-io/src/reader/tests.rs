//! The reader's tests: odd files read as the plain one, bad headers and rows name their line,
//! and the rig files of #25.

use super::*;

fn read(text: &str, opts: &ColumnOptions) -> Result<(Header, Vec<Row>)> {
    let mut r = RecordReader::csv(text.as_bytes(), "t.csv", opts)?;
    let mut rows = vec![];
    while let Some(row) = r.next_row()? {
        rows.push(row);
    }
    Ok((r.header, rows))
}

#[test]
fn a_semicolon_file_with_a_bom_crlf_units_and_quotes_reads_as_the_plain_one() {
    let plain = "# fz_n=1500\nt_s,strain\n0.000,1.5e-4\n0.001,2.5e-4\n";
    let odd = "\u{feff}# fz_n=1500\r\n\"Time [ms]\";\"Strain [ue]\"\r\n0;150\r\n1;250\r\n";
    let (h1, a) = read(plain, &ColumnOptions::default()).unwrap();
    let (h2, b) = read(odd, &ColumnOptions::default()).unwrap();
    assert_eq!(h1.kind, h2.kind);
    assert_eq!(a.len(), b.len());
    for (x, y) in a.iter().zip(&b) {
        assert!((x.t_s.unwrap() - y.t_s.unwrap()).abs() < 1e-15);
        assert!((x.y - y.y).abs() < 1e-15, "{x:?} {y:?}");
    }
    // Tabs, a decimal comma, named columns and units given.
    let tabs = "zeit\tdehnung\tother\n0,000\t150\t1\n0,001\t250\t2\n";
    let opts = ColumnOptions {
        time_column: Some("zeit".into()),
        signal_column: Some("dehnung".into()),
        time_unit: Some("s".into()),
        signal_unit: Some("ue".into()),
        sensor: Some(SensorKind::Strain),
    };
    let (h3, c) = read(tabs, &opts).unwrap();
    assert_eq!(h3.ignored, vec!["other".to_string()]);
    for (x, y) in a.iter().zip(&c) {
        assert!((x.t_s.unwrap() - y.t_s.unwrap()).abs() < 1e-15);
        assert!((x.y - y.y).abs() < 1e-15);
    }
}

#[test]
fn bad_headers_and_rows_are_errors_that_name_the_line() {
    let o = ColumnOptions::default();
    for (text, needle) in [
        ("t_s,strain,strain\n0,1,1\n", "appears twice"),
        ("t_s,strain,dz_m\n0,1,1\n", "two signal columns"),
        ("t_s,temperature\n0,1\n", "no signal column"),
        ("x,strain\n0,1\n", "no time column"),
        ("Time [h],strain\n0,1\n", "time unit `h`"),
        ("t_s,Strain [kg]\n0,1\n", "signal unit `kg`"),
    ] {
        let e = read(text, &o).unwrap_err().to_string();
        assert!(e.contains("t.csv:1") && e.contains(needle), "{text:?}: {e}");
    }
    let e = read("t_s,strain\n0,1\n0.1,x\n", &o)
        .unwrap_err()
        .to_string();
    assert!(e.contains("t.csv:3") && e.contains("`x`"), "{e}");
    let e = read("# a=1\n\nt_s,strain\n0,1\n0.1\n", &o)
        .unwrap_err()
        .to_string();
    assert!(e.contains("t.csv:5") && e.contains("1 fields"), "{e}");
    let e = read(
        "t_s,sig\n0,1\n",
        &ColumnOptions {
            signal_column: Some("sig".into()),
            ..o.clone()
        },
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("give --sensor"), "{e}");
}

/// The rig files of #25, item 7: each reads as the plain `t_s,strain` file.
#[test]
fn rig_columns_read_as_the_plain_file() {
    let o = ColumnOptions::default();
    let (plain_h, plain) = read("t_s,strain\n0,0.0001\n0.001,0.0002\n", &o).unwrap();
    assert_eq!(plain_h.kind, SensorKind::Strain);
    let named = |c: &str| ColumnOptions {
        signal_column: Some(c.into()),
        ..ColumnOptions::default()
    };
    for (text, opts) in [
        // The unit tells the sensor.
        ("Time [s],DMS1 [µε]\n0,100\n0.001,200\n", o.clone()),
        ("Time [ms];DMS1 [µε]\n0;100\n1;200\n", o.clone()),
        // The column named without its unit.
        (
            "Time [s],DMS1 [µε],DMS2 [µε]\n0,100,7\n0.001,200,7\n",
            named("DMS1"),
        ),
        // Plain headers.
        ("Time,Strain\n0,0.0001\n0.001,0.0002\n", o.clone()),
        // The unit words.
        (
            "Time [s],Strain [microstrain]\n0,100\n0.001,200\n",
            o.clone(),
        ),
        ("Time [s],Strain [um/m]\n0,100\n0.001,200\n", o.clone()),
        (
            "Time [s],Strain [Microstrain]\n0,100\n0.001,200\n",
            o.clone(),
        ),
        // A units row, without flags, and not an unreadable line.
        ("Time,DMS1\ns,µε\n0,100\n0.001,200\n", o.clone()),
        ("Time;Strain\r\n[ms];[ue]\r\n0;100\r\n1;200\r\n", o.clone()),
        ("t_s,strain\ns,1\n0,0.0001\n0.001,0.0002\n", o.clone()),
    ] {
        let (h, rows) = read(text, &opts).unwrap_or_else(|e| panic!("{text:?}: {e}"));
        assert_eq!(h.kind, SensorKind::Strain, "{text:?}");
        assert_eq!(rows.len(), plain.len(), "{text:?}");
        for (a, b) in rows.iter().zip(&plain) {
            approx::assert_relative_eq!(a.y, b.y, max_relative = 1e-12);
            approx::assert_relative_eq!(a.t_s.unwrap(), b.t_s.unwrap(), max_relative = 1e-12);
        }
    }
    // The first data row is data, not units, when it has a number.
    let (_, rows) = read("Time,Strain\n0,x\n", &o)
        .map(|(h, r)| (h, r.len()))
        .map_or((plain_h.clone(), 99), |x| x);
    assert_eq!(rows, 99, "a row `0,x` is an unreadable row, not units");
}

/// A first data row of decimal commas is data, not a units row (it was dropped); a header
/// unit the units row contradicts is an error naming both.
#[test]
fn decimal_commas_are_data_and_contradicting_units_are_refused() {
    let o = ColumnOptions::default();
    let (_, rows) = read("Time [ms];DMS1 [µε]\n1,5;40,2\n1,7;41,3\n1,9;42,4\n", &o).unwrap();
    assert_eq!(rows.len(), 3);
    approx::assert_relative_eq!(rows[0].t_s.unwrap(), 1.5e-3, max_relative = 1e-12);
    approx::assert_relative_eq!(rows[0].y, 40.2e-6, max_relative = 1e-12);
    let (_, rows) = read("Time\tStrain\n0,5\t0,001\n0,6\t0,002\n", &o).unwrap();
    assert_eq!(rows.len(), 2);
    let e = read("Time [ms],DMS1 [µε]\ns,1\n0,1\n", &o)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("t.csv:2") && e.contains("`ms`") && e.contains("`s`"),
        "{e}"
    );
}

/// The units rigs write: `mε`, `ustrain`, `m/s²`; `--signal-unit ue` tells the sensor as a
/// bracketed unit does.
#[test]
fn rig_units_and_a_signal_unit_that_tells_the_sensor() {
    let o = ColumnOptions::default();
    let (h, rows) = read("t_s,DMS [mε]\n0,1.5\n0.001,2.5\n", &o).unwrap();
    assert_eq!(h.kind, SensorKind::Strain);
    approx::assert_relative_eq!(rows[0].y, 1.5e-3, max_relative = 1e-12);
    let (_, rows) = read("t_s,DMS [ustrain]\n0,150\n0.001,250\n", &o).unwrap();
    approx::assert_relative_eq!(rows[0].y, 150e-6, max_relative = 1e-12);
    let (h, rows) = read("t_s,Acc [m/s²]\n0,15\n0.001,25\n", &o).unwrap();
    assert_eq!(h.kind, SensorKind::Accelerometer);
    approx::assert_relative_eq!(rows[0].y, 15.0, max_relative = 1e-12);
    let o = ColumnOptions {
        signal_column: Some("dms".into()),
        signal_unit: Some("ue".into()),
        ..ColumnOptions::default()
    };
    let (h, rows) = read("t_s,dms\n0,150\n0.001,250\n", &o).unwrap();
    assert_eq!(h.kind, SensorKind::Strain);
    approx::assert_relative_eq!(rows[1].y, 250e-6, max_relative = 1e-12);
}

/// The lateral channel (#27): in its own bracketed unit, else in the signal's; read whatever
/// the header calls it (`strain_diff`, `strain_diff [ue]`); an empty or unreadable lateral
/// cell is a missing lateral sample (NaN), not a lost row.
#[test]
fn the_lateral_column_takes_the_signals_unit_and_a_bad_cell_costs_it_alone() {
    let o = ColumnOptions::default();
    let si = "t_s,strain,strain_diff\n0,1.5e-4,2e-5\n0.001,2.5e-4,-1e-5\n";
    let (h, a) = read(si, &o).unwrap();
    assert!(h.lateral.is_some() && h.ignored.is_empty());
    for text in [
        "t_s,Strain [ue],strain_diff\n0,150,20\n0.001,250,-10\n",
        "t_s,strain,strain_diff [ue]\n0,1.5e-4,20\n0.001,2.5e-4,-10\n",
        "t_s,Strain [ue],Strain_Diff [µε]\n0,150,20\n0.001,250,-10\n",
    ] {
        let (h, b) = read(text, &o).unwrap();
        assert!(h.lateral.is_some() && h.ignored.is_empty(), "{text}");
        for (x, y) in a.iter().zip(&b) {
            approx::assert_relative_eq!(x.y, y.y, max_relative = 1e-12);
            approx::assert_relative_eq!(
                x.lateral.unwrap(),
                y.lateral.unwrap(),
                max_relative = 1e-12
            );
        }
    }
    // --signal-unit for both.
    let o_ue = ColumnOptions {
        signal_unit: Some("ue".into()),
        ..ColumnOptions::default()
    };
    let (_, c) = read("t_s,strain,strain_diff\n0,150,20\n0.001,250,-10\n", &o_ue).unwrap();
    approx::assert_relative_eq!(c[0].lateral.unwrap(), 2e-5, max_relative = 1e-12);
    // A lateral unit of another sensor is refused by name.
    let e = read("t_s,strain,strain_diff [m/s2]\n0,1,2\n", &o).unwrap_err();
    assert!(e.to_string().contains("strain_diff"), "{e}");
    // Empty, NaN and garbage lateral cells: the row stands, its lateral sample missing.
    let (_, d) = read(
        "t_s,strain,strain_diff\n0,1.5e-4,\n0.001,2.5e-4,x\n0.002,3e-4,NaN\n0.003,3e-4,1e-6\n",
        &o,
    )
    .unwrap();
    assert_eq!(d.len(), 4);
    assert!(d[..3].iter().all(|r| r.lateral.unwrap().is_nan()));
    assert_eq!(d[3].lateral, Some(1e-6));
    assert_eq!(d[1].y, 2.5e-4);
}
