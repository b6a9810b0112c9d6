//! Opening a record file: CSV or Parquet by its first bytes. Above both readers
//! ([`crate::reader`] and the Parquet one), so neither needs the other.

use crate::reader::{ColumnOptions, FileReader, LineEnds, RecordReader};
#[cfg(not(feature = "parquet"))]
use crate::record_error;
use crate::{IoError, Result};
use std::io::Read;

/// Opens a record: Parquet when the file starts with `PAR1` (with the `parquet` feature),
/// else CSV; `-` is standard input (CSV).
pub fn open_record(path: &str, opts: &ColumnOptions) -> Result<FileReader> {
    let file_error = |source| IoError::File {
        path: path.to_string(),
        action: "read",
        source,
    };
    if path == "-" {
        let r: Box<dyn Read> = Box::new(LineEnds::new(std::io::stdin()));
        return RecordReader::csv(std::io::BufReader::new(r), "<stdin>", opts);
    }
    let mut f = std::fs::File::open(path).map_err(file_error)?;
    let mut magic = [0u8; 4];
    let n = f.read(&mut magic).map_err(file_error)?;
    let head = std::io::Cursor::new(magic[..n].to_vec());
    if &magic[..n] == b"PAR1" {
        #[cfg(feature = "parquet")]
        return crate::parquet_io::read(path, opts);
        #[cfg(not(feature = "parquet"))]
        return Err(record_error(
            path,
            0,
            "a Parquet file: this build of flexring was made without the `parquet` feature".into(),
        ));
    }
    let r: Box<dyn Read> = Box::new(LineEnds::new(head.chain(f)));
    RecordReader::csv(std::io::BufReader::new(r), path, opts)
}

#[cfg(all(test, feature = "parquet"))]
mod tests {
    use super::*;
    use crate::write_parquet;

    #[test]
    fn a_parquet_copy_reads_as_the_csv() {
        let dir = std::env::temp_dir().join(format!("flexring-pq-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let p = dir.join("r.parquet");
        let t: Vec<f64> = (0..20).map(|j| j as f64 * 1e-4).collect();
        let y: Vec<f64> = (0..20).map(|j| 1e-4 * j as f64).collect();
        write_parquet(
            &p,
            &[("fz_n".into(), "1500".into())],
            &[("t_s", &t), ("strain", &y)],
        )
        .unwrap();
        let mut r = open_record(p.to_str().unwrap(), &ColumnOptions::default()).unwrap();
        assert_eq!(r.condition("fz_n").map(|c| c.0), Some("1500"));
        let mut n = 0;
        while let Some(row) = r.next_row().unwrap() {
            assert_eq!(row.t_s, Some(t[n]));
            assert_eq!(row.y, y[n]);
            n += 1;
        }
        assert_eq!(n, 20);
        std::fs::remove_dir_all(&dir).ok();
    }

    /// The wheel's angle and speed and the lateral channel are read from Parquet as from CSV
    /// (the angle and speed columns once indexed past the columns read: a panic).
    #[test]
    fn a_parquet_record_gives_its_wheel_angle_speed_and_lateral_channel() {
        let dir = std::env::temp_dir().join(format!("flexring-pq-wheel-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let p = dir.join("r.parquet");
        let col = |k: f64| -> Vec<f64> { (0..20).map(|j| k * j as f64).collect() };
        let (t, y, a, v, d) = (col(1e-4), col(1e-5), col(0.01), col(2.0), col(3e-6));
        write_parquet(
            &p,
            &[],
            &[
                ("t_s", &t),
                ("strain", &y),
                ("wheel_angle_rad", &a),
                ("speed_kmh", &v),
                ("strain_diff", &d),
            ],
        )
        .unwrap();
        let mut r = open_record(p.to_str().unwrap(), &ColumnOptions::default()).unwrap();
        assert!(r.header.ignored.is_empty(), "{:?}", r.header.ignored);
        let mut n = 0;
        while let Some(row) = r.next_row().unwrap() {
            assert_eq!(row.wheel_angle_rad, Some(a[n]));
            assert_eq!(row.speed_kmh, Some(v[n]));
            assert_eq!(row.lateral, Some(d[n]));
            n += 1;
        }
        assert_eq!(n, 20);
        std::fs::remove_dir_all(&dir).ok();
    }
}
