//! Where a command's tire comes from: a preset, a file, `--set` overrides, or a record's
//! tire line; and the notes said once about defaulted keys.

use anyhow::{Context, Result, bail};
use clap::Args;
use flexring::{LoadModel, Params, Preset};
use std::path::PathBuf;

/// Where the tire parameters come from.
#[derive(Args, Clone)]
pub(crate) struct ParamSource {
    /// Built-in parameter set: table2 (paper Table 2), int1 (Table 3), int2 (Table 4).
    #[arg(long, value_name = "NAME", conflicts_with = "params")]
    pub(crate) preset: Option<String>,
    /// TOML parameter file (keys as printed by `flexring params`).
    #[arg(long, value_name = "FILE")]
    pub(crate) params: Option<PathBuf>,
    /// Override one parameter, e.g. `--set k_w=6e5` (SI units; repeatable).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub(crate) set: Vec<String>,
    /// The preset with its documented foundation damping c_w = c_v (a rolling-resistance
    /// coefficient of 0.010 at 80 km/h; the presets themselves are undamped, so their
    /// deformation does not depend on speed).
    #[arg(long, conflicts_with = "params")]
    pub(crate) damped: bool,
    /// The tread model of the unilateral contact: `layer` (the bonded elastic layer of e_t,
    /// nu_t, t_t: the presets' and the default where k_t is 0) or `winkler` (independent
    /// springs of k_t, or of e_t·b/t_t when k_t is 0). A k_t given and `layer` conflict.
    #[arg(long, value_name = "MODEL",
          value_parser = clap::builder::PossibleValuesParser::new(flexring::TreadKind::ALL.map(flexring::TreadKind::name)))]
    pub(crate) tread: Option<String>,
    /// Read a tire file that a record's `# params=` line names wherever it is (an absolute
    /// path, `..`). Without it only a file beside the record is read: records come from
    /// others.
    #[arg(long)]
    pub(crate) trust_record_params: bool,
}

impl ParamSource {
    /// The parameters and a short name of their source: `--preset` or `--params` (table2
    /// when neither), then the `--set` overrides.
    pub(crate) fn load(&self) -> Result<(Params, String)> {
        let (params, name) = match self.base()? {
            Some(base) => base,
            None => self.preset_params(Preset::Table2),
        };
        self.apply_sets(params, name)
    }

    /// `--preset` or `--params`, if given.
    pub(crate) fn base(&self) -> Result<Option<(Params, String)>> {
        Ok(match (&self.preset, &self.params) {
            (_, Some(path)) => {
                let name = path.display().to_string();
                let file = flexring_io::read_params(path)?;
                note_once(file.note(&name));
                Some((file.params, name))
            }
            (Some(p), None) => Some(self.preset_params(Preset::from_name(p)?)),
            (None, None) => None,
        })
    }

    /// A preset's parameters and name, damped when `--damped` says so.
    pub(crate) fn preset_params(&self, preset: Preset) -> (Params, String) {
        if self.damped {
            // Named as a tire source a record's `# params=` line can read back.
            let c = preset.rolling_damping();
            let name = format!(
                "{} c_w={} c_v={}",
                preset.name(),
                flexring::error::Num(c),
                flexring::error::Num(c)
            );
            (preset.damped_params(), name)
        } else {
            (preset.params(), preset.name().to_string())
        }
    }

    /// The `--set` overrides, parsed: each key (one of [`flexring::params::KEYS`]) and value.
    pub(crate) fn sets(&self) -> Result<Vec<(&'static str, f64)>> {
        let mut out = Vec::with_capacity(self.set.len());
        for kv in &self.set {
            let (key, value) = kv.split_once('=').with_context(|| {
                format!(
                    "--set {}: expected KEY=VALUE",
                    flexring_io::reader::quote(kv)
                )
            })?;
            let value: f64 = value.trim().parse().with_context(|| {
                format!(
                    "--set {}: `{}` is not a number",
                    flexring_io::reader::quote(kv),
                    flexring_io::reader::quote(value)
                )
            })?;
            let Some(key) = flexring::params::KEYS.iter().find(|k| **k == key.trim()) else {
                return Err(flexring::Error::UnknownKey {
                    key: key.trim().to_string(),
                    known: &flexring::params::KEYS,
                }
                .into());
            };
            out.push((*key, value));
        }
        Ok(out)
    }

    /// The `--set` overrides applied to `params`, each appended to `name`; validated.
    pub(crate) fn apply_sets(
        &self,
        mut params: Params,
        mut name: String,
    ) -> Result<(Params, String)> {
        for (key, value) in self.sets()? {
            params.set(key, value)?;
            name.push_str(&format!(" {key}={}", flexring::error::Num(value)));
        }
        if let Some(kind) = self
            .tread
            .as_deref()
            .and_then(flexring::TreadKind::from_name)
        {
            if kind == flexring::TreadKind::Layer
                && params.k_t != flexring::config::TREAD_FROM_LAYER
                && self.sets()?.iter().any(|(k, _)| *k == "k_t")
            {
                bail!(
                    "--tread layer and --set k_t={} conflict: a k_t gives a Winkler tread of that stiffness; drop one",
                    flexring::error::Num(params.k_t)
                );
            }
            let before = params.k_t;
            params = params.with_tread(kind);
            if params.k_t != before {
                // Named as a `--set`, so that a record's `# params=` line reads it back.
                name.push_str(&format!(" k_t={}", flexring::error::Num(params.k_t)));
            }
        }
        params.validate()?;
        Ok((params, name))
    }

