//! The C ABI of flexring.
//!
//! Create a model once (`flexring_model_new` or `flexring_model_new_preset`), then solve load
//! cases and evaluate the response into caller buffers; plan a sensor once
//! (`flexring_sensor_new`) and sample revolutions into caller buffers. Every call returns a
//! [`FlexringStatus`]; on failure [`flexring_last_error_message`] gives the text (kept in a
//! fixed thread-local buffer of 512 bytes). No successful call allocates after its `*_new`
//! (formatting an error message may), and every body runs under `catch_unwind`, so no panic
//! crosses into C.
//!
//! Units are SI; frames and signs are those of the `flexring` crate.
#![allow(clippy::missing_safety_doc)]

use flexring::sensor::{Sampling, SensorKind, SensorPlan};
use flexring::{LoadCase, LoadModel, Model, ModelConfig, Params, PatchSpec, Preset};
use std::cell::RefCell;
use std::ffi::{CStr, c_char};
use std::fmt::Write as _;
use std::panic::{AssertUnwindSafe, catch_unwind};

/// Status of every call.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FlexringStatus {
    /// Success.
    Ok = 0,
    /// An input is invalid (the message names it).
    InvalidArgument = 1,
    /// A required pointer is NULL.
    NullPointer = 2,
    /// A buffer is shorter than the call needs.
    BufferTooSmall = 3,
    /// An internal error (a caught panic); please report it.
    Internal = 4,
}

/// Tire parameters (Table 1 of the paper), SI units; the fields are the TOML keys. The tread
/// fields `k_t`, `e_t`, `nu_t`, `t_t` may be left zero (a struct initialised with the paper's
/// keys only): `k_t = 0` is no Winkler tread (the tread is the layer), and a zero `e_t`,
/// `nu_t` or `t_t` takes the presets' value (`flexring::params::DEFAULTS`).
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
        }
    }
}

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
    model: Model,
}

/// A sensor plan: sample times, angles and transforms for one sensor and sample rate.
pub struct FlexringSensor {
    plan: SensorPlan,
}

/// Sensor kinds of `flexring_sensor_new`.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FlexringSensorKind {
    /// Strain gauge: one channel, strain \[-\].
    Strain = 0,
    /// Rim laser: one channel, dz \[m\].
    Laser = 1,
    /// Accelerometer: two channels, a_r and a_t \[m/s^2\].
    Accelerometer = 2,
}

const MESSAGE_CAP: usize = 512;

thread_local! {
    static LAST_ERROR: RefCell<[u8; MESSAGE_CAP]> = const { RefCell::new([0; MESSAGE_CAP]) };
}

/// Writes into the fixed buffer, truncating, always leaving a NUL.
struct Fixed<'a> {
    buf: &'a mut [u8; MESSAGE_CAP],
    len: usize,
}

impl std::fmt::Write for Fixed<'_> {
    fn write_str(&mut self, s: &str) -> std::fmt::Result {
        for &b in s.as_bytes() {
            if self.len + 1 >= MESSAGE_CAP {
                break;
            }
            self.buf[self.len] = b;
            self.len += 1;
        }
        Ok(())
    }
}

fn set_error(args: std::fmt::Arguments) {
    LAST_ERROR.with(|e| {
        let mut buf = e.borrow_mut();
        let mut w = Fixed {
            buf: &mut buf,
            len: 0,
        };
        let _ = w.write_fmt(args);
        let end = w.len;
        buf[end] = 0;
    });
}

fn clear_error() {
    LAST_ERROR.with(|e| e.borrow_mut()[0] = 0);
}

/// Runs `f` under `catch_unwind`, turning errors and panics into a status and a message.
fn guard(f: impl FnOnce() -> Result<(), (FlexringStatus, String)>) -> FlexringStatus {
    match catch_unwind(AssertUnwindSafe(f)) {
        Ok(Ok(())) => {
            clear_error();
            FlexringStatus::Ok
        }
        Ok(Err((status, msg))) => {
            set_error(format_args!("{msg}"));
            status
        }
        Err(_) => {
            set_error(format_args!(
                "internal error: a panic was caught at the C boundary"
            ));
            FlexringStatus::Internal
        }
    }
}

fn invalid(e: flexring::Error) -> (FlexringStatus, String) {
    let status = match e {
        flexring::Error::BufferLength { .. } => FlexringStatus::BufferTooSmall,
        _ => FlexringStatus::InvalidArgument,
    };
    (status, e.to_string())
}

/// Rejects a NULL pointer, naming it.
fn non_null<T>(p: *const T, name: &str) -> Result<(), (FlexringStatus, String)> {
    if p.is_null() {
        return Err((FlexringStatus::NullPointer, format!("`{name}` is NULL")));
    }
    Ok(())
}

