//! The model: create it for a tire, speed and modes, solve load cases and evaluate the
//! response into caller buffers; the load case and the summary of a solve.

use crate::error::{FlexringStatus, guard, invalid, non_null};
use crate::modes::resolve_modes;
use crate::params::{FlexringParams, flexring_params_preset};
use flexring::{LoadCase, LoadModel, Model, ModelConfig, Params, PatchSpec};
use std::ffi::c_char;

/// Contact load models of `FlexringLoadCase::load` (the JSON key `load`): the codes of
/// `flexring::LoadModel::code`, 0 the default, so that a zero-initialised case is the
/// default.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FlexringLoadModel {
    /// The default: the pressure of a patch that sits on the road through its tread; the
    /// patch is found (give `patch_half_angle_rad` = 0).
    Unilateral = 0,
    /// The paper's model: the parabolic pressure and brush stress (eqs. 8-14).
    Distributed = 1,
    /// A concentrated force at the patch centre (eq. 3).
    Concentrated = 2,
}

/// How the patch of a solve was set (`FlexringSummary::patch_rule`, the JSON key
/// `patch_rule`).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FlexringPatchRule {
    /// The self-consistent geometric rule.
    Geometric = 0,
    /// A given half-angle.
    HalfAngle = 1,
    /// A given contact length.
    Length = 2,
    /// Found by the unilateral contact.
    Contact = 3,
}

/// One load case. The fields are the JSON keys of a load case.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FlexringLoadCase {
    /// Vertical load Fz \[N\] > 0.
    pub fz_n: f64,
    /// Slip ratio, SAE/ISO sign (traction positive), in \[-1, 1\].
    pub slip: f64,
    /// A `FlexringLoadModel` value (0, the default: the unilateral contact, or the paper's
    /// parabola when a patch is given); any other value is refused.
    pub load: i32,
    /// Patch half-angle \[rad\]; 0 selects the self-consistent geometric patch.
    pub patch_half_angle_rad: f64,
}

/// What a solve reports: the `summary` of `flexring simulate --format json`, field by field.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct FlexringSummary {
    /// Requested Fz \[N\].
    pub fz_n: f64,
    /// Vertical resultant of the applied loads \[N\].
    pub fz_integrated_n: f64,
    /// Longitudinal force \[N\], positive forward.
    pub fx_n: f64,
    /// Slip ratio.
    pub slip: f64,
    /// Patch half-angle \[rad\].
    pub patch_half_angle_rad: f64,
    /// Leading edge of the patch \[rad\].
    pub patch_lead_rad: f64,
    /// Trailing edge of the patch \[rad\].
    pub patch_trail_rad: f64,
    /// Contact length \[m\].
    pub contact_length_m: f64,
    /// Rim lowering -w(0) \[m\].
    pub rim_lowering_m: f64,
    /// Iterations of the geometric patch solve.
    pub patch_iterations: u32,
    /// Highest mode number.
    pub modes: u32,
    /// Load steps (1 for the concentrated model).
    pub load_steps: u32,
    /// Rolling speed \[km/h\].
    pub speed_kmh: f64,
    /// The load model, a `FlexringLoadModel` value.
    pub load: i32,
    /// How the patch was set, a `FlexringPatchRule` value.
    pub patch_rule: i32,
    /// The centre of the road's pressure along the road \[m\], positive forward.
    pub pressure_centre_m: f64,
    /// The rolling-resistance moment `Fz·x_c` \[N m\].
    pub my_nm: f64,
    /// The rolling-resistance coefficient `M_y/(Fz R_l)`.
    pub rolling_resistance: f64,
}

/// A model: modal basis and buffers for one parameter set, speed and number of modes.
pub struct FlexringModel {
    pub(crate) model: Model,
    /// The last successful solve's summary (the lateral brush runs on it).
    pub(crate) last: Option<flexring::Summary>,
}

pub(crate) fn case_of(c: &FlexringLoadCase) -> Result<LoadCase, (FlexringStatus, String)> {
    let load = LoadModel::try_from(c.load).map_err(|_| {
        (
            FlexringStatus::InvalidArgument,
            format!(
                "load {} is none of FLEXRING_LOAD_MODEL_* ({})",
                c.load,
                LoadModel::CODES
            ),
        )
    })?;
    let patch = if c.patch_half_angle_rad == 0.0 {
        PatchSpec::Geometric
    } else {
        PatchSpec::HalfAngle(c.patch_half_angle_rad)
    };
    // Code 0 is the default: the unilateral contact, or the paper's parabola when a patch is
    // given (LoadModel::of_case, as every interface).
    let given = (load != LoadModel::DEFAULT).then_some(load);
    Ok(LoadCase {
        fz_n: c.fz_n,
        slip: c.slip,
        load: LoadModel::of_case(given, patch),
        patch,
    })
}