    /// The tire of a command that reads records (`fit`, `estimate`, `features`): `--preset`
    /// or `--params`, else the records' `# params=` (or `# preset=`) lines, then `--set`.
    /// `tires` holds each record's tire line: its source string, where it is (`file:line`)
    /// and the record's folder. It is an error when no tire is given, when records name
    /// different tires, and when the command line's tire disagrees with a record's on a key
    /// not in `free` (the keys a fit changes, whose given values are only a start).
    pub(crate) fn resolve(&self, tires: &[TireLine], free: &[&str]) -> Result<(Params, String)> {
        let mut named: Option<(Params, &TireLine)> = None;
        for tire in tires {
            let file = flexring_io::params_from_record(
                &tire.source,
                tire.dir.as_deref(),
                self.trust_record_params,
            )
            .with_context(|| format!("{}: the record's tire", tire.at))?;
            note_once(file.note(&format!("{}: the record's tire", tire.at)));
            let p = file.params;
            match &named {
                None => named = Some((p, tire)),
                Some((first, at)) => {
                    let keys = differing(first, &p, free);
                    if !keys.is_empty() {
                        bail!(
                            "{} names the tire `{}` but {} names `{}` (they differ on {keys}): \
                             fit records of one tire together",
                            at.at,
                            at.source,
                            tire.at,
                            tire.source
                        );
                    }
                }
            }
        }
        match (self.base()?, named) {
            (None, None) => bail!(
                "no tire given: pass --preset NAME ({}) or --params FILE, or give the record \
                 a `# params=NAME` line (as `flexring signal` writes)",
                Preset::ALL.map(Preset::name).join(", ")
            ),
            (None, Some((p, tire))) => self.apply_sets(p, tire.source.clone()),
            (Some((base, name)), named) => {
                let (params, name) = self.apply_sets(base, name)?;
                if let Some((p, tire)) = named {
                    let keys = differing(&params, &p, free);
                    if !keys.is_empty() {
                        bail!(
                            "{}: the record's tire `{}` disagrees with the command line's \
                             `{name}` on {keys}: drop --preset/--params to use the record's \
                             tire (--set KEY=VALUE still changes it), or correct the record's \
                             tire line",
                            tire.at,
                            tire.source
                        );
                    }
                }
                Ok((params, name))
            }
        }
    }
}

/// The load model a record says it was made with (its `# load=` line, as `signal` writes),
/// if it says one.
pub(crate) fn record_load<R: std::io::BufRead>(
    r: &flexring_io::reader::RecordReader<R>,
) -> Result<Option<LoadModel>> {
    match r.condition("load") {
        None => Ok(None),
        Some((v, line)) => LoadModel::from_name(v).map(Some).with_context(|| {
            format!(
                "{}:{line}: `load={}` is none of {}",
                r.name(),
                flexring_io::reader::quote(v),
                LoadModel::ALL.map(LoadModel::name).join(", ")
            )
        }),
    }
}

/// Prints `note` on standard error, once per distinct text in this process.
pub(crate) fn note_once(note: Option<String>) {
    static PRINTED: std::sync::Mutex<Vec<String>> = std::sync::Mutex::new(Vec::new());
    let Some(note) = note else { return };
    let mut printed = PRINTED.lock().unwrap_or_else(|e| e.into_inner());
    if !printed.contains(&note) {
        eprintln!("note: {note}");
        printed.push(note);
    }
}

/// A record's tire line: its source string, where it is (`file:line`), the record's folder.
pub(crate) struct TireLine {
    pub(crate) source: String,
    pub(crate) at: String,
    pub(crate) dir: Option<PathBuf>,
}

impl TireLine {
    /// The tire line `source` at line `line` of the record `name`.
    pub(crate) fn at(source: &str, name: &str, line: usize) -> TireLine {
        TireLine {
            source: source.to_string(),
            at: format!("{name}:{line}"),
            dir: std::path::Path::new(name)
                .parent()
                .map(std::path::Path::to_path_buf),
        }
    }

    /// The tire line among a record's conditions, if it has one.
    pub(crate) fn of<R: std::io::BufRead>(
        r: &flexring_io::reader::RecordReader<R>,
    ) -> Result<Option<TireLine>> {
        Ok(flexring_io::tire_of(&r.conditions, r.name())?
            .map(|(source, line)| TireLine::at(&source, r.name(), line)))
    }
}

/// The keys (not in `free`) on which two tires differ by more than 1e-9 relative, with both
/// values, comma separated; empty when they agree.
pub(crate) fn differing(a: &Params, b: &Params, free: &[&str]) -> String {
    a.values()
        .iter()
        .zip(b.values())
        .filter(|((k, x), (_, y))| {
            !free.contains(k)
                && x != y
                && (!x.is_finite() || !y.is_finite() || (x - y).abs() > 1e-9 * x.abs().max(y.abs()))
        })
        .map(|((k, x), (_, y))| format!("{k} ({x} vs {y})"))
        .collect::<Vec<_>>()
        .join(", ")
}
