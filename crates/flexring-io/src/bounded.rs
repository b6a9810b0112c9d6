//! Bounded reads: no file is read past its limit.

use crate::error::{IoError, Result, record_error};
use std::path::Path;

/// Reads a whole file of at most `max` bytes; a larger one is an error (reads are bounded).
pub fn read_bytes_at_most(path: &Path, max: u64) -> Result<Vec<u8>> {
    use std::io::Read as _;
    let file_error = |source| IoError::File {
        path: path.display().to_string(),
        action: "read",
        source,
    };
    let mut bytes = vec![];
    std::fs::File::open(path)
        .map_err(file_error)?
        .take(max + 1)
        .read_to_end(&mut bytes)
        .map_err(file_error)?;
    if bytes.len() as u64 > max {
        return Err(record_error(
            &path.display().to_string(),
            0,
            format!("larger than the {max} bytes read"),
        ));
    }
    Ok(bytes)
}

/// The largest text file flexring reads whole \[bytes\] (1 GiB): a record at 10 kHz is some
/// 300 kB per second, so this is about an hour; longer ones go through `estimate`'s stream.
pub const MAX_TEXT_BYTES: u64 = 1 << 30;

/// A text file's contents, at most [`MAX_TEXT_BYTES`]; the error names the file.
pub fn read_text(path: &Path) -> Result<String> {
    read_text_at_most(path, MAX_TEXT_BYTES)
}

/// The largest parameter file read \[bytes\] (1 MB; a parameter file is some 500 bytes).
pub const MAX_PARAMS_BYTES: u64 = 1 << 20;

/// A text file's contents, at most `max` bytes (a larger file is an error, read no
/// further); the error names the file.
pub fn read_text_at_most(path: &Path, max: u64) -> Result<String> {
    let bytes = read_bytes_at_most(path, max)?;
    String::from_utf8(bytes).map_err(|e| {
        record_error(
            &path.display().to_string(),
            0,
            format!("not UTF-8 text (byte {})", e.utf8_error().valid_up_to()),
        )
    })
}

/// The most bytes a file may hold before its header (a record's `# key=value` lines, a case
/// table's comments): 1 MiB, some ten thousand condition lines. Beyond it the file is
/// refused, rather than read into memory line by line.
pub const MAX_PREAMBLE_BYTES: usize = 1 << 20;