fn sensor_kind(kind: i32) -> Result<SensorKind, (FlexringStatus, String)> {
    SensorKind::try_from(kind).map_err(|_| {
        (
            FlexringStatus::InvalidArgument,
            format!("sensor kind {kind} is none of FLEXRING_SENSOR_KIND_*"),
        )
    })
}

fn case_of(c: &FlexringLoadCase) -> Result<LoadCase, (FlexringStatus, String)> {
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

fn summary_of(s: &flexring::Summary) -> FlexringSummary {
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

/// The modes of a call: the given number, or the converged rule for 0.
fn resolve_modes(p: &Params, modes: u32) -> usize {
    flexring::modes::resolve_modes(p, modes as usize)
}

/// The number of modes that converges the strain of a tire (`max(120, 8·√(p0·b·R³/EI))`:
/// strain within 0.5 % of a 2000-mode result, peak angles within 2 mrad), the default of
/// every interface; 0 for a NULL `params`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn flexring_converged_modes(params: *const FlexringParams) -> u32 {
    if params.is_null() {
        return 0;
    }
    // SAFETY: checked non-null.
    let p: Params = unsafe { *params }.into();
    flexring::modes::converged_modes(&p).0 as u32
}

/// The text of the last error on this thread (empty after a successful call). The pointer
/// stays valid until the next flexring call on this thread.
#[unsafe(no_mangle)]
pub extern "C" fn flexring_last_error_message() -> *const c_char {
    LAST_ERROR.with(|e| e.as_ptr() as *const c_char)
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
        unsafe { *out = Box::into_raw(Box::new(FlexringModel { model })) };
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
        let (m, c) = unsafe { (&mut (*model).model, &*case) };
        let s = m.solve(&case_of(c)?).map_err(invalid)?;
        if !out.is_null() {
            // SAFETY: checked non-null.
            unsafe { *out = summary_of(&s) };
        }
        Ok(())
    })
}

/// Evaluates the last solve's w \[m\], v \[m\] and strain \[-\] (at offset `y` \[m\] from the
/// mid-surface, outward) at `n` angles `phi` \[rad\] into the caller's buffers of length `n`.
/// Allocation-free.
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
        m.response().evaluate(phi, y, w, v, e).map_err(invalid)
    })
}

/// Plans a sensor: `kind` (a `FlexringSensorKind` value), tire `params`, speed `speed_kmh` \[km/h\] > 0, modes 0..=`modes`
/// (as the model it will sample; 0: the converged rule), sample rate \[Hz\], record length in revolutions, the
/// sensor's fixed-frame angle at t = 0 \[rad\], its offset from the mid-surface \[m\], and
/// gravity (0/1) for the accelerometer.
#[unsafe(no_mangle)]
#[allow(clippy::too_many_arguments)]
pub unsafe extern "C" fn flexring_sensor_new(
    kind: i32,
    params: *const FlexringParams,
    speed_kmh: f64,
    modes: u32,
    sample_rate_hz: f64,
    revolutions: f64,
    mount_angle_rad: f64,
    sensor_offset_m: f64,
    gravity: i32,
    out: *mut *mut FlexringSensor,
) -> FlexringStatus {
    guard(|| {
        non_null(params, "params")?;
        non_null(out, "out")?;
        // SAFETY: checked non-null.
        let p: Params = unsafe { *params }.into();
        let kind = sensor_kind(kind)?;
        let sampling = Sampling {
            sample_rate_hz,
            revolutions,
            mount_angle_rad,
            gravity: gravity != 0,
            sensor_offset_m,
        };
        let plan = SensorPlan::new(&p, speed_kmh, resolve_modes(&p, modes), kind, &sampling)
            .map_err(invalid)?;
        // SAFETY: checked non-null.
        unsafe { *out = Box::into_raw(Box::new(FlexringSensor { plan })) };
        Ok(())
    })
}

/// Number of samples of a sensor plan (0 for NULL).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn flexring_sensor_len(sensor: *const FlexringSensor) -> usize {
    if sensor.is_null() {
        return 0;
    }
    // SAFETY: checked non-null.
    unsafe { (*sensor).plan.len() }
}

