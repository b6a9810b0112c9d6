//! Writing files without losing what was there.
//!
//! Every file flexring writes goes through [`replace_file`] (or its helpers), with one rule
//! set:
//! - **A regular file, or a new path**, is written atomically: a temporary file in the same
//!   folder is filled, synced, given the old file's permissions and renamed over the path. On
//!   any failure, or an interruption ([`remove_temporaries`], called by the signal handlers),
//!   the temporary file is removed and the path keeps its old content (or stays absent).
//! - **A symbolic link** is followed: its target is replaced, not the link.
//! - **Anything else that is not a folder** (a FIFO, a character device such as `/dev/null`,
//!   a socket) is written in place: it is opened for writing, never renamed over.
//! - **A folder** is refused.
//!
//! Folders are made with [`create_folder`], which refuses to turn an existing file into one,
//! and nothing here ever deletes what the command did not write.

use crate::{IoError, Result};
use std::path::{Path, PathBuf};
use std::sync::Mutex;

/// The temporary files being written now, for [`remove_temporaries`].
static TEMPORARIES: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

fn file_error(path: &Path, action: &'static str, source: std::io::Error) -> IoError {
    IoError::File {
        path: path.display().to_string(),
        action,
        source,
    }
}

/// Removes every temporary file of a write still under way (for a signal handler that is
/// about to end the process: the destinations keep their old content). Returns how many
/// were removed.
pub fn remove_temporaries() -> usize {
    // A handler may interrupt a thread that holds the lock: never wait for it.
    let Ok(mut list) = TEMPORARIES.try_lock() else {
        return 0;
    };
    let mut n = 0;
    for p in list.drain(..) {
        if std::fs::remove_file(&p).is_ok() {
            n += 1;
        }
    }
    n
}

/// A temporary file's path, registered for [`remove_temporaries`] until dropped.
struct Temporary(PathBuf);

impl Temporary {
    fn new(path: PathBuf) -> Temporary {
        if let Ok(mut list) = TEMPORARIES.lock() {
            list.push(path.clone());
        }
        Temporary(path)
    }
}

impl Drop for Temporary {
    fn drop(&mut self) {
        // Removes the file if it is still there (not renamed into place).
        let _ = std::fs::remove_file(&self.0);
        if let Ok(mut list) = TEMPORARIES.lock() {
            list.retain(|p| p != &self.0);
        }
    }
}

/// What a destination path is, once its symbolic links are followed.
enum Destination {
    /// A regular file or a new path: replaced atomically.
    Replace(PathBuf),
    /// A FIFO, device or socket: written in place.
    InPlace(PathBuf),
}

/// Follows `path`'s symbolic links (at most 40) to what they name and says how it is written.
fn destination(path: &Path) -> Result<Destination> {
    let mut p = path.to_path_buf();
    for _ in 0..40 {
        let meta = match std::fs::symlink_metadata(&p) {
            Ok(m) => m,
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
                return Ok(Destination::Replace(p));
            }
            Err(e) => return Err(file_error(path, "write", e)),
        };
        let kind = meta.file_type();
        if kind.is_symlink() {
            let target = std::fs::read_link(&p).map_err(|e| file_error(path, "write", e))?;
            p = match p.parent() {
                Some(dir) if target.is_relative() => dir.join(target),
                _ => target,
            };
        } else if kind.is_file() {
            return Ok(Destination::Replace(p));
        } else if kind.is_dir() {
            return Err(file_error(
                path,
                "write",
                std::io::Error::other("it is a folder"),
            ));
        } else {
            return Ok(Destination::InPlace(p));
        }
    }
    Err(file_error(
        path,
        "write",
        std::io::Error::other("too many levels of symbolic links"),
    ))
}

/// The temporary path beside `target`: `.NAME.PID.N.tmp[.EXT]` in the same folder (so the
/// rename stays on one file system), keeping the extension for writers that go by it.
fn temporary_beside(target: &Path) -> PathBuf {
    use std::sync::atomic::{AtomicUsize, Ordering};
    static COUNT: AtomicUsize = AtomicUsize::new(0);
    let dir = match target.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let base = target
        .file_name()
        .map_or("out".into(), |n| n.to_string_lossy().into_owned());
    let ext = target
        .extension()
        .map_or(String::new(), |e| format!(".{}", e.to_string_lossy()));
    let n = COUNT.fetch_add(1, Ordering::Relaxed);
    dir.join(format!(".{base}.{}.{n}.tmp{ext}", std::process::id()))
}

