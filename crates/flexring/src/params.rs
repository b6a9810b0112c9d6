//! Tire parameters (Table 1 of the paper) and the built-in presets (Tables 2, 3 and 4).

use crate::{Error, Result};
use alloc::string::ToString;

/// One tire: the parameters of Table 1, all in SI units.
///
/// The field names are the keys used in TOML parameter files and in `--set KEY=VALUE`
/// overrides. Construct one from a [`Preset`], then change fields directly or by key with
/// [`Params::set`]; every consumer calls [`Params::validate`] before use.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Params {
    /// `b`: ring (tread band) width \[m\].
    pub b: f64,
    /// `h`: ring thickness \[m\].
    pub h: f64,
    /// `ei`: bending stiffness EI of the ring \[N m²\].
    pub ei: f64,
    /// `radius`: mean radius R of the ring \[m\].
    pub radius: f64,
    /// `rho_a`: mass per unit length ρA \[kg/m\].
    pub rho_a: f64,
    /// `k_w`: radial foundation stiffness per unit length \[N/m²\].
    pub k_w: f64,
    /// `k_v`: tangential foundation stiffness per unit length \[N/m²\].
    pub k_v: f64,
    /// `c_w`: radial foundation damping per unit length \[N s/m²\].
    pub c_w: f64,
    /// `c_v`: tangential foundation damping per unit length \[N s/m²\].
    pub c_v: f64,
    /// `k_x`: bristle tangential stiffness of the brush model, eq. (10) \[N/m\].
    pub k_x: f64,
    /// `p0`: inflation pressure (gauge) \[Pa\].
    pub p0: f64,
    /// `mu_s`: static friction coefficient \[-\].
    pub mu_s: f64,
    /// `mu_d`: dynamic (sliding) friction coefficient \[-\].
    pub mu_d: f64,
    /// `k_t`: radial stiffness of a Winkler tread between the belt and the road, per unit arc
    /// length and per metre of compression \[N/m²\] (`inf` is a rigid tread), or
    /// [`crate::config::TREAD_FROM_LAYER`] = 0: no Winkler tread, the tread is the elastic
    /// layer of `e_t`, `nu_t`, `t_t` (the presets' tread). Used by the unilateral contact model
    /// only ([`crate::unilateral`]); the paper has no tread.
    #[cfg_attr(feature = "serde", serde(serialize_with = "serialize_stiffness"))]
    pub k_t: f64,
    /// `e_t`: Young's modulus of the tread layer \[Pa\] (effective, over the footprint).
    #[cfg_attr(feature = "serde", serde(default = "default_e_t"))]
    pub e_t: f64,
    /// `nu_t`: Poisson's ratio of the tread layer \[-\], in (0, 0.5).
    #[cfg_attr(feature = "serde", serde(default = "default_nu_t"))]
    pub nu_t: f64,
    /// `t_t`: thickness of the tread layer \[m\] (the non-skid depth).
    #[cfg_attr(feature = "serde", serde(default = "default_t_t"))]
    pub t_t: f64,
    /// `ei_lat`: the belt's bending stiffness across its width \[N m²\] (out of the plane,
    /// [`crate::ring::lateral`]); [`crate::config::LATERAL_DERIVED`] = 0: derived from the
    /// in-plane keys ([`Params::lateral_defaults`]).
    #[cfg_attr(feature = "serde", serde(default))]
    pub ei_lat: f64,
    /// `gj`: the belt's torsional stiffness \[N m²\]; 0: derived.
    #[cfg_attr(feature = "serde", serde(default))]
    pub gj: f64,
    /// `k_y`: the sidewalls' lateral foundation stiffness per unit length \[N/m²\]; 0:
    /// derived.
    #[cfg_attr(feature = "serde", serde(default))]
    pub k_y: f64,
    /// `k_theta`: the sidewalls' torsional foundation stiffness per unit length
    /// \[N = N m/rad per m\]; 0: derived.
    #[cfg_attr(feature = "serde", serde(default))]
    pub k_theta: f64,
    /// `k_y_tread`: the lateral bristle stiffness per unit length of the patch \[N/m²\]; 0:
    /// derived.
    #[cfg_attr(feature = "serde", serde(default))]
    pub k_y_tread: f64,
}

