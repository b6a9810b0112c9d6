//! Tire parameters: `FlexringParams` (the TOML keys, zero tread fields taking their
//! defaults) and the presets.

use crate::error::{FlexringStatus, guard, invalid, non_null};
use flexring::{Params, Preset};
use std::ffi::{CStr, c_char};

/// Tire parameters (Table 1 of the paper), SI units; the fields are the TOML keys. The tread
/// fields `k_t`, `e_t`, `nu_t`, `t_t` may be left zero (a struct initialised with the paper's
/// keys only): `k_t = 0` is no Winkler tread (the tread is the layer), and a zero `e_t`,
/// `nu_t` or `t_t` takes the presets' value (`flexring::params::DEFAULTS`). The out-of-plane
/// fields `ei_lat`, `gj`, `k_y`, `k_theta`, `k_y_tread` may be left zero too: derived from
/// the in-plane fields.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct FlexringParams {
    /// Ring width \[m\].
    pub b: f64,
    /// Ring thickness \[m\].
    pub h: f64,
    /// Bending stiffness \[N m^2\].
    pub ei: f64,
    /// Mean radius \[m\].
    pub radius: f64,
    /// Mass per unit length \[kg/m\].
    pub rho_a: f64,
    /// Radial foundation stiffness \[N/m^2\].
    pub k_w: f64,
    /// Tangential foundation stiffness \[N/m^2\].
    pub k_v: f64,
    /// Radial foundation damping \[N s/m^2\].
    pub c_w: f64,
    /// Tangential foundation damping \[N s/m^2\].
    pub c_v: f64,
    /// Bristle stiffness \[N/m\].
    pub k_x: f64,
    /// Inflation pressure \[Pa\].
    pub p0: f64,
    /// Static friction coefficient.
    pub mu_s: f64,
    /// Dynamic friction coefficient.
    pub mu_d: f64,
    /// Winkler tread stiffness of the unilateral contact \[N/m^2\] (`INFINITY`: a rigid
    /// tread; 0: none, the tread is the layer `e_t`, `nu_t`, `t_t`).
    pub k_t: f64,
    /// Young's modulus of the tread layer \[Pa\] (0: the default, 4 MPa).
    pub e_t: f64,
    /// Poisson's ratio of the tread layer (0: the default, 0.45).
    pub nu_t: f64,
    /// Thickness of the tread layer \[m\] (0: the default, 8 mm).
    pub t_t: f64,
    /// The belt's bending stiffness across its width \[N m^2\] (out of the plane; 0:
    /// derived from the in-plane fields, `Params::lateral_defaults`).
    pub ei_lat: f64,
    /// The belt's torsional stiffness \[N m^2\] (0: derived).
    pub gj: f64,
    /// The lateral foundation stiffness \[N/m^2\] (0: derived).
    pub k_y: f64,
    /// The torsional foundation stiffness \[N\] (0: derived).
    pub k_theta: f64,
    /// The lateral bristle stiffness \[N/m^2\] (0: derived).
    pub k_y_tread: f64,
}

impl From<Params> for FlexringParams {
    fn from(p: Params) -> Self {
        FlexringParams {
            b: p.b,
            h: p.h,
            ei: p.ei,
            radius: p.radius,
            rho_a: p.rho_a,
            k_w: p.k_w,
            k_v: p.k_v,
            c_w: p.c_w,
            c_v: p.c_v,
            k_x: p.k_x,
            p0: p.p0,
            mu_s: p.mu_s,
            mu_d: p.mu_d,
            k_t: p.k_t,
            e_t: p.e_t,
            nu_t: p.nu_t,
            t_t: p.t_t,
            ei_lat: p.ei_lat,
            gj: p.gj,
            k_y: p.k_y,
            k_theta: p.k_theta,
            k_y_tread: p.k_y_tread,
        }
    }
}

impl From<FlexringParams> for Params {
    fn from(p: FlexringParams) -> Self {
        // A zero tread field is one the caller did not set: it takes its default.
        let or_default = |v: f64, key: &str| {
            if v == 0.0 {
                flexring::params::default_of(key).unwrap_or(v)
            } else {
                v
            }
        };
        Params {
            b: p.b,
            h: p.h,
            ei: p.ei,
            radius: p.radius,
            rho_a: p.rho_a,
            k_w: p.k_w,
            k_v: p.k_v,
            c_w: p.c_w,
            c_v: p.c_v,
            k_x: p.k_x,
            p0: p.p0,
            mu_s: p.mu_s,
            mu_d: p.mu_d,
            k_t: p.k_t,
            e_t: or_default(p.e_t, "e_t"),
            nu_t: or_default(p.nu_t, "nu_t"),
            t_t: or_default(p.t_t, "t_t"),
            ei_lat: or_default(p.ei_lat, "ei_lat"),
            gj: or_default(p.gj, "gj"),
            k_y: or_default(p.k_y, "k_y"),
            k_theta: or_default(p.k_theta, "k_theta"),
            k_y_tread: or_default(p.k_y_tread, "k_y_tread"),
        }
    }
}

/// Fills `out` with a preset's parameters: "table2", "int1" or "int2".
#[unsafe(no_mangle)]
pub unsafe extern "C" fn flexring_params_preset(
    name: *const c_char,
    out: *mut FlexringParams,
) -> FlexringStatus {
    guard(|| {
        non_null(name, "name")?;
        non_null(out, "out")?;
        // SAFETY: the caller passes a NUL-terminated string.
        let name = unsafe { CStr::from_ptr(name) }.to_str().map_err(|_| {
            (
                FlexringStatus::InvalidArgument,
                "preset name is not UTF-8".into(),
            )
        })?;
        let p = Preset::from_name(name).map_err(invalid)?;
        // SAFETY: checked non-null; the caller owns the struct.
        unsafe { *out = p.params().into() };
        Ok(())
    })
}