/// Writes `path` by `produce`, which makes the whole content in the file at the path it is
/// given (for writers that want a path, such as plot back-ends), under the rules of this
/// module's docs.
pub fn replace_file(path: &Path, produce: impl FnOnce(&Path) -> std::io::Result<()>) -> Result<()> {
    match destination(path)? {
        Destination::Replace(target) => {
            let tmp = Temporary::new(temporary_beside(&target));
            produce(&tmp.0)
                .and_then(|()| std::fs::File::open(&tmp.0)?.sync_all())
                .and_then(|()| {
                    // Keep the permissions of the file being replaced.
                    if let Ok(meta) = std::fs::metadata(&target) {
                        std::fs::set_permissions(&tmp.0, meta.permissions())?;
                    }
                    std::fs::rename(&tmp.0, &target)
                })
                .map_err(|e| file_error(path, "write", e))
        }
        Destination::InPlace(target) => {
            // Made in the system's temporary folder, then copied in.
            let tmp = Temporary::new(
                std::env::temp_dir().join(
                    temporary_beside(&target)
                        .file_name()
                        .map_or_else(|| "flexring.tmp".into(), |n| n.to_os_string()),
                ),
            );
            produce(&tmp.0)
                .and_then(|()| {
                    let mut from = std::fs::File::open(&tmp.0)?;
                    let mut to = std::fs::OpenOptions::new().write(true).open(&target)?;
                    std::io::copy(&mut from, &mut to).map(|_| ())
                })
                .map_err(|e| file_error(path, "write", e))
        }
    }
}

/// Writes `path` by `write`, which fills the file it is given, under the rules of this
/// module's docs (atomically for a regular file or a new path).
pub fn write_atomically(
    path: &Path,
    write: impl FnOnce(std::fs::File) -> std::io::Result<()>,
) -> Result<()> {
    match destination(path)? {
        Destination::Replace(_) => replace_file(path, |tmp| write(std::fs::File::create(tmp)?)),
        Destination::InPlace(target) => std::fs::OpenOptions::new()
            .write(true)
            .open(&target)
            .and_then(write)
            .map_err(|e| file_error(path, "write", e)),
    }
}

/// Writes `bytes` to `path` ([`write_atomically`]).
pub fn write_bytes(path: &Path, bytes: &[u8]) -> Result<()> {
    write_atomically(path, |mut f| {
        use std::io::Write;
        f.write_all(bytes)
    })
}

/// Writes `text` to `path`, or to standard output when `path` is `None`.
pub fn write_output(path: Option<&Path>, text: &str) -> Result<()> {
    match path {
        Some(p) => write_bytes(p, text.as_bytes()),
        None => {
            use std::io::Write;
            check_stdout()?;
            let mut out = std::io::stdout().lock();
            match out.write_all(text.as_bytes()).and_then(|_| out.flush()) {
                // A reader that stops early (`| head`) is not an error of ours.
                Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => Ok(()),
                r => r.map_err(|source| file_error(Path::new("<stdout>"), "write", source)),
            }
        }
    }
}

/// Makes the folder `path` (and its parents) if it is missing. An existing folder, or a
/// symbolic link to one, is used as it is, with its content; anything else at that path is
/// refused: a file is never turned into a folder.
pub fn create_folder(path: &Path) -> Result<()> {
    match std::fs::metadata(path) {
        Ok(m) if m.is_dir() => Ok(()),
        Ok(_) => Err(file_error(
            path,
            "create the output folder",
            std::io::Error::other("a file that is not a folder is in the way"),
        )),
        Err(_) => std::fs::create_dir_all(path)
            .map_err(|e| file_error(path, "create the output folder", e)),
    }
}

