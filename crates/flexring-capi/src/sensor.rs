//! Sensor signals: plan a sensor once, then sample revolutions of a model into caller
//! buffers.

use crate::error::{FlexringStatus, guard, invalid, non_null};
use crate::model::{FlexringLoadCase, FlexringModel, FlexringSummary, case_of, summary_of};
use crate::modes::resolve_modes;
use crate::params::FlexringParams;
use flexring::Params;
use flexring::sensor::{Sampling, SensorKind, SensorPlan};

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

pub(crate) fn sensor_kind(kind: i32) -> Result<SensorKind, (FlexringStatus, String)> {
    SensorKind::try_from(kind).map_err(|_| {
        (
            FlexringStatus::InvalidArgument,
            format!("sensor kind {kind} is none of FLEXRING_SENSOR_KIND_*"),
        )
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
