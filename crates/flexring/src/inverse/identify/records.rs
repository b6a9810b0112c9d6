//! The helpers of a sensor record's fit: its load case, the slip of a measured force, its
//! starting angular offset, and its checks.

use super::{Record, invalid};
use crate::contact::PatchSpec;
use crate::{Error, LoadCase, LoadModel, Model, Params, Result};

/// The load case of a record: the patch half-angle `phi_r` for the paper's models, none (the
/// solve finds it) for the unilateral contact.
pub(super) fn load_case(load: LoadModel, fz_n: f64, slip: f64, phi_r: f64) -> LoadCase {
    LoadCase {
        fz_n,
        slip,
        load,
        patch: if load == LoadModel::Unilateral {
            PatchSpec::Geometric
        } else {
            PatchSpec::HalfAngle(phi_r)
        },
    }
}

/// The slip whose brush force is `fx` \[N\] on the patch `phi_r`
/// ([`crate::brush::slip_for_force`], each force a solve).
pub(super) fn slip_for_force(
    model: &mut Model,
    load: LoadModel,
    fz: f64,
    fx: f64,
    phi_r: f64,
) -> Result<f64> {
    crate::brush::slip_for_force(
        &mut |s| model.solve(&load_case(load, fz, s, phi_r)).map(|x| x.fx_n),
        fx,
    )
}

/// The offset that puts the record's patch passage (strain peak, deepest w, a_r dip) at
/// φ = 0: `−Ω t_peak` for a time record (Ω = V/R with the start radius), 0 for angles.
pub(super) fn initial_offset(r: &Record, radius: f64) -> f64 {
    if !r.x_is_time {
        return 0.0;
    }
    let sign = r.sensor.patch_sign();
    let mut best = 0;
    for i in 0..r.y.len() {
        if sign * r.y[i] > sign * r.y[best] {
            best = i;
        }
    }
    -(crate::kmh_to_mps(r.speed_kmh) / radius) * r.x[best]
}

pub(super) fn check_record(r: &Record, base: &Params) -> Result<()> {
    if r.x.len() != r.y.len() {
        return Err(Error::BufferLength {
            name: "record samples",
            expected: r.x.len(),
            got: r.y.len(),
        });
    }
    if r.y.len() < 8 {
        return Err(invalid(
            "samples",
            r.y.len() as f64,
            "a record needs at least 8 samples",
        ));
    }
    if !r.fz_n.is_finite() || r.fz_n <= 0.0 {
        return Err(invalid(
            "fz_n",
            r.fz_n,
            "vertical load must be finite and positive",
        ));
    }
    if !r.speed_kmh.is_finite() || r.speed_kmh < 0.0 {
        return Err(invalid(
            "speed_kmh",
            r.speed_kmh,
            "speed must be finite and not negative",
        ));
    }
    if r.x_is_time && r.speed_kmh <= 0.0 {
        return Err(invalid(
            "speed_kmh",
            r.speed_kmh,
            "a record against time needs a positive speed",
        ));
    }
    if let Some(y) = r.sensor_offset_m {
        base.check_sensor_offset(y)?;
    }
    if let Some(bad) = r.x.iter().chain(&r.y).find(|v| !v.is_finite()) {
        return Err(invalid(
            "samples",
            *bad,
            "a record holds a non-finite value",
        ));
    }
    if let Some(w) = r.x.windows(2).find(|w| w[1] <= w[0]) {
        return Err(invalid(
            "samples",
            w[1],
            "record abscissae must increase strictly",
        ));
    }
    Ok(())
}