pub(crate) fn summary_of(s: &flexring::Summary) -> FlexringSummary {
    FlexringSummary {
        fz_n: s.fz_n,
        fz_integrated_n: s.fz_integrated_n,
        fx_n: s.fx_n,
        slip: s.slip,
        patch_half_angle_rad: s.patch_half_angle_rad,
        patch_lead_rad: s.patch_lead_rad,
        patch_trail_rad: s.patch_trail_rad,
        contact_length_m: s.contact_length_m,
        rim_lowering_m: s.rim_lowering_m,
        patch_iterations: s.patch_iterations as u32,
        modes: s.modes as u32,
        load_steps: s.load_steps as u32,
        speed_kmh: s.speed_kmh,
        load: s.load.code(),
        patch_rule: match s.patch_rule {
            flexring::PatchRule::Geometric => FlexringPatchRule::Geometric as i32,
            flexring::PatchRule::HalfAngle => FlexringPatchRule::HalfAngle as i32,
            flexring::PatchRule::Length => FlexringPatchRule::Length as i32,
            flexring::PatchRule::Contact => FlexringPatchRule::Contact as i32,
        },
        pressure_centre_m: s.pressure_centre_m,
        my_nm: s.my_nm,
        rolling_resistance: s.rolling_resistance,
    }
}

/// Creates a model for `params`, rolling speed `speed_kmh` \[km/h\], modes 0..=`modes` and
/// `load_steps` load steps; `modes` = 0 takes the converged rule of `flexring_converged_modes`,
/// `load_steps` = 0 the steps for the modes. Free it with `flexring_model_free`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn flexring_model_new(
    params: *const FlexringParams,
    speed_kmh: f64,
    modes: u32,
    load_steps: u32,
    out: *mut *mut FlexringModel,
) -> FlexringStatus {
    guard(|| {
        non_null(params, "params")?;
        non_null(out, "out")?;
        // SAFETY: checked non-null.
        let p: Params = unsafe { *params }.into();
        let modes = resolve_modes(&p, modes);
        let load_steps = match load_steps {
            0 => flexring::modes::load_steps_for(modes),
            n => n as usize,
        };
        let mut model = Model::new(
            &p,
            ModelConfig {
                speed_kmh,
                modes,
                load_steps,
            },
        )
        .map_err(invalid)?;
        // The default load model's solver, made here so that no solve allocates.
        model.prepare_unilateral().map_err(invalid)?;
        // SAFETY: checked non-null.
        unsafe { *out = Box::into_raw(Box::new(FlexringModel { model, last: None })) };
        Ok(())
    })
}

/// `flexring_model_new` with a preset's parameters.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn flexring_model_new_preset(
    name: *const c_char,
    speed_kmh: f64,
    modes: u32,
    load_steps: u32,
    out: *mut *mut FlexringModel,
) -> FlexringStatus {
    let mut p = FlexringParams::from(Params::default());
    // SAFETY: forwarded pointers; `p` is a local.
    let s = unsafe { flexring_params_preset(name, &mut p) };
    if s != FlexringStatus::Ok {
        return s;
    }
    // SAFETY: `p` is a valid local; `out` is forwarded.
    unsafe { flexring_model_new(&p, speed_kmh, modes, load_steps, out) }
}

/// Frees a model (NULL is ignored). Freeing it twice, or using it after, is undefined
/// behaviour.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn flexring_model_free(model: *mut FlexringModel) {
    if !model.is_null() {
        // SAFETY: made by Box::into_raw in flexring_model_new.
        drop(unsafe { Box::from_raw(model) });
    }
}

/// Solves a load case; the response is kept in the model. `out` may be NULL.
/// Allocation-free.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn flexring_solve(
    model: *mut FlexringModel,
    case: *const FlexringLoadCase,
    out: *mut FlexringSummary,
) -> FlexringStatus {
    guard(|| {
        non_null(model, "model")?;
        non_null(case, "case")?;
        // SAFETY: checked non-null; the caller owns both.
        let (fm, c) = unsafe { (&mut *model, &*case) };
        fm.last = None;
        let s = fm.model.solve(&case_of(c)?).map_err(invalid)?;
        fm.last = Some(s);
        if !out.is_null() {
            // SAFETY: checked non-null.
            unsafe { *out = summary_of(&s) };
        }
        Ok(())
    })
}

