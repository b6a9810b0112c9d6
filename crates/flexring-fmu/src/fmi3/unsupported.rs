//! The FMI 3 functions the FMU does not provide: model exchange, scheduled execution, event
//! and configuration mode, clocks, derivatives, dependencies and the types the FMUs do not
//! use. Each logs why and returns `fmi3Error`; one line or a few of [`unsupported!`] makes
//! each, with the C signature of `fmi3Functions.h`.
//!
//! cbindgen cannot expand macros: build.rs expands the invocation itself for the header.

#![allow(non_snake_case)]

use super::{
    fmi3Binary, fmi3Boolean, fmi3Clock, fmi3DependencyKind, fmi3Float32, fmi3Float64, fmi3Instance,
    fmi3Int8, fmi3Int16, fmi3Int32, fmi3Int64, fmi3IntervalQualifier, fmi3Status, fmi3UInt8,
    fmi3UInt16, fmi3UInt32, fmi3UInt64, fmi3ValueReference, unsupported,
};

/// Why a function is not provided, as the model description says, by a short name.
macro_rules! why {
    (no_type) => {
        "the FMU has no variable of this type"
    };
    (no_dependencies) => {
        "the model structure lists no dependencies"
    };
    (no_derivatives) => {
        "the model description declares no derivatives"
    };
    (no_structural_parameters) => {
        "the FMU has no structural parameters"
    };
    (no_clocks) => {
        "the FMU has no clocks"
    };
    (no_event_mode) => {
        "the FMU has no event mode (hasEventMode is false)"
    };
    (co_simulation_only) => {
        "the FMU is co-simulation only"
    };
}

/// The FMI 3 functions the FMU does not provide. Each entry `name(arguments) => reason;` is
/// `pub extern "C" fn name(instance: fmi3Instance, arguments) -> fmi3Status`, which logs the
/// `why!` of `reason` and returns `fmi3Error`. cbindgen cannot expand macros: build.rs
/// expands the entries itself for the header, by the `pub extern "C" fn` line below, so each
/// entry keeps to this grammar (the arguments `name: Type`, separated by commas; no comment
/// inside an entry) and the invocation starts at a line `unsupported! {`.
macro_rules! unsupported {
    ($($name:ident($($arg:ident: $ty:ty),*) => $why:ident;)*) => {$(
        #[doc = concat!("`", stringify!($name), "`: not provided (", why!($why), ").")]
        #[unsafe(no_mangle)]
        pub extern "C" fn $name(instance: fmi3Instance, $($arg: $ty),*) -> fmi3Status {
            $(let _ = $arg;)*
            unsupported(instance, stringify!($name), why!($why))
        }
    )*};
}