/// Solves `case` on `model` and samples the sensor into `ch1` (and, for the accelerometer,
/// the tangential channel into `ch2`), each of `len` ≥ `flexring_sensor_len` doubles; `ch2`
/// may be NULL for the other sensors and `out` may be NULL. Allocation-free.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn flexring_sensor_sample(
    sensor: *mut FlexringSensor,
    model: *mut FlexringModel,
    case: *const FlexringLoadCase,
    ch1: *mut f64,
    ch2: *mut f64,
    len: usize,
    out: *mut FlexringSummary,
) -> FlexringStatus {
    guard(|| {
        non_null(sensor, "sensor")?;
        non_null(model, "model")?;
        non_null(case, "case")?;
        non_null(ch1, "ch1")?;
        // SAFETY: checked non-null.
        let (plan, m, c) = unsafe { (&mut (*sensor).plan, &mut (*model).model, &*case) };
        let n = plan.len();
        if len < n {
            return Err((
                FlexringStatus::BufferTooSmall,
                format!("the sensor records {n} samples, the buffers hold {len}"),
            ));
        }
        let accel = plan.kind() == SensorKind::Accelerometer;
        if accel {
            non_null(ch2, "ch2")?;
        }
        // SAFETY: the caller guarantees `len` ≥ n elements.
        let a = unsafe { std::slice::from_raw_parts_mut(ch1, n) };
        let b: &mut [f64] = if accel {
            // SAFETY: checked non-null, `len` ≥ n elements.
            unsafe { std::slice::from_raw_parts_mut(ch2, n) }
        } else {
            &mut []
        };
        let s = plan.signal(m, &case_of(c)?, a, b).map_err(invalid)?;
        if !out.is_null() {
            // SAFETY: checked non-null.
            unsafe { *out = summary_of(&s) };
        }
        Ok(())
    })
}

/// Frees a sensor plan (NULL is ignored). Freeing it twice, or using it after, is
/// undefined behaviour.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn flexring_sensor_free(sensor: *mut FlexringSensor) {
    if !sensor.is_null() {
        // SAFETY: made by Box::into_raw in flexring_sensor_new.
        drop(unsafe { Box::from_raw(sensor) });
    }
}

/// A real-time estimator (see `flexring::inverse::estimate`).
pub struct FlexringEstimator {
    est: flexring::inverse::estimate::Estimator,
}

/// One revolution's estimate; standard errors are one sigma. The C layout of the core's
/// `Estimate`, field for field (the JSON keys), with the flags as bits.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct FlexringEstimate {
    /// Vertical load \[N\] and its standard error.
    pub fz_n: f64,
    /// Standard error of Fz \[N\].
    pub fz_se_n: f64,
    /// Slip ratio (SAE sign); NaN when the tire slides (the `sliding` flag): the slip is
    /// then not identifiable.
    pub slip: f64,
    /// Standard error of the slip; NaN when sliding.
    pub slip_se: f64,
    /// Longitudinal force \[N\], positive forward.
    pub fx_n: f64,
    /// Standard error of Fx \[N\].
    pub fx_se_n: f64,
    /// Contact length \[m\].
    pub contact_length_m: f64,
    /// Standard error of the contact length \[m\].
    pub contact_length_se_m: f64,
    /// Rim lowering \[m\].
    pub rim_lowering_m: f64,
    /// Standard error of the rim lowering \[m\].
    pub rim_lowering_se_m: f64,
    /// RMS misfit, in the signal's unit.
    pub rms: f64,
    /// Sample noise estimated from the signal, in its unit.
    pub noise: f64,
    /// Angle between the signal's peak and the model's patch centre \[rad\].
    pub offset_rad: f64,
    /// Rolling speed used \[km/h\].
    pub speed_kmh: f64,
    /// Inflation pressure modelled \[Pa\].
    pub p0_pa: f64,
    /// Solver iterations.
    pub iterations: u32,
    /// Bit set of flags; `flexring_flag_name` gives each bit's name, the one that JSON files
    /// and Python list: 1 clipped, 2 no_patch, 4 misfit, 8 not_converged, 16 out_of_range,
    /// 32 sliding; in streams 64 speed_change, 128 glitch, 256 dropout, 512 standstill,
    /// 1024 parse_error.
    pub flags: u32,
}

/// Creates an estimator for `kind` (a `FlexringSensorKind` value) on a tire, comparing
/// `modes` harmonics, with a geometric patch table of `patch_modes` modes (as the model of
/// the signal; 0: the converged rule).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn flexring_estimator_new(
    params: *const FlexringParams,
    kind: i32,
    modes: u32,
    patch_modes: u32,
    out: *mut *mut FlexringEstimator,
) -> FlexringStatus {
    // SAFETY: the caller's guarantees, passed on; no gravity, the tire's pressure only.
    unsafe { flexring_estimator_new_with(params, kind, modes, patch_modes, 0, 0.0, 0.0, out) }
}