#[cfg(feature = "serde")]
fn default_e_t() -> f64 {
    crate::config::TREAD_MODULUS_PA
}
#[cfg(feature = "serde")]
fn default_nu_t() -> f64 {
    crate::config::TREAD_POISSON
}
#[cfg(feature = "serde")]
fn default_t_t() -> f64 {
    crate::config::TREAD_THICKNESS_M
}

/// How the tread between the belt and the road is modelled (unilateral contact only).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Tread {
    /// A Winkler bed of independent springs of stiffness `k_t` \[N/m²\] (`inf`: rigid).
    Winkler(f64),
    /// A bonded elastic layer: Young's modulus `e_t` \[Pa\], Poisson's ratio `nu_t`,
    /// thickness `t_t` \[m\].
    Layer {
        /// Young's modulus \[Pa\].
        e_t: f64,
        /// Poisson's ratio.
        nu_t: f64,
        /// Thickness \[m\].
        t_t: f64,
    },
}

/// The two tread models by name, as `--tread layer|winkler` chooses them.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TreadKind {
    /// The bonded elastic layer of `e_t`, `nu_t`, `t_t` (`k_t = 0`).
    Layer,
    /// A Winkler bed of `k_t` (given, or `e_t·b/t_t`).
    Winkler,
}

impl TreadKind {
    /// Both, in the order of their names.
    pub const ALL: [TreadKind; 2] = [TreadKind::Layer, TreadKind::Winkler];

    /// `layer` or `winkler`.
    pub fn name(self) -> &'static str {
        match self {
            TreadKind::Layer => "layer",
            TreadKind::Winkler => "winkler",
        }
    }

    /// The kind of this name.
    pub fn from_name(name: &str) -> Option<TreadKind> {
        TreadKind::ALL.into_iter().find(|k| k.name() == name)
    }
}

/// `k_t` may be infinite (a rigid tread); JSON has no infinity, so it is written `"inf"`.
#[cfg(feature = "serde")]
fn serialize_stiffness<S: serde::Serializer>(
    v: &f64,
    s: S,
) -> core::result::Result<S::Ok, S::Error> {
    if v.is_infinite() && *v > 0.0 {
        s.serialize_str("inf")
    } else {
        s.serialize_f64(*v)
    }
}

/// The built-in parameter sets.
///
/// Values the paper does not give, and that flexring chose:
/// - `mu_s = 1.0`, `mu_d = 0.8` for every preset: a dry road, with sliding friction 20 %
///   below static friction, which makes the two parabolas of Fig. 7 distinct.
/// - INT1's `k_x = 5.43e5 N/m`: INT1 was tested free rolling only, so Table 3 has no k_x;
///   flexring uses Table 2's bristle stiffness.
/// - `p0`: Table 2 gives 1.2 bar; INT1 is at 1 bar and INT2 at 2.6 bar, the pressures of the
///   paper's tests (section 4).
/// - The out-of-plane keys (`ei_lat`, `gj`, `k_y`, `k_theta`, `k_y_tread`; the tables have
///   none): 0, derived from the other keys where they are used
///   ([`Params::lateral_defaults`]).
/// - Tables 3 and 4 print ρ in kg/m; it is a density in kg/m³ (docs/corrections.md, C6), and
///   `rho_a = ρ·b·h`.
/// - The tread of the unilateral contact model (the paper has none): the elastic layer
///   `e_t` = [`crate::config::TREAD_MODULUS_PA`] (4 MPa), `nu_t` =
///   [`crate::config::TREAD_POISSON`] (0.45), `t_t` = [`crate::config::TREAD_THICKNESS_M`]
///   (8 mm), and no Winkler `k_t` (0). Its Winkler equivalent `e_t·b/t_t` is 7.0·10⁷
///   (table2), 8.75·10⁷ (int1), 8.0·10⁷ (int2) N/m², some 150 times the radial foundation
///   stiffness k_w.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "lowercase"))]
pub enum Preset {
    /// Table 2: the simulation parameters of section 3 (from the paper's ref. \[28\]).
    Table2,
    /// Table 3: INT1, the strain-gauge tire of section 4.1, at 1 bar.
    Int1,
    /// Table 4: INT2, the laser-sensor tire of section 4.2, at 2.6 bar.
    Int2,
}

