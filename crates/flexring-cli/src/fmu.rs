//! `flexring fmu --out DIR`: packs the two FMUs (the virtual sensor and the estimator), for
//! FMI 2.0 in DIR and FMI 3.0 in DIR/fmi3, around the FMU library embedded in this binary
//! (or one given with `--lib`, e.g. cross-built for another platform).

use crate::args::FmuArgs;
use anyhow::{Context, Result, bail};
use flexring_fmu::package::{self, Platform};

/// The FMU library built with this binary (see build.rs).
const EMBEDDED: &[u8] = include_bytes!(concat!(env!("OUT_DIR"), "/flexring_fmu_library"));

pub fn run(a: FmuArgs) -> Result<()> {
    let platform = match &a.platform {
        Some(name) => Platform::from_name(name).with_context(|| {
            format!(
                "--platform {}: unknown (known: {})",
                flexring_io::reader::quote(name),
                package::PLATFORMS
                    .iter()
                    .map(|p| p.fmi3_tuple)
                    .collect::<Vec<_>>()
                    .join(", ")
            )
        })?,
        None => match Platform::host() {
            Some(p) => p,
            None => bail!("no FMI platform folder for this host: give --platform"),
        },
    };
    if a.lib.is_none() && Some(platform) != Platform::host() {
        bail!(
            "--platform {}: the embedded library is this host's; give --lib with a library built for it",
            platform.fmi3_tuple
        );
    }
    let given;
    let library: &[u8] = match &a.lib {
        Some(path) => {
            given = flexring_io::read_bytes_at_most(path, 256 << 20)?;
            &given
        }
        None => EMBEDDED,
    };
    flexring_io::files::create_folder(&a.out)?;
    let fmi3 = a.out.join("fmi3");
    flexring_io::files::create_folder(&fmi3)?;
    for fmu in package::fmus(library, platform) {
        let path = a.out.join(&fmu.relative_path);
        flexring_io::files::write_bytes(&path, &fmu.bytes)?;
        println!(
            "{} (FMI {}, {} bytes, GUID {})",
            path.display(),
            fmu.fmi_version,
            fmu.bytes.len(),
            fmu.guid
        );
    }
    Ok(())
}