/// `flexring_estimator_new` with the options of the CLI's `estimate`: `gravity` non-zero
/// for an accelerometer record with gravity, and `p0_min_pa` < `p0_max_pa` (both > 0) the
/// pressures `flexring_estimator_set_pressure` may set (0 and 0: the tire's only).
#[unsafe(no_mangle)]
#[allow(clippy::too_many_arguments)]
pub unsafe extern "C" fn flexring_estimator_new_with(
    params: *const FlexringParams,
    kind: i32,
    modes: u32,
    patch_modes: u32,
    gravity: i32,
    p0_min_pa: f64,
    p0_max_pa: f64,
    out: *mut *mut FlexringEstimator,
) -> FlexringStatus {
    guard(|| {
        non_null(params, "params")?;
        non_null(out, "out")?;
        let kind = sensor_kind(kind)?;
        // SAFETY: checked non-null.
        let p: Params = unsafe { *params }.into();
        let mut cfg = flexring::inverse::estimate::EstimatorConfig::new(kind);
        cfg.modes = modes as usize;
        cfg.patch_modes = resolve_modes(&p, patch_modes);
        cfg.gravity = gravity != 0;
        if p0_min_pa != 0.0 || p0_max_pa != 0.0 {
            cfg.p0_range_pa = Some([p0_min_pa, p0_max_pa]);
        }
        let est = flexring::inverse::estimate::Estimator::new(&p, 0.0, cfg).map_err(invalid)?;
        // SAFETY: checked non-null.
        unsafe { *out = Box::into_raw(Box::new(FlexringEstimator { est })) };
        Ok(())
    })
}

/// Sets the inflation pressure \[Pa\] of the revolutions estimated next (within the range
/// given to `flexring_estimator_new_with`). Allocation-free.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn flexring_estimator_set_pressure(
    estimator: *mut FlexringEstimator,
    p0_pa: f64,
) -> FlexringStatus {
    guard(|| {
        non_null(estimator, "estimator")?;
        // SAFETY: checked non-null.
        unsafe { &mut (*estimator).est }
            .set_pressure(p0_pa)
            .map_err(invalid)
    })
}

/// Estimates one revolution of `n` samples at `sample_rate_hz`; `speed_kmh` ≤ 0 takes the
/// speed from the revolution's length. Warm-starts from the previous call. Allocation-free.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn flexring_estimate(
    estimator: *mut FlexringEstimator,
    signal: *const f64,
    n: usize,
    sample_rate_hz: f64,
    speed_kmh: f64,
    out: *mut FlexringEstimate,
) -> FlexringStatus {
    guard(|| {
        non_null(estimator, "estimator")?;
        non_null(signal, "signal")?;
        non_null(out, "out")?;
        // SAFETY: checked non-null; the caller guarantees n samples.
        let (e, y) = unsafe { (&mut (*estimator).est, std::slice::from_raw_parts(signal, n)) };
        let speed = (speed_kmh > 0.0).then_some(speed_kmh);
        let r = e.estimate(y, sample_rate_hz, speed).map_err(invalid)?;
        // SAFETY: checked non-null.
        unsafe { *out = c_estimate(&r) };
        Ok(())
    })
}

/// The name of one estimator flag bit (`"clipped"`, `"no_patch"`, `"misfit"`,
/// `"not_converged"`, `"out_of_range"`, `"sliding"`, `"speed_change"`, `"glitch"`, `"dropout"`,
/// `"standstill"`, `"parse_error"`: the names of JSON files and Python), or NULL for a
/// value that is not a single known flag. The string is static.
#[unsafe(no_mangle)]
pub extern "C" fn flexring_flag_name(bit: u32) -> *const c_char {
    flexring::inverse::estimate::flags::c_name(bit).map_or(std::ptr::null(), CStr::as_ptr)
}

/// Frees an estimator (NULL is ignored). Freeing it twice, or using it after, is undefined
/// behaviour.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn flexring_estimator_free(estimator: *mut FlexringEstimator) {
    if !estimator.is_null() {
        // SAFETY: made by Box::into_raw in flexring_estimator_new.
        drop(unsafe { Box::from_raw(estimator) });
    }
}

/// A streaming estimator (see `flexring::inverse::stream`): the one behind `flexring
/// estimate` and Python's `StreamEstimator`, with the same numbers on the same samples.
pub struct FlexringStream {
    stream: flexring::inverse::stream::StreamEstimator,
    /// Revolutions completed but not yet taken by the caller.
    queue: std::collections::VecDeque<FlexringRevolution>,
}

/// One revolution of a stream.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FlexringRevolution {
    /// Its number: 1 for the first.
    pub rev: u64,
    /// Time of its patch passage from the stream's first sample \[s\].
    pub t_s: f64,
    /// Index of its first raw sample from the stream's first.
    pub first_sample: u64,
    /// Raw samples it spans.
    pub samples: u64,
    /// `FLEXRING_STATUS_OK` with an estimate, or why there is none (then `estimate` is all
    /// NaN; `flexring_last_error_message` does not hold the reason: a later call may have
    /// replaced it).
    pub status: FlexringStatus,
    /// The estimate.
    pub estimate: FlexringEstimate,
}