/// The number of parameter keys.
pub const KEY_COUNT: usize = 22;

/// The parameter keys, in the order of Table 1, then the friction and the tread.
pub const KEYS: [&str; KEY_COUNT] = [
    "b",
    "h",
    "ei",
    "radius",
    "rho_a",
    "k_w",
    "k_v",
    "c_w",
    "c_v",
    "k_x",
    "p0",
    "mu_s",
    "mu_d",
    "k_t",
    "e_t",
    "nu_t",
    "t_t",
    "ei_lat",
    "gj",
    "k_y",
    "k_theta",
    "k_y_tread",
];

/// The unit of each key in [`KEYS`], for tables and docs.
pub const UNITS: [&str; KEY_COUNT] = [
    "m", "m", "N m^2", "m", "kg/m", "N/m^2", "N/m^2", "N s/m^2", "N s/m^2", "N/m", "Pa", "-", "-",
    "N/m^2", "Pa", "-", "m", "N m^2", "N m^2", "N/m^2", "N", "N/m^2",
];

/// The keys a tire may leave out (a file written before they existed, a C struct with them
/// zero), each with the value it then takes: the presets' tread ([`crate::config`]) and
/// the out-of-plane keys derived from the in-plane ones
/// ([`crate::config::LATERAL_DERIVED`]). Every other key is required.
pub const DEFAULTS: [(&str, f64); 9] = [
    ("k_t", crate::config::TREAD_FROM_LAYER),
    ("e_t", crate::config::TREAD_MODULUS_PA),
    ("nu_t", crate::config::TREAD_POISSON),
    ("t_t", crate::config::TREAD_THICKNESS_M),
    ("ei_lat", crate::config::LATERAL_DERIVED),
    ("gj", crate::config::LATERAL_DERIVED),
    ("k_y", crate::config::LATERAL_DERIVED),
    ("k_theta", crate::config::LATERAL_DERIVED),
    ("k_y_tread", crate::config::LATERAL_DERIVED),
];

/// The out-of-plane keys ([`crate::ring::lateral`]), the last five of [`KEYS`].
pub const LATERAL_KEYS: [&str; 5] = ["ei_lat", "gj", "k_y", "k_theta", "k_y_tread"];

/// The value a key left out takes ([`DEFAULTS`]), if it may be left out.
pub fn default_of(key: &str) -> Option<f64> {
    DEFAULTS.iter().find(|(k, _)| *k == key).map(|(_, v)| *v)
}

/// The keys of [`KEYS`] a tire source left out (`given(key)` false), split by the one rule of
/// left-out keys that TOML files and Python's `Params` share: those with a default
/// ([`default_of`]) and those without, which the source must give.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct LeftOut {
    /// Left out, with a default: [`Params::apply_defaults`] sets them.
    pub defaulted: alloc::vec::Vec<&'static str>,
    /// Left out, without a default: the source is incomplete.
    pub required: alloc::vec::Vec<&'static str>,
}

/// Splits the keys a source left out ([`LeftOut`]).
pub fn left_out(given: impl Fn(&str) -> bool) -> LeftOut {
    let mut out = LeftOut::default();
    for key in KEYS.iter().copied().filter(|k| !given(k)) {
        if default_of(key).is_some() {
            out.defaulted.push(key);
        } else {
            out.required.push(key);
        }
    }
    out
}

impl Preset {
    /// All presets.
    pub const ALL: [Preset; 3] = [Preset::Table2, Preset::Int1, Preset::Int2];

