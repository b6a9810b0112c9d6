//! Nothing lost: what `--out` and the output folders do to what is already there (issue #24,
//! items 1-2), and `flexring fmu`.

mod common;
use common::{flexring, stderr_of_failure, stdout_of, temp_dir};

#[test]
fn figures_refuse_to_turn_a_file_into_a_folder() {
    let dir = temp_dir("figures-file");
    let file = dir.join("figures");
    std::fs::write(&file, "my thesis").unwrap();
    let err = stderr_of_failure(&flexring(&["figures", "--out", file.to_str().unwrap()]));
    assert!(err.contains("not a folder"), "{err}");
    assert_eq!(std::fs::read_to_string(&file).unwrap(), "my thesis");
    // Nothing else appeared beside it (no hidden copy of the old content).
    assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 1);
    std::fs::remove_dir_all(&dir).ok();
}

#[cfg(unix)]
#[test]
fn out_through_a_symlink_replaces_its_target_and_keeps_the_link() {
    let dir = temp_dir("out-symlink");
    let target = dir.join("real.csv");
    std::fs::write(&target, "old").unwrap();
    let link = dir.join("link.csv");
    std::os::unix::fs::symlink("real.csv", &link).unwrap();
    stdout_of(&flexring(&["simulate", "--out", link.to_str().unwrap()]));
    let meta = std::fs::symlink_metadata(&link).unwrap();
    assert!(meta.file_type().is_symlink(), "the link was replaced");
    let text = std::fs::read_to_string(&target).unwrap();
    assert!(text.starts_with("phi_rad,"), "{text:.40}");
    std::fs::remove_dir_all(&dir).ok();
}

#[cfg(unix)]
#[test]
fn out_to_a_device_writes_in_place() {
    use std::os::unix::fs::{FileTypeExt, MetadataExt};
    let before = std::fs::metadata("/dev/null").unwrap();
    stdout_of(&flexring(&["simulate", "--out", "/dev/null"]));
    let after = std::fs::symlink_metadata("/dev/null").unwrap();
    assert!(after.file_type().is_char_device());
    assert_eq!(before.ino(), after.ino());
}

#[cfg(unix)]
#[test]
fn out_to_a_fifo_feeds_its_reader_and_stays_a_fifo() {
    use std::io::Read;
    use std::os::unix::fs::FileTypeExt;
    let dir = temp_dir("out-fifo");
    let fifo = dir.join("pipe");
    let status = std::process::Command::new("mkfifo")
        .arg(&fifo)
        .status()
        .unwrap();
    assert!(status.success());
    let reader = {
        let fifo = fifo.clone();
        std::thread::spawn(move || {
            let mut text = String::new();
            std::fs::File::open(&fifo)
                .unwrap()
                .read_to_string(&mut text)
                .unwrap();
            text
        })
    };
    stdout_of(&flexring(&["simulate", "--out", fifo.to_str().unwrap()]));
    let text = reader.join().unwrap();
    assert!(text.starts_with("phi_rad,"), "{text:.40}");
    assert_eq!(text.lines().count(), 361);
    let meta = std::fs::symlink_metadata(&fifo).unwrap();
    assert!(meta.file_type().is_fifo());
    assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 1);
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn out_refuses_a_folder() {
    let dir = temp_dir("out-folder");
    std::fs::write(dir.join("keep.txt"), "x").unwrap();
    let err = stderr_of_failure(&flexring(&["simulate", "--out", dir.to_str().unwrap()]));
    assert!(err.contains("folder"), "{err}");
    assert_eq!(std::fs::read_to_string(dir.join("keep.txt")).unwrap(), "x");
    std::fs::remove_dir_all(&dir).ok();
}

/// Reads the names of a stored zip's entries from its central directory.
fn zip_entries(bytes: &[u8]) -> Vec<String> {
    let end = bytes.len() - 22;
    assert_eq!(&bytes[end..end + 4], &[0x50, 0x4b, 0x05, 0x06]);
    let count = u16::from_le_bytes([bytes[end + 10], bytes[end + 11]]) as usize;
    let mut at = u32::from_le_bytes(bytes[end + 16..end + 20].try_into().unwrap()) as usize;
    let mut names = vec![];
    for _ in 0..count {
        assert_eq!(&bytes[at..at + 4], &[0x50, 0x4b, 0x01, 0x02]);
        let n = u16::from_le_bytes([bytes[at + 28], bytes[at + 29]]) as usize;
        let extra = u16::from_le_bytes([bytes[at + 30], bytes[at + 31]]) as usize;
        let comment = u16::from_le_bytes([bytes[at + 32], bytes[at + 33]]) as usize;
        names.push(String::from_utf8(bytes[at + 46..at + 46 + n].to_vec()).unwrap());
        at += 46 + n + extra + comment;
    }
    names
}

#[cfg(all(target_os = "linux", target_arch = "x86_64"))]
#[test]
fn fmu_packs_both_models_for_both_versions_and_touches_nothing_else() {
    let dir = temp_dir("fmu");
    std::fs::write(dir.join("notes.txt"), "x").unwrap();
    let out = stdout_of(&flexring(&["fmu", "--out", dir.to_str().unwrap()]));
    assert_eq!(out.lines().count(), 4, "{out}");
    for (path, folder) in [
        ("flexring_sensor.fmu", "linux64"),
        ("flexring_estimator.fmu", "linux64"),
        ("fmi3/flexring_sensor.fmu", "x86_64-linux"),
        ("fmi3/flexring_estimator.fmu", "x86_64-linux"),
    ] {
        let bytes = std::fs::read(dir.join(path)).unwrap();
        let id = path.trim_start_matches("fmi3/").trim_end_matches(".fmu");
        assert_eq!(
            zip_entries(&bytes),
            [
                "modelDescription.xml".to_string(),
                format!("binaries/{folder}/{id}.so")
            ]
        );
        // The library is a shared object (ELF).
        let at = bytes
            .windows(4)
            .position(|w| w == b"\x7fELF")
            .expect("the library is in the zip");
        assert!(at > 0);
    }
    assert_eq!(std::fs::read_to_string(dir.join("notes.txt")).unwrap(), "x");
    // A file in the way of the folder is refused, and kept.
    let file = dir.join("file");
    std::fs::write(&file, "y").unwrap();
    let err = stderr_of_failure(&flexring(&["fmu", "--out", file.to_str().unwrap()]));
    assert!(err.contains("not a folder"), "{err}");
    assert_eq!(std::fs::read_to_string(&file).unwrap(), "y");
    // Another platform needs its own library.
    let err = stderr_of_failure(&flexring(&[
        "fmu",
        "--platform",
        "win64",
        "--out",
        dir.to_str().unwrap(),
    ]));
    assert!(err.contains("--lib"), "{err}");
    std::fs::remove_dir_all(&dir).ok();
}