fn c_estimate(r: &flexring::inverse::estimate::Estimate) -> FlexringEstimate {
    FlexringEstimate {
        fz_n: r.fz_n,
        fz_se_n: r.fz_se_n,
        slip: r.slip.unwrap_or(f64::NAN),
        slip_se: r.slip_se.unwrap_or(f64::NAN),
        fx_n: r.fx_n,
        fx_se_n: r.fx_se_n,
        contact_length_m: r.contact_length_m,
        contact_length_se_m: r.contact_length_se_m,
        rim_lowering_m: r.rim_lowering_m,
        rim_lowering_se_m: r.rim_lowering_se_m,
        rms: r.rms,
        noise: r.noise,
        offset_rad: r.offset_rad,
        speed_kmh: r.speed_kmh,
        p0_pa: r.p0_pa,
        iterations: r.iterations as u32,
        flags: r.flags,
    }
}

fn c_revolution(r: flexring::inverse::stream::Revolution) -> FlexringRevolution {
    let (status, estimate) = match &r.estimate {
        Ok(e) => (FlexringStatus::Ok, c_estimate(e)),
        Err(e) => (
            invalid(e.clone()).0,
            FlexringEstimate {
                fz_n: f64::NAN,
                fz_se_n: f64::NAN,
                slip: f64::NAN,
                slip_se: f64::NAN,
                fx_n: f64::NAN,
                fx_se_n: f64::NAN,
                contact_length_m: f64::NAN,
                contact_length_se_m: f64::NAN,
                rim_lowering_m: f64::NAN,
                rim_lowering_se_m: f64::NAN,
                rms: f64::NAN,
                noise: f64::NAN,
                offset_rad: f64::NAN,
                speed_kmh: f64::NAN,
                p0_pa: f64::NAN,
                iterations: 0,
                flags: 0,
            },
        ),
    };
    FlexringRevolution {
        rev: r.rev as u64,
        t_s: r.t_s,
        first_sample: r.first_sample as u64,
        samples: r.samples as u64,
        status,
        estimate,
    }
}

/// Creates a stream for `kind` (a `FlexringSensorKind` value) on a tire, at
/// `sample_rate_hz`: `speed_kmh` > 0 is the known constant speed, ≤ 0 takes each
/// revolution's own from its passages; `modes` harmonics compared (0: 30), a patch table
/// of `patch_modes` modes (0: the converged rule); `gravity` non-zero for an accelerometer
/// record with gravity; `p0_min_pa` < `p0_max_pa` (both > 0) the pressures that
/// `flexring_stream_push_with` may give (patch tables are made over them at set-up; 0 and 0:
/// the tire's pressure only). The lowest speed followed is 10 km/h, the largest acceleration
/// 15 m/s^2 (as the CLI's defaults). Free it with `flexring_stream_free`.
#[unsafe(no_mangle)]
#[allow(clippy::too_many_arguments)]
pub unsafe extern "C" fn flexring_stream_new(
    params: *const FlexringParams,
    kind: i32,
    sample_rate_hz: f64,
    speed_kmh: f64,
    modes: u32,
    patch_modes: u32,
    gravity: i32,
    p0_min_pa: f64,
    p0_max_pa: f64,
    out: *mut *mut FlexringStream,
) -> FlexringStatus {
    guard(|| {
        non_null(params, "params")?;
        non_null(out, "out")?;
        let kind = sensor_kind(kind)?;
        if speed_kmh.is_nan() {
            return Err((
                FlexringStatus::InvalidArgument,
                "invalid input `speed_kmh` = NaN: give a speed > 0, or <= 0 for each revolution's own".into(),
            ));
        }
        // SAFETY: checked non-null.
        let p: Params = unsafe { *params }.into();
        let mut cfg = flexring::inverse::estimate::EstimatorConfig::new(kind);
        if modes > 0 {
            cfg.modes = modes as usize;
        }
        cfg.patch_modes = resolve_modes(&p, patch_modes);
        cfg.gravity = gravity != 0;
        if p0_min_pa != 0.0 || p0_max_pa != 0.0 {
            cfg.p0_range_pa = Some([p0_min_pa, p0_max_pa]);
        }
        let mut sc = flexring::inverse::stream::StreamConfig::new(sample_rate_hz);
        sc.speed_kmh = (speed_kmh > 0.0).then_some(speed_kmh);
        let stream =
            flexring::inverse::stream::StreamEstimator::new(&p, cfg, sc).map_err(invalid)?;
        let s = FlexringStream {
            stream,
            queue: std::collections::VecDeque::with_capacity(64),
        };
        // SAFETY: checked non-null.
        unsafe { *out = Box::into_raw(Box::new(s)) };
        Ok(())
    })
}