unsupported! {
    fmi3GetFloat32(valueReferences: *const fmi3ValueReference, nValueReferences: usize,
        values: *mut fmi3Float32, nValues: usize) => no_type;
    fmi3GetInt8(valueReferences: *const fmi3ValueReference, nValueReferences: usize,
        values: *mut fmi3Int8, nValues: usize) => no_type;
    fmi3GetUInt8(valueReferences: *const fmi3ValueReference, nValueReferences: usize,
        values: *mut fmi3UInt8, nValues: usize) => no_type;
    fmi3GetInt16(valueReferences: *const fmi3ValueReference, nValueReferences: usize,
        values: *mut fmi3Int16, nValues: usize) => no_type;
    fmi3GetUInt16(valueReferences: *const fmi3ValueReference, nValueReferences: usize,
        values: *mut fmi3UInt16, nValues: usize) => no_type;
    fmi3GetUInt32(valueReferences: *const fmi3ValueReference, nValueReferences: usize,
        values: *mut fmi3UInt32, nValues: usize) => no_type;
    fmi3GetInt64(valueReferences: *const fmi3ValueReference, nValueReferences: usize,
        values: *mut fmi3Int64, nValues: usize) => no_type;
    fmi3GetUInt64(valueReferences: *const fmi3ValueReference, nValueReferences: usize,
        values: *mut fmi3UInt64, nValues: usize) => no_type;
    fmi3GetBinary(valueReferences: *const fmi3ValueReference, nValueReferences: usize,
        valueSizes: *mut usize, values: *mut fmi3Binary, nValues: usize) => no_type;
    fmi3GetClock(valueReferences: *const fmi3ValueReference, nValueReferences: usize,
        values: *mut fmi3Clock) => no_type;
    fmi3SetFloat32(valueReferences: *const fmi3ValueReference, nValueReferences: usize,
        values: *const fmi3Float32, nValues: usize) => no_type;
    fmi3SetInt8(valueReferences: *const fmi3ValueReference, nValueReferences: usize,
        values: *const fmi3Int8, nValues: usize) => no_type;
    fmi3SetUInt8(valueReferences: *const fmi3ValueReference, nValueReferences: usize,
        values: *const fmi3UInt8, nValues: usize) => no_type;
    fmi3SetInt16(valueReferences: *const fmi3ValueReference, nValueReferences: usize,
        values: *const fmi3Int16, nValues: usize) => no_type;
    fmi3SetUInt16(valueReferences: *const fmi3ValueReference, nValueReferences: usize,
        values: *const fmi3UInt16, nValues: usize) => no_type;
    fmi3SetUInt32(valueReferences: *const fmi3ValueReference, nValueReferences: usize,
        values: *const fmi3UInt32, nValues: usize) => no_type;
    fmi3SetInt64(valueReferences: *const fmi3ValueReference, nValueReferences: usize,
        values: *const fmi3Int64, nValues: usize) => no_type;
    fmi3SetUInt64(valueReferences: *const fmi3ValueReference, nValueReferences: usize,
        values: *const fmi3UInt64, nValues: usize) => no_type;
    fmi3SetBinary(valueReferences: *const fmi3ValueReference, nValueReferences: usize,
        valueSizes: *const usize, values: *const fmi3Binary, nValues: usize) => no_type;
    fmi3SetClock(valueReferences: *const fmi3ValueReference, nValueReferences: usize,
        values: *const fmi3Clock) => no_type;
    fmi3GetNumberOfVariableDependencies(valueReference: fmi3ValueReference,
        nDependencies: *mut usize) => no_dependencies;
    fmi3GetVariableDependencies(dependent: fmi3ValueReference,
        elementIndicesOfDependent: *mut usize, independents: *mut fmi3ValueReference,
        elementIndicesOfIndependents: *mut usize, dependencyKinds: *mut fmi3DependencyKind,
        nDependencies: usize) => no_dependencies;
    fmi3GetDirectionalDerivative(unknowns: *const fmi3ValueReference, nUnknowns: usize,
        knowns: *const fmi3ValueReference, nKnowns: usize, seed: *const fmi3Float64, nSeed: usize,
        sensitivity: *mut fmi3Float64, nSensitivity: usize) => no_derivatives;
    fmi3GetAdjointDerivative(unknowns: *const fmi3ValueReference, nUnknowns: usize,
        knowns: *const fmi3ValueReference, nKnowns: usize, seed: *const fmi3Float64, nSeed: usize,
        sensitivity: *mut fmi3Float64, nSensitivity: usize) => no_derivatives;
    fmi3EnterConfigurationMode() => no_structural_parameters;
    fmi3ExitConfigurationMode() => no_structural_parameters;
    fmi3GetIntervalDecimal(valueReferences: *const fmi3ValueReference, nValueReferences: usize,
        intervals: *mut fmi3Float64, qualifiers: *mut fmi3IntervalQualifier) => no_clocks;
    fmi3GetIntervalFraction(valueReferences: *const fmi3ValueReference, nValueReferences: usize,
        counters: *mut fmi3UInt64, resolutions: *mut fmi3UInt64,
        qualifiers: *mut fmi3IntervalQualifier) => no_clocks;
    fmi3GetShiftDecimal(valueReferences: *const fmi3ValueReference, nValueReferences: usize,
        shifts: *mut fmi3Float64) => no_clocks;
    fmi3GetShiftFraction(valueReferences: *const fmi3ValueReference, nValueReferences: usize,
        counters: *mut fmi3UInt64, resolutions: *mut fmi3UInt64) => no_clocks;
    fmi3SetIntervalDecimal(valueReferences: *const fmi3ValueReference, nValueReferences: usize,
        intervals: *const fmi3Float64) => no_clocks;
    fmi3SetIntervalFraction(valueReferences: *const fmi3ValueReference, nValueReferences: usize,
        counters: *const fmi3UInt64, resolutions: *const fmi3UInt64) => no_clocks;
    fmi3SetShiftDecimal(valueReferences: *const fmi3ValueReference, nValueReferences: usize,
        shifts: *const fmi3Float64) => no_clocks;
    fmi3SetShiftFraction(valueReferences: *const fmi3ValueReference, nValueReferences: usize,
        counters: *const fmi3UInt64, resolutions: *const fmi3UInt64) => no_clocks;
    fmi3EvaluateDiscreteStates() => no_event_mode;
    fmi3UpdateDiscreteStates(discreteStatesNeedUpdate: *mut fmi3Boolean,
        terminateSimulation: *mut fmi3Boolean, nominalsOfContinuousStatesChanged: *mut fmi3Boolean,
        valuesOfContinuousStatesChanged: *mut fmi3Boolean, nextEventTimeDefined: *mut fmi3Boolean,
        nextEventTime: *mut fmi3Float64) => no_event_mode;
    fmi3EnterEventMode() => no_event_mode;
    fmi3EnterContinuousTimeMode() => co_simulation_only;
    fmi3CompletedIntegratorStep(noSetFMUStatePriorToCurrentPoint: fmi3Boolean,
        enterEventMode: *mut fmi3Boolean, terminateSimulation: *mut fmi3Boolean)
        => co_simulation_only;
    fmi3SetTime(time: fmi3Float64) => co_simulation_only;
    fmi3SetContinuousStates(continuousStates: *const fmi3Float64, nContinuousStates: usize)
        => co_simulation_only;
    fmi3GetContinuousStateDerivatives(derivatives: *mut fmi3Float64, nContinuousStates: usize)
        => no_derivatives;
    fmi3GetEventIndicators(eventIndicators: *mut fmi3Float64, nEventIndicators: usize)
        => co_simulation_only;
    fmi3GetContinuousStates(continuousStates: *mut fmi3Float64, nContinuousStates: usize)
        => co_simulation_only;
    fmi3GetNominalsOfContinuousStates(nominals: *mut fmi3Float64, nContinuousStates: usize)
        => co_simulation_only;
    fmi3GetNumberOfEventIndicators(nEventIndicators: *mut usize) => co_simulation_only;
    fmi3GetNumberOfContinuousStates(nContinuousStates: *mut usize) => co_simulation_only;
    fmi3EnterStepMode() => no_event_mode;
    fmi3GetOutputDerivatives(valueReferences: *const fmi3ValueReference, nValueReferences: usize,
        orders: *const fmi3Int32, values: *mut fmi3Float64, nValues: usize) => no_derivatives;
    fmi3ActivateModelPartition(clockReference: fmi3ValueReference, activationTime: fmi3Float64)
        => no_clocks;
}