    /// The preset's name as used on the command line: `table2`, `int1`, `int2`.
    pub fn name(self) -> &'static str {
        match self {
            Preset::Table2 => "table2",
            Preset::Int1 => "int1",
            Preset::Int2 => "int2",
        }
    }

    /// A one-line description with the source table.
    pub fn description(self) -> &'static str {
        match self {
            Preset::Table2 => "Table 2 of the paper: simulation parameters of section 3, 1.2 bar",
            Preset::Int1 => "Table 3 of the paper: INT1 strain-gauge tire, 1 bar",
            Preset::Int2 => "Table 4 of the paper: INT2 laser-sensor tire, 2.6 bar",
        }
    }

    /// Looks a preset up by name (case-insensitive).
    pub fn from_name(name: &str) -> Result<Preset> {
        Preset::ALL
            .into_iter()
            .find(|p| p.name().eq_ignore_ascii_case(name))
            .ok_or_else(|| Error::UnknownPreset {
                name: name.to_string(),
            })
    }

    /// The preset's parameters. Its out-of-plane keys are
    /// [`crate::config::LATERAL_DERIVED`]: derived from the tables' keys where they are used
    /// ([`Params::lateral_defaults`]; the tables have none), so a changed `ei`, `k_w`, ...
    /// carries them along.
    pub fn params(self) -> Params {
        self.paper_params()
    }

    /// The foundation damping of the preset's documented damped option \[N s/m²\], for
    /// `c_w = c_v` (the tables' own `c_w = c_v = 0` make the deformation independent of
    /// speed): the value that gives the unilateral contact on the preset's tread a
    /// rolling-resistance coefficient of 0.010, a passenger car's, at 80 km/h (the speed of
    /// ISO 28580) and the preset's reference load (table2 and int2 3000 N, int1 1500 N).
    /// Viscous damping makes the coefficient grow with speed, about linearly (0.0025 at
    /// 20 km/h, 0.015 at 120 km/h), where a real tread's hysteresis depends little on it;
    /// BENCHMARKS.md has the table (`cargo run --release -p flexring --example
    /// rolling_resistance`).
    pub fn rolling_damping(self) -> f64 {
        match self {
            Preset::Table2 => 343.8,
            Preset::Int1 => 283.2,
            Preset::Int2 => 609.5,
        }
    }

    /// The preset with its documented damping ([`Preset::rolling_damping`]).
    pub fn damped_params(self) -> Params {
        let mut p = self.params();
        p.c_w = self.rolling_damping();
        p.c_v = self.rolling_damping();
        p
    }

    /// The tables' values, with the friction coefficients and the tread layer.
    fn paper_params(self) -> Params {
        const MU_S: f64 = 1.0;
        const MU_D: f64 = 0.8;
        match self {
            Preset::Table2 => Params {
                b: 0.14,
                h: 0.01,
                ei: 2.0,
                radius: 0.3,
                rho_a: 3.15,
                k_w: 6.3e5,
                k_v: 1.9e5,
                c_w: 0.0,
                c_v: 0.0,
                k_x: 5.43e5,
                p0: 1.2e5,
                mu_s: MU_S,
                mu_d: MU_D,
                k_t: crate::config::TREAD_FROM_LAYER,
                e_t: crate::config::TREAD_MODULUS_PA,
                nu_t: crate::config::TREAD_POISSON,
                t_t: crate::config::TREAD_THICKNESS_M,
                ei_lat: crate::config::LATERAL_DERIVED,
                gj: crate::config::LATERAL_DERIVED,
                k_y: crate::config::LATERAL_DERIVED,
                k_theta: crate::config::LATERAL_DERIVED,
                k_y_tread: crate::config::LATERAL_DERIVED,
            },
            Preset::Int1 => Params {
                b: 0.175,
                h: 0.002,
                ei: 0.03,
                radius: 0.23,
                rho_a: 2000.0 * 0.175 * 0.002,
                k_w: 5e5,
                k_v: 1e5,
                c_w: 0.0,
                c_v: 0.0,
                k_x: 5.43e5,
                p0: 1.0e5,
                mu_s: MU_S,
                mu_d: MU_D,
                k_t: crate::config::TREAD_FROM_LAYER,
                e_t: crate::config::TREAD_MODULUS_PA,
                nu_t: crate::config::TREAD_POISSON,
                t_t: crate::config::TREAD_THICKNESS_M,
                ei_lat: crate::config::LATERAL_DERIVED,
                gj: crate::config::LATERAL_DERIVED,
                k_y: crate::config::LATERAL_DERIVED,
                k_theta: crate::config::LATERAL_DERIVED,
                k_y_tread: crate::config::LATERAL_DERIVED,
            },
            Preset::Int2 => Params {
                b: 0.16,
                h: 0.001,
                ei: 1.41,
                radius: 0.285,
                rho_a: 2280.0 * 0.16 * 0.001,
                k_w: 4.88e5,
                k_v: 3.20e5,
                c_w: 0.0,
                c_v: 0.0,
                k_x: 7.2e5,
                p0: 2.6e5,
                mu_s: MU_S,
                mu_d: MU_D,
                k_t: crate::config::TREAD_FROM_LAYER,
                e_t: crate::config::TREAD_MODULUS_PA,
                nu_t: crate::config::TREAD_POISSON,
                t_t: crate::config::TREAD_THICKNESS_M,
                ei_lat: crate::config::LATERAL_DERIVED,
                gj: crate::config::LATERAL_DERIVED,
                k_y: crate::config::LATERAL_DERIVED,
                k_theta: crate::config::LATERAL_DERIVED,
                k_y_tread: crate::config::LATERAL_DERIVED,
            },
        }
    }
}

