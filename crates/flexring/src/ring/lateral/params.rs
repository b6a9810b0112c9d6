//! The out-of-plane tire keys and their derived defaults.

use crate::{Error, Params, Result};
use alloc::string::ToString;

pub use crate::params::LATERAL_KEYS;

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
    /// The out-of-plane keys of `p`, each one left at
    /// [`crate::config::LATERAL_DERIVED`] (0) taken from [`Params::lateral_defaults`].
    pub fn of(p: &Params) -> LateralParams {
        let d = p.lateral_defaults();
        let pick = |v: f64, i: usize| {
            if v == crate::config::LATERAL_DERIVED {
                d[i]
            } else {
                v
            }
        };
        LateralParams {
            ei_lat: pick(p.ei_lat, 0),
            gj: pick(p.gj, 1),
            k_y: pick(p.k_y, 2),
            k_theta: pick(p.k_theta, 3),
            k_y_tread: pick(p.k_y_tread, 4),
        }
    }

    /// The defaults derived from the in-plane keys alone ([`Params::lateral_defaults`]),
    /// whatever `p`'s out-of-plane keys are.
    pub fn derived(p: &Params) -> LateralParams {
        let [ei_lat, gj, k_y, k_theta, k_y_tread] = p.lateral_defaults();
        LateralParams {
            ei_lat,
            gj,
            k_y,
            k_theta,
            k_y_tread,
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
            .ok_or_else(|| Error::UnknownKey {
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
        .ok_or_else(|| Error::UnknownKey {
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
