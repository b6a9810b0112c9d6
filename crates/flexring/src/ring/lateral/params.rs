//! The out-of-plane tire keys and their derived defaults.

use crate::{Error, Params, Result};
use alloc::string::ToString;

/// The out-of-plane keys, as `--set KEY=VALUE` and tire files name them.
pub const LATERAL_KEYS: [&str; 5] = ["ei_lat", "gj", "k_y", "k_theta", "k_y_tread"];

/// The unit of each of [`LATERAL_KEYS`].
pub const LATERAL_UNITS: [&str; 5] = ["N m^2", "N m^2", "N/m^2", "N", "N/m^2"];

/// The out-of-plane stiffnesses of a tire ([`crate::ring::lateral`], eq. L2), SI units.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct LateralParams {
    /// `ei_lat`: the belt's bending stiffness across its width \[N m²\].
    pub ei_lat: f64,
    /// `gj`: the belt's torsional stiffness \[N m²\].
    pub gj: f64,
    /// `k_y`: the lateral foundation stiffness per unit length \[N/m²\].
    pub k_y: f64,
    /// `k_theta`: the torsional foundation stiffness per unit length \[N = N m/rad per m\].
    pub k_theta: f64,
    /// `k_y_tread`: the lateral bristle stiffness per unit length of the patch \[N/m²\]: the
    /// lateral stress `τ_y = k_y_tread·δ_y` of a bristle deflected by `δ_y` \[m\].
    pub k_y_tread: f64,
}

impl LateralParams {
    /// The defaults every preset (and a tire that does not give them) takes, derived from
    /// its in-plane keys, not measured (fit them to lateral records where there are some):
    ///
    /// ```text
    /// ei_lat    = ei (b/h)²            the in-plane section's material, bent across its width
    /// gj        = 2 ei / (1 + ν)       a thin rectangle (J = b h³/3, G = E/2(1+ν)), ν = 0.3
    /// k_y       = 0.5 k_w              a passenger tire's lateral/vertical stiffness ratio
    /// k_theta   = k_w b²/4             the radial foundation at the belt's edges ±b/2
    /// k_y_tread = k_x / R              an isotropic brush: eq. (10)'s bristle per unit length
    /// ```
    ///
    /// With [`crate::config::BELT_POISSON`] and [`crate::config::LATERAL_FOUNDATION_SHARE`].
    /// For table2: 392 N m², 3.08 N m², 3.15·10⁵ N/m², 3087 N, 1.81·10⁶ N/m².
    pub fn derived(p: &Params) -> LateralParams {
        let width_over_thickness = p.b / p.h;
        LateralParams {
            ei_lat: p.ei * width_over_thickness * width_over_thickness,
            gj: 2.0 * p.ei / (1.0 + crate::config::BELT_POISSON),
            k_y: crate::config::LATERAL_FOUNDATION_SHARE * p.k_w,
            k_theta: p.k_w * p.b * p.b / 4.0,
            k_y_tread: p.k_x / p.radius,
        }
    }

    /// The keys and values, in the order of [`LATERAL_KEYS`].
    pub fn values(&self) -> [(&'static str, f64); 5] {
        [
            ("ei_lat", self.ei_lat),
            ("gj", self.gj),
            ("k_y", self.k_y),
            ("k_theta", self.k_theta),
            ("k_y_tread", self.k_y_tread),
        ]
    }

    /// The value of `key`.
    pub fn get(&self, key: &str) -> Result<f64> {
        self.values()
            .iter()
            .find(|(k, _)| *k == key)
            .map(|(_, v)| *v)
            .ok_or(Error::UnknownKey {
                key: key.to_string(),
                known: &LATERAL_KEYS,
            })
    }

    /// Sets `key` to `value` (checked: finite and positive).
    pub fn set(&mut self, key: &str, value: f64) -> Result<()> {
        let name = check(key, value)?;
        let slot = match name {
            "ei_lat" => &mut self.ei_lat,
            "gj" => &mut self.gj,
            "k_y" => &mut self.k_y,
            "k_theta" => &mut self.k_theta,
            _ => &mut self.k_y_tread,
        };
        *slot = value;
        Ok(())
    }

    /// Every key finite and positive.
    pub fn validate(&self) -> Result<()> {
        for (k, v) in self.values() {
            check(k, v)?;
        }
        Ok(())
    }
}

/// The key's static name if `value` is finite and positive.
fn check(key: &str, value: f64) -> Result<&'static str> {
    let name = LATERAL_KEYS
        .iter()
        .copied()
        .find(|k| *k == key)
        .ok_or(Error::UnknownKey {
            key: key.to_string(),
            known: &LATERAL_KEYS,
        })?;
    if value.is_finite() && value > 0.0 {
        Ok(name)
    } else {
        Err(Error::InvalidParameter {
            name,
            value,
            reason: "an out-of-plane stiffness must be finite and positive",
        })
    }
}
