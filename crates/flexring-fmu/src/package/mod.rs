//! Packing the FMUs: the `.fmu` archives (zips) of both models, for FMI 2.0 and FMI 3.0,
//! around one built library. `flexring fmu --out DIR` writes them; this module only makes
//! their bytes, so that the caller decides how files are written.
//!
//! An FMU is a zip with `modelDescription.xml` (from the variable tables of
//! [`crate::variables`]) and the library under `binaries/<platform>/<model identifier>.<ext>`.
//! FMI 2.0 names the platform folder `linux64`, `win64` or `darwin64`; FMI 3.0 uses a
//! `<arch>-<os>` tuple (`x86_64-linux`, ...).

mod zip;

pub use zip::{crc32, stored};

use crate::variables::{FmuKind, model_description, model_description_fmi3};

/// A platform an FMU's library is built for: its FMI 2.0 folder, FMI 3.0 tuple, the file
/// name cargo gives the built library and the extension an FMU names it with.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Platform {
    /// The FMI 2.0 folder under `binaries/`.
    pub fmi2_folder: &'static str,
    /// The FMI 3.0 platform tuple under `binaries/`.
    pub fmi3_tuple: &'static str,
    /// The file cargo builds (`libflexring_fmu.so`, ...).
    pub built_library: &'static str,
    /// The library's extension in the FMU (`so`, `dll`, `dylib`).
    pub extension: &'static str,
}

/// Every platform the packer knows. Only `linux64` is built and tested by CI.
pub const PLATFORMS: [Platform; 4] = [
    Platform {
        fmi2_folder: "linux64",
        fmi3_tuple: "x86_64-linux",
        built_library: "libflexring_fmu.so",
        extension: "so",
    },
    Platform {
        fmi2_folder: "win64",
        fmi3_tuple: "x86_64-windows",
        built_library: "flexring_fmu.dll",
        extension: "dll",
    },
    Platform {
        fmi2_folder: "darwin64",
        fmi3_tuple: "x86_64-darwin",
        built_library: "libflexring_fmu.dylib",
        extension: "dylib",
    },
    Platform {
        fmi2_folder: "darwin64",
        fmi3_tuple: "aarch64-darwin",
        built_library: "libflexring_fmu.dylib",
        extension: "dylib",
    },
];

impl Platform {
    /// The platform this program was built for, if the packer knows it.
    pub fn host() -> Option<Platform> {
        let tuple = if cfg!(all(target_os = "linux", target_arch = "x86_64")) {
            "x86_64-linux"
        } else if cfg!(all(target_os = "windows", target_arch = "x86_64")) {
            "x86_64-windows"
        } else if cfg!(all(target_os = "macos", target_arch = "aarch64")) {
            "aarch64-darwin"
        } else if cfg!(all(target_os = "macos", target_arch = "x86_64")) {
            "x86_64-darwin"
        } else {
            return None;
        };
        Platform::from_name(tuple)
    }

    /// A platform by its FMI 3.0 tuple (`x86_64-linux`) or, where that is unambiguous, its
    /// FMI 2.0 folder (`linux64`, `win64`; `darwin64` means `x86_64-darwin`).
    pub fn from_name(name: &str) -> Option<Platform> {
        PLATFORMS
            .iter()
            .find(|p| p.fmi3_tuple == name || p.fmi2_folder == name)
            .copied()
    }
}

/// One packed FMU: where it goes under the output folder, its bytes and its GUID.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct PackedFmu {
    /// The path under the output folder: `flexring_sensor.fmu` (FMI 2.0) or
    /// `fmi3/flexring_sensor.fmu` (FMI 3.0).
    pub relative_path: String,
    /// The FMI version, 2 or 3.
    pub fmi_version: u8,
    /// The zip's bytes.
    pub bytes: Vec<u8>,
    /// The model's GUID (instantiation token).
    pub guid: String,
}

/// The four FMUs (both models, FMI 2.0 and 3.0) around the built `library` for `platform`.
pub fn fmus(library: &[u8], platform: Platform) -> Vec<PackedFmu> {
    let mut out = Vec::with_capacity(4);
    for kind in FmuKind::ALL {
        let id = kind.model_identifier();
        for (version, prefix, xml, folder) in [
            (2, "", model_description(kind), platform.fmi2_folder),
            (
                3,
                "fmi3/",
                model_description_fmi3(kind),
                platform.fmi3_tuple,
            ),
        ] {
            let entries = [
                ("modelDescription.xml".to_string(), xml.as_bytes()),
                (
                    format!("binaries/{folder}/{id}.{}", platform.extension),
                    library,
                ),
            ];
            out.push(PackedFmu {
                relative_path: format!("{prefix}{id}.fmu"),
                fmi_version: version,
                bytes: stored(&entries),
                guid: kind.guid(),
            });
        }
    }
    out
}