/// Moves up to `capacity` queued revolutions into `out`, their count into `*written`.
fn drain(
    s: &mut FlexringStream,
    out: *mut FlexringRevolution,
    capacity: usize,
    written: &mut usize,
) {
    *written = 0;
    while *written < capacity {
        let Some(r) = s.queue.pop_front() else { break };
        // SAFETY: the caller guarantees `capacity` elements at `out` (checked non-null).
        unsafe { *out.add(*written) = r };
        *written += 1;
    }
}

/// Pushes `n` samples and writes the revolutions completed so far (up to `capacity`) into
/// `out`, their number into `*written`. Revolutions beyond `capacity` stay queued for the
/// next call (`n` may be 0 to take them): none is lost. `out` may be NULL when `capacity`
/// is 0.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn flexring_stream_push(
    stream: *mut FlexringStream,
    samples: *const f64,
    n: usize,
    out: *mut FlexringRevolution,
    capacity: usize,
    written: *mut usize,
) -> FlexringStatus {
    // SAFETY: the caller's guarantees, passed on; no pressure, no wheel angle.
    unsafe {
        flexring_stream_push_with(
            stream,
            samples,
            std::ptr::null(),
            std::ptr::null(),
            n,
            out,
            capacity,
            written,
        )
    }
}

/// `flexring_stream_push` with, optionally, the inflation pressure \[Pa\] and the wheel
/// angle \[rad\] at each of the `n` samples (each NULL when not known): each revolution is
/// then estimated at its passage's pressure (within the stream's `p0_min_pa..p0_max_pa`;
/// outside, that revolution gets an error status) and takes its angle from the wheel angle.
#[unsafe(no_mangle)]
#[allow(clippy::too_many_arguments)]
pub unsafe extern "C" fn flexring_stream_push_with(
    stream: *mut FlexringStream,
    samples: *const f64,
    p0_pa: *const f64,
    wheel_angle_rad: *const f64,
    n: usize,
    out: *mut FlexringRevolution,
    capacity: usize,
    written: *mut usize,
) -> FlexringStatus {
    guard(|| {
        non_null(stream, "stream")?;
        non_null(written, "written")?;
        if n > 0 {
            non_null(samples, "samples")?;
        }
        if capacity > 0 {
            non_null(out, "out")?;
        }
        // SAFETY: checked non-null; the caller guarantees n values behind each non-NULL.
        let s = unsafe { &mut *stream };
        let slice = |p: *const f64| {
            (!p.is_null() && n > 0).then(|| unsafe { std::slice::from_raw_parts(p, n) })
        };
        if n > 0 {
            let y = unsafe { std::slice::from_raw_parts(samples, n) };
            let queue = &mut s.queue;
            s.stream
                .push_with(y, slice(p0_pa), slice(wheel_angle_rad), &mut |r| {
                    queue.push_back(c_revolution(r))
                })
                .map_err(invalid)?;
        }
        // SAFETY: checked non-null.
        drain(s, out, capacity, unsafe { &mut *written });
        Ok(())
    })
}

/// Ends the stream (the revolutions its last samples complete) and writes the queued
/// revolutions as `flexring_stream_push` does; call it again while `*written ==
/// capacity` to take the rest.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn flexring_stream_finish(
    stream: *mut FlexringStream,
    out: *mut FlexringRevolution,
    capacity: usize,
    written: *mut usize,
) -> FlexringStatus {
    guard(|| {
        non_null(stream, "stream")?;
        non_null(written, "written")?;
        if capacity > 0 {
            non_null(out, "out")?;
        }
        // SAFETY: checked non-null.
        let s = unsafe { &mut *stream };
        let queue = &mut s.queue;
        s.stream.finish(&mut |r| queue.push_back(c_revolution(r)));
        // SAFETY: checked non-null.
        drain(s, out, capacity, unsafe { &mut *written });
        Ok(())
    })
}