/// The rules of one key alone (`Params::validate` adds those between keys): finite (`k_t`
/// may be `inf`), positive where the key must be, never negative. Each interface checks a
/// value by this when it is set, and the whole set by [`Params::validate`] when it is used,
/// so that keys may be set in any order.
pub fn check_value(name: &str, value: f64) -> Result<()> {
    let Some(name) = KEYS.iter().copied().find(|k| *k == name) else {
        return Err(Error::UnknownKey {
            key: name.to_string(),
            known: &KEYS,
        });
    };
    // The tread may be rigid: k_t = +inf.
    let rigid = name == "k_t" && value == f64::INFINITY;
    if !value.is_finite() && !rigid {
        return Err(Error::InvalidParameter {
            name,
            value,
            reason: if name == "k_t" {
                "must be a positive number, inf for a rigid tread, or 0 for the tread layer"
            } else {
                "must be a finite number"
            },
        });
    }
    let positive = matches!(
        name,
        "b" | "h"
            | "ei"
            | "radius"
            | "rho_a"
            | "k_w"
            | "k_v"
            | "k_x"
            | "mu_s"
            | "e_t"
            | "nu_t"
            | "t_t"
    );
    if positive && value <= 0.0 {
        return Err(Error::InvalidParameter {
            name,
            value,
            reason: "must be positive",
        });
    }
    if !positive && value < 0.0 {
        return Err(Error::InvalidParameter {
            name,
            value,
            reason: "must not be negative",
        });
    }
    Ok(())
}

impl Default for Params {
    /// Table 2, the paper's simulation set.
    fn default() -> Self {
        Preset::Table2.params()
    }
}

impl Params {
    /// Sets each of `keys` to its default ([`default_of`]; a key without one is left as it
    /// is): the keys a source left out ([`left_out`]).
    pub fn apply_defaults(&mut self, keys: &[&str]) -> Result<()> {
        for key in keys {
            if let Some(v) = default_of(key) {
                self.set(key, v)?;
            }
        }
        Ok(())
    }

    /// The parameters of a preset.
    pub fn preset(preset: Preset) -> Params {
        preset.params()
    }

    /// The value of a key (see [`KEYS`]).
    pub fn get(&self, key: &str) -> Result<f64> {
        Ok(self.values()[Self::index_of(key)?].1)
    }

    /// Sets a key (see [`KEYS`]) to a value. The value is checked by [`Params::validate`]
    /// when the parameters are used, not here, so that several keys can change together.
    pub fn set(&mut self, key: &str, value: f64) -> Result<()> {
        *self.slot_mut(key)? = value;
        Ok(())
    }