/// Fails when standard output was closed (`>&-`). Rust's runtime then opens `/dev/null` in
/// its place, read-write, so every write would succeed and a run report success with
/// nothing written; a shell's `> /dev/null` opens it write-only, and stays allowed.
pub fn check_stdout() -> Result<()> {
    #[cfg(unix)]
    {
        // SAFETY: fcntl and fstat on descriptor 1 only read its state.
        let closed = unsafe {
            let flags = libc::fcntl(1, libc::F_GETFL);
            let mut st: libc::stat = std::mem::zeroed();
            let mut null: libc::stat = std::mem::zeroed();
            flags >= 0
                && flags & libc::O_ACCMODE == libc::O_RDWR
                && libc::fstat(1, &mut st) == 0
                && libc::stat(c"/dev/null".as_ptr(), &mut null) == 0
                && st.st_rdev == null.st_rdev
                && (st.st_mode & libc::S_IFMT) == libc::S_IFCHR
        };
        if closed {
            return Err(IoError::File {
                path: "<stdout>".into(),
                action: "write",
                source: std::io::Error::other("standard output is closed"),
            });
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scratch(name: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("flexring-files-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        d
    }

    #[test]
    fn a_regular_file_is_replaced_and_keeps_its_permissions() {
        let d = scratch("regular");
        let p = d.join("a.csv");
        std::fs::write(&p, "old").unwrap();
        #[cfg(unix)]
        {
            use std::os::unix::fs::PermissionsExt;
            std::fs::set_permissions(&p, std::fs::Permissions::from_mode(0o600)).unwrap();
        }
        write_bytes(&p, b"new").unwrap();
        assert_eq!(std::fs::read_to_string(&p).unwrap(), "new");
        #[cfg(unix)]
        {
            use std::os::unix::fs::PermissionsExt;
            let mode = std::fs::metadata(&p).unwrap().permissions().mode() & 0o777;
            assert_eq!(mode, 0o600);
        }
        // Nothing else is left in the folder.
        assert_eq!(std::fs::read_dir(&d).unwrap().count(), 1);
        std::fs::remove_dir_all(&d).ok();
    }

    #[test]
    fn a_failed_write_leaves_the_old_content_and_no_temporary() {
        let d = scratch("failed");
        let p = d.join("a.csv");
        std::fs::write(&p, "old").unwrap();
        let r = write_atomically(&p, |_| Err(std::io::Error::other("disk full")));
        assert!(r.is_err());
        assert_eq!(std::fs::read_to_string(&p).unwrap(), "old");
        assert_eq!(std::fs::read_dir(&d).unwrap().count(), 1);
        std::fs::remove_dir_all(&d).ok();
    }

    #[cfg(unix)]
    #[test]
    fn a_symlink_is_followed_and_stays_a_link() {
        let d = scratch("symlink");
        let target = d.join("target.csv");
        std::fs::write(&target, "old").unwrap();
        let link = d.join("link.csv");
        std::os::unix::fs::symlink("target.csv", &link).unwrap();
        write_bytes(&link, b"new").unwrap();
        assert!(
            std::fs::symlink_metadata(&link)
                .unwrap()
                .file_type()
                .is_symlink()
        );
        assert_eq!(std::fs::read_to_string(&target).unwrap(), "new");
        std::fs::remove_dir_all(&d).ok();
    }

    #[cfg(unix)]
    #[test]
    fn a_character_device_is_written_in_place() {
        let before = std::fs::symlink_metadata("/dev/null").unwrap();
        write_bytes(Path::new("/dev/null"), b"into the void").unwrap();
        replace_file(Path::new("/dev/null"), |tmp| std::fs::write(tmp, "x")).unwrap();
        let after = std::fs::symlink_metadata("/dev/null").unwrap();
        use std::os::unix::fs::{FileTypeExt, MetadataExt};
        assert!(after.file_type().is_char_device());
        assert_eq!(before.ino(), after.ino());
    }

    #[test]
    fn a_folder_is_refused_and_a_file_is_never_made_a_folder() {
        let d = scratch("folder");
        assert!(write_bytes(&d, b"x").is_err());
        let f = d.join("thesis.txt");
        std::fs::write(&f, "x").unwrap();
        assert!(create_folder(&f).is_err());
        assert_eq!(std::fs::read_to_string(&f).unwrap(), "x");
        create_folder(&d).unwrap();
        create_folder(&d.join("a/b")).unwrap();
        assert!(d.join("a/b").is_dir());
        std::fs::remove_dir_all(&d).ok();
    }
}