/// Frees a stream (NULL is ignored). Freeing it twice, or using it after, is undefined
/// behaviour.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn flexring_stream_free(stream: *mut FlexringStream) {
    if !stream.is_null() {
        // SAFETY: made by Box::into_raw in flexring_stream_new.
        drop(unsafe { Box::from_raw(stream) });
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::ptr;

    fn message() -> String {
        // SAFETY: the buffer is NUL-terminated.
        unsafe { CStr::from_ptr(flexring_last_error_message()) }
            .to_string_lossy()
            .into_owned()
    }

    #[test]
    fn the_estimator_takes_gravity_and_a_pressure_range() {
        let p = FlexringParams::from(Params::preset(flexring::Preset::Int1));
        let mut e: *mut FlexringEstimator = ptr::null_mut();
        unsafe {
            assert_eq!(
                flexring_estimator_new_with(&p, 0, 30, 30, 1, 0.0, 0.0, &mut e),
                FlexringStatus::InvalidArgument,
                "gravity on a strain gauge"
            );
            assert_eq!(
                flexring_estimator_new_with(&p, 0, 30, 30, 0, 0.8e5, 1.2e5, &mut e),
                FlexringStatus::Ok
            );
            assert_eq!(
                flexring_estimator_set_pressure(e, 1.1e5),
                FlexringStatus::Ok
            );
            assert_eq!(
                flexring_estimator_set_pressure(e, 2e5),
                FlexringStatus::InvalidArgument
            );
            assert_eq!(
                flexring_estimator_set_pressure(ptr::null_mut(), 1e5),
                FlexringStatus::NullPointer
            );
            flexring_estimator_free(e);
        }
    }

    #[test]
    fn a_stream_refuses_bad_inputs_and_keeps_what_does_not_fit() {
        let mut p = FlexringParams::from(Params::preset(flexring::Preset::Int1));
        let mut st: *mut FlexringStream = ptr::null_mut();
        unsafe {
            for (fs, v) in [(f64::NAN, 0.0), (0.0, 0.0), (10_000.0, f64::NAN)] {
                let s = flexring_stream_new(&p, 0, fs, v, 30, 0, 0, 0.0, 0.0, &mut st);
                assert_eq!(s, FlexringStatus::InvalidArgument, "{fs} {v}");
                assert!(st.is_null());
            }
            assert_eq!(
                flexring_stream_new(&p, 9, 10_000.0, 0.0, 30, 0, 0, 0.0, 0.0, &mut st),
                FlexringStatus::InvalidArgument
            );
            p.ei = -1.0;
            assert_eq!(
                flexring_stream_new(&p, 0, 10_000.0, 0.0, 30, 0, 0, 0.0, 0.0, &mut st),
                FlexringStatus::InvalidArgument
            );
            p = FlexringParams::from(Params::preset(flexring::Preset::Int1));
            assert_eq!(
                flexring_stream_new(&p, 0, 10_000.0, 60.0, 30, 0, 0, 0.0, 0.0, &mut st),
                FlexringStatus::Ok
            );
            // A strain-like signal: a patch bump once per revolution (867 samples).
            let y: Vec<f64> = (0..867 * 8)
                .map(|j| {
                    let phi = (j % 867) as f64 / 867.0 * 2.0 * std::f64::consts::PI - 3.0;
                    2e-3 * (-phi * phi / 0.02).exp()
                })
                .collect();
            let mut written = 0usize;
            // Capacity 0: everything stays queued.
            assert_eq!(
                flexring_stream_push(st, y.as_ptr(), y.len(), ptr::null_mut(), 0, &mut written),
                FlexringStatus::Ok
            );
            assert_eq!(written, 0);
            let mut out = [FlexringRevolution {
                rev: 0,
                t_s: 0.0,
                first_sample: 0,
                samples: 0,
                status: FlexringStatus::Ok,
                estimate: FlexringEstimate::default(),
            }; 2];
            let mut got = vec![];
            loop {
                assert_eq!(
                    flexring_stream_finish(st, out.as_mut_ptr(), 2, &mut written),
                    FlexringStatus::Ok
                );
                got.extend_from_slice(&out[..written]);
                if written < 2 {
                    break;
                }
            }
            assert!(got.len() >= 5, "{}", got.len());
            for (k, r) in got.iter().enumerate() {
                assert_eq!(r.rev, k as u64 + 1);
            }
            assert_eq!(
                flexring_stream_push(st, ptr::null(), 3, ptr::null_mut(), 0, &mut written),
                FlexringStatus::NullPointer
            );
            flexring_stream_free(st);
            flexring_stream_free(ptr::null_mut());
        }
    }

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

    #[test]
    fn errors_are_statuses_with_messages() {
        let mut m = ptr::null_mut();
        unsafe {
            assert_eq!(
                flexring_model_new_preset(c"table9".as_ptr(), 0.0, 30, 100, &mut m),
                FlexringStatus::InvalidArgument
            );
            assert!(message().contains("table9"));
            assert_eq!(
                flexring_model_new_preset(ptr::null(), 0.0, 30, 100, &mut m),
                FlexringStatus::NullPointer
            );
            let mut p = FlexringParams::from(Params::default());
            p.k_w = -1.0;
            assert_eq!(
                flexring_model_new(&p, 0.0, 30, 100, &mut m),
                FlexringStatus::InvalidArgument
            );
            assert!(message().contains("k_w"), "{}", message());
            assert_eq!(
                flexring_model_new_preset(c"int1".as_ptr(), 36.0, 30, 100, &mut m),
                FlexringStatus::Ok
            );
            let bad = FlexringLoadCase {
                fz_n: -1.0,
                slip: 0.0,
                load: FlexringLoadModel::Distributed as i32,
                patch_half_angle_rad: 0.0,
            };
            assert_eq!(
                flexring_solve(m, &bad, ptr::null_mut()),
                FlexringStatus::InvalidArgument
            );
            assert!(message().contains("fz_n"));
            // Sensor with a too small buffer.
            let p = FlexringParams::from(Preset::Int1.params());
            let mut sensor = ptr::null_mut();
            assert_eq!(
                flexring_sensor_new(
                    FlexringSensorKind::Strain as i32,
                    &p,
                    36.0,
                    30,
                    5000.0,
                    1.0,
                    -std::f64::consts::PI,
                    -0.001,
                    0,
                    &mut sensor
                ),
                FlexringStatus::Ok
            );
            let n = flexring_sensor_len(sensor);
            let mut buf = vec![0.0; n];
            let good = FlexringLoadCase {
                fz_n: 800.0,
                slip: 0.0,
                load: FlexringLoadModel::Unilateral as i32,
                patch_half_angle_rad: 0.0,
            };
            assert_eq!(
                flexring_sensor_sample(
                    sensor,
                    m,
                    &good,
                    buf.as_mut_ptr(),
                    ptr::null_mut(),
                    n - 1,
                    ptr::null_mut()
                ),
                FlexringStatus::BufferTooSmall
            );
            assert_eq!(
                flexring_sensor_sample(
                    sensor,
                    m,
                    &good,
                    buf.as_mut_ptr(),
                    ptr::null_mut(),
                    n,
                    ptr::null_mut()
                ),
                FlexringStatus::Ok
            );
            assert!(buf.iter().any(|x| *x > 0.0));
            // Estimate the load back from that revolution (30-mode signal, 30-mode table).
            let mut est = ptr::null_mut();
            assert_eq!(
                flexring_estimator_new(&p, FlexringSensorKind::Strain as i32, 30, 30, &mut est),
                FlexringStatus::Ok
            );
            let mut e = FlexringEstimate::default();
            let per_rev = (5000.0 * 2.0 * std::f64::consts::PI * p.radius / 10.0/* m/s: 36 km/h */)
                .round() as usize;
            assert_eq!(
                flexring_estimate(est, buf.as_ptr(), per_rev.min(n), 5000.0, 36.0, &mut e),
                FlexringStatus::Ok
            );
            assert!((e.fz_n - 800.0).abs() < 8.0, "{e:?}");
            assert_eq!(
                flexring_estimate(est, buf.as_ptr(), 3, 5000.0, 36.0, &mut e),
                FlexringStatus::InvalidArgument
            );
            flexring_estimator_free(est);
            flexring_sensor_free(sensor);
            let mut none = ptr::null_mut();
            assert_eq!(
                flexring_sensor_new(7, &p, 36.0, 30, 5000.0, 1.0, 0.0, 0.0, 0, &mut none),
                FlexringStatus::InvalidArgument
            );
            flexring_model_free(m);
        }
    }

    #[test]
    fn load_model_is_checked_and_flags_have_the_json_names() {
        let mut m = ptr::null_mut();
        unsafe {
            assert_eq!(
                flexring_model_new_preset(c"table2".as_ptr(), 0.0, 30, 100, &mut m),
                FlexringStatus::Ok
            );
            let mut case = FlexringLoadCase {
                fz_n: 3000.0,
                slip: 0.0,
                load: 7,
                patch_half_angle_rad: 0.0,
            };
            let mut s = FlexringSummary::default();
            assert_eq!(
                flexring_solve(m, &case, &mut s),
                FlexringStatus::InvalidArgument
            );
            assert!(message().contains("load 7"), "{}", message());
            case.load = FlexringLoadModel::Concentrated as i32;
            assert_eq!(flexring_solve(m, &case, &mut s), FlexringStatus::Ok);
            assert_eq!(s.load, FlexringLoadModel::Concentrated as i32);
            assert_eq!(s.patch_rule, FlexringPatchRule::Geometric as i32);
            assert_eq!((s.modes, s.load_steps, s.speed_kmh), (30, 1, 0.0));
            // A NaN offset or angle is refused, not evaluated to NaN.
            let (mut w, mut v, mut e) = (0.0, 0.0, 0.0);
            for (phi, y) in [(0.0, f64::NAN), (f64::NAN, -0.005)] {
                assert_eq!(
                    flexring_evaluate(m, &phi, 1, y, &mut w, &mut v, &mut e),
                    FlexringStatus::InvalidArgument
                );
            }
            flexring_model_free(m);
            for (bit, name) in flexring::inverse::estimate::flags::NAMES {
                assert_eq!(CStr::from_ptr(flexring_flag_name(bit)), name);
            }
            assert!(flexring_flag_name(3).is_null());
            assert!(flexring_flag_name(0).is_null());
        }
    }
}