    /// All keys with their values, in the order of [`KEYS`].
    pub fn values(&self) -> [(&'static str, f64); KEY_COUNT] {
        let v = [
            self.b,
            self.h,
            self.ei,
            self.radius,
            self.rho_a,
            self.k_w,
            self.k_v,
            self.c_w,
            self.c_v,
            self.k_x,
            self.p0,
            self.mu_s,
            self.mu_d,
            self.k_t,
            self.e_t,
            self.nu_t,
            self.t_t,
            self.ei_lat,
            self.gj,
            self.k_y,
            self.k_theta,
            self.k_y_tread,
        ];
        core::array::from_fn(|i| (KEYS[i], v[i]))
    }

    fn slot_mut(&mut self, key: &str) -> Result<&mut f64> {
        Ok(match Self::index_of(key)? {
            0 => &mut self.b,
            1 => &mut self.h,
            2 => &mut self.ei,
            3 => &mut self.radius,
            4 => &mut self.rho_a,
            5 => &mut self.k_w,
            6 => &mut self.k_v,
            7 => &mut self.c_w,
            8 => &mut self.c_v,
            9 => &mut self.k_x,
            10 => &mut self.p0,
            11 => &mut self.mu_s,
            12 => &mut self.mu_d,
            13 => &mut self.k_t,
            14 => &mut self.e_t,
            15 => &mut self.nu_t,
            16 => &mut self.t_t,
            17 => &mut self.ei_lat,
            18 => &mut self.gj,
            19 => &mut self.k_y,
            20 => &mut self.k_theta,
            _ => &mut self.k_y_tread,
        })
    }

    fn index_of(key: &str) -> Result<usize> {
        KEYS.iter()
            .position(|k| *k == key)
            .ok_or_else(|| Error::UnknownKey {
                key: key.to_string(),
                known: &KEYS,
            })
    }

    /// The out-of-plane keys' defaults, derived from the in-plane ones (not measured: fit
    /// them to lateral records where there are some), in the order of [`LATERAL_KEYS`]:
    ///
    /// ```text
    /// ei_lat    = ei (b/h)²        the in-plane section's material, bent across its width
    /// gj        = 2 ei / (1 + ν)   a thin rectangle (J = b h³/3, G = E/2(1+ν)), ν = 0.3
    /// k_y       = 0.5 k_w          a passenger tire's lateral/vertical stiffness ratio
    /// k_theta   = k_w b²/4         the radial foundation at the belt's edges ±b/2
    /// k_y_tread = G_t b / t_t      the tread layer in shear, G_t = e_t / 2(1 + nu_t)
    /// ```
    ///
    /// The tread's own shear stiffness, not eq. (10)'s `k_x/R` (an isotropic brush): the
    /// paper's `k_x` was identified with its parabola's long patch and is some 13 times
    /// softer (1.81·10⁶ against 2.41·10⁷ N/m² on table2), which would put the cornering
    /// stiffness on the short unilateral patch far below a passenger tire's.
    ///
    /// With [`crate::config::BELT_POISSON`] and [`crate::config::LATERAL_FOUNDATION_SHARE`].
    /// What the presets (whose out-of-plane keys are 0) use; for table2 392 N m²,
    /// 3.08 N m², 3.15·10⁵ N/m², 3087 N, 2.41·10⁷ N/m².
    pub fn lateral_defaults(&self) -> [f64; 5] {
        let width_over_thickness = self.b / self.h;
        [
            self.ei * width_over_thickness * width_over_thickness,
            2.0 * self.ei / (1.0 + crate::config::BELT_POISSON),
            crate::config::LATERAL_FOUNDATION_SHARE * self.k_w,
            self.k_w * self.b * self.b / 4.0,
            self.e_t * self.b / (2.0 * (1.0 + self.nu_t) * self.t_t),
        ]
    }

    /// Checks that every value is finite and physically possible.
    ///
    /// Rules: `b, h, ei, radius, rho_a, k_w, k_v, k_x, mu_s, e_t, nu_t, t_t` > 0;
    /// `ei_lat, gj, k_y, k_theta, k_y_tread` > 0 or 0 (derived);
    /// `k_t` > 0, `inf` (a rigid Winkler tread) or 0 (no Winkler tread: the layer);
    /// `h < radius` (a thin ring); `nu_t < 0.5`;
    /// `c_w, c_v, p0` ≥ 0; `0 ≤ mu_d ≤ mu_s` (sliding friction cannot exceed static
    /// friction). The error names the first offending key.
    pub fn validate(&self) -> Result<()> {
        for (name, value) in self.values() {
            check_value(name, value)?;
        }
        let cross = [
            (
                self.h >= self.radius,
                "h",
                self.h,
                "ring thickness must be smaller than its radius (thin ring)",
            ),
            (
                self.mu_d > self.mu_s,
                "mu_d",
                self.mu_d,
                "dynamic friction must not exceed static friction mu_s",
            ),
            (
                self.nu_t >= 0.5,
                "nu_t",
                self.nu_t,
                "Poisson's ratio of the tread must be below 0.5",
            ),
        ];
        for (bad, name, value, reason) in cross {
            if bad {
                return Err(Error::InvalidParameter {
                    name,
                    value,
                    reason,
                });
            }
        }
        Ok(())
    }

    /// The tread of the unilateral contact: a Winkler bed where `k_t` is given (> 0), else
    /// the elastic layer.
    pub fn tread(&self) -> Tread {
        if self.k_t == crate::config::TREAD_FROM_LAYER {
            Tread::Layer {
                e_t: self.e_t,
                nu_t: self.nu_t,
                t_t: self.t_t,
            }
        } else {
            Tread::Winkler(self.k_t)
        }
    }

    /// The Winkler stiffness of the tread layer taken as independent springs, `e_t·b/t_t`
    /// \[N/m²\]: the value the presets' `k_t` had before the layer model.
    pub fn layer_winkler_equivalent(&self) -> f64 {
        self.e_t * self.b / self.t_t
    }

    /// This tire with the tread model `kind` (`--tread` of the CLI, `Params.with_tread` in
    /// Python): the layer sets `k_t` to [`crate::config::TREAD_FROM_LAYER`]; Winkler keeps a
    /// `k_t` already given and otherwise takes the layer's [`Self::layer_winkler_equivalent`].
    pub fn with_tread(mut self, kind: TreadKind) -> Params {
        self.k_t = match (kind, self.tread()) {
            (TreadKind::Layer, _) => crate::config::TREAD_FROM_LAYER,
            (TreadKind::Winkler, Tread::Winkler(k_t)) => k_t,
            (TreadKind::Winkler, Tread::Layer { .. }) => self.layer_winkler_equivalent(),
        };
        self
    }

    /// Checks a sensor offset y \[m\] (from the mid-surface, outward) on this ring: finite and
    /// `|y| < R`. Returns y.
    pub fn check_sensor_offset(&self, y: f64) -> Result<f64> {
        if !y.is_finite() || y.abs() >= self.radius {
            return Err(Error::InvalidInput {
                name: "sensor_offset_m",
                value: y,
                reason: "sensor offset must be finite and smaller than the radius in magnitude",
            });
        }
        Ok(y)
    }

    /// Checks a lateral sensor offset \[m\] (across the width from the centreline, ISO y:
    /// positive to the left): finite and on the belt, `|y_lat| ≤ b/2`. Returns it.
    pub fn check_sensor_offset_lat(&self, y_lat: f64) -> Result<f64> {
        if !y_lat.is_finite() || y_lat.abs() > 0.5 * self.b {
            return Err(Error::InvalidInput {
                name: "sensor_offset_lat_m",
                value: y_lat,
                reason: "a lateral sensor offset must be finite and on the belt: |y| <= b/2",
            });
        }
        Ok(y_lat)
    }

    /// The default sensor offset: the inner liner, `y = −h/2` \[m\].
    pub fn inner_liner_offset(&self) -> f64 {
        -self.h / 2.0
    }

    /// Whether the foundation has no damping (`c_w = c_v = 0`, as every preset): the steady
    /// response then does not depend on the rolling speed ([`crate::config::UNDAMPED_NOTE`]).
    pub fn is_undamped(&self) -> bool {
        self.c_w == 0.0 && self.c_v == 0.0
    }
}
