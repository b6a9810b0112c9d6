//! The unit of a name. Every name flexring writes carries its unit in a suffix (`fz_n` N,
//! `w_m` m, `k_n_n_per_m2` N/m^2) or is a tire key of [`crate::params::KEYS`] (with its unit
//! in [`crate::params::UNITS`]); [`unit_of`] reads it, for the unit metadata of Arrow and
//! Parquet columns, the FMUs' `unit` attributes and the units of plot axes.

use crate::params::{KEYS, UNITS};

/// The suffixes and their units, longest first (so `_n_per_m2` wins over `_m2`, `_n`).
const SUFFIXES: [(&str, &str); 19] = [
    ("_kg_per_m_s", "kg/(m s)"),
    ("_nm_per_rad", "N m/rad"),
    ("_n_per_rad", "N/rad"),
    ("_n_s_per_m2", "N s/m^2"),
    ("_m2_per_n", "m^2/N"),
    ("_n_per_m2", "N/m^2"),
    ("_kg_per_m", "kg/m"),
    ("_n_per_m", "N/m"),
    ("_n_rad", "rad"),
    ("_mps2", "m/s^2"),
    ("_kmh", "km/h"),
    ("_rad", "rad"),
    ("_hz", "Hz"),
    ("_nm", "N m"),
    ("_ns", "ns"),
    ("_pa", "Pa"),
    ("_n", "N"),
    ("_m", "m"),
    ("_s", "s"),
];

/// Dimensionless names (their unit is `1`): a strain, a slip ratio, a ratio of forces, and
/// names ending in them after an underscore (`peak_strain`, `features_strain`).
const DIMENSIONLESS: [&str; 9] = [
    "strain",
    // A gauge pair's difference (the lateral channel).
    "strain_diff",
    // The share of the patch's points that slide (the lateral brush).
    "sliding_share",
    // A count of revolutions (`track_memory_revs`).
    "revs",
    "slip",
    "slip_se",
    "rolling_resistance",
    "compressive_peak_entry",
    "compressive_peak_exit",
];

/// The unit of `name` (`"N"`, `"m"`, `"N/m^2"`, `"1"` for a dimensionless quantity), or
/// None for a name without one (an index, a count, a flag, text).
///
/// A tire key's unit is its [`UNITS`] entry (`-` read as `1`); any other name's comes from
/// its suffix.
///
/// ```
/// use flexring::names::unit_of;
/// assert_eq!(unit_of("fz_n"), Some("N"));
/// assert_eq!(unit_of("k_n_n_per_m2"), Some("N/m^2"));
/// assert_eq!(unit_of("ei"), Some("N m^2"));
/// assert_eq!(unit_of("peak_strain"), Some("1"));
/// assert_eq!(unit_of("rev"), None);
/// ```
pub fn unit_of(name: &str) -> Option<&'static str> {
    // A tracked key's value and standard error (`track_p0`, `track_p0_se`): the key's unit.
    if let Some(rest) = name.strip_prefix("track_") {
        let key = rest.strip_suffix("_se").unwrap_or(rest);
        if KEYS.contains(&key) {
            return unit_of(key);
        }
    }
    if let Some(i) = KEYS.iter().position(|k| *k == name) {
        return Some(if UNITS[i] == "-" { "1" } else { UNITS[i] });
    }
    if DIMENSIONLESS.iter().any(|d| {
        name.strip_suffix(d)
            .is_some_and(|rest| rest.is_empty() || rest.ends_with('_'))
    }) {
        return Some("1");
    }
    SUFFIXES
        .iter()
        .find(|(s, _)| name.len() > s.len() && name.ends_with(s))
        .map(|(_, u)| *u)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn suffixes_are_longest_first_among_those_that_overlap() {
        for (i, (a, _)) in SUFFIXES.iter().enumerate() {
            for (b, _) in &SUFFIXES[i + 1..] {
                assert!(!b.ends_with(a), "{b} comes after {a}, which it ends with");
            }
        }
    }

    #[test]
    fn every_tire_key_has_a_unit() {
        for k in KEYS {
            assert!(unit_of(k).is_some(), "{k}");
        }
        assert_eq!(unit_of("p0"), Some("Pa"));
        assert_eq!(unit_of("mu_s"), Some("1"));
        // A tracked key's columns have its unit.
        assert_eq!(unit_of("track_p0"), Some("Pa"));
        assert_eq!(unit_of("track_k_w_se"), Some(unit_of("k_w").unwrap()));
        assert_eq!(unit_of("track_radius_m"), Some("m"));
    }

    #[test]
    fn names_with_units() {
        for (name, unit) in [
            ("natural_frequency_hz", "Hz"),
            ("m_n_kg_per_m", "kg/m"),
            ("g_n_kg_per_m_s", "kg/(m s)"),
            ("c_n_n_s_per_m2", "N s/m^2"),
            ("a_n1_m2_per_n", "m^2/N"),
            ("n_gamma_n_rad", "rad"),
            ("pressure_n_per_m", "N/m"),
            ("my_nm", "N m"),
            ("cornering_stiffness_n_per_rad", "N/rad"),
            ("aligning_stiffness_nm_per_rad", "N m/rad"),
            ("mz_nm", "N m"),
            ("pneumatic_trail_m", "m"),
            ("slip_angle_rad", "rad"),
            ("theta_rad", "rad"),
            ("sliding_share", "1"),
            ("a_r_mps2", "m/s^2"),
            ("speed_kmh", "km/h"),
            ("fz_se_n", "N"),
            ("t_s", "s"),
            ("p0_pa", "Pa"),
            ("slip", "1"),
            ("compressive_peak_entry_strain", "1"),
        ] {
            assert_eq!(unit_of(name), Some(unit), "{name}");
        }
        for name in ["rev", "n", "case", "flags", "modes", "samples", "preset"] {
            assert_eq!(unit_of(name), None, "{name}");
        }
    }
}
