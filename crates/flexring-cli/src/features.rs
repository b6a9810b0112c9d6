//! `flexring features`: contact-patch features of one revolution of a measured or simulated
//! signal file.

use crate::args::{DataFormat, FeaturesArgs};
use anyhow::{Context, Result, bail};
use flexring::sensor;

pub fn run(a: FeaturesArgs) -> Result<()> {
    let name = a.input.display().to_string();
    let mut reader = a.columns.open(&name)?;
    let tires: Vec<_> = crate::tire::TireLine::of(&reader)?.into_iter().collect();
    let (params, _) = a.source.resolve(&tires, &[])?;
    // The features do not depend on the load: a record without `# fz_n=` is read with a
    // placeholder load, which nothing below uses.
    let mut overrides = vec![];
    if reader.condition("fz_n").is_none() {
        overrides.push(("fz_n".to_string(), "1".to_string()));
    }
    if let Some(v) = a.speed_kmh {
        overrides.push(("speed_kmh".to_string(), v.to_string()));
    }
    let rec = flexring_io::record_from_reader(&mut reader, &overrides)?;
    if rec.speed_kmh <= 0.0 {
        bail!("{name}: the speed is unknown: give --speed-kmh or a `# speed_kmh=` line");
    }
    let kind = rec.sensor;
    let omega = flexring::kmh_to_mps(rec.speed_kmh) / params.radius;
    // Times: the t_s column, or the angles turned into times at Ω.
    let t: Vec<f64> = if rec.x_is_time {
        rec.x.clone()
    } else {
        rec.x.iter().map(|phi| (phi - rec.x[0]) / omega).collect()
    };
    let dt = (t[t.len() - 1] - t[0]) / (t.len() - 1) as f64;
    let per = ((2.0 * std::f64::consts::PI / omega / dt).round() as usize).clamp(16, t.len());
    // One revolution centred on the strongest patch passage of the first revolution.
    let sign = kind.patch_sign();
    let peak = (0..per)
        .max_by(|&i, &j| (sign * rec.y[i]).total_cmp(&(sign * rec.y[j])))
        .unwrap_or(0);
    let lo = peak.saturating_sub(per / 2).min(t.len() - per);
    let phi0 = if rec.x_is_time { 0.0 } else { rec.x[lo] };
    let f = sensor::extract_features(
        kind,
        &t[lo..lo + per],
        &rec.y[lo..lo + per],
        omega,
        params.radius,
        phi0,
    )
    .with_context(|| format!("{name}: extracting the features"))?;
    let mut f = f;
    if rec.x_is_time {
        // A record against time does not know the sensor's angle: the angles are then
        // counted from the middle of the patch passage.
        let half = 0.5 * omega * (f.exit_t_s - f.entry_t_s);
        f.entry_angle_rad = -half;
        f.exit_angle_rad = half;
    }
    let text = match a.format {
        DataFormat::Json => format!("{}\n", serde_json::to_string_pretty(&f)?),
        DataFormat::Csv => {
            let v = serde_json::to_value(f)?;
            let o = v.as_object().expect("features serialise as an object");
            let keys: Vec<&str> = o.keys().map(String::as_str).collect();
            let vals: Vec<String> = o.values().map(|x| x.to_string()).collect();
            format!("{}\n{}\n", keys.join(","), vals.join(","))
        }
    };
    flexring_io::write_output(a.out.as_deref(), &text)?;
    Ok(())
}