/// Evaluates the last solve's w \[m\], v \[m\] and strain \[-\] (at offset `y` \[m\] from the
/// mid-surface, outward) at `n` angles `phi` \[rad\] into the caller's buffers of length `n`.
/// Allocation-free. Before any successful solve: `FLEXRING_STATUS_INVALID_ARGUMENT` (there is
/// no response to evaluate).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn flexring_evaluate(
    model: *const FlexringModel,
    phi: *const f64,
    n: usize,
    y: f64,
    w: *mut f64,
    v: *mut f64,
    strain: *mut f64,
) -> FlexringStatus {
    guard(|| {
        non_null(model, "model")?;
        non_null(phi, "phi")?;
        for (p, name) in [(w, "w"), (v, "v"), (strain, "strain")] {
            non_null(p, name)?;
        }
        // SAFETY: checked non-null; the caller guarantees n elements each.
        let (m, phi, w, v, e) = unsafe {
            (
                &(*model).model,
                std::slice::from_raw_parts(phi, n),
                std::slice::from_raw_parts_mut(w, n),
                std::slice::from_raw_parts_mut(v, n),
                std::slice::from_raw_parts_mut(strain, n),
            )
        };
        if !m.has_solved() {
            return Err(invalid(flexring::Error::InvalidChoice {
                name: "model",
                reason: "no load case has been solved yet: call flexring_solve first",
            }));
        }
        m.response().evaluate(phi, y, w, v, e).map_err(invalid)
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::error::message;
    use std::ptr;

    #[test]
    fn reference_case_through_the_abi() {
        let mut m = ptr::null_mut();
        let name = c"table2";
        unsafe {
            assert_eq!(
                flexring_model_new_preset(name.as_ptr(), 0.0, 30, 100, &mut m),
                FlexringStatus::Ok
            );
            let case = FlexringLoadCase {
                fz_n: 3000.0,
                slip: 0.0,
                load: FlexringLoadModel::Distributed as i32,
                patch_half_angle_rad: 0.0,
            };
            let mut s = FlexringSummary::default();
            assert_eq!(flexring_solve(m, &case, &mut s), FlexringStatus::Ok);
            assert!((s.patch_half_angle_rad - 0.3173).abs() < 1e-4);
            let phi = [0.0, 0.5];
            let (mut w, mut v, mut e) = ([0.0; 2], [0.0; 2], [0.0; 2]);
            assert_eq!(
                flexring_evaluate(
                    m,
                    phi.as_ptr(),
                    2,
                    -0.005,
                    w.as_mut_ptr(),
                    v.as_mut_ptr(),
                    e.as_mut_ptr()
                ),
                FlexringStatus::Ok
            );
            assert!((w[0] + s.rim_lowering_m).abs() < 1e-15);
            assert!(e[0] > 0.0);
            flexring_model_free(m);
        }
        assert_eq!(message(), "");
    }

    /// #24, item 22: no zeros with OK before a solve, no mode count for invalid parameters,
    /// preset names in any case (as the CLI and the FMU take them).
    #[test]
    fn what_the_abi_refuses_and_what_it_takes() {
        let mut m = ptr::null_mut();
        unsafe {
            assert_eq!(
                flexring_model_new_preset(c"TABLE2".as_ptr(), 0.0, 30, 100, &mut m),
                FlexringStatus::Ok
            );
            let phi = [0.0];
            let (mut w, mut v, mut e) = ([7.0], [7.0], [7.0]);
            let status = flexring_evaluate(
                m,
                phi.as_ptr(),
                1,
                0.0,
                w.as_mut_ptr(),
                v.as_mut_ptr(),
                e.as_mut_ptr(),
            );
            assert_eq!(status, FlexringStatus::InvalidArgument);
            assert!(
                message().contains("no load case has been solved"),
                "{}",
                message()
            );
            flexring_model_free(m);
            let mut p = FlexringParams::from(Params::default());
            assert_eq!(
                flexring_params_preset(c"Int1".as_ptr(), &mut p),
                FlexringStatus::Ok
            );
            let good = crate::modes::flexring_converged_modes(&p);
            assert_eq!(good, 674);
            p.ei = -1.0;
            assert_eq!(crate::modes::flexring_converged_modes(&p), 0);
            assert!(message().contains("ei"), "{}", message());
            assert_eq!(crate::modes::flexring_converged_modes(ptr::null()), 0);
        }
    }
}
