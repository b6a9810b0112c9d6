//! The C ABI of flexring.
//!
//! Create a model once (`flexring_model_new` or `flexring_model_new_preset`), then solve load
//! cases and evaluate the response into caller buffers; plan a sensor once
//! (`flexring_sensor_new`) and sample revolutions into caller buffers. Every call returns a
//! [`FlexringStatus`]; on failure [`flexring_last_error_message`] gives the text (kept in a
//! fixed thread-local buffer of 512 bytes). No successful call of a model, sensor or
//! estimator allocates after its `*_new` (formatting an error message may), and every body
//! runs under `catch_unwind`, so no panic crosses into C. A stream's pushes allocate only
//! while they warm up (their buffers grow to the longest revolution seen) or when the caller
//! leaves more than 64 completed revolutions queued (`capacity` smaller than what a push
//! completes); warm and drained, they do not (`tests/alloc_free.rs` counts both claims).
//!
//! Units are SI; frames and signs are those of the `flexring` crate.
#![allow(clippy::missing_safety_doc)]

// The modules are declared in the order of the header: cbindgen emits the functions in the
// order it reads them (this file, then each module in turn); each stands alone, as rustfmt
// sorts adjacent declarations.
// The layering is error < params < modes < model < lateral < sensor < estimator < stream < track: each uses only
// those before it (flexring-testkit's module-graph test checks that there is no cycle).
mod modes;

mod error;

mod params;

mod model;

mod lateral;

mod sensor;

mod estimator;

mod stream;

mod track;

pub use error::{FlexringStatus, flexring_last_error_message};
pub use estimator::{
    FlexringEstimate, FlexringEstimator, flexring_estimate, flexring_estimator_free,
    flexring_estimator_new, flexring_estimator_new_with, flexring_estimator_set_pressure,
    flexring_flag_name,
};
pub use lateral::{FlexringLateral, flexring_lateral};
pub use model::{
    FlexringLoadCase, FlexringLoadModel, FlexringModel, FlexringPatchRule, FlexringSummary,
    flexring_evaluate, flexring_model_free, flexring_model_new, flexring_model_new_preset,
    flexring_solve,
};
pub use modes::flexring_converged_modes;
pub use params::{FlexringParams, flexring_params_preset};
pub use sensor::{
    FlexringSensor, FlexringSensorKind, flexring_sensor_free, flexring_sensor_len,
    flexring_sensor_new, flexring_sensor_sample,
};
pub use stream::{
    FlexringLateralEstimate, FlexringRevolution, FlexringStream, FlexringTrack,
    flexring_stream_finish, flexring_stream_free, flexring_stream_lateral, flexring_stream_new,
    flexring_stream_push, flexring_stream_push_lateral, flexring_stream_push_with,
};
pub use track::{flexring_stream_track, flexring_stream_track_key, flexring_stream_track_state};
